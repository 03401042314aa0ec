#!/usr/bin/env bash
# The real-asset part of the report alone: builds bsn-realasset (Release), measures every coarse
# mesh of data/realasset/ and data/holdout/ against its dense original (docs/evaluation.md, section 4), writes
# docs/generated/results/realasset.csv and realasset-run.txt (how it was made), then rewrites
# docs/generated/results.md from those and the analytic suite's figures already in
# docs/generated/results/ (suite.csv, benchmarks.json, machine.txt: scripts/report.sh remakes those).
# Usage: scripts/report-realasset.sh [build-dir] [hits (default 200000)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/report}
hits=${2:-200000}
out=$root/docs/generated/results

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBSNORMAL_BUILD_TOOLS=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target bsn-realasset
mkdir -p "$out"
start=$(date +%s)
"$build/tools/bsn-realasset" --data "$root/data" --hits "$hits" --out "$out/realasset.csv"
seconds=$(($(date +%s) - start))
{
    echo "command:    scripts/report-realasset.sh (bsn-realasset --hits $hits)"
    echo "date:       $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "commit:     $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$root" diff --quiet HEAD -- src include tools 2>/dev/null || echo ' (with uncommitted changes)')"
    echo "cpu:        $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
    echo "run time:   ${seconds} s for $(tail -n +2 "$out/realasset.csv" | cut -d, -f2 | sort -u | wc -l) meshes (real assets and held-out)"
} > "$out/realasset-run.txt"
/usr/bin/python3 "$root/scripts/report.py" "$out/suite.csv" "$out/benchmarks.json" "$out/machine.txt" "$root/docs/generated" \
    "$out/realasset.csv"
echo "wrote $root/docs/generated/results.md"
