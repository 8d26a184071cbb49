#!/usr/bin/env python3
"""Replay memory: address space and resident memory of a 1,000,000-transition buffer, empty and full; sample time."""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from tb_dql_agent.replay import ReplayBuffer


def rss_mb() -> float:
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--capacity", type=int, default=1_000_000)
    parser.add_argument("--dtype", default="float32", choices=["float32", "float16"])
    args = parser.parse_args()
    base = rss_mb()
    rb = ReplayBuffer(args.capacity, 364, args.dtype)
    empty = rss_mb() - base
    obs = np.random.default_rng(0).random(364).astype(np.float32)
    t0 = time.perf_counter()
    for t in range(args.capacity):
        rb.add(obs, t % 5, 1.0, obs, t % 500 == 499, continues=t % 500 != 0)
    fill_s = time.perf_counter() - t0
    full = rss_mb() - base
    t0 = time.perf_counter()
    for _ in range(2000):
        rb.sample(64)
    sample_us = (time.perf_counter() - t0) / 2000 * 1e6
    print(f"capacity={args.capacity} dtype={args.dtype} transitions={len(rb)} fill_s={fill_s:.1f}")
    print(
        f"nbytes_mb={rb.nbytes / 1e6:.0f} rss_empty_mb={empty:.0f} rss_full_mb={full:.0f} sample64_us={sample_us:.1f}"
    )


if __name__ == "__main__":
    main()
