"""Fig. 4 as an experiment: static, scenario and dynamic ε × seeds in arena_4x4 under one protocol variant
(config/fig4_variants.yaml), summarised in fig4_summary.json. The runs train as populations (tb_dql_agent's
population.py: the members' updates batched, each run's files as a run alone writes them), one per local process.

    python -m tb_bringup.fig4 --variant list
    python -m tb_bringup.fig4 --variant paper --seeds 5 --episodes 818 --out runs/fig4_paper --jobs 2
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np
import yaml

from tb_bringup import sweep
from tb_bringup.blas import reexec_with_one_blas_thread
from tb_bringup.claims import claims_entry
from tb_bringup.fig4_variants import Variant, load_variants
from tb_bringup.results import (
    convergence_episode,
    goal_rate_auc,
    greedy_rounds,
    interval,
    markdown_table,
    plot_fig4,
    read_metrics,
    summary_table,
)
from tb_common.config import ConfigError, merge
from tb_dql_agent import openblas
from tb_dql_agent.config import METHODS, PRODUCTS, default_config_path
from tb_dql_agent.population import HANDOFF_MIN_EPISODES, check_memory
from tb_stage_sim.config import noise_profiles

CONVERGENCE_WINDOW = 50  # episodes of the windowed goal rate whose 90 % of final value marks convergence
CONVERGENCE_FRACTION = 0.9


def run_overrides(method: str, seed: int, episodes: int) -> dict:
    return {"run": {"seed": seed, "episodes": episodes}, "exploration": {"method": method}}


def run_group(
    config_path: str,
    variant: Variant,
    runs: list[tuple[str, int]],
    episodes: int,
    out: str,
    min_left: int = 0,
    handoff: str | None = None,
) -> str:
    """Train (or resume) these (method, seed) runs as one population in this process. handoff: the folder of the
    sweep's FileHandoff, through which members with at least min_left episodes left are handed on."""
    from tb_bringup.train import build, greedy_evaluation
    from tb_dql_agent.population import train_population
    from tb_dql_agent.trainer import RunFiles

    files = []
    for method, seed in runs:
        config = variant.config(config_path, run_overrides(method, seed, episodes))
        sim_config = variant.sim_config()
        trainer = build(config, sim_config)
        greedy = greedy_evaluation(config, sim_config)
        files.append(RunFiles(trainer, Path(out) / f"{method}_s{seed}", resume=True, greedy=greedy))
    channel = sweep.FileHandoff(handoff) if handoff is not None else None
    started = time.monotonic()
    train_population(files, handoff=channel, min_left=min_left)
    steps = sum(f.trainer.env_steps - f.steps_at_open for f in files)  # this process's, not those resumed from
    line = f"{group_name(runs)}: {steps} steps in {time.monotonic() - started:.0f} s"
    if channel is not None and channel.members:
        line += f"; handed on {group_name([runs[k] for k in channel.members])}"
    return line


def group_name(runs: list[tuple[str, int]]) -> str:
    return ", ".join(f"{m} seed {s}" for m, s in runs)


def group_task(
    config_path: str, variant: Variant, runs: list[tuple[str, int]], episodes: int, out: str, min_left: int
) -> sweep.Task:
    """The sweep's task for one population; with min_left, one that can hand members on to an idle worker."""
    subset = None
    if min_left > 0:
        subset = partial(_members_task, config_path, variant, runs, episodes, out, min_left)
    return sweep.Task(run_group, (config_path, variant, runs, episodes, out, min_left), group_name(runs), subset=subset)


def _members_task(
    config_path: str,
    variant: Variant,
    runs: list[tuple[str, int]],
    episodes: int,
    out: str,
    min_left: int,
    members: list[int],
) -> sweep.Task:
    return group_task(config_path, variant, [runs[k] for k in members], episodes, out, min_left)


def _complete(path: Path, episodes: int) -> bool:
    """A finished run is left alone, so the command can be run again to finish what an interruption left."""
    try:
        return len(read_metrics(path)["episode"]) >= episodes
    except (OSError, ValueError):
        return False


def method_summary(runs: list[dict[str, np.ndarray]], greedy: list[dict[str, np.ndarray]]) -> dict:
    """One method's runs: each figure a mean with its 95 % t-interval across seeds."""
    rounds = greedy_rounds(greedy) if greedy else []
    return {
        "runs": len(runs),
        "seeds": [int(r["seed"][0]) for r in runs],
        "total_goals": interval(r["total_goals"][-1] for r in runs),
        "violations_per_episode": interval(r["violations"].mean() for r in runs),
        "convergence_episode": interval(
            convergence_episode(r["goals"], CONVERGENCE_WINDOW, CONVERGENCE_FRACTION) for r in runs
        ),
        "goal_rate_auc": interval(goal_rate_auc(r["goals"]) for r in runs),
        "final_epsilon": interval(r["epsilon"][-1] for r in runs),
        "greedy": {"rounds": rounds, "final": rounds[-1] if rounds else None},
    }


def summary(variant: Variant, config: str, episodes: int, by_method: dict, greedy: dict) -> dict:
    methods = {m: method_summary(runs, greedy.get(m, [])) for m, runs in by_method.items()}
    judged = claims_entry(methods)
    return {
        "variant": variant.name,
        "description": variant.description,
        "noise": variant.noise,
        "config": config,
        "train": variant.train,
        "episodes": episodes,
        "intervals": "mean and 95 % t-interval across seeds (a run whose value is undefined is left out: n of 'of')",
        "convergence": (
            f"first episode at which the {CONVERGENCE_WINDOW}-episode goal rate reaches "
            f"{CONVERGENCE_FRACTION:.0%} of its final value"
        ),
        "goal_rate_auc": "mean over episodes of the cumulative goal rate (goals reached / goals assigned)",
        "methods": methods,
        **({"claims": judged} if judged else {}),
    }


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--variant", help="a protocol of config/fig4_variants.yaml, or 'list' (default: the file's default)")
    p.add_argument("--variants", help="the variants file (default: tb_bringup's config/fig4_variants.yaml)")
    p.add_argument("--noise", help="a tb_stage_sim noise profile, over the variant's")
    p.add_argument("--out", default="runs/fig4", help="one sub-directory per method and seed")
    p.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS)
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--episodes", type=int, default=818)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes at once (a local Ray's CPUs)")
    p.add_argument(
        "--backend", default="local", help="local: processes on this machine; ray: Ray tasks (tb_bringup.sweep)"
    )
    p.add_argument("--address", help="ray: HOST:PORT of a running cluster (default: a local Ray in this process)")
    p.add_argument(
        "--population",
        default="auto",
        help="runs per process, trained as one population (default auto: the runs spread over --jobs; 1: one run "
        "per process)",
    )
    p.add_argument(
        "--rebalance",
        type=int,
        default=HANDOFF_MIN_EPISODES,
        metavar="EPISODES",
        help="local backend: when a process idles, the population with the most work left hands half its members "
        "on to it (checkpointed with their replay memories, resumed exactly), those with at least EPISODES left; 0: "
        "never (default %(default)s)",
    )
    p.add_argument("--config", default=str(default_config_path()))
    p.add_argument(
        "--products",
        choices=PRODUCTS,
        help="learner.products over the config's: whose BLAS runs the update's products (openblas-skylakex: "
        "AVX-512 CPUs, about twice as fast, other rounding than the documented runs; docs/method.md)",
    )
    p.add_argument("--plot-only", action="store_true", help="only plot and summarise the runs already in --out")
    return p.parse_args(argv)


def resolve(args: argparse.Namespace) -> Variant:
    """The variant the arguments name, checked (with --noise) before any run starts."""
    variants = load_variants(args.variants, args.config)
    variant = variants.get(args.variant or variants.default)
    if args.noise is not None:
        if args.noise not in noise_profiles():
            raise ConfigError(f"--noise {args.noise!r}: expected one of {noise_profiles()}")
        variant = Variant(variant.name, variant.description, args.noise, variant.train)
    # Part of the protocol where it changes the config's: a folder holds runs of one library's rounding.
    if args.products is not None and args.products != variant.config(args.config).learner.products:
        products = {"learner": {"products": args.products}}
        variant = Variant(variant.name, variant.description, variant.noise, merge(variant.train, products))
    products_used = variant.config(args.config).learner.products
    if products_used in openblas.CORES:  # the runs' processes would fail on their first update
        try:
            openblas.check_cpu(products_used)
        except openblas.BlasError as exc:
            raise ConfigError(f"--products: {exc}" if args.products else f"{args.config}: {exc}") from None
    for name, value in (("--seeds", args.seeds), ("--episodes", args.episodes), ("--jobs", args.jobs)):
        if value < 1:
            raise ConfigError(f"{name}: expected a positive integer, got {value}")
    if args.rebalance < 0:
        raise ConfigError(f"--rebalance: expected episodes >= 0, got {args.rebalance}")
    for method in args.methods:  # the config each run will build
        variant.config(args.config, run_overrides(method, 0, args.episodes))
    return variant


def config_contents(path: str) -> object:
    """The training config a protocol is held to: the file's contents, not its path, so that the same sweep goes
    on from another checkout (a worktree, a moved clone, a cluster node)."""
    try:
        return yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return None  # unreadable: only the same path then matches (a protocol.json written before the contents)


def _describe(protocol: dict, key: str) -> str:
    if key == "config_contents":
        return f"the training config of {protocol.get('config')!r}"
    return f"{key} {protocol.get(key)!r}"


def check_protocol(out: Path, protocol: dict) -> None:
    """An output directory holds one protocol: runs of another are not mixed into its figure. `config` (the path)
    is informative; `config_contents` is compared."""
    path = out / "protocol.json"
    if path.exists():
        saved = json.loads(path.read_text())
        if "config_contents" not in saved:  # written before the contents were recorded
            saved["config_contents"] = config_contents(saved.get("config", ""))
            if saved["config_contents"] is None and saved.get("config") == protocol.get("config"):
                saved["config_contents"] = protocol.get("config_contents")
        keys = (set(saved) | set(protocol)) - {"config"}
        differ = sorted(k for k in keys if saved.get(k) != protocol.get(k))
        if differ:
            was = ", ".join(_describe(saved, k) for k in differ)
            now = ", ".join(_describe(protocol, k) for k in differ)
            raise ConfigError(f"{path}: {out} holds runs of {was}, not {now}; choose another --out")
        return
    out.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(protocol, indent=2, sort_keys=True) + "\n")


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        if args.variant == "list":
            print(load_variants(args.variants, args.config).listing())
            return 0
        variant = resolve(args)
        out = Path(args.out)
        protocol = {
            "variant": variant.name,
            "noise": variant.noise,
            "train": variant.train,
            "config": args.config,
            "config_contents": config_contents(args.config),
        }
        population = sweep.population_size(args.population)
        sweep.check_executor(args.backend, args.address)
        runs = [(m, s) for s in range(args.seeds) for m in args.methods]
        todo = (
            []
            if args.plot_only
            else [(m, s) for m, s in runs if not _complete(out / f"{m}_s{s}" / "metrics.csv", args.episodes)]
        )
        batches = sweep.groups(todo, args.jobs, population)
        # what the populations running at once here can come to hold, before any is built (on a cluster each
        # population checks its own node's memory as it starts)
        at_once = [] if args.address else [r for g in batches[: args.jobs] for r in g]
        check_memory([variant.config(args.config, run_overrides(m, s, args.episodes)) for m, s in at_once])
        if batches:
            sweep.claim_folder(out)
        check_protocol(out, protocol)
    except ConfigError as exc:
        print(f"fig4: {exc}", file=sys.stderr)
        return 2
    rebalance = args.rebalance if args.backend == "local" else 0  # Ray places its own tasks
    tasks = [group_task(args.config, variant, g, args.episodes, str(out), rebalance) for g in batches]
    try:
        for line in sweep.run(tasks, args.backend, args.jobs, args.address):
            print(line, flush=True)
    except RuntimeError as exc:
        print(f"fig4: {exc}", file=sys.stderr)
        return 1
    by_method: dict = {}
    greedy: dict = {}
    for m, s in runs:
        path = out / f"{m}_s{s}" / "metrics.csv"
        if not path.exists():
            continue
        try:
            metrics = read_metrics(path)
        except ValueError:
            continue
        if len(metrics["episode"]) < args.episodes:  # still running or stopped: left out of the figure
            print(f"fig4: {path} has {len(metrics['episode'])} of {args.episodes} episodes; left out", file=sys.stderr)
            continue
        by_method.setdefault(m, []).append({k: v[: args.episodes] for k, v in metrics.items()})
        try:
            rounds = read_metrics(path.with_name("greedy.csv"))
        except (OSError, ValueError):
            continue  # no round yet (fewer episodes than run.greedy_every)
        kept = rounds["after_episode"] <= args.episodes
        greedy.setdefault(m, []).append({k: v[kept] for k, v in rounds.items()})
    if not by_method:
        print(f"fig4: no metrics under {out}", file=sys.stderr)
        return 2
    png = plot_fig4(by_method, out / "fig4.png", greedy={m: g for m, g in greedy.items() if g})
    table = markdown_table(summary_table(by_method))
    (out / "fig4_table.md").write_text(table + "\n")
    result = summary(variant, args.config, args.episodes, by_method, greedy)
    (out / "fig4_summary.json").write_text(json.dumps(result, indent=2) + "\n")
    print(png)
    print(out / "fig4_summary.json")
    print(table)
    return 0


if __name__ == "__main__":
    reexec_with_one_blas_thread("tb_bringup.fig4")
    sys.exit(main())
