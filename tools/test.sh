#!/usr/bin/env bash
# Builds rolldem with a CMake preset and runs the whole test suite with ctest.
# Usage: tools/test.sh [release|asan-ubsan]
#   release     (default) Release build in build/
#   asan-ubsan  the same suite under AddressSanitizer and UndefinedBehaviorSanitizer, build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
tools/install-deps.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset" -j "$(nproc)"
