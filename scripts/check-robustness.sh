#!/usr/bin/env bash
# The robustness checks, run by scripts/check.sh after the normal build and tests:
#   1. the whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (clang),
#      any report fatal;
#   2. the concurrency test (one field, 4 threads) built with ThreadSanitizer;
#   3. the libFuzzer targets: each replays its committed corpus (seeds and kept crashers), then
#      fuzzes for FUZZ_SECONDS (default 30), writing new inputs into the build tree.
# Usage: scripts/check-robustness.sh [build-root]   (default: build/robustness)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/robustness}
jobs=$(nproc 2>/dev/null || echo 2)
seconds=${FUZZ_SECONDS:-30}
common=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBSNORMAL_BUILD_TESTS=ON
        -DBSNORMAL_BUILD_BENCHMARKS=OFF -DBSNORMAL_BUILD_EXAMPLES=OFF -DBSNORMAL_INSTALL=OFF)
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 TSAN_OPTIONS=halt_on_error=1

echo "== ASan + UBSan: the test suite (${SECONDS} s in this script so far)"
cmake -S "$root" -B "$out/asan" "${common[@]}" \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake --build "$out/asan" -j "$jobs"
# The package tests build a consumer project without these flags: they are the default build's.
ctest --test-dir "$out/asan" --output-on-failure -j "$jobs" --no-tests=error -E '^package\.'

echo "== TSan: evaluation from several threads (${SECONDS} s so far)"
cmake -S "$root" -B "$out/tsan" "${common[@]}" -DCMAKE_CXX_FLAGS="-fsanitize=thread"
cmake --build "$out/tsan" -j "$jobs" --target bsnormal_tests
"$out/tsan/tests/bsnormal_tests" "[concurrency]"

echo "== libFuzzer: corpus replay and ${seconds} s of fuzzing per target (${SECONDS} s so far)"
cmake -S "$root" -B "$out/fuzz" "${common[@]}" -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_TOOLS=OFF \
    -DBSNORMAL_BUILD_FUZZERS=ON -DBSNORMAL_FUZZ_SECONDS="$seconds"
cmake --build "$out/fuzz" -j "$jobs" --target fuzz_load_mesh fuzz_build_field
ctest --test-dir "$out/fuzz" --output-on-failure -j "$jobs" --no-tests=error
echo "== robustness checks passed in ${SECONDS} s"
