// Follows the rules.
#pragma once
