"""In-process training and evaluation CLI: steps the tb_stage_sim core directly, with a progress bar."""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from tqdm import tqdm

from tb_bringup.sim_env import SimEnv
from tb_common.config import ConfigError
from tb_dql_agent.checkpoint import CheckpointError, load_checkpoint
from tb_dql_agent.config import METHODS, TrainConfig, default_config_path, load_config
from tb_dql_agent.evaluation import GreedyEvaluation
from tb_dql_agent.goals import world_goal_sampler
from tb_dql_agent.metrics import write_metrics_csv
from tb_dql_agent.task import GoalSampler
from tb_dql_agent.trainer import Trainer, train
from tb_stage_sim.config import SimConfig, default_sim_config_path, load_sim_config
from tb_stage_sim.errors import WorldError
from tb_stage_sim.world import World, load_world


def goal_sampler(config: TrainConfig, world: World) -> GoalSampler:
    return world_goal_sampler(world, config.task)


def build(config: TrainConfig, sim_config: SimConfig, learn: bool = True) -> Trainer:
    world = load_world(config.run.world, sim_config.robot_radius)
    env = SimEnv(world, sim_config, seed=config.run.seed)
    return Trainer(config, env, goal_sampler(config, world), learn=learn)


def greedy_evaluation(config: TrainConfig, sim_config: SimConfig) -> GreedyEvaluation | None:
    """run.greedy_every's rounds on a simulator of their own (None when it is 0)."""
    if not config.run.greedy_every:
        return None
    world = load_world(config.run.world, sim_config.robot_radius)

    def make_env(seed: int) -> tuple[SimEnv, GoalSampler]:
        return SimEnv(world, sim_config, seed=seed), goal_sampler(config, world)

    return GreedyEvaluation(config, make_env)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description="Train (or evaluate) the DQL agent in-process on the 2D simulator.")
    p.add_argument("--config", default=None, help="training config YAML (default: tb_dql_agent's config/train.yaml)")
    p.add_argument("--sim-config", default=None, help="simulator config YAML (default: tb_stage_sim's config/sim.yaml)")
    p.add_argument("--method", choices=METHODS, help="exploration method (overrides the config)")
    p.add_argument("--seed", type=int)
    p.add_argument("--episodes", type=int)
    p.add_argument("--world")
    p.add_argument("--out", required=True, help="run directory: metrics.csv, checkpoint.pt")
    p.add_argument("--resume", action="store_true", help="continue from OUT/checkpoint.pt")
    p.add_argument("--evaluate", metavar="CHECKPOINT", help="greedy policy from a checkpoint, no learning")
    p.add_argument("--init-from", metavar="CHECKPOINT", help="train on from another run's networks (fresh counters)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--bag", metavar="PATH", help="also write the episodes as tb_msgs/EpisodeMetrics into a ROS bag")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    run = {k: v for k, v in (("seed", args.seed), ("episodes", args.episodes), ("world", args.world)) if v is not None}
    overrides = {"run": run, **({"exploration": {"method": args.method}} if args.method else {})}
    try:
        config = load_config(args.config or default_config_path(), overrides)
        sim_config = load_sim_config(args.sim_config or default_sim_config_path())
        trainer = build(config, sim_config, learn=args.evaluate is None)
        out = Path(args.out)
        bar = tqdm(total=config.run.episodes, disable=args.quiet, unit="ep", dynamic_ncols=True)

        def progress(m) -> None:
            bar.update(1)
            bar.set_postfix(goals=m.total_goals, eps=f"{m.epsilon:.3f}", viol=m.violations, rate=f"{m.goal_rate:.2f}")

        if args.evaluate:
            trainer.load_state_dict(load_checkpoint(args.evaluate), args.evaluate, resume=False)
            out.mkdir(parents=True, exist_ok=True)
            for _ in range(config.run.episodes):
                progress(trainer.run_episode(epsilon=0.0))
            write_metrics_csv(trainer.metrics, out / "eval.csv")
        else:

            def request_stop(signum, _frame) -> None:
                trainer.stop_requested = True

            signal.signal(signal.SIGINT, request_stop)
            signal.signal(signal.SIGTERM, request_stop)
            if args.resume and (out / "checkpoint.pt").exists():
                bar.update(len(load_checkpoint(out / "checkpoint.pt")["metrics"]))
            init = Path(args.init_from) if args.init_from else None
            greedy = greedy_evaluation(config, sim_config)
            train(trainer, out, resume=args.resume, on_episode=progress, init_from=init, greedy=greedy)
        bar.close()
        if args.bag:
            from dataclasses import asdict

            from tb_bringup.bags import write_episodes

            print(f"train: wrote {write_episodes(args.bag, [asdict(x) for x in trainer.metrics])}")
    except (ConfigError, WorldError, CheckpointError, OSError, ValueError) as exc:
        print(f"train: {exc}", file=sys.stderr)
        return 2
    m = trainer.metrics
    steps = sum(x.steps for x in m)
    print(
        f"episodes={len(m)} total_goals={m[-1].total_goals if m else 0} env_steps={steps} "
        f"mean_violations={sum(x.violations for x in m) / max(len(m), 1):.2f} "
        f"goal_rate={m[-1].goal_rate if m else 0:.3f} epsilon={trainer.exploration.epsilon:.4f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
