#!/usr/bin/python3
"""Writes radiant's small latitude-longitude test and demo environments.

Run with /usr/bin/python3 (numpy); converts through oiiotool (OpenImageIO).
The mapping is SPEC.md's: texel (x, y) looks along
d = (sin(theta) sin(phi), cos(theta), -sin(theta) cos(phi)), with
phi = 2 pi (x + 0.5) / W and theta = pi (y + 0.5) / H (row 0 is straight up).

  sky_sun_128x64.exr       blue sky, darker ground, a sun of radiance 2000
                           (3 degrees across, 40 degrees up, towards +x +z)
  single_pixel_64x32.exr   black except one texel (40, 9) of radiance 1000
  upper_half_32x16.exr     radiance 1 above the horizon, 0 below
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "envmaps")


def directions(w, h):
    x = (np.arange(w) + 0.5) / w
    y = (np.arange(h) + 0.5) / h
    phi, theta = np.meshgrid(2 * np.pi * x, np.pi * y)
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], axis=-1)


def write_exr(name, rgb):
    """rgb: H x W x 3, row 0 the top of the image."""
    h, w, _ = rgb.shape
    with tempfile.TemporaryDirectory() as tmp:
        pfm = os.path.join(tmp, "map.pfm")
        with open(pfm, "wb") as f:
            f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
            # PFM stores the bottom row first, little-endian floats.
            f.write(np.ascontiguousarray(rgb[::-1], dtype="<f4").tobytes())
        out = os.path.join(OUT, name)
        subprocess.run(["oiiotool", pfm, "-d", "float", "--compression", "zip", "-o", out], check=True)
    print("wrote", os.path.relpath(out))


def sky_sun():
    d = directions(128, 64)
    up = d[..., 1]
    zenith = np.array([0.15, 0.3, 0.9])
    horizon = np.array([0.7, 0.8, 1.0])
    t = np.clip(up, 0, 1)[..., None]
    sky = (1 - t) * horizon + t * zenith
    ground = np.array([0.12, 0.1, 0.08]) * np.ones_like(sky)
    rgb = np.where(up[..., None] > 0, sky, ground)
    elev, azim = np.radians(40.0), np.radians(60.0)
    sun_dir = np.array([np.cos(elev) * np.sin(azim), np.sin(elev), np.cos(elev) * np.cos(azim)])
    sun = (d @ sun_dir) > np.cos(np.radians(1.5))
    rgb[sun] = np.array([2000.0, 1900.0, 1700.0])
    return rgb


def single_pixel():
    rgb = np.zeros((32, 64, 3))
    rgb[9, 40] = 1000.0
    return rgb


def upper_half():
    rgb = np.zeros((16, 32, 3))
    rgb[:8] = 1.0
    return rgb


def main():
    os.makedirs(OUT, exist_ok=True)
    write_exr("sky_sun_128x64.exr", sky_sun())
    write_exr("single_pixel_64x32.exr", single_pixel())
    write_exr("upper_half_32x16.exr", upper_half())
    return 0


if __name__ == "__main__":
    sys.exit(main())
