// Breaks rule 'planning' twice: a generated message type, and (by a relative
// path) the node's DDS-facing message conversions.
#include "usv_node/planning/path.hpp"

#include "Trajectory.h"
#include "../usv_messages.hpp"
