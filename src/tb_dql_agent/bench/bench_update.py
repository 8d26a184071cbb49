#!/usr/bin/env python3
"""One DQN update (fused.td_update: batch 64, the Fig. 2 network, Huber loss, dropout) of K stacked networks, as a
single run (K = 1) and a population (K = 5, 8, 15) takes it: milliseconds per update call, the median of repeats;
the matrix products by the library learner.products names."""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads: one run is one core

import argparse
import statistics
import time

import numpy as np
import torch

from tb_dql_agent import fused
from tb_dql_agent.config import PRODUCTS, LearnerConfig
from tb_dql_agent.network import QNetwork


def time_update(members: int, calls: int, repeats: int, products: str) -> float:
    torch.manual_seed(0)
    nets = []
    for _ in range(members):
        q, target = QNetwork(364, 5), QNetwork(364, 5)
        nets.append((q, target, torch.optim.RMSprop(q.parameters(), lr=2.5e-4, alpha=0.9, eps=1e-6)))
    flat = fused.FlatNetworks(nets)
    rule = fused.UpdateRule(0.99, True, False, False, alpha=0.9, eps=1e-6, lr=2.5e-4, products=products)
    rng = np.random.default_rng(0)
    k, b = members, 64
    batch = (
        rng.random((k, b, 364), dtype=np.float32),
        rng.integers(0, 5, (k, b)),
        rng.normal(size=(k, b)).astype(np.float32),
        rng.random((k, b, 364), dtype=np.float32),
        (rng.random((k, b)) < 0.05).astype(np.float32),
    )
    mask = ((rng.random((k, b, 64)) < 0.8) / np.float32(0.8)).astype(np.float32)
    online, scratch = np.zeros(k, bool), fused.Scratch()
    args = (rule, flat.layout, flat.q, flat.target, flat.square, batch, mask, online, scratch)
    fused.td_update(*args)
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(calls):
            fused.td_update(*args)
        times.append((time.perf_counter() - started) / calls * 1e3)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--calls", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--products", choices=PRODUCTS, default=LearnerConfig().products)
    args = parser.parse_args()
    torch.set_num_threads(1)  # as a trainer sets it (run.torch_threads): torch's products on one core
    figures = {k: time_update(k, args.calls, args.repeats, args.products) for k in (1, 5, 8, 15)}
    print(" ".join(f"update_ms_k{k}={ms:.3f}" for k, ms in figures.items()))


if __name__ == "__main__":
    main()
