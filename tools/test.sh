#!/usr/bin/env bash
# Builds radiant and runs the whole test suite through CTest, without the
# long statistical runs (label "slow"; run those with
# `ctest --test-dir build -L slow`). Installs missing packages first, so it
# works on a fresh Debian bookworm machine.
#
# Then a second stage (docs/fuzzing.md): a clang build with AddressSanitizer
# and UndefinedBehaviorSanitizer runs the same suite again, and each libFuzzer
# harness (fuzz/*.cpp) runs for a bounded time on a copy of its seed corpus.
# Any sanitizer report, leak, crash or fuzzer timeout fails the script.
#
# Environment: RADIANT_BUILD_DIR (default: build), RADIANT_JOBS,
# RADIANT_SKIP_SANITIZE=1 (skip the second stage),
# RADIANT_SANITIZE_BUILD_DIR (default: build-sanitize),
# RADIANT_FUZZ_SECONDS (per fuzzer, default 60).
# Option: --sanitize-only runs the second stage alone.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${RADIANT_BUILD_DIR:-$root/build}"
case "$build_dir" in /*) ;; *) build_dir="$root/$build_dir" ;; esac
jobs="${RADIANT_JOBS:-$(nproc 2>/dev/null || echo 2)}"

sanitize_only=0
for arg in "$@"; do
  case "$arg" in
    --sanitize-only) sanitize_only=1 ;;  # stage 2 alone (docs/fuzzing.md)
    *) echo "test.sh: unknown option '$arg' (known: --sanitize-only)" >&2; exit 2 ;;
  esac
done

# --test-deps: also chromium and blender-data, which only the tests use.
"$root/tools/setup.sh" --deps-only --test-deps
if [ "$sanitize_only" = 0 ]; then
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build_dir" -j "$jobs"
  ctest --test-dir "$build_dir" --label-exclude slow --output-on-failure -j "$jobs"
fi

# --- Stage 2: sanitizers and fuzzing -------------------------------------------
if [ "${RADIANT_SKIP_SANITIZE:-0}" = 1 ]; then
  echo "test.sh: RADIANT_SKIP_SANITIZE=1: sanitizer and fuzzing stage skipped"
  exit 0
fi
san_dir="${RADIANT_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
case "$san_dir" in /*) ;; *) san_dir="$root/$san_dir" ;; esac
fuzz_seconds="${RADIANT_FUZZ_SECONDS:-60}"
stage_start=$SECONDS

cmake -S "$root" -B "$san_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DRADIANT_SANITIZE=address,undefined -DRADIANT_FUZZ=ON -DRADIANT_BUILD_BENCH=OFF
cmake --build "$san_dir" -j "$jobs"
echo "test.sh: sanitizer build took $((SECONDS - stage_start)) s"

# A report stops the process with a failing status; sanitizers print nothing
# unless they find something, so the suite's one-line-stderr checks on the
# radiant binary hold. No suppressions are needed (docs/fuzzing.md).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:print_stacktrace=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# A failing suite does not stop the stage: the fuzzers run too, and the
# script fails at the end with everything reported.
failed=()
tests_start=$SECONDS
ctest --test-dir "$san_dir" --label-exclude slow --output-on-failure -j "$jobs" || failed+=("ctest (sanitizers)")
echo "test.sh: sanitizer test run took $((SECONDS - tests_start)) s"

# Each harness fuzz/fuzz_<name>.cpp has its seed corpus in fuzz/corpus/<name>
# and an optional dictionary fuzz/<name>.dict. The corpus is copied into the
# build directory, so the repository is never modified.
for src in "$root"/fuzz/fuzz_*.cpp; do
  fuzzer="$(basename "$src" .cpp)"
  name="${fuzzer#fuzz_}"
  work="$san_dir/fuzz-run/$name"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp -R "$root/fuzz/corpus/$name/." "$work/corpus/"
  dict=()
  [ -f "$root/fuzz/$name.dict" ] && dict=(-dict="$root/fuzz/$name.dict")
  echo "test.sh: fuzzing $fuzzer for $fuzz_seconds s ($(ls "$work/corpus" | wc -l) seeds)"
  rc=0
  "$san_dir/$fuzzer" -max_total_time="$fuzz_seconds" -timeout=30 -rss_limit_mb=2048 \
    -print_final_stats=1 "${dict[@]}" -artifact_prefix="$work/artifacts/" \
    "$work/corpus" >"$work/log" 2>&1 || rc=$?
  grep '^stat::' "$work/log" | sed "s/^/  $fuzzer /" || true
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
    echo "test.sh: $fuzzer FAILED (exit status $rc); the end of its log ($work/log):" >&2
    tail -n 60 "$work/log" >&2
    ls -l "$work/artifacts" >&2
    failed+=("$fuzzer")
  fi
done
echo "test.sh: sanitizer and fuzzing stage took $((SECONDS - stage_start)) s"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "test.sh: failed: ${failed[*]} (reproduce a fuzzer finding: $san_dir/<fuzzer> <artifact>)" >&2
  exit 1
fi
