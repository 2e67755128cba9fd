#!/usr/bin/python3
"""Turns the JSON files of one `bench/run_perf.sh` run into markdown tables.

    bench/perf/perf_table.py RESULTS_DIR [--out docs/performance_results.md] [--readme README.md]

RESULTS_DIR holds what run_perf.sh wrote: ceiling.json (Google Benchmark
output of BM_Ceiling, one thread), ceiling_all_threads.json (the point-light
box with all threads), micro_raw.json (BM_Micro*), end_to_end.json,
scaling.json, peer_embree.json and, when Cycles was run, peer_cycles.json.
A missing file leaves its section out; steps.json (bench/perf/steps.py, run
separately because it builds radiant at several commits) adds the table of
what each optimisation step bought. The tables go to stdout, to --out
(the whole set, micro-benchmarks included) and, with --readme, between the
markers `<!-- perf:begin -->` and `<!-- perf:end -->` of the README (the
summary and the main tables, without the micro-benchmarks).
"""
import argparse
import datetime
import os
import platform
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import bench_path, read_json  # noqa: E402


def load(results, name):
    path = os.path.join(results, name)
    return read_json(path) if os.path.exists(path) else None


def fmt(v, spec=".2f", none="n/a"):
    return none if v is None else format(v, spec)


def machine_line(results):
    info = load(results, "machine.json") or {}
    cpu = info.get("cpu") or platform.processor() or "unknown CPU"
    parts = [f"{cpu}, {info.get('cores', os.cpu_count())} cores, {info.get('memory_gib', '?')} GiB"]
    if info.get("embree"):
        parts.append(f"Embree {info['embree']}")
    if info.get("date"):
        parts.append(info["date"])
    if info.get("loadavg_start") is not None:
        parts.append(f"1-min load average {info['loadavg_start']:.1f} at the start, "
                     f"{info.get('loadavg_end', float('nan')):.1f} at the end")
    return "; ".join(parts)


# ---------------------------------------------------------------------------
# Sections. Each returns (markdown lines, summary rows [(target, measured, met)]).

def ceiling_bench(results, name):
    """The BM_Ceiling entry of a Google Benchmark JSON file and its scenes."""
    data = load(results, name)
    bench = data and next((b for b in data["benchmarks"] if b["name"].startswith("BM_Ceiling")), None)
    if not bench:
        return None, []
    scenes = sorted({k[: -len("_fraction")] for k in bench if k.endswith("_fraction")},
                    key=lambda s: list(bench).index(s + "_fraction"))
    return bench, scenes


def scene_label(s):
    if s.startswith("bumpy_"):
        return f"mesh_1m ({s})"
    if s.startswith("box_"):
        return f"point-light box ({s})"
    return s


# The render-core goals for the ray rate: the point-light box at all threads,
# and the Monte Carlo scenes (the default Cornell-like room, quad_occlusion).
BOX_GOAL, MC_GOAL, MC_SCENES = 0.70, 0.55, ("default", "quad_occlusion")


def ceiling_section(results):
    bench, scenes = ceiling_bench(results, "ceiling.json")
    box_lines, summary = box_all_threads(results)
    if not bench:
        return box_lines, summary
    lines = ["### Ceiling: radiant against raw Embree on the same rays",
             "",
             "Millions of rays per CPU second, one thread. The ray mix is the one a `mis` render traces "
             "(camera rays in 16x16 tiles, one shadow ray per light sample, one BSDF ray where the scene "
             "has an extended light), traced "
             "by Embree alone with each interface (bench/perf/ceiling_bench.cpp). radiant renders with the "
             "scene's own render block (as `radiant render` does) at the same spp and threads: *whole* is "
             "the rays it counted over the CPU time of the whole render call (film, passes, image), "
             "*per sample* the extra rays of that render over a 1-spp render divided by the extra CPU "
             "time (the steady state, without the fixed costs).",
             "",
             "| scene | rtcIntersect1/Occluded1 | packets of 8 | packets of 16 | streams (1M) | best | "
             "radiant, whole | whole / best | radiant, per sample | per sample / best |",
             "|-------|------:|------:|------:|------:|------:|------:|------:|------:|------:|"]
    for s in scenes:
        g = lambda k: bench.get(f"{s}_{k}_rays_per_s", 0.0) * 1e-6  # noqa: E731
        steady = bench.get(s + "_fraction_per_sample")
        lines.append(f"| {scene_label(s)} | {g('single'):.2f} | {g('packet8'):.2f} | {g('packet16'):.2f} | "
                     f"{g('stream'):.2f} | {g('best'):.2f} | {g('radiant'):.2f} | {100 * bench[s + '_fraction']:.0f}% | "
                     f"{fmt(bench.get(s + '_radiant_per_sample_rays_per_s', 0.0) * 1e-6 if steady else None)} | "
                     f"{fmt(100 * steady if steady else None, '.0f')}{'%' if steady else ''} |")
    lines.append("")
    mc = [(s, bench[s + "_fraction"]) for s in MC_SCENES if s in scenes]
    summary.append((f"Monte Carlo scenes ({', '.join(MC_SCENES)}): rays/s >= {MC_GOAL:.2f} of the best Embree "
                    "interface, one thread",
                    " / ".join(f"{f:.2f}" for _, f in mc) if mc else "n/a",
                    bool(mc) and min(f for _, f in mc) >= MC_GOAL))
    return lines + box_lines, summary


def box_all_threads(results):
    """The point-light box's ceiling with all threads: a line and its goal row."""
    bench, scenes = ceiling_bench(results, "ceiling_all_threads.json")
    box = next((s for s in scenes if s.startswith("box_")), None)
    goal = f"point-light box: rays/s >= {BOX_GOAL:.2f} of the raw-Embree ceiling, all threads"
    if not box:
        return [], [(goal, "n/a (no ceiling_all_threads.json)", None)]
    f = bench[box + "_fraction"]
    g = lambda k: bench.get(f"{box}_{k}_rays_per_s", 0.0) * 1e-6  # noqa: E731
    lines = [f"The point-light box ({box}) with all threads, camera and shadow rays only "
             f"(`RADIANT_CEILING_THREADS`): best Embree interface {g('best'):.2f}, radiant {g('radiant'):.2f} "
             f"million rays per CPU second, {100 * f:.0f}% (whole render)"
             + (f"; per sample {g('radiant_per_sample'):.2f}, {100 * bench[box + '_fraction_per_sample']:.0f}%"
                if box + "_fraction_per_sample" in bench else "") + ".", ""]
    return lines, [(goal, f"{f:.2f}", f >= BOX_GOAL)]


def end_to_end_section(results):
    data = load(results, "end_to_end.json")
    if not data:
        return [], []
    lines = ["### End to end: `radiant render` on the standard scenes",
             "",
             "All cores, best of the repeats (bench/perf/end_to_end.py); rays are radiant's own count.",
             "",
             "| scene | size | spp | triangles | render s | Msamples/s | Mrays/s | rays/sample | load s | BVH s | peak MiB |",
             "|-------|------|----:|----------:|---------:|-----------:|--------:|------------:|-------:|------:|---------:|"]
    for name, r in data["scenes"].items():
        lines.append(
            f"| {name} | {r['width']}x{r['height']} | {r['spp']} | {r['triangles']} | {r['render_seconds']:.3f} | "
            f"{r['samples_per_second'] * 1e-6:.2f} | {fmt(r.get('rays_per_second') and r['rays_per_second'] * 1e-6)} | "
            f"{fmt(r.get('rays_per_sample'))} | {fmt(r.get('load_seconds'), '.3f')} | "
            f"{fmt(r.get('bvh_build_seconds'), '.3f')} | {r['peak_rss_bytes'] / 2**20:.0f} |")
    lines.append("")
    return lines, []


def scaling_section(results):
    data = load(results, "scaling.json")
    if not data:
        return [], []
    lines, summary = [], []
    threads = data.get("threads")
    if threads:
        lines += ["### Scaling with threads",
                  "",
                  "Efficiency = T1 / (N x TN). The idle estimate removes the time radiant's threads "
                  "waited for a core held by another process (from /proc schedstat; bench/perf/scaling.py).",
                  "",
                  "| scene | N | T1 s | TN s | efficiency | idle estimate | other load before |",
                  "|-------|--:|-----:|-----:|-----------:|--------------:|------------------:|"]
        effs, idle = [], []
        for name, r in threads.items():
            effs.append(r["efficiency"])
            if r.get("efficiency_idle_estimate") is not None:
                idle.append(r["efficiency_idle_estimate"])
            lines.append(f"| {name} | {r['threads']} | {r['t1_render_seconds']:.3f} | {r['tn_render_seconds']:.3f} | "
                         f"{r['efficiency']:.2f} | {fmt(r.get('efficiency_idle_estimate'))} | "
                         f"{100 * r.get('busy_fraction_before', 0):.0f}% |")
        lines.append("")
        measured = f"{min(effs):.2f} .. {max(effs):.2f} measured"
        if idle:
            measured += f"; {min(idle):.2f} .. {max(idle):.2f} idle estimate"
        summary.append(("parallel efficiency >= 90% on all cores", measured, min(effs) >= 0.9))
    tri = data.get("triangles")
    if tri:
        fit = tri.get("fit", {})
        lines += ["### Scaling with triangle count",
                  "",
                  f"The generated bumpy object (bench/scenes/make_mesh.py) under the HDR sky, {tri['width']}x{tri['height']}, "
                  f"{tri['spp']} spp.",
                  "",
                  "| triangles | render s | Mrays/s | load s | BVH s | peak MiB |",
                  "|----------:|---------:|--------:|-------:|------:|---------:|"]
        for r in tri["runs"]:
            lines.append(f"| {r['triangles']} | {r['render_seconds']:.3f} | {fmt(r.get('rays_per_second') and r['rays_per_second'] * 1e-6)} | "
                         f"{fmt(r.get('load_seconds'), '.3f')} | {fmt(r.get('bvh_build_seconds'), '.3f')} | "
                         f"{r['peak_rss_bytes'] / 2**20:.0f} |")
        lines.append("")
        if fit:
            lines.append(f"Memory: **{fit.get('peak_rss_bytes_per_triangle', 0):.0f} bytes per triangle** at the peak "
                         f"(slope of peak resident memory against triangles), "
                         f"{fit.get('render_bytes_per_triangle', 0):.0f} while rendering; load "
                         f"{fit.get('load_seconds_per_million_triangles', 0):.2f} s and BVH build "
                         f"{fit.get('bvh_build_seconds_per_million_triangles', 0):.2f} s per million triangles; "
                         f"render time x{fit.get('render_seconds_ratio_largest_to_smallest', 0):.2f} from the smallest "
                         f"to the largest mesh.")
            lines.append("")
            summary.append(("documented bytes per triangle",
                            f"{fit.get('peak_rss_bytes_per_triangle', 0):.0f} B peak, "
                            f"{fit.get('render_bytes_per_triangle', 0):.0f} B while rendering", True))
    image = data.get("image")
    if image:
        lines += ["### Scaling with image size", "",
                  "| size | spp | render s | ns per pixel sample |", "|-----:|----:|---------:|------:|"]
        for r in image:
            ns = r["render_seconds"] * 1e9 / (r["width"] * r["height"] * r["spp"])
            lines.append(f"| {r['width']}x{r['height']} | {r['spp']} | {r['render_seconds']:.3f} | {ns:.0f} |")
        lines.append("")
    return lines, summary


TUTORIAL_GOAL = 2.0


def peer_embree_section(results):
    d = load(results, "peer_embree.json")
    if not d:
        return [], []
    lines = ["### Against Embree's tutorial path tracer",
             "",
             f"Its Cornell box (cornell_box.obj and .ecs camera), one point light, {d.get('width', '?')}x{d.get('height', '?')}, "
             f"`pathtracer --max-path-length 1` against `radiant render scenes/bench/embree_cornell.json` "
             "(bench/peers/peer_embree.py); samples per second, best of the repeats.",
             "",
             "| threads | Embree pathtracer | radiant | radiant / Embree |",
             "|---------|------------------:|--------:|-----------------:|"]
    ratios = []
    for tag in ("all", "1"):
        e = d.get(f"embree_pathtracer_samples_per_second_threads_{tag}")
        r = d.get(f"radiant_samples_per_second_threads_{tag}")
        if e and r:
            ratios.append(r / e)
            label = f"all ({d.get('threads_all_count', '?')})" if tag == "all" else tag
            lines.append(f"| {label} | {e * 1e-6:.2f} M | {r * 1e-6:.2f} M | {r / e:.2f} |")
    if d.get("embree_pathtracer_samples_per_cpu_second_threads_1"):
        e = d["embree_pathtracer_samples_per_cpu_second_threads_1"]
        r = d["radiant_samples_per_cpu_second_threads_1"]
        lines.append(f"| 1, per CPU second | {e * 1e-6:.2f} M | {r * 1e-6:.2f} M | {r / e:.2f} |")
    lines.append("")
    summary = [(f"at least {TUTORIAL_GOAL:g}x Embree's tutorial path tracer per sample",
                " / ".join(f"{x:.2f}x" for x in ratios) + " (all threads / 1 thread)",
                bool(ratios) and min(ratios) >= TUTORIAL_GOAL)]
    return lines, summary


CYCLES_TARGETS = {"mis": 2.0, "auto": 3.0}  # the goals: mis >= 2x Cycles, auto >= 3x


def peer_cycles_section(results):
    d = load(results, "peer_cycles.json")
    if not d:
        return [], [(f"{e} at least {x:g}x faster than Cycles to the same error",
                     "not run (opt-in: --with-cycles)", None) for e, x in CYCLES_TARGETS.items()]
    estimators = d.get("estimators", ["mis"])
    scenes = sorted({k.split(".")[0] for k in d if "." in k and "speedup_at_relmse" in k})
    threads = d.get("threads", 0)
    lines = ["### Against Blender Cycles (opt-in)",
             "",
             f"Time to reach a relative MSE against a converged reference, both with direct light only, "
             f"{threads or 'all'} thread(s) each, interleaved (bench/peers/peer_cycles.py). Speedup = "
             "Cycles' time / radiant's, in render seconds and in CPU seconds per spp times spp.",
             "",
             "| scene | estimator | target relMSE | radiant spp | Cycles spp | radiant s | Cycles s "
             "| speedup (render s) | speedup (CPU s) |",
             "|-------|-----------|--------------:|------------:|-----------:|----------:|---------:"
             "|------:|------:|"]
    speedups = {e: [] for e in estimators}
    for s in scenes:
        targets = {k.split("cycles_spp_to_relmse_")[1] for k in d if k.startswith(s + ".cycles_spp_to_relmse_")}
        for e in estimators:
            for k in sorted(targets, key=float, reverse=True):
                g = lambda key: d.get(f"{s}.{key}")  # noqa: E731
                cpu = g(f"{e}.cpu_speedup_at_relmse_{k}")
                if cpu:
                    speedups[e].append(cpu)
                lines.append(f"| {s} | {e} | {k} | {fmt(g(f'{e}.radiant_spp_to_relmse_{k}'), '.1f')} | "
                             f"{fmt(g(f'cycles_spp_to_relmse_{k}'), '.1f')} | "
                             f"{fmt(g(f'{e}.radiant_seconds_to_relmse_{k}'), '.3f')} | "
                             f"{fmt(g(f'cycles_seconds_to_relmse_{k}'), '.3f')} | "
                             f"{fmt(g(f'{e}.speedup_at_relmse_{k}'))} | {fmt(cpu)} |")
    lines.append("")
    summary = []
    for e, x in CYCLES_TARGETS.items():
        got = speedups.get(e, [])
        summary.append((f"{e} at least {x:g}x faster than Cycles to the same error (CPU s)",
                        f"{min(got):.1f}x .. {max(got):.1f}x" if got else "n/a", bool(got) and min(got) >= x))
    return lines, summary


def steps_section(results):
    d = load(results, "steps.json")
    if not d:
        return [], []
    scenes = d["scenes"]
    lines = ["### What each step bought",
             "",
             "radiant built at each commit, one thread, best of the repeats; bench/perf/steps.py times "
             "all versions in one run of its own (before the run above); speed-up over the first row.",
             "",
             "| step | commit | " + " | ".join(f"{s} s" for s in scenes) + " |",
             "|---|---|" + "---:|" * len(scenes)]
    for v in d["versions"]:
        lines.append(f"| {v['label']} | {v['commit']} | " + " | ".join(
            f"{v[s + '_render_seconds']:.3f} (x{v[s + '_speedup_over_first']:.2f})" for s in scenes) + " |")
    lines.append("")
    return lines, []


def micro_section(results):
    raw = os.path.join(results, "micro_raw.json")
    if not os.path.exists(raw):
        return []
    table = subprocess.run([sys.executable, bench_path("micro", "micro_table.py"), raw],
                           capture_output=True, text=True, check=True).stdout
    return ["### Micro-benchmarks", "", "CPU time per call (bench/micro/micro_*_bench.cpp, one thread).", "", table.strip(), ""]


def build(results):
    body, summary = [], []
    for section in (ceiling_section, end_to_end_section, scaling_section, peer_embree_section, peer_cycles_section,
                    steps_section):
        lines, rows = section(results)
        body += lines
        summary += rows
    head = [f"Measured {machine_line(results)}.", "",
            "| goal | measured | met |", "|---|---|---|"]
    for target, measured, met in summary:
        head.append(f"| {target} | {measured} | {'yes' if met else ('n/a' if met is None else 'no')} |")
    head.append("")
    return head + body


KEPT = ("<!-- kept:begin -->", "<!-- kept:end -->")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results")
    ap.add_argument("--out")
    ap.add_argument("--readme")
    args = ap.parse_args()
    main_lines = build(args.results)
    text = "\n".join(main_lines)
    print(text)
    if args.out:
        # A block between the KEPT markers (figures measured by hand, e.g.
        # the issue-12 profile) survives the rewrite, right after the intro.
        kept = []
        if os.path.exists(args.out):
            with open(args.out) as f:
                old = f.read()
            if KEPT[0] in old and KEPT[1] in old:
                kept = [KEPT[0] + old.split(KEPT[0], 1)[1].split(KEPT[1], 1)[0] + KEPT[1], ""]
        full = ["# radiant performance: the latest run", "",
                "Written by `bench/run_perf.sh` (bench/perf/perf_table.py); how each figure is measured is in "
                "[performance.md](performance.md).", ""] + kept + main_lines + micro_section(args.results)
        with open(args.out, "w") as f:
            f.write("\n".join(full) + "\n")
    if args.readme:
        with open(args.readme) as f:
            readme = f.read()
        begin, end = "<!-- perf:begin -->", "<!-- perf:end -->"
        if begin not in readme or end not in readme:
            sys.exit(f"{args.readme}: no {begin} ... {end} markers")
        pre, rest = readme.split(begin, 1)
        _, post = rest.split(end, 1)
        shifted = [("#" + l if l.startswith("### ") else l) for l in main_lines]
        with open(args.readme, "w") as f:
            f.write(pre + begin + "\n" + "\n".join(shifted) + "\n" + end + post)


if __name__ == "__main__":
    main()
