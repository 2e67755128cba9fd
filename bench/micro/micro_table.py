#!/usr/bin/python3
"""The micro-benchmarks as a table: cost of one call of every sampling routine.

The micro-benchmarks (bench/micro/micro_sampling_bench.cpp, micro_bsdf_bench.cpp,
micro_light_bench.cpp, micro_sampler_bench.cpp; all named BM_Micro...) time
one call of one routine per Google Benchmark iteration, on precomputed inputs
(so the random number generator is not measured), single-threaded. Run them
and turn Google Benchmark's JSON into a markdown table:

    build/radiant_bench --benchmark_filter='^BM_Micro' \\
        --benchmark_out=micro.json --benchmark_out_format=json
    /usr/bin/python3 bench/micro/micro_table.py micro.json [--json micro_figures.json]

The whole set (215 cases) takes about 40 s with the default settings (each case runs for
at least 0.05 s). With --benchmark_repetitions=N the table uses the median of
the repetitions; otherwise, when a case appears more than once, its fastest
run.

Columns:
  routine           the case's label: group ("sampling", "bsdf", "light",
                    "sampler"), the routine, and its variant (BSDF parameters
                    and the viewing angle wo from the normal, light strategy
                    best / area, sampler sequence). Each .cpp's header comment
                    lists the exact inputs.
  ns/call           CPU nanoseconds per call (CPU time, so that other
                    processes on a shared machine inflate it less than wall
                    time), 1e9 / items_per_second (one item
                    = one call; the sampler sequences count one item per pixel
                    sample, or per get call for get_1d_x16 / get_2d_x8).
  Mcalls/s          million calls per second, items_per_second / 1e6.

--json OUT writes one flat JSON object {"<routine>_ns_per_call": ns, ...}
(every key carries its unit, as the figures aggregator expects).
"""

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import read_json, write_json  # noqa: E402


def routine_of(entry):
    """The label the case set, or its name without the BM_Micro prefix."""
    label = entry.get("label", "")
    if label:
        return label
    name = entry.get("run_name", entry["name"])
    return name[len("BM_Micro"):] if name.startswith("BM_Micro") else name


def collect(data):
    """Maps routine -> ns per call, in the order the cases ran."""
    runs = {}
    for entry in data.get("benchmarks", []):
        name = entry.get("run_name", entry["name"])
        if not name.startswith("BM_Micro") or entry.get("error_occurred"):
            continue
        if entry.get("run_type") == "aggregate":
            continue
        rate = entry.get("items_per_second")
        if not rate:
            continue
        runs.setdefault(routine_of(entry), []).append(1e9 / rate)
    repeated = any(e.get("run_type") == "aggregate" for e in data.get("benchmarks", []))
    out = {}
    for routine, values in runs.items():
        out[routine] = statistics.median(values) if repeated else min(values)
    return out


def table(figures):
    rows = ["| routine | ns/call | Mcalls/s |", "|---|---:|---:|"]
    for routine, ns in figures.items():
        rows.append(f"| {routine} | {ns:.2f} | {1e3 / ns:.1f} |")
    return "\n".join(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("benchmark_json", help="Google Benchmark output (--benchmark_out_format=json)")
    parser.add_argument("--json", metavar="OUT", help="write {routine_ns_per_call: ns} here")
    args = parser.parse_args()
    data = read_json(args.benchmark_json)
    figures = collect(data)
    if not figures:
        sys.exit(f"{args.benchmark_json}: no BM_Micro cases with items_per_second")
    print(table(figures))
    if args.json:
        write_json(args.json, {f"{k}_ns_per_call": round(v, 3) for k, v in figures.items()},
                   indent=None, separators=(",", ":"))


if __name__ == "__main__":
    main()
