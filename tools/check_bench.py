#!/usr/bin/python3
"""Keeps bench/ tidy (the CTest test bench_layout runs it):

- every file lives in a room (ROOMS below); at the top only the shared
  pieces (TOP) stay;
- every Python driver imports the shared module bench/common.py, through the
  line that puts bench/ on sys.path, and defines none of common.py's public
  functions again;
- every Python file byte-compiles (py_compile; the bytecode goes to a
  temporary folder, never into the checkout);
- every bench/ file the README, docs/, tests/, tools/, CMakeLists.txt and
  bench/ itself name exists (src/ and include/ are not read).

    /usr/bin/python3 tools/check_bench.py [BENCH_DIR]

Prints one line per problem and exits with status 1 if there is any."""
import ast
import glob
import os
import py_compile
import re
import sys
import tempfile

ROOMS = {
    "micro": "Google Benchmark micro-benchmarks of single routines and their table",
    "perf": "throughput, ceiling and end-to-end drivers, the performance table",
    "peers": "comparisons with other renderers",
    "charts": "the charts, tables and report in docs/",
    "scenes": "generators of bench scenes and their data",
    "scale": "scale-out over MPI ranks (radiant-mpi, docs/scale_out.md)",
}
TOP = {"common.py", "bench_main.cpp", "run_perf.sh", "run_charts.sh"}
BOOTSTRAP = "sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))"
IMPORT = re.compile(r"^(from common import |import common\b)", re.M)


def public_functions(path):
    with open(path) as f:
        try:
            tree = ast.parse(f.read(), path)
        except SyntaxError:
            return set()  # byte_compile reports it
    return {n.name for n in tree.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")}


def check_driver(path, shared, problems):
    with open(path) as f:
        text = f.read()
    if BOOTSTRAP not in text:
        problems.append(f"{path}: does not put bench/ on sys.path ({BOOTSTRAP})")
    if not IMPORT.search(text):
        problems.append(f"{path}: does not import the shared module (from common import ...)")
    again = sorted(public_functions(path) & shared)
    if again:
        problems.append(f"{path}: defines {', '.join(again)} again (use common.py's)")


def byte_compile(path, out_dir, problems):
    try:
        py_compile.compile(path, cfile=os.path.join(out_dir, "check.pyc"), doraise=True)
    except py_compile.PyCompileError as e:
        problems.append(f"{path}: does not byte-compile: {e.msg.strip().splitlines()[-1]}")


NAMED = re.compile(r"(?<![\w.-])(?<!scenes/)bench/((?:[\w*-]+/)*[\w*-]+\.(?:py|cpp|sh))\b")
NAMING = ["README.md", "CMakeLists.txt", "docs", "tests", "tools", "bench"]


def check_named_paths(bench, problems):
    """Every bench/ path named in the project's text still exists."""
    root = os.path.dirname(bench)
    files = []
    for name in NAMING:
        path = os.path.join(root, name)
        if os.path.isfile(path):
            files.append(path)
        for top, dirs, names in os.walk(path) if os.path.isdir(path) else ():
            dirs[:] = [d for d in dirs if d != "__pycache__"]
            files += [os.path.join(top, n) for n in names if n.endswith((".md", ".cpp", ".h", ".py", ".sh", ".txt"))]
    for path in sorted(files):
        with open(path, errors="replace") as f:
            for number, line in enumerate(f, 1):
                for m in NAMED.finditer(line):
                    if not glob.glob(os.path.join(bench, m.group(1))):
                        problems.append(f"{path}:{number}: names bench/{m.group(1)}, which does not exist")


def main():
    bench = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                               "..", "bench")
    bench = os.path.normpath(bench)
    problems, drivers = [], []
    for name in sorted(os.listdir(bench)):
        path = os.path.join(bench, name)
        if name == "__pycache__":
            continue
        if os.path.isdir(path):
            if name not in ROOMS:
                problems.append(f"{path}: not a room of bench/ (known: {', '.join(sorted(ROOMS))})")
                continue
            for root, dirs, files in os.walk(path):
                dirs[:] = [d for d in dirs if d != "__pycache__"]
                drivers += [os.path.join(root, f) for f in sorted(files) if f.endswith(".py")]
        elif name not in TOP:
            problems.append(f"{path}: belongs in a room ({', '.join(sorted(ROOMS))})")
    common = os.path.join(bench, "common.py")
    shared = public_functions(common) if os.path.exists(common) else set()
    if not shared:
        problems.append(f"{common}: missing or without functions")
    with tempfile.TemporaryDirectory() as out_dir:
        if os.path.exists(common):
            byte_compile(common, out_dir, problems)
        for path in drivers:
            check_driver(path, shared, problems)
            byte_compile(path, out_dir, problems)
    check_named_paths(bench, problems)
    for p in problems:
        print(p)
    if not drivers:
        problems.append("no drivers found")
        print(f"{bench}: no Python drivers found")
    print(f"check_bench: {len(drivers)} drivers, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
