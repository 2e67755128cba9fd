#!/usr/bin/python3
"""Peer benchmark: radiant against Embree's own tutorial path tracer.

What it measures
----------------
Samples per second (camera samples, i.e. width * height * spp * frames /
seconds) of `pathtracer` from Debian's `embree-tools` (Embree 3.13) and of
`radiant render`, on the same model, camera, light and resolution, with all
threads and with one thread. Each figure is the best of --repeat runs
(default 3); the two renderers run alternately so that load from other
processes on the machine hits both alike. The ratio is radiant / tutorial:
above 1 means radiant is faster per sample.

Wall-clock rates suffer when other processes share the cores. The script
therefore also gives a one-thread rate per CPU second, which they hardly
move: for each renderer, the CPU time (user + system, from the child's
rusage) of a whole run at spp * frames samples per pixel minus that of a run
at 1 spp, divided into the extra samples (start-up, scene load, BVH build and
image writing cancel out). It records the 1-minute load average before and
after, next to the CPU count.

    /usr/bin/python3 bench/peers/peer_embree.py [--json OUT] [--radiant BIN]
        [--size 512] [--spp 4] [--frames 4] [--repeat 3]

The script installs `embree-tools` with apt-get (with sudo when not root)
when it is missing. The radiant binary is --radiant, else $RADIANT, else
build/radiant. Images and logs go to $RADIANT_BENCH_OUT (default
build-bench-out/)/peer_embree/. A run takes well under a minute.

The scene, on both sides
------------------------
- Model: /usr/share/doc/embree3/models/cornell_box.obj with its
  cornell_box.mtl: 34 triangles, Lambert walls with Kd 1 (white), (1,0,0),
  (0,1,0); Ks 0. The OBJ's light quad and front wall have their `f` lines
  commented out, so no geometry emits and the box is open towards the camera.
  The "light" material's Ka is not emission in either renderer.
- Camera and light: cornell_box.ecs, `-vp 278 273 -800 -vi 278 273 0 -vu 0 1 0
  -fov 37 -pointlight 213 300 227 100000 100000 100000`. The tutorial's
  camera is right-handed by default and its -fov is vertical, as radiant's
  fov_y: the two images have the same framing and the red wall on the left
  (no mirroring needed).
- radiant: scenes/bench/embree_cornell.json, the same OBJ by absolute path
  (its MTL Kd becomes Lambert), camera position/look_at/up/fov_y 37, a
  `point` light of intensity 100000 W/sr with inverse-square falloff,
  estimator `light`, sampler `independent`, 1 spp per pass.
- Units: the tutorial's point light returns weight = I / d^2 for a light
  sample and shades with Kd/pi * cos(theta_i), which is exactly radiant's
  point light (intensity in W/sr, falloff 1/d^2) on a Lambert BRDF of albedo
  Kd. Both therefore compute the same radiance; the tutorial writes it as an
  8-bit value floor(255.01 * clamp(L, 0, 1)) with no gamma, radiant as a
  linear float EXR (and an sRGB PNG preview).
- Settings: both jitter one camera ray uniformly in the pixel per sample (box
  filter). The tutorial renders --frames frames of --spp samples per pixel
  after one warm-up frame (`--benchmark 1 FRAMES --legacy`, accumulation on);
  radiant renders one image of spp * frames samples per pixel. The tutorial's
  time is frames / the mean of its per-frame fps (BENCHMARK_RENDER_AVG);
  radiant's is render_seconds from --stats-json (rendering only: scene load
  and BVH build are excluded on both sides; the tutorial builds its BVH in
  the warm-up frame).

What each renderer traces per sample
------------------------------------
- Tutorial: Debian builds the tutorials' scalar C++ path (no ISPC, no AVX
  in the tutorial code): single rays only (rtcIntersect1, rtcOccluded1),
  one pixel sample after another, in small pixel tiles spread over TBB.
  With --max-path-length 1 it traces one camera ray, then at
  the hit one shadow ray (rtcOccluded1, through its transparency filter
  callback) to each light, here the one point light, whatever the sign of
  cos(theta_i). It also draws a time sample (motion blur) and samples the
  OBJ material's BRDF for a continuation direction, but the loop ends before
  that ray is traced: no BSDF ray. Its ray counter reports exactly 2 rays
  per sample on this scene.
- radiant with a delta light only: one camera ray (a 16x16 tile's camera
  rays go to Embree together, as single rays) and one shadow ray (also
  rtcOccluded1) per hit that faces the light: none where cos(theta_i) <= 0,
  about 10% of the hits here. No BSDF ray in any estimator, since there is
  no extended light. The JSON records both ray counts.

Image correspondence
--------------------
Both renderers render the image once more at spp * frames samples per pixel
(tutorial: `-o` of one frame). The script writes tutorial.png, radiant.png
(radiant's linear radiance in the tutorial's encoding: clamp to [0, 1],
times 255.01, truncated, no gamma), radiant_srgb.png (radiant's own preview)
and side_by_side.png (tutorial left, radiant right), and compares the two
8-bit linear images over the pixels neither clips (about 98%; the top of the
short block, 135 units under the light, is brighter than 1):
mean_luminance_ratio (radiant / tutorial, sums of Rec. 709 luminance),
median_pixel_ratio (per pixel, over pixels of value >= 16/255), and the
fraction of pixels that differ by more than 2/255 + 2% (shadow and
silhouette edges, where the jittered samples fall differently).

Figures in the JSON (--json OUT)
--------------------------------
width, height, spp_per_frame, frames, spp_total (= spp_per_frame * frames),
triangles; for T in all, 1: embree_pathtracer_samples_per_second_threads_T,
radiant_samples_per_second_threads_T, ratio_radiant_over_embree_threads_T,
and radiant_rays_per_second_threads_T; the CPU-time figures
embree_pathtracer_samples_per_cpu_second_threads_1,
radiant_samples_per_cpu_second_threads_1 and
ratio_radiant_over_embree_cpu_threads_1; cpu_count,
load_average_1min_before, load_average_1min_after;
embree_pathtracer_rays_per_sample,
radiant_rays_per_sample (camera + shadow), radiant_shadow_rays_per_sample,
threads_all_count (threads radiant used for "all"), and the image figures
mean_luminance_ratio_radiant_over_embree, median_pixel_ratio_radiant_over_embree,
compared_pixel_fraction, differing_pixel_fraction.
"""
import argparse
import json
import os
import re
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, ensure_package, radiant_binary, work_dir  # noqa: E402

MODELS = "/usr/share/doc/embree3/models"
ECS = os.path.join(MODELS, "cornell_box.ecs")
SCENE = os.path.join(ROOT, "scenes", "bench", "embree_cornell.json")
PACKAGE = "embree-tools"


def ensure_pathtracer():
    pathtracer = ensure_package(PACKAGE, "pathtracer", "peer_embree")
    if not os.path.exists(ECS):
        sys.exit(f"peer_embree: {ECS} is missing (it ships with {PACKAGE})")
    return pathtracer


def run_logged(cmd, log, keep_output=True):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    with open(log, "a") as f:
        f.write("$ " + " ".join(str(c) for c in cmd) + "\n")
        f.write(p.stdout + p.stderr + "\n" if keep_output else "(output not logged)\n")
    if p.returncode != 0:
        sys.exit(f"peer_embree: {' '.join(str(c) for c in cmd)} failed ({p.returncode}):\n"
                 f"{p.stdout}{p.stderr}")
    return p.stdout + p.stderr


def thread_flags(threads):
    return [] if threads == 0 else ["--threads", threads]


def embree_run(pt, a, threads, log):
    """One benchmark run of the tutorial; returns (samples/s, rays/sample)."""
    text = run_logged([pt, "-c", ECS, "--max-path-length", 1, "--spp", a.spp, "--size", a.size, a.size,
                *thread_flags(threads), "--benchmark", 1, a.frames, "--legacy"], log)
    fps = float(re.search(r"BENCHMARK_RENDER_AVG ([0-9.eE+-]+)", text).group(1))
    mrays = float(re.search(r"BENCHMARK_RENDER_MRAYPS_AVG ([0-9.eE+-]+)", text).group(1))
    samples_per_frame = a.size * a.size * a.spp
    return samples_per_frame * fps, mrays * 1e6 / (samples_per_frame * fps)


def radiant_run(rb, a, threads, out, log):
    stats = os.path.join(out, "radiant_stats.json")
    run_logged([rb, "render", SCENE, "-o", os.path.join(out, "radiant_bench.exr"), "--quiet",
         "--resolution", a.size, a.size, "--spp", a.spp * a.frames, "--threads", threads,
         "--stats-json", stats], log)
    with open(stats) as f:
        return json.load(f)


def cpu_seconds(cmd, log):
    """User + system CPU time of one run of cmd (its own rusage)."""
    with open(log, "a") as f:
        f.write("$ " + " ".join(str(c) for c in cmd) + "   (CPU time only)\n")
        p = subprocess.Popen([str(c) for c in cmd], stdout=subprocess.DEVNULL, stderr=f)
        _, status, usage = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit(f"peer_embree: {' '.join(str(c) for c in cmd)} failed (see {log})")
    return usage.ru_utime + usage.ru_stime


def cpu_rates(pt, rb, a, out, log):
    """Samples per CPU second on one thread, from the CPU time of a run at
    spp * frames minus that of a run at 1 spp (start-up, load, build and
    writing cancel out). Other processes on the machine barely move it."""
    spp = a.spp * a.frames
    ppm = os.path.join(out, "cpu_tutorial.ppm")
    exr = os.path.join(out, "cpu_radiant.exr")
    tutorial = lambda n: [pt, "-c", ECS, "--max-path-length", 1, "--spp", n, "--size", a.size, a.size,
                          "--threads", 1, "-o", ppm]
    radiant = lambda n: [rb, "render", SCENE, "-o", exr, "--quiet", "--resolution", a.size, a.size,
                         "--spp", n, "--threads", 1]
    best_e = best_r = 0.0
    extra = a.size * a.size * (spp - 1)
    for _ in range(a.repeat):
        best_e = max(best_e, extra / (cpu_seconds(tutorial(spp), log) - cpu_seconds(tutorial(1), log)))
        best_r = max(best_r, extra / (cpu_seconds(radiant(spp), log) - cpu_seconds(radiant(1), log)))
    return {"embree_pathtracer_samples_per_cpu_second_threads_1": best_e,
            "radiant_samples_per_cpu_second_threads_1": best_r,
            "ratio_radiant_over_embree_cpu_threads_1": best_r / best_e}


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields = re.match(rb"P6\s+(\d+)\s+(\d+)\s+(\d+)\s", data)
    w, h, maxval = (int(x) for x in fields.groups())
    if maxval != 255:
        sys.exit(f"peer_embree: {path}: expected an 8-bit PPM")
    return np.frombuffer(data[fields.end():fields.end() + w * h * 3], np.uint8).reshape(h, w, 3)


def read_exr(path, log):
    """Linear RGB of an EXR as floats, top row first (oiiotool --dumpdata)."""
    text = run_logged(["oiiotool", "--dumpdata", path], log, keep_output=False)
    w, h = (int(x) for x in re.search(r":\s*(\d+) x\s*(\d+), 3 channel", text).groups())
    img = np.zeros((h, w, 3))
    for m in re.finditer(r"Pixel \((\d+), (\d+)\): (\S+) (\S+) (\S+)", text):
        img[int(m.group(2)), int(m.group(1))] = [float(m.group(3)), float(m.group(4)), float(m.group(5))]
    return img


def save_png(path, rgb8):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.imsave(path, rgb8)


def compare_images(pt, rb, a, out, log):
    spp = a.spp * a.frames
    ppm = os.path.join(out, "tutorial.ppm")
    run_logged([pt, "-c", ECS, "--max-path-length", 1, "--spp", spp, "--size", a.size, a.size, "-o", ppm], log)
    exr = os.path.join(out, "radiant.exr")
    run_logged([rb, "render", SCENE, "-o", exr, "--preview", os.path.join(out, "radiant_srgb.png"),
         "--quiet", "--resolution", a.size, a.size, "--spp", spp], log)
    e8 = read_ppm(ppm)
    r = read_exr(exr, log)
    r8 = (255.01 * np.clip(r, 0.0, 1.0)).astype(np.uint8)  # the tutorial's encoding
    save_png(os.path.join(out, "tutorial.png"), e8)
    save_png(os.path.join(out, "radiant.png"), r8)
    gap = np.full((a.size, 8, 3), 255, np.uint8)
    save_png(os.path.join(out, "side_by_side.png"), np.concatenate([e8, gap, r8], axis=1))

    # Both images in the tutorial's 8-bit encoding, so that quantisation
    # biases neither side; pixels either renderer clips are left out.
    keep = (e8.max(axis=2) < 255) & (r.max(axis=2) < 1.0)
    lum = np.array([0.2126, 0.7152, 0.0722])
    e, q = e8.astype(np.float64), r8.astype(np.float64)
    ratio = float((q[keep] @ lum).sum() / (e[keep] @ lum).sum())
    bright = keep & (e8.max(axis=2) >= 16)  # away from the quantisation floor
    pixel_ratio = float(np.median(q.max(axis=2)[bright] / e.max(axis=2)[bright]))
    differing = keep & (np.abs(q - e).max(axis=2) > 2 + 0.02 * e.max(axis=2))
    return {"mean_luminance_ratio_radiant_over_embree": ratio,
            "median_pixel_ratio_radiant_over_embree": pixel_ratio,
            "compared_pixel_fraction": float(keep.mean()),
            "differing_pixel_fraction": float(differing.sum() / max(1, keep.sum()))}


def main():
    ap = argparse.ArgumentParser(description="radiant against Embree's tutorial path tracer")
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--radiant", help="radiant binary")
    ap.add_argument("--size", type=int, default=512, help="square image size")
    ap.add_argument("--spp", type=int, default=4, help="samples per pixel per tutorial frame")
    ap.add_argument("--frames", type=int, default=4, help="timed tutorial frames")
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (best is kept)")
    a = ap.parse_args()

    pt = ensure_pathtracer()
    rb = radiant_binary(a.radiant)
    out = work_dir("peer_embree")
    log = os.path.join(out, "log.txt")
    open(log, "w").close()

    fig = {"cpu_count": os.cpu_count(), "load_average_1min_before": os.getloadavg()[0],
           "width": a.size, "height": a.size, "spp_per_frame": a.spp, "frames": a.frames,
           "spp_total": a.spp * a.frames, "repeat": a.repeat}
    for threads, tag in ((0, "all"), (1, "1")):
        best_e, best_r, e_rays, stats = 0.0, None, 0.0, None
        for _ in range(a.repeat):
            sps, rps = embree_run(pt, a, threads, log)
            if sps > best_e:
                best_e, e_rays = sps, rps
            s = radiant_run(rb, a, threads, out, log)
            if best_r is None or s["samples_per_second"] > best_r["samples_per_second"]:
                best_r = s
        fig[f"embree_pathtracer_samples_per_second_threads_{tag}"] = best_e
        fig[f"radiant_samples_per_second_threads_{tag}"] = best_r["samples_per_second"]
        fig[f"radiant_rays_per_second_threads_{tag}"] = best_r["rays_per_second"]
        fig[f"ratio_radiant_over_embree_threads_{tag}"] = best_r["samples_per_second"] / best_e
        if threads == 0:
            fig["threads_all_count"] = best_r["threads"]
        fig["embree_pathtracer_rays_per_sample"] = e_rays
        n = best_r["camera_samples"]
        fig["radiant_rays_per_sample"] = best_r["rays"]["total"] / n
        fig["radiant_shadow_rays_per_sample"] = best_r["rays"]["shadow"] / n
        fig["triangles"] = best_r["triangles"]
    fig.update(cpu_rates(pt, rb, a, out, log))
    fig["load_average_1min_after"] = os.getloadavg()[0]
    fig.update(compare_images(pt, rb, a, out, log))

    print(f"radiant vs Embree tutorial pathtracer (cornell_box.obj, point light), "
          f"{a.size}x{a.size}, {a.spp * a.frames} spp, best of {a.repeat}")
    print("| threads | Embree pathtracer samples/s | radiant samples/s | radiant / Embree |")
    print("|---|---|---|---|")
    for tag in ("all", "1"):
        label = f"all ({fig['threads_all_count']})" if tag == "all" else tag
        print(f"| {label} | {fig[f'embree_pathtracer_samples_per_second_threads_{tag}'] / 1e6:.2f} M "
              f"| {fig[f'radiant_samples_per_second_threads_{tag}'] / 1e6:.2f} M "
              f"| {fig[f'ratio_radiant_over_embree_threads_{tag}']:.2f} |")
    print(f"| 1, per CPU second | {fig['embree_pathtracer_samples_per_cpu_second_threads_1'] / 1e6:.2f} M "
          f"| {fig['radiant_samples_per_cpu_second_threads_1'] / 1e6:.2f} M "
          f"| {fig['ratio_radiant_over_embree_cpu_threads_1']:.2f} |")
    print(f"load average (1 min) {fig['load_average_1min_before']:.1f} before, "
          f"{fig['load_average_1min_after']:.1f} after, on {fig['cpu_count']} CPUs")
    print(f"rays/sample: Embree {fig['embree_pathtracer_rays_per_sample']:.3f}, "
          f"radiant {fig['radiant_rays_per_sample']:.3f}")
    print(f"images ({out}): mean luminance radiant/Embree "
          f"{fig['mean_luminance_ratio_radiant_over_embree']:.4f} over "
          f"{100 * fig['compared_pixel_fraction']:.1f}% unclipped pixels, "
          f"{100 * fig['differing_pixel_fraction']:.2f}% of them differ by > 2/255 + 2%, "
          f"median pixel ratio {fig['median_pixel_ratio_radiant_over_embree']:.4f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(fig, f, indent=1)


if __name__ == "__main__":
    main()
