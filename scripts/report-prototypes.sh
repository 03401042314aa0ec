#!/usr/bin/env bash
# The prototypes of docs/prototypes.md on the real assets: builds bsn-prototypes (Release), runs
# it on the 15 coarse meshes of data/realasset/ (computed angle-weighted and baked normals),
# writes docs/generated/results/prototypes.csv and docs/generated/prototypes.md (the tables that
# docs/prototypes.md quotes, with the command and commit that made them). Not part of CI.
# Usage: scripts/report-prototypes.sh [build-dir] [hits (default 100000)] [jobs (default 2)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/report}
hits=${2:-100000}
jobs=${3:-2}
out=$root/docs/generated/results

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBSNORMAL_BUILD_TOOLS=ON >/dev/null
cmake --build "$build" -j "$jobs" --target bsn-prototypes
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s)
# One process per family, $jobs at a time.
printf '%s\n' armadillo bunny fandisk spot teapot |
    xargs -P "$jobs" -I{} "$build/tools/bsn-prototypes" --data "$root/data" --hits "$hits" --only {} --out "$tmp/{}.csv"
seconds=$(($(date +%s) - start))
head -1 "$tmp/armadillo.csv" > "$out/prototypes.csv"
for f in armadillo bunny fandisk spot teapot; do tail -n +2 "$tmp/$f.csv" >> "$out/prototypes.csv"; done
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$root" diff --quiet HEAD -- src include tools 2>/dev/null || echo ' (with uncommitted changes)')"
run="scripts/report-prototypes.sh (bsn-prototypes --hits $hits), $(date -u '+%Y-%m-%d %H:%M UTC'), commit $commit, ${seconds} s on $(nproc) cores"

/usr/bin/python3 - "$out/prototypes.csv" "$root/docs/generated/prototypes.md" "$run" <<'EOF'
import csv, sys
from collections import defaultdict, OrderedDict

rows = list(csv.DictReader(open(sys.argv[1])))
run = sys.argv[3]
by = {(r['mesh'], r['regime'], r['construction']): r for r in rows}
meshes = list(OrderedDict.fromkeys(r['mesh'] for r in rows))
regimes = ['angle', 'baked']
constructions = list(OrderedDict.fromkeys(r['construction'] for r in rows))
protos = [c for c in constructions if not c.startswith('lib-')]

def f(r, k): return float(r[k])
def ratio(mesh, regime, c, key, base):
    return f(by[(mesh, regime, c)], key) / f(by[(mesh, regime, base)], key)

out = []
w = out.append
w('# Prototype measurements (generated)\n')
w(f'Made by {run}. Do not edit: rerun the script. Formulas and reading: docs/prototypes.md.\n')
w('Ratios: mean and p99 error (clean hits, degrees) over the library\'s PN on the same mesh, regime and hits; '
  'kink over the library\'s Phong. "angle": vertex normals computed by the library (angle-weighted); '
  '"baked": the *_baked.obj normals. Targets of the issue: kink <= 0.20, mean <= 0.90 (never above 1.0), p99 <= 1.0.\n')

w('## Checks\n')
w('Largest over the 15 meshes and both regimes: angle (degrees) to the vertex normal at the corners (clean of the '
  'hemisphere rule only where a vertex normal is above its face), C0 gap over the joined edges (suite::continuityJump, '
  'float barycentrics), and angle to the library\'s PN over all hits.\n')
w('The C0 gap with the hemisphere rule is large for every method, the library\'s included: where a vertex normal '
  'is below a face, the rule lifts one side only. "C0 raw" is the prototypes\' own field before the rule, in double '
  '(nine points per joined edge).\n')
w('| construction | corner max | C0 gap max (with the rule) | C0 raw max | vs library PN max |')
w('|---|---:|---:|---:|---:|')
for c in constructions:
    rs = [by[(m, g, c)] for m in meshes for g in regimes]
    raw = '-' if c.startswith('lib-') else f"{max(f(r,'c0_raw_deg') for r in rs):.2g}"
    w(f"| {c} | {max(f(r,'corner_max_deg') for r in rs):.2g} | {max(f(r,'c0_joined_deg') for r in rs):.2g} | {raw} | "
      f"{max(f(r,'vs_lib_pn_max_deg') for r in rs):.3g} |")
w('')

w('## Summary: ranges over the 15 meshes\n')
w('Each cell: lowest - highest over the meshes; "wins" counts meshes with mean <= 0.90 x PN, "<= 1" meshes with '
  'mean <= 1.00 x PN and p99 <= 1.00 x PN (at two decimals).\n')
for g in regimes:
    w(f'### {g}\n')
    w('| construction | mean / PN | p99 / PN | kink / Phong | wins (<= 0.90) | <= 1 (mean and p99) | fit residual |')
    w('|---|---|---|---|---:|---:|---:|')
    for c in constructions:
        mr = [ratio(m, g, c, 'mean_deg', 'lib-pn') for m in meshes]
        pr = [ratio(m, g, c, 'p99_deg', 'lib-pn') for m in meshes]
        kr = [ratio(m, g, c, 'kink', 'lib-phong') for m in meshes]
        res = [f(by[(m, g, c)], 'fit_residual') for m in meshes]
        wins = sum(x <= 0.90 for x in mr)
        ok = sum(round(a, 2) <= 1.0 and round(b, 2) <= 1.0 for a, b in zip(mr, pr))
        resc = f'{sum(res)/len(res):.3f}' if max(res) > 0 else '-'
        w(f'| {c} | {min(mr):.2f} - {max(mr):.2f} | {min(pr):.2f} - {max(pr):.2f} | {min(kr):.2f} - {max(kr):.2f} | '
          f'{wins}/15 | {ok}/15 | {resc} |')
    w('')

w('## Per mesh: mean / PN (kink / Phong)\n')
shown = [c for c in constructions if c not in ('lib-phong', 'lib-pn')]
for g in regimes:
    w(f'### {g}\n')
    w('| mesh | PN mean (deg) | ' + ' | '.join(shown) + ' |')
    w('|---|---:|' + '---|' * len(shown))
    for m in meshes:
        cells = [f"{ratio(m, g, c, 'mean_deg', 'lib-pn'):.2f} ({ratio(m, g, c, 'kink', 'lib-phong'):.2f})" for c in shown]
        w(f"| {m} | {f(by[(m, g, 'lib-pn')], 'mean_deg'):.2f} | " + ' | '.join(cells) + ' |')
    w('')

w('## Per mesh: p99 / PN\n')
for g in regimes:
    w(f'### {g}\n')
    w('| mesh | PN p99 (deg) | ' + ' | '.join(shown) + ' |')
    w('|---|---:|' + '---|' * len(shown))
    for m in meshes:
        cells = [f"{ratio(m, g, c, 'p99_deg', 'lib-pn'):.2f}" for c in shown]
        w(f"| {m} | {f(by[(m, g, 'lib-pn')], 'p99_deg'):.2f} | " + ' | '.join(cells) + ' |')
    w('')
open(sys.argv[2], 'w').write('\n'.join(out))
EOF
echo "wrote $root/docs/generated/prototypes.md"
