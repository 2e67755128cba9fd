#!/bin/sh
# Regenerates every chart and table in docs/: the convergence charts (error
# against spp and time), the speed-against-accuracy chart of the local
# shading approximations, the stability table in docs/stability.md, and the
# HTML report, adaptive sampling against uniform spp, and the time to equal
# error of mis, cv and auto (cv_equal_error.py). About 11 minutes
# on 2 cores.
#   usage: bench/run_charts.sh [RADIANT_BINARY]
# Intermediate images go to $RADIANT_BENCH_OUT (default build-bench-out/);
# the Monte Carlo references are cached there between runs.
set -e
here=$(cd "$(dirname "$0")" && pwd)
if [ -n "$1" ]; then RADIANT=$(cd "$(dirname "$1")" && pwd)/$(basename "$1"); export RADIANT; fi
cd "$here"
/usr/bin/python3 scenes/make_sky.py
/usr/bin/python3 charts/convergence.py
/usr/bin/python3 charts/approximations.py
/usr/bin/python3 charts/lobes.py
/usr/bin/python3 charts/stability.py
/usr/bin/python3 charts/adaptive.py
/usr/bin/python3 charts/cv_equal_error.py
if [ -f charts/report.py ]; then /usr/bin/python3 charts/report.py; fi
