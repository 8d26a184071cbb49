import math

import pytest

from tb_dql_agent.battery import BatteryGuard


def test_pauses_on_the_window_mean_and_resumes_on_a_charged_battery():
    guard = BatteryGuard(low=11.2, resume=11.6, window=2.0)
    assert [guard.update(v, t) for t, v in [(0, 11.5), (1, 11.0)]] == [None, None]  # a sag: the mean is 11.25
    assert guard.update(11.0, 2) == "pause"  # 11.17 over the last 2 s
    assert guard.paused and guard.voltage == pytest.approx(11.1667, abs=1e-3)
    assert guard.update(11.5, 3) is None  # between the thresholds: still paused
    assert [guard.update(12.4, t) for t in (4, 5)] == ["resume", None]  # mean 11.63 from t = 4
    assert not guard.paused


def test_a_bad_reading_is_refused_and_changes_nothing():
    guard = BatteryGuard()
    guard.update(12.0, 0.0)
    with pytest.raises(ValueError, match="voltage: expected a finite number"):
        guard.update(math.nan, 0.5)
    assert guard.voltage == 12.0 and not guard.paused


def test_thresholds_out_of_order_are_named():
    with pytest.raises(ValueError, match="low=11.6, resume=11.2"):
        BatteryGuard(low=11.6, resume=11.2)
