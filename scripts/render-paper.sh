#!/usr/bin/env bash
# Reproduces the seed paper's Tables 1-4 with bsn-render into docs/generated/paper/ (tables.md and PNGs).
# Installs the dependencies and builds bsn-render first (scripts/build-render.sh).
# Usage: scripts/render-paper.sh [paper_tables.py flags, e.g. --rounds 9 --threads 2]
# Timings are only as quiet as the machine: run it when nothing else is busy.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}

"$root/scripts/build-render.sh" "$build"
/usr/bin/python3 "$root/scripts/paper_tables.py" --program "$build/examples/render/bsn-render" --out "$root/docs/generated/paper" "$@"
