#!/usr/bin/env python3
"""Writes scenes/meshes/icosphere.obj: a once-subdivided icosahedron (42
vertices, 80 faces) projected onto a sphere, without normals (radiant then
computes area-weighted vertex normals), using the material in icosphere.mtl.

    tools/make_icosphere.py [CENTER_X CENTER_Y CENTER_Z RADIUS]
"""
import math
import os
import sys

cx, cy, cz, radius = (float(a) for a in sys.argv[1:5]) if len(sys.argv) == 5 else (0.5, 0.3, -0.4, 0.3)

t = (1.0 + math.sqrt(5.0)) / 2.0
verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


verts = [unit(v) for v in verts]
midpoints = {}


def midpoint(a, b):
    key = (min(a, b), max(a, b))
    if key not in midpoints:
        verts.append(unit(tuple((p + q) / 2 for p, q in zip(verts[a], verts[b]))))
        midpoints[key] = len(verts) - 1
    return midpoints[key]


subdivided = []
for a, b, c in faces:
    ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
    subdivided += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "meshes", "icosphere.obj")
with open(out, "w") as f:
    f.write("# A once-subdivided icosahedron, written by tools/make_icosphere.py.\n")
    f.write("# No vertex normals: radiant computes area-weighted ones.\n")
    f.write("mtllib icosphere.mtl\n")
    for v in verts:
        f.write("v %.6f %.6f %.6f\n" % (cx + radius * v[0], cy + radius * v[1], cz + radius * v[2]))
    f.write("usemtl gold\n")
    for a, b, c in subdivided:
        f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
print("wrote %s (%d vertices, %d faces)" % (out, len(verts), len(subdivided)))
