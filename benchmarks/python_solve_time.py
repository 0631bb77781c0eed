#!/usr/bin/env python3
"""Time of the bundled real pair through `dualheading solve` and through the
Python module's dualheading.solve(), run alternately, each in a fresh process.

Usage (from the repository root, after building the CLI and the module):
  /usr/bin/python3 benchmarks/python_solve_time.py [--build build] [--runs 15]
Prints the median and minimum of: the CLI's own loop time (its "time" line)
and wall time; the module's import (with numpy), solve() call, loop
(SolveResult.time_s) and the Python process's wall time."""

import argparse
import os
import re
import statistics
import subprocess
import sys
import time

REAL = "data/real/septentrio_static_1m"
PY_RUN = """
import time
t0 = time.perf_counter()
import dualheading
t1 = time.perf_counter()
run = dualheading.solve("{d}/base.obs", "{d}/rover.obs", "{d}/base.nav", 0.9902)
t2 = time.perf_counter()
print(t1 - t0, t2 - t1, run.time_s, len(run))
""".format(d=REAL)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()
    cli = [os.path.join(args.build, "bin", "dualheading"), "solve", "--base", f"{REAL}/base.obs",
           "--rover", f"{REAL}/rover.obs", "--nav", f"{REAL}/base.nav", "--baseline-length",
           "0.9902", "--output", os.devnull]
    env = dict(os.environ, PYTHONPATH=os.path.join(args.build, "python"))
    times = {k: [] for k in ("cli loop", "cli wall", "py import", "py solve()", "py loop",
                             "py wall")}
    for _ in range(args.runs):
        start = time.perf_counter()
        out = subprocess.run(cli, capture_output=True, text=True, check=True)
        times["cli wall"].append(time.perf_counter() - start)
        times["cli loop"].append(float(re.search(r"^time ([0-9.]+) s", out.stderr, re.M)[1]))
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", PY_RUN], capture_output=True, text=True,
                             env=env, check=True)
        times["py wall"].append(time.perf_counter() - start)
        imp, call, loop, epochs = out.stdout.split()
        assert int(epochs) == 301, epochs
        times["py import"].append(float(imp))
        times["py solve()"].append(float(call))
        times["py loop"].append(float(loop))
    print(f"{args.runs} runs each, load average {os.getloadavg()[0]:.1f}")
    for name, values in times.items():
        print(f"{name:11s} median {statistics.median(values):.3f} s  min {min(values):.3f} s")


if __name__ == "__main__":
    main()
