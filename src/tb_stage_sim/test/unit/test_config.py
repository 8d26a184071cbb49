import pytest

from tb_common.config import ConfigError, from_dict
from tb_stage_sim.config import SimConfig, SimNodeConfig


def test_defaults_are_the_burger_and_lds01():
    c = SimConfig()
    assert (c.max_linear, c.max_angular, c.robot_radius, c.control_period) == (0.22, 2.84, 0.105, 0.2)
    assert (c.lidar.beams, c.lidar.angle_min, c.lidar.range_min, c.lidar.range_max) == (360, 0.0, 0.12, 3.5)
    assert (c.lidar.mount_x, c.lidar.mount_z) == (-0.032, 0.182)


def test_partial_nested_dict():
    c = from_dict(SimConfig, {"control_period": 0.1, "lidar": {"no_return": "zero", "noise_std": 0.01}})
    assert c.control_period == 0.1 and c.lidar.no_return == "zero" and c.lidar.noise_std == 0.01
    assert c.lidar.beams == 360


@pytest.mark.parametrize(
    "data,message",
    [
        ({"control_period": 0}, r"field 'control_period': expected > 0"),
        ({"substeps": 2.5}, r"field 'substeps': expected an integer"),
        ({"lidar": {"no_return": "nan"}}, r"field 'lidar.no_return': expected 'inf' or 'zero'"),
        ({"lidar": {"noise_std": -1}}, r"field 'lidar.noise_std': expected >= 0"),
        ({"lidar": {"range_max": "far"}}, r"field 'lidar.range_max': expected a finite number"),
        ({"odom_noise": {"slip": 1}}, r"unknown field\(s\) \['odom_noise.slip'\]"),
        ({"lidar": 3}, r"field 'lidar': expected a mapping"),
    ],
)
def test_bad_values_name_the_field(data, message):
    with pytest.raises(ConfigError, match=message):
        from_dict(SimConfig, data, source="sim.yaml")


def test_a_scripted_battery():
    from tb_stage_sim.battery import is_profile, voltage_at

    profile = [[0, 12.0], [10, 11.0], [20, 11.0], [21, 12.4]]
    assert is_profile(profile) and is_profile([])
    assert [voltage_at(profile, t) for t in (0, 5, 15, 20.5, 99)] == pytest.approx([12.0, 11.5, 11.0, 11.7, 12.4])
    for bad in ([[0, 12], [0, 11]], [[5, 12], [1, 11]], [[0, -1]], [[0, float("nan")]], [[0]], ["x"]):
        assert not is_profile(bad), bad


def test_a_bad_battery_profile_names_the_field():
    with pytest.raises(ConfigError, match="battery"):
        from_dict(SimNodeConfig, {"battery": [[1, 12.0], [0, 11.0]]}, source="~", prefix="~")
