#!/usr/bin/env python3
"""A training step's dropout mask (batch 64 × 64 hidden units, keep 0.8): drawn by dropout.MaskGenerator against
torch's own bernoulli_ on a torch.Generator from the same state (the same masks), microseconds per mask, best of
repeats."""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
import torch

from tb_dql_agent.dropout import MaskGenerator


def best_us(draw: Callable[[], object], calls: int, repeats: int) -> float:
    draw()
    best = float("inf")
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(calls):
            draw()
        best = min(best, (time.perf_counter() - started) / calls * 1e6)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rows", type=int, default=64)
    parser.add_argument("--hidden", type=int, default=64)
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    torch.set_num_threads(1)
    reference = torch.Generator().manual_seed(0)
    ours = MaskGenerator(reference.get_state())
    mask = np.empty((args.rows, args.hidden), dtype=np.float32)
    tensor = torch.empty(args.rows, args.hidden)
    ours_us = best_us(lambda: ours.fill(mask, 0.8), args.calls, args.repeats)
    torch_us = best_us(lambda: tensor.bernoulli_(0.8, generator=reference), args.calls, args.repeats)
    print(f"rows={args.rows} hidden={args.hidden} calls={args.calls} repeats={args.repeats}")
    print(f"mask_us={ours_us:.1f} torch_bernoulli_us={torch_us:.1f} ratio={torch_us / ours_us:.2f}")


if __name__ == "__main__":
    main()
