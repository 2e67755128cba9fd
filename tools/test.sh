#!/usr/bin/env bash
# Builds radiant and runs the whole test suite through CTest, without the
# long statistical runs (label "slow"; run those with
# `ctest --test-dir build -L slow`). Installs missing packages first, so it
# works on a fresh Debian bookworm machine.
#
# Environment: RADIANT_BUILD_DIR (default: build), RADIANT_JOBS.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${RADIANT_BUILD_DIR:-$root/build}"
case "$build_dir" in /*) ;; *) build_dir="$root/$build_dir" ;; esac
jobs="${RADIANT_JOBS:-$(nproc 2>/dev/null || echo 2)}"

"$root/tools/setup.sh" --deps-only
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --label-exclude slow --output-on-failure -j "$jobs"
