#!/usr/bin/python3
"""The reflectance lobes shown in docs/convergence.md: `radiant lobe` for
Lambert, normalized Phong and Blinn-Phong at 45 degrees of incidence, as
SVG and PNG in docs/charts/."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, run

MATERIALS = {
    "lambert": '{"type": "lambert", "albedo": 0.8}',
    "phong": '{"type": "phong", "diffuse": 0.2, "specular": 0.6, "exponent": 30, "variant": "normalized"}',
    "blinn_phong": '{"type": "blinn_phong", "diffuse": 0.2, "specular": 0.6, "exponent": 120, "variant": "normalized"}',
}

if __name__ == "__main__":
    for name, material in MATERIALS.items():
        for ext in ("svg", "png"):
            print(run(["lobe", "--material", material, "--theta", 45, "-o", os.path.join(CHARTS, f"lobe_{name}.{ext}")]), end="")
