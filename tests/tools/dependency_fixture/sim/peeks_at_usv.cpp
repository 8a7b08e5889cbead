// Breaks rule 'sim': one node includes another's code.
#include "sim/world.hpp"
#include "usv_node/planning_worker.hpp"
