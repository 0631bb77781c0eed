"""Paths and the CLI for the Python module's tests (set by tests/CMakeLists.txt)."""

import csv
import os
import subprocess
import tempfile

DATA_DIR = os.environ["DUALHEADING_DATA_DIR"]
CLI = os.environ["DUALHEADING_CLI"]
TMP_DIR = os.environ.get("DUALHEADING_TEST_TMP", tempfile.gettempdir())

REAL = os.path.join(DATA_DIR, "real", "septentrio_static_1m")
REAL_BASE = os.path.join(REAL, "base.obs")
REAL_ROVER = os.path.join(REAL, "rover.obs")
REAL_NAV = os.path.join(REAL, "base.nav")
REAL_BASELINE_M = 0.9902


def run_cli_solve(*extra):
    """`dualheading solve` on the real pair with `extra` options: its CSV rows
    as dicts of strings."""
    os.makedirs(TMP_DIR, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=TMP_DIR) as tmp:
        out = os.path.join(tmp, "cli.csv")
        subprocess.run([CLI, "solve", "--base", REAL_BASE, "--rover", REAL_ROVER, "--nav",
                        REAL_NAV, "--baseline-length", str(REAL_BASELINE_M), "--output", out,
                        "--quiet", *extra], check=True)
        with open(out, newline="") as f:
            return list(csv.DictReader(f))


def scratch_file(name, text):
    """A file in the test scratch folder holding `text`; its path."""
    os.makedirs(TMP_DIR, exist_ok=True)
    path = os.path.join(TMP_DIR, "python_" + name)
    with open(path, "w") as f:
        f.write(text)
    return path
