#!/usr/bin/env bash
# The test command: set up (packages, Release build), then run every test with ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PIPEWALKER_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
cd "$build"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
