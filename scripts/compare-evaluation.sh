#!/usr/bin/env bash
# Times the per-hit evaluation (or the build) of another commit beside this tree's, in one run on
# one machine: builds both versions' benchmarks (Release), runs them in alternation ROUNDS times,
# and prints the median ns per hit of each evaluation benchmark (ms per build of each BM_Build) for
# both, with their ratio. For changes that must not cost speed (docs/layout.md, "Hiding the
# internals"); e.g. scripts/compare-evaluation.sh dc705f9 5 'BM_Build/Phong/' for the build.
# Usage: scripts/compare-evaluation.sh REV [ROUNDS (default 7)] [FILTER (Google Benchmark regex)]
#        SUMMARY_ONLY=1 scripts/compare-evaluation.sh REV ROUNDS   (the table again from the last runs)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rev=${1:?usage: compare-evaluation.sh REV [ROUNDS] [FILTER]}
rounds=${2:-7}
filter=${3:-'BM_Evaluate(Batch)?/.*/(faces:50000|faces:1000000)$'}
jobs=$(nproc 2>/dev/null || echo 2)
work=$root/build/compare
old=$work/$(git -C "$root" rev-parse --short "$rev")
if [ -z "${SUMMARY_ONLY:-}" ]; then
"$root/scripts/install-dependencies.sh"

rm -rf "$old/src" && mkdir -p "$old/src"
git -C "$root" archive "$rev" | tar -x -C "$old/src"
# Options both versions know; an older one builds its suite with OpenMesh.
parts=(-DCMAKE_BUILD_TYPE=Release -DBSNORMAL_BUILD_TESTS=OFF -DBSNORMAL_BUILD_EXAMPLES=OFF -DBSNORMAL_BUILD_BENCHMARKS=ON)
cmake -S "$old/src" -B "$old/build" "${parts[@]}" >/dev/null
cmake --build "$old/build" -j "$jobs" --target bsnormal_benchmarks >/dev/null
cmake -S "$root" -B "$work/current" "${parts[@]}" -DBSNORMAL_BUILD_TOOLS=OFF >/dev/null
cmake --build "$work/current" -j "$jobs" --target bsnormal_benchmarks >/dev/null

# Commits before the benchmarks were named by method wrote the Method enum's value (method:N, in
# the order Flat, Phong, BSpline, PN): a filter naming a method matches either form.
filter=$(printf '%s' "$filter" | sed -E 's#\bFlat\b#(Flat|method:0)#g; s#\bPhong\b#(Phong|method:1)#g;
                                          s#\bBSpline\b#(BSpline|method:2)#g; s#\bPN\b#(PN|method:3)#g')
for ((r = 0; r < rounds; ++r)); do
    for side in old current; do
        program=$old/build/benchmarks/bsnormal_benchmarks
        [ "$side" = current ] && program=$work/current/benchmarks/bsnormal_benchmarks
        "$program" --benchmark_filter="$filter" --benchmark_min_time=0.2 --benchmark_format=json \
            > "$work/round$r-$side.json"
    done
done
fi

/usr/bin/python3 - "$work" "$rounds" "$rev" <<'PY'
import json, re, statistics, sys
work, rounds, rev = sys.argv[1], int(sys.argv[2]), sys.argv[3]
# Commits before the benchmarks were named by method wrote the Method enum's value instead.
old_names = ["Flat", "Phong", "BSpline", "PN"]
def normalize(name):
    return re.sub(r"method:(\d)", lambda m: old_names[int(m.group(1))], name)
times = {"old": {}, "current": {}}
UNIT = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}  # to ms
for r in range(rounds):
    for side in times:
        for b in json.load(open(f"{work}/round{r}-{side}.json"))["benchmarks"]:
            # ns_per_eval is a counter in seconds; benchmarks without it (BM_Build) give their time per
            # iteration, in ms here.
            value = b["ns_per_eval"] * 1e9 if "ns_per_eval" in b else b["real_time"] * UNIT[b["time_unit"]]
            times[side].setdefault(normalize(b["name"]), []).append(value)
# Medians, and minima: on a shared machine scattered hits can run in two modes (one about twice
# the other, in either version), and the fastest round is the cost without interference.
print(f"ns per hit (BM_Evaluate*) or ms per build (BM_Build) over {rounds} alternating rounds: median and minimum;"
      f" ratio = this tree / {rev}")
print(f"{'benchmark':52} {'median':>8} {'this':>8} {'ratio':>6}   {'min':>8} {'this':>8} {'ratio':>6}")
for name in sorted(times["current"]):
    if name not in times["old"]:
        continue
    old, new = times["old"][name], times["current"][name]
    a, b = statistics.median(old), statistics.median(new)
    c, d = min(old), min(new)
    print(f"{name:52} {a:8.1f} {b:8.1f} {b / a:6.3f}   {c:8.1f} {d:8.1f} {d / c:6.3f}")
PY
