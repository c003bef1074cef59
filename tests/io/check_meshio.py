#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Independent-reader check of tessera's volume-mesh writers (used by tests/io/test_meshio.cpp).

usage: check_meshio.py MESH_FILE EXPECTED_JSON

Reads MESH_FILE with meshio (Debian's python3-meshio) and compares it with EXPECTED_JSON
({"points": [[x, y, z], ...], "tetra": [[a, b, c, d], ...], "tetra_labels": [...],
  "triangle": [[a, b, c], ...], "triangle_labels": [...]}, 0-based indices): points exactly,
and the multiset of (cell, label) per cell type, where the label is meshio's "medit:ref"
(.mesh), "label" (.vtu) or "gmsh:physical" (.msh) cell data.
Exit codes: 0 match, 1 mismatch, 3 meshio missing."""
import json
import sys

try:
    import meshio
except ImportError as e:  # pragma: no cover
    print(f"check_meshio: python3-meshio is not installed ({e})")
    sys.exit(3)


def main():
    path, expected_path = sys.argv[1], sys.argv[2]
    with open(expected_path) as f:
        exp = json.load(f)
    m = meshio.read(path)
    ok = True

    pts = [list(map(float, p)) for p in m.points]
    if pts != exp["points"]:
        print(f"check_meshio: {path}: points differ ({len(pts)} read, {len(exp['points'])} expected)")
        ok = False

    if path.endswith(".mesh"):
        key = "medit:ref"
    elif path.endswith(".msh"):
        key = "gmsh:physical"
    else:
        key = "label"
    got = {"tetra": [], "triangle": []}
    for i, block in enumerate(m.cells):
        if block.type not in got:
            if len(block.data):
                print(f"check_meshio: {path}: unexpected cell type {block.type}")
                ok = False
            continue
        if key not in m.cell_data:
            print(f"check_meshio: {path}: no cell data '{key}' (have {list(m.cell_data)})")
            sys.exit(1)
        labels = m.cell_data[key][i]
        for cell, lab in zip(block.data, labels):
            got[block.type].append((tuple(int(v) for v in cell), int(lab)))
    for t in ("tetra", "triangle"):
        want = sorted((tuple(c), int(l)) for c, l in zip(exp[t], exp[t + "_labels"]))
        have = sorted(got[t])
        if want != have:
            print(f"check_meshio: {path}: {t} cells differ: {len(have)} read, {len(want)} expected;"
                  f" first read {have[:3]}, first expected {want[:3]}")
            ok = False
        else:
            print(f"check_meshio: {path}: {len(have)} {t} cells match, labels {sorted(set(l for _, l in have))}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
