"""The paper's five actions (§3.1): always 0.15 m/s forward, turning left fast/slow, straight, right slow/fast."""

from __future__ import annotations

LINEAR = 0.15
ANGULAR = (1.5, 0.75, 0.0, -0.75, -1.5)  # index 0..4 = the paper's actions 1..5 (REP 103: positive = left)
N_ACTIONS = len(ANGULAR)
LEFT = frozenset(i for i, w in enumerate(ANGULAR) if w > 0)
RIGHT = frozenset(i for i, w in enumerate(ANGULAR) if w < 0)


def command(action: int) -> tuple[float, float]:
    return LINEAR, ANGULAR[action]
