#!/usr/bin/python3
"""Generates the point-light box benchmark scene: a closed, finely tessellated
room with a finely tessellated sphere in it, all Lambert, lit by one point
light, seen from inside (about 250k triangles at the defaults).

    bench/scenes/make_box.py [--cells 100] [--segments 256] [--out build/perf/box]
                             [--resolution 512] [--force]

writes OUT/box_<T>.obj (the room), OUT/sphere_<S>.obj (the ball) and
OUT/box_<T+S>.json beside them, and prints "JSON TRIANGLES".

The room is the cube [-1, 1]^3, each face an n x n grid of quads (two
triangles each, n = --cells), with the vertices on shared edges and corners
merged: the mesh is watertight and faces inwards, so every camera ray must
hit it. A ray that leaves the room slipped through a shared edge (the light
leak docs/performance.md counts with and without RTC_SCENE_FLAG_ROBUST).
The ball is a UV sphere of radius 0.45 at (0.25, -0.55, -0.2) with
--segments s segments around and s latitude bands (2 s (s - 1) triangles),
with per-vertex normals, so it is shaded smoothly.

Defaults: n = 100 (120,000 triangles), s = 256 (130,560 triangles), 250,560
in all, 512 x 512 pixels; the camera stands
inside the room looking down at the ball, the point light (intensity 2 W/sr)
hangs under the ceiling. Estimator "light", sampler "independent": delta
light only, a render's cost is camera ray, hit record, one shadow ray."""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT  # noqa: E402

VERSION = 1


def box(n):
    """Vertices and inward-facing triangles of the merged n x n-per-face cube."""
    g = np.arange(n + 1)
    a, b = np.meshgrid(g, g, indexing="ij")
    a, b = a.ravel(), b.ravel()
    full, zero = np.full_like(a, n), np.zeros_like(a)
    faces = [(full, a, b), (zero, b, a), (b, full, a), (a, zero, b), (a, b, full), (b, a, zero)]
    lattice = np.concatenate([np.stack(f, axis=1) for f in faces])
    key = (lattice[:, 0].astype(np.int64) * (n + 1) + lattice[:, 1]) * (n + 1) + lattice[:, 2]
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    verts = lattice[first].astype(np.float64) * (2.0 / n) - 1.0
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    c00 = (i * (n + 1) + j).ravel()
    c10, c01, c11 = c00 + (n + 1), c00 + 1, c00 + n + 2
    local = np.concatenate([np.stack([c00, c10, c11], 1), np.stack([c00, c11, c01], 1)])
    tris = np.concatenate([local + f * (n + 1) * (n + 1) for f in range(6)])
    tris = inverse.reshape(-1)[tris]
    # Inward: the face normal points against the centroid's direction.
    p0, p1, p2 = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    outward = np.einsum("ij,ij->i", np.cross(p1 - p0, p2 - p0), p0 + p1 + p2) > 0
    tris[outward] = tris[outward][:, ::-1]
    return verts, tris


def uv_sphere(segments, center, radius):
    """Vertices, unit normals and outward triangles of a UV sphere."""
    rings = segments
    theta = np.pi * np.arange(1, rings) / rings  # interior rings only
    phi = 2 * np.pi * np.arange(segments) / segments
    t, p = np.meshgrid(theta, phi, indexing="ij")
    ring_dirs = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
    dirs = np.concatenate([[[0, 1, 0]], ring_dirs, [[0, -1, 0]]])
    north, south = 0, len(dirs) - 1

    def at(r, s):
        return 1 + r * segments + (s % segments)

    tris = []
    s = np.arange(segments)
    tris.append(np.stack([np.full(segments, north), at(0, s + 1), at(0, s)], 1))
    for r in range(rings - 2):
        tris.append(np.stack([at(r, s), at(r, s + 1), at(r + 1, s + 1)], 1))
        tris.append(np.stack([at(r, s), at(r + 1, s + 1), at(r + 1, s)], 1))
    tris.append(np.stack([at(rings - 2, s), at(rings - 2, s + 1), np.full(segments, south)], 1))
    tris = np.concatenate(tris)
    verts = dirs * radius + center
    p0, p1, p2 = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    inward = np.einsum("ij,ij->i", np.cross(p1 - p0, p2 - p0), p0 + p1 + p2 - 3 * center) < 0
    tris[inward] = tris[inward][:, ::-1]
    return verts, dirs, tris


def write_obj(path, verts, tris, normals=None):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"# radiant bench/scenes/make_box.py version {VERSION}: {len(tris)} triangles\n")
        f.write("".join("v %.7f %.7f %.7f\n" % tuple(v) for v in verts.tolist()))
        t1 = tris + 1
        if normals is None:
            f.write("".join("f %d %d %d\n" % tuple(t) for t in t1.tolist()))
        else:
            f.write("".join("vn %.6f %.6f %.6f\n" % tuple(v) for v in normals.tolist()))
            f.write("".join("f %d//%d %d//%d %d//%d\n" % tuple(t) for t in np.repeat(t1, 2, axis=1).tolist()))
    os.replace(tmp, path)


def scene_json(room, ball, resolution):
    return {
        "camera": {"position": [-0.3, 0.55, 0.95], "look_at": [0.2, -0.5, -0.3], "fov_y": 75,
                   "resolution": [resolution, resolution]},
        "materials": {"wall": {"type": "lambert", "albedo": 0.7},
                      "ball": {"type": "lambert", "albedo": [0.6, 0.3, 0.2]}},
        "shapes": [{"type": "mesh", "file": room, "material": "wall"},
                   {"type": "mesh", "file": ball, "material": "ball"}],
        "lights": [{"type": "point", "position": [0.3, 0.9, 0.1], "intensity": 2}],
        "render": {"spp": 1, "estimator": "light", "sampler": "independent", "seed": 0},
    }


def make(cells, segments, out_dir, resolution=512, force=False):
    """Writes (or reuses) the scene; returns (json path, triangle count)."""
    os.makedirs(out_dir, exist_ok=True)
    bv, bt = box(cells)
    sv, sn, st = uv_sphere(segments, np.array([0.25, -0.55, -0.2]), 0.45)
    room, ball = f"box_{len(bt)}.obj", f"sphere_{len(st)}.obj"
    total = len(bt) + len(st)
    for name, args in ((room, (bv, bt)), (ball, (sv, st, sn))):
        path = os.path.join(out_dir, name)
        if force or not os.path.exists(path):
            write_obj(path, *args)
    scene = os.path.join(out_dir, f"box_{total}.json")
    with open(scene, "w") as f:
        f.write("// bench/scenes/make_box.py: a closed tessellated room, a ball, one point light.\n")
        json.dump(scene_json(room, ball, resolution), f, indent=1)
    return scene, total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cells", type=int, default=100)
    ap.add_argument("--segments", type=int, default=256)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "perf", "box"))
    ap.add_argument("--resolution", type=int, default=512)
    ap.add_argument("--force", action="store_true")
    a = ap.parse_args()
    if a.cells < 1 or a.segments < 4:
        sys.exit("make_box: --cells must be at least 1 and --segments at least 4")
    scene, total = make(a.cells, a.segments, a.out, a.resolution, a.force)
    print(scene, total)


if __name__ == "__main__":
    main()
