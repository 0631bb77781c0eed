#!/usr/bin/env python3
"""The whole live chain on the vehicle (issue 15), timed: `solve --live --imu
--wheels` on the real Septentrio pair through four FIFOs, each written on the
schedule of its data (GNSS 1 Hz, IMU --imu-hz, wheels 50 Hz) sped up --speed
times, with a simulated standing IMU. Prints, as Markdown:

- latency per fused row [ms] (the CLI's latency_ms column: wall time from the
  arrival of the row's IMU sample until the row was written, waiting for the
  wheels and the GNSS solution included): median, p95, max;
- CPU per IMU sample [us]: (CPU of the fused run - CPU of `solve --live` on
  the same GNSS streams alone, paced the same way) / IMU samples; CPU =
  user + system of the child, from wait4.

Usage: benchmarks/live_fusion.py [--cli build/bin/dualheading] [--speed 10]
       [--epochs 301] [--imu-hz 100] [--fix-delay-s 2] [--runs 3]
"""
import argparse
import os
import random
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAIR = os.path.join(ROOT, "data", "real", "septentrio_static_1m")
FIRST_TOW_S = 116400.0


def rinex_blocks(path):
    """Header and one text block per epoch of a RINEX 3 observation file."""
    header, epochs, in_header = [], [], True
    with open(path) as f:
        for line in f:
            if in_header:
                header.append(line)
                in_header = "END OF HEADER" not in line
            elif line.startswith(">"):
                epochs.append([line])
            elif epochs:
                epochs[-1].append(line)
    return "".join(header), ["".join(e) for e in epochs]


def sensor_rows(epochs, imu_hz):
    """(IMU header, [(tow, row)]), (wheel header, [(tow, row)]) of a standing
    vehicle over the GNSS span: Table I z ARW on a 0.01 deg/s bias."""
    rng = random.Random(5)
    sigma_dps = 1.54e-3 * imu_hz ** 0.5
    end = FIRST_TOW_S + epochs - 1
    imu, k = [], 0
    while FIRST_TOW_S + k / imu_hz <= end + 1e-9:
        t = FIRST_TOW_S + k / imu_hz
        imu.append((t, "%.6f,%.6g,%.6g,%.9g,%.5f,%.5f,%.5f\n" % (
            t, 0.005 * rng.gauss(0, 1), 0.005 * rng.gauss(0, 1),
            0.01 + sigma_dps * rng.gauss(0, 1), 0.01 * rng.gauss(0, 1),
            0.01 * rng.gauss(0, 1), 9.81 + 0.01 * rng.gauss(0, 1))))
        k += 1
    wheels = [(FIRST_TOW_S + i / 50.0, "%.6f,1000,1000\n" % (FIRST_TOW_S + i / 50.0))
              for i in range(int((epochs - 1) * 50) + 1)]
    imu_header = "time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_mps2,accel_y_mps2,accel_z_mps2\n"
    return (imu_header, imu), ("time_s,left_ticks,right_ticks\n", wheels)


def feed(fifo, header, rows, start, speed):
    """Writes the header, then each (tow, text) at start + (tow - first) / speed."""
    with open(fifo, "w") as f:
        f.write(header)
        f.flush()
        for tow, text in rows:
            delay = start + (tow - FIRST_TOW_S) / speed - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            f.write(text)
            f.flush()


def run(cli, args, feeds, speed, tmp):
    """Starts the CLI, feeds the FIFOs on schedule; returns (cpu_s, output rows, stderr)."""
    out = os.path.join(tmp, "out.csv")
    err = os.path.join(tmp, "err.txt")
    cmd = [cli, "solve", "--live"] + args + ["--output", out]
    with open(err, "w") as e:
        proc = subprocess.Popen(cmd, stderr=e)
        start = time.monotonic() + 0.5
        threads = [threading.Thread(target=feed, args=(fifo, h, rows, start, speed))
                   for fifo, h, rows in feeds]
        for t in threads:
            t.start()
        _, status, usage = os.wait4(proc.pid, 0)
        for t in threads:
            t.join()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("failed: " + " ".join(cmd) + "\n" + open(err).read())
    with open(out) as f:
        lines = f.read().splitlines()
    return usage.ru_utime + usage.ru_stime, lines, open(err).read()


def percentile(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(p * (len(v) - 1) + 0.5))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "bin", "dualheading"))
    ap.add_argument("--speed", type=float, default=10.0)
    ap.add_argument("--epochs", type=int, default=301)
    ap.add_argument("--imu-hz", type=float, default=100.0)
    ap.add_argument("--fix-delay-s", type=float, default=2.0)
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()
    base_header, base = rinex_blocks(os.path.join(PAIR, "base.obs"))
    rover_header, rover = rinex_blocks(os.path.join(PAIR, "rover.obs"))
    base, rover = base[:a.epochs], rover[:a.epochs]
    gnss_rows = lambda blocks: [(FIRST_TOW_S + i, b) for i, b in enumerate(blocks)]
    (imu_header, imu), (wheel_header, wheels) = sensor_rows(a.epochs, a.imu_hz)
    pair = ["--nav", os.path.join(PAIR, "base.nav"), "--baseline-length", "0.9902",
            "--live-timeout-s", "30"]
    latencies, fused_cpu, gnss_cpu = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        fifos = {n: os.path.join(tmp, n) for n in ("b", "r", "i", "w")}
        for p in fifos.values():
            os.mkfifo(p)
        gnss = [(fifos["b"], base_header, gnss_rows(base)),
                (fifos["r"], rover_header, gnss_rows(rover))]
        sensors = [(fifos["i"], imu_header, imu), (fifos["w"], wheel_header, wheels)]
        for _ in range(a.runs):
            cpu, _, _ = run(a.cli, ["--base", fifos["b"], "--rover", fifos["r"]] + pair, gnss,
                            a.speed, tmp)
            gnss_cpu.append(cpu)
            cpu, lines, err = run(
                a.cli, ["--base", fifos["b"], "--rover", fifos["r"], "--imu", fifos["i"],
                        "--wheels", fifos["w"], "--fix-delay-s", str(a.fix_delay_s)] + pair,
                gnss + sensors, a.speed, tmp)
            fused_cpu.append(cpu)
            col = lines[0].split(",").index("latency_ms")
            rows = [float(l.split(",")[col]) for l in lines[1:]]
            if len(rows) != len(imu) - 1:
                sys.exit("expected %d rows, got %d\n%s" % (len(imu) - 1, len(rows), err))
            latencies += rows
    per_sample_us = 1e6 * (statistics.median(fused_cpu) - statistics.median(gnss_cpu)) / len(imu)
    print("| speed | epochs | IMU Hz | fix delay s | runs | rows/run | latency median ms | "
          "p95 ms | max ms | CPU fused s | CPU GNSS only s | CPU per IMU sample us |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    print("| %gx | %d | %g | %g | %d | %d | %.2f | %.2f | %.2f | %.3f | %.3f | %.1f |" % (
        a.speed, a.epochs, a.imu_hz, a.fix_delay_s, a.runs, len(imu) - 1,
        statistics.median(latencies), percentile(latencies, 0.95), max(latencies),
        statistics.median(fused_cpu), statistics.median(gnss_cpu), per_sample_us))


if __name__ == "__main__":
    main()
