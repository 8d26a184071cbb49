"""The training loop, readable top to bottom; the same loop drives the in-process simulator and the ROS graph."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Generator
from dataclasses import asdict
from pathlib import Path

import numpy as np
import torch

from tb_dql_agent.actions import N_ACTIONS
from tb_dql_agent.agent import DQNAgent
from tb_dql_agent.assisted import AssistedCredit, TakeoverPenalty
from tb_dql_agent.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from tb_dql_agent.config import ExplorationConfig, TrainConfig
from tb_dql_agent.env import Env, EpisodeInterruptedError
from tb_dql_agent.evaluation import GreedyEvaluation
from tb_dql_agent.exploration import (
    DynamicEpsilon,
    EpisodeSummary,
    Exploration,
    GoalRate,
    ScenarioBased,
    StaticDecay,
    ViolationCounter,
)
from tb_dql_agent.fused import one_blas_thread
from tb_dql_agent.metrics import EpisodeMetrics, StepRecord, append_metrics_row, write_metrics_csv
from tb_dql_agent.replay import ReplayBuffer
from tb_dql_agent.shield import OneStepShield
from tb_dql_agent.task import GoalSampler, NavigationTask
from tb_dql_agent.tensorboard import ScalarLog

# Yields the replay memory at each update (the update samples it), is sent the update's loss, returns the
# episode's metrics (None: stopped mid-episode)
EpisodeSteps = Generator[ReplayBuffer, float, "EpisodeMetrics | None"]


def run_updates(steps: EpisodeSteps, agent: DQNAgent, batch_size: int) -> EpisodeMetrics | None:
    """Play an episode generator to its end, answering each update with the agent's own."""
    try:
        replay = next(steps)
        while True:
            replay = steps.send(agent.update(*replay.sample(batch_size)))
    except StopIteration as end:
        return end.value


def make_exploration(cfg: ExplorationConfig) -> Exploration:
    common = {"epsilon": cfg.epsilon_start, "epsilon_min": cfg.epsilon_min, "decay": cfg.decay}
    if cfg.method == "static":
        return StaticDecay(**common)
    if cfg.method == "scenario":
        return ScenarioBased(alpha=cfg.scenario_alpha, penalty=cfg.scenario_penalty, **common)
    return DynamicEpsilon(
        goal_rate_threshold=cfg.dynamic_goal_rate,
        max_violations=cfg.dynamic_max_violations,
        rate=cfg.dynamic_rate,
        subtractive=cfg.epsilon_step == "subtractive",
        **common,
    )


class Trainer:
    def __init__(
        self,
        config: TrainConfig,
        env: Env,
        goal_sampler: GoalSampler,
        learn: bool = True,
        agent: DQNAgent | None = None,
    ):
        """agent: play another trainer's network (greedy evaluation) instead of creating and seeding one."""
        self.config, self.env, self.learn = config, env, learn
        seed = config.run.seed
        torch.set_num_threads(config.run.torch_threads)
        one_blas_thread()
        torch.set_flush_denormal(True)  # RMSprop's running averages of tiny gradients go denormal and slow every op
        self.rng = np.random.default_rng(seed)  # actions and goals
        # ROBOTIS feeds raw metres and radians
        self.task = NavigationTask(config.task, env.beam_angles, goal_sampler, scaled=not config.learner.robotis)
        self.agent = agent if agent is not None else DQNAgent(config.learner, self.task.obs_dim, N_ACTIONS, seed=seed)
        capacity = config.learner.replay_capacity if learn else 2
        self.replay = ReplayBuffer(capacity, self.task.obs_dim, config.learner.replay_dtype, seed=seed + 1)
        self.exploration = make_exploration(config.exploration)
        ex = config.exploration
        self.violations = ViolationCounter(ex.violation_window, per_streak=ex.violation_count == "streak")
        self.goal_rate = GoalRate(ex.goal_rate, ex.goal_rate_window)
        self.timeout_terminal = config.learner.robotis  # ROBOTIS stores a timeout as a terminal transition
        self.credit = AssistedCredit.from_config(config.learner)
        terminal = config.task.reward_collision if config.learner.takeover_terminal else None
        self.takeover_penalty = TakeoverPenalty(config.learner.takeover_penalty, self.replay, terminal)
        task = config.task
        self.shield = OneStepShield(env.beam_angles, task.collision_distance, task.range_max)
        self.metrics: list[EpisodeMetrics] = []
        self.total_goals = 0
        self.goals_assigned = 0
        self.env_steps = 0
        self.stop_requested = False
        # The robot needs a break (a low battery): the episode in play is dropped, as on a stop, and train()
        # returns; the caller resumes it by calling train() again.
        self.pause_requested = False
        self.interrupted_episodes = 0  # played again after EpisodeInterruptedError (not in metrics)
        self.on_interrupt: Callable[[str], None] | None = None
        self.on_step: Callable[[StepRecord], None] | None = None  # after every step (the ROS node publishes it)
        self.wall_time = 0.0  # seconds spent in train()

    @property
    def episode(self) -> int:
        return len(self.metrics)

    def run_episode(self, epsilon: float | None = None) -> EpisodeMetrics | None:
        """Play one episode (learning after every step); None if a stop was requested mid-episode."""
        return run_updates(self.episode_steps(epsilon), self.agent, self.config.learner.batch_size)

    def episode_steps(self, epsilon: float | None = None) -> EpisodeSteps:
        """One episode as a generator that yields the replay memory at each update (whoever runs the update samples
        it) and takes the update's loss back, so that a population can run its members' updates as one
        (population.py). An episode the robot's side
        interrupts is played again under the same number; the transitions it stored were real."""
        interrupted = 0
        while True:
            try:
                return (yield from self._play_episode(epsilon))
            except EpisodeInterruptedError as exc:
                interrupted += 1
                self.interrupted_episodes += 1
                if self.on_interrupt:
                    self.on_interrupt(f"episode {self.episode + 1} interrupted ({exc}); playing it again")
                if interrupted > self.config.run.max_interruptions:
                    raise RuntimeError(
                        f"{interrupted} attempts at episode {self.episode + 1} interrupted, the last: {exc}"
                    ) from None
                if self.stop_requested or self.pause_requested:
                    return None

    def _play_episode(self, epsilon: float | None) -> EpisodeSteps:
        cfg = self.config
        eps = self.exploration.epsilon if epsilon is None else epsilon
        ranges, pose = self.env.reset()
        obs = self.task.start_episode(ranges, pose, self.rng).copy()
        blocked_mode = cfg.learner.blocked_actions
        self.env.set_goal(self.task.current_goal())
        self.violations.reset()
        goals = violations = steps = assisted = takeovers = assisted_goals = held = 0
        was_assisted = False
        assigned = 1
        episode_return = 0.0
        loss_sum, updates = np.float32(0.0), 0  # summed in float32, the rounding of the documented loss column
        max_q_sum, greedy_steps = 0.0, 0
        continues = False
        while True:
            action = self.agent.act(obs, eps, self.rng)
            if not math.isnan(self.agent.last_max_q):
                max_q_sum += self.agent.last_max_q
                greedy_steps += 1
            step = self.env.step(action)
            if step.held:
                # A person drove or held the robot: no transition, no step; go on from where it is now.
                held += 1
                obs, ranges = self.task.observe(step.ranges, step.pose).copy(), step.ranges
                continues = False
                if self.stop_requested or self.pause_requested:
                    return None
                continue
            # One action for the step's reward, violation streak and transition: the DQN's choice, or on a step the
            # DWA drove the one learner.assisted_replay credits (by default what ran; None: nothing is stored).
            credited = self.credit.action(action, step.assisted, step.executed)
            next_obs, outcome = self.task.step(credited, step.ranges, step.pose, step.collided, self.rng)
            next_obs = next_obs.copy()
            violated = self.violations.step(credited)
            violations += violated
            reward = self.exploration.shape_reward(outcome.reward, violated)
            episode_return += reward
            steps += 1
            if outcome.goal_reached:
                goals += 1
                assisted_goals += step.assisted
                assigned += 1
                self.env.set_goal(self.task.current_goal())
            taken_over = step.assisted and not was_assisted
            if step.assisted:
                assisted += 1
                takeovers += taken_over
            was_assisted = step.assisted
            if self.learn:
                if taken_over:
                    episode_return -= self.takeover_penalty.taken_over()
                # What the DQN proposed from where the DWA drove, blocked from a collision? Where it drove itself,
                # which actions would the DWA have taken over after (learner.blocked_distance)?
                distance = None if step.assisted else cfg.learner.blocked_distance
                if distance != 0.0:
                    for blocked in self.shield.blocked(blocked_mode, action, ranges, distance):
                        self.takeover_penalty.label(obs, blocked, cfg.task.reward_collision, continues)
                        continues = True
                if credited is None:
                    continues = False  # the skipped step breaks the chain of shared observations
                else:
                    # A timeout truncates the episode, it is not a terminal state: keep bootstrapping from s'
                    # (unless ROBOTIS's learner is asked for).
                    terminal = outcome.collision or (self.timeout_terminal and outcome.timeout)
                    self.takeover_penalty.store(obs, credited, reward, next_obs, terminal, continues)
                    continues = True
                if len(self.replay) >= cfg.learner.learning_starts:
                    loss_sum += np.float32((yield self.replay))
                    updates += 1
            if self.on_step:
                self.on_step(
                    StepRecord(
                        self.episode + 1,
                        steps,
                        action,
                        -1 if credited is None else credited,
                        step.assisted,
                        reward,
                        episode_return,
                        self.agent.last_max_q,
                    )
                )
            obs, ranges = next_obs, step.ranges
            if outcome.done:
                break
            if self.stop_requested or self.pause_requested:
                return None
        if self.learn:
            self.takeover_penalty.flush()
            self.agent.end_episode()
        self.total_goals += goals
        self.goals_assigned += assigned
        self.env_steps += steps
        goal_rate = self.goal_rate.update(goals, assigned, self.total_goals, self.goals_assigned)
        previous_rate = self.metrics[-1].goal_rate if self.metrics else 0.0
        summary = EpisodeSummary(goal_rate, goal_rate - previous_rate, violations)
        decision = self.exploration.end_episode(summary) if epsilon is None else "eval"
        m = EpisodeMetrics(
            episode=self.episode + 1,
            steps=steps,
            goals=goals,
            collision=outcome.collision,
            timeout=outcome.timeout,
            violations=violations,
            epsilon=eps,
            goal_rate=goal_rate,
            goal_rate_trend=summary.goal_rate_trend,
            decision=decision,
            episode_return=episode_return,
            loss=float(loss_sum) / updates if updates else math.nan,
            total_goals=self.total_goals,
            env_steps=self.env_steps,
            method=cfg.exploration.method,
            seed=cfg.run.seed,
            assisted_steps=assisted,
            takeovers=takeovers,
            assisted_goals=assisted_goals,
            mean_max_q=max_q_sum / greedy_steps if greedy_steps else math.nan,
            held_steps=held,
        )
        self.metrics.append(m)
        return m

    # --- checkpoints ---------------------------------------------------------------------------------------------
    def state_dict(self, with_replay: bool) -> dict:
        state = {
            "config": asdict(self.config),
            "agent": self.agent.state_dict(),
            "exploration": self.exploration.state_dict(),
            "counters": [self.total_goals, self.goals_assigned, self.env_steps],
            "metrics": [asdict(m) for m in self.metrics],
            "rng": self.rng.bit_generator.state,
            "replay_rng": self.replay.rng.bit_generator.state,
            "torch_rng": self.agent.dropout_generator.get_state(),  # the dropout masks' stream
            "env": self.env.state_dict(),
            # the next goal is drawn away from the last one (goal_min_separation): a resumed run needs it
            "goal": None if self.task.goal is None else list(self.task.goal),
        }
        if with_replay:
            state["replay"] = {k: torch.from_numpy(np.asarray(v)) for k, v in self.replay.state_dict().items()}
        return state

    def load_state_dict(self, state: dict, source: str, resume: bool) -> None:
        saved = state.get("config", {})
        current = asdict(self.config)
        # Resuming needs the same problem and learner; evaluating only needs the same network shape.
        keys = (
            {s: list(current[s]) for s in ("task", "learner", "exploration")}
            if resume
            else {
                "task": ["beams"],
                "learner": ["hidden", "dueling"],
            }
        )
        # A field added since the checkpoint was written reads as its default, which is what that run used.
        defaults = asdict(TrainConfig())
        for section, names in keys.items():
            was = saved.get(section, {})
            diff = sorted(k for k in names if was.get(k, defaults[section][k]) != current[section][k])
            if diff:
                raise CheckpointError(f"{source}: checkpoint was trained with different {section} settings: {diff}")
        try:
            self.agent.load_state_dict(state["agent"])
            if not resume:
                return
            self.exploration.load_state_dict(state["exploration"])
            self.total_goals, self.goals_assigned, self.env_steps = (int(v) for v in state["counters"])
            self.metrics = [EpisodeMetrics(**m) for m in state["metrics"]]
            self.goal_rate.restore([(m.goals, m.goals + 1) for m in self.metrics])
            self.rng.bit_generator.state = state["rng"]
            self.replay.rng.bit_generator.state = state["replay_rng"]
            self.agent.dropout_generator.set_state(state["torch_rng"])
            self.env.load_state_dict(state["env"])
            if state.get("goal") is not None:
                self.task.goal = (float(state["goal"][0]), float(state["goal"][1]))
            if "replay" in state:
                self.replay.load_state_dict({k: v.numpy() for k, v in state["replay"].items()})
        except (KeyError, RuntimeError, ValueError, TypeError) as exc:
            raise CheckpointError(f"{source}: checkpoint does not fit this agent: {exc}") from None


class RunFiles:
    """A run's folder: metrics.csv, checkpoint.pt, greedy.csv and the TensorBoard events, the same whether the run
    trains alone (train()) or as a population member.

    init_from: start from another run's networks (a simulation checkpoint on the robot) with this run's own
    episode counter, ε and replay; ignored when resuming this run's checkpoint.
    greedy: evaluation rounds every run.greedy_every episodes, into greedy.csv.
    With run.tensorboard, each episode's scalars also go to an event file in out_dir."""

    def __init__(
        self,
        trainer: Trainer,
        out_dir: Path,
        resume: bool = False,
        init_from: Path | None = None,
        greedy: GreedyEvaluation | None = None,
    ):
        self.trainer, self.out_dir, self.greedy = trainer, out_dir, greedy
        self.resume, self.init_from = resume, init_from
        self.checkpoint = out_dir / "checkpoint.pt"
        self.csv, self.greedy_csv = out_dir / "metrics.csv", out_dir / "greedy.csv"
        self.scalars: ScalarLog | None = None
        self.started = 0.0
        self.steps_at_open = 0  # the trainer's env_steps when it was opened (resumed): what this session adds

    def open(self) -> None:
        """Resume (or initialise) the trainer from its files and rewrite them to where it stands."""
        trainer = self.trainer
        self.out_dir.mkdir(parents=True, exist_ok=True)
        if self.resume and self.checkpoint.exists():
            trainer.load_state_dict(load_checkpoint(self.checkpoint), str(self.checkpoint), resume=True)
            if self.greedy is not None:
                self.greedy.resume(self.greedy_csv, trainer.episode)
        elif self.init_from is not None:
            trainer.load_state_dict(load_checkpoint(self.init_from), str(self.init_from), resume=False)
        write_metrics_csv(trainer.metrics, self.csv)
        if self.greedy is not None:
            self.greedy.write(self.greedy_csv)
        self.started = time.monotonic()
        self.steps_at_open = trainer.env_steps
        self.scalars = ScalarLog(self.out_dir, trainer.episode) if trainer.config.run.tensorboard else None

    @property
    def finished(self) -> bool:
        run = self.trainer.config.run
        spent = run.step_budget and self.trainer.env_steps >= run.step_budget
        return self.trainer.episode >= run.episodes or bool(spent)

    def record(self, m: EpisodeMetrics, wall_seconds: float) -> None:
        """An episode's row and scalars, then the evaluation round and the checkpoint it is due."""
        append_metrics_row(m, self.csv)
        if self.scalars is not None:
            self.scalars.episode(m, wall_seconds)
        if self.greedy is not None and self.greedy.due(m.episode):
            self.greedy.play(self.trainer.agent, m.episode)
            self.greedy.write(self.greedy_csv)
        every = self.trainer.config.run.checkpoint_every
        if every and m.episode % every == 0:
            self.save()

    def save(self, with_replay: bool = False) -> None:
        """The checkpoint, with the replay memory if run.save_replay or with_replay."""
        save_checkpoint(self.trainer.state_dict(with_replay or self.trainer.config.run.save_replay), self.checkpoint)

    def close_scalars(self) -> None:
        if self.scalars is not None:
            self.scalars.close()
            self.scalars = None

    def close(self, with_replay: bool = False) -> None:
        """The final checkpoint (with_replay: with the replay memory, for a run that another process goes on with);
        the wall time adds up over every call (a paused run is resumed by calling again)."""
        self.close_scalars()
        self.save(with_replay)
        self.trainer.wall_time += time.monotonic() - self.started


def train(
    trainer: Trainer,
    out_dir: Path,
    resume: bool = False,
    on_episode: Callable[[EpisodeMetrics], None] | None = None,
    init_from: Path | None = None,
    greedy: GreedyEvaluation | None = None,
) -> list[EpisodeMetrics]:
    """Train to config.run.episodes; checkpoint every N episodes, at the end and when a stop is requested (RunFiles
    says what else is written)."""
    files = RunFiles(trainer, out_dir, resume, init_from, greedy)
    files.open()
    try:
        while not files.finished:
            began = time.monotonic()
            m = trainer.run_episode()
            if m is None:  # stop requested: the unfinished episode is dropped, what it learned is kept
                break
            files.record(m, time.monotonic() - began)
            if on_episode:
                on_episode(m)
            if trainer.stop_requested or trainer.pause_requested:
                break
    finally:
        files.close_scalars()
    files.close()
    return trainer.metrics
