"""ε-greedy exploration schedules (paper §2.2-2.4, §3.3) behind one interface, and the circling-in-place counter."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Protocol

from tb_dql_agent.actions import LEFT, RIGHT


class ViolationCounter:
    """Counts a violation at each step at which the last `window` actions were all left or all right turns, or
    (`per_streak`) once per streak, at the step it reaches `window`."""

    def __init__(self, window: int = 7, per_streak: bool = False):
        self.window, self.per_streak = window, per_streak
        self.streak = 0
        self.side = 0  # +1 left, -1 right, 0 neither

    def reset(self) -> None:
        self.streak, self.side = 0, 0

    def step(self, action: int | None) -> bool:
        """None (a step no action is credited with) breaks a streak as going straight does."""
        side = 0 if action is None else 1 if action in LEFT else -1 if action in RIGHT else 0
        self.streak = self.streak + 1 if side != 0 and side == self.side else (1 if side != 0 else 0)
        self.side = side
        return self.streak == self.window if self.per_streak else self.streak >= self.window


class GoalRate:
    """The goal rate the dynamic rule reads after each episode: goals reached ÷ goals assigned, over the whole run
    (`cumulative`), this episode alone (`episode`) or the last `window` episodes (`window`)."""

    def __init__(self, reading: str = "cumulative", window: int = 50):
        if reading not in ("cumulative", "episode", "window") or window < 1:
            raise ValueError(f"goal rate: reading {reading!r} with window {window}")
        self.reading = reading
        self.recent: deque[tuple[int, int]] = deque(maxlen=window if reading == "window" else 1)

    def update(self, goals: int, assigned: int, total_goals: int, total_assigned: int) -> float:
        """The reading after an episode with `goals` of `assigned`; totals include it."""
        if self.reading == "cumulative":
            return total_goals / total_assigned
        self.recent.append((goals, assigned))
        return sum(g for g, _ in self.recent) / sum(a for _, a in self.recent)

    def restore(self, episodes: list[tuple[int, int]]) -> None:
        """Continue after these episodes' (goals, assigned), oldest first (a resumed run's metrics)."""
        self.recent.clear()
        self.recent.extend(episodes)  # the deque keeps the last `window`


@dataclass(frozen=True)
class EpisodeSummary:
    """What an exploration method may look at when an episode ends."""

    goal_rate: float
    goal_rate_trend: float
    violations: int


class Exploration(Protocol):
    epsilon: float

    def shape_reward(self, reward: float, violated: bool) -> float: ...

    def end_episode(self, summary: EpisodeSummary) -> str: ...

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...


class StaticDecay:
    """Traditional DQL: ε ← max(ε_min, decay · ε) after every episode."""

    name = "static"

    def __init__(self, epsilon: float = 1.0, epsilon_min: float = 0.05, decay: float = 0.99):
        self.epsilon, self.epsilon_min, self.decay = epsilon, epsilon_min, decay

    def shape_reward(self, reward: float, violated: bool) -> float:
        return reward

    def end_episode(self, summary: EpisodeSummary) -> str:
        self.epsilon = max(self.epsilon_min, self.epsilon * self.decay)
        return "decay"

    def state_dict(self) -> dict:
        return {"epsilon": self.epsilon}

    def load_state_dict(self, state: dict) -> None:
        self.epsilon = float(state["epsilon"])


class ScenarioBased(StaticDecay):
    """Scenario-Based DRL (eq. 4): static decay, and r̃ = α·r − Δ on every step whose action is not permitted."""

    name = "scenario"

    def __init__(self, alpha: float = 1.0, penalty: float = 4.5, **kwargs: float):
        super().__init__(**kwargs)
        self.alpha, self.penalty = alpha, penalty

    def shape_reward(self, reward: float, violated: bool) -> float:
        return self.alpha * reward - self.penalty if violated else reward


class DynamicEpsilon(StaticDecay):
    """Dynamic Epsilon Adjustment, §3.3 and Fig. 3(a), applied at the end of each episode."""

    name = "dynamic"

    def __init__(
        self,
        goal_rate_threshold: float = 0.5,
        max_violations: int = 10,
        rate: float = 0.01,
        subtractive: bool = False,
        **kwargs: float,
    ):
        super().__init__(**kwargs)
        self.goal_rate_threshold, self.max_violations, self.rate = goal_rate_threshold, max_violations, rate
        self.subtractive = subtractive  # ε ∓ rate instead of ε × (1 ∓ rate)

    def end_episode(self, summary: EpisodeSummary) -> str:
        if summary.goal_rate <= self.goal_rate_threshold:
            decision = "decay"
        elif summary.goal_rate_trend < 0 and summary.violations <= self.max_violations:
            decision = "decay"
        elif summary.violations > self.max_violations:
            decision = "raise"
        else:
            decision = "keep"
        if decision == "decay":
            self.epsilon = self.epsilon - self.rate if self.subtractive else self.epsilon * (1.0 - self.rate)
        elif decision == "raise":
            if self.epsilon >= 1.0:
                self.epsilon = 1.0
            else:
                self.epsilon = self.epsilon + self.rate if self.subtractive else self.epsilon * (1.0 + self.rate)
        self.epsilon = max(self.epsilon_min, self.epsilon)
        return decision
