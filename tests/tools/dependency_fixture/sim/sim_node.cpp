// Follows the rules: the node class is DDS-facing.
#include "shared/dds/writer.hpp"
#include "sim/world.hpp"
#include "Trajectory.h"
#include <fastdds/dds/publisher/DataWriter.hpp>
