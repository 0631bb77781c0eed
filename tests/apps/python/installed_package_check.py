"""The dualheading Python package as `cmake --install` put it below PREFIX:
importable from there (PYTHONPATH set by ctest) and solving the real pair.
Usage: installed_package_check.py REAL_PAIR_DIR PREFIX"""

import os
import sys

import dualheading

real, prefix = sys.argv[1], sys.argv[2]
assert os.path.realpath(dualheading.__file__).startswith(os.path.realpath(prefix)), \
    dualheading.__file__
run = dualheading.solve(os.path.join(real, "base.obs"), os.path.join(real, "rover.obs"),
                        os.path.join(real, "base.nav"), 0.9902)
assert run.counts["fixed"] == 301, run
print("python ok", dualheading.__version__, run)
