"""Test-session setup: one BLAS thread per process, as the CLI does (ringsuite/cli/main.py).

On the shared 2-core machine OpenBLAS's default threads oversubscribe the CPUs: a
dense 800-DOF beam eigensolve took seconds instead of ~0.1 s. Set before numpy is
first imported (pytest imports this file before the test modules); a value already
in the environment wins.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
