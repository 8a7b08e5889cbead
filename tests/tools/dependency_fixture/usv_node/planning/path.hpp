// Follows the rules: a relative include inside the library.
#pragma once

#include "planning_types.hpp"
