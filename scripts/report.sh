#!/usr/bin/env bash
# The speed-against-error report: builds (Release), runs the suite (bsn-report) and the benchmarks,
# and writes docs/generated/results.md, docs/generated/results/speed_vs_error.png and the raw figures
# in docs/generated/results/ (the notes under "Misses" come from the hand-kept docs/results-notes.md),
# then the real assets (scripts/report-realasset.sh, which rewrites results.md with their section).
# Takes about 10 minutes on 2 cores, plus the real assets'. Usage: scripts/report.sh [build-dir]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/report}
out=$root/docs/generated/results
"$root/scripts/install-dependencies.sh"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBSNORMAL_BUILD_TOOLS=ON -DBSNORMAL_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$(nproc)"
mkdir -p "$out"

{
    echo "date:       $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "commit:     $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
    echo "cpu:        $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
    echo "kernels:    $("$build/tools/bsn-report" --instruction-set)"
    echo "compiler:   $(c++ --version | head -1)"
    echo "os:         $(. /etc/os-release && echo "$PRETTY_NAME"), kernel $(uname -r)"
    echo "command:    scripts/report.sh"
} > "$out/machine.txt"

"$build/tools/bsn-report" --out "$out/suite.csv"
# Repetitions interleaved at random, so that drift of the shared machine spreads over all methods.
"$build/benchmarks/bsnormal_benchmarks" --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true \
    --benchmark_min_time=0.1 --benchmark_out="$out/benchmarks.json" --benchmark_out_format=json \
    --benchmark_report_aggregates_only=true
/usr/bin/python3 "$root/scripts/report.py" "$out/suite.csv" "$out/benchmarks.json" "$out/machine.txt" "$root/docs/generated"
"$root/scripts/report-realasset.sh" "$build"
