"""Shared helpers for the bench scripts: finding the radiant binary, running
it, and reading what it prints (render time, compare --json)."""
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHARTS = os.path.join(ROOT, "docs", "charts")


def radiant_binary():
    env = os.environ.get("RADIANT")
    if env:
        return env
    for d in ("build", "build-release", "build-tools"):
        p = os.path.join(ROOT, d, "radiant")
        if os.path.exists(p):
            return p
    sys.exit("bench: set RADIANT to the radiant binary (no build/radiant found)")


def work_dir():
    d = os.environ.get("RADIANT_BENCH_OUT", os.path.join(ROOT, "build-bench-out"))
    os.makedirs(d, exist_ok=True)
    return d


def run(args, quiet=True):
    cmd = [radiant_binary()] + [str(a) for a in args]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    if not quiet:
        print(p.stdout, end="")
    return p.stdout


def render(scene, out, *flags):
    """Renders and returns the render time in seconds (rendering only)."""
    text = run(["render", scene, "-o", out, "--quiet"] + list(flags))
    m = re.search(r", ([0-9.eE+-]+) s, ", text)
    return float(m.group(1)) if m else float("nan")


def compare(a, b, *flags):
    return json.loads(run(["compare", a, b, "--json"] + list(flags)))


def write_scene(path, scene):
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)


def load_scene(path):
    """Reads a scene file, dropping // comment lines (the scenes use them)."""
    with open(path) as f:
        text = "".join(line for line in f if not line.lstrip().startswith("//"))
    return json.loads(text)
