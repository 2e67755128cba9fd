#!/usr/bin/python3
"""Several builds of radiant (compiler flags, ISA levels) on the same
renders, in one run: samples per second of CPU time and whether the pixels
are the same as the first build's.

    bench/perf/flags.py LABEL=BINARY [LABEL=BINARY ...] [--repeat 3] [--spp 64]
                        [--box SCENE.json] [--json OUT.json]

Scenes: the point-light box (bench/scenes/make_box.py, 250k triangles,
512x512; made when --box is not given), scenes/bench/quad_occlusion.json at
256x256 and scenes/default.json, all with one thread. Each render runs at
--spp and at 1 spp; its cost is the CPU seconds (user + system, from the
kernel's accounting of the child) of the first minus those of the second,
which removes start-up, loading and writing the file and is not lengthened
by other processes waiting for the same cores (on a shared machine wall time
is). samples/s = (spp - 1) x pixels / that difference; the best of --repeat,
the binaries taking turns. The pixels: `compare --json` of each build's
--spp render of every scene against the first build's; "identical" means
an MSE of exactly 0 in every channel.
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, bench_path, compare, work_dir, write_json  # noqa: E402


def cpu_seconds(args):
    """Runs a command; returns the CPU seconds its process used."""
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"flags: {' '.join(args)} failed: {p.stderr.read().decode()}")
    return usage.ru_utime + usage.ru_stime


def scenes(box):
    if not box:
        box = subprocess.run(["/usr/bin/python3", bench_path("scenes", "make_box.py")], check=True,
                             capture_output=True, text=True).stdout.split()[0]
    return [("box_250k", box, (512, 512)),
            ("quad_occlusion", os.path.join(ROOT, "scenes/bench/quad_occlusion.json"), (256, 256)),
            ("default", os.path.join(ROOT, "scenes/default.json"), (384, 384))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("builds", nargs="+", help="LABEL=BINARY")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--box")
    ap.add_argument("--json")
    a = ap.parse_args()
    builds = [b.split("=", 1) for b in a.builds]
    work = work_dir("flags")
    rows = {label: {} for label, _ in builds}
    for name, scene, (w, h) in scenes(a.box):
        best = {label: float("inf") for label, _ in builds}
        for _ in range(a.repeat):
            for label, binary in builds:
                out = os.path.join(work, f"{label}_{name}.exr")
                base = [binary, "render", scene, "--threads", "1", "--quiet", "--resolution", str(w), str(h)]
                full = cpu_seconds(base + ["-o", out, "--spp", str(a.spp)])
                one = cpu_seconds(base + ["-o", os.path.join(work, "one.exr"), "--spp", "1"])
                best[label] = min(best[label], max(full - one, 1e-9))
        first = builds[0][0]
        for label, _ in builds:
            errors = compare(os.path.join(work, f"{first}_{name}.exr"), os.path.join(work, f"{label}_{name}.exr"))["errors"]
            mse = max(e["mse"] for e in errors.values())
            rows[label][name] = {"samples_per_second": (a.spp - 1) * w * h / best[label],
                                 "cpu_seconds": best[label], "mse_vs_first": mse}
    names = list(next(iter(rows.values())))
    print("| build | " + " | ".join(f"{n} Msamples/s (vs first)" for n in names) + " | pixels vs first |")
    print("|---|" + "---:|" * len(names) + "---|")
    for label, _ in builds:
        cells = [f"{rows[label][n]['samples_per_second'] * 1e-6:.3f} "
                 f"(x{rows[label][n]['samples_per_second'] / rows[builds[0][0]][n]['samples_per_second']:.3f})"
                 for n in names]
        same = all(rows[label][n]["mse_vs_first"] == 0 for n in names)
        print(f"| {label} | " + " | ".join(cells) + f" | {'identical' if same else 'differ'} |")
    if a.json:
        write_json(a.json, rows)


if __name__ == "__main__":
    main()
