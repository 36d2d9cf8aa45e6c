#!/usr/bin/env bash
# Configures and builds rolldem (Release, the `release` preset) into build/; executables land
# in build/bin/.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
