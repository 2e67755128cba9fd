#!/usr/bin/python3
"""Per-sample breakdown of a one-thread render by stage, from `perf record`.

    bench/perf/profile_stages.py SCENE.json [SCENE.json ...] [--radiant BIN]
        [--spp 64] [--freq 999] [--resolution W H] [--json OUT.json]

For each scene, `radiant render --threads 1` runs twice under
`perf record -F FREQ -g`: at --spp and at 1 spp. perf samples the process's
own CPU time (cpu-clock), so the counts do not depend on what else the
machine runs. Every sampled function is put in one stage (STAGES below, by
shared object and symbol name); the 1-spp counts are subtracted from the
--spp counts, which removes start-up, scene loading, the BVH build and the
output file, and leaves (spp - 1) samples per pixel of rendering. The table
gives each stage's share of that and its nanoseconds per camera sample.
Functions the compiler inlined are counted in their caller (Release builds
have no inline records): a stage is "code whose symbol is X", e.g. the BSDF
calls that survived inlining. Build with -DRADIANT_FRAME_POINTERS=ON for
usable call graphs in `perf report -g` (the stage table does not need them).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import load_scene, radiant_binary, write_json  # noqa: E402

# (stage, shared-object regex, symbol regex); the first match wins.
STAGES = [
    ("Embree traversal", r"libembree", r""),
    ("Embree traversal", r"^radiant$", r"EmbreeScene::|intersect_packets|occluded_packets|load_rays|load_packet|to_embree"),
    ("camera rays", r"^radiant$", r"Camera::"),
    ("sampler", r"^radiant$", r"Sampler|sobol|Sobol|owen|Owen"),
    ("hit records (make_hit)", r"^radiant$", r"Scene::make_hit|Scene::intersect|Scene::build_hits|Scene::surface_hits|triangle_hits4|gather4|Frame::"),
    ("shadow / spawn ray setup", r"^radiant$", r"Scene::shadow_ray|Scene::spawn_ray|offset_ray"),
    ("BSDF", r"^radiant$", r"Lambert|Phong|Ggx|GGX|Ashikhmin|DiffuseLobe|Bsdf|bsdf|square_to_cosine"),
    ("control variate (U, coefficients)", r"^radiant$", r"ControlVariates|analytic::|ClosedForm|polygon_reflection|portable_atan2"),
    ("light sampling", r"^radiant$", r"Light|Spherical|spherical|rectangle_|triangle_|sample_local|light|Distribution"),
    ("libm (acos, sincos, ...)", r"^libm", r""),
    ("estimator glue", r"^radiant$", r"Integrator|power_heuristic|reflected|estimat"),
    ("film accumulation", r"^radiant$", r"Film::|film|Aov"),
    ("scheduling (tiles, TBB)", r"^(radiant|libtbb.*)$", r"Tile|tbb|render_film|plan|pass_|Stop|render"),
    ("kernel (page faults, timer)", r"kernel", r""),
]
OTHER = "other"


def stage_of(dso, sym):
    for stage, dso_re, sym_re in STAGES:
        if re.search(dso_re, dso) and re.search(sym_re, sym):
            return stage
    return OTHER


def record(radiant, scene, spp, freq, work, extra):
    data = os.path.join(work, f"perf_{spp}.data")
    exr = os.path.join(work, "out.exr")
    subprocess.run(["perf", "record", "-q", "-F", str(freq), "-g", "-o", data, radiant, "render", scene,
                    "-o", exr, "--spp", str(spp), "--threads", "1", "--quiet"] + extra,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    out = subprocess.run(["perf", "report", "-i", data, "--no-children", "-g", "none", "--stdio",
                          "-F", "sample,dso,sym"], check=True, capture_output=True, text=True).stdout
    counts = {}
    for line in out.splitlines():
        m = re.match(r"\s*(\d+)\s+(\S+)\s+\[[.k]\]\s+(.*?)\s*$", line)
        if not m:
            continue
        stage = stage_of(m.group(2), m.group(3))
        counts[stage] = counts.get(stage, 0) + int(m.group(1))
    return counts


def profile(radiant, scene, spp, freq, resolution=None):
    w, h = resolution or load_scene(scene)["camera"].get("resolution", [384, 384])
    extra = ["--resolution", str(w), str(h)] if resolution else []
    with tempfile.TemporaryDirectory() as work:
        full = record(radiant, scene, spp, freq, work, extra)
        one = record(radiant, scene, 1, freq, work, extra)
    samples = w * h * (spp - 1)
    stages = {}
    for stage in [s for s, _, _ in STAGES] + [OTHER]:
        n = max(0, full.get(stage, 0) - one.get(stage, 0))
        if n:
            stages[stage] = n
    total = sum(stages.values())
    return {"scene": scene, "spp": spp, "freq": freq, "camera_samples": samples,
            "render_cpu_seconds": total / freq, "ns_per_sample": 1e9 * total / freq / samples,
            "stages": {k: {"share": v / total, "ns_per_sample": 1e9 * v / freq / samples}
                       for k, v in stages.items()}}


def markdown(results):
    names = [os.path.splitext(os.path.basename(r["scene"]))[0] for r in results]
    order = [s for s, _, _ in STAGES] + [OTHER]
    stages = [s for s in dict.fromkeys(order) if any(s in r["stages"] for r in results)]
    lines = ["| stage | " + " | ".join(names) + " |", "|---|" + "---:|" * len(names)]
    for s in stages:
        cells = []
        for r in results:
            v = r["stages"].get(s)
            cells.append(f"{100 * v['share']:.1f}% ({v['ns_per_sample']:.0f} ns)" if v else "-")
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    lines.append("| **ns per camera sample** | " + " | ".join(f"**{r['ns_per_sample']:.0f}**" for r in results) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--radiant")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--freq", type=int, default=999)
    ap.add_argument("--resolution", type=int, nargs=2, metavar=("W", "H"),
                    help="overrides every scene's camera resolution (more samples per stage)")
    ap.add_argument("--json")
    a = ap.parse_args()
    if a.spp < 2:
        sys.exit("profile_stages: --spp must be at least 2")
    radiant = radiant_binary(a.radiant)
    results = [profile(radiant, s, a.spp, a.freq, a.resolution) for s in a.scenes]
    print(markdown(results))
    if a.json:
        write_json(a.json, results)


if __name__ == "__main__":
    main()
