#!/usr/bin/python3
"""Efficiency against mis for a sweep of light samples per hit and the
adaptive rule (docs/estimators.md, "How many samples per hit").

For each scene: a converged reference (built once, with --threads 2), then
for each configuration the CPU time of the child process (user + sys, one
thread) at N spp minus that of a 1-spp run, the best of ROUNDS interleaved
runs, and the relMSE of the N-spp image against the reference (`radiant
compare`, overall rel_mse). Efficiency = 1 / (relMSE x CPU s), printed
relative to the first configuration (default mis): the ratio of times to
equal relMSE. Only CPU time enters, so other jobs' load on a shared machine
moves the figures much less than wall time would.

    /usr/bin/python3 bench/charts/cv_samples.py [--scenes quad_occlusion,...]
        [--config 'label=[bin=PATH] flags' ...] [--rounds 3] [--json out.json]

Writes the figures as JSON (default: $RADIANT_BENCH_OUT/cv_samples.json).
"""
import argparse
import json
import os
import shlex
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, compare, radiant_binary, radiant_cpu_seconds, work_dir, write_json

# scene file, spp list, reference flags (seed 4321), extra flags for every render
SCENES = {
    "quad_occlusion": ("scenes/bench/quad_occlusion.json", [256, 512],
                       ["--spp", "4096", "--estimator", "cv", "--light-samples", "16"], []),
    "default": ("scenes/default.json", [256],
                ["--spp", "1024", "--estimator", "cv", "--light-samples", "16"], ["--resolution", "128", "128"]),
    "mixed_lights": ("scenes/bench/mixed_lights.json", [256],
                     ["--spp", "512", "--estimator", "auto", "--light-samples", "16"], []),
    "hdr_environment": ("scenes/bench/hdr_environment.json", [256],
                        ["--spp", "2048", "--estimator", "mis", "--light-samples", "4"], []),
    # mixed_lights with its constant sky alone (the other lights removed):
    # the per-light probe of auto's choice for an environment on Lambert.
    "mixed_lights_sky": ("scenes/bench/mixed_lights.json#environment", [256],
                         ["--spp", "4096", "--estimator", "mis", "--light-samples", "4"], []),
}


def scene_file(path, out):
    """The scene for `path`; "file#type" is the file with only its lights of
    that type, written to `out`."""
    path, _, only = path.partition("#")
    scene = os.path.join(ROOT, path)
    if not only:
        return scene
    with open(scene) as f:
        desc = json.loads("".join(line for line in f if not line.lstrip().startswith("//")))
    desc["lights"] = [light for light in desc["lights"] if light["type"] == only]
    derived = os.path.join(out, f"{os.path.basename(path)[:-5]}_{only}.json")
    with open(derived, "w") as f:
        json.dump(desc, f)
    return derived
# n = 2 x light samples per control-variate light (fixed), and the adaptive
# rule (n = 2, or 8 where the pixel's earlier samples saw penumbra).
CONFIGS = [
    ("mis ls1", "--estimator mis --light-samples 1"),
    ("auto n2", "--estimator auto --light-samples 1 --cv-samples fixed"),
    ("auto n4", "--estimator auto --light-samples 2 --cv-samples fixed"),
    ("auto n8", "--estimator auto --light-samples 4 --cv-samples fixed"),
    ("auto adaptive", "--estimator auto --light-samples 1 --cv-samples adaptive"),
]


def binary_and_flags(flags):
    """A configuration's flags may start with `bin=PATH` to use another build."""
    if flags.startswith("bin="):
        binary, _, rest = flags.partition(" ")
        return binary[4:], rest
    return None, flags


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--config", action="append", help="label=flags (the first is the baseline)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    configs = [tuple(c.split("=", 1)) for c in a.config] if a.config else CONFIGS
    out = work_dir("cv_samples")
    default_binary = radiant_binary()
    results = {}
    for name in a.scenes.split(","):
        path, spps, ref_flags, extra = SCENES[name]
        scene = scene_file(path, out)
        ref = os.path.join(out, f"reference_{name}.exr")
        if not os.path.exists(ref):
            t = radiant_cpu_seconds(["render", scene, "-o", ref, "--quiet", "--seed", "4321", "--threads", "2",
                             *ref_flags, *extra])
            print(f"{name}: reference {' '.join(ref_flags)} in {t:.1f} CPU s", flush=True)
        best = {}  # (label, spp) -> least CPU s over the rounds
        for _ in range(a.rounds):
            for label, flags in configs:  # interleaved: each round runs every configuration once
                binary, flags = binary_and_flags(flags)
                os.environ["RADIANT"] = binary or default_binary
                for spp in [1] + spps:
                    img = os.path.join(out, f"{name}_{label.replace(' ', '_')}_{spp}.exr")
                    t = radiant_cpu_seconds(["render", scene, "-o", img, "--quiet", "--threads", "1", "--seed", "7",
                                     "--spp", spp, *shlex.split(flags), *extra])
                    best[(label, spp)] = min(t, best.get((label, spp), t))
        rows = {}
        for spp in spps:
            for label, _ in configs:
                img = os.path.join(out, f"{name}_{label.replace(' ', '_')}_{spp}.exr")
                e = compare(img, ref)["errors"]["overall"]["rel_mse"]
                t = best[(label, spp)] - best[(label, 1)]
                rows.setdefault(str(spp), {})[label] = {"cpu_s": t, "rel_mse": e, "efficiency": 1.0 / (e * t)}
            base = rows[str(spp)][configs[0][0]]["efficiency"]
            for label, r in rows[str(spp)].items():
                r["relative"] = r["efficiency"] / base
                print(f"{name:16s} {spp:4d} spp  {label:24s} {r['cpu_s']:6.2f} s  relMSE {r['rel_mse']:.3e}  "
                      f"x{r['relative']:.2f}", flush=True)
        results[name] = rows
        write_json(a.json or os.path.join(out, "cv_samples.json"), results)
    print(f"load average at the end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
