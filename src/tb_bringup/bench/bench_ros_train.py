#!/usr/bin/env python3
"""Training throughput through the ROS graph in lockstep: simulator node + agent node (learning every step)."""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PORT = 11498


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=12)
    args = parser.parse_args()
    out = Path(tempfile.mkdtemp(prefix="bench_ros_train_"))
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{PORT}")
    t0 = time.perf_counter()
    proc = subprocess.run(
        ["roslaunch", "-p", str(PORT), "tb_bringup", "train.launch", f"episodes:={args.episodes}", f"out:={out}"],
        env=env,
        capture_output=True,
        text=True,
        timeout=3600,
    )
    wall = time.perf_counter() - t0
    path = out / "metrics.csv"
    if not path.exists():
        print(proc.stdout[-2000:], proc.stderr[-2000:], file=sys.stderr)
        return 1
    with open(path) as f:
        rows = list(csv.DictReader(f))
    steps = int(rows[-1]["env_steps"])
    import re

    match = re.search(r"\((\d+) steps/s\)", proc.stdout)
    print(f"episodes={len(rows)} env_steps={steps} wall_s_including_startup={wall:.1f}")
    print(f"ros_train_steps_per_s={match.group(1) if match else 'nan'} with_startup={steps / wall:.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
