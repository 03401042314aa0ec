#!/usr/bin/env bash
# The shadow terminator, measured: docs/generated/paper/terminator.md and
# docs/generated/images/terminator_band.png (scripts/terminator_report.py runs bsn-terminator).
# Builds bsn-render's folder and bsn-terminator first.
# Usage: scripts/render-terminator.sh [terminator_report.py flags, e.g. --size 400x300]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}

"$root/scripts/build-render.sh" "$build"
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target bsn-terminator
/usr/bin/python3 "$root/scripts/terminator_report.py" --program "$build/examples/render/bsn-terminator" "$@"
