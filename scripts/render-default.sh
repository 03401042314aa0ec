#!/usr/bin/env bash
# The README's run command: installs the dependencies, builds bsn-render and renders the README's
# pictures: reflection lines (--shading zebra), flat | phong | pn | bspline | cubic (the library's
# default) | Loop subdivision x2, on
# a close-up of the seed paper's Monkey (zebra_monkey.png) and on the real asset spot_500
# (data/realasset, public domain; zebra_spot.png), and the paper-lighting comparison, flat | phong |
# bspline | Loop subdivision x2 on the Ball, Monkey and Torus, to docs/generated/images/comparison.png
# (or the path given; the zebra pictures go to the same folder).
# Usage: scripts/render-default.sh [out.png]   (build folder: $BUILD_DIR, default build/render)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}
out=${1:-$root/docs/generated/images/comparison.png}
start=$(date +%s.%N)

"$root/scripts/build-render.sh" "$build"

dir=$(dirname "$out")
mkdir -p "$dir"
render="$build/examples/render/bsn-render"
zebra=(--shading zebra --compare flat,phong,pn,bspline,cubic,subdiv:2 --columns 6 --size 240x240 --samples 2)
"$render" --mesh "$root/examples/render/models/suzanne.obj" --up y --view close "${zebra[@]}" --out "$dir/zebra_monkey.png"
"$render" --mesh "$root/data/realasset/spot_500.obj" --up y --turn -130 "${zebra[@]}" --out "$dir/zebra_spot.png"
"$render" --compare flat,phong,bspline,subdiv:2 --columns 2 --size 384x288 --samples 2 --out "$out"
end=$(date +%s.%N)
awk -v s="$start" -v e="$end" -v out="$out" \
    'BEGIN { printf "render-default: %s and the zebra pictures written in %.1f s (install check, build and render)\n", out, e - s }' 
