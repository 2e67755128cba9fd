"""The one helper module of every Python driver in bench/: where things are
(the checkout, the charts, the bench output), finding and running the
radiant binary, reading what it prints (render time, compare --json),
reading and writing scene files, and installing a Debian package a driver
needs. The drivers live in rooms (charts/, micro/, peers/, perf/, scenes/)
and reach this file with the two lines

    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import common  # or: from common import ...

which also make the rooms importable as packages (`from scenes import
make_mesh`). The CTest test bench_layout (tools/check_bench.py) checks
that every driver does so. Standard library only: cycles_scene.py imports it
inside Blender's Python."""
import json
import os
import re
import resource
import shutil
import subprocess
import sys

BENCH = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(BENCH)
CHARTS = os.path.join(ROOT, "docs", "charts")


def bench_path(*parts):
    """A file of bench/, e.g. bench_path("scenes", "make_mesh.py")."""
    return os.path.join(BENCH, *parts)


def radiant_binary(explicit=None):
    """The radiant binary: `explicit` (a --radiant flag), else $RADIANT, else
    the first of build/, build-release/, build-tools/ that has one."""
    for given in (explicit, os.environ.get("RADIANT")):
        if given:
            if not os.path.exists(given):
                sys.exit(f"bench: the radiant binary {given} does not exist")
            return given
    for d in ("build", "build-release", "build-tools"):
        p = os.path.join(ROOT, d, "radiant")
        if os.path.exists(p):
            return p
    sys.exit("bench: set RADIANT or give --radiant (no build/radiant found)")


def work_dir(*sub):
    """$RADIANT_BENCH_OUT (default build-bench-out/), or a folder in it; made
    when missing."""
    d = os.path.join(os.environ.get("RADIANT_BENCH_OUT", os.path.join(ROOT, "build-bench-out")), *sub)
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


def radiant_cpu_seconds(args):
    """Runs radiant with `args`; returns the child's CPU seconds (user + sys),
    which other jobs' load on a shared machine moves much less than wall time."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run(args)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def render(scene, out, *flags):
    """Renders and returns the render time in seconds (rendering only)."""
    return render_seconds(run(["render", scene, "-o", out, "--quiet"] + list(flags)))


def stats_render(scene, out, *flags):
    """Renders with --stats-json beside `out` and returns the figures it wrote."""
    stats = out + ".stats.json"
    run(["render", scene, "-o", out, "--quiet", "--stats-json", stats] + list(flags))
    return read_json(stats)


def render_seconds(text):
    """The render time from what `radiant render` prints ("..., 1.23 s, ...")."""
    m = re.search(r", ([0-9.eE+-]+) s, ", text)
    return float(m.group(1)) if m else float("nan")


def compare(a, b, *flags):
    return json.loads(run(["compare", a, b, "--json"] + list(flags)))


def read_json(path):
    with open(path) as f:
        return json.load(f)


def write_json(path, value, **dump_args):
    """Writes `value` as JSON (indent 1 unless told otherwise), newline-terminated."""
    dump_args.setdefault("indent", 1)
    with open(path, "w") as f:
        json.dump(value, f, **dump_args)
        f.write("\n")


def write_scene(path, scene):
    write_json(path, scene)


def load_scene(path):
    """Reads a scene file, dropping its // and /* */ comments (outside strings)."""
    with open(path) as f:
        text = f.read()
    text = re.sub(r'"(?:\\.|[^"\\])*"|//[^\n]*|/\*.*?\*/',
                  lambda m: m.group(0) if m.group(0).startswith('"') else "",
                  text, flags=re.S)
    return json.loads(text)


def package_installed(package):
    status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", package],
                            capture_output=True, text=True).stdout
    return status.strip() == "install ok installed"


def ensure_package(package, program=None, who="bench"):
    """Installs the Debian `package` (with sudo unless root) when it, or the
    `program` it provides, is missing. Returns the program's path, if any."""
    if not package_installed(package) or (program and not shutil.which(program)):
        print(f"{who}: installing Debian's {package} package", flush=True)
        sudo = [] if os.geteuid() == 0 else ["sudo"]
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(sudo + ["apt-get", "update", "-q"], check=True, env=env)
        subprocess.run(sudo + ["apt-get", "install", "-y", "-q", "--no-install-recommends", package],
                       check=True, env=env)
    return shutil.which(program) if program else None
