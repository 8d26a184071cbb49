"""Which of the DQN's actions a step is credited to when the DWA arbiter drove it (learner.assisted_replay).

The credited action is what the step's reward is scored for, what the violation counter sees and what replay
stores, so a transition pairs an action with the reward and next state of the step that actually ran."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from tb_dql_agent.actions import ANGULAR, LINEAR, N_ACTIONS
from tb_dql_agent.config import ASSISTED_REPLAY, LearnerConfig


def matching_action(executed: tuple[float, float] | None, tol_v: float, tol_w: float) -> int | None:
    """The action whose command (LINEAR, ANGULAR[k]) is within (tol_v, tol_w) of the executed (v, w), the nearest
    turn rate if several are; None when none is: a reverse, a turn in place, a stop (None: the robot was held)."""
    if executed is None:
        return None
    v, w = executed
    if not (math.isfinite(v) and math.isfinite(w)) or abs(v - LINEAR) > tol_v:
        return None
    k = min(range(N_ACTIONS), key=lambda i: abs(w - ANGULAR[i]))
    return k if abs(w - ANGULAR[k]) <= tol_w else None


@dataclass(frozen=True)
class AssistedCredit:
    """learner.assisted_replay: `executed` credits the action the DWA's command matches (none: the step is not
    stored), `skip` credits none, `dqn` the DQN's own choice as if it had run (docs/method.md)."""

    mode: str = "executed"
    tol_v: float = 0.05
    tol_w: float = 0.25

    def __post_init__(self) -> None:
        if self.mode not in ASSISTED_REPLAY:
            raise ValueError(f"assisted_replay: expected one of {ASSISTED_REPLAY}, got {self.mode!r}")
        if not (self.tol_v >= 0 and self.tol_w >= 0):
            raise ValueError(f"assisted tolerances: expected >= 0, got tol_v={self.tol_v}, tol_w={self.tol_w}")

    @classmethod
    def from_config(cls, config: LearnerConfig) -> AssistedCredit:
        return cls(config.assisted_replay, config.assisted_tolerance_v, config.assisted_tolerance_w)

    def action(self, chosen: int, assisted: bool, executed: tuple[float, float] | None) -> int | None:
        """The action credited with a step the DQN chose `chosen` for; None: no action is (nothing is stored)."""
        if not assisted or self.mode == "dqn":
            return chosen
        if self.mode == "skip":
            return None
        return matching_action(executed, self.tol_v, self.tol_w)


class Replay(Protocol):
    def add(self, obs, action, reward, next_obs, terminal, continues) -> None: ...


class TakeoverPenalty:
    """What a takeover costs the DQN's step after which the DWA took over: `penalty` off its reward
    (learner.takeover_penalty, an intervention cost), and with `terminal_reward` (learner.takeover_terminal) the step
    stored as a collision: that reward and no bootstrapping, as SAILR (Wagener et al., ICML 2021) gives the learner an
    intervention, while the episode goes on under the DWA (docs/method.md). Only the next step says whether the DWA
    took over, so with either each transition is stored one step late; with neither (the paper) it is stored at once,
    as before."""

    def __init__(self, penalty: float, replay: Replay, terminal_reward: float | None = None):
        if not (math.isfinite(penalty) and penalty >= 0):
            raise ValueError(f"takeover_penalty: expected a finite number >= 0, got {penalty}")
        if terminal_reward is not None and not math.isfinite(terminal_reward):
            raise ValueError(f"takeover_terminal: the collision reward must be finite, got {terminal_reward}")
        self.penalty, self.replay, self.terminal_reward = penalty, replay, terminal_reward
        self.holds = penalty != 0.0 or terminal_reward is not None
        self._held: list | None = None

    def store(self, *transition) -> None:
        """The replay buffer's add(obs, action, reward, next_obs, terminal, continues), held a step if a takeover
        costs anything."""
        if not self.holds:
            self.replay.add(*transition)
            return
        self.flush()
        self._held = list(transition)

    def taken_over(self) -> float:
        """The step that just ran was the DWA's first: the held transition (the DQN's step into the takeover
        distance) pays for it. Returns what was taken off its reward."""
        if self._held is None or not self.holds:
            return 0.0
        before = self._held[2]
        if self.terminal_reward is not None:
            self._held[2], self._held[4] = self.terminal_reward, True
        self._held[2] -= self.penalty
        return before - self._held[2]

    def label(self, obs, action: int, reward: float, continues: bool) -> None:
        """A transition that did not run (a blocked action's collision, shield.py), terminal, from the observation
        the step's own transition starts from: stored now, after the held one, so that the chain of shared
        observations stays in order; the step's transition may continue from it."""
        self.flush()
        self.replay.add(obs, action, reward, obs, True, continues)

    def flush(self) -> None:
        if self._held is not None:
            self.replay.add(*self._held)
            self._held = None
