// Breaks rule 'core': the core includes the DDS layer.
#pragma once

#include <vector>
#include "shared/dds/participant.hpp"
