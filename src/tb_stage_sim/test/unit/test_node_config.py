"""stage_sim_node's parameters: every shipped YAML loads through the node's config (the noise profiles over
sim.yaml, as sim.launch loads them), every shipped world loads, and a wrong parameter is one error naming it."""

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

from tb_common.config import ConfigError, from_dict, merge, read_yaml
from tb_stage_sim.config import SimConfig, SimNodeConfig, noise_profile
from tb_stage_sim.world import available_worlds, load_world

PKG = Path(__file__).resolve().parents[2]
SIM_YAML = PKG / "config" / "sim.yaml"
NOISE = sorted((PKG / "config").glob("noise_*.yaml"))
LIDARS = sorted((PKG / "config").glob("lidar_*.yaml"))  # sim.launch lidar_model:=, loaded into ~sim/lidar


def node_config(*sim_files: Path, **params) -> SimNodeConfig:
    sim: dict = {}
    for path in sim_files:
        sim = merge(sim, read_yaml(path))
    return from_dict(SimNodeConfig, {"sim": sim, **params}, source=" + ".join(p.name for p in sim_files), prefix="~")


def test_every_shipped_yaml_is_sim_yaml_a_noise_profile_or_a_lidar_model():
    assert sorted((PKG / "config").glob("*.yaml")) == sorted([SIM_YAML, *NOISE, *LIDARS])
    assert NOISE and [p.stem for p in LIDARS] == ["lidar_lds01", "lidar_lds02"]


@pytest.mark.parametrize("model", LIDARS, ids=lambda p: p.stem)
def test_a_lidar_model_over_sim_yaml_and_a_noise_profile_loads_through_the_node_config(model, tmp_path):
    nested = tmp_path / "lidar.yaml"
    nested.write_text(yaml.safe_dump({"lidar": read_yaml(model)}))
    config = node_config(SIM_YAML, PKG / "config" / "noise_stress.yaml", nested).sim
    assert config.lidar.noise_std == noise_profile("stress").lidar.noise_std  # the profile's noise stays
    lidar = read_yaml(model)
    assert (config.lidar.beams, config.lidar.beams_spread) == (lidar["beams"], lidar["beams_spread"])


def test_sim_yaml_restates_the_defaults():
    """The dataclasses hold the defaults; sim.yaml shows them where sim.launch loads them."""
    assert node_config(SIM_YAML).sim == SimConfig()


@pytest.mark.parametrize("profile", NOISE, ids=lambda p: p.stem)
def test_noise_profile_over_sim_yaml_loads_through_the_node_config(profile):
    config = node_config(SIM_YAML, profile).sim
    assert config == noise_profile(profile.stem.removeprefix("noise_"))


@pytest.mark.parametrize("path", sorted((PKG / "worlds").glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_world_loads(path):
    assert load_world(str(path)).name == path.stem
    assert path.stem in available_worlds()
    node_config(SIM_YAML, world=path.stem)


def test_sim_launch_sets_only_known_parameters():
    node = ET.parse(PKG / "launch" / "sim.launch").getroot().find("node")
    names = {el.get("name") or el.get("param") or el.get("ns") for el in node if el.tag in ("param", "rosparam")}
    assert {n.split("/")[0] for n in names} <= set(SimNodeConfig.__dataclass_fields__)


def test_sim_launch_defaults_are_the_config_defaults():
    """A launch arg's default is what the node would take without it: the two must not drift apart."""
    root = ET.parse(PKG / "launch" / "sim.launch").getroot()
    defaults = {a.get("name"): a.get("default") for a in root.iter("arg")}
    checked = []
    for el in root.find("node").iter("param"):
        arg = re.fullmatch(r"\$\(arg (\w+)\)", el.get("value") or "")
        if el.get("if") or el.get("unless") or arg is None or defaults.get(arg[1]) is None:
            continue
        expected = SimNodeConfig()
        for part in el.get("name").split("/"):
            expected = getattr(expected, part)
        assert yaml.safe_load(defaults[arg[1]]) == expected, el.get("name")
        checked.append(el.get("name"))
    assert {"world", "mode", "sim/control_period", "sim/lidar/scan_time", "services"} <= set(checked)


def test_launch_values_as_the_parameter_server_gives_them():
    c = from_dict(
        SimNodeConfig,
        {"mode": "realtime", "real_time_factor": 4, "services": False, "sim": {"control_period": 0.1}},
        source="/stage_sim",
        prefix="~",
    )
    assert (c.mode, c.real_time_factor, c.services, c.sim.control_period) == ("realtime", 4.0, False, 0.1)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"wrold": "arena_4x4"}, r"/stage_sim: unknown field\(s\) \['~wrold'\]"),
        ({"mode": "fast"}, r"/stage_sim: field '~mode': expected one of \('lockstep', 'realtime'\), got 'fast'"),
        ({"real_time_factor": 0.0}, r"field '~real_time_factor': expected > 0"),
        ({"services": "yes"}, r"field '~services': expected bool"),
        ({"sim": {"lidar": {"no_return": "nan"}}}, r"field '~sim.lidar.no_return'"),
        ({"sim": {"odom_noise": {"slip": 1}}}, r"unknown field\(s\) \['~sim.odom_noise.slip'\]"),
    ],
)
def test_a_wrong_parameter_is_named(params, match):
    with pytest.raises(ConfigError, match=match):
        from_dict(SimNodeConfig, params, source="/stage_sim", prefix="~")
