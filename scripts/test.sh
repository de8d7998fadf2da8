#!/usr/bin/env bash
# Builds cfgail and runs the whole test suite (unit, env, learning labels).
# Pass ctest arguments through, e.g. scripts/test.sh -L unit
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/build.ninja ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
cd build && ctest --output-on-failure -j2 "$@"
