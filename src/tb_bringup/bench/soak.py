#!/usr/bin/env python3
"""Soak: the whole ROS graph (simulator, SLAM mapping, DWA arbiter, agent) in lockstep for 818 episodes or 2 hours,
whichever comes first, sampling training speed, each node's resident memory and how far the nodes lag the clock.

    python src/tb_dql_agent/bench/soak.py --out runs/soak [--hours 2] [--episodes 818] [--every 30]

Not part of `make test`. Writes OUT/soak.csv (one row per sample) and OUT/soak.png; the last line printed is
key=value figures. Memory growth is judged after a warm-up (the first 10 % of the run): the agent's replay memory
fills as it trains (its pages are mapped as they are written), so the agent's growth is also given net of the bytes
the replay filled meanwhile.
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

PORT = 11471
NODES = ["/stage_sim", "/slam", "/dwa_arbiter", "/dql_agent"]


def key(node: str) -> str:
    return "rss_mb" + node.replace("/", "_")


def rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


class Watch:
    """What the soak samples, fed by subscriptions to the graph under test."""

    def __init__(self) -> None:
        import rospy
        from nav_msgs.msg import MapMetaData
        from rosgraph_msgs.msg import Clock

        from tb_msgs.msg import ArbiterState, EpisodeMetrics

        self.lock = threading.Lock()
        self.clock = 0.0
        self.map_stamp = 0.0
        self.state_lag_max = 0.0  # sim s between the clock and the scan an arbiter decision answers, max per sample
        self.episode, self.env_steps = 0, 0
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=1)
        # the metadata, not the grid: the soak must not fall behind on 160 kB maps and then measure its own lag
        rospy.Subscriber("/map_metadata", MapMetaData, self.on_map, queue_size=1)
        rospy.Subscriber("/dwa/state", ArbiterState, self.on_state, queue_size=50)
        rospy.Subscriber("/dql/episode_metrics", EpisodeMetrics, self.on_metrics, queue_size=50)

    def on_clock(self, m) -> None:
        with self.lock:
            self.clock = m.clock.to_sec()

    def on_map(self, m) -> None:
        with self.lock:
            self.map_stamp = m.map_load_time.to_sec()  # slam_node dates a map by the scan it was updated with

    def on_state(self, m) -> None:
        with self.lock:
            self.state_lag_max = max(self.state_lag_max, self.clock - m.header.stamp.to_sec())

    def on_metrics(self, m) -> None:
        with self.lock:
            self.episode, self.env_steps = m.episode, m.env_steps

    def sample(self) -> dict[str, float]:
        with self.lock:
            row = {
                "sim_s": self.clock,
                "episodes": self.episode,
                "env_steps": self.env_steps,
                "map_lag_s": self.clock - self.map_stamp if self.map_stamp else float("nan"),
                "decision_lag_s": self.state_lag_max,
            }
            self.state_lag_max = 0.0
        return row


def replay_slot_bytes() -> float:
    from tb_dql_agent.config import default_config_path, load_config
    from tb_dql_agent.replay import ReplayBuffer

    config = load_config(default_config_path())
    return ReplayBuffer(2, config.task.beams + 4, config.learner.replay_dtype).nbytes / 2


def plot(rows: list[dict[str, float]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hours = [r["wall_s"] / 3600 for r in rows]
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    a.plot(hours, [r["steps_per_s"] for r in rows])
    a.set_ylabel("env steps/s")
    for name in NODES:
        b.plot(hours, [r[key(name)] for r in rows], label=name)
    agent = [r[key("/dql_agent")] - r["replay_mb"] for r in rows]
    b.plot(hours, agent, "--", color="grey", label="/dql_agent less the replay filled")
    b.set_ylabel("resident memory (MB)")
    b.legend()
    c.plot(hours, [r["map_lag_s"] for r in rows], label="/map behind the clock")
    c.plot(hours, [r["decision_lag_s"] for r in rows], label="arbiter decision behind the clock (max)")
    c.set_ylabel("sim s")
    c.set_xlabel("wall hours")
    c.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("runs/soak"))
    parser.add_argument("--hours", type=float, default=2.0)
    parser.add_argument("--episodes", type=int, default=818)
    parser.add_argument("--every", type=float, default=30.0, help="wall seconds between samples")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{PORT}"
    log = open(args.out / "launch.log", "w")  # open for the launch's lifetime
    launch = subprocess.Popen(
        [
            "roslaunch",
            "-p",
            str(PORT),
            "tb_dwa_assist",
            "assist.launch",
            "world:=maze_physical",
            "noise:=stress",
            "map_source:=slam",
            f"seed:={args.seed}",
            f"episodes:={args.episodes}",
            f"out:={args.out / 'run'}",
        ],
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    import rospy

    from tb_common.ros.graph import node_pid

    for _ in range(100):  # the master comes up with the launch
        if node_pid("/rosout") is not None:
            break
        time.sleep(0.2)
    rospy.init_node("soak", disable_signals=True)
    watch = Watch()
    slot = replay_slot_bytes()
    rows: list[dict[str, float]] = []
    started = time.monotonic()
    last_steps, last_wall = 0, 0.0
    csv_path = args.out / "soak.csv"
    try:
        while launch.poll() is None:
            time.sleep(args.every)
            wall = time.monotonic() - started
            row = {"wall_s": wall, **watch.sample()}
            row["steps_per_s"] = (row["env_steps"] - last_steps) / (wall - last_wall)
            last_steps, last_wall = row["env_steps"], wall
            row["replay_mb"] = (row["env_steps"] + row["episodes"]) * slot / 2**20
            for name in NODES:
                pid = node_pid(name)
                row[key(name)] = rss_mb(pid) if pid else float("nan")
            rows.append(row)
            with open(csv_path, "w", newline="") as f:
                writer = csv.DictWriter(f, fieldnames=list(row))
                writer.writeheader()
                writer.writerows(rows)
            print(
                f"{wall / 60:6.1f} min: episode {row['episodes']:.0f}, {row['steps_per_s']:.0f} steps/s, "
                + ", ".join(f"{n} {row[key(n)]:.0f} MB" for n in NODES),
                flush=True,
            )
            if wall > args.hours * 3600 or row["episodes"] >= args.episodes:
                break
    finally:
        if launch.poll() is None:
            launch.terminate()
            try:
                launch.wait(timeout=60)
            except subprocess.TimeoutExpired:
                launch.kill()
        log.close()
    if len(rows) < 3:
        print("soak: too few samples", file=sys.stderr)
        return 1
    plot(rows, args.out / "soak.png")
    warm = rows[max(1, len(rows) // 10)]
    # the last sample with every node up (the agent exits once its episodes are done)
    last = next(r for r in reversed(rows) if all(r[key(n)] == r[key(n)] for n in NODES))
    growth = {n: (last[key(n)] - warm[key(n)]) / warm[key(n)] for n in NODES}
    agent_key = key("/dql_agent")
    agent_net = (last[agent_key] - (last["replay_mb"] - warm["replay_mb"]) - warm[agent_key]) / warm[agent_key]
    speeds = [r["steps_per_s"] for r in rows[1:]]
    third = max(1, len(speeds) // 3)
    print(
        "soak: "
        + " ".join(f"{key(n).replace('rss_mb', 'rss_growth')}={g:.3f}" for n, g in growth.items())
        + f" rss_growth_dql_agent_net_of_replay={agent_net:.3f}"
    )
    print(
        f"soak_hours={last['wall_s'] / 3600:.2f} episodes={last['episodes']:.0f} env_steps={last['env_steps']:.0f} "
        f"steps_per_s_first_third={sum(speeds[:third]) / third:.1f} "
        f"steps_per_s_last_third={sum(speeds[-third:]) / third:.1f} "
        f"rss_growth_max={max(growth.values()):.3f} rss_growth_agent_net={agent_net:.3f} "
        f"map_lag_max_s={max(r['map_lag_s'] for r in rows[1:]):.1f} "
        f"decision_lag_max_s={max(r['decision_lag_s'] for r in rows[1:]):.2f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
