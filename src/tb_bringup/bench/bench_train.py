#!/usr/bin/env python3
"""In-process training throughput: env steps/s with one gradient step (batch 64) per env step, in arena_4x4."""

from __future__ import annotations

import argparse
import time

from tb_bringup.train import build
from tb_dql_agent.config import default_config_path, load_config
from tb_stage_sim.config import SimConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=20_000, help="env steps to time (after a warm-up)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--method", default="dynamic")
    args = parser.parse_args()
    config = load_config(
        default_config_path(),
        {"run": {"episodes": 10**6, "torch_threads": args.threads}, "exploration": {"method": args.method}},
    )
    trainer = build(config, SimConfig())
    while trainer.env_steps < 2_000:
        trainer.run_episode()
    start_steps, t0 = trainer.env_steps, time.perf_counter()
    while trainer.env_steps - start_steps < args.steps:
        trainer.run_episode()
    elapsed = time.perf_counter() - t0
    steps = trainer.env_steps - start_steps
    print(f"threads={args.threads} updates={trainer.agent.updates} episodes={trainer.episode}")
    print(f"train_steps_per_s={steps / elapsed:.0f} ms_per_step={elapsed / steps * 1e3:.3f}")


if __name__ == "__main__":
    main()
