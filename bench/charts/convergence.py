#!/usr/bin/python3
"""Error against spp and against render time (log-log), one line per
estimator x sampler, for the standard scenes in scenes/bench/. Writes
docs/charts/convergence_<scene>.png and docs/charts/convergence_slopes.json
(the fitted slopes quoted in docs/convergence.md). The sampler charts use one
randomisation per pixel (--replicates 1: the samplers' own convergence);
docs/charts/convergence_replicates.png shows what splitting the samples into
R = 1, 4, 8 replicates (true error bars) costs, with the slopes under
"replicates" in the JSON. RADIANT_CHART_REPLICATES_ONLY=1 runs that chart
alone."""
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
# The control variates join where shadows are on (against the analytic
# reference, rendered without shadows, they would be exact: zero error).
ESTIMATORS_SHADOWED = ESTIMATORS + ",cv,auto"
SAMPLERS = "independent,stratified,sobol"
SPP = "1,2,...,256"
STYLE = {"independent": ":", "stratified": "--", "sobol": "-"}
COLOUR = {"uniform": "tab:gray", "cosine": "tab:brown", "bsdf": "tab:green", "light": "tab:blue", "mis": "tab:red",
          "cv": "tab:purple", "auto": "tab:olive"}


REPLICATE_SCENES = {"quad_occlusion": 4096, "smooth_floor": "analytic"}
REPLICATE_ESTIMATORS = "light,mis"
REPLICATE_SPP = "8,16,...,512"
REPLICATE_COUNTS = "1,4,8"
R_STYLE = {1: "-", 4: "--", 8: ":"}


def reference_args(out, name, scene, ref):
    if ref == "analytic":
        return ["--analytic", "--reference-spp", "512"]
    ref_path = os.path.join(out, f"reference_{name}.exr")
    if not os.path.exists(ref_path):
        t = render(scene, ref_path, "--spp", ref, "--estimator", "mis", "--sampler", "sobol", "--seed", "1234")
        print(f"{name}: reference {ref} spp in {t:.1f} s")
    return ["--reference", ref_path, "--seed", "7"]


def replicates_chart(out, slopes):
    fig, axes = plt.subplots(1, len(REPLICATE_SCENES), figsize=(12, 5))
    table = slopes.setdefault("replicates", {})
    for ax, (name, ref) in zip(axes, REPLICATE_SCENES.items()):
        scene = os.path.join(ROOT, "scenes", "bench", name + ".json")
        js = os.path.join(out, f"converge_replicates_{name}.json")
        run(["converge", scene, "--estimators", REPLICATE_ESTIMATORS, "--samplers", SAMPLERS, "--spp", REPLICATE_SPP,
             "--replicates", REPLICATE_COUNTS, "--json", js, "--quiet"] + reference_args(out, name, scene, ref))
        with open(js) as f:
            data = json.load(f)
        for c in data["combinations"]:
            r = c["replicates"]
            label = f"{c['estimator']} / {c['sampler']}" + ("" if c["sampler"] == "independent" else f" / R={r}")
            colour = {"independent": "tab:gray", "stratified": "tab:green", "sobol": "tab:red"}[c["sampler"]]
            ax.loglog(c["spp"], c["rmse"], label=label, color=colour, marker="." if c["estimator"] == "mis" else "x",
                      linestyle=R_STYLE.get(r, "-"), alpha=1.0 if c["estimator"] == "mis" else 0.5)
            table.setdefault(name, {})[label] = {"slope_rmse": c["slope_rmse"],
                                                 "slope_rmse_upper_half": c["slope_rmse_upper_half"],
                                                 "rmse_at_max_spp": c["rmse"][-1]}
        ax.set_title(f"{name}: replicates R = 1, 4, 8")
        ax.set_xlabel("samples per pixel")
        ax.set_ylabel("RMSE against the reference")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    path = os.path.join(CHARTS, "convergence_replicates.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print(f"wrote {path}")
    for name, rows in table.items():
        print(name)
        for label, v in rows.items():
            print(f"  {label:32s} slope {v['slope_rmse']:.3f} (upper half {v['slope_rmse_upper_half']:.3f})"
                  f"  RMSE at 512 spp {v['rmse_at_max_spp']:.4g}")


def main():
    out = work_dir()
    slopes = {}
    only = os.environ.get("RADIANT_CHART_SCENES")
    previous = os.path.join(CHARTS, "convergence_slopes.json")
    replicates_only = os.environ.get("RADIANT_CHART_REPLICATES_ONLY") == "1"
    if (only or replicates_only) and os.path.exists(previous):
        with open(previous) as f:
            slopes = json.load(f)
    for name, ref in SCENES.items():
        if replicates_only:
            break
        if only and name not in only.split(","):
            continue
        scene = os.path.join(ROOT, "scenes", "bench", name + ".json")
        js = os.path.join(out, f"converge_{name}.json")
        estimators = ESTIMATORS if ref == "analytic" else ESTIMATORS_SHADOWED
        args = ["converge", scene, "--estimators", estimators, "--samplers", SAMPLERS, "--spp", SPP,
                "--replicates", "1", "--csv", os.path.join(out, f"converge_{name}.csv"), "--json", js, "--quiet"]
        run(args + reference_args(out, name, scene, ref))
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
    if not only or replicates_only:
        replicates_chart(out, slopes)
    with open(os.path.join(CHARTS, "convergence_slopes.json"), "w") as f:
        json.dump(slopes, f, indent=1)
    for name, s in slopes.items():
        if name == "replicates":
            continue
        print(name)
        for label, v in s.items():
            print(f"  {label:24s} slope {v['slope_rmse']:.3f}  (upper half {v['slope_rmse_upper_half']:.3f})")


if __name__ == "__main__":
    main()
