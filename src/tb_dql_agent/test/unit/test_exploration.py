import pytest

from tb_dql_agent.exploration import DynamicEpsilon, EpisodeSummary, ScenarioBased, StaticDecay, ViolationCounter


def test_violation_counted_at_each_step_of_a_seven_turn_streak():
    c = ViolationCounter(7)
    flags = [c.step(0 if i % 2 else 1) for i in range(10)]  # ten left turns, fast and slow mixed
    assert flags == [False] * 6 + [True] * 4
    assert not c.step(2)  # straight breaks the streak
    flags = [c.step(3) for _ in range(6)] + [c.step(0)]  # six rights then a left
    assert not any(flags)
    c.reset()
    assert [c.step(4) for _ in range(7)][-1]


def test_a_step_no_action_is_credited_with_breaks_a_streak():
    c = ViolationCounter(7)
    flags = [c.step(1) for _ in range(6)] + [c.step(None)] + [c.step(1) for _ in range(6)]
    assert not any(flags)
    assert c.step(1)  # the seventh left turn since the break


def test_static_decay_has_a_floor():
    s = StaticDecay(epsilon=0.06)
    s.end_episode(EpisodeSummary(0, 0, 0))
    assert s.epsilon == pytest.approx(0.0594)
    for _ in range(30):
        s.end_episode(EpisodeSummary(0, 0, 0))
    assert s.epsilon == 0.05


def test_scenario_penalises_only_violations():
    s = ScenarioBased(alpha=1.0, penalty=4.5)
    assert s.shape_reward(3.0, False) == 3.0
    assert s.shape_reward(3.0, True) == -1.5
    assert ScenarioBased(alpha=-0.5, penalty=4.5).shape_reward(2.0, True) == -5.5


@pytest.mark.parametrize(
    "rate,trend,violations,decision,epsilon",
    [
        (0.5, 0.1, 50, "decay", 0.495),  # goal rate <= 0.5: decay, whatever the violations
        (0.6, -0.01, 10, "decay", 0.495),  # falling and few violations
        (0.6, -0.01, 11, "raise", 0.505),  # falling and many violations
        (0.6, 0.0, 11, "raise", 0.505),  # not falling, many violations
        (0.6, 0.02, 3, "keep", 0.5),  # neither
    ],
)
def test_dynamic_epsilon_follows_fig3a(rate, trend, violations, decision, epsilon):
    d = DynamicEpsilon(epsilon=0.5)
    assert d.end_episode(EpisodeSummary(rate, trend, violations)) == decision
    assert d.epsilon == pytest.approx(epsilon)


def test_dynamic_epsilon_never_above_one_nor_below_floor():
    d = DynamicEpsilon(epsilon=0.995)
    d.end_episode(EpisodeSummary(0.9, 0.0, 20))
    assert d.epsilon == pytest.approx(0.995 * 1.01)
    d.end_episode(EpisodeSummary(0.9, 0.0, 20))
    assert d.epsilon == 1.0
    d = DynamicEpsilon(epsilon=0.0504)
    d.end_episode(EpisodeSummary(0.1, 0.0, 0))
    assert d.epsilon == 0.05
