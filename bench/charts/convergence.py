#!/usr/bin/python3
"""Error against spp and against render time (log-log), one line per
estimator x sampler, for the standard scenes in scenes/bench/. Writes
docs/charts/convergence_<scene>.png and docs/charts/convergence_slopes.json
(the fitted slopes quoted in docs/convergence.md)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, ROOT, render, run, work_dir

SCENES = {
    # scene: reference ("analytic" or the spp of a MIS/Sobol render)
    "quad_occlusion": 4096,
    "hdr_environment": 4096,
    "glossy_phong": "analytic",
    "smooth_floor": "analytic",
}
ESTIMATORS = "uniform,cosine,bsdf,light,mis"
SAMPLERS = "independent,stratified,sobol"
SPP = "1,2,...,256"
STYLE = {"independent": ":", "stratified": "--", "sobol": "-"}
COLOUR = {"uniform": "tab:gray", "cosine": "tab:brown", "bsdf": "tab:green", "light": "tab:blue", "mis": "tab:red"}


def main():
    out = work_dir()
    slopes = {}
    only = os.environ.get("RADIANT_CHART_SCENES")
    previous = os.path.join(CHARTS, "convergence_slopes.json")
    if only and os.path.exists(previous):
        with open(previous) as f:
            slopes = json.load(f)
    for name, ref in SCENES.items():
        if only and name not in only.split(","):
            continue
        scene = os.path.join(ROOT, "scenes", "bench", name + ".json")
        js = os.path.join(out, f"converge_{name}.json")
        args = ["converge", scene, "--estimators", ESTIMATORS, "--samplers", SAMPLERS, "--spp", SPP,
                "--csv", os.path.join(out, f"converge_{name}.csv"), "--json", js, "--quiet"]
        if ref == "analytic":
            args += ["--analytic", "--reference-spp", "512"]
        else:
            ref_path = os.path.join(out, f"reference_{name}.exr")
            if not os.path.exists(ref_path):
                t = render(scene, ref_path, "--spp", ref, "--estimator", "mis", "--sampler", "sobol", "--seed", "1234")
                print(f"{name}: reference {ref} spp in {t:.1f} s")
            args += ["--reference", ref_path, "--seed", "7"]
        run(args)
        with open(js) as f:
            data = json.load(f)
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
        for c in data["combinations"]:
            label = f"{c['estimator']} / {c['sampler']}"
            kw = dict(color=COLOUR.get(c["estimator"], "k"), linestyle=STYLE.get(c["sampler"], "-"), marker=".")
            ax1.loglog(c["spp"], c["rmse"], label=label, **kw)
            ax2.loglog([max(t, 1e-4) for t in c["seconds"]], c["rmse"], label=label, **kw)
            slopes.setdefault(name, {})[label] = {"slope_rmse": c["slope_rmse"],
                                                  "slope_rmse_upper_half": c["slope_rmse_upper_half"]}
        spp = data["combinations"][0]["spp"]
        r0 = data["combinations"][0]["rmse"][0]
        ax1.loglog(spp, [r0 * s ** -0.5 for s in spp], color="k", alpha=0.3, lw=3, label="spp^-1/2")
        ax1.set_xlabel("samples per pixel")
        ax1.set_ylabel("RMSE against the reference")
        ax2.set_xlabel("render time (s, rendering only)")
        ax2.set_ylabel("RMSE against the reference")
        reference = data["reference"] if ref == "analytic" else f"MIS/Sobol {ref} spp"
        fig.suptitle(f"{name} ({data['width']}x{data['height']}, reference: {reference}"
                     f"{', no shadows' if not data['shadows'] else ''})")
        for ax in (ax1, ax2):
            ax.grid(True, which="both", alpha=0.3)
        ax2.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        path = os.path.join(CHARTS, f"convergence_{name}.png")
        fig.savefig(path, dpi=90)
        plt.close(fig)
        print(f"wrote {path}")
    with open(os.path.join(CHARTS, "convergence_slopes.json"), "w") as f:
        json.dump(slopes, f, indent=1)
    for name, s in slopes.items():
        print(name)
        for label, v in s.items():
            print(f"  {label:24s} slope {v['slope_rmse']:.3f}  (upper half {v['slope_rmse_upper_half']:.3f})")


if __name__ == "__main__":
    main()
