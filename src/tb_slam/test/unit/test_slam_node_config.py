"""slam_node's parameters: every shipped YAML loads through the node's config, the launch file sets only known
parameters, and a wrong parameter is one error naming it."""

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

from tb_common.config import ConfigError, read_yaml
from tb_slam.config import SlamConfig, SlamNodeConfig, slam_node_config

PKG = Path(__file__).resolve().parents[2]
# Where slam.launch loads each shipped YAML in the node's private namespace ("": at its top).
NAMESPACE = {"ros.yaml": "", "slam.yaml": "slam"}


def as_params(path: Path) -> dict:
    data = read_yaml(path) or {}
    ns = NAMESPACE[path.name]
    return {ns: data} if ns else data


def test_every_shipped_yaml_has_a_namespace():
    assert sorted(p.name for p in (PKG / "config").glob("*.yaml")) == sorted(NAMESPACE)


@pytest.mark.parametrize("name", sorted(NAMESPACE))
def test_shipped_yaml_loads_through_the_node_config(name):
    slam_node_config(as_params(PKG / "config" / name), source=name, prefix="~")


def test_shipped_yamls_restate_the_defaults():
    """The dataclasses hold the defaults; the YAML files show them where a launch file loads them."""
    params = {}
    for name in NAMESPACE:
        params.update(as_params(PKG / "config" / name))
    assert slam_node_config(params) == SlamNodeConfig()
    assert slam_node_config(params).slam == SlamConfig()


def test_slam_launch_sets_only_known_parameters():
    node = ET.parse(PKG / "launch" / "slam.launch").getroot().find("node")
    names = {el.get("name") or el.get("param") or el.get("ns") for el in node if el.tag in ("param", "rosparam")}
    names.discard(None)  # a rosparam load without ns: ros.yaml, checked above
    fields = set(SlamNodeConfig.__dataclass_fields__)
    assert {n.split("/")[0] for n in names} <= fields


def test_slam_launch_defaults_are_the_config_defaults():
    """A launch arg's default is what the node would take without it: the two must not drift apart."""
    root = ET.parse(PKG / "launch" / "slam.launch").getroot()
    defaults = {a.get("name"): a.get("default") for a in root.iter("arg")}
    default = SlamNodeConfig()
    checked = []
    for el in root.find("node"):
        if el.tag not in ("param", "rosparam") or el.get("if") or el.get("unless"):
            continue
        name = el.get("name") or el.get("param")
        value = el.get("value") if el.tag == "param" else el.text
        arg = re.fullmatch(r"\s*\$\(arg (\w+)\)\s*", value or "")
        if name is None or arg is None or defaults.get(arg[1]) is None:
            continue
        expected = getattr(default, name)
        given = yaml.safe_load(defaults[arg[1]])
        assert given == (list(expected) if isinstance(expected, tuple) else expected), name
        checked.append(name)
    assert {"mode", "seed", "base_frame", "unknown_cells", "initial_pose"} <= set(checked)


def test_launch_values_as_the_parameter_server_gives_them():
    c = slam_node_config(
        {
            "mode": "localization",
            "seed": 3,
            "initial_pose": [1, -0.5, 0.25],
            "saved_pose": [],
            "slam": {"particles": 5, "maxUrange": 2.5, "map_update_interval": 5.0},
        },
        source="/slam",
        prefix="~",
    )
    assert c.mode == "localization" and c.seed == 3
    assert c.initial_pose == (1.0, -0.5, 0.25) and c.saved_pose == ()
    assert (c.slam.particles, c.slam.max_urange) == (5, 2.5)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"tf_dealy": 0.05}, r"/slam: unknown field\(s\) \['~tf_dealy'\]"),
        ({"mode": "mappnig"}, r"/slam: field '~mode': expected one of \('mapping', 'localization'\)"),
        ({"seed": "zero"}, r"field '~seed': expected an integer"),
        ({"unknown_cells": "grey"}, r"field '~unknown_cells'"),
        ({"initial_pose": [0.0, 0.0]}, r"field '~initial_pose': expected \[x, y, yaw\]"),
        ({"initial_pose": [0.0, float("nan"), 0.0]}, r"field '~initial_pose'"),
        ({"saved_pose": [1.0]}, r"field '~saved_pose'"),
        ({"tf_timeout": -1.0}, r"field '~tf_timeout'"),
        ({"slam": {"particle": 3}}, r"unknown field\(s\) \['~slam.particle'\]"),
        ({"slam": {"particles": 0}}, r"field '~slam.particles'"),
        ({"slam": {"maxUrange": 3.0, "max_urange": 2.0}}, r"field '~slam.max_urange' given twice"),
        ({"slam": [1, 2]}, r"field '~slam': expected a mapping"),
    ],
)
def test_a_wrong_parameter_is_named(params, match):
    with pytest.raises(ConfigError, match=match):
        slam_node_config(params, source="/slam", prefix="~")
