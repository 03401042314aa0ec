#!/usr/bin/env bash
# The mirror directions below the surface per method and paper model, the bend's picture pair and
# the shading modes' render times: docs/generated/paper/reflections.md and
# docs/generated/images/bend.png (scripts/reflection_report.py). Builds bsn-render first.
# Usage: scripts/render-reflections.sh [reflection_report.py flags, e.g. --rounds 9]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}

"$root/scripts/build-render.sh" "$build"
/usr/bin/python3 "$root/scripts/reflection_report.py" --program "$build/examples/render/bsn-render" "$@"
