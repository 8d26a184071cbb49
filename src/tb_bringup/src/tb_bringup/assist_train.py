"""One Fig. 6 run in-process: training behind the DWA arbiter (AssistEnv) with drive-home resets, then a greedy
evaluation of the final checkpoint with the arbiter off; everything a run directory of the graph holds, plus the
per-episode arbiter and reset counts (assist.csv) and every failed drive home (drive_home_failures.json)."""

from __future__ import annotations

import csv
import json
from dataclasses import asdict, dataclass
from pathlib import Path

from tb_bringup.assist_env import (
    AssistEnv,
    DriveHome,
    GroundTruthPose,
    LocalizedPose,
    PoseSource,
    TruePose,
    arbiter_params,
)
from tb_common.config import read_yaml
from tb_common.paths import share
from tb_dql_agent.checkpoint import load_checkpoint
from tb_dql_agent.config import TrainConfig, default_config_path, load_config
from tb_dql_agent.goals import WorldGoalSampler
from tb_dql_agent.metrics import write_metrics_csv
from tb_dql_agent.trainer import RunFiles, Trainer
from tb_slam.config import SlamConfig, slam_config
from tb_slam.mapio import load_map
from tb_stage_sim.config import SimConfig, noise_profile
from tb_stage_sim.world import World, load_world

LOCALIZATION = ("ground_truth", "saved_map", "perfect")
RECORD_FIELDS = [
    "episode",
    "contacts",
    "drive_home_contacts",
    "drive_home_attempts",
    "drive_home_failures",
    "drive_home_steps",
    "teleports",
]


@dataclass(frozen=True)
class AssistRun:
    """One arm and seed of the experiment."""

    seed: int
    episodes: int = 77
    takeover_distance: float = 0.17  # 0: the DQL-alone arm (same drive home)
    noise: str = "gazebo"
    world: str = "maze_physical"
    method: str = "dynamic"
    localization: str = "ground_truth"  # or saved_map (needs map_yaml), or perfect (the true pose; in-process only)
    map_yaml: str = ""
    eval_episodes: int = 20
    overrides: dict | None = None  # merged over the training config (the graph's overrides:=)
    dwa_overrides: dict | None = None  # merged over config/dwa.yaml (a variant of the arbiter)
    evaluations: tuple[str, ...] = ("alone", "assisted")  # the greedy evaluations to play (EVALUATIONS)
    home: tuple[float, float] | None = None  # where drive home goes, map frame (None: the world's spawn)
    step_budget: int = 0  # training also ends once the agent's steps reach this (the step-matched control arm)


def train_config(run: AssistRun, episodes: int | None = None) -> TrainConfig:
    """tb_dql_agent's train.yaml with what agent.launch sets from assist.launch's arguments."""
    over: dict = {k: dict(v) for k, v in (run.overrides or {}).items()}
    over.setdefault("run", {}).update({"seed": run.seed, "episodes": episodes or run.episodes, "world": run.world})
    # a run killed midway continues from its checkpoint exactly only with the replay in it (57 MB at 77 episodes)
    over["run"].setdefault("save_replay", True)
    if run.step_budget:
        over["run"]["step_budget"] = run.step_budget
    over.setdefault("exploration", {})["method"] = run.method
    return load_config(default_config_path(), over)


def slam_localization_config() -> SlamConfig:
    """tb_slam's config/slam.yaml, as localization.launch loads it."""
    path = share("tb_slam", "config", "slam.yaml")
    return slam_config(read_yaml(path), str(path))


def make_env(run: AssistRun, world: World, sim_config: SimConfig, takeover_distance: float) -> AssistEnv:
    if run.localization not in LOCALIZATION:
        raise ValueError(f"localization: expected one of {LOCALIZATION}, got {run.localization!r}")
    params = arbiter_params(takeover_distance, run.dwa_overrides)
    poses: PoseSource
    map_grid = None
    if run.localization == "saved_map":
        if not run.map_yaml:
            raise ValueError("localization 'saved_map': map_yaml is empty (expected a map YAML from map_saver)")
        saved = load_map(run.map_yaml)
        spec = saved.spec
        spawn = (world.spawn[0], world.spawn[1], world.spawn[2])
        poses = LocalizedPose(saved, slam_localization_config(), sim_config, spawn, seed=run.seed)
        map_grid = (saved.grid, spec.resolution, (spec.origin_x, spec.origin_y))
    elif run.localization == "perfect":
        poses = TruePose(world)
    else:
        poses = GroundTruthPose(world)
    return AssistEnv(world, sim_config, params, poses, map_grid, seed=run.seed, home=DriveHome(home_of(run, world)))


def home_of(run: AssistRun, world: World) -> tuple[float, float]:
    """Where the run's drive home goes: run.home, or the world's spawn (the map frame is the world's: the static
    map -> odom and the localization both start at the spawn)."""
    return run.home if run.home is not None else (float(world.spawn[0]), float(world.spawn[1]))


def build(run: AssistRun, episodes: int | None = None, learn: bool = True, takeover: float | None = None) -> Trainer:
    """The run's trainer on an AssistEnv; `takeover` replaces the run's takeover distance (0: arbiter off)."""
    return trainer_for(train_config(run, episodes), run, learn, takeover)


def trainer_for(config: TrainConfig, run: AssistRun, learn: bool = True, takeover: float | None = None) -> Trainer:
    """A trainer with this training config (e.g. the one a graph's agent ran with) on the run's AssistEnv."""
    sim_config = noise_profile(run.noise)
    world = load_world(config.run.world, sim_config.robot_radius)
    env = make_env(run, world, sim_config, run.takeover_distance if takeover is None else takeover)
    task = config.task
    sampler = WorldGoalSampler(world, task.goal_min_separation, task.goal_min_robot_distance)
    return Trainer(config, env, sampler, learn=learn)


def write_records(env: AssistEnv, out: Path) -> None:
    with open(out / "assist.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=RECORD_FIELDS)
        writer.writeheader()
        for i, r in enumerate(env.records, start=1):
            writer.writerow({"episode": i, **{k: getattr(r, k) for k in RECORD_FIELDS[1:]}})
    failures = [{"episode": i, **f} for i, r in enumerate(env.records, start=1) for f in r.failures]
    (out / "drive_home_failures.json").write_text(json.dumps(failures, indent=1) + "\n")
    attempts = sum(r.drive_home_attempts for r in env.records)
    failed = sum(r.drive_home_failures for r in env.records)
    # the agent node's record of the same (resets.json), so both backends' runs read alike
    report = {"drive_home": attempts, "failed": failed, "fallback": env.home.teleport_fallback}
    (out / "resets.json").write_text(json.dumps(report) + "\n")


# file -> the arbiter's takeover distance while the final checkpoint plays greedily: 0, off (driving home only);
# None, dwa.yaml's (the paper's 0.17 m), for either arm's checkpoint
# name → (file, takeover distance): alone with the arbiter off (the DQN's own skill), assisted behind the arm's own
# arbiter (None: its takeover distance; the DQL-alone arm's is 0, dwa.yaml's)
EVALUATIONS: dict[str, tuple[str, float | None]] = {
    "alone": ("eval.csv", 0.0),
    "assisted": ("eval_assisted.csv", None),
}


def evaluate(run: AssistRun, out: Path) -> tuple[int, float]:
    """run.eval_episodes greedy (epsilon 0) episodes of out/checkpoint.pt per EVALUATIONS entry not yet written:
    once on its own and once behind the arbiter, so a better DQN and a better driver can be told apart. Returns
    simulator steps and wall seconds."""
    import time

    steps, started = 0, time.monotonic()
    if run.eval_episodes <= 0:
        return steps, 0.0
    for name, takeover in (EVALUATIONS[e] for e in run.evaluations):
        if (out / name).exists():
            continue
        if takeover is None:  # the assisted arm's own distance; the DQL-alone arm's is 0: dwa.yaml's
            takeover = run.takeover_distance or arbiter_params(None, run.dwa_overrides).takeover_distance
        greedy = build(run, episodes=run.eval_episodes, learn=False, takeover=takeover)
        greedy.load_state_dict(load_checkpoint(out / "checkpoint.pt"), str(out / "checkpoint.pt"), resume=False)
        for _ in range(run.eval_episodes):
            greedy.run_episode(epsilon=0.0)
        write_metrics_csv(greedy.metrics, out / name)
        assert isinstance(greedy.env, AssistEnv)
        steps += greedy.env.sim_steps
    return steps, time.monotonic() - started


def run_group(runs: list[tuple[AssistRun, Path]]) -> list[dict]:
    """Train these runs as one population (tb_dql_agent.population: each run's own simulator, arbiter and replay,
    the learners' updates batched; every member's numbers are the ones it gives alone), then evaluate each greedily.
    A run with a checkpoint continues from it (a sweep killed midway), as it would have gone on uninterrupted.
    Returns each run's wall times and step counts; the training wall is the population's."""
    import time

    import numba

    from tb_dql_agent.population import train_population

    # One population is one process on one core: `--jobs` of them side by side would otherwise oversubscribe the
    # cores with the filter's parallel kernels (10x slower updates on 2 cores).
    numba.set_num_threads(1)
    files = []
    for run, out in runs:
        out.mkdir(parents=True, exist_ok=True)
        files.append(RunFiles(build(run), out, resume=True))
    started = time.monotonic()
    train_population(files)
    train_wall = time.monotonic() - started
    infos = []
    for (run, out), f in zip(runs, files, strict=True):
        env = f.trainer.env
        assert isinstance(env, AssistEnv)
        write_records(env, out)
        evaluated, eval_wall = evaluate(run, out)
        info = {
            "train_wall": train_wall,
            "population": len(runs),
            "eval_wall": eval_wall,
            "train_steps": sum(m.steps for m in f.trainer.metrics),
            "sim_steps": env.sim_steps,
            "eval_sim_steps": evaluated,
        }
        (out / "run.json").write_text(json.dumps({"run": asdict(run), **info}, indent=1) + "\n")
        infos.append(info)
    return infos


def run_one(run: AssistRun, out: Path) -> dict:
    """Train, then evaluate greedily (a population of one); returns the run's wall times and step counts."""
    return run_group([(run, out)])[0]
