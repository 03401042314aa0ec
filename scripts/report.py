#!/usr/bin/python3
"""Turns the suite's CSV (bsn-report) and Google Benchmark's JSON into docs/generated/results.md and
the speed-against-error plot (docs/generated/results/speed_vs_error.png). Run by scripts/report.sh,
which says how the inputs were made; the notes under "Misses" come from docs/results-notes.md.

Usage: /usr/bin/python3 scripts/report.py SUITE.csv BENCHMARKS.json MACHINE.txt OUT_DIR [REALASSET.csv]
(Debian's Python, which has matplotlib; OUT_DIR is docs/generated: the page goes to OUT_DIR/results.md,
the plot to OUT_DIR/results/, where the page's links expect the raw figures too.) REALASSET.csv, from
bsn-realasset, adds the real-asset section; the file REALASSET-run.txt beside it (realasset-run.txt for
realasset.csv), written by the script that ran it, says how it was made. Its rows whose `set` is
`holdout` (data/holdout/) get a section of their own, after the real assets'.
"""

import csv
import json
import math
import re
import statistics
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

EXACT = 1e-4  # degrees: below this a mean error is float rounding, not method error
METHODS = ["flat", "phong", "bspline", "pn", "cubic", "loop1", "loop2"]
LABEL = {"flat": "Flat", "phong": "Phong", "bspline": "BSpline", "pn": "PN", "cubic": "Cubic",
         "loop1": "Loop x1 + Phong", "loop2": "Loop x2 + Phong"}
COLORS = {"flat": "#888888", "phong": "#1f77b4", "bspline": "#d62728", "pn": "#2ca02c", "cubic": "#ff7f0e",
          "loop1": "#9467bd",
          "loop2": "#8c564b"}
REGIMES = ["exact", "uniform", "area", "angle"]
WEIGHTINGS = ["uniform", "area", "angle"]
DEFAULT = "angle"  # Options::weighting's default: the measurements below are why
DEFAULT_METHOD = "cubic"  # Options::method's default (docs/method.md, section 10)
# (surface, B-spline's mean error limit as a multiple of Phong's, whether its kink is a target too)
ERROR_TARGETS = [("torus 48x12", 0.75, True), ("torus 24x8", 0.75, True), ("ellipsoid", 0.75, True),
                 ("UV sphere", 1.0, False), ("icosphere", 1.0, False), ("cylinder", 1.0, False)]
# The methods the benchmarks time, by the names their runs carry (kMethods in
# benchmarks/benchmark_meshes.hpp): "BM_Evaluate/BSpline/coherent:1/faces:50000".
BENCH_NAME = {"flat": "Flat", "phong": "Phong", "bspline": "BSpline", "pn": "PN", "cubic": "Cubic"}
EVALUATE_SIZES = [1000, 10000, 50000, 100000, 1000000]
BUILD_SIZES = [1000, 10000, 100000, 1000000, 4000000]
PLOT = "results/speed_vs_error.png"  # relative to OUT_DIR, as the page links it
NOTES = Path(__file__).resolve().parent.parent / "docs" / "results-notes.md"


def load_suite(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            for k in ("mean_deg", "p95_deg", "max_deg", "c0_deg", "spread_deg", "kink", "truth_kink",
                      "ns_per_eval", "build_ns_per_face", "bytes_per_face"):
                r[k] = float(r[k])
            r["level"], r["faces"], r["hits"] = int(r["level"]), int(r["faces"]), int(r["hits"])
            r["irregular"] = r["irregular"] == "1"
            rows.append(r)
    return rows


def pick(rows, family, level, regime, method):
    for r in rows:
        if r["family"] == family and r["level"] == level and r["method"] == method and \
                (r["regime"] == regime or (method == "flat" and r["regime"] == "any")):
            return r
    return None


def families(rows, irregular=None):
    seen = []
    for r in rows:
        if r["family"] not in seen and (irregular is None or r["irregular"] == irregular):
            seen.append(r["family"])
    return seen


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if x == 0:
        return "0"
    if abs(x) < 10 ** -digits:
        return f"{x:.1e}"
    return f"{x:.{digits}f}"


def ratio(a, b):
    """a / b for errors: 'exact' when both are float rounding."""
    if a is None or b is None:
        return None, "-"
    if a < EXACT and b < EXACT:
        return 1.0, "exact (both < 1e-4°)"
    if b < EXACT:
        return math.inf, f"{fmt(a)}° vs exact"
    return a / b, f"{a / b:.2f}x"


def load_benchmarks(path):
    """The median of each run's repetitions, by run name."""
    with open(path) as f:
        data = json.load(f)
    medians = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        medians[b["run_name"]] = b
    return medians


def run_name(benchmark, method=None, **args):
    """A run's name as benchmarks/*.cpp register it, e.g. BM_Evaluate/BSpline/coherent:1/faces:50000
    (method None for BM_InlinePhong, which has none)."""
    parts = [benchmark] + ([BENCH_NAME[method]] if method else []) + [f"{k}:{v}" for k, v in args.items()]
    return "/".join(parts)


def bench(medians, name):
    """Nanoseconds per evaluation (or per face for builds): the counters are inverted rates, which
    Google Benchmark stores in seconds per item."""
    b = medians.get(name)
    if b is None:
        return None
    value = b.get("ns_per_eval", b.get("ns_per_face"))
    return None if value is None else value * 1e9


def read_notes(path):
    """The hand-kept notes pasted under "Misses", less the leading HTML comment that says where they go."""
    if not path.exists():
        return None
    return re.sub(r"\A\s*<!--.*?-->", "", path.read_text(), flags=re.S).strip()


# ---- Sections of the page: each returns its lines (and the misses it found) ---------------------

def header_section(rows, machine):
    hits = max(r["hits"] for r in rows)
    return [
        "# Speed against error: results",
        "",
        "Generated by `scripts/report.sh` (the suite `bsn-report`, the benchmarks `bsnormal_benchmarks`, then",
        "`scripts/report.py`); do not edit by hand. Raw figures: [results/suite.csv](results/suite.csv),",
        "[results/benchmarks.json](results/benchmarks.json). Definitions: [evaluation.md](../evaluation.md);",
        "the method: [method.md](../method.md).",
        "",
        "## Machine and run",
        "",
        "```",
        machine,
        "```",
        "",
        f"Suite: {hits} hits per case, uniform by area over the smooth part, seeded; truth = the normal of the",
        "closest point of the analytic surface. Errors in degrees. Kink: mean over smooth edges of the jump of the",
        "cross-edge derivative of the normal (radians per unit length); `truth` is the analytic normal's own",
        "value on the same flat mesh. Timings: medians of repeated runs on a shared 2-core machine; ratios are",
        "between figures measured in the same run.",
        "",
    ]


class Targets:
    """The rows of the targets table and the misses among them."""

    def __init__(self):
        self.lines, self.misses = [], []

    def row(self, label, measured, met, miss):
        """One row; a missed target also goes to the misses, as `miss` says."""
        if not met:
            self.misses.append(miss)
        self.lines.append(f"| {label} | {measured} | {'yes' if met else '**no**'} |")

    def speed(self, medians, label, ours, theirs, limit):
        """A row comparing two benchmark runs: ours / theirs <= limit."""
        a, b = bench(medians, ours), bench(medians, theirs)
        if a is None or b is None:
            self.lines.append(f"| {label} | not measured | - |")
            return
        self.row(f"{label} <= {limit:.1f}x", f"{a / b:.3f}x ({a:.2f} ns vs {b:.2f} ns)", a / b <= limit,
                 f"{label} <= {limit:.1f}x: {a / b:.2f}x, over by {100 * (a / b / limit - 1):.0f}%")


def targets_section(rows, medians):
    """The B-spline method's targets: error and kink against Phong, speed, memory."""
    t = Targets()
    for family, limit, kink in ERROR_TARGETS:
        b, p = pick(rows, family, 0, DEFAULT, "bspline"), pick(rows, family, 0, DEFAULT, "phong")
        if b is None or p is None:
            continue
        value, text = ratio(b["mean_deg"], p["mean_deg"])
        label = f"mean error <= {limit:.2f}x Phong's, {family}"
        t.row(label, f"{text} ({fmt(b['mean_deg'])}° vs {fmt(p['mean_deg'])}°)",
              value is not None and value <= limit, f"{label}: {text}")
        if kink:
            value, text = b["kink"] / p["kink"], f"{b['kink'] / p['kink']:.2f}x"
            label = f"kink <= 0.50x Phong's, {family}"
            t.row(label, f"{text} ({fmt(b['kink'])} vs {fmt(p['kink'])})", value <= 0.5, f"{label}: {text}")

    def evaluate(benchmark, method, coherent, faces):
        return run_name(benchmark, method, coherent=coherent, faces=faces)

    bs_coh, bs_rnd = evaluate("BM_Evaluate", "bspline", 1, 50000), evaluate("BM_Evaluate", "bspline", 0, 1000000)
    inline_coh = evaluate("BM_InlinePhong", None, 1, 50000)
    t.speed(medians, "evaluateNormal vs inline Phong, coherent hits, 50K faces", bs_coh, inline_coh, 2.0)
    t.speed(medians, "evaluateNormal vs the library's Phong, coherent hits, 50K faces", bs_coh,
            evaluate("BM_Evaluate", "phong", 1, 50000), 2.0)
    t.speed(medians, "evaluateNormal vs inline Phong, random hits, 1M faces", bs_rnd,
            evaluate("BM_InlinePhong", None, 0, 1000000), 2.5)
    t.speed(medians, "evaluateNormal vs the library's Phong, random hits, 1M faces", bs_rnd,
            evaluate("BM_Evaluate", "phong", 0, 1000000), 2.5)
    t.speed(medians, "evaluateNormals (batch) vs scalar inline Phong, coherent hits, 50K faces",
            evaluate("BM_EvaluateBatch", "bspline", 1, 50000), inline_coh, 1.0)
    bpf = [r["bytes_per_face"] for r in rows if r["method"] == "bspline" and r["regime"] == DEFAULT]
    t.row("memoryBytes() <= 64 per face (every surface)", f"{min(bpf):.1f} to {max(bpf):.1f}", max(bpf) <= 64.0,
          f"memoryBytes() <= 64 per face: up to {max(bpf):.1f}")
    lines = [
        f"## Targets for the B-spline method (default weighting: {DEFAULT})",
        "",
        "| target | measured | met |",
        "|---|---|---|",
        *t.lines,
        "",
        "All targets met." if not t.misses else "Targets marked **no** are missed; see \"Misses\" at the end.",
        "",
    ]
    return lines, t.misses


def weighting_section(rows):
    """Mean error per weighting, and whether the default is the most accurate on irregular meshes."""
    lines = [
        "## Choice of the default weighting",
        "",
        "Mean error (degrees) with each weighting, Phong / BSpline / Cubic (the default method), at the paper's",
        "resolution. The irregular",
        "meshes (vertices jittered, diagonals random) stand for real assets; the regular UV grids flatter uniform",
        "averaging because every vertex sees the same symmetric fan.",
        "",
        "| surface | uniform | area | angle |",
        "|---|---|---|---|",
    ]
    misses = []
    w = lines.append
    for family in families(rows):
        cells = []
        for regime in WEIGHTINGS:
            p, b = pick(rows, family, 0, regime, "phong"), pick(rows, family, 0, regime, "bspline")
            c = pick(rows, family, 0, regime, DEFAULT_METHOD)
            cells.append(f"{fmt(p['mean_deg'])} / {fmt(b['mean_deg'])} / {fmt(c['mean_deg'])}" if p and b and c else "-")
        w(f"| {family} | " + " | ".join(cells) + " |")
    w("")
    irregular = families(rows, True)
    if irregular:
        sums = {reg: sum(pick(rows, f, 0, reg, DEFAULT_METHOD)["mean_deg"] for f in irregular) for reg in WEIGHTINGS}
        best = min(sums, key=sums.get)
        w(f"On the irregular meshes the default method's ({DEFAULT_METHOD}) summed mean error is " +
          ", ".join(f"{reg} {sums[reg]:.2f}°" for reg in sums) + f": {best} weighting is the most accurate there.")
        cylinder = {reg: pick(rows, "cylinder", 0, reg, DEFAULT_METHOD) for reg in ("uniform", "angle")}
        if all(cylinder.values()) and cylinder["angle"]["mean_deg"] < EXACT <= cylinder["uniform"]["mean_deg"]:
            w("Angle weighting is also exact on the cylinder, where uniform weighting tilts the boundary normals.")
        if best == DEFAULT:
            w(f"The default is therefore `VertexWeighting::{DEFAULT.capitalize()}` (Thürmer and Wüthrich 1998).")
        else:
            w(f"The default, `VertexWeighting::{DEFAULT.capitalize()}`, is not the most accurate in this run.")
            misses.append(f"default weighting: {DEFAULT} is not the most accurate on the irregular meshes"
                          f" ({best} {sums[best]:.2f}° against {sums[DEFAULT]:.2f}°)")
    w("")
    return lines, misses


def surface_table(rows, family):
    """One surface's table: every regime and method, with ratios to Phong."""
    base = next(r for r in rows if r["family"] == family and r["level"] == 0)
    lines = [
        "",
        f"### {base['surface']} ({base['faces']} faces, truth kink {fmt(base['truth_kink'])})",
        "",
        "| regime | method | mean | p95 | max | C0 | spread | kink | ratio to Phong (mean / kink) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    # Flat ignores vertex normals: one row, compared with the default regime's Phong.
    for regime in ["any"] + REGIMES:
        p = pick(rows, family, 0, DEFAULT if regime == "any" else regime, "phong")
        for method in (["flat"] if regime == "any" else METHODS[1:]):
            r = pick(rows, family, 0, regime, method)
            if r is None:
                continue
            rt = ratio(r["mean_deg"], p["mean_deg"])[1] if p else "-"
            kr = f"{r['kink'] / p['kink']:.2f}x" if p and p["kink"] > 1e-9 else "-"
            lines.append(f"| {regime} | {LABEL[method]} | {fmt(r['mean_deg'])} | {fmt(r['p95_deg'])} | "
                         f"{fmt(r['max_deg'])} | {fmt(r['c0_deg'], 4)} | {fmt(r['spread_deg'], 4)} | {fmt(r['kink'])} | "
                         f"{rt} / {kr} |")
    return lines


def accuracy_section(rows):
    lines = [
        "## Accuracy and smoothness per surface",
        "",
        "Paper resolution. C0: largest jump across smooth edges (degrees); spread: largest disagreement at a",
        "vertex (degrees); kink as above (Flat's is zero: its normal is constant inside each face and jumps at",
        "edges instead; the Loop rows are measured on the finer mesh, whose edges are shorter).",
    ]
    for family in families(rows):
        lines += surface_table(rows, family)
    return lines + [""]


def convergence_section(rows):
    lines = [
        "## Convergence order",
        "",
        "`log2(mean error at the paper's resolution / mean error at twice the resolution)`: 2 means the error",
        "falls by 4 when the edges halve. `-`: exact (below 1e-4°) at one of the resolutions, where an order means",
        "nothing (the icosphere's symmetric level-1 mesh gets exact normals from every weighting, its level 2 does not).",
        "",
        "| surface | regime | " + " | ".join(LABEL[m] for m in METHODS) + " |",
        "|---|---|" + "---|" * len(METHODS),
    ]
    for family in families(rows):
        for regime in ("exact", DEFAULT):
            cells = []
            for method in METHODS:
                a, b = pick(rows, family, 0, regime, method), pick(rows, family, 1, regime, method)
                if a is None or b is None or a["mean_deg"] < EXACT or b["mean_deg"] < EXACT:
                    cells.append("-")
                else:
                    cells.append(f"{math.log2(a['mean_deg'] / b['mean_deg']):.2f}")
            lines.append(f"| {family} | {regime} | " + " | ".join(cells) + " |")
    return lines + [""]


def cost_section(rows):
    lines = [
        "## Cost per method (suite meshes)",
        "",
        "Medians over the suite's surfaces at the paper's resolution (small meshes: evaluation is compute-bound",
        "here; the benchmarks below cover large meshes). Loop rows: evaluation is Phong on the finer mesh; build",
        "time includes the subdivision; memory includes the finer mesh's positions and triangles, which a",
        "renderer must hold to trace it, per coarse face.",
        "",
        "| method | ns per evaluation | build ns per face | bytes per face |",
        "|---|---|---|---|",
    ]
    for method in METHODS:
        rs = [r for r in rows if r["method"] == method and r["level"] == 0 and r["regime"] in (DEFAULT, "any")]
        if not rs:
            continue
        lines.append(f"| {LABEL[method]} | {statistics.median(r['ns_per_eval'] for r in rs):.2f} | "
                     f"{statistics.median(r['build_ns_per_face'] for r in rs):.0f} | "
                     f"{statistics.median(r['bytes_per_face'] for r in rs):.1f} |")
    return lines + [""]


def benchmarks_section(medians):
    """Google Benchmark's figures: evaluation by hit order and mesh size, then build time."""
    lines = [
        "## Benchmarks (Google Benchmark)",
        "",
        "Nanoseconds per evaluation (median of the repetitions), tori of 1K to 1M faces. Random: hits spread over",
        "all faces in random order (memory-bound on large meshes); coherent: the same hits sorted by face, as a",
        "screen-space sweep meets them (compute-bound). Inline Phong: indexed vertex normals blended and",
        "normalized in the benchmark loop itself, compiled like the user's code.",
        "",
    ]
    w = lines.append
    entries = [(f"evaluateNormal {LABEL[m]}", "BM_Evaluate", m) for m in BENCH_NAME]
    entries.append(("evaluateNormals BSpline (batch)", "BM_EvaluateBatch", "bspline"))
    entries.append(("inline Phong", "BM_InlinePhong", None))
    for coherent in (1, 0):
        w(f"**{'Coherent' if coherent else 'Random'} hits**")
        w("")
        w("| evaluator | " + " | ".join(f"{s // 1000}K" for s in EVALUATE_SIZES) + " |")
        w("|---|" + "---|" * len(EVALUATE_SIZES))
        for label, benchmark, method in entries:
            cells = [fmt(bench(medians, run_name(benchmark, method, coherent=coherent, faces=s)), 2)
                     for s in EVALUATE_SIZES]
            w(f"| {label} | " + " | ".join(cells) + " |")
        w("")
    w("**Derivatives**: `evaluateNormalDerivatives` (the normal and its d/du, d/dv), per hit and in a batch,")
    w("beside `evaluateNormal`, ns per hit; ratio: per-hit derivatives / evaluateNormal")
    w("")
    w("| method | coherent 50K: normal | derivatives | batch | ratio | random 1M: normal | derivatives | batch | ratio |")
    w("|---|---|---|---|---|---|---|---|---|")
    for m in BENCH_NAME:
        cells = []
        for coherent, faces in ((1, 50000), (0, 1000000)):
            normal = bench(medians, run_name("BM_Evaluate", m, coherent=coherent, faces=faces))
            derivatives = bench(medians, run_name("BM_EvaluateDerivatives", m, coherent=coherent, faces=faces))
            batch = bench(medians, run_name("BM_EvaluateDerivativesBatch", m, coherent=coherent, faces=faces))
            cells += [fmt(normal, 2), fmt(derivatives, 2), fmt(batch, 2),
                      f"{derivatives / normal:.2f}x" if normal and derivatives else "-"]
        w(f"| {LABEL[m]} | " + " | ".join(cells) + " |")
    w("")
    w("**Build time per face** (ns; flat in the number of faces means linear time)")
    w("")
    w("| method | " + " | ".join(f"{s // 1000}K" for s in BUILD_SIZES) + " |")
    w("|---|" + "---|" * len(BUILD_SIZES))
    for m in BENCH_NAME:
        cells = [fmt(bench(medians, run_name("BM_Build", m, faces=s)), 0) for s in BUILD_SIZES]
        w(f"| {LABEL[m]} | " + " | ".join(cells) + " |")
    return lines + [""]


def plot_speed_against_error(rows, path):
    """One panel per surface: ns per evaluation against mean error, default weighting."""
    plot_families = families(rows)
    cols = 3
    rows_n = math.ceil(len(plot_families) / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(4.2 * cols, 3.4 * rows_n), squeeze=False)
    for ax, family in zip(axes.flat, plot_families):
        values = []
        for method in METHODS:
            r = pick(rows, family, 0, DEFAULT, method)
            if r is None:
                continue
            values.append(max(r["mean_deg"], 1e-5))
            ax.scatter(r["ns_per_eval"], values[-1], color=COLORS[method], s=40, label=LABEL[method], zorder=3)
        if values and max(values) < 3 * min(values):  # all alike (the cone): show a readable range
            ax.set_ylim(min(values) / 3, max(values) * 3)
        name = next(r["surface"] for r in rows if r["family"] == family and r["level"] == 0)
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("ns per evaluation")
        ax.set_ylabel("mean error (degrees)")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[len(plot_families):]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(METHODS), frameon=False)
    fig.suptitle("Speed against error, angle-weighted vertex normals (lower left is better)")
    fig.tight_layout(rect=(0, 0.05, 1, 0.97))
    fig.savefig(path, dpi=110)


def plot_section():
    return [
        "## Speed against error",
        "",
        f"![speed against error]({PLOT})",
        "",
        "Each panel: one surface at the paper's resolution, angle-weighted normals; x: ns per evaluation on the",
        "suite's mesh, y: mean error (log scale; exact results drawn at 1e-5). Loop subdivision's evaluation is",
        "Phong's on a finer mesh, so its cost shows in build time and memory (table above) and in tracing the",
        "finer mesh ([paper tables](paper/tables.md)), not here. On the cone, whose side faces share no edge",
        "(its apex is a crease), every vertex-normal method reduces to the same per-face blend.",
        "",
    ]


def misses_section(misses, notes):
    """Every missed target, then the hand-kept notes on why (only when something is missed)."""
    lines = ["## Misses", ""]
    if not misses:
        lines.append("None in this run.")
    else:
        lines += ["Missed in this run, by how much:", ""]
        lines += [f"- {m}" for m in misses]
        if notes is not None:
            lines += ["", notes]
    return lines + [""]


# ---- Real assets (bsn-realasset's CSV) ----------------------------------------------------------

REAL_METHODS = ["flat", "phong", "pn", "bspline", "cubic"]
REAL_REGIMES = ["any", "uniform", "area", "angle", "baked"]
# data/realasset/README.md, "Figures measured outside this repository" (commit dc705f9): ranges over
# the 15 coarse meshes of PN/Phong, BSpline/Phong and BSpline/PN mean error and BSpline/Phong kink.
DC705F9 = {"angle": ((0.56, 0.78), (0.61, 0.91), (1.00, 1.25), (0.87, 1.50)),
           "baked": ((0.52, 0.75), (0.75, 1.08), (1.21, 1.60), (0.85, 1.24))}


def load_real(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            for k in ("crease_deg", "mean_deg", "p95_deg", "p99_deg", "max_deg", "kink", "truth_kink", "c0_joined_deg",
                      "unjoined_share", "ns_per_hit", "frame_residual", "bytes_per_face", "kink_joined", "kink_fine"):
                r[k] = float(r[k]) if r.get(k) not in (None, "") else float("nan")
            for k in ("faces", "hits", "clean", "far_side", "near_crease"):
                r[k] = int(r[k])
            r["set"] = r.get("set") or "realasset"
            rows.append(r)
    return rows


def real_pick(rows, mesh, regime, method):
    for r in rows:
        if r["mesh"] == mesh and r["method"] == method and (r["regime"] == regime or
                                                            (method == "flat" and r["regime"] == "any")):
            return r
    return None


def real_ratios(rows, mesh, regime):
    """PN/Phong, BSpline/Phong, BSpline/PN mean error; BSpline/Phong, PN/Phong, BSpline/PN kink."""
    p, n, b = (real_pick(rows, mesh, regime, m) for m in ("phong", "pn", "bspline"))
    if not (p and n and b):
        return None
    return (n["mean_deg"] / p["mean_deg"], b["mean_deg"] / p["mean_deg"], b["mean_deg"] / n["mean_deg"],
            b["kink"] / p["kink"], n["kink"] / p["kink"], b["kink"] / n["kink"])


def cubic_targets(rows, meshes):
    """Method::Cubic against the real-asset issue's targets: mean <= 0.90 x PN (never above 1.0),
    p99 <= PN's, kink <= 0.20 x Phong's."""
    lines = ["", "### Method::Cubic against the targets", "",
             "Ranges over the meshes of Cubic / PN (mean error, p99) and Cubic / Phong (kink), and on how many meshes",
             "each target holds (mean <= 0.90 x PN; mean <= 1.00 x PN; p99 <= PN's; kink <= 0.20 x Phong's). Apart from",
             "the target, the kink two other ways: over the smooth edges the fields join (both the same edges), without",
             "those the fold rule cut (docs/method.md, section 2, \"Folds\"), where the field is not continuous; and over",
             "every smooth edge with a quarter of the difference step (docs/evaluation.md, 2.5, \"The step\"): where a",
             "field's derivative is continuous across an edge, most of its kink at the full step is the difference's own",
             "error, of the order of the step squared, while a jump of the derivative (Phong's) stays.", "",
             "| vertex normals | mean / PN | p99 / PN | kink / Phong | mean <= 0.90 | mean <= 1.00 | p99 <= PN | kink <= 0.20 "
             "| joined edges: kink / Phong | kink <= 0.20 | quarter step: kink / Phong | kink <= 0.20 |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for regime, label in (("angle", "computed (angle)"), ("baked", "baked")):
        x = []
        for m in meshes:
            p, n, c = (real_pick(rows, m, regime, k) for k in ("phong", "pn", "cubic"))
            if p and n and c:
                x.append((c["mean_deg"] / n["mean_deg"], c["p99_deg"] / n["p99_deg"], c["kink"] / p["kink"],
                          c["kink_joined"] / p["kink_joined"], c["kink_fine"] / p["kink_fine"]))
        if not x:
            continue
        count = lambda test: f"{sum(1 for v in x if test(v))}/{len(x)}"  # noqa: E731
        lines.append(f"| {label} | {span([v[0] for v in x])} | {span([v[1] for v in x])} | {span([v[2] for v in x])} | "
                     f"{count(lambda v: v[0] <= 0.90)} | {count(lambda v: v[0] <= 1.0)} | {count(lambda v: v[1] <= 1.0)} | "
                     f"{count(lambda v: v[2] <= 0.20)} | {span([v[3] for v in x])} | {count(lambda v: v[3] <= 0.20)} | "
                     f"{span([v[4] for v in x])} | {count(lambda v: v[4] <= 0.20)} |")
    return lines


FRONT_PLOT = "results/realasset_front.png"  # relative to OUT_DIR
FRONT_AXES = ("mean_deg", "kink", "ns_per_hit", "bytes_per_face")


def real_front(rows, mesh, regime):
    """The methods on the front for one mesh and regime: those that no other method matches or beats
    on all of mean error, kink, ns per hit and bytes per face (the issue's definition). Returns
    ({method: row}, [front methods])."""
    got = {m: real_pick(rows, mesh, regime, m) for m in REAL_METHODS}
    got = {m: r for m, r in got.items() if r is not None and not math.isnan(r["bytes_per_face"])}
    front = [m for m, r in got.items()
             if not any(o != m and all(q[k] <= r[k] for k in FRONT_AXES) for o, q in got.items())]
    return got, front


def plot_real_front(rows, meshes, path):
    """Mean error / PN's against kink / Phong's, one point per mesh and method, both regimes."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), squeeze=False)
    for ax, (regime, label) in zip(axes.flat, (("angle", "computed (angle-weighted) normals"), ("baked", "baked normals"))):
        for method in REAL_METHODS[1:]:  # not Flat: its kink is 0 by construction (see front_section)
            xs, ys, ns, bytes_ = [], [], [], []
            for mesh in meshes:
                got, _ = real_front(rows, mesh, regime)
                if method in got and "pn" in got and "phong" in got:
                    xs.append(got[method]["mean_deg"] / got["pn"]["mean_deg"])
                    ys.append(got[method]["kink"] / got["phong"]["kink"])
                    ns.append(got[method]["ns_per_hit"])
                    bytes_.append(got[method]["bytes_per_face"])
            if xs:
                ax.scatter(xs, ys, color=COLORS[method], s=22, zorder=3,
                           label=f"{LABEL[method]}: {statistics.median(ns):.1f} ns/hit, {statistics.median(bytes_):.0f} B/face")
        ax.axvline(0.90, color="#444444", lw=0.8, ls="--")
        ax.axhline(0.20, color="#444444", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("mean error / PN's (same normals)")
        ax.set_ylabel("kink / Phong's")
        ax.set_title(label, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Real assets: error against smoothness per mesh; dashed: the targets (0.90 x PN, 0.20 x Phong)")
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(path, dpi=110)


def front_section(rows, meshes):
    lines = ["", "### The front: error, smoothness, cost and size together", "",
             f"![error against kink]({FRONT_PLOT})", "",
             "Each point: one coarse mesh and method (clean hits); the legend gives the medians over the meshes of",
             "evaluateNormal's ns per hit (measured by bsn-realasset on the mesh, a shared machine) and of the field's",
             "bytes per face (`memoryBytes()` / faces). Per mesh and regime, a method is on the *front* when no other",
             "method matches or beats it on all four of mean error, kink, ns per hit and bytes per face. The table",
             "counts the meshes where each method is on the front. Flat is on it everywhere by that definition and is",
             "left out of the plot: its normal is constant on a face, so its kink (the jump of the derivative across",
             "an edge) is zero, while the normal itself jumps at every edge (it is the one method that is not",
             "continuous).", "",
             "| vertex normals | " + " | ".join(LABEL[m] for m in REAL_METHODS) + " |",
             "|---|" + "---|" * len(REAL_METHODS)]
    for regime, label in (("angle", "computed (angle)"), ("baked", "baked")):
        counts = {m: 0 for m in REAL_METHODS}
        total = 0
        for mesh in meshes:
            got, front = real_front(rows, mesh, regime)
            if not got:
                continue
            total += 1
            for m in front:
                counts[m] += 1
        if total:
            lines.append(f"| {label} | " + " | ".join(f"{counts[m]}/{total}" for m in REAL_METHODS) + " |")
    return lines


def span(values):
    return f"{min(values):.2f}-{max(values):.2f}"


def real_section(rows, run_text):
    meshes = []
    for r in rows:
        if r["mesh"] not in meshes:
            meshes.append(r["mesh"])
    hits = max(r["hits"] for r in rows)
    lines = [
        "## Real assets",
        "",
        f"The coarse meshes of [data/realasset](../../data/realasset/README.md) ({len(meshes)} meshes), measured against",
        "their dense originals: the truth for a hit is the dense mesh's closest point and the linear blend there of",
        "its angle-weighted vertex normals (split at dense edges sharper than 40 degrees on fandisk), as",
        "[evaluation.md, section 4](../evaluation.md#4-real-assets) defines it. Raw figures:",
        "[results/realasset.csv](results/realasset.csv). Generated by:",
        "",
        "```",
        run_text,
        "```",
        "",
        f"{hits} hits per mesh, uniform by area, seeded (seed 1), the same hits and truths for every regime and",
        "method. Errors (degrees) are over the *clean* hits only; hits whose truth is more than 90 degrees from the",
        "coarse face's normal (*far side*: the closest dense point is on another sheet) and, on fandisk, hits within",
        "0.001 of a dense crease (*near crease*) are counted apart. Crease angle 180 degrees, 40 on fandisk, for the",
        "fields and for the kink's smooth edges. Regimes: vertex normals computed from the coarse positions",
        "(`uniform`, `area`, `angle` weighting) or `baked` (the `*_baked.obj` files' normals, from the dense mesh).",
        "",
        "### Ratios, ranged over the meshes, against the figures measured at dc705f9",
        "",
        "Mean error and kink ratios on the same hits, angle-weighted computed normals (`angle`) and baked normals",
        "(`baked`); the dc705f9 rows are the ranges that data/realasset/README.md records (measured outside this",
        "repository, 200000 hits).",
        "",
        "| vertex normals | PN / Phong (mean error) | BSpline / Phong (mean error) | BSpline / PN (mean error) "
        "| BSpline / Phong (kink) | PN / Phong (kink) | BSpline / PN (kink) |",
        "|---|---|---|---|---|---|---|",
    ]
    for regime, label in (("angle", "computed (angle)"), ("baked", "baked")):
        ratios = [x for x in (real_ratios(rows, m, regime) for m in meshes) if x]
        if ratios:
            lines.append(f"| {label}, this run | " + " | ".join(span([x[i] for x in ratios]) for i in range(6)) + " |")
        old = DC705F9[regime]
        lines.append(f"| {label}, dc705f9 | " + " | ".join(f"{a:.2f}-{b:.2f}" for a, b in old) + " | - | - |")
    lines += cubic_targets(rows, meshes)
    if not all(math.isnan(r["bytes_per_face"]) for r in rows):
        lines += front_section(rows, meshes)
    lines += [
        "",
        "### Ratios per mesh",
        "",
        "| mesh | faces | PN / Phong | BSpline / Phong | BSpline / PN | BSpline / Phong kink | baked: PN / Phong "
        "| BSpline / Phong | BSpline / PN | BSpline / Phong kink |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for mesh in meshes:
        cells = []
        for regime in ("angle", "baked"):
            x = real_ratios(rows, mesh, regime)
            cells += [f"{v:.2f}" for v in (x[0], x[1], x[2], x[3])] if x else ["-"] * 4
        faces = next(r["faces"] for r in rows if r["mesh"] == mesh)
        lines.append(f"| {mesh} | {faces} | " + " | ".join(cells) + " |")
    return lines + mesh_tables(rows, meshes)


def mesh_tables(rows, meshes, title="Per mesh"):
    lines = [
        "",
        f"### {title}",
        "",
        "mean, p95, p99, max: error over the clean hits (degrees); kink as in the analytic suite (the mesh's smooth",
        "edges at the crease angle; `truth` in the heading is the dense truth's own kink on the same edges); C0: the",
        "largest gap (degrees) across edges the field joins (both faces give the same vertex normal at both ends);",
        "unjoined: the share of consistently wound manifold edges it does not join (creases, and in the baked",
        "fandisk files none: their split creases are boundaries); worst faces: the three faces (index: mean error)",
        "with the largest mean error among faces with at least 5 clean hits; ns: evaluateNormal per hit, the",
        "median of the timing rounds (a shared machine).",
    ]
    for mesh in meshes:
        base = next(r for r in rows if r["mesh"] == mesh)
        baked = real_pick(rows, mesh, "baked", "phong")
        truth = f"truth kink {fmt(base['truth_kink'])}" + (f", baked mesh {fmt(baked['truth_kink'])}"
                                                            if baked and baked["truth_kink"] != base["truth_kink"] else "")
        lines += [
            "",
            f"#### {mesh} ({base['faces']} faces; {base['clean']} clean hits, {base['far_side']} far side, "
            f"{base['near_crease']} near a crease; {truth}; frame residual {base['frame_residual']:.1e})",
            "",
            "| regime | method | mean | p95 | p99 | max | kink | C0 | unjoined | worst faces | ns |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for regime in REAL_REGIMES:
            for method in (["flat"] if regime == "any" else REAL_METHODS[1:]):
                r = next((x for x in rows if x["mesh"] == mesh and x["regime"] == regime and x["method"] == method), None)
                if r is None:
                    continue
                worst = r["worst_faces"].replace(";", ", ").replace(":", ": ")
                lines.append(f"| {regime} | {LABEL[method]} | {fmt(r['mean_deg'])} | {fmt(r['p95_deg'])} | "
                             f"{fmt(r['p99_deg'])} | {fmt(r['max_deg'])} | {fmt(r['kink'])} | {fmt(r['c0_joined_deg'], 4)} | "
                             f"{100 * r['unjoined_share']:.1f}% | {worst} | {r['ns_per_hit']:.1f} |")
    return lines + [""]


def holdout_ratios(rows, mesh, regime):
    """PN / Phong (mean, kink); BSpline and Cubic / PN (mean, p99) and / Phong (kink); Cubic / BSpline (mean)."""
    p, n, b, c = (real_pick(rows, mesh, regime, m) for m in ("phong", "pn", "bspline", "cubic"))
    if not (p and n and b and c):
        return None
    return (n["mean_deg"] / p["mean_deg"], n["kink"] / p["kink"],
            b["mean_deg"] / n["mean_deg"], b["p99_deg"] / n["p99_deg"], b["kink"] / p["kink"],
            c["mean_deg"] / n["mean_deg"], c["p99_deg"] / n["p99_deg"], c["kink"] / p["kink"],
            c["mean_deg"] / b["mean_deg"])


HOLDOUT_COLUMNS = ["PN / Phong mean", "PN / Phong kink", "BSpline / PN mean", "BSpline / PN p99",
                   "BSpline / Phong kink", "Cubic / PN mean", "Cubic / PN p99", "Cubic / Phong kink",
                   "Cubic / BSpline mean"]


def holdout_section(rows):
    meshes = list(dict.fromkeys(r["mesh"] for r in rows))
    lines = [
        "## Held-out meshes: not used to tune any method",
        "",
        f"The coarse meshes of [data/holdout](../../data/holdout/README.md) ({len(meshes)} meshes): made by the",
        "real assets' recipe (`bsn-decimate`) from the skull and from armadillo at sizes no method was tuned on,",
        "and `bunny_lowres` (another pipeline's decimation of the bunny). No constant of any method (the Cubic",
        "gates of docs/method.md, section 10, included) was chosen looking at them. Measured by the same run and",
        "the same truth, hits and set-up as the real assets above (same CSV, its `set` column `holdout`).",
        "",
        "### Ratios, ranged over the held-out meshes",
        "",
        "| vertex normals | " + " | ".join(HOLDOUT_COLUMNS) + " |",
        "|---|" + "---|" * len(HOLDOUT_COLUMNS),
    ]
    for regime, label in (("angle", "computed (angle)"), ("baked", "baked")):
        ratios = [x for x in (holdout_ratios(rows, m, regime) for m in meshes) if x]
        if ratios:
            lines.append(f"| {label} | " + " | ".join(span([x[i] for x in ratios]) for i in range(len(HOLDOUT_COLUMNS))) + " |")
    lines += cubic_targets(rows, meshes)
    lines += [
        "",
        "### Ratios per held-out mesh",
        "",
        "| mesh | faces | vertex normals | " + " | ".join(HOLDOUT_COLUMNS) + " |",
        "|---|---|---|" + "---|" * len(HOLDOUT_COLUMNS),
    ]
    for mesh in meshes:
        faces = next(r["faces"] for r in rows if r["mesh"] == mesh)
        for regime, label in (("angle", "computed (angle)"), ("baked", "baked")):
            x = holdout_ratios(rows, mesh, regime)
            if x:
                lines.append(f"| {mesh} | {faces} | {label} | " + " | ".join(f"{v:.2f}" for v in x) + " |")
    return lines + mesh_tables(rows, meshes, "Per held-out mesh")


def main():
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    suite_csv, bench_json, machine_txt, out_dir = map(Path, sys.argv[1:5])
    real = []
    if len(sys.argv) == 6:
        real_csv = Path(sys.argv[5])
        run_txt = real_csv.with_name(real_csv.stem + "-run.txt")
        all_rows = load_real(real_csv)
        real_rows = [r for r in all_rows if r["set"] != "holdout"]
        held_out = [r for r in all_rows if r["set"] == "holdout"]
        real = real_section(real_rows, run_txt.read_text().strip() if run_txt.exists() else "(not recorded)")
        if held_out:
            real += holdout_section(held_out)
    rows = load_suite(suite_csv)
    medians = load_benchmarks(bench_json)
    machine = machine_txt.read_text().strip()
    (out_dir / PLOT).parent.mkdir(parents=True, exist_ok=True)

    targets, misses = targets_section(rows, medians)
    weighting, weighting_misses = weighting_section(rows)
    misses += weighting_misses
    plot_speed_against_error(rows, out_dir / PLOT)
    if real and not all(math.isnan(r["bytes_per_face"]) for r in real_rows):
        plot_real_front(real_rows, list(dict.fromkeys(r["mesh"] for r in real_rows)), out_dir / FRONT_PLOT)
    lines = [
        *header_section(rows, machine),
        *targets,
        *weighting,
        *accuracy_section(rows),
        *convergence_section(rows),
        *cost_section(rows),
        *benchmarks_section(medians),
        *plot_section(),
        *real,
        *misses_section(misses, read_notes(NOTES)),
    ]
    (out_dir / "results.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
