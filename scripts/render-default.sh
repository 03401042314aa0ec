#!/usr/bin/env bash
# The README's run command: installs the dependencies, builds bsn-render and renders the default
# comparison, flat | phong | bspline | Loop subdivision x2, on the seed paper's Ball, Monkey and Torus,
# to docs/generated/images/comparison.png (or the path given).
# Usage: scripts/render-default.sh [out.png]   (build folder: $BUILD_DIR, default build/render)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}
out=${1:-$root/docs/generated/images/comparison.png}
start=$(date +%s.%N)

"$root/scripts/build-render.sh" "$build"

mkdir -p "$(dirname "$out")"
"$build/examples/render/bsn-render" --compare flat,phong,bspline,subdiv:2 --columns 2 \
    --size 384x288 --samples 2 --out "$out"
end=$(date +%s.%N)
awk -v s="$start" -v e="$end" -v out="$out" \
    'BEGIN { printf "render-default: %s written in %.1f s (install check, build and render)\n", out, e - s }' 
