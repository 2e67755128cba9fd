#!/usr/bin/python3
"""Generates the large-mesh benchmark scene: a bumpy closed "asteroid" of about
N triangles (10k .. 2M and beyond) as a Wavefront OBJ with per-vertex normals,
plus a radiant scene JSON beside it that puts it on a floor quad under the HDR
sky of the standard scenes (scenes/bench/sky.hdr, referenced by absolute path).

    bench/scenes/make_mesh.py --triangles 1000000 [--out build/perf/meshes] [--force]

writes OUT/bumpy_<N>.obj and OUT/bumpy_<N>.json (N = the exact triangle count
of the object, printed on stdout as "OBJ JSON N"). A file that already exists
with the same generator version and size is reused (--force rewrites it).

The object
----------
A cube sphere: each face of the cube [-1, 1]^3 is an n x n grid of quads
(2 triangles each), so the closed object has 12 n^2 triangles and 6 n^2 + 2
vertices, n = round(sqrt(N / 12)); shared edges and corners are merged, so the
mesh is watertight and every vertex is shared by ~6 triangles (the shape real
scanned meshes have: V ~ T / 2). Every vertex is pushed onto the unit sphere
and displaced along its radius by a sum of 48 random plane waves
(frequencies 2 .. 64 per unit length, amplitude ~ 1/frequency, fixed seed),
which gives detail at every scale up to the finest mesh: the 1M version shows
ridges a few triangles wide. Vertex normals ("vn", one per vertex, same
index) are the area-weighted means of the face normals, so radiant shades it
smoothly (docs/scene_format.md: if every face corner has a vn, the file's
normals are used). Faces are counter-clockwise seen from outside.

The scene: the object (radius ~1, centre at y = 1.25) has a normalized-Phong
material (diffuse 0.45, specular 0.25, exponent 40), stands over a 8 x 8 m
Lambert floor (albedo 0.6) at y = 0, lit only by the environment
(scenes/bench/sky.hdr: gradient sky with a small 900 W/(m^2 sr) sun). The
camera (perspective, fov_y 40, 256 x 256 by default) frames the object. Every
size uses the same camera and object, so renders differ only in tessellation.

Speed: numpy throughout; the text is formatted with one C-level `%` per
chunk. 1M triangles take a few seconds to generate (75 MB of OBJ; 2M: 150 MB).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT  # noqa: E402

VERSION = 1
SKY = os.path.join(ROOT, "scenes", "bench", "sky.hdr")
CENTER = np.array([0.0, 1.25, 0.0])
WAVES = 48
SEED = 7


def cube_sphere(n):
    """Vertices (on the unit sphere) and triangles of the merged cube sphere."""
    g = np.arange(n + 1)
    a, b = np.meshgrid(g, g, indexing="ij")  # (n+1, n+1)
    a, b = a.ravel(), b.ravel()
    full, zero = np.full_like(a, n), np.zeros_like(a)
    # Integer lattice coordinates (0..n) of each face's grid; the orientation
    # of (a, b) is chosen per face so that a x b points outwards.
    faces = [
        (full, a, b), (zero, b, a),   # +x, -x
        (b, full, a), (a, zero, b),   # +y, -y
        (a, b, full), (b, a, zero),   # +z, -z
    ]
    lattice = np.concatenate([np.stack(f, axis=1) for f in faces])  # (6 (n+1)^2, 3)
    key = (lattice[:, 0].astype(np.int64) * (n + 1) + lattice[:, 1]) * (n + 1) + lattice[:, 2]
    unique_keys, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    verts = lattice[first].astype(np.float64) * (2.0 / n) - 1.0
    verts /= np.linalg.norm(verts, axis=1, keepdims=True)

    # Two triangles per grid cell, on every face.
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    i, j = i.ravel(), j.ravel()
    c00 = i * (n + 1) + j
    c10, c01, c11 = c00 + (n + 1), c00 + 1, c00 + (n + 1) + 1
    local = np.concatenate([np.stack([c00, c10, c11], 1), np.stack([c00, c11, c01], 1)])
    per_face = (n + 1) * (n + 1)
    tris = np.concatenate([local + f * per_face for f in range(6)])
    tris = inverse.reshape(-1)[tris]
    # Make every triangle face outwards (the lattice orientation above is the
    # intent; this check makes it certain).
    p0, p1, p2 = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    inward = np.einsum("ij,ij->i", np.cross(p1 - p0, p2 - p0), p0 + p1 + p2) < 0
    tris[inward] = tris[inward][:, ::-1]
    return verts, tris.astype(np.int64)


def displace(verts):
    """Radial bumps: a sum of random plane waves, amplitude ~ 1/frequency."""
    rng = np.random.default_rng(SEED)
    r = np.ones(len(verts))
    for k in range(WAVES):
        freq = 2.0 * (32.0 ** (k / (WAVES - 1)))  # 2 .. 64 per unit
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        phase = rng.uniform(0, 2 * np.pi)
        r += (0.08 / freq) * np.sin(freq * (verts @ d) + phase)
    return verts * r[:, None]


def vertex_normals(verts, tris):
    p0, p1, p2 = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    fn = np.cross(p1 - p0, p2 - p0)  # length = twice the area: area weighting
    nrm = np.zeros_like(verts)
    for c in range(3):
        for k in range(3):
            nrm[:, c] += np.bincount(tris[:, k], weights=fn[:, c], minlength=len(verts))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    return nrm


def write_rows(f, fmt, rows, chunk=200000):
    for s in range(0, len(rows), chunk):
        part = rows[s:s + chunk]
        f.write((fmt * len(part)) % tuple(part.ravel().tolist()))


def write_obj(path, verts, normals, tris):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"# radiant bench/scenes/make_mesh.py version {VERSION}: {len(tris)} triangles, {len(verts)} vertices\n")
        write_rows(f, "v %.6f %.6f %.6f\n", verts)
        write_rows(f, "vn %.5f %.5f %.5f\n", normals)
        t1 = tris + 1
        write_rows(f, "f %d//%d %d//%d %d//%d\n", np.repeat(t1, 2, axis=1))
    os.replace(tmp, path)


def scene_json(obj_name, resolution):
    return {
        "camera": {"position": [0.0, 1.9, 4.2], "look_at": [0.0, 1.0, 0.0], "fov_y": 40,
                   "resolution": [resolution, resolution]},
        "materials": {
            "floor": {"type": "lambert", "albedo": 0.6},
            "rock": {"type": "phong", "diffuse": 0.45, "specular": 0.25, "exponent": 40, "variant": "normalized"},
        },
        "shapes": [
            {"type": "quad", "corner": [-4, 0, -4], "edge_u": [0, 0, 8], "edge_v": [8, 0, 0], "material": "floor"},
            {"type": "mesh", "file": obj_name, "material": "rock"},
        ],
        "lights": [{"type": "environment", "file": SKY, "scale": 1}],
        "render": {"spp": 16, "estimator": "mis", "sampler": "sobol", "seed": 0},
    }


def header_ok(path, triangles):
    try:
        with open(path) as f:
            first = f.readline()
    except OSError:
        return False
    return first.startswith(f"# radiant bench/scenes/make_mesh.py version {VERSION}: {triangles} triangles")


def make(triangles, out_dir, force=False, resolution=256):
    """Writes (or reuses) the mesh and scene for ~`triangles` triangles and
    returns (obj path, json path, exact triangle count of the object)."""
    n = max(2, int(round(np.sqrt(triangles / 12.0))))
    exact = 12 * n * n
    os.makedirs(out_dir, exist_ok=True)
    name = f"bumpy_{exact}"
    obj = os.path.join(out_dir, name + ".obj")
    scene = os.path.join(out_dir, name + ".json")
    if force or not header_ok(obj, exact):
        verts, tris = cube_sphere(n)
        verts = displace(verts)
        normals = vertex_normals(verts, tris)
        verts = verts + CENTER
        write_obj(obj, verts, normals, tris)
    with open(scene, "w") as f:
        f.write("// bench/scenes/make_mesh.py: the bumpy object under the HDR sky (see the script's docstring).\n")
        json.dump(scene_json(os.path.basename(obj), resolution), f, indent=1)
    return obj, scene, exact


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--triangles", type=int, default=1000000)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "perf", "meshes"))
    ap.add_argument("--resolution", type=int, default=256)
    ap.add_argument("--force", action="store_true")
    a = ap.parse_args()
    if a.triangles < 24:
        sys.exit("make_mesh: --triangles must be at least 24")
    obj, scene, exact = make(a.triangles, a.out, a.force, a.resolution)
    print(obj, scene, exact)


if __name__ == "__main__":
    main()
