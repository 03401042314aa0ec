#!/usr/bin/env bash
# The test command: install the dependencies, build everything, run every test, then the
# robustness checks (sanitizer builds and fuzzers: scripts/check-robustness.sh).
# Usage: scripts/check.sh [build-dir]   (default: build/check; the robustness builds go to
# <build-dir>-robustness)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/check}
jobs=$(nproc 2>/dev/null || echo 2)

"$root/scripts/install-dependencies.sh"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs"
echo "== default build and tests passed in ${SECONDS} s"

"$root/scripts/check-robustness.sh" "$build-robustness"
