"""All hyper-parameters in one typed config; defaults are the paper's Table 1 and ROBOTIS's stage-1 task."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from tb_common.config import ConfigError, constraint, from_dict, load, merge, non_negative, positive, unit_interval
from tb_common.paths import share

METHODS = ("static", "scenario", "dynamic")
ASSISTED_REPLAY = ("executed", "skip", "dqn")
BLOCKED_ACTIONS = ("none", "proposed", "all")
GOAL_RATES = ("cumulative", "episode", "window")
EPSILON_STEPS = ("multiplicative", "subtractive")
VIOLATION_COUNTS = ("step", "streak")
GOAL_SAMPLING = ("ours", "robotis")
PRODUCTS = ("openblas-haswell", "openblas-skylakex", "numpy", "torch")


@dataclass(frozen=True)
class TaskConfig:
    collision_distance: float = field(default=0.13, metadata=constraint(positive, "> 0 (m)"))
    goal_tolerance: float = field(default=0.2, metadata=constraint(positive, "> 0 (m)"))
    max_steps: int = field(default=500, metadata=constraint(positive, "a positive integer"))
    reward_goal: float = 200.0
    reward_collision: float = -200.0
    goal_min_separation: float = field(default=1.0, metadata=constraint(lambda x: x >= 0, ">= 0 (m)"))
    goal_min_robot_distance: float = field(default=0.5, metadata=constraint(lambda x: x >= 0, ">= 0 (m)"))
    beams: int = field(default=360, metadata=constraint(positive, "a positive integer"))
    range_max: float = field(default=3.5, metadata=constraint(positive, "> 0 (m)"))
    # ours: uniform in the world's goal region; robotis: turtlebot3_dqn's stage-1 grid (goals.RobotisGoalGrid)
    goal_sampling: str = field(
        default="ours", metadata=constraint(lambda s: s in GOAL_SAMPLING, f"one of {GOAL_SAMPLING}")
    )


@dataclass(frozen=True)
class LearnerConfig:
    replay_capacity: int = field(default=1_000_000, metadata=constraint(lambda x: x >= 2, ">= 2"))
    replay_dtype: str = field(
        default="float32", metadata=constraint(lambda s: s in ("float32", "float16"), "'float32' or 'float16'")
    )
    target_update: int = field(default=2000, metadata=constraint(positive, "a positive integer (optimizer steps)"))
    gamma: float = field(default=0.99, metadata=constraint(unit_interval, "in [0, 1]"))
    learning_rate: float = field(default=2.525e-4, metadata=constraint(positive, "> 0"))
    batch_size: int = field(default=64, metadata=constraint(positive, "a positive integer"))
    learning_starts: int = field(default=64, metadata=constraint(lambda x: x >= 1, ">= 1 (transitions)"))
    optimizer: str = field(
        default="rmsprop", metadata=constraint(lambda s: s in ("rmsprop", "adam"), "'rmsprop' or 'adam'")
    )
    loss: str = field(default="mse", metadata=constraint(lambda s: s in ("mse", "huber"), "'mse' or 'huber'"))
    # A step the DWA drove: credit the action its command matches (none: not stored), no action, or the DQN's own.
    assisted_replay: str = field(
        default="executed", metadata=constraint(lambda s: s in ASSISTED_REPLAY, "executed, skip or dqn")
    )
    # `executed`: how far the DWA's (v, w) may be from an action's (0.15 m/s, ANGULAR[k]) to be credited to it
    assisted_tolerance_v: float = field(default=0.05, metadata=constraint(non_negative, ">= 0 (m/s)"))
    assisted_tolerance_w: float = field(default=0.25, metadata=constraint(non_negative, ">= 0 (rad/s)"))
    # Taken off the reward of the DQN's step after which the DWA took over (0: the paper, no cost)
    takeover_penalty: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))
    # The DQN's step after which the DWA took over is stored as a collision (task.reward_collision, terminal) while
    # the episode goes on under the DWA: the takeover as a termination with a cost (SAILR; docs/method.md)
    takeover_terminal: bool = False
    # On a step the DWA drove: which of the DQN's actions a one-step look at the scan shows would have collided are
    # stored as collisions (none: the paper; proposed: the DQN's own proposal; all: every such action; shield.py)
    blocked_actions: str = field(
        default="none", metadata=constraint(lambda s: s in BLOCKED_ACTIONS, f"one of {BLOCKED_ACTIONS}")
    )
    # And on a step the DQN drove (with blocked_actions): the actions whose one-step arc brings the LiDAR within
    # this distance, the arbiter's takeover distance, are stored as collisions too (0: none)
    blocked_distance: float = field(default=0.0, metadata=constraint(non_negative, ">= 0 (m)"))
    double_dqn: bool = False
    dueling: bool = False
    fused: bool = True  # hand-written update where it applies (agent.py, fused.py); false: always autograd
    # Whose BLAS runs the fused update's matrix products (openblas.py, docs/benchmarks.md): OpenBLAS's AVX2 kernels, on
    # any x86-64 CPU (the numbers of the runs in docs/results.md); its AVX-512 kernels, about twice as fast where the
    # CPU has them, rounding otherwise; numpy's own BLAS, whichever kernels it picks for the machine; or torch's (MKL)
    products: str = field(
        default="openblas-haswell", metadata=constraint(lambda s: s in PRODUCTS, f"one of {PRODUCTS}")
    )
    hidden: int = field(default=64, metadata=constraint(positive, "a positive integer"))
    dropout: float = field(default=0.2, metadata=constraint(lambda x: 0 <= x < 1, "in [0, 1)"))
    # Every departure from turtlebot3_dqn's learner at once (docs/method.md): raw inputs, timeouts terminal, target
    # synced at each episode end (online-net bootstrap for the first target_update steps), lecun_uniform
    # initialisation, the loss on all five outputs.
    robotis: bool = False


@dataclass(frozen=True)
class ExplorationConfig:
    method: str = field(default="dynamic", metadata=constraint(lambda s: s in METHODS, f"one of {METHODS}"))
    epsilon_start: float = field(default=1.0, metadata=constraint(unit_interval, "in [0, 1]"))
    epsilon_min: float = field(default=0.05, metadata=constraint(unit_interval, "in [0, 1]"))
    decay: float = field(default=0.99, metadata=constraint(lambda x: 0 < x <= 1, "in (0, 1]"))
    violation_window: int = field(default=7, metadata=constraint(positive, "a positive integer"))
    scenario_penalty: float = 4.5
    scenario_alpha: float = field(default=1.0, metadata=constraint(lambda x: -1 <= x <= 1, "in [-1, 1]"))
    dynamic_goal_rate: float = field(default=0.5, metadata=constraint(unit_interval, "in [0, 1]"))
    dynamic_max_violations: int = field(default=10, metadata=constraint(lambda x: x >= 0, ">= 0"))
    dynamic_rate: float = field(default=0.01, metadata=constraint(lambda x: 0 < x < 1, "in (0, 1)"))
    # The readings of §3.3 the paper leaves open (docs/method.md)
    goal_rate: str = field(default="cumulative", metadata=constraint(lambda s: s in GOAL_RATES, f"one of {GOAL_RATES}"))
    goal_rate_window: int = field(default=50, metadata=constraint(positive, "a positive integer (episodes)"))
    epsilon_step: str = field(
        default="multiplicative", metadata=constraint(lambda s: s in EPSILON_STEPS, f"one of {EPSILON_STEPS}")
    )
    violation_count: str = field(
        default="step", metadata=constraint(lambda s: s in VIOLATION_COUNTS, f"one of {VIOLATION_COUNTS}")
    )


@dataclass(frozen=True)
class RunConfig:
    episodes: int = field(default=818, metadata=constraint(positive, "a positive integer"))
    seed: int = 0
    world: str = "arena_4x4"
    checkpoint_every: int = field(default=50, metadata=constraint(lambda x: x >= 0, ">= 0 (0: only at the end)"))
    save_replay: bool = False
    torch_threads: int = field(default=1, metadata=constraint(positive, "a positive integer"))
    # episodes in a row the ROS graph may interrupt (a node restarting) before training gives up
    max_interruptions: int = field(default=20, metadata=constraint(lambda x: x >= 0, ">= 0"))
    # Greedy evaluation: every greedy_every training episodes (0: never) the current network plays greedy_episodes
    # episodes with ε = 0 in an environment of its own, without learning (greedy.csv; not in the training metrics)
    greedy_every: int = field(default=0, metadata=constraint(lambda x: x >= 0, ">= 0 (episodes; 0: never)"))
    greedy_episodes: int = field(default=20, metadata=constraint(positive, "a positive integer"))
    tensorboard: bool = True  # TensorBoard scalars per episode beside metrics.csv
    # Training also ends at the episode end where the agent's steps reach this many (0: episodes alone decide): a
    # control arm given another arm's experience (fig6's step-matched DQL alone)
    step_budget: int = field(default=0, metadata=constraint(lambda x: x >= 0, ">= 0 (steps; 0: none)"))


@dataclass(frozen=True)
class TrainConfig:
    task: TaskConfig = field(default_factory=TaskConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    exploration: ExplorationConfig = field(default_factory=ExplorationConfig)
    run: RunConfig = field(default_factory=RunConfig)

    def __post_init__(self) -> None:
        if self.learner.batch_size > self.learner.replay_capacity:
            raise ConfigError(
                f"learner.batch_size ({self.learner.batch_size}) exceeds learner.replay_capacity "
                f"({self.learner.replay_capacity})"
            )
        if self.learner.learning_starts < self.learner.batch_size:
            raise ConfigError(
                f"learner.learning_starts ({self.learner.learning_starts}) must be >= learner.batch_size "
                f"({self.learner.batch_size})"
            )
        if self.exploration.epsilon_min > self.exploration.epsilon_start:
            raise ConfigError(
                f"exploration.epsilon_min ({self.exploration.epsilon_min}) exceeds exploration.epsilon_start "
                f"({self.exploration.epsilon_start})"
            )


def default_config_path() -> Path:
    """The training config this package ships (config/train.yaml)."""
    return share("tb_dql_agent", "config", "train.yaml")


def load_config(path: str | Path | None = None, overrides: dict | None = None) -> TrainConfig:
    """The YAML file (if any), then `overrides` ({"run": {"seed": 3}}), over the defaults."""
    if path is None:
        return from_dict(TrainConfig, merge({}, overrides), source="defaults")
    return load(TrainConfig, path, overrides)
