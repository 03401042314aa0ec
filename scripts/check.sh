#!/usr/bin/env bash
# The test command (what CI runs, .ci/run): installs the dependencies, then, from a copy of the
# tree with no shared/ folder beside it (a user's clone has none, so no test may reach for one):
#   1. the default build (GCC, every optional part asked for explicitly, the library with
#      warnings as errors) and every test, then smoke runs of the benchmarks and the report tool;
#   2. a configure that finds no optional package: the library alone builds and installs, and a
#      consumer project builds against the install and runs;
#   3. a shared-library build (BUILD_SHARED_LIBS=ON) with its tests, internal ones included;
#   4. the library built with clang, warnings as errors;
#   5. the robustness checks (scripts/check-robustness.sh: sanitizers, ThreadSanitizer, fuzzers).
#
# Usage: scripts/check.sh [--quick] [build-dir]
#   --quick   day-to-day: stage 1's build and tests only, in this tree (default build/quick), and a
#             syntax-only compile of the fuzz targets (they build only in stage 5).
#   build-dir default: build/check inside the copy (the copy: ${TMPDIR:-/tmp}/bsnormal-check-*/bsnormal).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc 2>/dev/null || echo 2)
quick=0
if [ "${1:-}" = "--quick" ]; then
    quick=1
    shift
fi

stage_start=$SECONDS
stage() {  # ends the previous stage with its time, names the next
    echo "== $1 (previous stage $((SECONDS - stage_start)) s, ${SECONDS} s in all)"
    stage_start=$SECONDS
}

# Every part on explicitly: a package that failed to install stops the configure instead of
# silently dropping its tests.
all_parts=(-DBSNORMAL_BUILD_TESTS=ON -DBSNORMAL_BUILD_BENCHMARKS=ON -DBSNORMAL_BUILD_TOOLS=ON
           -DBSNORMAL_BUILD_EXAMPLES=ON -DBSNORMAL_WARNINGS_AS_ERRORS=ON)

# Every Catch2 test case defined in the sources is one CTest entry (each runs with -w NoTests, so
# an entry that matches no case fails); the others are the package tests and the smoke tests of
# bsn-render and bsn-terminator.
check_test_count() {
    local defined registered
    defined=$(cd "$root" && grep -rhE '^\s*TEST_CASE\(' tests tools/tests examples/render/tests | wc -l)
    registered=$(ctest --test-dir "$1" -N | grep -E 'Test +#' | grep -cvE ': (package\.|render\.bsn-(render|terminator)\.)')
    if [ "$defined" != "$registered" ]; then
        echo "check.sh: $defined TEST_CASEs in the sources but $registered Catch2 entries in CTest" >&2
        exit 1
    fi
    echo "== $defined Catch2 test cases defined, $registered registered"
}

if ((quick)); then
    build=${1:-$root/build/quick}
    "$root/scripts/install-dependencies.sh"
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${all_parts[@]}" >/dev/null
    cmake --build "$build" -j "$jobs"
    check_test_count "$build"
    # The fuzz targets build only in stage 5 (clang, sanitizers): compiling them here, syntax
    # only, catches an internal change that breaks them.
    cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
    for target in "$root"/fuzz/*.cpp; do
        "$cxx" -std=c++20 -fsyntax-only -DBSNORMAL_STATIC_DEFINE -I"$root/include" -I"$build/include" \
            -I"$root/src" -I"$root/tools/suite" "$target"
    done
    ctest --test-dir "$build" --output-on-failure -j "$jobs" --no-tests=error
    echo "== quick check passed in ${SECONDS} s"
    exit 0
fi

# ---- The copy: what a commit of this tree holds, somewhere with no shared/ beside it ---------------
if [ -z "${BSNORMAL_CHECK_COPY:-}" ]; then
    "$root/scripts/install-dependencies.sh"
    # One copy per checkout, kept between runs so that its builds are incremental.
    copy=${TMPDIR:-/tmp}/bsnormal-check-$(printf '%s' "$root" | cksum | cut -d' ' -f1)/bsnormal
    mkdir -p "$copy"
    find "$copy" -mindepth 1 -maxdepth 1 ! -name build -exec rm -rf {} +
    if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
        # Tracked files and new ones not ignored: what `git add -A && git commit` would hold.
        # (A tracked file deleted in the tree is left out.)
        (cd "$root" && git ls-files -z --cached --others --exclude-standard --deduplicate |
            xargs -0 sh -c 'for f; do if [ -e "$f" ] || [ -L "$f" ]; then printf "%s\0" "$f"; fi; done' sh |
            tar --null -T - -cf -) | tar -C "$copy" -xf -
    else
        tar -C "$root" --exclude=./build -cf - . | tar -C "$copy" -xf -
    fi
    if [ -e "$(dirname "$copy")/shared" ]; then
        echo "check.sh: $(dirname "$copy")/shared exists; the copy must have no shared/ beside it" >&2
        exit 1
    fi
    echo "== testing a copy of the tree at $copy (no shared/ beside it)"
    BSNORMAL_CHECK_COPY=1 exec bash "$copy/scripts/check.sh" "$@"
fi
build=${1:-$root/build/check}

stage "1. default build (GCC, every part) and every test"
# Nothing in the tree may name the folder beside the repository that users do not have (the
# pattern is built from parts so that this file does not name it either).
beside="../"'shared'
if (cd "$root" && find . -path ./build -prune -o -type f -print0 | xargs -0 grep -InF -- "$beside") >&2; then
    echo "check.sh: the files above name $beside, which a user's clone does not have" >&2
    exit 1
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${all_parts[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
# Every test folder must have registered its tests (a folder added before enable_testing() would
# be silently skipped).
for prefix in package internal tools render; do
    ctest --test-dir "$build" -N -R "^$prefix\." | grep -q "Total Tests: [1-9]" ||
        { echo "check.sh: no $prefix.* tests registered" >&2; exit 1; }
done
check_test_count "$build"
ctest --test-dir "$build" --output-on-failure -j "$jobs" --no-tests=error
"$build/benchmarks/bsnormal_benchmarks" --benchmark_filter='/faces:1000$' --benchmark_min_time=0.01 >/dev/null
"$build/benchmarks/bsnormal_scale_benchmarks" --benchmark_filter='/faces:1000/' --benchmark_min_time=0.01 >/dev/null
"$build/tools/bsn-report" --quick --out "$build/report-smoke.csv" 2>/dev/null
test "$(wc -l < "$build/report-smoke.csv")" -gt 300 || { echo "check.sh: bsn-report --quick wrote too few rows" >&2; exit 1; }
# The real assets: one mesh, few hits (header and 17 rows: Flat, then 4 regimes x 4 methods).
"$build/tools/bsn-realasset" --data "$root/data" --only spot_500 --hits 2000 --rounds 0 --out "$build/realasset-smoke.csv" 2>/dev/null
test "$(wc -l < "$build/realasset-smoke.csv")" -eq 18 || { echo "check.sh: bsn-realasset did not write 17 rows" >&2; exit 1; }

stage "2. no optional package: the library alone builds, installs and is consumed"
minimal=$build-minimal
rm -rf "$minimal"
disabled=()
for package in Catch2 benchmark OpenMesh embree TBB Threads; do
    disabled+=("-DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON")
done
cmake -S "$root" -B "$minimal/build" -DCMAKE_BUILD_TYPE=Release "${disabled[@]}" > "$minimal.log"
# Every optional part says in one line why it is skipped.
for part in "the tests" "the benchmarks" "bsn-report" "the example ray tracer bsn-render"; do
    grep -q "bsnormal: skipping $part" "$minimal.log" || { cat "$minimal.log"; echo "no skip message for $part" >&2; exit 1; }
done
# A part asked for explicitly fails the configure, naming what is missing.
if cmake -S "$root" -B "$minimal/on" -DBSNORMAL_BUILD_TESTS=ON "${disabled[@]}" > "$minimal-on.log" 2>&1 ||
    ! tr -s ' \n' '  ' < "$minimal-on.log" | grep -q "BSNORMAL_BUILD_TESTS=ON but the tests cannot be built: not found: Catch2"; then
    cat "$minimal-on.log"
    echo "check.sh: BSNORMAL_BUILD_TESTS=ON without Catch2 did not fail the configure as it should" >&2
    exit 1
fi
cmake --build "$minimal/build" -j "$jobs"
cmake --install "$minimal/build" --prefix "$minimal/prefix" >/dev/null
version=$(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$minimal/build/bsnormalConfigVersion.cmake")
cmake -S "$root/tests/package" -B "$minimal/consumer" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$minimal/prefix" -DBSNORMAL_VERSION="$version" >/dev/null
cmake --build "$minimal/consumer" -j "$jobs"
"$minimal/consumer/consumer"

stage "3. shared library (BUILD_SHARED_LIBS=ON) and its tests"
cmake -S "$root" -B "$build-shared" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
    -DBSNORMAL_BUILD_TESTS=ON -DBSNORMAL_BUILD_BENCHMARKS=OFF -DBSNORMAL_BUILD_TOOLS=ON \
    -DBSNORMAL_BUILD_EXAMPLES=OFF -DBSNORMAL_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$build-shared" -j "$jobs"
ctest --test-dir "$build-shared" --output-on-failure -j "$jobs" --no-tests=error

stage "4. the library with clang, warnings as errors"
cmake -S "$root" -B "$build-clang" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
    -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_BENCHMARKS=OFF -DBSNORMAL_BUILD_TOOLS=OFF \
    -DBSNORMAL_BUILD_EXAMPLES=OFF -DBSNORMAL_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$build-clang" -j "$jobs" --target bsnormal

stage "5. robustness: sanitizers and fuzzers"
"$root/scripts/check-robustness.sh" "$build-robustness"
stage "all checks passed"
