#!/usr/bin/python3
"""Proves the tests bite: plants known bugs in a copy of the tree one at a time, builds and runs
the test suite for each, and writes which tests caught it to docs/generated/planted-bugs.md.
Every planted bug must be caught (the script exits 1 otherwise). Not part of CI: about ten minutes
on 2 cores.

Usage: /usr/bin/python3 scripts/plant-bugs.py [--build DIR] [--out FILE]
"""
import argparse
import datetime
import os
import pathlib
import re
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent

# (name, file, exact text, replacement). Each replacement is what a plausible slip would write.
BUGS = [
    # Mid-edge normals (n_i + n_j) / 2 make the quadratic blend (a + b + c) times Phong's.
    ("PN returns Phong's blend", "src/build/7_face_records.cpp",
     "const glm::dvec3 mid = pnMidEdgeNormal(",
     "const glm::dvec3 mid = 0.5 * (nk + fans.normal[fans.fanOfCorner[3 * f + l]]) + 0.0 * pnMidEdgeNormal("),
    ("the weighting option is ignored", "src/build/5_vertex_normals.cpp",
     "                          VertexWeighting weighting, std::span<const glm::vec3> supplied) {",
     "                          VertexWeighting weighting, std::span<const glm::vec3> supplied) {\n"
     "    weighting = VertexWeighting::Angle;"),
    ("the skew's sign is flipped", "src/build/6_edge_details.cpp",
     "(forward ? 1.0 : -1.0) * (*di - *dj) / 12.0",
     "(forward ? 1.0 : -1.0) * (*dj - *di) / 12.0"),
    ("the crease test is off by one degree", "src/build/4_fans.cpp",
     "    return dihedral <= creaseAngleRadians;",
     "    return dihedral <= creaseAngleRadians + 3.14159265358979 / 180.0;"),
    ("the OBJ reader accepts index 0", "src/io/read_obj.cpp",
     '        if (index == 0) lines_.fail(std::string(kind) + " index 0 in face: OBJ indices start at 1");',
     "        if (index == 0 && false) lines_.fail(\"\");"),
    ("the batch path skips the last hit", "src/eval/kernels.cpp",
     "    if (i < hits.size()) out[i] = bsplineKernelAvx2(records, &field, hits[i].face, hits[i].barycentric);",
     "    (void)field;"),
]


def run(args, cwd=None, quiet=True):
    return subprocess.run(args, cwd=cwd, text=True, capture_output=quiet)


def failed_tests(build):
    """Runs every test; returns the names of those that failed."""
    result = run(["ctest", "--test-dir", str(build), "-j", str(os.cpu_count() or 2), "--no-tests=error"])
    return re.findall(r"^\s*\d+ - (.+?) \((?:Failed|SEGFAULT|Subprocess aborted|Timeout|Exception)", result.stdout, re.M)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=str(ROOT / "build" / "plant-bugs"))
    parser.add_argument("--out", default=str(ROOT / "docs" / "generated" / "planted-bugs.md"))
    args = parser.parse_args()
    work = pathlib.Path(args.build)
    source, build = work / "src", work / "build"
    if source.exists():
        shutil.rmtree(source)
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout.split(b"\0")
    for name in filter(None, files):
        target = source / name.decode()
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name.decode(), target)
    configure = ["cmake", "-S", str(source), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                 "-DBSNORMAL_BUILD_TESTS=ON", "-DBSNORMAL_BUILD_TOOLS=ON", "-DBSNORMAL_BUILD_EXAMPLES=ON",
                 "-DBSNORMAL_BUILD_BENCHMARKS=OFF"]
    jobs = str(os.cpu_count() or 2)
    if run(configure).returncode or run(["cmake", "--build", str(build), "-j", jobs]).returncode:
        sys.exit("plant-bugs: the unchanged tree does not build")
    baseline = failed_tests(build)
    if baseline:
        sys.exit("plant-bugs: the unchanged tree fails " + ", ".join(baseline))

    rows, missed = [], []
    for name, path, text, replacement in BUGS:
        file = source / path
        original = file.read_text()
        if original.count(text) != 1:
            sys.exit(f"plant-bugs: '{name}': the text to change is not once in {path}")
        file.write_text(original.replace(text, replacement))
        try:
            built = run(["cmake", "--build", str(build), "-j", jobs]).returncode == 0
            caught = failed_tests(build) if built else ["(the build fails)"]
        finally:
            file.write_text(original)
        print(f"{name}: {len(caught)} tests caught it", flush=True)
        rows.append((name, path, caught))
        if not caught:
            missed.append(name)
    run(["cmake", "--build", str(build), "-j", jobs])  # back to the unchanged tree

    commit = run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT).stdout.strip()
    if run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT).stdout.strip():
        commit += " with uncommitted changes"
    lines = [
        "# Planted bugs: do the tests catch them?",
        "",
        f"Generated by `/usr/bin/python3 scripts/plant-bugs.py` at commit {commit} "
        f"({datetime.date.today().isoformat()}): each bug is planted alone in a copy of the tree, which is "
        "built and tested with `ctest`; the table lists the tests that failed.",
        "",
        "| planted bug | file | caught by |",
        "|---|---|---|",
    ]
    for name, path, caught in rows:
        shown = "; ".join(caught[:6]) + (f"; and {len(caught) - 6} more" if len(caught) > 6 else "")
        lines.append(f"| {name} | `{path}` | {len(caught)} test{"s" if len(caught) != 1 else ""}: {shown} |" if caught else f"| {name} | `{path}` | **none** |")
    lines += ["", "Every planted bug is caught." if not missed else "Not caught: " + ", ".join(missed) + "."]
    pathlib.Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    pathlib.Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    sys.exit(1 if missed else 0)


if __name__ == "__main__":
    main()
