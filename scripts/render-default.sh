#!/usr/bin/env bash
# The README's run command: installs the dependencies, builds bsn-render and renders the default
# comparison, flat | phong | bspline | Loop subdivision x2, on the seed paper's Ball, Monkey and Torus,
# to docs/images/comparison.png (or the path given).
# Usage: scripts/render-default.sh [out.png]   (build folder: $BUILD_DIR, default build/render)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}
out=${1:-$root/docs/images/comparison.png}
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s.%N)

"$root/scripts/install-dependencies.sh"
# Only what the picture needs: the library, the suite's generators and bsn-render.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_BENCHMARKS=OFF -DBSNORMAL_BUILD_EXAMPLES=ON >/dev/null
cmake --build "$build" -j "$jobs" --target bsn-render

mkdir -p "$(dirname "$out")"
"$build/examples/render/bsn-render" --compare flat,phong,bspline,subdiv:2 --columns 2 \
    --size 384x288 --samples 2 --out "$out"
end=$(date +%s.%N)
awk -v s="$start" -v e="$end" -v out="$out" \
    'BEGIN { printf "render-default: %s written in %.1f s (install check, build and render)\n", out, e - s }' 
