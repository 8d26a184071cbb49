"""When training must pause for the battery: below `low` volts (averaged over `window` seconds, as the OpenCR
firmware averages its own reading, so a sag under load is not a flat battery) it pauses, at `resume` volts (a
charged or swapped battery) it resumes. The firmware cuts the motors below 11.0 V (turtlebot3_core's voltage check)
with the robot wherever it is; pausing first leaves time to checkpoint and stop."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field


@dataclass
class BatteryGuard:
    low: float = 11.2  # V
    resume: float = 11.6  # V
    window: float = 2.0  # s
    readings: deque = field(default_factory=deque, init=False)  # (t, volts) within the window
    paused: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        if not (0.0 < self.low < self.resume):
            raise ValueError(f"battery: expected 0 < low < resume (V), got low={self.low}, resume={self.resume}")

    @property
    def voltage(self) -> float:
        """The mean over the window (NaN before the first reading)."""
        return sum(v for _, v in self.readings) / len(self.readings) if self.readings else math.nan

    def update(self, volts: float, t: float) -> str | None:
        """One reading at time t (s). Returns "pause" or "resume" when that changes, else None. A non-finite
        reading is refused (ValueError) and changes nothing."""
        if not math.isfinite(volts):
            raise ValueError(f"voltage: expected a finite number (V), got {volts}")
        self.readings.append((t, volts))
        while self.readings and self.readings[0][0] < t - self.window:
            self.readings.popleft()
        if not self.paused and self.voltage < self.low:
            self.paused = True
            return "pause"
        if self.paused and self.voltage >= self.resume:
            self.paused = False
            return "resume"
        return None
