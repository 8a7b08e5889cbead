#!/usr/bin/env bash
# The whole test suite from nothing: installs what is missing, configures,
# builds (warnings are errors) and runs every test through ctest.
# Usage (as root on Debian 12): bash scripts/run_tests.sh [extra ctest args]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTANDEM_WERROR=ON
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2 "$@"
