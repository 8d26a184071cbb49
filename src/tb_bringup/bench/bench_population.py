#!/usr/bin/env python3
"""Population training throughput with Fig. 4's settings (arena_4x4, the default config; 3 methods × 5 seeds):
the runs as populations over P processes, then one agent alone, in one session on this machine. Agent env-steps/s
are summed over the members (each step has its update once 64 transitions are stored). --updates-only times the
members' updates alone on filled replay memories: the ceiling the update sets, whatever the rest of a step costs."""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads: the processes are the parallelism

import argparse
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from tb_dql_agent.config import METHODS, PRODUCTS, LearnerConfig, default_config_path, load_config

RUN = {"tensorboard": False, "checkpoint_every": 0}


def trainers(runs: list[tuple[str, int]], episodes: int, products: str):
    from tb_bringup.train import build
    from tb_stage_sim.config import SimConfig

    configs = [
        load_config(
            default_config_path(),
            {
                "run": {"seed": s, "episodes": episodes, **RUN},
                "exploration": {"method": m},
                "learner": {"products": products},
            },
        )
        for m, s in runs
    ]
    return [build(c, SimConfig()) for c in configs]


def population(runs: list[tuple[str, int]], episodes: int, products: str) -> tuple[int, float]:
    from tb_dql_agent.population import train_population
    from tb_dql_agent.trainer import RunFiles

    with tempfile.TemporaryDirectory() as out:
        files = [RunFiles(t, Path(out) / str(k)) for k, t in enumerate(trainers(runs, episodes, products))]
        started = time.perf_counter()
        train_population(files)
        return sum(f.trainer.env_steps for f in files), time.perf_counter() - started


def updates_only(
    runs: list[tuple[str, int]], rows: int, products: str, small_pages: bool = False, calls: int = 3000
) -> tuple[int, float]:
    """The members' updates and nothing else (no simulator, no acting, no episode loop), each replay memory holding
    `rows` transitions: what the update's products, masks and sampling alone allow. small_pages: the replay
    memories as plain np.zeros arrays, without the huge-page advice (the comparison)."""
    from tb_dql_agent import replay
    from tb_dql_agent.population import Population

    if small_pages:
        replay.lazy_zeros = lambda shape, dtype: np.zeros(shape, dtype)  # this worker process only
    members = trainers(runs, 1, products)
    pool = np.random.default_rng(0).random((1000, members[0].task.obs_dim), dtype=np.float32)
    for t in members:
        for i in range(rows):  # episodes of 500 steps, as the replay holds them
            t.replay.add(pool[i % 1000], i % 5, 1.0, pool[(i + 1) % 1000], i % 500 == 499, continues=i % 500 != 0)
    population = Population(members)
    everyone, replays = list(range(len(members))), [t.replay for t in members]
    population.update(everyone, replays)
    started = time.perf_counter()
    for _ in range(calls):
        population.update(everyone, replays)
    return calls * len(members), time.perf_counter() - started


def alone(run: tuple[str, int], episodes: int, products: str) -> tuple[int, float]:
    from tb_dql_agent.trainer import train

    (trainer,) = trainers([run], episodes, products)
    with tempfile.TemporaryDirectory() as out:
        started = time.perf_counter()
        train(trainer, Path(out))
        return trainer.env_steps, time.perf_counter() - started


# Where a member step's time goes: (file, function, cumulative?) as cProfile names them. numpy's products are
# ufunc calls, which cProfile does not time apart, so td_update's own time is its products (with the few numpy
# calls left between them); torch's are fused.torch_matmul calls, added where td_update makes them. _forward_into
# is the target's forward on s' (and the online network's too under double DQN or the loss on all outputs).
PARTS = {
    "update_us": ("population.py", "update", True),
    "online_products_us": ("fused.py", "td_update", False),
    "target_forward_us": ("fused.py", "_forward_into", True),
    "sampling_us": ("replay.py", "sample", True),
    "dropout_us": ("population.py", "_dropout", True),
    "env_step_us": ("sim_env.py", "step", True),
}


PRODUCT_CALLS = {("fused.py", "torch_matmul")}
# The workspace's OpenBLAS runs the whole update, products and passes, as one compiled call per update
# (fused._td_update_compiled), which cProfile cannot look into: only its total is printed
COMPILED = ("openblas-haswell", "openblas-skylakex")


def products_of(stats: dict, caller: str) -> float:
    """Seconds in the product calls fused.`caller` makes (torch's; 0 with numpy's products)."""
    return sum(
        timing[3]
        for (path, _, name), row in stats.items()
        if any(name == function and path.endswith(file) for file, function in PRODUCT_CALLS)
        for (caller_path, _, caller_name), timing in row[4].items()
        if caller_name == caller and caller_path.endswith("fused.py")
    )


def profile(runs: list[tuple[str, int]], episodes: int, products: str, out: Path) -> None:
    import cProfile
    import pstats

    profiler = cProfile.Profile()
    steps, wall = profiler.runcall(population, runs, episodes, products)
    profiler.dump_stats(out)
    stats = pstats.Stats(profiler).stats  # (file, line, function) -> (calls, primitive calls, own, cumulative, callers)
    figures = {"member_step_us": 1e6 * wall / steps}
    for key, (file, function, cumulative) in PARTS.items():
        seconds = sum(
            row[3] if cumulative else row[2]
            for (path, _, name), row in stats.items()
            if name == function and path.endswith(file)
        )
        figures[key] = 1e6 * seconds / steps
    figures["online_products_us"] += 1e6 * products_of(stats, "td_update") / steps
    if products in COMPILED:  # one compiled call: its time is the whole update's but sampling and masks
        figures["compiled_update_us"] = (
            1e6
            * sum(
                row[3]
                for (path, _, name), row in stats.items()
                if name == "_td_update_compiled" and path.endswith("fused.py")
            )
            / steps
        )
        for key in ("online_products_us", "target_forward_us"):
            del figures[key]
    print(f"profile written to {out}")
    print(
        f"members={len(runs)} products={products} profiled_agent_steps_per_s={steps / wall:.0f} "
        + " ".join(f"{k}={v:.0f}" for k, v in figures.items())
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--processes", type=int, default=2)
    p.add_argument("--episodes", type=int, default=60, help="per run")
    p.add_argument(
        "--products",
        choices=PRODUCTS,
        default=LearnerConfig().products,
        help="learner.products: whose BLAS runs the update's matrix products",
    )
    p.add_argument(
        "--profile",
        type=Path,
        metavar="FILE",
        help="train the runs as one population in this process under cProfile, write its stats to FILE and print "
        "the microseconds per member step of the update's parts and the simulator (nothing else measured)",
    )
    p.add_argument(
        "--updates-only",
        type=int,
        metavar="ROWS",
        help="time the members' updates alone, each replay memory filled with ROWS transitions, in --processes "
        "processes at once: the ceiling the update sets, whatever the rest of a step costs",
    )
    p.add_argument(
        "--small-pages",
        action="store_true",
        help="with --updates-only: replay memories without the huge-page advice (replay.py), to compare",
    )
    args = p.parse_args()
    runs = [(m, s) for s in range(args.seeds) for m in METHODS]
    if args.profile:
        profile(runs, args.episodes, args.products, args.profile)
        return
    size = -(-len(runs) // args.processes)
    groups = [runs[i : i + size] for i in range(0, len(runs), size)]
    if args.updates_only:
        with ProcessPoolExecutor(max_workers=args.processes) as pool:
            timed = list(
                pool.map(
                    updates_only,
                    groups,
                    [args.updates_only] * len(groups),
                    [args.products] * len(groups),
                    [args.small_pages] * len(groups),
                )
            )
        for g, (s, t) in zip(groups, timed, strict=True):
            print(f"population of {len(g)}: {s} updates in {t:.1f} s ({1e6 * t / s:.0f} us per member update)")
        print(
            f"members={len(runs)} processes={args.processes} products={args.products} rows={args.updates_only} "
            f"small_pages={int(args.small_pages)} "
            f"update_ceiling_agent_steps_per_s={sum(s / t for s, t in timed):.0f}"
        )
        return
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.processes) as pool:
        results = list(pool.map(population, groups, [args.episodes] * len(groups), [args.products] * len(groups)))
    wall = time.perf_counter() - started
    steps = sum(s for s, _ in results)
    for g, (s, t) in zip(groups, results, strict=True):
        print(f"population of {len(g)}: {s} agent steps in {t:.1f} s ({s / t:.0f}/s)")
    one_steps, one_wall = alone(runs[0], args.episodes, args.products)
    print(f"one agent alone: {one_steps} steps in {one_wall:.1f} s")
    print(
        f"members={len(runs)} processes={args.processes} products={args.products} "
        f"population_agent_steps_per_s={steps / wall:.0f} "
        f"one_agent_steps_per_s={one_steps / one_wall:.0f} "
        f"per_core_speedup={steps / wall / args.processes / (one_steps / one_wall):.2f}"
    )


if __name__ == "__main__":
    main()
