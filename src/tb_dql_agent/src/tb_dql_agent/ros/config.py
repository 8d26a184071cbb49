"""The agent node's private parameters as one typed config: every default in one place, an unknown or mistyped
`~` parameter an error that names it. No ROS imports: the parameters arrive as a plain mapping."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tb_common import burger
from tb_common.config import ConfigError, constraint, from_dict, positive, read_yaml
from tb_dql_agent.config import TrainConfig, default_config_path, load_config

GOAL_SOURCES = ("world", "list", "map")
RESETS = ("service", "drive", "none")


def _one_of(choices: tuple[str, ...]) -> dict:
    return constraint(lambda s: s in choices, " or ".join(repr(c) for c in choices))


def _is_point(p: tuple) -> bool:
    return len(p) == 2 and all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in p)


@dataclass(frozen=True)
class AgentNodeConfig:
    # The training: one YAML file (empty: the shipped config/train.yaml) and one mapping merged over it, whose
    # sections are TrainConfig's (launch arguments such as seed:= and episodes:= fill it).
    config: str = ""
    overrides: dict = field(default_factory=dict)
    out: str = ""  # metrics.csv, checkpoint.pt (required)
    resume: bool = False  # continue from out/checkpoint.pt
    evaluate: str = ""  # a checkpoint: greedy evaluation instead of training
    init_from: str = ""  # a checkpoint whose networks training starts from (fresh counters)
    on_done: str = field(default="exit", metadata=_one_of(("exit", "wait")))  # wait: a respawned node must not exit

    goal_source: str = field(default="world", metadata=_one_of(GOAL_SOURCES))
    goals: tuple = ()  # goal_source list: [[x, y], ...] in goal_frame
    goal_map: str = "/map"  # goal_source map: goals on this map's known free space
    goal_clearance: float = field(default=0.3, metadata=constraint(lambda x: x >= 0, ">= 0 (m)"))
    robot_radius: float = field(default=burger.RADIUS, metadata=constraint(positive, "> 0 (m)"))
    map_timeout: float = field(default=60.0, metadata=constraint(positive, "> 0 (s)"))
    home: tuple = field(default=(0.0, 0.0), metadata=constraint(_is_point, "[x, y] (m)"))

    reset: str = field(default="service", metadata=_one_of(RESETS))
    reset_service: str = "/stage_sim/reset"  # empty: none (with reset drive, no fallback when driving home fails)
    drive_home_action: str = "drive_home"
    collision_topic: str = "/stage_sim/collision"  # empty: no contact sensor (the scan's test alone)
    set_goal_service: str = "/stage_sim/set_goal"  # empty: goals go out on /goal only
    arbiter_state_topic: str = ""  # the arbiter's decisions (/dwa/state) when it sits behind our cmd_vel

    pose_frame: str = ""  # empty: the pose from /odom; a frame (map): /odom corrected by tf pose_frame -> odom
    goal_frame: str = ""  # empty: pose_frame, or odom without one
    base_frame: str = "base_footprint"

    ready_timeout: float = field(default=60.0, metadata=constraint(positive, "> 0 (s)"))  # wall s for the sensors
    step_timeout: float = field(default=10.0, metadata=constraint(positive, "> 0 (s)"))  # wall s for a step's scan
    stop_timeout: float = field(default=30.0, metadata=constraint(positive, "> 0 (s)"))  # wall s the arbiter may hold
    # also ROBOTIS's topics for their result_graph / action_graph: /get_action [action, score, reward] per step and
    # /result [score, mean max-Q] per episode (std_msgs/Float32MultiArray)
    robotis_topics: bool = False
    # sensor_msgs/BatteryState from the robot (turtlebot3_core); empty: none. Below battery_low volts (a 2 s mean)
    # the episode in play is dropped, a checkpoint written and training paused until battery_resume volts.
    battery_topic: str = "battery_state"
    battery_low: float = field(default=11.2, metadata=constraint(positive, "> 0 (V)"))
    battery_resume: float = field(default=11.6, metadata=constraint(positive, "> 0 (V)"))

    @property
    def goals_frame(self) -> str:
        """The frame goals are published in."""
        return self.goal_frame or self.pose_frame or "odom"

    def train_config(self) -> TrainConfig:
        try:
            return load_config(self.config or default_config_path(), self.overrides)
        except ConfigError as exc:
            if not self.overrides:
                raise
            # the message names the file; the field may have come from the mapping
            raise ConfigError(f"{exc} (~overrides: {self.overrides})") from None


def node_config(params: dict[str, Any] | None, source: str = "~") -> AgentNodeConfig:
    """The config from the node's private parameters (rospy.get_param("~")); fields are named as `~name`."""
    config = from_dict(AgentNodeConfig, params or {}, source=source, prefix="~")
    if not config.battery_low < config.battery_resume:
        raise ConfigError(
            f"{source}: '~battery_low' ({config.battery_low} V) must be below '~battery_resume' "
            f"({config.battery_resume} V)"
        )
    if not config.out:
        raise ConfigError(f"{source}: field '~out' is not set: the directory for metrics.csv and checkpoint.pt")
    return config


def load_node_config(path: str | Path) -> AgentNodeConfig:
    """A YAML file of node parameters (config/robot.yaml) checked as the node checks them, without ~out."""
    data = read_yaml(path) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    return from_dict(AgentNodeConfig, data, source=str(path), prefix="~")
