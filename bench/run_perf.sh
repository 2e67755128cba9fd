#!/usr/bin/env bash
# Every performance benchmark in one run, then one markdown table.
#
#   bench/run_perf.sh [--with-cycles] [--quick] [--no-readme]
#
# Builds radiant (Release), generates the 1M-triangle mesh scene and the
# point-light box, then runs the ceiling bench (raw Embree against radiant on
# the same ray mix; the box also with all threads), the
# micro-benchmarks, the end-to-end and scaling benches, the comparison with
# Embree's tutorial path tracer (installs embree-tools when missing) and,
# with --with-cycles, the comparison with Blender's Cycles (installs blender
# when missing: a large package, so it is opt-in). The JSON of every part goes
# to build/perf/results/, the tables to docs/performance_results.md and into
# the README (between <!-- perf:begin --> and <!-- perf:end -->, unless
# --no-readme). About 3 minutes on 2 idle cores; Cycles adds 24 minutes at
# load 9-15 on 2 cores (one thread per renderer; less when idle); --quick is
# a few minutes with fewer repeats (for checking the pipeline, not for figures).
#
# Environment: RADIANT_BUILD_DIR (default: build).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${RADIANT_BUILD_DIR:-$root/build}"
case "$build_dir" in /*) ;; *) build_dir="$root/$build_dir" ;; esac
with_cycles=0
quick=0
readme=1
for arg in "$@"; do
  case "$arg" in
    --with-cycles) with_cycles=1 ;;
    --quick) quick=1 ;;
    --no-readme) readme=0 ;;
    *) echo "run_perf.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done
py=/usr/bin/python3
out="$build_dir/perf/results"
mkdir -p "$out"

"$root/tools/setup.sh" --deps-only
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
radiant="$build_dir/radiant"

# The machine, for the table's heading.
embree_version="$(dpkg-query -W -f='${Version}' libembree3-3 2>/dev/null || echo unknown)"
$py - "$out/machine.json" "$embree_version" <<'EOF'
import datetime, json, os, sys
cpu = "unknown CPU"
with open("/proc/cpuinfo") as f:
    for line in f:
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
with open("/proc/meminfo") as f:
    mem_kib = int(f.readline().split()[1])
json.dump({"cpu": cpu, "cores": os.cpu_count(), "memory_gib": round(mem_kib / 2**20),
           "embree": sys.argv[2], "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
           "loadavg_start": os.getloadavg()[0]}, open(sys.argv[1], "w"), indent=1)
EOF

repeats=3
[ "$quick" = 1 ] && repeats=1
quick_flag=()
[ "$quick" = 1 ] && quick_flag=(--quick)

echo "== the 1M-triangle scene"
mesh_json="$($py "$root/bench/scenes/make_mesh.py" --triangles 1000000 --out "$build_dir/perf/meshes" | tail -1 | awk '{print $2}')"

echo "== the point-light box (250k triangles)"
box_json="$($py "$root/bench/scenes/make_box.py" --out "$build_dir/perf/box" | tail -1 | awk '{print $1}')"

echo "== ceiling (raw Embree on radiant's ray mix), one thread"
RADIANT_CEILING_SCENES="$mesh_json,$box_json" "$build_dir/radiant_bench" --benchmark_filter='^BM_Ceiling' \
  --benchmark_out="$out/ceiling.json" --benchmark_out_format=json

echo "== ceiling of the point-light box, all threads"
RADIANT_CEILING_STANDARD=0 RADIANT_CEILING_SCENES="$box_json" RADIANT_CEILING_THREADS="$(nproc)" \
  "$build_dir/radiant_bench" --benchmark_filter='^BM_Ceiling' \
  --benchmark_out="$out/ceiling_all_threads.json" --benchmark_out_format=json

echo "== micro-benchmarks"
micro_min_time=()
[ "$quick" = 1 ] && micro_min_time=(--benchmark_min_time=0.01)
"$build_dir/radiant_bench" --benchmark_filter='^BM_Micro' "${micro_min_time[@]}" \
  --benchmark_out="$out/micro_raw.json" --benchmark_out_format=json >/dev/null
$py "$root/bench/micro/micro_table.py" "$out/micro_raw.json" --json "$out/micro.json" | head -5

echo "== end to end"
$py "$root/bench/perf/end_to_end.py" --radiant "$radiant" --repeats "$repeats" "${quick_flag[@]}" \
  --work "$build_dir/perf" --json "$out/end_to_end.json"

echo "== scaling"
$py "$root/bench/perf/scaling.py" --radiant "$radiant" --repeats "$repeats" "${quick_flag[@]}" \
  --work "$build_dir/perf" --json "$out/scaling.json"

echo "== Embree's tutorial path tracer"
$py "$root/bench/peers/peer_embree.py" --radiant "$radiant" --repeat "$repeats" --json "$out/peer_embree.json"

rm -f "$out/peer_cycles.json"
if [ "$with_cycles" = 1 ]; then
  echo "== Blender Cycles"
  $py "$root/bench/peers/peer_cycles.py" --radiant "$radiant" --repeat "$repeats" --json "$out/peer_cycles.json"
fi

$py - "$out/machine.json" <<'EOF'
import json, os, sys
m = json.load(open(sys.argv[1]))
m["loadavg_end"] = os.getloadavg()[0]
json.dump(m, open(sys.argv[1], "w"), indent=1)
EOF

readme_flag=()
[ "$readme" = 1 ] && readme_flag=(--readme "$root/README.md")
echo "== table"
$py "$root/bench/perf/perf_table.py" "$out" --out "$root/docs/performance_results.md" "${readme_flag[@]}"
