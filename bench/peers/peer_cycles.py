#!/usr/bin/python3
"""Peer benchmark against Blender's Cycles: the render time radiant and Cycles
each need to reach the same relative MSE against one converged reference, on
the quad-light scene with occlusion and on the HDR-environment scene. Opt-in
(Blender is a large install; not run in CI).

    /usr/bin/python3 bench/peers/peer_cycles.py [--json OUT.json] [--radiant BIN]
        [--resolution N] [--reference-spp 4096] [--max-spp 256] [--repeat 5]
        [--targets 3e-3,1e-3,3e-4] [--no-agreement] [--scenes a,b]

Installs Debian's `blender` package when it is missing (apt-get, with sudo
when not root). The radiant binary is --radiant, else $RADIANT, else the
first of build/, build-release/, build-tools/. Work files go to
$RADIANT_BENCH_OUT (default build-bench-out/)/peer_cycles/. Takes about
3 minutes with the defaults on 2 idle cores (most of it the three 4096-spp
renders per scene), longer under load.

Method
------
Per scene (80x80, the scenes' own resolution, unless --resolution):

1. Reference: radiant, `mis`, Sobol, `--reference-spp` (4096) spp, seed 1.
   The seed differs from the ladders' seed 0 so that no ladder image shares
   samples with the reference (a ladder image sharing the reference's first
   N of M samples would have its error lowered by 2 sigma^2 / M).
2. Agreement: Cycles at the same spp (seed 0) against that reference: the
   relative bias of the image mean and the relative MSE. The yardstick is a
   second radiant render at that spp with seed 2 against the same
   reference: two images that differ by noise alone. Cycles' figures at
   that level mean both renderers converge to the same image (no
   systematic difference is visible above the noise), so the one reference
   serves both ladders.
3. Ladders: spp 1, 2, 4, ..., --max-spp (256), seed 0, for both, repeated
   --repeat (5) times and interleaved rung by rung: one Blender process
   holds the built scene and renders on request, between radiant's renders
   (Cycles first on even repeats, radiant first on odd ones), so both see
   the same machine load. Time per rung = the minimum over the repeats.
   Images are deterministic in both, so the error is computed once per
   rung.
4. Error: `radiant compare --json` overall relative MSE, mean over pixels and
   channels of (a - b)^2 / (b^2 + 1e-2) (docs/convergence.md).
5. Time to a target relMSE: first the spp each renderer needs, by linear
   interpolation of log(spp) against log(relMSE) between the two rungs that
   bracket the target (the first rung at or below it and the one before;
   deterministic, since the images are). Then the time of that spp from a
   line seconds = fixed + per_spp * spp through the ladder's (minimum)
   times: per_spp is the median of seconds / spp over the upper half of the
   ladder, fixed the median residual (at least 0). This averages out the
   timing noise of single rungs on a shared machine (a rung that lost a
   core for all its repeats moves neither). Targets outside a ladder give
   null. Speedup = Cycles
   seconds / radiant seconds at the same target; it factors into
   (Cycles per_spp / radiant per_spp) x (Cycles spp / radiant spp), i.e.
   time per sample x noise per sample.

Times
-----
- radiant: `render_seconds` of `--stats-json` (the render loop only: no
  scene load, no BVH build, no image write), or the seconds of the stdout
  line with an older binary.
- Cycles: "Render time (without synchronization)" from Cycles' own log
  (Blender run with --debug-cycles): the session's render time minus the
  scene sync (BVH build, image load, light and background importance
  distributions), so, like radiant's, the path tracing and film work only.
  Blender's startup is excluded too. The Python-side wall time of each
  bpy.ops.render.render (which includes the sync) and Cycles' "Path Tracing"
  line are kept in the JSON for reference.
- Both on the CPU with all threads (2 here). The machine is shared, so
  figures are noisy; the ratio inside one run is what counts. A second
  figure is robust to other processes' load: CPU seconds (user + system, all
  threads) per spp, the least-squares slope over the ladder of the radiant
  process's rusage and of the Blender process's /proc/PID/stat per request
  (10 ms ticks); the slope drops the fixed parts (radiant's process start,
  ~0.3 CPU s; Blender's sync). It counts work, not parallel efficiency.

How the scenes correspond (bench/peers/cycles_scene.py builds the Cycles scene
from radiant's own JSON file, so both render the same description)
------------------------------------------------------------------
| radiant | Cycles (Blender 3.4.1) |
|---------|------------------------|
| y up, point (x, y, z) | z up, point (z, x, y): a rotation chosen so the lat-long mappings agree with no extra turn |
| camera position, look_at, up; `fov_y` vertical, degrees; square pixels | camera with that frame; sensor_fit VERTICAL, angle_y = fov_y; clip start 1e-4 |
| pixel = box average over its square | pixel_filter_type BOX, filter_width 1.0 px |
| `lambert` albedo a: f = a / pi, both sides | Diffuse BSDF, colour a, roughness 0 (Lambert, not Oren-Nayar) |
| `quad` shape | a one-quad mesh (flat); shadow terminator offsets 0 |
| `sphere` shape (true sphere) | a point-cloud point of that radius (Geometry Nodes Mesh to Points): Cycles intersects it as a true sphere with the exact normal |
| `quad` light, rectangle, radiance L [W/(m^2 sr)], emits on the side of edge_u x edge_v | area light RECTANGLE size \|edge_u\| x \|edge_v\|, spread 180 deg, facing edge_u x edge_v (one-sided), Power P = 4 A L [W] |
| `environment`, lat-long `file`, `scale` s; texel lookup, no filtering | World: Environment Texture (EQUIRECTANGULAR, interpolation Closest, colour space Linear) into Background, strength s; importance map at the image's width |
| no environment: black | World black, sampling NONE (no background light) |
| estimator `mis`: one light sample (the quad: spherical rectangle, Urena et al. 2013; the map: per-texel piecewise constant) and one BSDF (cosine) sample, power heuristic | max_bounces 0 and every per-type bounce 0: the camera hit gets one light sample with MIS and a BSDF ray that only collects emission ("Multiple Importance" direct light sampling; Cycles' area light also samples the spherical rectangle) |
| sampler Sobol, Owen-scrambled per seed | Progressive Multi-Jitter (Blender 3.4's default; 3.4 has no Sobol-Burley), seed fixed |
| no clamping, no adaptive sampling, no denoising | sample_clamp_direct/indirect 0, light_sampling_threshold 0, adaptive off, denoising off, caustics off |
| EXR: linear float RGB radiance | OPEN_EXR, 32-bit float, RGB, film not transparent; view transform Standard, look None, exposure 0, gamma 1 (EXR is written linear anyway) |

Units: radiance in W/(m^2 sr) in both. Cycles' world Background strength
times the texture value is the radiance directly. An area light of Power P
watts and area A has radiance P / (4 A) in Blender 3.4 (its kernel weights an
area-light sample by 1/(4 A); not P / (pi A), which is what a Lambertian
emitter of true radiant power P would have), so P = 4 A L. The run checks it:
the image means of converged Cycles and radiant agree to 1e-4 or better (a
factor pi/4 would show as -21%), and the relMSE between them equals that of
two radiant renders with different seeds.

The HDR scene is scenes/bench/hdr_environment_lambert.json:
hdr_environment.json with its normalized-Phong sphere made Lambert (albedo
[0.3, 0.45, 0.65]), since Cycles has no normalized Phong.

Figures (JSON keys, SCENE = quad_occlusion | hdr_environment_lambert; T =
each target, e.g. 1e-3)
-------
- SCENE.radiant_seconds_to_relmse_T, SCENE.cycles_seconds_to_relmse_T:
  render seconds to reach relative MSE T; SCENE.speedup_at_relmse_T: their
  ratio cycles / radiant (> 1: radiant is faster; the issue asks >= 2).
  SCENE.radiant_spp_to_relmse_T, SCENE.cycles_spp_to_relmse_T: the spp.
- SCENE.cpu_speedup_at_relmse_T: the same ratio in CPU seconds
  (SCENE.radiant_cpu_seconds_per_spp x spp over Cycles'), with
  SCENE.*_cpu_seconds_by_spp the minimum per rung.
- SCENE.radiant_fixed_seconds, SCENE.radiant_seconds_per_spp (and cycles_):
  the fitted time line; SCENE.radiant_samples_per_second,
  SCENE.cycles_samples_per_second: camera samples (pixels x spp) per render
  second from its slope.
- SCENE.relmse_ratio_cycles_over_radiant_at_equal_spp: geometric mean over
  the upper half of the ladder of relMSE_cycles / relMSE_radiant at the
  same spp (the noise per sample; speedup ~ this x the time-per-sample
  ratio).
- SCENE.converged_mean_bias_relative, SCENE.converged_relmse_cycles_vs_radiant
  (Cycles at --reference-spp against the reference), and the yardstick
  SCENE.converged_mean_bias_relative_radiant_seed2_vs_seed1,
  SCENE.converged_relmse_radiant_seed2_vs_seed1: the agreement check of
  step 2.
- SCENE.radiant_relmse_by_spp / cycles_relmse_by_spp / *_seconds_by_spp: the
  ladders.
"""
import argparse
import json
import math
import os
import re
import resource
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import ROOT, bench_path, ensure_package, load_scene, radiant_binary, render_seconds, work_dir  # noqa: E402

SCENES = {
    "quad_occlusion": "scenes/bench/quad_occlusion.json",
    "hdr_environment_lambert": "scenes/bench/hdr_environment_lambert.json",
}
CYCLES_SCRIPT = bench_path("peers", "cycles_scene.py")
AREA_LIGHT_WATTS_PER_RADIANCE_AREA = 4.0  # Blender 3.4: P = 4 A L


# ------------------------------------------------------------------ setup
def ensure_blender():
    ensure_package("blender", "blender", "peer_cycles")
    out = subprocess.run(["blender", "-b", "--factory-startup", "--version"],
                         capture_output=True, text=True).stdout
    m = re.search(r"Blender (\d+\.\d+(?:\.\d+)?)", out)
    return m.group(1) if m else "unknown"


# ---------------------------------------------------------------- radiant
class Radiant:
    def __init__(self, binary):
        self.binary = binary
        help_text = subprocess.run([binary, "render", "--help"], capture_output=True,
                                   text=True).stdout
        self.stats_json = "--stats-json" in help_text

    def run(self, args):
        p = subprocess.run([self.binary] + [str(a) for a in args], capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"peer_cycles: {self.binary} {' '.join(map(str, args))} failed:\n{p.stderr}")
        return p.stdout

    def render(self, scene, out, spp, seed, resolution):
        """Renders with mis/sobol; returns the render-only seconds."""
        return self.render_timed(scene, out, spp, seed, resolution)[0]

    def render_timed(self, scene, out, spp, seed, resolution):
        """Returns (render-only seconds, CPU seconds of the whole process)."""
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        seconds = self._render(scene, out, spp, seed, resolution)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
        return seconds, cpu

    def _render(self, scene, out, spp, seed, resolution):
        args = ["render", scene, "-o", out, "--spp", spp, "--seed", seed, "--estimator", "mis",
                "--sampler", "sobol", "--quiet"]
        if resolution:
            args += ["--resolution", resolution, resolution]
        if self.stats_json:
            stats = out + ".stats.json"
            self.run(args + ["--stats-json", stats])
            with open(stats) as f:
                return float(json.load(f)["render_seconds"])
        return render_seconds(self.run(args))

    def rel_mse(self, image, reference):
        d = json.loads(self.run(["compare", image, reference, "--json"]))
        return d["errors"]["overall"]["rel_mse"], d["bias"]["relative"]


# ----------------------------------------------------------------- Cycles
class Cycles:
    """One Blender process that builds the scene once and renders on request
    (bench/peers/cycles_scene.py --serve), so Cycles' renders can be interleaved
    with radiant's rung by rung."""

    def __init__(self, scene, out_dir, seed, resolution):
        cmd = ["blender", "-b", "--factory-startup", "--debug-cycles", "-P", CYCLES_SCRIPT, "--",
               "--scene", scene, "--out-dir", out_dir, "--seed", seed, "--serve"]
        if resolution:
            cmd += ["--resolution", resolution, resolution]
        self.log = []
        self.proc = subprocess.Popen([str(c) for c in cmd], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, bufsize=1)
        self._read_until(lambda line: line.startswith("PEER_CYCLES_READY"))

    def _read_until(self, done):
        for line in self.proc.stdout:
            self.log.append(line)
            if done(line):
                return line
        sys.exit("peer_cycles: Blender ended early:\n" + "".join(self.log[-60:]))

    def cpu_seconds(self):
        """utime + stime of the Blender process, all its threads (clock ticks)."""
        with open(f"/proc/{self.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def render(self, spp, rep):
        """Returns (render seconds without sync, path tracing seconds, wall seconds, file,
        CPU seconds of the request)."""
        cpu0 = self.cpu_seconds()
        self.proc.stdin.write(f"{spp} {rep}\n")
        self.proc.stdin.flush()
        start = len(self.log)
        end = self._read_until(lambda line: line.startswith("PEER_CYCLES_END"))
        text = "".join(self.log[start:])
        m_file = re.search(r"PEER_CYCLES_BEGIN spp=\d+ rep=\d+ file=(.*)", text)
        m_render = re.search(r"Render time \(without synchronization\): ([0-9.eE+-]+)", text)
        m_path = re.search(r"\n\s+Path Tracing\s+([0-9.eE+-]+)", text)
        m_wall = re.search(r"wall=([0-9.eE+-]+)", end)
        if not (m_file and m_render and os.path.exists(m_file.group(1))):
            sys.exit(f"peer_cycles: no Cycles render time or image for spp {spp}:\n{text[-3000:]}")
        self.log = self.log[-200:]
        return (float(m_render.group(1)), float(m_path.group(1)) if m_path else None,
                float(m_wall.group(1)), m_file.group(1), self.cpu_seconds() - cpu0)

    def close(self):
        self.proc.stdin.write("quit\n")
        self.proc.stdin.close()
        for line in self.proc.stdout:
            pass
        self.proc.wait()


# -------------------------------------------------------------- analysis
def spp_to_target(spps, errors, target):
    """spp at which relMSE reaches target: log-log interpolation between the
    first rung at or below the target and the rung before it."""
    for i, e in enumerate(errors):
        if e <= target:
            if i == 0:
                return None  # below the target at the first rung: not bracketed
            e0, e1 = errors[i - 1], e
            if e0 <= e1:
                return float(spps[i])
            f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(spps[i - 1]) + f * (math.log(spps[i]) - math.log(spps[i - 1])))
    return None


def fit_time(spps, seconds):
    """seconds = fixed + per_spp * spp, robustly: per_spp is the median of
    seconds / spp over the upper half of the ladder (where the fixed part is
    negligible), fixed the median of the residuals (at least 0). A rung that
    lost a core to another process for all its repeats then moves neither."""
    half = len(spps) // 2
    per_spp = statistics.median(t / n for n, t in zip(spps[half:], seconds[half:]))
    fixed = max(0.0, statistics.median(t - per_spp * n for n, t in zip(spps, seconds)))
    return fixed, per_spp


def fit_line(spps, seconds):
    """Ordinary least squares seconds = fixed + per_spp * spp; returns per_spp.
    For CPU seconds, which another process's load barely moves, but which
    carry a large fixed part (radiant's process start, Blender's sync)."""
    n = len(spps)
    mx, my = sum(spps) / n, sum(seconds) / n
    return (sum((x - mx) * (y - my) for x, y in zip(spps, seconds))
            / sum((x - mx) ** 2 for x in spps))


def target_key(t):
    mantissa, exponent = f"{t:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def fmt(x, spec=".3g"):
    return "n/a" if x is None else format(x, spec)


# ------------------------------------------------------------------ main
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--radiant", help="radiant binary")
    ap.add_argument("--resolution", type=int, default=0, help="square resolution (default: the scene's)")
    ap.add_argument("--reference-spp", type=int, default=4096)
    ap.add_argument("--max-spp", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--targets", default="3e-3,1e-3,3e-4")
    ap.add_argument("--no-agreement", action="store_true", help="skip the converged Cycles render")
    ap.add_argument("--scenes", default=",".join(SCENES))
    args = ap.parse_args()

    blender_version = ensure_blender()
    radiant = Radiant(radiant_binary(args.radiant))
    targets = [float(t) for t in args.targets.split(",")]
    spps = []
    n = 1
    while n <= args.max_spp:
        spps.append(n)
        n *= 2
    out_root = work_dir("peer_cycles")
    res = args.resolution or None
    figures = {
        "blender_version": blender_version,
        "cycles_sampling_pattern": "PROGRESSIVE_MULTI_JITTER",
        "radiant_sampler": "sobol",
        "estimator": "mis",
        "reference_spp": args.reference_spp,
        "ladder_spp": spps,
        "repeats": args.repeat,
        "area_light_watts_per_radiance_times_area": AREA_LIGHT_WATTS_PER_RADIANCE_AREA,
        "radiant_time": "render_seconds (--stats-json)" if radiant.stats_json else "stdout seconds",
        "cycles_time": "Render time (without synchronization)",
        "cores": os.cpu_count(),
        "loadavg_start": os.getloadavg()[0],
    }
    rows = []
    for name in args.scenes.split(","):
        scene = os.path.join(ROOT, SCENES[name])
        out_dir = os.path.join(out_root, name)
        os.makedirs(out_dir, exist_ok=True)
        print(f"peer_cycles: {name}: reference ({args.reference_spp} spp, radiant)", flush=True)
        reference = os.path.join(out_dir, "reference.exr")
        ref_seconds = radiant.render(scene, reference, args.reference_spp, 1, res)
        width, height = (res, res) if res else load_scene(scene)["camera"]["resolution"]
        pixels = width * height
        figures[f"{name}.resolution"] = [width, height]
        figures[f"{name}.reference_render_seconds"] = ref_seconds

        # Ladders, interleaved rung by rung (the order alternates with the
        # repeat); the minimum time per rung.
        cyc_times = {s: [] for s in spps}
        cyc_path = {s: [] for s in spps}
        cyc_wall = {s: [] for s in spps}
        rad_times = {s: [] for s in spps}
        cyc_cpu = {s: [] for s in spps}
        rad_cpu = {s: [] for s in spps}
        cyc_files, rad_files = {}, {}
        cycles = Cycles(scene, os.path.join(out_dir, "cycles"), 0, res)
        for rep in range(args.repeat):
            print(f"peer_cycles: {name}: ladders, repeat {rep + 1}/{args.repeat}", flush=True)
            for s in spps:
                for who in (("cycles", "radiant") if rep % 2 == 0 else ("radiant", "cycles")):
                    if who == "cycles":
                        render_s, path_s, wall_s, f, cpu_s = cycles.render(s, rep)
                        cyc_times[s].append(render_s)
                        cyc_path[s].append(path_s)
                        cyc_wall[s].append(wall_s)
                        cyc_cpu[s].append(cpu_s)
                        cyc_files[s] = f
                    else:
                        f = os.path.join(out_dir, f"radiant_{s}spp.exr")
                        render_s, cpu_s = radiant.render_timed(scene, f, s, 0, res)
                        rad_times[s].append(render_s)
                        rad_cpu[s].append(cpu_s)
                        rad_files[s] = f
        cycles.close()
        cyc_sec = [min(cyc_times[s]) for s in spps]
        rad_sec = [min(rad_times[s]) for s in spps]
        cyc_err = [radiant.rel_mse(cyc_files[s], reference)[0] for s in spps]
        rad_err = [radiant.rel_mse(rad_files[s], reference)[0] for s in spps]

        # Agreement of the converged images.
        if not args.no_agreement:
            print(f"peer_cycles: {name}: converged Cycles ({args.reference_spp} spp)", flush=True)
            cycles = Cycles(scene, os.path.join(out_dir, "cycles_converged"), 0, res)
            got = cycles.render(args.reference_spp, 0)
            cycles.close()
            conv_err, conv_bias = radiant.rel_mse(got[3], reference)
            # The yardstick: two radiant renders that differ only in the seed.
            second = os.path.join(out_dir, "reference_seed2.exr")
            radiant.render(scene, second, args.reference_spp, 2, res)
            noise, noise_bias = radiant.rel_mse(second, reference)
            figures[f"{name}.converged_mean_bias_relative"] = conv_bias
            figures[f"{name}.converged_relmse_cycles_vs_radiant"] = conv_err
            figures[f"{name}.converged_mean_bias_relative_radiant_seed2_vs_seed1"] = noise_bias
            figures[f"{name}.converged_relmse_radiant_seed2_vs_seed1"] = noise
            figures[f"{name}.cycles_converged_render_seconds"] = got[0]

        half = len(spps) // 2
        ratio = math.exp(sum(math.log(c / r) for c, r in zip(cyc_err[half:], rad_err[half:]))
                         / (len(spps) - half))
        figures[f"{name}.ladder_spp"] = spps
        figures[f"{name}.radiant_relmse_by_spp"] = rad_err
        figures[f"{name}.cycles_relmse_by_spp"] = cyc_err
        figures[f"{name}.radiant_seconds_by_spp"] = rad_sec
        figures[f"{name}.cycles_seconds_by_spp"] = cyc_sec
        figures[f"{name}.cycles_path_tracing_seconds_by_spp"] = [min(cyc_path[s]) for s in spps]
        figures[f"{name}.cycles_wall_with_sync_seconds_by_spp"] = [min(cyc_wall[s]) for s in spps]
        rad_fit, cyc_fit = fit_time(spps, rad_sec), fit_time(spps, cyc_sec)
        rad_cpu_sec = [min(rad_cpu[s]) for s in spps]
        cyc_cpu_sec = [min(cyc_cpu[s]) for s in spps]
        rad_cpu_per_spp = fit_line(spps, rad_cpu_sec)
        cyc_cpu_per_spp = fit_line(spps, cyc_cpu_sec)
        figures[f"{name}.radiant_cpu_seconds_by_spp"] = rad_cpu_sec
        figures[f"{name}.cycles_cpu_seconds_by_spp"] = cyc_cpu_sec
        figures[f"{name}.radiant_cpu_seconds_per_spp"] = rad_cpu_per_spp
        figures[f"{name}.cycles_cpu_seconds_per_spp"] = cyc_cpu_per_spp
        figures[f"{name}.radiant_fixed_seconds"], figures[f"{name}.radiant_seconds_per_spp"] = rad_fit
        figures[f"{name}.cycles_fixed_seconds"], figures[f"{name}.cycles_seconds_per_spp"] = cyc_fit
        figures[f"{name}.radiant_samples_per_second"] = pixels / rad_fit[1]
        figures[f"{name}.cycles_samples_per_second"] = pixels / cyc_fit[1]
        figures[f"{name}.relmse_ratio_cycles_over_radiant_at_equal_spp"] = ratio
        for t in targets:
            k = target_key(t)
            nr = spp_to_target(spps, rad_err, t)
            nc = spp_to_target(spps, cyc_err, t)
            tr = rad_fit[0] + rad_fit[1] * nr if nr else None
            tc = cyc_fit[0] + cyc_fit[1] * nc if nc else None
            figures[f"{name}.radiant_spp_to_relmse_{k}"] = nr
            figures[f"{name}.cycles_spp_to_relmse_{k}"] = nc
            figures[f"{name}.radiant_seconds_to_relmse_{k}"] = tr
            figures[f"{name}.cycles_seconds_to_relmse_{k}"] = tc
            figures[f"{name}.speedup_at_relmse_{k}"] = tc / tr if tr and tc else None
            cpu = (cyc_cpu_per_spp * nc) / (rad_cpu_per_spp * nr) if nr and nc else None
            figures[f"{name}.cpu_speedup_at_relmse_{k}"] = cpu
            rows.append((name, k, nr, nc, tr, tc, tc / tr if tr and tc else None, cpu))

        print(f"\n{name} ({width}x{height}), relMSE against radiant {args.reference_spp} spp:")
        print("| spp | radiant s | radiant relMSE | Cycles s | Cycles relMSE |")
        print("|----:|----------:|---------------:|---------:|--------------:|")
        for s, a, b, c, d in zip(spps, rad_sec, rad_err, cyc_sec, cyc_err):
            print(f"| {s} | {a:.4f} | {b:.3e} | {c:.4f} | {d:.3e} |")
        if not args.no_agreement:
            print(f"converged ({args.reference_spp} spp) against the reference: Cycles mean bias "
                  f"{conv_bias:+.2e}, relMSE {conv_err:.2e}; radiant with another seed: mean bias "
                  f"{noise_bias:+.2e}, relMSE {noise:.2e} (noise alone)")
        print(f"CPU seconds per spp: radiant {rad_cpu_per_spp:.3e}, Cycles {cyc_cpu_per_spp:.3e}")
        print(f"time fit (seconds = fixed + per_spp * spp): radiant {rad_fit[0]:.4f} + "
              f"{rad_fit[1]:.3e} spp, Cycles {cyc_fit[0]:.4f} + {cyc_fit[1]:.3e} spp; samples/s: "
              f"radiant {figures[name + '.radiant_samples_per_second']:.3g}, "
              f"Cycles {figures[name + '.cycles_samples_per_second']:.3g}; "
              f"relMSE ratio Cycles/radiant at equal spp {ratio:.3f}", flush=True)

    print("\n| scene | target relMSE | radiant spp | Cycles spp | radiant s | Cycles s "
          "| speedup (Cycles s / radiant s) | speedup in CPU seconds |")
    print("|-------|--------------:|------------:|-----------:|----------:|---------:"
          "|-------------------------------:|-----------------------:|")
    for name, k, nr, nc, tr, tc, sp, cpu in rows:
        print(f"| {name} | {k} | {fmt(nr, '.1f')} | {fmt(nc, '.1f')} | {fmt(tr, '.4f')} "
              f"| {fmt(tc, '.4f')} | {fmt(sp, '.2f')} | {fmt(cpu, '.2f')} |")
    figures["loadavg_end"] = os.getloadavg()[0]
    print(f"(1-minute load average {figures['loadavg_start']:.1f} -> {figures['loadavg_end']:.1f} "
          f"on {figures['cores']} cores)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1)
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
