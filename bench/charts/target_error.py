#!/usr/bin/python3
"""--target-error 0.01 with the true error bars (sobol, 8 replicates, the
default) against the rule before replicates (sobol, --replicates 1: the
per-sample standard error, which overstates the error of quasi-random
samples) and against the independent sampler, on the default scene and
scenes/bench/quad_occlusion.json at 96x96.

Each run: render time and samples from --stats-json, the mean relative
stderr it reported, and the error it achieved against a reference (sobol,
4096 spp, another seed, with its own stderr AOV): the RMSE, the RMS relative
error sqrt(relMSE) (relMSE = mean of (a-b)^2 / (b^2 + 1e-2), `radiant
compare`), and the z-test (the fraction of pixel channels beyond 3 sigma of
the two stderr AOVs, against the fraction expected by chance) which says
whether the reported error bars are true. Prints a Markdown table (quoted
in docs/long_renders.md) and, with --json OUT, writes the figures.

    bench/charts/target_error.py [--json OUT]     (a few minutes on 2 cores)
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, compare, render, run, stats_render, work_dir

SCENES = {"default": "scenes/default.json", "quad_occlusion": "scenes/bench/quad_occlusion.json"}
RES = 96
TARGET = "0.01"
VARIANTS = {
    "sobol, 8 replicates (true error)": ["--sampler", "sobol", "--replicates", "8"],
    "sobol, 1 replicate (per-sample error)": ["--sampler", "sobol", "--replicates", "1"],
    "independent": ["--sampler", "independent"],
}


def main():
    out = work_dir()
    size = ["--resolution", str(RES), str(RES)]
    figures = {}
    print("| scene | sampler | time (s) | spp mean (min-max) | reported mean rel. stderr | RMSE | RMS rel. error | beyond 3 sigma (expected) |")
    print("|---|---|---:|---|---:|---:|---:|---|")
    for name, rel in SCENES.items():
        scene = os.path.join(ROOT, rel)
        ref = os.path.join(out, f"target_error_reference_{name}_{RES}.exr")
        if not os.path.exists(ref):
            render(scene, ref, "--spp", "4096", "--sampler", "sobol", "--seed", "999", "--aov", "stderr", *size)
        for label, flags in VARIANTS.items():
            img = os.path.join(out, f"target_error_{name}_{flags[1]}_{flags[-1]}.exr")
            s = stats_render(scene, img, "--target-error", TARGET, "--aov", "stderr", *size, *flags)
            c = compare(img, ref, "--z-test")
            row = {"render_seconds": s["render_seconds"],
                   "spp_mean": s["camera_samples"] / (RES * RES),
                   "spp_min": s["samples_per_pixel_min"], "spp_max": s["samples_per_pixel_max"],
                   "reported_mean_relative_stderr": s["mean_relative_stderr"],
                   "rmse": c["errors"]["overall"]["rmse"],
                   "rms_relative_error": c["errors"]["overall"]["rel_mse"] ** 0.5,
                   "beyond_3_sigma": c["z_test"]["fraction_beyond"],
                   "expected_beyond_3_sigma": c["z_test"]["expected_fraction"]}
            figures.setdefault(name, {})[label] = row
            print(f"| {name} | {label} | {row['render_seconds']:.2f} | {row['spp_mean']:.0f} ({row['spp_min']}-{row['spp_max']}) "
                  f"| {row['reported_mean_relative_stderr']:.4f} | {row['rmse']:.4g} | {row['rms_relative_error']:.4f} "
                  f"| {100 * row['beyond_3_sigma']:.2f}% ({100 * row['expected_beyond_3_sigma']:.2f}%) |", flush=True)
    if "--json" in sys.argv:
        with open(sys.argv[sys.argv.index("--json") + 1], "w") as f:
            json.dump(figures, f, indent=1)


if __name__ == "__main__":
    main()
