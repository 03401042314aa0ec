#!/usr/bin/env bash
# The build at scale (issue 13): builds Release, runs bsnormal_scale_benchmarks (NormalField::build
# per method from 1K to 4M faces, generated and shuffled, the real meshes, Embree's BVH build
# beside it, refits, evaluation from several threads; 5 repetitions interleaved at random) and
# writes docs/generated/scale.md and docs/generated/scale/ (ns_per_face.png, the raw JSON).
# About 11 minutes on 2 shared cores. Usage: scripts/report-scale.sh [build-dir] [--with-16m]
# (--with-16m adds the 16M-face runs: about 8 GB of memory and several more minutes).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build/report-scale
extra=()
for arg in "$@"; do
    if [ "$arg" = --with-16m ]; then extra+=(--with-16m); else build=$arg; fi
done
out=$root/docs/generated/scale
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBSNORMAL_BUILD_BENCHMARKS=ON -DBSNORMAL_BUILD_TOOLS=ON \
    -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target bsnormal_scale_benchmarks
mkdir -p "$out"
{
    echo "date:       $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "commit:     $(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
    echo "cpu:        $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
    echo "compiler:   $(c++ --version | head -1)"
    echo "embree:     $(dpkg-query -W -f='${Version}' libembree-dev 2>/dev/null || echo 'not installed')"
    echo "load:       $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the start"
    echo "command:    scripts/report-scale.sh ${extra[*]:-}"
} > "$out/machine.txt"
"$build/benchmarks/bsnormal_scale_benchmarks" "${extra[@]}" --benchmark_repetitions=5 \
    --benchmark_enable_random_interleaving=true --benchmark_min_time=0.05 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/benchmarks.json" --benchmark_out_format=json
echo "load:       $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the end" >> "$out/machine.txt"
# Phong's build reference (issue 13): the figures of dc705f9's report; none outside a git clone.
reference=$(mktemp)
trap 'rm -f "$reference"' EXIT
git -C "$root" show dc705f9:docs/results.md > "$reference" 2>/dev/null || : > "$reference"
/usr/bin/python3 "$root/scripts/scale_report.py" "$out/benchmarks.json" "$out/machine.txt" "$reference" \
    "$root/docs/generated"
