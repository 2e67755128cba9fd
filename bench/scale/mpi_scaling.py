#!/usr/bin/python3
"""Scale-out of one render over MPI ranks (docs/scale_out.md): the same
scene as 1 process x 2 threads (plain radiant), 2 ranks x 1 thread and 4
ranks x 1 thread oversubscribed (radiant-mpi under mpirun).

    bench/scale/mpi_scaling.py [--radiant-mpi build/radiant-mpi] [--spp 1024]
                               [--resolution 384 384] [--repeats 2] [--json OUT.json]

Per configuration, the best (shortest render) of --repeats runs:
- `render_seconds`, `samples_per_second` (from --stats-json);
- `efficiency` = samples/s of the configuration / samples/s of 1 x 2
  (the same two cores either way; 1 = no cost from MPI);
- `cpu_seconds`: user + system CPU of the whole job (getrusage of the
  children: mpirun and every rank), and `cpu_work_ratio` = that of 1 x 2 /
  this one: below 1 when the ranks add work (polling, packing, merging),
  whatever else the machine runs;
- rank 0's `merge_seconds` (receiving and unpacking results),
  `pack_seconds` (packing tiles), bytes received, `state_bytes_per_pixel`,
  `merge_microseconds_per_tile` and `bytes_per_pixel_per_pass` (both ways).
The 1 x 2 and MPI runs alternate, so that load from other work hits all."""
import argparse
import os
import resource
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import common  # noqa: E402


def cpu_seconds():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def one_run(cmd, stats_path):
    before = cpu_seconds()
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"mpi_scaling: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    stats = common.read_json(stats_path)
    stats["wall_seconds"] = wall
    stats["cpu_seconds"] = cpu_seconds() - before
    return stats


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radiant-mpi", default=os.path.join(common.ROOT, "build", "radiant-mpi"))
    ap.add_argument("--scene", default=os.path.join(common.ROOT, "scenes", "default.json"))
    ap.add_argument("--spp", type=int, default=1024)
    ap.add_argument("--resolution", type=int, nargs=2, default=[384, 384])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    work = common.work_dir("scale")
    radiant = common.radiant_binary()
    flags = [a.scene, "--spp", str(a.spp), "--resolution", *map(str, a.resolution), "--quiet"]
    mpirun = ["mpirun", "--oversubscribe", "--allow-run-as-root", "--bind-to", "none"]
    configs = {
        "1x2": lambda out, st: [radiant, "render", *flags, "-o", out, "--threads", "2", "--stats-json", st],
        "2x1": lambda out, st: mpirun + ["-np", "2", a.radiant_mpi, "render", *flags, "-o", out, "--threads", "1",
                                         "--stats-json", st],
        "4x1": lambda out, st: mpirun + ["-np", "4", a.radiant_mpi, "render", *flags, "-o", out, "--threads", "1",
                                         "--stats-json", st],
    }
    best = {}
    for rep in range(a.repeats):
        for name, make in configs.items():
            out, st = os.path.join(work, f"{name}.exr"), os.path.join(work, f"{name}.json")
            s = one_run(make(out, st), st)
            print(f"  {name} run {rep + 1}: {s['render_seconds']:.2f} s render, {s['wall_seconds']:.2f} s wall, "
                  f"{s['cpu_seconds']:.2f} s CPU", file=sys.stderr)
            if name not in best or s["render_seconds"] < best[name]["render_seconds"]:
                best[name] = s
    base = best["1x2"]
    pixels = a.resolution[0] * a.resolution[1]
    rows = {}
    for name, s in best.items():
        row = {"render_seconds": s["render_seconds"], "wall_seconds": s["wall_seconds"],
               "samples_per_second": s["samples_per_second"],
               "efficiency": s["samples_per_second"] / base["samples_per_second"],
               "cpu_seconds": s["cpu_seconds"], "cpu_work_ratio": base["cpu_seconds"] / s["cpu_seconds"]}
        m = s.get("mpi")
        if m:
            tiles = max(1, m["tiles_sent"])
            row.update({"merge_seconds": m["rank0_merge_seconds"], "pack_seconds": m["rank0_pack_seconds"],
                        "rank0_bytes_received": m["rank0_bytes_received"],
                        "state_bytes_per_pixel": m["state_bytes_per_pixel"],
                        "tiles_sent": m["tiles_sent"],
                        "merge_microseconds_per_tile": 1e6 * m["rank0_merge_seconds"] / tiles,
                        "bytes_per_pixel_both_ways": 2 * m["state_bytes_per_pixel"],
                        "received_bytes_per_pixel": m["rank0_bytes_received"] / pixels,
                        "per_rank": [{k: r[k] for k in ("rank", "camera_samples", "tiles", "busy_seconds",
                                                        "waiting_seconds", "bytes_sent")} for r in m["per_rank"]]})
        rows[name] = row
    print(f"{'config':8} {'render s':>9} {'samples/s':>11} {'efficiency':>10} {'CPU s':>7} {'CPU ratio':>9} "
          f"{'merge s':>8} {'us/tile':>8}")
    for name, r in rows.items():
        print(f"{name:8} {r['render_seconds']:9.2f} {r['samples_per_second']:11.4g} {r['efficiency']:10.3f} "
              f"{r['cpu_seconds']:7.2f} {r['cpu_work_ratio']:9.3f} {r.get('merge_seconds', 0):8.3f} "
              f"{r.get('merge_microseconds_per_tile', 0):8.1f}")
    if a.json:
        common.write_json(a.json, {"scene": a.scene, "spp": a.spp, "resolution": a.resolution, "configs": rows})


if __name__ == "__main__":
    main()
