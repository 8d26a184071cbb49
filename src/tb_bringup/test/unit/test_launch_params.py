"""The agent node's parameters as the launch files and rostests set them (loaded by roslaunch, no master): every
one is an AgentNodeConfig field, and the launch arguments land in the one overrides mapping of the training."""

import contextlib
import io
import re
import shlex
from pathlib import Path

import roslaunch.config

from tb_dql_agent.ros.config import AgentNodeConfig, node_config

BRINGUP = Path(__file__).resolve().parents[2]
AGENT = "/dql_agent/"


def agent_params(launch: Path, *args: str) -> dict | None:
    """The /dql_agent/ parameters `roslaunch launch args` would set, nested as rospy.get_param("~") returns them;
    None if the launch starts no agent."""
    with contextlib.redirect_stdout(io.StringIO()):
        config = roslaunch.config.load_config_default([(str(launch), list(args))], None, verbose=False)
    if not any(n.package == "tb_dql_agent" for n in config.nodes):
        return None
    assert AGENT in config.clear_params, "a namespace left from an earlier launch would reach the node"
    nested: dict = {}
    for key, param in config.params.items():
        if key.startswith(AGENT):
            *parents, name = key[len(AGENT) :].split("/")
            d = nested
            for p in parents:
                d = d.setdefault(p, {})
            d[name] = param.value
    return nested


def agent_config(launch: str, *args: str) -> AgentNodeConfig:
    return node_config(agent_params(BRINGUP / "launch" / launch, *args), launch)


def test_train_launch_arguments_fill_the_overrides():
    node = agent_config(
        "train.launch", "seed:=7", "episodes:=5", "method:=static", "overrides:={run: {checkpoint_every: 1}}"
    )
    config = node.train_config()
    assert (config.run.seed, config.run.episodes, config.run.world) == (7, 5, "arena_4x4")
    assert config.run.checkpoint_every == 1  # the mapping's other keys stay
    assert config.exploration.method == "static"
    assert (node.reset, node.goal_source, node.arbiter_state_topic) == ("service", "world", "")
    assert node.goals_frame == "odom"


def test_train_launch_behind_an_arbiter_reads_its_decisions():
    node = agent_config("train.launch", "cmd_vel_topic:=/dql/cmd_vel", "pose_frame:=odom")
    assert node.arbiter_state_topic == "/dwa/state" and node.goals_frame == "odom"


def test_robot_launch_is_robot_yaml_plus_the_drive_home_reset():
    node = agent_config("robot.launch", "goal_source:=list", "overrides:={task: {max_steps: 120}}")
    assert (node.reset, node.reset_service, node.collision_topic, node.set_goal_service) == ("drive", "", "", "")
    assert (node.pose_frame, node.goals_frame, node.arbiter_state_topic) == ("map", "map", "/dwa/state")
    assert node.goal_source == "list" and len(node.goals) == 5
    config = node.train_config()
    assert (config.run.episodes, config.task.max_steps) == (77, 120)


def test_assist_launch():
    node = agent_config("assist.launch", "respawn:=true", "assisted_replay:=skip")
    assert (node.reset, node.arbiter_state_topic, node.resume, node.on_done) == ("drive", "/dwa/state", True, "wait")
    config = node.train_config()
    assert (config.run.world, config.run.episodes, config.learner.assisted_replay) == ("maze_physical", 77, "skip")


def test_every_rostest_gives_the_agent_parameters_it_accepts():
    checked = []
    for test in sorted((BRINGUP / "test").glob("*.test")):
        params = agent_params(test)
        if params is not None:
            node_config(params, test.name).train_config()
            checked.append(test.name)
    assert len(checked) >= 7, checked


def documented_commands() -> list[tuple[str, list[str]]]:
    """`roslaunch tb_bringup <train|robot|assist>.launch arg:=value ...` as README.md and docs/*.md show them."""
    root = BRINGUP.parents[1]
    found = []
    for doc in [root / "README.md", *sorted((root / "docs").glob("*.md"))]:
        text = doc.read_text().replace("\\\n", " ")
        for launch, rest in re.findall(r"roslaunch tb_bringup (train|robot|assist)\.launch([^`|#\n]*)", text):
            args = [a.replace("$HOME", "/home/user").replace("$PWD", "/work") for a in shlex.split(rest)]
            if not any("…" in a for a in args):
                found.append((f"{launch}.launch", args))
    return found


def test_the_documented_launch_commands_give_the_agent_a_valid_config():
    commands = documented_commands()
    assert len(commands) >= 8, commands
    for launch, args in commands:
        node_config(agent_params(BRINGUP / "launch" / launch, *args), f"{launch} {' '.join(args)}").train_config()
