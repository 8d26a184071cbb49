"""Compile the learner's numba kernels into the cache ahead of time (tools/build.sh runs this), so that an agent
node's first gradient step in realtime does not stall for the compilation."""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from tb_dql_agent import fused, openblas


def main() -> None:
    started = time.monotonic()
    # one update of a tiny network: the kernels' argument types do not depend on the sizes
    rule = fused.UpdateRule(0.99, True, False, False, alpha=0.9, eps=1e-6, lr=1e-3)
    layout = fused.Layout([(4, 8), (4,), (4, 4), (4,), (5, 4), (5,)])
    q, target, square = (np.zeros((1, layout.size), np.float32) for _ in range(3))
    obs = np.ones((1, 2, 8), np.float32)
    batch = (obs, np.zeros((1, 2), np.int64), np.ones((1, 2), np.float32), obs, np.zeros((1, 2), np.float32))
    mask = np.ones((1, 2, 4), np.float32)
    fused.td_update(rule, layout, q, target, square, batch, mask, np.zeros(1, bool))
    try:  # the default learner.products: the whole update compiled around the workspace's OpenBLAS
        openblas.check_cpu("openblas-haswell")
    except openblas.BlasError as e:
        print(f"tb_dql_agent: {e}")
    else:
        rule = dataclasses.replace(rule, products="openblas-haswell")
        fused.td_update(rule, layout, q, target, square, batch, mask, np.zeros(1, bool))
    print(f"tb_dql_agent: numba kernels ready in {time.monotonic() - started:.1f} s")


if __name__ == "__main__":
    main()
