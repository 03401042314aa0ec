#!/usr/bin/env bash
# Installs the dependencies and builds bsn-render only (the library, the suite's generators and
# the tracer; no tests, no benchmarks): what scripts/render-default.sh and scripts/render-paper.sh
# need first. Usage: scripts/build-render.sh BUILD_DIR   (the program: BUILD_DIR/examples/render/bsn-render)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: build-render.sh BUILD_DIR}
"$root/scripts/install-dependencies.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_BENCHMARKS=OFF -DBSNORMAL_BUILD_TOOLS=OFF -DBSNORMAL_BUILD_EXAMPLES=ON >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target bsn-render
