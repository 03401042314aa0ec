#!/usr/bin/python3
"""Preparing a multi-million-face mesh in bsn-render: writes docs/generated/large-mesh.md.

A torus (R = 1, r = 0.35) of about F faces is written as a binary PLY file to a temporary folder,
once in memory order and once with its vertices and faces in random order (files are not in
memory order); bsn-render renders each with each method, all threads, and prints per picture the
time of the normal field's build (field_s), of Embree's BVH build (bvh_s) and of tracing. Medians
of the rounds, the rounds of all methods interleaved.

Usage: scripts/large_mesh_report.py --program build/render/examples/render/bsn-render
           [--faces 4000000] [--rounds 3] [--methods flat,phong,pn,bspline,cubic]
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

import numpy as np

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINE = re.compile(r"^method=(\S+) .*?triangles=([0-9]+) field_kb=([0-9.]+) prepare_s=([0-9.]+) field_s=([0-9.]+) "
                  r"bvh_s=([0-9.]+) trace_s=([0-9.]+)", re.M)
PEAK = re.compile(r"^render_s=([0-9.]+) peak_mb=([0-9.]+)$", re.M)


def torus(faces, shuffled, seed=1):
    """Positions and triangles of a torus of about `faces` faces (2 u v), u about 2 v."""
    v = max(3, int(round((faces / 4) ** 0.5)))
    u = max(3, int(round(faces / (2 * v))))
    i, j = np.meshgrid(np.arange(u), np.arange(v), indexing="ij")
    a, b = 2 * np.pi * i / u, 2 * np.pi * j / v
    ring = 1.0 + 0.35 * np.cos(b)
    positions = np.stack([ring * np.cos(a), ring * np.sin(a), 0.35 * np.sin(b)], axis=-1).reshape(-1, 3)
    index = lambda ii, jj: (ii % u) * v + (jj % v)
    p00, p10, p01, p11 = index(i, j), index(i + 1, j), index(i, j + 1), index(i + 1, j + 1)
    triangles = np.concatenate([np.stack([p00, p10, p11], -1).reshape(-1, 3),
                                np.stack([p00, p11, p01], -1).reshape(-1, 3)])
    if shuffled:
        rng = np.random.default_rng(seed)
        order = rng.permutation(len(positions))
        rename = np.empty_like(order)
        rename[order] = np.arange(len(order))
        positions = positions[order]
        triangles = rename[triangles][rng.permutation(len(triangles))]
    return positions.astype("<f4"), triangles.astype("<u4")


def write_ply(path, positions, triangles):
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(positions)}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 f"element face {len(triangles)}\nproperty list uchar uint vertex_indices\nend_header\n").encode())
        body = np.zeros(len(triangles), dtype=[("n", "u1"), ("v", "<u4", 3)])
        body["n"], body["v"] = 3, triangles
        f.write(positions.tobytes())
        f.write(body.tobytes())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--program", required=True, help="the bsn-render executable")
    parser.add_argument("--faces", type=int, default=4000000)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--methods", default="flat,phong,pn,bspline,cubic")
    args = parser.parse_args()
    methods = args.methods.split(",")
    load = lambda: " ".join(f"{x:.2f}" for x in os.getloadavg())
    start_load = load()
    figures = {}  # (layout, method) -> list of dicts
    with tempfile.TemporaryDirectory() as folder:
        meshes = {}
        for layout in ("memory order", "shuffled"):
            positions, triangles = torus(args.faces, layout == "shuffled")
            meshes[layout] = os.path.join(folder, layout.replace(" ", "_") + ".ply")
            write_ply(meshes[layout], positions, triangles)
        for _ in range(args.rounds):
            for layout, path in meshes.items():
                for method in methods:
                    command = [args.program, "--mesh", path, "--method", method, "--size", "400x300", "--quiet",
                               "--out", os.path.join(folder, "picture.png")]
                    result = subprocess.run(command, capture_output=True, text=True)
                    if result.returncode != 0:
                        sys.exit(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
                    m, peak = LINE.search(result.stdout), PEAK.search(result.stdout)
                    figures.setdefault((layout, method), []).append({
                        "faces": int(m.group(2)), "field_kb": float(m.group(3)), "prepare": float(m.group(4)),
                        "field": float(m.group(5)), "bvh": float(m.group(6)), "trace": float(m.group(7)),
                        "peak": float(peak.group(2))})

    median = lambda rows, key: statistics.median(r[key] for r in rows)
    lines = []
    add = lines.append
    add("# Preparing a multi-million-face mesh")
    add("")
    add(f"Generated by `scripts/render-large.sh` (scripts/large_mesh_report.py, `--faces {args.faces} --rounds {args.rounds}`)"
        f" on {datetime.date.today()}. Do not edit by hand.")
    add("")
    add("A generated torus (R = 1, r = 0.35) written as a binary PLY file, in memory order and with its vertices and "
        "faces shuffled at random; `bsn-render --mesh FILE --method M --size 400x300`, every thread for the field "
        "(`Options::threads = 0`), Embree's BVH and the tracing alike. `field` is `NormalField::build` alone; `prepare` "
        "also copies and places the mesh; `bvh` is Embree's `rtcCommitScene` of the tracer's scene (the mesh and the "
        "floor). Medians of the rounds (seconds), all methods' rounds interleaved; peak: the process's resident memory.")
    add("")
    add("```")
    add(f"cpu:     {platform.processor() or platform.machine()}, {os.cpu_count()} hardware threads")
    add(f"load:    {start_load} (1, 5, 15 min) at the start, {load()} at the end")
    add("```")
    add("")
    add("| mesh | faces | method | field s | bvh s | field / bvh | prepare s | trace s | field MB | peak MB |")
    add("|---|---|---|---|---|---|---|---|---|---|")
    for (layout, method), rows in figures.items():
        field, bvh = median(rows, "field"), median(rows, "bvh")
        add(f"| torus, {layout} | {rows[0]['faces']} | {method} | {field:.3f} | {bvh:.3f} | "
            f"{field / bvh:.2f} | {median(rows, 'prepare'):.3f} | {median(rows, 'trace'):.3f} | "
            f"{rows[0]['field_kb'] / 1024:.1f} | {median(rows, 'peak'):.0f} |")
    out = os.path.join(REPOSITORY, "docs", "generated", "large-mesh.md")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
