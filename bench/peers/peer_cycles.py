#!/usr/bin/python3
"""Peer benchmark against Blender's Cycles: the time radiant and Cycles each
need to reach the same relative MSE against one converged reference, on the
quad-light scene with occlusion and on the HDR-environment scene, for each
radiant estimator asked for (default `mis`, Cycles' own estimator family,
and `auto`, radiant's default). Opt-in (Blender is a large install; not run
in CI).

    /usr/bin/python3 bench/peers/peer_cycles.py [--json OUT.json] [--radiant BIN]
        [--estimators mis,auto[,mis/r1,...]] [--threads 1] [--resolution N]
        [--reference-spp 4096] [--max-spp 256] [--repeat 5]
        [--targets 3e-3,1e-3,3e-4] [--no-agreement] [--scenes a,b]

Installs Debian's `blender` package (Blender 3.4.1 on bookworm) when it is
missing: `apt-get install --no-install-recommends blender`, with sudo when
not root. The radiant binary is --radiant, else $RADIANT, else the first of
build/, build-release/, build-tools/. Work files go to $RADIANT_BENCH_OUT
(default build-bench-out/)/peer_cycles/.

Method (docs/performance.md "Peers" has it in full, with the table of how
each part of a radiant scene maps to Cycles, bench/peers/cycles_scene.py):

1. Reference: radiant `mis`, Sobol, --reference-spp, seed 1, all threads.
2. Agreement: Cycles at the same spp against it (relative bias of the image
   mean, relMSE), next to the yardstick of a second radiant render with
   seed 2: two images that differ by noise alone.
3. Ladders: spp 1, 2, 4, ..., --max-spp with seed 0 for Cycles and for each
   estimator, --threads threads each (default 1: on a shared machine one
   thread per renderer keeps the CPU-time figures comparable), --repeat
   times, interleaved rung by rung (the order rotates with the repeat). One
   Blender process holds the built scene and renders on request.
4. Error: `radiant compare --json` overall relMSE (docs/convergence.md).
5. spp to a target relMSE: log-log interpolation between the bracketing
   rungs. Time of that spp: (a) render seconds (radiant's `render_seconds`,
   Cycles' "Render time (without synchronization)") from the line fixed +
   per_spp x spp fitted to the rungs' minima; (b) CPU seconds (user +
   system, all threads) per spp, the least-squares slope over the ladder of
   radiant's rusage and of Blender's /proc/PID/stat per request, which drops
   every fixed part (process start, scene sync) and which other processes'
   load does not inflate. Speedup = Cycles' time / radiant's time.

JSON keys (SCENE = quad_occlusion | hdr_environment_lambert, E = estimator,
T = target such as 1e-3): SCENE.E.speedup_at_relmse_T (render seconds),
SCENE.E.cpu_speedup_at_relmse_T (CPU seconds), SCENE.E.radiant_spp_to_relmse_T,
SCENE.cycles_spp_to_relmse_T, SCENE.E.radiant_seconds_to_relmse_T,
SCENE.cycles_seconds_to_relmse_T, SCENE.E.radiant_cpu_seconds_per_spp,
SCENE.cycles_cpu_seconds_per_spp, SCENE.E.relmse_ratio_cycles_over_radiant_at_equal_spp
(geometric mean over the ladder's upper half), the ladders
SCENE.E.radiant_{relmse,seconds,cpu_seconds}_by_spp and SCENE.cycles_..., and
the agreement figures SCENE.converged_mean_bias_relative,
SCENE.converged_relmse_cycles_vs_radiant and their yardsticks
SCENE.converged_*_radiant_seed2_vs_seed1.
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

    def render(self, scene, out, spp, seed, resolution, variant="mis", threads=0):
        """Renders with a variant (an estimator, or ESTIMATOR/rN: with --replicates N);
        returns (render-only seconds, CPU seconds of the whole process)."""
        estimator, _, replicates = variant.partition("/r")
        args = ["render", scene, "-o", out, "--spp", spp, "--seed", seed, "--estimator", estimator,
                "--sampler", "sobol", "--threads", threads, "--quiet"]
        if replicates:
            args += ["--replicates", replicates]
        if resolution:
            args += ["--resolution", resolution, resolution]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        if self.stats_json:
            stats = out + ".stats.json"
            self.run(args + ["--stats-json", stats])
            with open(stats) as f:
                seconds = float(json.load(f)["render_seconds"])
        else:
            seconds = render_seconds(self.run(args))
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
        return seconds, cpu

    def rel_mse(self, image, reference):
        d = json.loads(self.run(["compare", image, reference, "--json"]))
        return d["errors"]["overall"]["rel_mse"], d["bias"]["relative"]


# ----------------------------------------------------------------- Cycles
class Cycles:
    """One Blender process that builds the scene once and renders on request
    (bench/peers/cycles_scene.py --serve), so Cycles' renders can be interleaved
    with radiant's rung by rung."""

    def __init__(self, scene, out_dir, seed, resolution, threads=0):
        cmd = ["blender", "-b", "--factory-startup", "--debug-cycles", "-P", CYCLES_SCRIPT, "--",
               "--scene", scene, "--out-dir", out_dir, "--seed", seed, "--threads", threads, "--serve"]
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
        """Returns (render seconds without sync, image file, CPU seconds of the request)."""
        cpu0 = self.cpu_seconds()
        self.proc.stdin.write(f"{spp} {rep}\n")
        self.proc.stdin.flush()
        start = len(self.log)
        self._read_until(lambda line: line.startswith("PEER_CYCLES_END"))
        text = "".join(self.log[start:])
        m_file = re.search(r"PEER_CYCLES_BEGIN spp=\d+ rep=\d+ file=(.*)", text)
        m_render = re.search(r"Render time \(without synchronization\): ([0-9.eE+-]+)", text)
        if not (m_file and m_render and os.path.exists(m_file.group(1))):
            sys.exit(f"peer_cycles: no Cycles render time or image for spp {spp}:\n{text[-3000:]}")
        self.log = self.log[-200:]
        return float(m_render.group(1)), m_file.group(1), self.cpu_seconds() - cpu0

    def close(self):
        self.proc.stdin.write("quit\n")
        self.proc.stdin.close()
        for _ in self.proc.stdout:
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
    negligible), fixed the median of the residuals (at least 0)."""
    half = len(spps) // 2
    per_spp = statistics.median(t / n for n, t in zip(spps[half:], seconds[half:]))
    fixed = max(0.0, statistics.median(t - per_spp * n for n, t in zip(spps, seconds)))
    return fixed, per_spp


def fit_line(spps, seconds):
    """Least-squares slope of seconds against spp (CPU seconds, whose fixed
    part, process start or scene sync, the slope drops)."""
    n = len(spps)
    mx, my = sum(spps) / n, sum(seconds) / n
    return (sum((x - mx) * (y - my) for x, y in zip(spps, seconds))
            / sum((x - mx) ** 2 for x in spps))


def target_key(t):
    mantissa, exponent = f"{t:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def fmt(x, spec=".3g"):
    return "n/a" if x is None else format(x, spec)


def ladder_figures(spps, minima, errors, cpu):
    """The fitted time line, the CPU slope and the ladders of one renderer."""
    fixed, per_spp = fit_time(spps, minima)
    return {"seconds_by_spp": minima, "relmse_by_spp": errors, "cpu_seconds_by_spp": cpu,
            "fixed_seconds": fixed, "seconds_per_spp": per_spp,
            "cpu_seconds_per_spp": fit_line(spps, cpu)}


# ----------------------------------------------------------------- stages
def run_ladders(radiant, scene, out_dir, spps, args, res):
    """Cycles and every estimator, rung by rung, --repeat times; returns
    {who: ladder figures}, who = "cycles" or an estimator."""
    who_all = ["cycles"] + args.estimators
    times = {w: {s: [] for s in spps} for w in who_all}
    cpus = {w: {s: [] for s in spps} for w in who_all}
    files = {w: {} for w in who_all}
    cycles = Cycles(scene, os.path.join(out_dir, "cycles"), 0, res, args.threads)
    for rep in range(args.repeat):
        print(f"peer_cycles: {os.path.basename(out_dir)}: ladders, repeat {rep + 1}/{args.repeat}",
              flush=True)
        order = who_all[rep % len(who_all):] + who_all[:rep % len(who_all)]
        for s in spps:
            for who in order:
                if who == "cycles":
                    seconds, f, cpu = cycles.render(s, rep)
                else:
                    f = os.path.join(out_dir, f"radiant_{who.replace('/', '_')}_{s}spp.exr")
                    seconds, cpu = radiant.render(scene, f, s, 0, res, who, args.threads)
                times[who][s].append(seconds)
                cpus[who][s].append(cpu)
                files[who][s] = f
    cycles.close()
    reference = os.path.join(out_dir, "reference.exr")
    return {w: ladder_figures(spps, [min(times[w][s]) for s in spps],
                              [radiant.rel_mse(files[w][s], reference)[0] for s in spps],
                              [min(cpus[w][s]) for s in spps]) for w in who_all}


def agreement(radiant, scene, out_dir, args, res):
    """Converged Cycles against the reference, and the seed-2 yardstick."""
    cycles = Cycles(scene, os.path.join(out_dir, "cycles_converged"), 0, res, 0)
    got = cycles.render(args.reference_spp, 0)
    cycles.close()
    reference = os.path.join(out_dir, "reference.exr")
    conv_err, conv_bias = radiant.rel_mse(got[1], reference)
    second = os.path.join(out_dir, "reference_seed2.exr")
    radiant.render(scene, second, args.reference_spp, 2, res)
    noise, noise_bias = radiant.rel_mse(second, reference)
    return {"converged_mean_bias_relative": conv_bias,
            "converged_relmse_cycles_vs_radiant": conv_err,
            "converged_mean_bias_relative_radiant_seed2_vs_seed1": noise_bias,
            "converged_relmse_radiant_seed2_vs_seed1": noise}


def compare_to_cycles(spps, ours, cyc, targets, pixels):
    """Speedups of one estimator's ladder over Cycles' at each target."""
    half = len(spps) // 2
    pairs = list(zip(cyc["relmse_by_spp"][half:], ours["relmse_by_spp"][half:]))
    out = {"relmse_ratio_cycles_over_radiant_at_equal_spp":
           math.exp(sum(math.log(c / r) for c, r in pairs) / len(pairs)),
           "radiant_samples_per_second": pixels / ours["seconds_per_spp"],
           "cpu_ratio_cycles_over_radiant_per_spp": cyc["cpu_seconds_per_spp"] / ours["cpu_seconds_per_spp"]}
    for t in targets:
        k = target_key(t)
        nr = spp_to_target(spps, ours["relmse_by_spp"], t)
        nc = spp_to_target(spps, cyc["relmse_by_spp"], t)
        tr = ours["fixed_seconds"] + ours["seconds_per_spp"] * nr if nr else None
        tc = cyc["fixed_seconds"] + cyc["seconds_per_spp"] * nc if nc else None
        out[f"radiant_spp_to_relmse_{k}"] = nr
        out[f"radiant_seconds_to_relmse_{k}"] = tr
        out[f"speedup_at_relmse_{k}"] = tc / tr if tr and tc else None
        out[f"cpu_speedup_at_relmse_{k}"] = ((cyc["cpu_seconds_per_spp"] * nc)
                                             / (ours["cpu_seconds_per_spp"] * nr) if nr and nc else None)
    return out


def cycles_at_targets(spps, cyc, targets):
    out = {}
    for t in targets:
        k = target_key(t)
        nc = spp_to_target(spps, cyc["relmse_by_spp"], t)
        out[f"cycles_spp_to_relmse_{k}"] = nc
        out[f"cycles_seconds_to_relmse_{k}"] = (cyc["fixed_seconds"] + cyc["seconds_per_spp"] * nc
                                                if nc else None)
    return out


# ---------------------------------------------------------------- output
def print_scene(name, fig, spps, estimators, args):
    g = lambda key: fig[f"{name}.{key}"]  # noqa: E731
    width, height = g("resolution")
    print(f"\n{name} ({width}x{height}, {args.threads or 'all'} thread(s)), relMSE against "
          f"radiant mis {args.reference_spp} spp:")
    head = " | ".join(f"{w} s | {w} CPU s | {w} relMSE" for w in ["cycles"] + estimators)
    print(f"| spp | {head} |")
    print("|----:|" + "---:|" * (3 * (len(estimators) + 1)))
    for i, s in enumerate(spps):
        cells = []
        for w in ["cycles"] + estimators:
            p = "cycles_" if w == "cycles" else f"{w}.radiant_"
            cells.append(f"{g(p + 'seconds_by_spp')[i]:.4f} | {g(p + 'cpu_seconds_by_spp')[i]:.2f} | "
                         f"{g(p + 'relmse_by_spp')[i]:.3e}")
        print(f"| {s} | " + " | ".join(cells) + " |")
    if not args.no_agreement:
        print(f"converged ({args.reference_spp} spp) against the reference: Cycles mean bias "
              f"{g('converged_mean_bias_relative'):+.2e}, relMSE "
              f"{g('converged_relmse_cycles_vs_radiant'):.2e}; radiant with another seed: mean bias "
              f"{g('converged_mean_bias_relative_radiant_seed2_vs_seed1'):+.2e}, relMSE "
              f"{g('converged_relmse_radiant_seed2_vs_seed1'):.2e} (noise alone)")
    print(f"CPU s per spp: Cycles {g('cycles_cpu_seconds_per_spp'):.3e}; " + ", ".join(
        f"{e} {g(e + '.radiant_cpu_seconds_per_spp'):.3e} (relMSE ratio Cycles/{e} at equal spp "
        f"{g(e + '.relmse_ratio_cycles_over_radiant_at_equal_spp'):.3f})" for e in estimators),
        flush=True)


def print_summary(fig, names, estimators, targets):
    print("\n| scene | estimator | target relMSE | radiant spp | Cycles spp | radiant s | Cycles s "
          "| speedup (render s) | speedup (CPU s) |")
    print("|-------|-----------|--------------:|------------:|-----------:|----------:|---------:"
          "|-------------------:|----------------:|")
    for name in names:
        for e in estimators:
            for t in targets:
                k = target_key(t)
                g = lambda key: fig.get(f"{name}.{key}")  # noqa: E731
                print(f"| {name} | {e} | {k} | {fmt(g(f'{e}.radiant_spp_to_relmse_{k}'), '.1f')} "
                      f"| {fmt(g(f'cycles_spp_to_relmse_{k}'), '.1f')} "
                      f"| {fmt(g(f'{e}.radiant_seconds_to_relmse_{k}'), '.4f')} "
                      f"| {fmt(g(f'cycles_seconds_to_relmse_{k}'), '.4f')} "
                      f"| {fmt(g(f'{e}.speedup_at_relmse_{k}'), '.2f')} "
                      f"| {fmt(g(f'{e}.cpu_speedup_at_relmse_{k}'), '.2f')} |")


# ------------------------------------------------------------------ main
def parse_args():
    ap = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--radiant", help="radiant binary")
    ap.add_argument("--estimators", default="mis,auto",
                    help="radiant estimators, comma-separated; ESTIMATOR/rN also sets --replicates N")
    ap.add_argument("--threads", type=int, default=1,
                    help="threads of every ladder render, both renderers (0: all)")
    ap.add_argument("--resolution", type=int, default=0, help="square resolution (default: the scene's)")
    ap.add_argument("--reference-spp", type=int, default=4096)
    ap.add_argument("--max-spp", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--targets", default="3e-3,1e-3,3e-4")
    ap.add_argument("--no-agreement", action="store_true", help="skip the converged Cycles render")
    ap.add_argument("--scenes", default=",".join(SCENES))
    args = ap.parse_args()
    args.estimators = [e for e in args.estimators.split(",") if e]
    if not args.estimators or args.threads < 0:
        ap.error("--estimators needs at least one estimator; --threads >= 0")
    return args


def main():
    args = parse_args()
    blender_version = ensure_blender()
    radiant = Radiant(radiant_binary(args.radiant))
    targets = [float(t) for t in args.targets.split(",")]
    spps = [1 << i for i in range(args.max_spp.bit_length()) if (1 << i) <= args.max_spp]
    out_root = work_dir("peer_cycles")
    res = args.resolution or None
    fig = {"blender_version": blender_version, "cycles_sampling_pattern": "PROGRESSIVE_MULTI_JITTER",
           "radiant_sampler": "sobol", "estimators": args.estimators, "threads": args.threads,
           "reference_spp": args.reference_spp, "ladder_spp": spps, "repeats": args.repeat,
           "area_light_watts_per_radiance_times_area": AREA_LIGHT_WATTS_PER_RADIANCE_AREA,
           "radiant_time": "render_seconds (--stats-json)" if radiant.stats_json else "stdout seconds",
           "cycles_time": "Render time (without synchronization)",
           "cpu_time": "user + system seconds per spp, least-squares slope over the ladder",
           "cores": os.cpu_count(), "loadavg_start": os.getloadavg()[0]}
    names = args.scenes.split(",")
    for name in names:
        scene = os.path.join(ROOT, SCENES[name])
        out_dir = os.path.join(out_root, name)
        os.makedirs(out_dir, exist_ok=True)
        print(f"peer_cycles: {name}: reference ({args.reference_spp} spp, radiant mis)", flush=True)
        fig[f"{name}.reference_render_seconds"] = radiant.render(
            scene, os.path.join(out_dir, "reference.exr"), args.reference_spp, 1, res)[0]
        width, height = (res, res) if res else load_scene(scene)["camera"]["resolution"]
        fig[f"{name}.resolution"] = [width, height]
        ladders = run_ladders(radiant, scene, out_dir, spps, args, res)
        if not args.no_agreement:
            print(f"peer_cycles: {name}: converged Cycles ({args.reference_spp} spp)", flush=True)
            fig.update({f"{name}.{k}": v for k, v in agreement(radiant, scene, out_dir, args, res).items()})
        cyc = ladders["cycles"]
        fig.update({f"{name}.cycles_{k}": v for k, v in cyc.items()})
        fig[f"{name}.cycles_samples_per_second"] = width * height / cyc["seconds_per_spp"]
        fig.update({f"{name}.{k}": v for k, v in cycles_at_targets(spps, cyc, targets).items()})
        for e in args.estimators:
            fig.update({f"{name}.{e}.radiant_{k}": v for k, v in ladders[e].items()})
            got = compare_to_cycles(spps, ladders[e], cyc, targets, width * height)
            fig.update({f"{name}.{e}.{k}": v for k, v in got.items()})
        print_scene(name, fig, spps, args.estimators, args)
    print_summary(fig, names, args.estimators, targets)
    fig["loadavg_end"] = os.getloadavg()[0]
    print(f"(1-minute load average {fig['loadavg_start']:.1f} -> {fig['loadavg_end']:.1f} "
          f"on {fig['cores']} cores)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(fig, f, indent=1)
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
