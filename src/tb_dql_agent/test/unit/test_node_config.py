"""AgentNodeConfig: the node's private parameters, checked and defaulted in one place; and every YAML this package
ships loads through its config class."""

from pathlib import Path

import pytest

from tb_common.config import ConfigError
from tb_dql_agent.config import TrainConfig, load_config
from tb_dql_agent.ros.config import AgentNodeConfig, load_node_config, node_config

CONFIG = Path(__file__).resolve().parents[2] / "config"
# every shipped YAML and the class that reads it: a new file must be added here
SHIPPED = {"train.yaml": load_config, "robot.yaml": load_node_config}


def test_every_shipped_yaml_is_listed():
    assert sorted(p.name for p in CONFIG.glob("*.yaml")) == sorted(SHIPPED)


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_every_shipped_yaml_loads_through_its_config_class(name):
    config = SHIPPED[name](CONFIG / name)
    assert isinstance(config, TrainConfig | AgentNodeConfig)


def test_train_yaml_is_the_defaults():
    assert load_config(CONFIG / "train.yaml") == TrainConfig()


def test_robot_yaml_empties_the_simulator_interfaces():
    robot = load_node_config(CONFIG / "robot.yaml")
    assert (robot.reset_service, robot.collision_topic, robot.set_goal_service) == ("", "", "")
    assert robot.home == (0.0, 0.0) and len(robot.goals) == 5 and robot.goal_map == "/map"


def test_defaults_are_the_simulations():
    node = node_config({"out": "/tmp/run"})
    assert node == AgentNodeConfig(out="/tmp/run")
    assert (node.goal_source, node.reset, node.reset_service) == ("world", "service", "/stage_sim/reset")
    assert node.goals_frame == "odom"
    assert node.train_config() == TrainConfig()


def test_the_goal_frame_follows_the_pose_frame_unless_given():
    assert node_config({"out": "o", "pose_frame": "map"}).goals_frame == "map"
    assert node_config({"out": "o", "pose_frame": "map", "goal_frame": "world"}).goals_frame == "world"


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"seed": 3}, r"/dql_agent parameters: unknown field\(s\) \['~seed'\]"),
        ({"step_timeout": "ten"}, r"field '~step_timeout': expected a finite number, got 'ten'"),
        ({"resume": "yes"}, r"field '~resume': expected bool, got 'yes'"),
        ({"reset": "teleport"}, r"field '~reset': expected 'service' or 'drive' or 'none', got 'teleport'"),
        ({"goal_source": "maps"}, r"field '~goal_source': expected 'world' or 'list' or 'map'"),
        ({"home": [0.0]}, r"field '~home': expected \[x, y\] \(m\), got \[0.0\]"),
        ({"overrides": [1]}, r"field '~overrides': expected dict"),
        ({"out": ""}, r"field '~out' is not set"),
    ],
)
def test_a_bad_parameter_is_one_error_naming_it(params, message):
    with pytest.raises(ConfigError, match=message) as err:
        node_config({"out": "/tmp/run", **params}, "/dql_agent parameters")
    assert "\n" not in str(err.value)


def test_the_training_is_the_file_plus_the_overrides_mapping(tmp_path):
    path = tmp_path / "train.yaml"
    path.write_text("run: {episodes: 20, checkpoint_every: 5}\nlearner: {batch_size: 32, learning_starts: 32}\n")
    node = node_config(
        {"out": "o", "config": str(path), "overrides": {"run": {"seed": 4}, "exploration": {"method": "static"}}}
    )
    config = node.train_config()
    assert (config.run.episodes, config.run.checkpoint_every, config.run.seed) == (20, 5, 4)
    assert (config.learner.batch_size, config.exploration.method) == (32, "static")


def test_a_bad_override_names_its_field():
    node = node_config({"out": "o", "overrides": {"run": {"seeds": 4}}})
    with pytest.raises(
        ConfigError, match=r"unknown field\(s\) \['run.seeds'\].* \(~overrides: \{'run': \{'seeds': 4\}\}\)"
    ):
        node.train_config()
