#!/usr/bin/env bash
# The test command: install the dependencies, build everything, run every test.
# Usage: scripts/check.sh [build-dir]   (default: build/check)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/check}
jobs=$(nproc 2>/dev/null || echo 2)

"$root/scripts/install-dependencies.sh"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs"

# Smoke runs of the measuring tools (the full report: scripts/report.sh).
"$build/benchmarks/bsnormal_benchmarks" --benchmark_filter='/faces:1000$' --benchmark_min_time=0.01 >/dev/null
"$build/suite/bsn-report" --quick --out "$build/report-smoke.csv" 2>/dev/null
test "$(wc -l < "$build/report-smoke.csv")" -gt 300
