#!/usr/bin/env bash
# What preparing a multi-million-face mesh costs in bsn-render: the normal field's build beside
# Embree's BVH build, per method, on generated tori of millions of faces (in memory order and
# shuffled). Writes docs/generated/large-mesh.md (scripts/large_mesh_report.py runs bsn-render).
# Builds bsn-render first. Needs about 4 GB of memory and a few minutes.
# Usage: scripts/render-large.sh [large_mesh_report.py flags, e.g. --faces 1000000 --rounds 3]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}

"$root/scripts/build-render.sh" "$build"
/usr/bin/python3 "$root/scripts/large_mesh_report.py" --program "$build/examples/render/bsn-render" "$@"
