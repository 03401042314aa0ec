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

# Smoke runs of the measuring tools (the full report: scripts/report.sh).
"$build/benchmarks/bsnormal_benchmarks" --benchmark_filter='/faces:1000$' --benchmark_min_time=0.01 >/dev/null
"$build/suite/bsn-report" --quick --out "$build/report-smoke.csv" 2>/dev/null
test "$(wc -l < "$build/report-smoke.csv")" -gt 300
echo "== benchmark and report smoke runs passed at ${SECONDS} s"

"$root/scripts/check-robustness.sh" "$build-robustness"
