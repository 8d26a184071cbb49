import pytest

from tb_common.config import ConfigError
from tb_slam.config import SlamConfig, slam_config


def test_turtlebot3_gmapping_params_load_as_they_are():
    tb3 = {
        "map_update_interval": 2.0,
        "maxUrange": 3.0,
        "sigma": 0.05,
        "kernelSize": 1,
        "lstep": 0.05,
        "astep": 0.05,
        "iterations": 5,
        "lsigma": 0.075,
        "ogain": 3.0,
        "lskip": 0,
        "minimumScore": 50,
        "srr": 0.1,
        "srt": 0.2,
        "str": 0.1,
        "stt": 0.2,
        "linearUpdate": 1.0,
        "angularUpdate": 0.2,
        "temporalUpdate": 0.5,
        "resampleThreshold": 0.5,
        "particles": 100,
        "xmin": -10.0,
        "ymin": -10.0,
        "xmax": 10.0,
        "ymax": 10.0,
        "delta": 0.05,
        "llsamplerange": 0.01,
        "llsamplestep": 0.01,
        "lasamplerange": 0.005,
        "lasamplestep": 0.005,
    }
    c = slam_config(tb3)
    assert (c.particles, c.max_urange, c.minimum_score, c.angular_update, c.str) == (100, 3.0, 50.0, 0.2, 0.1)


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ({"particle": 3}, "unknown field"),
        ({"particles": 0}, "particles"),
        ({"sigma": "wide"}, "sigma"),
        ({"xmin": 5.0, "xmax": 1.0}, "xmax > xmin"),
        ({"maxUrange": 3.0, "max_urange": 2.0}, "given twice"),
        ([1, 2], "mapping"),
    ],
)
def test_bad_config_names_the_field(data, match):
    with pytest.raises(ConfigError, match=match):
        slam_config(data)


def test_defaults():
    c = SlamConfig()
    assert c.particles == 30 and c.linear_update == 1.0 and c.temporal_update == 0.5
