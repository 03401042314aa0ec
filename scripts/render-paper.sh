#!/usr/bin/env bash
# Reproduces the seed paper's Tables 1-4 with bsn-render into docs/paper/ (tables.md and PNGs).
# Installs the dependencies and builds bsn-render first, like scripts/render-default.sh.
# Usage: scripts/render-paper.sh [paper_tables.py flags, e.g. --rounds 9 --threads 2]
# Timings are only as quiet as the machine: run it when nothing else is busy.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/render}
jobs=$(nproc 2>/dev/null || echo 2)

"$root/scripts/install-dependencies.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_BENCHMARKS=OFF -DBSNORMAL_BUILD_EXAMPLES=ON >/dev/null
cmake --build "$build" -j "$jobs" --target bsn-render
/usr/bin/python3 "$root/scripts/paper_tables.py" --program "$build/examples/render/bsn-render" --out "$root/docs/paper" "$@"
