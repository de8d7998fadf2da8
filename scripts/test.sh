#!/usr/bin/env bash
# Builds cfgail and runs the whole test suite (unit, env, learning labels).
# Pass ctest arguments through, e.g. scripts/test.sh -L unit
# scripts/test.sh --sanitize [ctest args]: an AddressSanitizer + UndefinedBehaviorSanitizer build
# in build-sanitize/, running the unit and env labels (any sanitizer report fails its test).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
configure=(-DCMAKE_BUILD_TYPE=Release)
labels=()
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build=build-sanitize
  flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  configure=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_CXX_FLAGS=$flags"
             "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
  labels=(-L 'unit|env')
  # LibTorch's one-time allocations are not leaks of ours
  export ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:${ASAN_OPTIONS:-}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
fi
[ -f "$build/build.ninja" ] || cmake -S . -B "$build" -G Ninja "${configure[@]}"
cmake --build "$build" -j2
cd "$build" && ctest --output-on-failure -j2 "${labels[@]}" "$@"
