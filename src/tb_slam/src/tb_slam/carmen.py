"""CARMEN log files (the Radish / Freiburg SLAM benchmark format): FLASER lines with ranges and odometry."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class CarmenError(ValueError):
    """A log line that cannot be read; the message names the file and line."""


@dataclass(frozen=True)
class CarmenLog:
    ranges: np.ndarray  # (scans, beams) metres
    odometry: np.ndarray  # (scans, 3) raw odometry x, y, theta
    timestamps: np.ndarray  # (scans,) ipc timestamps, the ones `.relations` files refer to
    angle_min: float
    angle_increment: float
    source: str


def read_carmen(path: str | Path, fov: float = math.pi) -> CarmenLog:
    """FLASER num r_1..r_num x y theta odom_x odom_y odom_theta ipc_timestamp ipc_host logger_timestamp.

    The format does not state the beams' span: the SICK convention (num beams spread evenly over `fov`, centred
    on the robot's heading) is assumed. Other message types (PARAM, ODOM, ...) are skipped."""
    path = Path(path)
    ranges, odometry, stamps = [], [], []
    count = None
    try:
        text = path.read_text()
    except OSError as exc:
        raise CarmenError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise CarmenError(f"{path}: not a text log (byte {exc.start} is not UTF-8)") from None
    for n, line in enumerate(text.splitlines(), 1):
        parts = line.split()
        if not parts or parts[0] != "FLASER":
            continue
        try:
            num = int(parts[1])
            values = [float(v) for v in parts[2 : 2 + num + 6]]
            stamp = float(parts[2 + num + 6])
        except (IndexError, ValueError):
            raise CarmenError(
                f"{path}:{n}: malformed FLASER line (expected num, num ranges, 6 pose values, timestamps)"
            ) from None
        if len(values) != num + 6:
            raise CarmenError(f"{path}:{n}: FLASER says {num} ranges but the line is too short")
        if count is not None and num != count:
            raise CarmenError(f"{path}:{n}: {num} ranges where earlier lines had {count}")
        count = num
        ranges.append(values[:num])
        odometry.append(values[num + 3 : num + 6])
        stamps.append(stamp)
    if not ranges:
        raise CarmenError(f"{path}: no FLASER lines")
    assert count is not None  # every FLASER line sets it, and there was one
    increment = fov / (count - 1) if count > 1 else 0.0
    return CarmenLog(np.array(ranges), np.array(odometry), np.array(stamps), -fov / 2.0, increment, str(path))
