#!/usr/bin/python3
"""Reproduces the seed paper's Tables 1-4 with bsn-render and writes docs/generated/paper/tables.md.

Table 1: render time of each method relative to Flat, per model (median of --rounds renders).
Table 2: peak resident memory relative to Flat (each render is its own process).
Tables 3 and 4: B-spline beside Loop subdivision x2, and beside Flat, as PNG per model.

Every render is one process: `bsn-render --model M (or --mesh FILE --up y) --method X --size 1024x768 --bounces 1`
(shadows from the stage's two lights, one mirror bounce), whose last stdout line is
`render_s=<s> peak_mb=<MiB>`. Within each round every model is rendered with every method, in an
order rotated from round to round, so that the ratios come from renders taken side by side and a
shared machine's drift falls on all methods alike.

Usage: scripts/paper_tables.py --program build/render/examples/render/bsn-render [--rounds 11]
                               [--meshes data/meshes]
"""

import argparse
import datetime
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(REPOSITORY, "data", "meshes")  # the default --meshes
SUZANNE = os.path.join(REPOSITORY, "examples", "render", "models", "suzanne.obj")  # not in data/meshes

# The seed paper's ten models: (title, key, how bsn-render gets it, the paper's face count, the
# paper's Table 1 and Table 2 figures for B-spline relative to plain ray tracing). The primitives
# come from the project's generators; the others are files, all y-up: in the repository's
# data/meshes (--meshes), but for Suzanne, the copy shipped with bsn-render (a full path). The
# paper's Unicorn and Skull were not found: bunny_lowres and skull_low_resolution stand in.
# Magnolia's petals are thin closed shells whose rims a crease angle keeps sharp: smoothed across
# them (180 degrees), top and bottom normals cancel to grazing ones in every method but Flat, and
# the petals show black stripes.
MODELS = [
    ("Ball", "ball", ["--model", "ball"], 960, 2.3233, 1.001),
    ("Torus", "torus", ["--model", "torus"], 1152, 2.8862, 1.000),
    ("Cone", "cone", ["--model", "cone"], 62, 1.9087, 1.0035),
    ("Icosphere", "icosphere", ["--model", "icosphere"], 80, 1.4498, 1.000),
    ("Gourd", "gourd", ["--mesh", "gourd.obj", "--up", "y"], 648, 2.1594, 1.0035),
    ("Magnolia", "magnolia", ["--mesh", "magnolia.obj", "--up", "y", "--crease", "70"], 1372, 2.1955, 1.0041),
    ("Unicorn (bunny_lowres)", "bunny_lowres", ["--mesh", "bunny_lowres.obj", "--up", "y"], 1572, 2.1318, 1.000),
    ("Monkey", "suzanne", ["--mesh", SUZANNE, "--up", "y"], 968, 3.1049, 1.000),
    ("Dolphin", "dolphins", ["--mesh", "dolphins.obj", "--up", "y"], 1692, 2.1896, 1.000),
    ("Skull (skull_low_resolution)", "skull", ["--mesh", "skull_low_resolution.obj", "--up", "y"], 7120, 2.9137, 1.000),
]
METHODS = ["flat", "phong", "bspline", "pn", "cubic", "subdiv:2"]
TITLES = {"flat": "Flat", "phong": "Phong", "bspline": "B-spline", "pn": "PN", "cubic": "Cubic",
          "subdiv:2": "Subdiv x2 + Phong"}
TIME_TARGET, MEMORY_TARGET = 1.10, 1.05  # B-spline relative to Flat (the project's issue 4)
LAST_LINE = re.compile(r"^render_s=([0-9.]+) peak_mb=([0-9.]+)$")
TRIANGLES = re.compile(r"triangles=([0-9]+)")
CPU = re.compile(r"cpu_s=([0-9.]+)")
RAYS = re.compile(r"camera_rays=([0-9]+) shadow_rays=([0-9]+) reflection_rays=([0-9]+)")


def render(program, args):
    """Runs bsn-render once; returns (render_s, peak_mb, stdout)."""
    result = subprocess.run([program, "--quiet", *args], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"bsn-render {' '.join(args)} failed ({result.returncode}):\n{result.stderr}")
    last = result.stdout.strip().splitlines()[-1]
    match = LAST_LINE.match(last)
    if not match:
        sys.exit(f"unexpected last line from bsn-render: {last!r}")
    return float(match.group(1)), float(match.group(2)), result.stdout


def source(model, meshes):
    """bsn-render's flags that pick the model: a generator, a file under `meshes`, or a file by its
    full path."""
    args = list(model[2])
    if args[0] == "--mesh" and not os.path.isabs(args[1]):
        args[1] = os.path.join(meshes, args[1])
    return args


def measure(program, meshes, rounds, size, threads, log):
    """times, cpu and memory [model][method]: lists over the rounds."""
    times = {g: {m: [] for m in METHODS} for _, g, *_ in MODELS}
    cpu = {g: {m: [] for m in METHODS} for _, g, *_ in MODELS}
    memory = {g: {m: [] for m in METHODS} for _, g, *_ in MODELS}
    triangles, rays = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "render.png")
        common = ["--size", size, "--bounces", "1", "--threads", str(threads), "--out", out]
        render(program, ["--model", "ball", "--method", "flat", *common])  # warm-up, not counted
        for r in range(rounds):
            order = METHODS[r % len(METHODS):] + METHODS[:r % len(METHODS)]
            for model in MODELS:
                generator = model[1]
                for method in order:
                    seconds, mib, stdout = render(program, [*source(model, meshes), "--method", method, *common])
                    times[generator][method].append(seconds)
                    memory[generator][method].append(mib)
                    cpu[generator][method].append(float(CPU.search(stdout).group(1)))
                    triangles[(generator, method)] = int(TRIANGLES.search(stdout).group(1))
                    rays[(generator, method)] = sum(int(n) for n in RAYS.search(stdout).groups())  # the same every round
                    print(f"round {r + 1}/{rounds} {generator:12} {method:8} render_s={seconds:.4f} peak_mb={mib:.2f}",
                          file=log, flush=True)
    return times, cpu, memory, triangles, rays


def pictures(program, meshes, out_dir, log):
    """Tables 3 and 4: per model, B-spline beside subdivision x2, and beside Flat."""
    files = {}
    for model in MODELS:
        generator = model[1]
        for table, methods in (("table3", "bspline,subdiv:2"), ("table4", "bspline,flat")):
            name = f"{table}_{generator}.png"
            render(program, [*source(model, meshes), "--compare", methods, "--size", "360x270", "--samples", "2",
                             "--out", os.path.join(out_dir, name)])
            files[(table, generator)] = name
            print(f"wrote {os.path.join(out_dir, name)}", file=log, flush=True)
    return files


def ratio_cell(value, flat):
    return f"{value / flat:.3f}x"


def ratio_cells(per_method):
    """Every method but Flat relative to Flat, as table cells."""
    return [ratio_cell(per_method[m], per_method["flat"]) for m in METHODS[1:]]


def bspline_ratio(per_method):
    """B-spline relative to Flat: what the targets are about."""
    return per_method["bspline"] / per_method["flat"]


def medians(samples):
    return {g: {m: statistics.median(v) for m, v in per.items()} for g, per in samples.items()}


def load_average():
    """The 1-minute load average: how busy the shared machine was."""
    try:
        with open("/proc/loadavg") as f:
            return f.read().split()[0]
    except OSError:
        return "unknown"


def write_tables(path, args, times, cpu, memory, triangles, rays, files, loads):
    median = medians(times)
    cpu_median = medians(cpu)
    peak = medians(memory)
    spread = {g: {m: (min(v), max(v)) for m, v in per.items()} for g, per in times.items()}
    lines = []
    add = lines.append
    add("# The seed paper's tables, reproduced with bsn-render")
    add("")
    add("Generated by `scripts/render-paper.sh` (`scripts/paper_tables.py`); do not edit by hand.")
    add("")
    add(f"- Machine: {platform.machine()}, {os.cpu_count()} hardware threads ({cpu_name()}), shared with other work;"
        f" {datetime.date.today().isoformat()}; 1-minute load average {loads[0]} before the renders and"
        f" {loads[1]} after them (2 means both cores busy with other work).")
    add(f"- Each render: `bsn-render --model M --method X --size {args.size} --bounces 1 --threads {args.threads}`"
        " (`--mesh FILE --up y` for the file models):"
        " the built-in stage (floor, two point lights with hard shadows, one mirror bounce on floor and model),"
        " one ray per pixel.")
    add("- Normals: bsnormal's defaults (vertex normals weighted by corner angle; the paper averaged the face"
        " normals uniformly) computed from the positions, also for files with normals of their own; crease angle"
        " 180 degrees (all smooth, as in the paper) except the Cone's own 60 and Magnolia's 70 (its petals are thin"
        " closed shells: smoothed across their rims, top and bottom normals cancel to grazing ones, black stripes).")
    add("- `render_s` is the wall time of preparing the geometry (subdivision, bsnormal field, Embree BVH) and"
        " tracing; `peak_mb` the process's peak resident memory (VmHWM). One process per render.")
    add(f"- {args.rounds} rounds; in each, every model with every method, the order of the methods rotated from"
        " round to round. Times are medians over the rounds, ratios are of those medians, from this one run.")
    add("- Models: the paper's Ball (UV sphere 32x16), Torus (48x12), Cone (32 segments) and Icosphere (80) from"
        f" the project's generators; Gourd, Magnolia and Dolphin from {meshes_text(args.meshes)}, Monkey (Blender's"
        " Suzanne) from `examples/render/models/suzanne.obj` (bsn-render's own copy). The paper's Unicorn and"
        " Skull were not found: the Stanford bunny at low resolution (`bunny_lowres.obj`, 3000 triangles, Stanford"
        " terms) and `skull_low_resolution.obj` (10312 triangles, CC BY 3.0, from odedstein/meshes) stand in for"
        " them, with more triangles than the paper's. Triangle counts are ours, the paper's in brackets.")
    add("")
    add("## Table 1: render time relative to Flat")
    add("")
    add(f"Target: B-spline <= {TIME_TARGET:.2f}x Flat on every model (the paper: 1.45x to 3.1x).")
    add("")
    add("| Model | Triangles | Flat (s) | " + " | ".join(TITLES[m] for m in METHODS[1:]) + " | Paper's B-spline | B-spline target |")
    add("|---|---:|---:|" + "---:|" * (len(METHODS) - 1) + "---:|---|")
    for title, g, _, faces, paper_time, _ in MODELS:
        ok = bspline_ratio(median[g]) <= TIME_TARGET
        add(f"| {title} | {triangles[(g, 'flat')]} ({faces}) | {median[g]['flat']:.3f} | " + " | ".join(ratio_cells(median[g])) +
            f" | {paper_time:.2f}x | {'met' if ok else 'MISSED'} |")
    add("")
    add("A ratio that differs from 1 by less than the spread of the times below is noise of the shared machine,"
        " not a difference between the methods: what the normals cost is small beside traversal and lighting.")
    add("")
    add("Spread of the B-spline and Flat times over the rounds (min to max, seconds):")
    add("")
    for title, g, *_ in MODELS:
        add(f"- {title}: Flat {spread[g]['flat'][0]:.3f} to {spread[g]['flat'][1]:.3f},"
            f" B-spline {spread[g]['bspline'][0]:.3f} to {spread[g]['bspline'][1]:.3f}")
    add("")
    add("The same renders' processor time (all threads, the span of `render_s`), relative to Flat: a cross-check"
        " that other work on the machine disturbs less than wall time.")
    add("")
    add("| Model | Flat (CPU s) | " + " | ".join(TITLES[m] for m in METHODS[1:]) + " |")
    add("|---|---:|" + "---:|" * (len(METHODS) - 1))
    for title, g, *_ in MODELS:
        add(f"| {title} | {cpu_median[g]['flat']:.3f} | " + " | ".join(ratio_cells(cpu_median[g])) + " |")
    add("")
    add("Rays traced (camera, shadow and reflection rays) relative to Flat: the work besides the normals that"
        " a method changes, as its normals decide which lights face a hit and where reflections go.")
    add("")
    add("| Model | Flat (rays) | " + " | ".join(TITLES[m] for m in METHODS[1:]) + " |")
    add("|---|---:|" + "---:|" * (len(METHODS) - 1))
    for title, g, *_ in MODELS:
        per_method = {m: rays[(g, m)] for m in METHODS}
        add(f"| {title} | {per_method['flat']} | " + " | ".join(ratio_cells(per_method)) + " |")
    add("")
    add("## Table 2: peak memory relative to Flat")
    add("")
    add(f"Target: B-spline <= {MEMORY_TARGET:.2f}x Flat on every model (the paper: about 100%).")
    add("")
    add("| Model | Flat (MiB) | " + " | ".join(TITLES[m] for m in METHODS[1:]) + " | Paper's B-spline | B-spline target |")
    add("|---|---:|" + "---:|" * (len(METHODS) - 1) + "---:|---|")
    for title, g, _, _, _, paper_memory in MODELS:
        ok = bspline_ratio(peak[g]) <= MEMORY_TARGET
        add(f"| {title} | {peak[g]['flat']:.1f} | " + " | ".join(ratio_cells(peak[g])) + f" | {paper_memory * 100:.2f}% |"
            f" {'met' if ok else 'MISSED'} |")
    add("")
    add("## Table 3: B-spline beside Loop subdivision x2 (then Phong)")
    add("")
    add("| Model | Triangles (coarse / subdivided) | B-spline, subdivision x2 |")
    add("|---|---|---|")
    for title, g, *_ in MODELS:
        add(f"| {title} | {triangles[(g, 'flat')]} / {triangles[(g, 'subdiv:2')]} | ![{title}]({files[('table3', g)]}) |")
    add("")
    add("## Table 4: B-spline beside Flat")
    add("")
    add("| Model | Triangles | B-spline, Flat |")
    add("|---|---|---|")
    for title, g, *_ in MODELS:
        add(f"| {title} | {triangles[(g, 'flat')]} | ![{title}]({files[('table4', g)]}) |")
    add("")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return median, peak


def meshes_text(meshes):
    """Where the file models came from, for the tables' notes."""
    if os.path.abspath(meshes) == os.path.abspath(MESHES):
        return "`data/meshes` (provenance and terms in data/README.md and data/meshes/SOURCES.md)"
    return f"`{meshes}`"


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--program", required=True, help="the bsn-render executable")
    parser.add_argument("--out", default=os.path.join(REPOSITORY, "docs", "generated", "paper"),
                        help="folder for tables.md and the PNGs (default: the repository's docs/generated/paper)")
    parser.add_argument("--meshes", default=MESHES,
                        help="folder of the paper's file models but Suzanne (default: the repository's data/meshes)")
    parser.add_argument("--rounds", type=int, default=11, help="renders per model and method, >= 5 (default: 11)")
    parser.add_argument("--size", default="1024x768", help="picture size for Tables 1 and 2 (default: 1024x768)")
    parser.add_argument("--threads", type=int, default=0, help="render threads, 0: all (default: 0)")
    args = parser.parse_args()
    if args.rounds < 5:
        parser.error("--rounds must be at least 5 (medians of >= 5 renders)")
    os.makedirs(args.out, exist_ok=True)

    load_before = load_average()
    times, cpu, memory, triangles, rays = measure(args.program, args.meshes, args.rounds, args.size, args.threads,
                                                  sys.stderr)
    loads = (load_before, load_average())
    files = pictures(args.program, args.meshes, args.out, sys.stderr)
    path = os.path.join(args.out, "tables.md")
    median, peak = write_tables(path, args, times, cpu, memory, triangles, rays, files, loads)

    print(f"wrote {path}")
    for title, g, *_ in MODELS:
        t, m = bspline_ratio(median[g]), bspline_ratio(peak[g])
        print(f"{title:10} bspline/flat time {t:.3f}x ({'met' if t <= TIME_TARGET else 'MISSED'} <= {TIME_TARGET}),"
              f" memory {m:.3f}x ({'met' if m <= MEMORY_TARGET else 'MISSED'} <= {MEMORY_TARGET})")


if __name__ == "__main__":
    main()
