#!/usr/bin/python3
"""Time to equal relative MSE for mis, cv and auto (docs/estimators.md).

For each scene: a converged reference (a high-spp render with another seed),
then renders at a sweep of spp for each estimator, each timed as the child's
CPU seconds (user + sys) minus those of a 1-spp run of the same estimator
(so that scene loading and other jobs' load stay out; each the least of
RADIANT_CV_ROUNDS runs, default 3), and compared with the
reference (`radiant compare`, overall rel_mse). The error against time is fitted as a power law per
estimator; the time each one needs for the relMSE that mis reaches at
TARGET_SPP gives the ratios quoted in docs/estimators.md. Writes
docs/charts/cv_equal_error.png and docs/charts/cv_equal_error.json.

RADIANT_CV_SCENES=quad_occlusion,... limits the scenes; RADIANT_CV_THREADS
(default 1) sets --threads (CPU time counts every thread).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, ROOT, compare, radiant_cpu_seconds, work_dir

# scene file, reference (estimator, spp, light samples), extra flags; the
# same references as bench/charts/cv_samples.py
SCENES = {
    "quad_occlusion": ("scenes/bench/quad_occlusion.json", ("cv", 4096, 16), []),
    "default": ("scenes/default.json", ("cv", 1024, 16), ["--resolution", "128", "128"]),
    "hdr_environment": ("scenes/bench/hdr_environment.json", ("mis", 2048, 4), []),
    "mixed_lights": ("scenes/bench/mixed_lights.json", ("auto", 512, 16), []),
}
ESTIMATORS = ["mis", "cv", "auto"]
SPP = [16, 32, 64, 128]
TARGET_SPP = 64
ROUNDS = int(os.environ.get("RADIANT_CV_ROUNDS", "3"))
COLOUR = {"mis": "tab:red", "cv": "tab:purple", "auto": "tab:olive"}


def fit(times, errors):
    """Least-squares line through (log t, log e): returns (slope, intercept)."""
    xs = [math.log(t) for t in times]
    ys = [math.log(e) for e in errors]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return slope, my - slope * mx


def best_of(args):
    """The least CPU seconds of ROUNDS runs (timing noise only ever adds)."""
    return min(radiant_cpu_seconds(args) for _ in range(ROUNDS))


def main():
    out = work_dir()
    threads = os.environ.get("RADIANT_CV_THREADS", "1")
    only = os.environ.get("RADIANT_CV_SCENES")
    path_json = os.path.join(CHARTS, "cv_equal_error.json")
    results = {}
    if only and os.path.exists(path_json):
        with open(path_json) as f:
            results = json.load(f)
    for name, (scene, (ref_est, ref_spp, ref_ls), flags) in SCENES.items():
        if only and name not in only.split(","):
            continue
        scene = os.path.join(ROOT, scene)
        ref = os.path.join(out, f"cv_reference_{name}.exr")
        if not os.path.exists(ref):
            t = radiant_cpu_seconds(["render", scene, "-o", ref, "--quiet", "--spp", ref_spp, "--estimator", ref_est,
                                     "--light-samples", ref_ls, "--seed", "4321", "--threads", "2", *flags])
            print(f"{name}: reference {ref_est} {ref_spp} spp, {ref_ls} light samples, in {t:.1f} CPU s")
        curves = {}
        for est in ESTIMATORS:
            times, errors = [], []
            args = ["--estimator", est, "--seed", "7", "--threads", threads, "--quiet", *flags]
            one = best_of(["render", scene, "-o", os.path.join(out, "cv_one.exr"), "--spp", 1, *args])
            for spp in SPP:
                img = os.path.join(out, f"cv_{name}_{est}_{spp}.exr")
                t = best_of(["render", scene, "-o", img, "--spp", spp, *args]) - one
                e = compare(img, ref)["errors"]["overall"]["rel_mse"]
                times.append(t)
                errors.append(e)
                print(f"  {name:16s} {est:5s} {spp:4d} spp  {t:7.3f} s  relMSE {e:.3e}")
            curves[est] = {"spp": SPP, "seconds": times, "rel_mse": errors}
        # Time to mis's relMSE at TARGET_SPP, from each estimator's fitted line.
        target = curves["mis"]["rel_mse"][SPP.index(TARGET_SPP)]
        for est, c in curves.items():
            slope, icpt = fit(c["seconds"], c["rel_mse"])
            c["slope"] = slope
            c["seconds_to_target"] = math.exp((math.log(target) - icpt) / slope)
        for est, c in curves.items():
            c["speedup_over_mis"] = curves["mis"]["seconds_to_target"] / c["seconds_to_target"]
        results[name] = {"target_rel_mse": target, "reference": f"{ref_est} {ref_spp} spp --light-samples {ref_ls}",
                         "threads": int(threads), "load_average": os.getloadavg(), "curves": curves}
        print(f"{name}: target relMSE {target:.3e}; " +
              ", ".join(f"{e} {c['speedup_over_mis']:.2f}x" for e, c in curves.items()))
    with open(path_json, "w") as f:
        json.dump(results, f, indent=1)
    fig, axes = plt.subplots(1, len(results), figsize=(4.5 * len(results), 4.2), squeeze=False)
    for ax, (name, r) in zip(axes[0], results.items()):
        for est, c in r["curves"].items():
            ax.loglog(c["seconds"], c["rel_mse"], marker=".", color=COLOUR.get(est, "k"),
                      label=f"{est} ({c['speedup_over_mis']:.2f}x)")
        ax.axhline(r["target_rel_mse"], color="k", alpha=0.3, lw=1)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("CPU time (s, minus a 1-spp run)")
        ax.set_ylabel("relMSE against the reference")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(CHARTS, "cv_equal_error.png")
    fig.savefig(png, dpi=90)
    print(f"wrote {png} and {path_json}")


if __name__ == "__main__":
    main()
