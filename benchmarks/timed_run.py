#!/usr/bin/env python3
"""Times a command: `timed_run.py OUT RUNS CMD...` runs CMD RUNS times in a row
and writes "median_wall_s peak_rss_kb median_cpu_s" to OUT (CPU = user +
system of the child, from wait4). Microsecond resolution, unlike
/usr/bin/time's 10 ms, which is a third of a whole 300-epoch `solve`; the
median of a few runs keeps one page-cache or scheduler hiccup out of a short
run's ratio. The child inherits stdin/stdout/stderr. Exits with the child's
status if a run fails."""
import os
import statistics
import sys
import time


def main():
    out_path, runs, cmd = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    walls, cpus, peak_kb = [], [], 0
    for _ in range(runs):
        start = time.perf_counter()
        pid = os.posix_spawnp(cmd[0], cmd, os.environ)
        _, status, usage = os.wait4(pid, 0)
        walls.append(time.perf_counter() - start)
        code = os.waitstatus_to_exitcode(status)
        if code != 0:
            sys.exit(code if code > 0 else 1)
        cpus.append(usage.ru_utime + usage.ru_stime)
        peak_kb = max(peak_kb, usage.ru_maxrss)
    with open(out_path, "w") as out:
        out.write(f"{statistics.median(walls):.6f} {peak_kb} {statistics.median(cpus):.6f}\n")


if __name__ == "__main__":
    main()
