#!/usr/bin/python3
"""End-to-end benchmark of `radiant render` on the three standard scenes.

    bench/perf/end_to_end.py [--radiant build/radiant] [--json OUT.json] [--quick]
                        [--repeats 3] [--work build/perf]

For each scene it runs `radiant render SCENE --stats-json S.json --quiet`
under `/usr/bin/time -v` (Debian package `time`; without it the wall time and
the memory cross-check are null), `--repeats` times (default 3, best of 3), and
prints one markdown table row with:

| figure | key (JSON) | meaning |
|--------|------------|---------|
| render | `render_seconds` | the render loop only (radiant's own clock), best run |
| samples/s | `samples_per_second` | camera samples (pixels x spp) / render_seconds |
| rays/s | `rays_per_second` | all Embree queries (camera + shadow + BSDF rays) / render_seconds |
| rays/sample | `rays_per_sample` | rays.total / camera_samples |
| load | `load_seconds` | scene parse + OBJ meshes + lights (incl. environment-map tables), best run |
| BVH | `bvh_build_seconds` | rtcCommitScene (Embree build, quality HIGH), best run |
| wall | `wall_seconds` | the whole process (/usr/bin/time), best run |
| peak RSS | `peak_rss_bytes`, `peak_rss_mebibytes` | maximum resident set size (radiant's getrusage), largest over the runs (MiB = 2^20 bytes) |
| | `peak_rss_time_v_bytes` | the same read by `/usr/bin/time -v`, a cross-check (equal up to rounding) |
| CPU share | `render_cpu_share` | on-CPU seconds of radiant's threads / (threads x elapsed) over the middle 70% of the render (/proc/PID/task/*/schedstat, polled every 5 ms): 1 when radiant had every core to itself |
| | `render_runqueue_wait_fraction` | the part of the threads' time spent runnable but waiting for a core held by another process |
| samples/CPU-s | `samples_per_cpu_second` | camera samples per second of CPU time radiant actually got: the throughput per core, robust to other load |
| rays/CPU-s | `rays_per_cpu_second` | the same for rays |

The rays are counted by radiant itself (`--stats-json`: rays.camera,
rays.shadow, rays.bsdf, kept as `rays_camera`, `rays_shadow`, `rays_bsdf`,
`rays_total` for the best run). Timings are minima over the repeats (the
machine is shared: the minimum is the least disturbed run); memory is the
maximum. `threads` is the worker count radiant used (`--threads 0`, all
cores). `loadavg_start`/`loadavg_end` record the 1-minute load average around
the run and `busy_fraction_start`/`busy_fraction_end` the fraction of all
cores that other processes kept busy over one second before and after (from
/proc/stat, while no render runs): well above 0 means the figures are low
because the cores were shared.

The scenes (each with its own render block: estimator mis, sampler sobol,
seed 0; only resolution and spp are set on the command line):

| key | file | lights | size | spp |
|-----|------|--------|------|-----|
| `cornell` | scenes/default.json | quad light + point + spot (shadows on) | 384 x 384 | 8 |
| `mesh_1m` | build/perf/meshes/bumpy_1002252.json (bench/scenes/make_mesh.py, 1 002 252 triangles + a 2-triangle floor) | HDR environment scenes/bench/sky.hdr | 256 x 256 | 16 |
| `glossy` | scenes/bench/glossy_phong.json | two quad lights (its render block turns shadows off) | 256 x 256 | 32 |

`--quick` runs each scene once at a quarter of the samples (~15 s in all, once the mesh exists; the default run takes ~1 minute).
Without --stats-json support in the binary (older builds) the script falls
back to the stdout line ("wrote X (WxH, N spp, S s, ...)") and
/usr/bin/time -v: rays and load/BVH split are then missing (null).

`--json OUT` writes {"machine": ..., "scenes": {key: {figures}}}. The helpers
here (run_radiant, best_of, ensure_mesh) are shared with bench/perf/scaling.py.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, radiant_binary  # noqa: E402
from scenes import make_mesh  # noqa: E402

TIME_KEYS = ("render_seconds", "load_seconds", "bvh_build_seconds", "wall_seconds")

SCENES = {
    # key: (scene path or None for the generated mesh, resolution, spp)
    "cornell": (os.path.join(ROOT, "scenes", "default.json"), 384, 8),
    "mesh_1m": (None, 256, 16),
    "glossy": (os.path.join(ROOT, "scenes", "bench", "glossy_phong.json"), 256, 32),
}
MESH_TRIANGLES = 1000000


def ensure_mesh(work, triangles=MESH_TRIANGLES):
    """The generated bumpy-object scene of ~`triangles` triangles (cached)."""
    obj, scene, exact = make_mesh.make(triangles, os.path.join(work, "meshes"))
    return scene, exact


def has_stats_json(binary):
    p = subprocess.run([binary, "--help"], capture_output=True, text=True)
    return "--stats-json" in p.stdout + p.stderr


def machine_info():
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "system": platform.platform(),
            "python": platform.python_version()}


def cpu_busy_fraction(seconds=1.0):
    """The fraction of all cores busy over the next `seconds` (/proc/stat):
    other tenants' load, when measured while no benchmark runs."""
    def read():
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
        idle = v[3] + (v[4] if len(v) > 4 else 0)
        return sum(v), idle
    try:
        t0, i0 = read()
        time.sleep(seconds)
        t1, i1 = read()
    except OSError:
        return None
    return 1.0 - (i1 - i0) / max(1, t1 - t0)


def wait_for_quiet(max_seconds, busy_limit=0.25):
    """Waits up to max_seconds for the machine to be mostly idle; returns the
    last busy fraction measured."""
    deadline = time.monotonic() + max_seconds
    busy = cpu_busy_fraction()
    while busy is not None and busy > busy_limit and time.monotonic() < deadline:
        busy = cpu_busy_fraction(2.0)
    return busy


class ProcSampler:
    """Polls radiant (the child of /usr/bin/time) every `period` seconds while
    it runs. Each sample is (seconds since start, resident bytes, file-backed
    resident bytes, on-CPU seconds, run-queue wait seconds): resident minus
    file-backed is the anonymous memory; the last two are summed over the
    process's threads (/proc/PID/task/TID/schedstat: time running, time
    runnable but waiting for a core). `t_stats` is when the --stats-json file
    appeared: the end of the render plus the image write."""

    def __init__(self, time_pid, stats_path, period=0.005, direct=False):
        self.time_pid, self.stats_path, self.period, self.direct = time_pid, stats_path, period, direct
        self.samples, self.t_stats = [], None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self.t0 = time.monotonic()
        self._thread.start()

    def _child(self):
        if self.direct:  # no /usr/bin/time in between
            return self.time_pid
        try:
            with open(f"/proc/{self.time_pid}/task/{self.time_pid}/children") as f:
                kids = f.read().split()
            return int(kids[0]) if kids else None
        except OSError:
            return None

    def _run(self):
        pid, sched, page = None, {}, os.sysconf("SC_PAGE_SIZE")
        while not self._stop.is_set():
            if pid is None:
                pid = self._child()
            if pid is not None:
                try:
                    with open(f"/proc/{pid}/statm") as f:
                        fields = f.read().split()
                    for tid in os.listdir(f"/proc/{pid}/task"):
                        try:
                            with open(f"/proc/{pid}/task/{tid}/schedstat") as f:
                                on, wait = f.read().split()[:2]
                            sched[tid] = (int(on), int(wait))  # exited threads keep their last values
                        except (OSError, ValueError):
                            pass
                    t = time.monotonic() - self.t0
                    on = sum(v[0] for v in sched.values()) * 1e-9
                    wait = sum(v[1] for v in sched.values()) * 1e-9
                    self.samples.append((t, int(fields[1]) * page, int(fields[2]) * page, on, wait))
                except (OSError, ValueError, IndexError):
                    pass
            if self.t_stats is None and self.stats_path and os.path.exists(self.stats_path):
                self.t_stats = time.monotonic() - self.t0
            time.sleep(self.period)

    def stop(self):
        self._stop.set()
        self._thread.join()
        return {"samples": self.samples, "t_stats": self.t_stats}


def render_window(timeline, render_seconds, trim=0.15):
    """The (start, end) of the middle of the render inside a ProcSampler
    timeline: the render ends at t_stats (or at the last sample), and the
    first and last `trim` of it are left out (alignment slack)."""
    if not timeline or not timeline["samples"]:
        return None
    end = timeline["t_stats"] if timeline["t_stats"] is not None else timeline["samples"][-1][0]
    start = end - render_seconds
    return start + trim * render_seconds, end - trim * render_seconds


def sched_over(timeline, window):
    """(seconds, on-CPU seconds, run-queue wait seconds) between the samples
    nearest the window's ends."""
    s = timeline["samples"]
    a = min(s, key=lambda x: abs(x[0] - window[0]))
    b = min(s, key=lambda x: abs(x[0] - window[1]))
    if b[0] - a[0] <= 0:
        return None
    return b[0] - a[0], b[3] - a[3], b[4] - a[4]


def run_radiant(binary, scene, flags=(), stats=True, sample=False):
    """One `radiant render` under /usr/bin/time -v. Returns a dict of figures."""
    with tempfile.TemporaryDirectory(prefix="radiant_e2e_") as tmp:
        exr = os.path.join(tmp, "out.exr")
        stats_path = os.path.join(tmp, "stats.json")
        timev = os.path.join(tmp, "time.txt")
        have_time = os.path.exists("/usr/bin/time")
        cmd = (["/usr/bin/time", "-v", "-o", timev] if have_time else []) + [binary, "render", scene, "-o", exr, "--quiet"]
        cmd += [str(f) for f in flags]
        if stats:
            cmd += ["--stats-json", stats_path]
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        sampler = ProcSampler(p.pid, stats_path if stats else None, direct=not have_time) if sample else None
        out, err = p.communicate()
        timeline = sampler.stop() if sampler else None
        if p.returncode != 0:
            sys.exit(f"bench: {' '.join(cmd)} failed ({p.returncode}):\n{err}")
        tv = ""
        if have_time:
            with open(timev) as f:
                tv = f.read()
        r = {}
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv)
        r["peak_rss_time_v_bytes"] = int(m.group(1)) * 1024 if m else None
        m = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", tv)
        r["wall_seconds"] = (int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))) if m else None
        m = re.search(r"User time \(seconds\): ([\d.]+)", tv)
        r["user_cpu_seconds"] = float(m.group(1)) if m else None
        m = re.search(r"System time \(seconds\): ([\d.]+)", tv)
        r["system_cpu_seconds"] = float(m.group(1)) if m else None
        m = re.search(r"\((\d+)x(\d+), (\d+) spp, ([0-9.eE+-]+) s", out)
        if stats and os.path.exists(stats_path):
            with open(stats_path) as f:
                s = json.load(f)
            rays = s.get("rays", {})
            r.update({
                "width": s["width"], "height": s["height"], "spp": s["spp"], "threads": s.get("threads"),
                "triangles": s.get("triangles"), "camera_samples": s["camera_samples"],
                "render_seconds": s["render_seconds"], "samples_per_second": s["samples_per_second"],
                "rays_per_second": s.get("rays_per_second"), "rays_camera": rays.get("camera"),
                "rays_shadow": rays.get("shadow"), "rays_bsdf": rays.get("bsdf"), "rays_total": rays.get("total"),
                "load_seconds": s.get("load_seconds"), "bvh_build_seconds": s.get("bvh_build_seconds"),
                "peak_rss_bytes": s.get("peak_rss_bytes"),
            })
        elif m:
            w, h, spp, secs = int(m.group(1)), int(m.group(2)), int(m.group(3)), float(m.group(4))
            r.update({"width": w, "height": h, "spp": spp, "threads": None, "triangles": None,
                      "camera_samples": w * h * spp, "render_seconds": secs,
                      "samples_per_second": w * h * spp / secs if secs > 0 else None,
                      "rays_per_second": None, "rays_total": None, "load_seconds": None,
                      "bvh_build_seconds": None, "peak_rss_bytes": r["peak_rss_time_v_bytes"]})
        else:
            sys.exit(f"bench: cannot read the result of {' '.join(cmd)}:\n{out}")
        if r.get("rays_total") and r.get("camera_samples"):
            r["rays_per_sample"] = r["rays_total"] / r["camera_samples"]
        if timeline is not None:
            r["timeline"] = timeline
            win = render_window(timeline, r["render_seconds"])
            sc = sched_over(timeline, win) if win else None
            n = r.get("threads") or os.cpu_count()
            if sc and sc[1] > 0:
                elapsed, on, wait = sc
                r["render_cpu_share"] = on / (n * elapsed)
                r["render_runqueue_wait_fraction"] = wait / (n * elapsed)
                r["samples_per_cpu_second"] = r["samples_per_second"] * elapsed / on
                if r.get("rays_per_second") is not None:
                    r["rays_per_cpu_second"] = r["rays_per_second"] * elapsed / on
        return r


def best_of(runs):
    """Timings: the minimum over runs (each on its own); memory: the maximum;
    everything else (counts, rates) from the run with the least render time."""
    best = dict(min(runs, key=lambda r: r["render_seconds"]))
    for k in TIME_KEYS:
        vals = [r[k] for r in runs if r.get(k) is not None]
        best[k] = min(vals) if vals else None
    for k in ("peak_rss_bytes", "peak_rss_time_v_bytes"):
        vals = [r[k] for r in runs if r.get(k) is not None]
        best[k] = max(vals) if vals else None
    if best.get("peak_rss_bytes") is not None:
        best["peak_rss_mebibytes"] = best["peak_rss_bytes"] / 2**20
    best["render_seconds_all"] = [r["render_seconds"] for r in runs]
    best["repeats"] = len(runs)
    best.pop("timeline", None)
    return best


def measure(binary, scene, flags, repeats, stats=True, sample=False):
    runs = [run_radiant(binary, scene, flags, stats, sample) for _ in range(repeats)]
    b = best_of(runs)
    return (b, runs) if sample else b


def fmt(v, spec=".3g", none="-"):
    if v is None:
        return none
    if isinstance(v, float):
        return format(v, spec)
    return str(v)


def mega(v):
    return None if v is None else v / 1e6


def print_table(headers, rows):
    print("| " + " | ".join(headers) + " |")
    print("|" + "|".join("---" for _ in headers) + "|")
    for row in rows:
        print("| " + " | ".join(row) + " |")


def scene_path(key, work, mesh_triangles=MESH_TRIANGLES):
    path, res, spp = SCENES[key]
    if path is None:
        path, _ = ensure_mesh(work, mesh_triangles)
    return path, res, spp


def main():
    ap = argparse.ArgumentParser(description="End-to-end benchmark of radiant render")
    ap.add_argument("--radiant", help="the radiant binary (default $RADIANT, else build/radiant)")
    ap.add_argument("--json", help="write all figures to this file")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="one run per scene at a quarter of the samples")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "perf"), help="generated meshes go here")
    a = ap.parse_args()
    a.radiant = radiant_binary(a.radiant)
    repeats = 1 if a.quick else a.repeats
    stats = has_stats_json(a.radiant)
    if not stats:
        print("note: this radiant has no --stats-json; rays and load/BVH times are missing", file=sys.stderr)

    result = {"machine": machine_info(), "binary": os.path.abspath(a.radiant), "repeats": repeats,
              "quick": a.quick, "loadavg_start": os.getloadavg()[0], "busy_fraction_start": cpu_busy_fraction(),
              "scenes": {}}
    for key in SCENES:
        path, res, spp = scene_path(key, a.work)
        if a.quick:
            spp = max(1, spp // 4)
        r = measure(a.radiant, path, ["--resolution", res, res, "--spp", spp], repeats, stats, sample=True)[0]
        r["file"] = os.path.relpath(path, ROOT)
        result["scenes"][key] = r
        print(f"{key}: {r['render_seconds']:.3f} s", file=sys.stderr)
    result["loadavg_end"] = os.getloadavg()[0]
    result["busy_fraction_end"] = cpu_busy_fraction()

    print(f"\nEnd to end (`radiant render`, best of {repeats}; {result['machine']['cpu']}, "
          f"{result['machine']['cores']} cores, load average {result['loadavg_start']:.1f} -> {result['loadavg_end']:.1f}, "
          f"other processes kept {fmt(result['busy_fraction_start'], '.0%')} -> {fmt(result['busy_fraction_end'], '.0%')} "
          f"of the cores busy)\n")
    rows = []
    for key, r in result["scenes"].items():
        rows.append([key, f"{r['width']}x{r['height']}", str(r["spp"]), fmt(r["triangles"]), fmt(r["threads"]),
                     f"{r['render_seconds']:.3f}", fmt(mega(r["samples_per_second"])), fmt(mega(r["rays_per_second"])),
                     fmt(r.get("rays_per_sample")), fmt(r["load_seconds"]), fmt(r["bvh_build_seconds"]),
                     fmt(r["wall_seconds"]), fmt(r.get("peak_rss_mebibytes"), ".1f"),
                     fmt(r.get("render_cpu_share"), ".2f"), fmt(mega(r.get("samples_per_cpu_second"))),
                     fmt(mega(r.get("rays_per_cpu_second")))])
    print_table(["scene", "size", "spp", "triangles", "threads", "render s", "Msamples/s", "Mrays/s",
                 "rays/sample", "load s", "BVH s", "wall s", "peak RSS MiB", "CPU share",
                 "Msamples/CPU-s", "Mrays/CPU-s"], rows)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
        print(f"\nwrote {a.json}")


if __name__ == "__main__":
    main()
