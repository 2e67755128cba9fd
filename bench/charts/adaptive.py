#!/usr/bin/python3
"""Adaptive sampling (--target-error) against uniform spp, as error against
render time, on scenes/bench/quad_occlusion.json and the default scene.

For each scene: a reference (MIS + Sobol, 4096 spp, another seed, cached in
$RADIANT_BENCH_OUT), then uniform renders at 16 ... 1024 spp and adaptive
renders at --target-error 0.04 ... 0.005 (independent sampler for both, so
the per-pixel error estimate that drives adaptive sampling is honest). Each
point: render_seconds from --stats-json against two errors measured against
the reference with `radiant compare --json`: the RMSE and the mean over
pixels of |error| / reference (luminance-free, channel G). Writes
docs/charts/adaptive.png and docs/charts/adaptive.json; with --json OUT,
also the figures there.

    bench/charts/adaptive.py [--json OUT]     (about 3 minutes on 2 idle cores)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, ROOT, compare, render, run, stats_render, work_dir

SCENES = {"quad_occlusion": ("scenes/bench/quad_occlusion.json", 96),
          "default": ("scenes/default.json", 96)}
UNIFORM_SPP = [16, 32, 64, 128, 256, 512, 1024]
TARGETS = [0.08, 0.04, 0.02, 0.01, 0.005]


def main():
    json_out = None
    if "--json" in sys.argv:
        json_out = sys.argv[sys.argv.index("--json") + 1]
    out = work_dir()
    figures = {}
    fig, axes = plt.subplots(1, len(SCENES), figsize=(6 * len(SCENES), 4.5))
    for ax, (name, (rel, res)) in zip(axes, SCENES.items()):
        scene = os.path.join(ROOT, rel)
        size = ["--resolution", str(res), str(res)]
        ref = os.path.join(out, f"adaptive_reference_{name}_{res}.exr")
        if not os.path.exists(ref):
            render(scene, ref, "--spp", "4096", "--sampler", "sobol", "--seed", "999", *size)
        def point(img, *flags):
            s = stats_render(scene, img, "--sampler", "independent", *size, *flags)
            return {"render_seconds": s["render_seconds"], "rmse": compare(img, ref)["errors"]["overall"]["rmse"],
                    "mean_relative_stderr": s["mean_relative_stderr"],
                    "samples_per_pixel_min": s["samples_per_pixel_min"],
                    "samples_per_pixel_max": s["samples_per_pixel_max"],
                    "samples_per_pixel_mean": s["camera_samples"] / (res * res)}

        rows = {"uniform": [dict(point(os.path.join(out, f"adaptive_uniform_{name}_{spp}.exr"), "--spp", spp), spp=spp)
                            for spp in UNIFORM_SPP],
                "adaptive": [dict(point(os.path.join(out, f"adaptive_{name}_{t}.exr"), "--target-error", t),
                                  target_error=t) for t in TARGETS]}
        figures[name] = rows
        for kind, style in (("uniform", "o-"), ("adaptive", "s-")):
            t = [r["render_seconds"] for r in rows[kind]]
            ax.loglog(t, [r["rmse"] for r in rows[kind]], style, label=f"{kind}: RMSE")
            ax.loglog(t, [r["mean_relative_stderr"] for r in rows[kind]], style, alpha=0.4,
                      label=f"{kind}: mean relative stderr")
        ax.set_title(f"{name} ({res}x{res}, independent sampler)")
        ax.set_xlabel("render time (s)")
        ax.set_ylabel("error")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        print(f"{name}:")
        for kind in ("uniform", "adaptive"):
            for r in rows[kind]:
                key = f"spp {r['spp']}" if kind == "uniform" else f"target {r['target_error']}"
                print(f"  {kind:8s} {key:14s} {r['render_seconds']:7.3f} s  mean spp {r['samples_per_pixel_mean']:7.1f}"
                      f"  RMSE {r['rmse']:.3e}  mean rel stderr {r['mean_relative_stderr']:.4f}")
    fig.tight_layout()
    os.makedirs(CHARTS, exist_ok=True)
    fig.savefig(os.path.join(CHARTS, "adaptive.png"), dpi=110)
    with open(os.path.join(CHARTS, "adaptive.json"), "w") as f:
        json.dump(figures, f, indent=1)
    if json_out:
        with open(json_out, "w") as f:
            json.dump(figures, f, indent=1)


if __name__ == "__main__":
    main()
