"""One BLAS thread per process for the sweep runners, which bring their parallelism as processes."""

from __future__ import annotations

import os
import sys


def reexec_with_one_blas_thread(module: str) -> None:
    """Start `python -m module` again with OPENBLAS_NUM_THREADS=1 unless it is set. numpy's BLAS threads in each of
    several runs would spin on the other runs' cores, and BLAS reads its thread count once, as numpy loads."""
    if "OPENBLAS_NUM_THREADS" not in os.environ:
        os.environ["OPENBLAS_NUM_THREADS"] = "1"
        os.execv(sys.executable, [sys.executable, "-m", module, *sys.argv[1:]])
