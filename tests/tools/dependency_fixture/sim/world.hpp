// Follows the rules: sim/ includes the core.
#pragma once

#include "shared/core/otter_model.hpp"
