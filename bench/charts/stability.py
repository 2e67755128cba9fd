#!/usr/bin/python3
"""The stability study: renders every case in scenes/stability/ with every
estimator and sampler at (roughly) equal time, against the closed form (the
analytic estimator; all cases are unshadowed), and tabulates relative MSE,
whether every sample was finite, and the bias of the image mean (relative,
and as a z-score from the stderr AOVs). Writes the table into
docs/stability.md between the markers, and docs/charts/stability.json."""
import glob
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, ROOT, compare, load_scene, render, work_dir, write_scene

ESTIMATORS = ["uniform", "cosine", "bsdf", "light", "light-area", "mis"]
SAMPLERS = ["independent", "stratified", "sobol"]
BUDGET = float(os.environ.get("RADIANT_STABILITY_BUDGET", "0.08"))  # seconds per render
CALIBRATION_SPP = 64
MARK_BEGIN, MARK_END = "<!-- stability-table-begin -->", "<!-- stability-table-end -->"


def render_time(exr, ref):
    """The render time from the EXR header (full precision)."""
    return float(compare(exr, ref)["metadata_a"]["render_time_seconds"])


def equal_time_spp(scene, out, estimator, ref):
    exr = os.path.join(out, "calibration.exr")
    t = render(scene, exr, "--estimator", estimator, "--spp", CALIBRATION_SPP, "--no-shadows", "--threads", 1)
    if not t >= 0.02:  # the printed time has 3 decimals: read the header's
        t = render_time(exr, ref)
    per_spp = max(t, 1e-6) / CALIBRATION_SPP
    return int(min(65536, max(1, round(BUDGET / per_spp))))


def row(case, method, spp, t, cmp):
    e, b = cmp["errors"]["overall"], cmp["bias"]
    t = float(cmp["metadata_a"].get("render_time_seconds", t))
    nonfinite = int(cmp["metadata_a"].get("nonfinite_samples", "0")) + e["nonfinite"]
    return {"case": case, "method": method, "spp": spp, "seconds": t, "rel_mse": e["rel_mse"],
            "finite": nonfinite == 0, "bias_rel": b["relative"], "bias_z": b["z"]}


def main():
    out = work_dir()
    rows = []
    for scene in sorted(glob.glob(os.path.join(ROOT, "scenes", "stability", "*.json"))):
        case = os.path.splitext(os.path.basename(scene))[0]
        ref = os.path.join(out, f"stability_ref_{case}.exr")
        render(scene, ref, "--estimator", "analytic", "--spp", 64, "--seed", 99, "--aov", "stderr")
        if case == "gouraud_coarse_highlight":
            # Only a point light: every estimator is exact; the classic modes differ.
            for mode in ("flat", "gouraud", "phong", "reference"):
                exr = os.path.join(out, f"stability_{case}_{mode}.exr")
                t = render(scene, exr, "--shading", mode, "--spp", 64, "--aov", "stderr", "--no-shadows")
                rows.append(row(case, f"shading {mode}", 64, t, compare(exr, ref)))
            continue
        for est in ESTIMATORS:
            spp = equal_time_spp(scene, out, est, ref)
            for smp in SAMPLERS:
                exr = os.path.join(out, f"stability_{case}_{est}_{smp}.exr")
                t = render(scene, exr, "--estimator", est, "--sampler", smp, "--spp", spp, "--no-shadows",
                           "--aov", "stderr", "--threads", 1, "--seed", 5)
                rows.append(row(case, f"{est} / {smp}", spp, t, compare(exr, ref)))
        if case == "point_near_area":
            # The point-light stand-in: the same power (pi A L = 4 pi I) at the quad's centre.
            s = load_scene(scene)
            q = s["lights"][0]
            eu, ev = q["edge_u"], q["edge_v"]
            cr = [eu[1] * ev[2] - eu[2] * ev[1], eu[2] * ev[0] - eu[0] * ev[2], eu[0] * ev[1] - eu[1] * ev[0]]
            area = math.sqrt(sum(c * c for c in cr))
            centre = [q["corner"][i] + 0.5 * (eu[i] + ev[i]) for i in range(3)]
            s["lights"] = [{"type": "point", "position": centre, "intensity": area * q["radiance"] / 4}]
            path = os.path.join(out, "stability_point_stand_in.json")
            write_scene(path, s)
            exr = os.path.join(out, "stability_point_stand_in.exr")
            t = render(path, exr, "--spp", 64, "--aov", "stderr", "--no-shadows")
            rows.append(row(case, "point-light stand-in", 64, t, compare(exr, ref)))
        print(f"{case}: done")
    with open(os.path.join(CHARTS, "stability.json"), "w") as f:
        json.dump(rows, f, indent=1)
    table = ["| case | method | spp | time (s) | rel. MSE | all finite | bias (rel.) | bias z |",
             "|---|---|---:|---:|---:|:---:|---:|---:|"]
    for r in rows:
        table.append(f"| {r['case']} | {r['method']} | {r['spp']} | {r['seconds']:.3f} | {r['rel_mse']:.3g} | "
                     f"{'yes' if r['finite'] else '**no**'} | {r['bias_rel']:+.3g} | {r['bias_z']:+.2f} |")
    doc = os.path.join(ROOT, "docs", "stability.md")
    text = open(doc).read() if os.path.exists(doc) else f"# Stability study\n\n{MARK_BEGIN}\n{MARK_END}\n"
    block = MARK_BEGIN + "\n" + "\n".join(table) + "\n" + MARK_END
    text = re.sub(re.escape(MARK_BEGIN) + ".*?" + re.escape(MARK_END), lambda m: block, text, flags=re.S)
    with open(doc, "w") as f:
        f.write(text)
    print(f"wrote {doc} ({len(rows)} rows)")


if __name__ == "__main__":
    main()
