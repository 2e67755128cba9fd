#!/usr/bin/python3
"""Checks that the RADIANT_LTO option does what docs/performance.md says
(the CTest test lto_option runs it): a configuration with -DRADIANT_LTO=ON
succeeds with the given compiler, every source of radiant_lib, radiant_cli
and the radiant executable is compiled with -flto, and no other target's
sources are (radiant-mpi's own files, when MPI is found). Only configures,
never builds (a few seconds: find_package and CheckIPOSupported's probe).

    /usr/bin/python3 tools/check_lto.py SOURCE_DIR CXX_COMPILER

Prints one line per problem and exits with status 1 if there is any."""
import json
import os
import subprocess
import sys
import tempfile

# The files that make up radiant_lib, radiant_cli and radiant (CMakeLists.txt).
LTO_FOLDERS = ("src/core/", "src/accel/", "src/bsdfs/", "src/lights/", "src/samplers/",
               "src/integrators/", "src/io/", "src/scene/", "src/tools/")
LTO_FILES = ("src/app/main.cpp", "src/app/render_command.cpp", "src/app/radiant.cpp")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    source, cxx = os.path.abspath(sys.argv[1]), sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="radiant_lto_") as build:
        env = dict(os.environ)
        env.pop("CMAKE_CXX_COMPILER_LAUNCHER", None)  # nothing is compiled here
        cmd = ["cmake", "-S", source, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
               f"-DCMAKE_CXX_COMPILER={cxx}", "-DRADIANT_LTO=ON",
               "-DRADIANT_BUILD_TESTS=OFF", "-DRADIANT_BUILD_BENCH=OFF"]
        run = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if run.returncode != 0:
            print(f"check_lto: configuring with -DRADIANT_LTO=ON failed:\n{run.stderr}")
            return 1
        with open(os.path.join(build, "compile_commands.json")) as f:
            commands = json.load(f)
    problems = []
    seen = 0
    for entry in commands:
        rel = os.path.relpath(entry["file"], source)
        wanted = rel.startswith(LTO_FOLDERS) or rel in LTO_FILES
        has = "-flto" in entry["command"]
        seen += wanted
        if wanted and not has:
            problems.append(f"check_lto: {rel} is compiled without -flto")
        elif has and not wanted:
            problems.append(f"check_lto: {rel} is compiled with -flto (not part of radiant)")
    if seen < len(LTO_FILES) + 1:
        problems.append("check_lto: compile_commands.json names none of radiant_lib's sources")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
