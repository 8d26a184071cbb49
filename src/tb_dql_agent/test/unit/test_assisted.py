import math

import numpy as np
import pytest

from tb_common.config import ConfigError
from tb_dql_agent.actions import LINEAR
from tb_dql_agent.assisted import AssistedCredit, matching_action
from tb_dql_agent.config import LearnerConfig, TaskConfig, load_config
from tb_dql_agent.task import NavigationTask, yaw_reward

TOL_V, TOL_W = 0.05, 0.25


@pytest.mark.parametrize(
    "executed",
    [
        (-0.05, 0.0),  # the arbiter backing out of the clearance
        (-0.05, 0.75),  # reversing on a turn whose rate is an action's
        (0.0, 1.0),  # a turn in place (stuck recovery, rotation shim)
        (0.0, 0.75),  # in place at an action's turn rate: still not an action (v differs)
        (0.0, 0.0),  # stopped
        None,  # the arbiter held the robot
        (math.nan, 0.0),
        (LINEAR, math.inf),
    ],
)
def test_commands_no_action_ran_are_not_credited(executed):
    assert matching_action(executed, TOL_V, TOL_W) is None


@pytest.mark.parametrize(
    "executed,expected",
    [
        ((0.139, -0.8), 3),  # a DWA arc close to the slow right turn
        ((0.1505, 0.0), 2),
        ((0.104, 0.62), 1),
        ((0.196, 0.13), 2),
        ((LINEAR, 1.0), 1),  # the planner's fastest turn is within 0.25 rad/s of the slow left one
        ((LINEAR, -1.0), 3),
    ],
)
def test_a_dwa_arc_close_to_an_action_is_that_action(executed, expected):
    assert matching_action(executed, TOL_V, TOL_W) == expected


@pytest.mark.parametrize("executed", [(0.22, 0.0), (0.09, 0.0), (LINEAR, 0.4), (LINEAR, -0.35), (LINEAR, 1.2)])
def test_an_arc_between_actions_is_not_credited(executed):
    assert matching_action(executed, TOL_V, TOL_W) is None


def test_wide_tolerances_pick_the_nearest_turn_rate():
    assert matching_action((LINEAR, 0.5), 0.0, 1.0) == 1
    assert matching_action((LINEAR, 0.3), 0.0, 1.0) == 2
    assert matching_action((LINEAR, 1.5), 0.0, 0.0) == 0  # exact match with zero tolerance


@pytest.mark.parametrize("mode", ["executed", "skip", "dqn"])
def test_a_step_the_dqn_drove_is_credited_to_its_choice_in_every_mode(mode):
    assert AssistedCredit(mode).action(4, False, None) == 4


def test_modes_on_an_assisted_step():
    arc = (0.139, -0.8)
    assert AssistedCredit("executed").action(0, True, arc) == 3
    assert AssistedCredit("executed").action(0, True, (-0.05, 0.0)) is None
    assert AssistedCredit("skip").action(0, True, arc) is None
    assert AssistedCredit("dqn").action(0, True, (-0.05, 0.0)) == 0


def test_a_bad_mode_or_tolerance_names_it():
    with pytest.raises(ValueError, match=r"assisted_replay: expected one of \(.*\), got 'nearest'"):
        AssistedCredit("nearest")
    with pytest.raises(ValueError, match=r"expected >= 0, got tol_v=0.05, tol_w=-1"):
        AssistedCredit("executed", 0.05, -1)


def test_credit_reads_the_learner_config():
    credit = AssistedCredit.from_config(LearnerConfig(assisted_tolerance_v=0.0, assisted_tolerance_w=0.1))
    assert credit == AssistedCredit("executed", 0.0, 0.1)
    assert credit.action(2, True, (0.139, -0.8)) is None  # v is 0.011 m/s off: outside a zero tolerance


def test_shipped_tolerances_are_the_documented_defaults():
    learner = load_config().learner
    assert (learner.assisted_tolerance_v, learner.assisted_tolerance_w) == (TOL_V, TOL_W)


@pytest.mark.parametrize("key,unit", [("assisted_tolerance_v", "m/s"), ("assisted_tolerance_w", "rad/s")])
def test_a_negative_tolerance_is_a_clear_error(key, unit):
    with pytest.raises(ConfigError, match=rf"'learner.{key}': expected >= 0 \({unit}\), got -0.1"):
        load_config(overrides={"learner": {key: -0.1}})


def test_the_reward_is_scored_for_the_credited_action():
    """The heading term is the credited action's: the same step scores differently for the DQN's and the DWA's."""
    angles = 2 * math.pi / 360 * np.arange(360)
    free = np.full(360, 3.5, dtype=np.float32)

    def score(action):
        task = NavigationTask(TaskConfig(), angles, lambda rng, previous, robot: (2.0, 1.0))
        rng = np.random.default_rng(0)
        task.start_episode(free, (0.0, 0.0, 0.0), rng)
        return task.step(action, free, (0.03, 0.0, -0.15), False, rng)[1].reward

    heading = math.atan2(1.0, 2.0 - 0.03) + 0.15
    scale = 2.0 ** (math.hypot(2.0 - 0.03, 1.0) / math.hypot(2.0, 1.0))
    credited = AssistedCredit("executed").action(0, True, (0.139, -0.8))
    assert credited == 3
    assert score(credited) == pytest.approx(round(yaw_reward(heading, 3) * 5, 2) * scale)
    assert score(credited) != pytest.approx(score(0))
    assert score(None) == 0.0  # no action ran: no heading term
