#!/usr/bin/env python3
"""Times a command: `timed_run.py OUT RUNS CMD...` writes
"median_wall_s peak_rss_kb median_cpu_s" to OUT (CPU = user + system of the
child, from wait4). Microsecond resolution, unlike /usr/bin/time's 10 ms,
which is half of a whole 300-epoch `solve`; the median of RUNS runs keeps one
page-cache or scheduler hiccup out of a short run's ratio.

The peak RSS comes from a run under /usr/bin/time: a child spawned from here
counts this interpreter's pages until it execs. With RUNS == 1 that is the
timed run too (time adds ~3 ms, nothing next to a long run); otherwise it is
one extra run. The child inherits stdin/stdout/stderr; a failing run exits
with its status."""
import os
import statistics
import sys
import tempfile
import time


def run(cmd):
    """Runs cmd once; returns (wall_s, cpu_s)."""
    start = time.perf_counter()
    pid = os.posix_spawnp(cmd[0], cmd, os.environ)
    _, status, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit(code if code > 0 else 1)
    return wall, usage.ru_utime + usage.ru_stime


def main():
    out_path, runs, cmd = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    with tempfile.NamedTemporaryFile("r") as rss:
        measured = run(["/usr/bin/time", "-f", "%M", "-o", rss.name] + cmd)
        peak_kb = int(rss.read().split()[-1])
    timings = [measured] if runs == 1 else [run(cmd) for _ in range(runs)]
    wall = statistics.median(t[0] for t in timings)
    cpu = statistics.median(t[1] for t in timings)
    with open(out_path, "w") as out:
        out.write(f"{wall:.6f} {peak_kb} {cpu:.6f}\n")


if __name__ == "__main__":
    main()
