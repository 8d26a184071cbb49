"""The paper's open choices as options: goal-rate readings, ε steps, violation counting, ROBOTIS's learner and
goal grid."""

import math

import numpy as np
import pytest
import torch
from test_fused import _batch as fused_batch

from tb_dql_agent.agent import DQNAgent
from tb_dql_agent.config import LearnerConfig, TaskConfig
from tb_dql_agent.exploration import DynamicEpsilon, EpisodeSummary, GoalRate, StaticDecay, ViolationCounter
from tb_dql_agent.goals import RobotisGoalGrid
from tb_dql_agent.observation import build_state
from tb_dql_agent.task import NavigationTask

ANGLES = 2 * math.pi / 360 * np.arange(360)


def test_a_streak_is_one_violation_when_counted_per_streak():
    per_step, per_streak = ViolationCounter(7), ViolationCounter(7, per_streak=True)
    actions = [0] * 10 + [2] + [4] * 8 + [3] * 2
    assert sum(per_step.step(a) for a in actions) == 4 + 4  # 10 lefts, then 10 rights: 4 each
    assert sum(per_streak.step(a) for a in actions) == 2


@pytest.mark.parametrize(
    "reading,window,expected",
    [
        ("cumulative", 50, [0 / 1, 2 / 4, 2 / 5, 5 / 9]),
        ("episode", 50, [0 / 1, 2 / 3, 0 / 1, 3 / 4]),
        ("window", 2, [0 / 1, 2 / 4, 2 / 4, 3 / 5]),
    ],
)
def test_goal_rate_readings(reading, window, expected):
    rate, goals, assigned, got = GoalRate(reading, window), 0, 0, []
    for g in (0, 2, 0, 3):
        goals, assigned = goals + g, assigned + g + 1
        got.append(rate.update(g, g + 1, goals, assigned))
    assert got == pytest.approx(expected)
    resumed = GoalRate(reading, window)
    resumed.restore([(0, 1), (2, 3), (0, 1)])
    assert resumed.update(3, 4, 5, 9) == pytest.approx(expected[-1])


def test_goal_rate_refuses_an_empty_window():
    with pytest.raises(ValueError, match="window 0"):
        GoalRate("window", 0)


def test_subtractive_steps_let_dynamic_epsilon_fall_below_static():
    """×0.99 / ×1.01 steps can never take dynamic ε below the static schedule; steps of −0.01 can."""
    summary = EpisodeSummary(goal_rate=0.2, goal_rate_trend=0.0, violations=0)
    static, multiplicative = StaticDecay(), DynamicEpsilon()
    subtractive = DynamicEpsilon(subtractive=True)
    for _ in range(50):
        for e in (static, multiplicative, subtractive):
            e.end_episode(summary)
    assert multiplicative.epsilon == pytest.approx(static.epsilon)
    assert subtractive.epsilon == pytest.approx(0.5) and subtractive.epsilon < static.epsilon
    raising = DynamicEpsilon(subtractive=True, epsilon=0.5)
    assert raising.end_episode(EpisodeSummary(0.8, 0.0, 11)) == "raise" and raising.epsilon == pytest.approx(0.51)
    for _ in range(100):
        subtractive.end_episode(summary)
    assert subtractive.epsilon == 0.05  # the floor holds


def test_unscaled_state_is_metres_and_radians_and_scores_the_same():
    ranges = np.full(360, 3.5, dtype=np.float32)
    ranges[90] = 0.7
    out = np.zeros(364, dtype=np.float32)
    build_state(ranges, ANGLES, (0.0, 0.0, 0.0), (0.0, 1.75), 3.5, out, scaled=False)
    assert out[90] == pytest.approx(0.7) and out[360] == pytest.approx(math.pi / 2)
    assert out[361] == pytest.approx(1.75) and out[362] == pytest.approx(0.7) and out[363] == pytest.approx(math.pi / 2)
    tasks = [NavigationTask(TaskConfig(), ANGLES, lambda *_: (1.0, 1.0), scaled=s) for s in (True, False)]
    rng = np.random.default_rng(0)
    for task in tasks:
        task.start_episode(ranges, (0.0, 0.0, 0.0), rng)
    for pose, action in [((0.1, 0.0, 0.3), 0), ((0.2, 0.05, 0.6), 3), ((0.3, 0.1, -2.0), 1)]:
        a, b = (t.step(action, ranges, pose, False, rng)[1] for t in tasks)
        assert a == b  # the reward reads the heading in radians either way


def test_robotis_learner_initialises_like_keras():
    agent = DQNAgent(LearnerConfig(robotis=True), 364, 5, seed=0)
    for layer in (agent.q.input_layer, agent.q.hidden_layer, agent.q.head):
        limit = math.sqrt(3 / layer.in_features)
        w = layer.weight.detach()
        assert float(w.abs().max()) <= limit and float(w.abs().max()) > 0.9 * limit
        assert not layer.bias.detach().any()
    assert float(DQNAgent(LearnerConfig(), 364, 5, seed=0).q.head.bias.detach().abs().max()) > 0  # torch's init


def _batch(seed):
    return fused_batch(np.random.default_rng(seed), n=32, dim=6)


@pytest.mark.parametrize("fused", [True, False])
def test_robotis_loss_spreads_over_all_outputs(fused):
    """Keras fits the whole predicted row with the action's entry replaced: without dropout the other four
    outputs have no error, so the loss is the per-action loss over five."""
    ours = DQNAgent(LearnerConfig(dropout=0.0, fused=fused), 6, 5, seed=2)
    robotis = DQNAgent(LearnerConfig(dropout=0.0, fused=fused, robotis=True), 6, 5, seed=2)
    robotis.q.load_state_dict(ours.q.state_dict())
    robotis.target.load_state_dict(ours.q.state_dict())
    batch = _batch(0)
    assert robotis.update(*batch) == pytest.approx(ours.update(*batch) / 5, rel=1e-5)


@pytest.mark.parametrize("fused", [True, False])
def test_robotis_target_bootstraps_online_then_syncs_at_episode_ends(fused):
    agent = DQNAgent(LearnerConfig(dropout=0.0, fused=fused, robotis=True, target_update=3), 6, 5, seed=4)
    with torch.no_grad():
        for p in agent.target.parameters():
            p.zero_()  # a target that values every state at 0
    twin = DQNAgent(LearnerConfig(dropout=0.0, fused=fused, robotis=True, target_update=3), 6, 5, seed=4)
    batch = _batch(1)
    # The first target_update updates bootstrap from the online network, whatever the target holds.
    assert agent.update(*batch) == pytest.approx(twin.update(*batch), rel=1e-5)
    for _ in range(3):
        agent.update(*batch)
    assert all(not p.any() for p in agent.target.parameters())  # no sync by optimizer steps
    agent.end_episode()
    assert all(torch.equal(a, b) for a, b in zip(agent.q.parameters(), agent.target.parameters(), strict=True))
    plain = DQNAgent(LearnerConfig(), 6, 5, seed=4)
    before = [p.clone() for p in plain.target.parameters()]
    plain.update(*_batch(2))
    plain.end_episode()
    assert all(torch.equal(a, b) for a, b in zip(before, plain.target.parameters(), strict=True))


def test_robotis_goal_grid_keeps_robotis_rules():
    grid, rng = RobotisGoalGrid(), np.random.default_rng(0)
    points = set(RobotisGoalGrid.points())
    previous = None
    for _ in range(300):
        goal = grid(rng, previous, (0.0, 0.0))
        assert goal in points
        x, y = round(goal[0] * 10), round(goal[1] * 10)
        assert -12 <= x <= 12 and -12 <= y <= 12
        assert not (abs(x) <= 4 and abs(y) <= 4)  # the reset pose
        assert not (abs(abs(x) - 6) <= 4 and abs(abs(y) - 6) <= 4)  # the stage-2 cylinders
        if previous is not None:
            assert abs(goal[0] - previous[0]) >= 1 - 1e-9 or abs(goal[1] - previous[1]) >= 1 - 1e-9
        previous = goal
    assert (1.2, 0.0) in points and (0.6, 0.6) not in points and (0.0, 0.4) not in points
