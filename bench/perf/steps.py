#!/usr/bin/python3
"""What each optimisation step bought: radiant built at several commits, the
same renders timed in one run.

    bench/perf/steps.py COMMIT[=LABEL] COMMIT[=LABEL] ... [--json OUT] [--repeat 3]
                   [--work build/steps]

Each commit is checked out into its own git worktree under --work and only
its `radiant` binary is built (Release); the worktrees are removed at the
end unless --keep. Then every binary renders each
scene below with one thread; the binaries take turns scene by scene and
repeat by repeat, so other load on the machine hits all alike. A render's
time is the seconds of radiant's stdout line ("wrote ... (WxH, N spp, S s"):
the render loop only, which every version prints. The table gives the best
time of each and its speed relative to the first commit.

Scenes: scenes/default.json (Cornell-like, quad + point + spot light,
16 spp), scenes/bench/quad_occlusion.json at 256x256 (64 spp),
scenes/bench/embree_cornell.json (Embree's Cornell box with a point light,
16 spp), the generated 1M-triangle mesh under the HDR sky (16 spp;
bench/scenes/make_mesh.py, made when missing) and the point-light box
(250k triangles, 512x512, 16 spp; bench/scenes/make_box.py, made when
missing), the delta-light path of the render core (issue 12).
"""
import argparse
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, bench_path  # noqa: E402


def build(commit, work):
    tree = os.path.join(work, commit)
    if not os.path.isdir(tree):
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", tree, commit], check=True,
                       stdout=subprocess.DEVNULL)
    out = os.path.join(tree, "build")
    subprocess.run(["cmake", "-S", tree, "-B", out, "-DCMAKE_BUILD_TYPE=Release", "-DRADIANT_BUILD_BENCH=OFF"],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", out, "-j", str(os.cpu_count()), "--target", "radiant"], check=True,
                   stdout=subprocess.DEVNULL)
    return os.path.join(out, "radiant")


def time_render(binary, scene, extra, out):
    """One-thread render time of `binary` (any step's build; its output format may be older than
    the one common.render_seconds reads, hence the looser pattern)."""
    r = subprocess.run([binary, "render", scene, "-o", out, "--threads", "1", "--quiet"] + extra,
                       capture_output=True, text=True, check=True)
    m = re.search(r"spp, ([0-9.]+) s", r.stdout)
    if not m:
        sys.exit(f"cannot read the time from: {r.stdout}")
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("commits", nargs="+")
    ap.add_argument("--json")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "steps"))
    ap.add_argument("--keep", action="store_true", help="keep the worktrees and their builds")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    mesh = subprocess.run(["/usr/bin/python3", bench_path("scenes", "make_mesh.py"), "--triangles", "1000000",
                           "--out", os.path.join(ROOT, "build", "perf", "meshes")],
                          capture_output=True, text=True, check=True).stdout.split()[1]
    box = subprocess.run(["/usr/bin/python3", bench_path("scenes", "make_box.py"),
                          "--out", os.path.join(ROOT, "build", "perf", "box")],
                         capture_output=True, text=True, check=True).stdout.split()[0]
    scenes = [
        ("cornell", os.path.join(ROOT, "scenes/default.json"), ["--spp", "16"]),
        ("quad_occlusion", os.path.join(ROOT, "scenes/bench/quad_occlusion.json"),
         ["--spp", "64", "--resolution", "256", "256"]),
        ("embree_cornell", os.path.join(ROOT, "scenes/bench/embree_cornell.json"), ["--spp", "16"]),
        ("mesh_1m", mesh, ["--spp", "16"]),
        ("point_light_box", box, ["--spp", "16"]),
    ]
    versions = []
    for spec in args.commits:
        commit, _, label = spec.partition("=")
        sha = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", commit], capture_output=True, text=True,
                             check=True).stdout.strip()
        print(f"building {sha} ({label or commit})", flush=True)
        versions.append({"commit": sha, "label": label or commit, "binary": build(sha, args.work)})
    best = {(v["commit"], s[0]): float("inf") for v in versions for s in scenes}
    for _ in range(args.repeat):
        for name, path, extra in scenes:
            for v in versions:
                t = time_render(v["binary"], path, extra, os.path.join(args.work, "render.exr"))
                best[(v["commit"], name)] = min(best[(v["commit"], name)], t)
    head = "| step | commit | " + " | ".join(f"{s[0]} s (speed-up)" for s in scenes) + " |"
    print("\n" + head)
    print("|" + "---|" * (2 + len(scenes)))
    result = {"scenes": [s[0] for s in scenes], "versions": []}
    for v in versions:
        cells = []
        row = {"commit": v["commit"], "label": v["label"]}
        for name, _, _ in scenes:
            t = best[(v["commit"], name)]
            base = best[(versions[0]["commit"], name)]
            cells.append(f"{t:.3f} (x{base / t:.2f})")
            row[f"{name}_render_seconds"] = t
            row[f"{name}_speedup_over_first"] = base / t
        result["versions"].append(row)
        print(f"| {v['label']} | {v['commit']} | " + " | ".join(cells) + " |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    if not args.keep:
        for v in versions:
            subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", os.path.join(args.work, v["commit"])],
                           check=False)


if __name__ == "__main__":
    main()
