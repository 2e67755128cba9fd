#!/usr/bin/env bash
# Installs what radiant needs on Debian bookworm (only the missing packages),
# builds it, and renders the default scene to an EXR and a PNG preview.
#
#   tools/setup.sh              install + build + render scenes/default.json
#   tools/setup.sh --deps-only  install the missing packages and stop
#   tools/setup.sh --no-render  install + build, no render
#   tools/setup.sh --test-deps  also install chromium and blender-data
#
# Environment: RADIANT_BUILD_DIR (default: build), RADIANT_JOBS (default: the
# number of cores). --test-deps combines with the others (tools/test.sh runs
# `tools/setup.sh --deps-only --test-deps`).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${RADIANT_BUILD_DIR:-$root/build}"
case "$build_dir" in /*) ;; *) build_dir="$root/$build_dir" ;; esac
jobs="${RADIANT_JOBS:-$(nproc 2>/dev/null || echo 2)}"

mode=all
test_deps=0
for arg in "$@"; do
  case "$arg" in
    --deps-only) mode=deps ;;
    --no-render) mode=build ;;
    --test-deps) test_deps=1 ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

# --- Dependencies: Debian packages, installed only when missing -------------
# openmpi-bin and libopenmpi-dev build radiant-mpi and run its tests
# (docs/scale_out.md). clang, libclang-rt-14-dev (the sanitizer and libFuzzer runtimes) and llvm
# (llvm-symbolizer, for readable sanitizer stacks) serve tools/test.sh's
# sanitizer and fuzzing stage (docs/fuzzing.md).
packages=(
  build-essential cmake pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
  libglm-dev libtinyobjloader-dev libtbb-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev libcli11-dev
  openmpi-bin libopenmpi-dev
  clang libclang-rt-14-dev llvm
  python3-matplotlib python3-numpy
)
# Only tools/test.sh and some scenes use these two, so the first command
# leaves them out: chromium opens the HTML report in the slow test
# ReportSlow.OpensInHeadlessChromium, blender-data holds the real HDR maps of
# the EnvironmentRealMap tests and scenes/envmaps/sunset.json (both skip or
# fail with a message naming the file when it is missing).
# Blender itself is not installed here: only the opt-in Cycles bench
# (bench/peers/peer_cycles.py, bench/run_perf.sh --with-cycles) uses it, and
# that script installs Debian's blender package when it is missing.
test_packages=(
  chromium
  blender-data
)
[ "$test_deps" = 1 ] && packages+=("${test_packages[@]}")

installed() {
  [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null)" = "install ok installed" ]
}

missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    sudo=()
  elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "setup.sh: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup.sh: all ${#packages[@]} packages are installed"
fi
[ "$mode" = deps ] && exit 0

# --- Build -------------------------------------------------------------------
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j "$jobs"
[ "$mode" = build ] && exit 0

# --- Render the default scene --------------------------------------------------
out_dir="$build_dir/renders"
mkdir -p "$out_dir"
exr="$out_dir/default.exr"
png="$out_dir/default.png"
"$build_dir/radiant" render "$root/scenes/default.json" -o "$exr" --preview "$png"
echo "setup.sh: the default scene is in"
echo "  $exr  (linear float RGB, the render)"
echo "  $png  (sRGB preview)"
