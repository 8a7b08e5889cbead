// Follows the rules: the node's message conversions include generated types.
#pragma once

#include "Trajectory.h"
