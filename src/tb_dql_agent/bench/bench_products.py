#!/usr/bin/env python3
"""The update's first-layer products by each library of learner.products, on one thread (the workspace's OpenBLAS on
the kernels --openblas names: a process loads one set): a stacked
(K, 64, 364) × (K, 364, 64)ᵀ forward product and a (K, 64, 64) × (K, 64, 364) weight gradient, microseconds per
member (best of repeats), for K = 1, 5, 8, 15; and GFLOP/s of one large 4096 × 364 × 256 product, the rate each
library reaches when the shapes are no obstacle."""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads: one run is one core

import argparse
import time

import numpy as np
import torch

from tb_dql_agent import fused, openblas


def best_us(product: fused.Product, a: np.ndarray, b: np.ndarray, out: np.ndarray, calls: int, repeats: int) -> float:
    """Microseconds per product(a, b, out) call, the best of `repeats` runs of `calls`."""
    product(a, b, out)
    best = float("inf")
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(calls):
            product(a, b, out)
        best = min(best, (time.perf_counter() - started) / calls * 1e6)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--calls", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--openblas", choices=tuple(openblas.CORES), default="openblas-haswell")
    args = parser.parse_args()
    torch.set_num_threads(1)
    kernels = args.openblas.removeprefix("openblas-")
    libraries: dict[str, fused.Product] = {
        kernels: openblas.product(args.openblas),
        "numpy": np.matmul,
        "torch": fused.torch_matmul,
    }
    rng = np.random.default_rng(0)
    figures: dict[str, float] = {}
    for k in (1, 5, 8, 15):
        obs = rng.standard_normal((k, 64, 364), dtype=np.float32)
        w1 = rng.standard_normal((k, 64, 364), dtype=np.float32)
        dz1_t = rng.standard_normal((k, 64, 64), dtype=np.float32)
        z1, gw1 = np.empty((k, 64, 64), np.float32), np.empty((k, 64, 364), np.float32)
        for name, product in libraries.items():
            forward = best_us(product, obs, np.swapaxes(w1, -1, -2), z1, args.calls, args.repeats)
            grad = best_us(product, dz1_t, obs, gw1, args.calls, args.repeats)
            figures[f"{name}_forward_us_k{k}"] = forward / k
            figures[f"{name}_grad_us_k{k}"] = grad / k
    a = rng.standard_normal((1, 4096, 364), dtype=np.float32)
    b = rng.standard_normal((1, 364, 256), dtype=np.float32)
    out = np.empty((1, 4096, 256), np.float32)
    for name, product in libraries.items():
        us = best_us(product, a, b, out, max(args.calls // 25, 1), args.repeats)
        figures[f"{name}_large_gflops"] = 2 * 4096 * 364 * 256 / us / 1e3
    print(" ".join(f"{key}={value:.1f}" for key, value in figures.items()))


if __name__ == "__main__":
    main()
