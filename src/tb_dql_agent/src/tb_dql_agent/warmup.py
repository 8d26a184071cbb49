"""Compile the learner's numba kernel into the cache ahead of time (tools/build.sh runs this), so that an agent
node's first gradient step in realtime does not stall for the compilation."""

from __future__ import annotations

import time

import numpy as np

from tb_dql_agent import fused


def main() -> None:
    started = time.monotonic()
    rule = fused.UpdateRule(0.99, False, False, False, alpha=0.9, eps=1e-6, lr=1e-3)
    p, square, grad = np.zeros((1, 8), np.float32), np.zeros((1, 8), np.float32), np.ones((1, 8), np.float32)
    fused._rmsprop(rule, p, square, grad)
    print(f"tb_dql_agent: numba kernel ready in {time.monotonic() - started:.1f} s")


if __name__ == "__main__":
    main()
