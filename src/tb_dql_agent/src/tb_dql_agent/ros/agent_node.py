"""The DQL agent node: the shared training loop driving the robot (or simulator) through its topics. Its private
parameters are one AgentNodeConfig; a bad one ends the node with one line naming it (exit 2)."""

from __future__ import annotations

import json
import signal
import sys
import threading
import time
from dataclasses import asdict
from pathlib import Path

import rospy
from sensor_msgs.msg import BatteryState
from std_msgs.msg import Float32MultiArray

from tb_common.config import ConfigError
from tb_dql_agent.battery import BatteryGuard
from tb_dql_agent.checkpoint import CheckpointError, load_checkpoint
from tb_dql_agent.config import TrainConfig
from tb_dql_agent.goals import MapGoalSampler, PointGoalSampler, parse_points, world_goal_sampler
from tb_dql_agent.metrics import EpisodeMetrics, StepRecord, write_metrics_csv
from tb_dql_agent.ros.config import AgentNodeConfig, node_config
from tb_dql_agent.ros.env import RosEnv
from tb_dql_agent.ros.graph import connect_env, map_goals
from tb_dql_agent.ros.map_goals import MapGoals
from tb_dql_agent.task import GoalSampler
from tb_dql_agent.trainer import Trainer, train
from tb_msgs.msg import AgentStep
from tb_msgs.msg import EpisodeMetrics as EpisodeMetricsMsg


def goal_sampler(node: AgentNodeConfig, config: TrainConfig) -> GoalSampler:
    """~goal_source: world (the simulated world's free space), list (~goals) or map (free space of ~goal_map)."""
    task = config.task
    if node.goal_source == "world":
        # Simulation only: the simulator's world file. Imported here so that on a robot (list, map) the agent
        # runs without the simulator installed.
        from tb_stage_sim.world import load_world

        return world_goal_sampler(load_world(config.run.world), task)
    if task.goal_sampling != "ours":
        raise ValueError(
            f"task.goal_sampling {task.goal_sampling!r} needs ~goal_source 'world', got {node.goal_source!r}"
        )
    if node.goal_source == "list":
        if not node.goals:
            raise ValueError(f"~goal_source is 'list' but {rospy.resolve_name('~goals')} is not set")
        points = parse_points(node.goals, rospy.resolve_name("~goals"))
        return PointGoalSampler(points, task.goal_min_separation, task.goal_min_robot_distance)

    def make(grid, resolution, origin) -> MapGoalSampler:
        return MapGoalSampler(
            grid,
            resolution,
            origin,
            node.goal_clearance,
            node.robot_radius,
            node.home,
            task.goal_min_separation,
            task.goal_min_robot_distance,
        )

    return map_goals(node, make)


class StepPublisher:
    """Each step on /dql/step; with robotis_topics also as ROBOTIS's /get_action [action, score, reward]."""

    def __init__(self, robotis_topics: bool) -> None:
        self.pub = rospy.Publisher("/dql/step", AgentStep, queue_size=100)
        self.robotis = rospy.Publisher("/get_action", Float32MultiArray, queue_size=100) if robotis_topics else None

    def __call__(self, s: StepRecord) -> None:
        msg = AgentStep(**asdict(s))
        msg.header.stamp = rospy.Time.now()
        self.pub.publish(msg)
        if self.robotis is not None:
            self.robotis.publish(Float32MultiArray(data=[s.action, s.episode_return, s.reward]))


class MetricsPublisher:
    """Each episode's metrics on /dql/episode_metrics, and the status line a user watches a ROS run by; with
    robotis_topics also ROBOTIS's /result [score, max-Q] (theirs: the last step's max-Q; ours: the episode's mean over
    its greedy steps)."""

    def __init__(self, robotis_topics: bool = False) -> None:
        self.pub = rospy.Publisher("/dql/episode_metrics", EpisodeMetricsMsg, queue_size=100, latch=True)
        self.robotis = rospy.Publisher("/result", Float32MultiArray, queue_size=100) if robotis_topics else None
        self.wall = time.monotonic()
        self.steps: int | None = None  # env steps at the start of this process's first episode

    def __call__(self, m: EpisodeMetrics) -> None:
        msg = EpisodeMetricsMsg(**asdict(m))
        msg.header.stamp = rospy.Time.now()
        self.pub.publish(msg)
        if self.robotis is not None:
            self.robotis.publish(Float32MultiArray(data=[m.episode_return, m.mean_max_q]))
        if self.steps is None:  # a resumed run counts from where it resumed
            self.steps = m.env_steps - m.steps
        wall = time.monotonic() - self.wall
        rospy.loginfo(
            "episode %d: steps %d goals %d (total %d) violations %d eps %.3f goal rate %.3f takeovers %d "
            "(DWA steps %d, goals %d) steps/s %.0f",
            m.episode,
            m.steps,
            m.goals,
            m.total_goals,
            m.violations,
            m.epsilon,
            m.goal_rate,
            m.takeovers,
            m.assisted_steps,
            m.assisted_goals,
            (m.env_steps - self.steps) / wall if wall > 0 else 0.0,
        )


class Battery:
    """The robot's battery as the training loop needs it: a low one asks the trainer to pause (the episode in play
    is dropped, as on a stop), a charged one lets it go on. One line each way."""

    def __init__(self, node: AgentNodeConfig, trainer: Trainer) -> None:
        self.guard = BatteryGuard(node.battery_low, node.battery_resume)
        self.trainer, self.topic = trainer, rospy.resolve_name(node.battery_topic) if node.battery_topic else ""
        self.charged = threading.Event()
        self.charged.set()
        self.sub = rospy.Subscriber(node.battery_topic, BatteryState, self.on_battery) if node.battery_topic else None

    def on_battery(self, msg: BatteryState) -> None:
        try:
            change = self.guard.update(msg.voltage, time.monotonic())
        except ValueError as exc:
            rospy.logwarn_throttle(30.0, f"dql_agent: {self.topic}: {exc}; reading ignored")
            return
        if change == "pause":
            self.charged.clear()
            self.trainer.pause_requested = True
            rospy.logwarn(
                f"dql_agent: battery {self.guard.voltage:.2f} V < {self.guard.low} V ({self.topic}): dropping the "
                f"episode in play, checkpointing and pausing until {self.guard.resume} V (charge or swap it)"
            )
        elif change == "resume":
            rospy.loginfo(f"dql_agent: battery {self.guard.voltage:.2f} V: training resumes")
            self.charged.set()

    def wait_if_paused(self, env: RosEnv) -> bool:
        """After a pause: stop the robot and wait for a charged battery. False: nothing was paused, or a stop
        or shutdown came first."""
        if not self.trainer.pause_requested or self.trainer.stop_requested:
            return False
        env.publish_cmd(0.0, 0.0)
        while not self.charged.wait(0.2):
            if self.trainer.stop_requested or rospy.is_shutdown():
                return False
        self.trainer.pause_requested = False
        return True


def run(node: AgentNodeConfig, config: TrainConfig, trainer: Trainer, out: Path, battery: Battery, env: RosEnv) -> None:
    publish = MetricsPublisher(node.robotis_topics)
    trainer.on_step = StepPublisher(node.robotis_topics)
    if node.evaluate:
        trainer.load_state_dict(load_checkpoint(node.evaluate), node.evaluate, resume=False)
        out.mkdir(parents=True, exist_ok=True)
        while trainer.episode < config.run.episodes and not trainer.stop_requested:
            m = trainer.run_episode(epsilon=0.0)
            if m is None and not battery.wait_if_paused(env):
                break
            if m is not None:
                publish(m)
        write_metrics_csv(trainer.metrics, out / "eval.csv")
    else:
        init = Path(node.init_from) if node.init_from else None
        resume = node.resume
        while True:
            train(trainer, out, resume=resume, on_episode=publish, init_from=init)
            if not battery.wait_if_paused(env):
                break
            resume, init = False, None  # the trainer holds the run as it was: go on from there


def record_resets(env: RosEnv, out: Path) -> None:
    """How the episodes were reset, for the experiment's record."""
    report = env.resetter.report()
    if report is None:
        return
    try:
        (out / "resets.json").write_text(json.dumps(report) + "\n")
    except OSError as exc:
        rospy.logerr(f"dql_agent: {out / 'resets.json'}: could not write: {exc.strerror or exc}")
    rospy.loginfo(f"dql_agent: {report['failed']} of {report['drive_home']} drives home failed")


def main() -> int:
    rospy.init_node("dql_agent", disable_signals=True)
    try:
        node = node_config(rospy.get_param("~", {}), f"{rospy.get_name()} parameters")
        config = node.train_config()
        if config.run.greedy_every:  # its rounds need an environment of their own, which the graph has not
            raise ConfigError(
                f"run.greedy_every: greedy evaluation runs in-process only, expected 0, got "
                f"{config.run.greedy_every}"
            )
        env = connect_env(node, config.task.beams)
        sampler = goal_sampler(node, config)
        trainer = Trainer(config, env, sampler, learn=not node.evaluate)
        trainer.on_interrupt = rospy.logwarn
        battery = Battery(node, trainer)
        out = Path(node.out)
        env.wait_ready(node.ready_timeout)
        if isinstance(sampler, MapGoals):
            sampler.wait_ready(node.map_timeout)
    except (ConfigError, CheckpointError, ValueError, RuntimeError, KeyError) as exc:
        rospy.logfatal(f"dql_agent: {exc}")
        print(f"dql_agent: {exc}", file=sys.stderr)
        return 2

    def request_stop(signum, _frame) -> None:
        trainer.stop_requested = True

    signal.signal(signal.SIGINT, request_stop)
    signal.signal(signal.SIGTERM, request_stop)
    try:
        run(node, config, trainer, out, battery, env)
    except (CheckpointError, RuntimeError, OSError) as exc:
        rospy.logfatal(f"dql_agent: {exc}")
        return 2
    env.publish_cmd(0.0, 0.0)
    record_resets(env, out)
    steps, wall = trainer.env_steps, getattr(trainer, "wall_time", float("nan"))
    rospy.loginfo(
        f"dql_agent: done, {trainer.episode} episodes, {steps} steps in {wall:.1f} s "
        f"({steps / wall:.0f} steps/s) -> {out}"
    )
    if node.on_done == "wait":
        rospy.loginfo("dql_agent: run complete; idle until the launch is shut down")
        while not rospy.is_shutdown() and not trainer.stop_requested:
            threading.Event().wait(0.2)
    rospy.signal_shutdown("done")
    return 0
