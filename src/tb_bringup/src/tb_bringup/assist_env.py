"""`AssistEnv`: the training loop's Env with the DWA arbiter in the loop, in-process: the tb_stage_sim core, a pose
source and tb_dwa_core (through its bindings), stepped exactly as the lockstep graph of assist.launch steps them
(stage_sim + map + dwa_arbiter + dql_agent with reset:=drive), so both give the same per-episode numbers.

Per step, as dwa_arbiter's command callback: the takeover rule sees the scan the DQN's action answered (the one before
the step), the controller gets the pose at that scan (odometry through its quaternion, composed with the latest
map -> odom), the velocity of the same odometry and that scan's stamp as time, and steers for the goal (in the map
frame) or, before the first goal, a point 1 m ahead. Per reset, as the drive_home action and the agent's
DriveHomeReset: one stop step, then one judged command per scan until DriveHome.judge ends it, one more stop; on
success one still step through the arbiter, otherwise the simulator's reset (a teleport) is the fallback."""

from __future__ import annotations

import logging
import math
from dataclasses import asdict, dataclass, field
from typing import Protocol

import numpy as np

import tb_dwa_assist as dwa
from tb_bringup.sim_env import yaw_through_quaternion
from tb_common.config import merge, read_yaml
from tb_common.paths import share
from tb_common.se2 import Pose, compose, inverse
from tb_dql_agent.actions import command
from tb_dql_agent.env import StepResult
from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_slam.grid import cells_from_grid
from tb_slam.mapio import SavedMap
from tb_stage_sim.config import SimConfig
from tb_stage_sim.raster import rasterize
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import World

log = logging.getLogger(__name__)


def arbiter_params(takeover_distance: float | None = None, overrides: dict | None = None) -> dwa.ArbiterParams:
    """config/dwa.yaml (what arbiter.launch loads), with the launch's takeover_distance and any overrides over it."""
    data = merge(read_yaml(share("tb_dwa_assist", "config", "dwa.yaml")) or {}, overrides)
    if takeover_distance is not None:
        data["takeover_distance"] = float(takeover_distance)
    return dwa.ArbiterParams.from_dict(data)


def ros_seconds(time_ns: int) -> float:
    """ros::Time::toSec() of a stamp in integer nanoseconds (seconds and nanoseconds converted separately)."""
    sec, nsec = divmod(time_ns, 1_000_000_000)
    return float(sec) + 1e-9 * float(nsec)


def scan_layout(lidar) -> tuple[float, float, float, float]:
    """(angle_min, angle_increment, range_min, range_max) as a sensor_msgs/LaserScan carries them: float32. The
    nodes read these, and a beam's angle off by the rounding (3e-8 rad at the last beam) moves a return across a
    1 cm cell now and then: graph and in-process runs used to part there."""
    angle_min, angle_increment, range_min, range_max = (
        float(np.float32(x)) for x in (lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)
    )
    return angle_min, angle_increment, range_min, range_max


def wrap(a: float) -> float:
    """tb_dwa_assist::wrapAngle, operation for operation."""
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a < 0:
        a += 2.0 * math.pi
    return a - math.pi


def arbiter_compose(map_to_odom: Pose, odom: Pose) -> Pose:
    """dwa_arbiter's robotPose: both yaws through their tf quaternions, composed as the node does."""
    cx, cy, cyaw = map_to_odom[0], map_to_odom[1], yaw_through_quaternion(map_to_odom[2])
    bx, by, byaw = odom[0], odom[1], yaw_through_quaternion(odom[2])
    c, s = math.cos(cyaw), math.sin(cyaw)
    return cx + c * bx - s * by, cy + s * bx + c * by, wrap(cyaw + byaw)


class PoseSource(Protocol):
    """Where map -> odom comes from; the agent reads its pose in `agent_frame` (odom: /odom; map: /odom corrected)."""

    agent_frame: str
    map_to_odom: Pose

    def observe(self, ranges: np.ndarray, odom: Pose, time: float, truth: Pose) -> None: ...

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...


class GroundTruthPose:
    """world_map_server's static map -> odom at the spawn pose (publish_map_to_odom): with odometry that does not
    drift (noise none, gazebo) the map frame is the world frame. The agent reads /odom (assist.launch's
    map_source:=world)."""

    agent_frame = "odom"

    def __init__(self, world: World):
        self.map_to_odom: Pose = tuple(world.spawn)  # type: ignore[assignment]

    def observe(self, ranges: np.ndarray, odom: Pose, time: float, truth: Pose) -> None:
        pass

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass


class LocalizedPose:
    """tb_slam's filter localizing on a saved map from the spawn pose (slam_node mode:=localization), fed every scan
    with the odometry of its instant; map -> odom changes at its updates. The agent reads /odom corrected by it
    (map_source:=saved, pose_frame:=map)."""

    agent_frame = "map"

    def __init__(self, saved: SavedMap, config: SlamConfig, sim_config: SimConfig, spawn: Pose, seed: int = 0):
        lidar = sim_config.lidar
        self.layout = scan_layout(lidar)
        self.slam = GridSlam(
            config,
            sensor=(lidar.mount_x, lidar.mount_y, 0.0),
            seed=seed,
            static_map=(cells_from_grid(saved.grid), saved.spec),
            initial_pose=spawn,
            keep_trajectory=False,
        )
        self.map_to_odom: Pose = tuple(spawn)  # type: ignore[assignment]  # initial_pose held until the first update

    def observe(self, ranges: np.ndarray, odom: Pose, time: float, truth: Pose) -> None:
        if self.slam.process(odom, time, self.slam.beams(ranges, *self.layout)):
            self.map_to_odom = tuple(float(v) for v in self.slam.map_to_odom())  # type: ignore[assignment]

    def state_dict(self) -> dict:
        return {"slam": self.slam.state_dict(), "map_to_odom": list(self.map_to_odom)}

    def load_state_dict(self, state: dict) -> None:
        self.slam.load_state_dict(state["slam"])
        self.map_to_odom = tuple(float(v) for v in state["map_to_odom"])  # type: ignore[assignment]


class TruePose:
    """Perfect localization (in-process only): map -> odom such that odometry composed with it is the simulator's
    true pose at every scan. With a noise profile that drifts odometry, GroundTruthPose's static map -> odom is not
    ground truth; this is the bound that a localizer on a perfect map could reach. The agent reads the corrected pose
    (pose_frame:=map)."""

    agent_frame = "map"

    def __init__(self, world: World):
        self.map_to_odom: Pose = tuple(world.spawn)  # type: ignore[assignment]

    def observe(self, ranges: np.ndarray, odom: Pose, time: float, truth: Pose) -> None:
        self.map_to_odom = compose(truth, inverse(odom))

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass


@dataclass
class ResetRecord:
    """What the reset before an episode and the episode's own steps did (one per Env.reset)."""

    contacts: int = 0  # simulator contacts during the episode's steps
    drive_home_contacts: int = 0  # and during the drive home before it
    drive_home_attempts: int = 0
    drive_home_failures: int = 0
    drive_home_steps: int = 0
    teleports: int = 0  # the simulator's reset after a failed drive home
    failures: list[dict] = field(default_factory=list)  # each failed drive: start pose, outcome, controller


@dataclass(frozen=True)
class DriveHome:
    target: tuple[float, float] = (0.0, 0.0)  # the agent's ~home, map frame
    teleport_fallback: bool = True  # the simulator's reset service when the drive fails (reset_service set)


class AssistEnv:
    def __init__(
        self,
        world: World,
        sim_config: SimConfig,
        params: dwa.ArbiterParams,
        pose_source: PoseSource | None = None,
        map_grid: tuple[np.ndarray, float, tuple[float, float]] | None = None,
        seed: int = 0,
        home: DriveHome | None = None,
    ):
        """map_grid: (OccupancyGrid cells row = y, resolution, origin) for the DWA; default the world's raster
        (world_map_server)."""
        self.sim = Simulator(world, sim_config, seed=seed, start_time_ns=round(sim_config.control_period * 1e9))
        self.lidar = sim_config.lidar
        self.scan_layout = scan_layout(self.lidar)
        self.params, self.home = params, home or DriveHome()
        self.poses = pose_source or GroundTruthPose(world)
        self.arbiter = dwa.Arbitration(params)  # the node's decisions, with dwa.yaml's hand-back rule
        if map_grid is None:
            cells, origin = rasterize(world, 0.05)
            map_grid = (cells, 0.05, origin)
        cells, resolution, origin = map_grid
        self.arbiter.set_map(np.asarray(cells, dtype=np.int8), resolution, tuple(origin))
        self.beam_angles = self.sim.lidar.angles
        self.records: list[ResetRecord] = []
        self.sim_steps = 0  # simulator steps, drives home included
        self.ranges = self._observe()  # the node publishes a first observation at start-up

    # --- what the agent and the arbiter see -------------------------------------------------------------------
    def _observe(self) -> np.ndarray:
        self.ranges = self.sim.scan()
        p, t = self.sim.odom_pose, self.sim.pose
        self.poses.observe(self.ranges, (p.x, p.y, p.yaw), self.sim.time, (t.x, t.y, t.yaw))
        return self.ranges

    def _agent_pose(self) -> Pose:
        p = self.sim.odom_pose
        odom = (p.x, p.y, yaw_through_quaternion(p.yaw))
        if self.poses.agent_frame == "odom":
            return odom
        m = self.poses.map_to_odom
        return compose((m[0], m[1], yaw_through_quaternion(m[2])), odom)

    def _arbiter_pose(self) -> Pose:
        p = self.sim.odom_pose
        return arbiter_compose(self.poses.map_to_odom, (p.x, p.y, p.yaw))

    def _inputs(self) -> dict:
        """What the node's command callback hands the core: the pose at the scan, odometry's velocity, the scan and
        its stamp as the controller's time."""
        angle_min, angle_increment, range_min, range_max = self.scan_layout
        return {
            "pose": self._arbiter_pose(),
            "current": self.sim.velocity,
            "ranges": self.ranges,
            "angle_min": angle_min,
            "angle_increment": angle_increment,
            "range_min": range_min,
            "range_max": range_max,
            "now": ros_seconds(self.sim.time_ns),
        }

    def _drive(self, v: float, w: float) -> bool:
        """One simulator step and the observation after it; True on contact."""
        collided = self.sim.step(v, w).collided
        self.sim_steps += 1
        self._observe()
        return collided

    def _arbitrate(self, dqn: tuple[float, float]) -> tuple[float, float] | None:
        """dwa_arbiter's decision on the current scan: the DWA's command, or None when the DQN's goes through."""
        d = self.arbiter.decide(dqn=dqn, **self._inputs())
        return None if d["controller"] == "dqn" else (d["v"], d["w"])

    @property
    def dwa_steps(self) -> int:
        return self.arbiter.dwa_steps

    # --- Env --------------------------------------------------------------------------------------------------
    def step(self, action: int) -> StepResult:
        dqn = command(action)
        executed = self._arbitrate(dqn)
        collided = self._drive(*(executed or dqn))
        if collided and self.records:
            self.records[-1].contacts += 1
        if executed is None:
            return StepResult(self.ranges, self._agent_pose(), collided)
        return StepResult(self.ranges, self._agent_pose(), collided, True, executed)

    def reset(self) -> tuple[np.ndarray, Pose]:
        record = ResetRecord()
        self.records.append(record)
        record.drive_home_attempts += 1
        outcome, controller, start, steps, contacts = self._drive_home()
        record.drive_home_steps += steps
        record.drive_home_contacts += contacts
        if outcome == "reached":
            # The agent's still step goes through the arbiter like any command: near a wall the DWA takes it.
            executed = self._arbitrate((0.0, 0.0))
            record.drive_home_contacts += int(self._drive(*(executed or (0.0, 0.0))))
        else:
            record.drive_home_failures += 1
            record.failures.append({"start": list(start), "outcome": outcome, "controller": controller})
            if self.home.teleport_fallback:
                record.teleports += 1
                self.sim.reset()
                self.sim.time_ns += self.sim.period_ns  # the node's reset service moves time on one period
                self._observe()
        return self.ranges, self._agent_pose()

    def _drive_home(self) -> tuple[str, str, Pose, int, int]:
        """The drive_home action: (outcome, what drove its last command, start pose, steps, contacts)."""
        start_ns = self.sim.time_ns  # the goal arrives at the clock of the episode's last scan
        home = self.arbiter.start_drive_home(self.home.target)  # tolerance and timeout 0: the parameters'
        contacts = int(self._drive(0.0, 0.0))  # a stop, so the drive decides on a scan taken after the goal arrived
        steps = 1
        while True:
            elapsed = ros_seconds(self.sim.time_ns - start_ns)
            outcome, d = self.arbiter.drive_home_step(home, elapsed=elapsed, **self._inputs())
            contacts += self._drive(d["v"], d["w"])  # once it has ended, the action's stop
            steps += 1
            if outcome:
                if outcome != "reached":
                    log.warning("%s", home.failure_text(outcome))
                return outcome, home.controller, home.start, steps, contacts  # the pose is known at every step

    def set_goal(self, goal: tuple[float, float]) -> None:
        if self.poses.agent_frame == "odom":
            m = self.poses.map_to_odom
            goal = goal if m == (0.0, 0.0, 0.0) else compose(m, (goal[0], goal[1], 0.0))[:2]  # tf's identity is exact
        self.arbiter.set_goal((float(goal[0]), float(goal[1])))  # the node replans on every /goal

    def state_dict(self) -> dict:
        """Where the run stands between episodes (trainer checkpoints are taken there): the simulator with the robot
        where the episode left it, the localization, the arbiter's carry-over state and the reset records. Continued
        from it, a run gives the numbers of the uninterrupted one (the next drive home starts from that pose)."""
        return {
            "sim": self.sim.state_dict(),
            "pose": self.poses.state_dict(),
            "arbiter": self.arbiter.state(),
            "records": [asdict(r) for r in self.records],
            "sim_steps": self.sim_steps,
        }

    def load_state_dict(self, state: dict) -> None:
        missing = [k for k in ("sim", "pose", "arbiter", "records", "sim_steps") if k not in state]
        if missing:
            raise ValueError(f"AssistEnv state: missing {missing} (a checkpoint of another environment?)")
        self.sim.load_state_dict(state["sim"])
        self.poses.load_state_dict(state["pose"])
        self.arbiter.restore(state["arbiter"])
        self.records = [ResetRecord(**r) for r in state["records"]]
        self.sim_steps = int(state["sim_steps"])  # the next reset observes again (a scan here would draw noise)
