#!/usr/bin/env bash
# The test command: set up (packages, Release build), then run every test with ctest; then build
# the unit tests of the physics, the expressions and the file layer (core, expr, io: the code that
# handles raw samples, strings, bytes and buffers) with AddressSanitizer and
# UndefinedBehaviorSanitizer in a second build directory (build-sanitize/, -DPIPEWALKER_SANITIZE=ON)
# and run them there, any sanitizer report failing the run. Arguments go to both ctest runs;
# PIPEWALKER_SANITIZE=0 skips the second; PIPEWALKER_SANITIZE_AREAS="core;expr;io;optim;sweep;job"
# adds the others (the optimisers' adapters, sweep's TBB loop and run stages; about 4 more minutes
# on 2 cores: CI keeps to its 15-minute bar with the three).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PIPEWALKER_BUILD_DIR:-$here/build}"
jobs="$(nproc 2>/dev/null || echo 2)"
"$here/scripts/setup.sh"
cd "$build"
ctest --output-on-failure -j"$jobs" "$@"

if [ "${PIPEWALKER_SANITIZE:-1}" != 0 ]; then
  san="${PIPEWALKER_SANITIZE_BUILD_DIR:-$here/build-sanitize}"
  areas="${PIPEWALKER_SANITIZE_AREAS:-core;expr;io}"
  cmake -S "$here" -B "$san" -DCMAKE_BUILD_TYPE=Debug -DPIPEWALKER_SANITIZE=ON -DPIPEWALKER_BUILD_PYTHON=OFF \
    -DPIPEWALKER_BUILD_BENCH=OFF -DPIPEWALKER_TEST_AREAS="$areas" >/dev/null
  targets=()
  IFS=';' read -ra list <<<"$areas"
  for a in "${list[@]}"; do targets+=("${a}_tests"); done
  cmake --build "$san" -j"$jobs" --target "${targets[@]}"
  cd "$san"
  # Every report fatal: ASan aborts at its first error, UBSan's checks do not recover (the build
  # flag), LeakSanitizer's report at exit fails the test.
  ASAN_OPTIONS="abort_on_error=1:halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1" \
    UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    ctest --output-on-failure -j"$jobs" "$@"
fi
