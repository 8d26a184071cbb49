import math

import numpy as np
import pytest

from tb_dql_agent.config import TaskConfig
from tb_dql_agent.goals import WorldGoalSampler
from tb_dql_agent.task import NavigationTask, yaw_reward
from tb_stage_sim.world import load_world

ANGLES = 2 * math.pi / 360 * np.arange(360)
FREE = np.full(360, 3.5, dtype=np.float32)


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("action", range(5))
def test_yaw_reward_is_robotis_triangle_wave(action):
    for heading in np.linspace(-math.pi, math.pi, 101):
        expected = 1 - (2 / math.pi) * abs(wrap(heading - (2 - action) * math.pi / 8))
        assert yaw_reward(heading, action) == pytest.approx(expected, abs=1e-12)


def fixed_goals(*goals):
    queue = list(goals)
    return lambda rng, previous, robot: queue.pop(0)


def test_shaping_goal_and_next_goal_in_same_episode():
    task = NavigationTask(TaskConfig(), ANGLES, fixed_goals((1.0, 0.0), (-1.0, 0.0)))
    rng = np.random.default_rng(0)
    task.start_episode(FREE, (0.0, 0.0, 0.0), rng)
    _, o = task.step(2, FREE, (0.5, 0.0, 0.0), False, rng)
    # facing the goal, going straight: yaw reward 1 → 5 × 2^(0.5/1.0)
    assert o.reward == pytest.approx(5 * 2**0.5) and not o.done
    state, o = task.step(2, FREE, (0.85, 0.0, 0.0), False, rng)
    assert o.goal_reached and o.reward == 200 and not o.done
    assert task.goal == (-1.0, 0.0)
    assert abs(state[360]) == pytest.approx(1.0)  # the state already points at the new goal (behind)


def test_collision_and_timeout():
    task = NavigationTask(TaskConfig(max_steps=3), ANGLES, fixed_goals((1.0, 1.0)))
    rng = np.random.default_rng(0)
    task.start_episode(FREE, (0.0, 0.0, 0.0), rng)
    close = FREE.copy()
    close[10] = 0.12
    _, o = task.step(0, close, (0.0, 0.0, 0.0), False, rng)
    assert o.collision and o.done and o.reward == -200
    task.start_episode(FREE, (0.0, 0.0, 0.0), rng) if False else None
    task2 = NavigationTask(TaskConfig(max_steps=3), ANGLES, fixed_goals((1.0, 1.0)))
    task2.start_episode(FREE, (0.0, 0.0, 0.0), rng)
    outcomes = [task2.step(2, FREE, (0.0, 0.0, 0.0), False, rng)[1] for _ in range(3)]
    assert [o.timeout for o in outcomes] == [False, False, True]
    # A contact reported by the simulator ends the episode even when the scan reads more than 0.13 m.
    task3 = NavigationTask(TaskConfig(), ANGLES, fixed_goals((1.0, 1.0)))
    task3.start_episode(FREE, (0.0, 0.0, 0.0), rng)
    assert task3.step(2, FREE, (0.0, 0.0, 0.0), True, rng)[1].collision


def test_world_goal_sampler_keeps_away_from_previous_goal_and_robot():
    world = load_world("arena_4x4")
    sampler = WorldGoalSampler(world, min_separation=1.0, min_robot_distance=0.5)
    rng = np.random.default_rng(1)
    previous = None
    for _ in range(300):
        g = sampler(rng, previous, (0.0, 0.0))
        assert world.clearance(*g) >= 0.3 - 1e-9
        assert math.dist(g, (0.0, 0.0)) >= 0.5
        if previous is not None:
            assert math.dist(g, previous) >= 1.0
        previous = g


def test_a_step_no_action_is_credited_with_earns_only_collision_and_goal_rewards():
    rng = np.random.default_rng(0)
    task = NavigationTask(TaskConfig(), ANGLES, fixed_goals((1.0, 0.0), (-1.0, 0.0), (1.0, 1.0)))
    task.start_episode(FREE, (0.0, 0.0, 0.0), rng)
    assert task.step(None, FREE, (0.5, 0.0, 0.0), False, rng)[1].reward == 0.0  # no heading term
    o = task.step(None, FREE, (0.85, 0.0, 0.0), False, rng)[1]
    assert o.goal_reached and o.reward == 200
    o = task.step(None, FREE, (0.85, 0.0, 0.0), True, rng)[1]
    assert o.collision and o.reward == -200
