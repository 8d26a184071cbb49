#!/usr/bin/env python3
"""Stable-Baselines3's DQN on the same task, for scale: the tb_stage_sim core and tb_dql_agent's NavigationTask as a
gymnasium environment (arena_4x4, Fig. 4's reward and observation), SB3's MlpPolicy with Fig. 2's 64 × 64 hidden
layers and RMSprop, one gradient step (batch 64) per env step from the 64th on, the target synced every 2000 steps;
then tb_dql's own agent on the same steps, in the same session."""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import time

import gymnasium as gym
import numpy as np
import torch

from tb_bringup.sim_env import SimEnv
from tb_bringup.train import build
from tb_dql_agent.actions import N_ACTIONS
from tb_dql_agent.config import default_config_path, load_config
from tb_dql_agent.goals import world_goal_sampler
from tb_dql_agent.task import NavigationTask
from tb_stage_sim.config import SimConfig
from tb_stage_sim.world import load_world


class NavigationEnv(gym.Env):
    """One episode of the navigation task: terminated on a collision, truncated on the step limit."""

    def __init__(self, seed: int = 0):
        config = load_config(default_config_path())
        sim = SimConfig()
        world = load_world(config.run.world, sim.robot_radius)
        self.sim = SimEnv(world, sim, seed=seed)
        self.task = NavigationTask(config.task, self.sim.beam_angles, world_goal_sampler(world, config.task))
        self.rng = np.random.default_rng(seed)
        dim = self.task.obs_dim
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)
        self.action_space = gym.spaces.Discrete(N_ACTIONS)

    def reset(self, *, seed=None, options=None):
        ranges, pose = self.sim.reset()
        obs = self.task.start_episode(ranges, pose, self.rng).copy()
        self.sim.set_goal(self.task.current_goal())
        return obs, {}

    def step(self, action):
        step = self.sim.step(int(action))
        obs, outcome = self.task.step(int(action), step.ranges, step.pose, step.collided, self.rng)
        if outcome.goal_reached:
            self.sim.set_goal(self.task.current_goal())
        return obs.copy(), outcome.reward, outcome.collision, outcome.timeout, {}


def sb3_steps_per_s(steps: int) -> float:
    from stable_baselines3 import DQN

    torch.set_num_threads(1)
    model = DQN(
        "MlpPolicy",
        NavigationEnv(),
        learning_rate=2.525e-4,
        buffer_size=1_000_000,
        learning_starts=64,
        batch_size=64,
        gamma=0.99,
        train_freq=1,
        gradient_steps=1,
        target_update_interval=2000,
        exploration_fraction=0.5,
        policy_kwargs={"net_arch": [64, 64], "optimizer_class": torch.optim.RMSprop},
        seed=0,
        device="cpu",
    )
    model.learn(1_000)  # warm-up: past learning_starts, the first updates
    started = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - started)


def tb_dql_steps_per_s(steps: int) -> float:
    config = load_config(default_config_path(), {"run": {"episodes": 10**6, "tensorboard": False}})
    trainer = build(config, SimConfig())
    while trainer.env_steps < 1_000:
        trainer.run_episode()
    start, started = trainer.env_steps, time.perf_counter()
    while trainer.env_steps - start < steps:
        trainer.run_episode()
    return (trainer.env_steps - start) / (time.perf_counter() - started)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--steps", type=int, default=10_000, help="timed env steps, after a 1,000-step warm-up")
    args = p.parse_args()
    sb3 = sb3_steps_per_s(args.steps)
    ours = tb_dql_steps_per_s(args.steps)
    print(f"sb3_dqn_steps_per_s={sb3:.0f} tb_dql_steps_per_s={ours:.0f} ratio={ours / sb3:.2f}")


if __name__ == "__main__":
    main()
