#!/usr/bin/python3
"""Scaling benchmarks of `radiant render`: threads, triangle count, image size.

    bench/perf/scaling.py [--radiant build/radiant] [--json OUT.json] [--quick]
                     [--repeats 3] [--work build/perf] [--only threads,triangles,image]
                     [--wait-quiet SECONDS]

Every figure is the best (minimum time) of `--repeats` runs (default 3),
measured with bench/perf/end_to_end.py's harness (`--stats-json` plus
`/usr/bin/time -v`); memory is the largest over the runs. The whole default
run takes ~3 minutes on 2 cores shared with other work; the 2M-triangle OBJ
is generated once (~10 s) and cached under WORK/meshes. `--quick` (one run
each, fewer sizes) takes about a minute.

1. Threads (`threads`): each of the three end-to-end scenes (cornell =
   scenes/default.json 384x384 4 spp, mesh_1m = the generated 1M-triangle
   object under the HDR sky 256x256 8 spp, glossy = scenes/bench/glossy_phong.json
   256x256 16 spp) with `--threads 1` and `--threads 0` (all cores; N = the
   `threads` radiant reports). The two settings alternate run by run, so
   that load from other processes hits both alike.
   - `t1_render_seconds`, `tn_render_seconds`: render loop, best run
   - `speedup` = T1 / TN
   - `efficiency` = T1 / (N TN) (1 = perfect scaling; the issue asks >= 0.9)
   - `cpu_utilisation` = user CPU seconds / (N wall seconds) of the TN run
     (the whole process, loading included): well below 1 with a low
     efficiency means the cores were not free (other processes), not that
     radiant idles
   - from /proc/PID/task/TID/schedstat sampled every 5 ms over the middle
     70% of the render (the render ends when the --stats-json file appears):
     `tn_runnable_fraction` = (on-CPU + run-queue wait) / (N x elapsed) of the
     N-thread run: the share of the N threads' time they had work (1 = no
     thread ever idled or blocked; below 1 is radiant's own imbalance or
     serial work); `tn_runqueue_wait_fraction` = the part of it spent waiting
     for a core that other processes held; `render_cpu_work_ratio` = CPU
     seconds the render took on 1 thread / on N threads (below 1 when
     threading adds work: contention, spinning, false sharing);
     `efficiency_idle_estimate` = render_cpu_work_ratio x tn_runnable_fraction,
     what the efficiency would be on an otherwise idle machine (it equals
     the measured efficiency when nothing else runs)
   - `busy_fraction_before`: the fraction of the cores other processes kept
     busy just before (/proc/stat over 1 s). The efficiency is only
     meaningful when this is near 0; `--wait-quiet SECONDS` waits up to that
     long for it to drop below 0.25 before each scene.
2. Triangle count (`triangles`): the same bumpy object (bench/scenes/make_mesh.py)
   at 10k, 30k, 100k, 300k, 1M and 2M triangles (exact counts 12 n^2, plus the
   2-triangle floor), same camera, 256x256, 4 spp:
   `render_seconds`, `load_seconds` (OBJ parse + mesh build), `bvh_build_seconds`,
   `peak_rss_bytes` (getrusage max RSS) and, from a 5 ms poll of
   /proc/PID/statm, the anonymous memory (RSS minus file-backed pages, i.e.
   without the ~85 MB of mapped shared libraries):
   `anon_load_peak_bytes` (max before the BVH build starts),
   `anon_render_bytes` (median over the middle 60% of the render: what stays
   resident while tracing). Linear fits against the triangle count give
   `peak_rss_bytes_per_triangle` (the documented bytes-per-triangle figure:
   slope of peak RSS), `render_bytes_per_triangle` (slope of the resident
   memory while rendering), `load_peak_bytes_per_triangle`, and the
   intercepts (`*_intercept_bytes`, the cost of an empty scene); also
   `load_seconds_per_million_triangles`, `bvh_build_seconds_per_million_triangles`.
3. Image size (`image`): scenes/default.json at 64^2, 128^2, 256^2, 512^2 and
   1024^2, 2 spp: `render_seconds` and `nanoseconds_per_pixel`
   = render_seconds / (W H) * 1e9 (should be flat: the per-pixel work does not
   depend on the image size; the smallest images show thread start-up and
   tile-imbalance overhead: 64^2 is only 16 tiles of 16x16 for 2 threads).

Memory per triangle: what the figures are made of
-------------------------------------------------
Measured on the bumpy mesh (V = T/2 vertices: every vertex in ~6 triangles),
radiant as of commit d2db8d9, Embree 3.13.5, glibc malloc:

| part | bytes/triangle | where |
|------|---------------:|-------|
| positions (12 B/vertex, + 1 padding vertex) | 6.0 | TriangleMesh::positions, shared with Embree (rtcSetSharedGeometryBuffer) |
| normals (12 B/vertex) | 6.0 | TriangleMesh::normals (radiant interpolates them; Embree never sees them) |
| indices (3 x 4 B) | 12.0 | TriangleMesh::indices, shared with Embree |
| uvs | 0 (4.2 allocated) | none in the file: filled with (0, 0) while loading, then clear()ed, which keeps the capacity |
| vector growth slack (push_back doubling) | ~0 .. 24 (5.3 at 1M) | capacity above size; depends on where the size falls between powers of 2 |
| per-face material | 0 | one entry for the whole mesh when the shape has a `material` key (4 B/triangle per-face with MTL materials) |
| **mesh data as needed** | **24.0** | |
| Embree BVH, default flags (BVH4 + Triangle4v leaves, which copy the three vertex positions of every triangle into the leaves) | 62.8 | rtcSetDeviceMemoryMonitorFunction in a stand-alone probe with radiant's flags (quality HIGH + ROBUST); 96.3 while building |
| Embree BVH with RTC_SCENE_FLAG_COMPACT (Triangle4i leaves: indices into the shared vertex buffer) | 37.3 | same probe (not what radiant uses) |
| freed load-time heap still resident while rendering | ~48 | tinyobjloader's arrays and the std::map vertex remap of io/obj_mesh.cpp, freed but kept by malloc: `malloc_trim(0)` called from gdb during a 1M render returned 48.6 MB |

Sum while rendering: ~24 + 9.5 (slack, dead uv capacity) + 62.8 + ~48 =
~145 bytes/triangle, as `render_bytes_per_triangle` measures (145-149). The
peak (`peak_rss_bytes_per_triangle`, ~182-185) is reached while loading,
when tinyobjloader's copy (positions, normals, 12-byte index triples per
corner, per-face ids), the remap map (~64 B per vertex node) and radiant's
arrays coexist. Mesh data is not copied after loading: TriangleMesh is moved
into the scene and its positions and indices are handed to Embree as shared
buffers. The intercept (~130 MiB) is the process with an empty scene: ~85 MB
of mapped shared libraries (radiant links ~260 of them through OpenImageIO)
and ~45 MB of anonymous memory.

`--json OUT` writes {"machine", "threads": {scene: {...}}, "triangles":
{"runs": [...], "fit": {...}}, "image": [...]} with the keys above.
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, radiant_binary  # noqa: E402
import end_to_end as e2e  # noqa: E402 (same room)

TRIANGLE_COUNTS = [10000, 30000, 100000, 300000, 1000000, 2000000]
IMAGE_SIZES = [64, 128, 256, 512, 1024]
THREAD_SCENES = {"cornell": 4, "mesh_1m": 8, "glossy": 16}  # spp (half the end-to-end spp)


def cpu_seconds(r):
    if r.get("user_cpu_seconds") is None:
        return None
    return r["user_cpu_seconds"] + (r.get("system_cpu_seconds") or 0.0)


def bench_threads(binary, work, repeats, quick, wait_quiet=0.0):
    out = {}
    for key, spp in THREAD_SCENES.items():
        busy = e2e.wait_for_quiet(wait_quiet) if wait_quiet > 0 else e2e.cpu_busy_fraction()
        path, res, _ = e2e.scene_path(key, work)
        if quick:
            spp = max(1, spp // 2)
        flags = ["--resolution", res, res, "--spp", spp]
        one, all_ = [], []
        for _ in range(repeats):
            one.append(e2e.run_radiant(binary, path, flags + ["--threads", 1], sample=True))
            all_.append(e2e.run_radiant(binary, path, flags + ["--threads", 0], sample=True))
        b1, bn = e2e.best_of(one), e2e.best_of(all_)
        n = bn["threads"] or os.cpu_count()
        t1, tn = b1["render_seconds"], bn["render_seconds"]
        best_n = min(all_, key=lambda r: r["render_seconds"])
        best_1 = min(one, key=lambda r: r["render_seconds"])
        cpu = None
        if best_n.get("user_cpu_seconds") is not None and best_n.get("wall_seconds"):
            cpu = best_n["user_cpu_seconds"] / (n * best_n["wall_seconds"])
        # What the threads did during the render (schedstat, middle of the render).
        runnable = wait_frac = work_ratio = estimate = None
        s1 = e2e.sched_over(best_1["timeline"], e2e.render_window(best_1["timeline"], t1) or (0, 0))
        sn = e2e.sched_over(best_n["timeline"], e2e.render_window(best_n["timeline"], tn) or (0, 0))
        if s1 and sn and s1[1] > 0 and sn[1] > 0:
            runnable = (sn[1] + sn[2]) / (n * sn[0])
            wait_frac = sn[2] / (n * sn[0])
            work_ratio = (s1[1] / s1[0] * t1) / (sn[1] / sn[0] * tn)
            estimate = work_ratio * runnable
        out[key] = {"file": os.path.relpath(path, ROOT), "width": res, "height": res, "spp": spp, "threads": n,
                    "t1_render_seconds": t1, "tn_render_seconds": tn, "speedup": t1 / tn,
                    "efficiency": t1 / (n * tn), "cpu_utilisation": cpu,
                    "tn_runnable_fraction": runnable, "tn_runqueue_wait_fraction": wait_frac,
                    "render_cpu_work_ratio": work_ratio, "efficiency_idle_estimate": estimate,
                    "busy_fraction_before": busy,
                    "t1_samples_per_second": b1["samples_per_second"],
                    "tn_samples_per_second": bn["samples_per_second"],
                    "t1_render_seconds_all": b1["render_seconds_all"],
                    "tn_render_seconds_all": bn["render_seconds_all"]}
        print(f"threads {key}: T1 {t1:.3f} s, T{n} {tn:.3f} s, efficiency {t1 / (n * tn):.2f}", file=sys.stderr)
    return out


def memory_figures(run):
    """Anonymous memory before the BVH build starts (its maximum) and during
    the render (median over the middle of the render) of one sampled run."""
    tl = run.get("timeline")
    win = e2e.render_window(tl, run["render_seconds"])
    if win is None:
        return None, None
    t = np.array([x[0] for x in tl["samples"]])
    anon = np.array([x[1] - x[2] for x in tl["samples"]], dtype=np.float64)
    mid = (t >= win[0]) & (t <= win[1])
    render_start = win[0] - 0.15 * run["render_seconds"]  # render_window's trim
    before = t <= render_start - (run["bvh_build_seconds"] or 0.0)
    render = float(np.median(anon[mid])) if mid.any() else None
    load = float(anon[before].max()) if before.any() else None
    return load, render


def fit(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(y)
    if ok.sum() < 2:
        return None, None
    slope, intercept = np.polyfit(x[ok], y[ok], 1)
    return float(slope), float(intercept)


def bench_triangles(binary, work, repeats, quick):
    counts = [10000, 100000, 1000000] if quick else TRIANGLE_COUNTS
    runs = []
    for n in counts:
        path, exact = e2e.ensure_mesh(work, n)
        best, all_runs = e2e.measure(binary, path, ["--resolution", 256, 256, "--spp", 4], repeats, sample=True)
        loads, renders = [], []
        for run in all_runs:
            lo, re_ = memory_figures(run)
            if lo is not None:
                loads.append(lo)
            if re_ is not None:
                renders.append(re_)
        r = {"object_triangles": exact, "triangles": best["triangles"], "file": os.path.relpath(path, ROOT),
             "render_seconds": best["render_seconds"], "load_seconds": best["load_seconds"],
             "bvh_build_seconds": best["bvh_build_seconds"], "wall_seconds": best["wall_seconds"],
             "samples_per_second": best["samples_per_second"], "rays_per_second": best["rays_per_second"],
             "peak_rss_bytes": best["peak_rss_bytes"], "peak_rss_time_v_bytes": best["peak_rss_time_v_bytes"],
             "anon_load_peak_bytes": max(loads) if loads else None,
             "anon_render_bytes": float(np.median(renders)) if renders else None}
        runs.append(r)
        print(f"triangles {exact}: render {r['render_seconds']:.3f} s, load {r['load_seconds']:.3f} s, "
              f"BVH {r['bvh_build_seconds']:.3f} s, peak {r['peak_rss_bytes'] / 2**20:.0f} MiB", file=sys.stderr)
    tri = [r["triangles"] for r in runs]
    f = {}
    for name, key in (("peak_rss", "peak_rss_bytes"), ("render", "anon_render_bytes"),
                      ("load_peak", "anon_load_peak_bytes")):
        s, i = fit(tri, [r[key] if r[key] is not None else np.nan for r in runs])
        f[f"{name}_bytes_per_triangle"] = s
        f[f"{name}_intercept_bytes"] = i
    s, _ = fit(tri, [r["load_seconds"] for r in runs])
    f["load_seconds_per_million_triangles"] = s * 1e6 if s is not None else None
    s, _ = fit(tri, [r["bvh_build_seconds"] for r in runs])
    f["bvh_build_seconds_per_million_triangles"] = s * 1e6 if s is not None else None
    f["render_seconds_ratio_largest_to_smallest"] = runs[-1]["render_seconds"] / runs[0]["render_seconds"]
    return {"width": 256, "height": 256, "spp": 4, "runs": runs, "fit": f}


def bench_image(binary, repeats, quick):
    sizes = [64, 256, 1024] if quick else IMAGE_SIZES
    path = os.path.join(ROOT, "scenes", "default.json")
    out = []
    for s in sizes:
        b = e2e.measure(binary, path, ["--resolution", s, s, "--spp", 2], repeats)
        r = {"width": s, "height": s, "spp": 2, "render_seconds": b["render_seconds"],
             "nanoseconds_per_pixel": b["render_seconds"] / (s * s) * 1e9,
             "samples_per_second": b["samples_per_second"], "rays_per_second": b["rays_per_second"],
             "wall_seconds": b["wall_seconds"], "peak_rss_bytes": b["peak_rss_bytes"]}
        out.append(r)
        print(f"image {s}^2: {r['render_seconds']:.3f} s, {r['nanoseconds_per_pixel']:.0f} ns/pixel", file=sys.stderr)
    return out


def print_results(res):
    f = e2e.fmt
    if "threads" in res:
        print("\nThreads (render loop, best of runs; efficiency = T1 / (N TN))\n")
        rows = [[k, f"{r['width']}x{r['height']}", str(r["spp"]), f"{r['t1_render_seconds']:.3f}",
                 f"{r['tn_render_seconds']:.3f}", str(r["threads"]), f"{r['speedup']:.2f}",
                 f"{r['efficiency']:.2f}", f(r["busy_fraction_before"], ".0%"), f(r["tn_runnable_fraction"], ".2f"),
                 f(r["tn_runqueue_wait_fraction"], ".2f"), f(r["render_cpu_work_ratio"], ".2f"),
                 f(r["efficiency_idle_estimate"], ".2f")] for k, r in res["threads"].items()]
        e2e.print_table(["scene", "size", "spp", "T1 s", "TN s", "N", "speedup", "efficiency",
                         "busy before", "TN runnable", "TN run-queue wait", "CPU work T1/TN",
                         "efficiency (idle estimate)"], rows)
    if "triangles" in res:
        t = res["triangles"]
        print(f"\nTriangle count (bumpy object, {t['width']}x{t['height']}, {t['spp']} spp)\n")
        mib = lambda v: f(None if v is None else v / 2**20, ".1f")
        rows = [[str(r["triangles"]), f"{r['render_seconds']:.3f}", f(e2e.mega(r["rays_per_second"])),
                 f"{r['load_seconds']:.3f}", f"{r['bvh_build_seconds']:.3f}", mib(r["peak_rss_bytes"]),
                 mib(r["anon_load_peak_bytes"]), mib(r["anon_render_bytes"])] for r in t["runs"]]
        e2e.print_table(["triangles", "render s", "Mrays/s", "load s", "BVH s", "peak RSS MiB",
                         "anon peak (load) MiB", "anon (render) MiB"], rows)
        fit_ = t["fit"]
        print(f"\npeak RSS: {f(fit_['peak_rss_bytes_per_triangle'], '.1f')} bytes/triangle "
              f"(+ {mib(fit_['peak_rss_intercept_bytes'])} MiB); resident while rendering: "
              f"{f(fit_['render_bytes_per_triangle'], '.1f')} bytes/triangle; load peak: "
              f"{f(fit_['load_peak_bytes_per_triangle'], '.1f')} bytes/triangle")
        print(f"load {f(fit_['load_seconds_per_million_triangles'], '.2f')} s and BVH build "
              f"{f(fit_['bvh_build_seconds_per_million_triangles'], '.2f')} s per million triangles; "
              f"render time x{fit_['render_seconds_ratio_largest_to_smallest']:.2f} from the smallest to the largest mesh")
    if "image" in res:
        print("\nImage size (scenes/default.json, 2 spp)\n")
        rows = [[f"{r['width']}x{r['height']}", f"{r['render_seconds']:.3f}", f"{r['nanoseconds_per_pixel']:.0f}",
                 f(e2e.mega(r["samples_per_second"]))] for r in res["image"]]
        e2e.print_table(["size", "render s", "ns/pixel", "Msamples/s"], rows)


def main():
    ap = argparse.ArgumentParser(description="Scaling benchmarks of radiant render")
    ap.add_argument("--radiant", help="the radiant binary (default $RADIANT, else build/radiant)")
    ap.add_argument("--json")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "perf"))
    ap.add_argument("--only", default="threads,triangles,image")
    ap.add_argument("--wait-quiet", type=float, default=0.0,
                    help="wait up to this many seconds for an idle machine before each thread-scaling scene")
    a = ap.parse_args()
    a.radiant = radiant_binary(a.radiant)
    if not e2e.has_stats_json(a.radiant):
        sys.exit("scaling: this radiant has no --stats-json (rebuild it)")
    repeats = 1 if a.quick else a.repeats
    parts = set(a.only.split(","))
    res = {"machine": e2e.machine_info(), "binary": os.path.abspath(a.radiant), "repeats": repeats,
           "quick": a.quick, "loadavg_start": os.getloadavg()[0], "busy_fraction_start": e2e.cpu_busy_fraction()}
    if "threads" in parts:
        res["threads"] = bench_threads(a.radiant, a.work, repeats, a.quick, a.wait_quiet)
    if "triangles" in parts:
        res["triangles"] = bench_triangles(a.radiant, a.work, repeats, a.quick)
    if "image" in parts:
        res["image"] = bench_image(a.radiant, repeats, a.quick)
    res["loadavg_end"] = os.getloadavg()[0]
    print(f"\nScaling ({res['machine']['cpu']}, {res['machine']['cores']} cores, best of {repeats}, "
          f"load average {res['loadavg_start']:.1f} -> {res['loadavg_end']:.1f}, other processes kept "
          f"{e2e.fmt(res['busy_fraction_start'], '.0%')} of the cores busy at the start)")
    print_results(res)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=1)
        print(f"\nwrote {a.json}")


if __name__ == "__main__":
    main()
