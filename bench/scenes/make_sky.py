#!/usr/bin/python3
"""Writes scenes/bench/sky.hdr, the HDR environment of the standard scenes:
a procedural latitude-longitude sky (SPEC.md mapping: row 0 looks up, the
centre column along +z) with a blue gradient, a dark ground and a small,
very bright sun, stored as Radiance RGBE (.hdr) so that no image library is
needed. Deterministic; run it again to regenerate the file."""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT  # noqa: E402

W, H = 256, 128
SUN_DIR = np.array([0.45, 0.62, 0.64])
SUN_DIR /= np.linalg.norm(SUN_DIR)
SUN_COS = math.cos(math.radians(2.5))  # angular radius 2.5 degrees
SUN_RADIANCE = np.array([900.0, 820.0, 700.0])


def sky():
    v = (np.arange(H) + 0.5) / H
    u = (np.arange(W) + 0.5) / W
    theta = v * math.pi  # from +y
    phi = u * 2 * math.pi
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    # u = atan2(d.x, -d.z) / (2 pi)  ->  d.x = sin(phi) sin(theta), d.z = -cos(phi) sin(theta)
    dx, dy, dz = np.sin(phi)[None, :] * st, np.broadcast_to(ct, (H, W)), -np.cos(phi)[None, :] * st
    up = np.clip(dy, 0.0, 1.0)
    img = np.zeros((H, W, 3))
    horizon = np.array([0.9, 0.95, 1.0]) * 1.2
    zenith = np.array([0.25, 0.45, 0.9]) * 0.8
    t = up[..., None] ** 0.5
    img[:] = horizon * (1 - t) + zenith * t
    ground = dy < 0
    img[ground] = np.array([0.12, 0.1, 0.08])
    cosang = dx * SUN_DIR[0] + dy * SUN_DIR[1] + dz * SUN_DIR[2]
    img[cosang > SUN_COS] = SUN_RADIANCE
    return img


def write_hdr(path, img):
    h, w, _ = img.shape
    m = img.max(axis=2)
    e = np.where(m > 1e-32, np.ceil(np.log2(np.maximum(m, 1e-32)) + 1e-9), -128)
    scale = np.where(m > 1e-32, 256.0 / np.exp2(e), 0.0)
    rgbe = np.zeros((h, w, 4), dtype=np.uint8)
    rgbe[..., :3] = np.clip(img * scale[..., None], 0, 255).astype(np.uint8)
    rgbe[..., 3] = np.where(m > 1e-32, e + 128, 0).astype(np.uint8)
    with open(path, "wb") as f:
        f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n")
        f.write(f"-Y {h} +X {w}\n".encode())
        f.write(rgbe.tobytes())


def mean_radiance(img):
    """Solid-angle weighted mean over the sphere (the ambient stand-in)."""
    v = (np.arange(H) + 0.5) / H
    wgt = np.sin(v * math.pi)[:, None]
    return (img * wgt[..., None]).sum(axis=(0, 1)) / (wgt.sum() * W)


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "scenes", "bench", "sky.hdr")
    image = sky()
    write_hdr(out, image)
    print(f"wrote {out}; mean radiance {mean_radiance(image).round(4).tolist()}")
