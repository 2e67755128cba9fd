#!/usr/bin/python3
"""Speed against accuracy of the local shading approximations
(docs/charts/approximations.png): x = render time per image, y = RMSE
against the reference, one point per method.

  A. a glossy Phong sphere under a point light: flat, Gouraud and Phong
     interpolation at several tessellations, and Blinn-Phong (exponent p and
     4p) standing in for Phong; reference: the true sphere, Monte Carlo.
  B. quad_occlusion under the classic modes, whose built-in stand-in for the
     quad light is a point light at its centre of intensity L A cos(theta)
     (docs/shading_modes.md), and, for comparison, the quad replaced in the
     file by an isotropic point light of the same power (I = A L / 4: a
     one-sided Lambertian quad emits pi A L, a point 4 pi I); reference: MIS
     4096 spp.
  C. hdr_environment under the classic modes, whose built-in stand-in for
     the sky is a directional light for its sun and the mean radiance of the
     rest in the ambient term (the sky stays visible in the background);
     reference: MIS 4096 spp.
  Monte Carlo (MIS, Sobol) at several spp is drawn in each panel."""
import copy
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, ROOT, compare, load_scene, render, work_dir, write_scene

MC_SPP = [1, 4, 16, 64, 256]
CLASSIC = ("phong", "gouraud", "flat")


def sphere_scene(material, tessellation=None):
    s = {
        "camera": {"position": [0, 0.9, 2.6], "look_at": [0, 0.45, 0], "fov_y": 35, "resolution": [80, 80]},
        "materials": {"floor": {"type": "lambert", "albedo": 0.5}, "ball": material},
        "shapes": [
            {"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "floor"},
            {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "ball"},
        ],
        "lights": [{"type": "point", "position": [1.2, 2.0, 1.6], "intensity": 6}],
    }
    if tessellation:
        s["shapes"][1]["tessellation"] = tessellation
    return s


def mc_points(scene, ref, out, tag):
    pts = []
    for spp in MC_SPP:
        exr = os.path.join(out, f"{tag}_mc{spp}.exr")
        t = render(scene, exr, "--spp", spp, "--estimator", "mis", "--sampler", "sobol", "--seed", "3")
        pts.append((f"MC {spp}", t, compare(exr, ref)["errors"]["overall"]["rmse"]))
    return pts


def reference(scene, out, tag, spp):
    path = os.path.join(out, f"reference_{tag}.exr")
    if not os.path.exists(path):
        render(scene, path, "--spp", spp, "--estimator", "mis", "--sampler", "sobol", "--seed", "1234")
    return path


def panel_a(out):
    phong = {"type": "phong", "diffuse": [0.35, 0.12, 0.1], "specular": 0.4, "exponent": 40, "variant": "normalized"}
    base = os.path.join(out, "approx_sphere.json")
    write_scene(base, sphere_scene(phong))
    ref = reference(base, out, "approx_sphere", 256)
    groups = {}
    for mode in ("flat", "gouraud", "phong"):
        for n in (4, 8, 16, 32, 64):
            path = os.path.join(out, f"approx_sphere_{n}.json")
            write_scene(path, sphere_scene(phong, [n, 2 * n]))
            exr = os.path.join(out, f"approx_{mode}_{n}.exr")
            t = render(path, exr, "--shading", mode, "--spp", 16)
            groups.setdefault(mode, []).append((f"{n}x{2 * n}", t, compare(exr, ref)["errors"]["overall"]["rmse"]))
    for p in (40, 160):
        blinn = dict(phong, type="blinn_phong", exponent=p)
        path = os.path.join(out, f"approx_blinn_{p}.json")
        write_scene(path, sphere_scene(blinn))
        exr = os.path.join(out, f"approx_blinn_{p}.exr")
        t = render(path, exr, "--spp", 16)
        groups.setdefault("Blinn-Phong", []).append((f"p={p}", t, compare(exr, ref)["errors"]["overall"]["rmse"]))
    groups["MC (MIS, Sobol)"] = mc_points(base, ref, out, "approx_sphere")
    return "A: Phong sphere, point light (ref: true sphere, MC 256 spp)", groups


def stand_in_points(scene_path, ref, out, tag):
    """The scene itself under the classic modes: its extended lights become
    their built-in stand-ins."""
    pts = []
    for mode in CLASSIC:
        exr = os.path.join(out, f"{tag}_stand_in_{mode}.exr")
        t = render(scene_path, exr, "--spp", 16, "--shading", mode)
        pts.append((mode, t, compare(exr, ref)["errors"]["overall"]["rmse"]))
    return pts


def panel_b(out):
    scene_path = os.path.join(ROOT, "scenes", "bench", "quad_occlusion.json")
    ref = reference(scene_path, out, "quad_occlusion", 4096)
    scene = load_scene(scene_path)
    quad = scene["lights"][0]
    eu, ev = quad["edge_u"], quad["edge_v"]
    cross = [eu[1] * ev[2] - eu[2] * ev[1], eu[2] * ev[0] - eu[0] * ev[2], eu[0] * ev[1] - eu[1] * ev[0]]
    area = sum(c * c for c in cross) ** 0.5
    centre = [quad["corner"][i] + 0.5 * (eu[i] + ev[i]) for i in range(3)]
    stand_in = copy.deepcopy(scene)
    stand_in["lights"] = [{"type": "point", "position": centre, "intensity": area * quad["radiance"] / 4}]
    path = os.path.join(out, "approx_point_stand_in.json")
    write_scene(path, stand_in)
    groups = {"built-in stand-in, L A cos": stand_in_points(scene_path, ref, out, "quad_occlusion")}
    for mode in ("reference", "phong", "gouraud"):
        exr = os.path.join(out, f"approx_point_{mode}.exr")
        t = render(path, exr, "--spp", 16, "--shading", mode)
        groups.setdefault("isotropic point, same power", []).append(
            (mode, t, compare(exr, ref)["errors"]["overall"]["rmse"]))
    groups["MC (MIS, Sobol)"] = mc_points(scene_path, ref, out, "quad_occlusion")
    return "B: quad light -> point light stand-ins (ref: MIS 4096 spp)", groups


def panel_c(out):
    scene_path = os.path.join(ROOT, "scenes", "bench", "hdr_environment.json")
    ref = reference(scene_path, out, "hdr_environment", 4096)
    groups = {"built-in stand-in: sun + ambient": stand_in_points(scene_path, ref, out, "hdr_environment")}
    groups["MC (MIS, Sobol)"] = mc_points(scene_path, ref, out, "hdr_environment")
    return "C: HDR sky -> directional sun + ambient (ref: MIS 4096 spp)", groups


def main():
    out = work_dir()
    panels = [panel_a(out), panel_b(out), panel_c(out)]
    fig, axes = plt.subplots(1, 3, figsize=(18, 5.5))
    table = {}
    for ax, (title, groups) in zip(axes, panels):
        for name, pts in groups.items():
            xs = [max(p[1], 1e-3) for p in pts]
            ys = [p[2] for p in pts]
            ax.loglog(xs, ys, marker="o", linestyle="-" if name.startswith("MC") or len(pts) > 3 else "none",
                      label=name)
            for label, x, y in zip([p[0] for p in pts], xs, ys):
                ax.annotate(label, (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
            table.setdefault(title, {})[name] = pts
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("render time per image (s)")
        ax.set_ylabel("RMSE against the reference")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(CHARTS, "approximations.png")
    fig.savefig(path, dpi=90)
    with open(os.path.join(CHARTS, "approximations.json"), "w") as f:
        json.dump(table, f, indent=1)
    print(f"wrote {path}")
    for title, groups in table.items():
        print(title)
        for name, pts in groups.items():
            print("  " + name + ": " + ", ".join(f"{l} {t:.3f}s {e:.4g}" for l, t, e in pts))


if __name__ == "__main__":
    main()
