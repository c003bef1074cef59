#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the tiny io fixtures of tests/io/data with Python's struct/gzip only, independently of
tessera's writers, so that the readers are checked against files they did not produce.
Run from anywhere: python3 make_fixtures.py (the files are committed; rerun only to change them)."""
import gzip
import os
import struct

D = os.path.dirname(os.path.abspath(__file__))


def w(name, data, mode="wb"):
    with open(os.path.join(D, name), mode) as f:
        f.write(data)


# ---- points
w("points4w.xyz", b"# x y z t w\n\n0 0 0 0 1\n1.5 -2 3e2 4 0.25  # trailing comment\n\n  -1e-3 +2 3 4 5\n")

# ---- OFF: COFF with colours, comments, a pentagon and a triangle
w("colors.off", b"""COFF
# five vertices of a pentagon and an apex
6 2 0
0 0 0 255 0 0 255
1 0 0 255 0 0 255
1.5 1 0 0 255 0 255
0.5 1.8 0 0 0 255 255
-0.5 1 0 9 9 9 255
0.5 0.8 2 1 1 1 255
5 0 1 2 3 4 0.5 0.5 0.5
3 0 1 5
""")

# ---- OBJ: v/vt/vn forms, a quad, negative indices, groups and materials
w("mixed.obj", b"""# mixed OBJ
mtllib x.mtl
o thing
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0 1.0
vt 0 0
vt 1 0
vt 1 1
vn 0 0 1
g quad
usemtl m
s off
f 1/1/1 2/2/1 3/3/1 4/1/1
v 0.5 0.5 1
g tri
f -5//1 -4//1 -1//1
f 2/2 3/3 5/1
""")

# ---- STL ascii: two facets sharing an edge, with a solid name
w("two.stl", b"""solid two facets
  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 1 1 0
    endloop
  endfacet
  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 1 0
      vertex -0 1 0
    endloop
  endfacet
endsolid two facets
""")

# ---- STL binary whose header starts with "solid" (a common exporter quirk)
tris = [((0, 0, 0), (1, 0, 0), (0, 1, 0)), ((0, 0, 0), (0, 1, 0), (0, 0, 1)),
        ((0, 0, 0), (0, 0, 1), (1, 0, 0)), ((1, 0, 0), (0, 0, 1), (0, 1, 0))]
body = b"".join(struct.pack("<12fH", 0, 0, 0, *a, *b, *c, 0) for a, b, c in tris)
w("tet_solid_header.stl", b"solid but binary".ljust(80, b" ") + struct.pack("<I", len(tris)) + body)

# ---- PLY: a unit tetrahedron in three encodings with extra properties and elements
V = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
w("tet_ascii.ply", ("ply\nformat ascii 1.0\ncomment extra properties everywhere\n"
                    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty float nx\n"
                    "element face 4\nproperty list uchar int vertex_indices\nproperty int patch\n"
                    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
                    + "".join(f"{x} {y} {z} 200 0.5\n" for x, y, z in V)
                    + "".join(f"3 {a} {b} {c} {i + 1}\n" for i, (a, b, c) in enumerate(F))
                    + "0 1\n").encode())
hdr_be = ("ply\nformat binary_big_endian 1.0\nobj_info made by make_fixtures.py\n"
          "element vertex 4\nproperty float32 confidence\nproperty double x\nproperty double y\nproperty double z\n"
          "element face 4\nproperty short flags\nproperty list uint8 uint16 vertex_indices\n"
          "end_header\n").encode()
body = b"".join(struct.pack(">fddd", 0.5, *v) for v in V)
body += b"".join(struct.pack(">hB3H", -7, 3, *f) for f in F)
w("tet_be.ply", hdr_be + body)
hdr_le = ("ply\r\nformat binary_little_endian 1.0\r\n"
          "element vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
          "element face 2\r\nproperty list int uint vertex_indices\r\nend_header\r\n").encode()
body = b"".join(struct.pack("<fff", *v) for v in V)
# one quad (fan-triangulated into two triangles) and one triangle with a char count list
body += struct.pack("<i4I", 4, 0, 1, 3, 2) + struct.pack("<i3I", 3, 1, 2, 3)
w("quad_le.ply", hdr_le + body)
w("tet_le_truncated.ply", (hdr_le + body)[:-5])

# ---- Medit with sections to skip
w("skip_sections.mesh", b"""MeshVersionFormatted 1
# comment
Dimension
3
Vertices
4
0 0 0 1
1 0 0 1
0 1 0 2
0 0 1 3
Corners
1
1
Edges
1
1 2 7
Triangles
1
1 3 2 5
RequiredVertices
2
1 2
Tetrahedra
1
1 2 3 4 9
End
""")

# ---- NRRD: 3x2x2 labels 0..11 in several encodings
labels = list(range(12))
def nrrd(header, data):
    return ("NRRD0004\n" + header + "\n").encode() + data

w("u16_be_gzip_detached.nhdr", b"NRRD0005\n# detached header\ntype: unsigned short\ndimension: 3\n"
  b"sizes: 3 2 2\nspacings: 0.5 2 3\nendian: big\nencoding: gzip\ndata file: u16_be_gzip_detached.raw.gz\n")
w("u16_be_gzip_detached.raw.gz", gzip.compress(struct.pack(">12H", *labels)))
w("ascii.nrrd", nrrd("type: int\ndimension: 3\nsizes: 3 2 2\nencoding: ascii\n"
                     "space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                     "space origin: (10,20,30)\n", (" ".join(map(str, labels)) + "\n").encode()))
w("flip_x.nrrd", nrrd("type: uint8\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n"
                      "space dimension: 3\nspace directions: (-2,0,0) (0,1,0) (0,0,1)\nspace origin: (4,0,0)\n",
                      bytes(labels)))
w("rotated.nrrd", nrrd("type: uint8\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n"
                       "space dimension: 3\nspace directions: (0.7,0.7,0) (-0.7,0.7,0) (0,0,1)\n", bytes(labels)))
w("i64_le.nrrd", nrrd("type: int64\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: raw\n",
                      struct.pack("<12q", *[-v for v in labels])))
w("i64_too_big.nrrd", nrrd("type: int64\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: raw\n",
                           struct.pack("<12q", *([0] * 11 + [1 << 40]))))
w("float.nrrd", nrrd("type: float\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: raw\n",
                     struct.pack("<12f", *labels)))
w("short_data.nrrd", nrrd("type: uint16\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: raw\n",
                          struct.pack("<11H", *labels[:11])))
w("short_gzip.nrrd", nrrd("type: uint16\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: gzip\n",
                          gzip.compress(struct.pack("<11H", *labels[:11]))))

# ---- INR: 256-byte header blocks
def inr(fields, data):
    h = "#INRIMAGE-4#{\n" + "".join(f"{k}={v}\n" for k, v in fields)
    n = (len(h) + 4 + 255) // 256 * 256
    return (h + "\n" * (n - len(h) - 4) + "##}\n").encode() + data

w("u8.inr", inr([("XDIM", 3), ("YDIM", 2), ("ZDIM", 2), ("VDIM", 1), ("TYPE", "unsigned fixed"),
                 ("PIXSIZE", "8 bits"), ("SCALE", "2**0"), ("CPU", "decm"), ("VX", 0.5), ("VY", 1), ("VZ", 2),
                 ("XO", 1), ("YO", 2), ("ZO", 3)], bytes(labels)))
w("s16_sun.inr.gz", gzip.compress(inr([("XDIM", 3), ("YDIM", 2), ("ZDIM", 2), ("VDIM", 1),
                                       ("TYPE", "signed fixed"), ("PIXSIZE", "16 bits"), ("SCALE", "2**0"),
                                       ("CPU", "sun"), ("VX", 1), ("VY", 1), ("VZ", 1)],
                                      struct.pack(">12h", *[v - 5 for v in labels]))))
w("float.inr", inr([("XDIM", 3), ("YDIM", 2), ("ZDIM", 2), ("VDIM", 1), ("TYPE", "float"),
                    ("PIXSIZE", "32 bits"), ("CPU", "decm")], struct.pack("<12f", *labels)))
w("short.inr", inr([("XDIM", 3), ("YDIM", 2), ("ZDIM", 2), ("VDIM", 1), ("TYPE", "unsigned fixed"),
                    ("PIXSIZE", "8 bits"), ("CPU", "decm")], bytes(labels[:7])))
