"""The agent's input streams put together by stamp: each scan with the odometry, the contact state and the arbiter's
decision of its instant. Messages come in through the `on_*` methods from any thread (the subscribers call them);
the control loop waits here for the observation after its command. No subscriptions: the messages are handed in,
so the timing rules are tested with messages built in the test."""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from tb_common.ros.clock import stamp_order
from tb_common.stamps import Order
from tb_dql_agent.beams import BeamResampler, layout_problem
from tb_dql_agent.env import EpisodeInterruptedError
from tb_msgs.msg import ArbiterState, Collision

ODOM_KEPT = 21  # odometry runs faster than the scan on a robot: enough to cover one scan period
STAMPED_KEPT = 100  # contacts by stamp, and decisions, oldest dropped first


@dataclass(frozen=True)
class Observation:
    ranges: np.ndarray
    odom: Odometry  # the first odometry at or after the scan's stamp (the latest if none came in time)
    collided: bool
    stamp: rospy.Time
    paired: bool  # False: the odometry or contact of the scan's instant did not come within pair_timeout


class StreamSync:
    def __init__(
        self, beams: int, contacts: bool, arbiter: bool, step_timeout: float = 10.0, pair_timeout: float = 1.0
    ):
        self.beams, self.use_contacts, self.use_arbiter = beams, contacts, arbiter
        self.resample = BeamResampler(beams)  # any LiDAR's layout (an LDS-02's changes every scan) onto the state's
        self.step_timeout, self.pair_timeout = step_timeout, pair_timeout
        self.decision_timeout = 1.0
        self.cond = threading.Condition()
        self.scan: LaserScan | None = None
        self.odom: list[Odometry] = []
        self.contacts: dict[int, bool] = {}
        self.decisions_received = 0  # how many came so far, and the latest in the order they came:
        self.decisions: list[tuple[int, int, ArbiterState]] = []  # (number, stamp ns, decision)
        self.time_jumped = False
        self.last_stamp = rospy.Time(0)  # the scan of the last observation handed out

    # --- input, from the subscribers' threads --------------------------------------------------------------------
    def on_scan(self, msg: LaserScan, now: rospy.Time) -> Order | None:
        """Take a scan unless it is late or from a clock that is gone; None: a layout no state can be made of (no
        ranges, a zero or non-finite angle increment), dropped. A scan from a clock that went back interrupts the
        episode waiting for it."""
        if layout_problem(len(msg.ranges), msg.angle_min, msg.angle_increment):
            return None
        with self.cond:
            arrival = stamp_order(msg.header.stamp, None if self.scan is None else self.scan.header.stamp, now)
            if arrival in (Order.AHEAD, Order.LATE):
                return arrival
            if arrival is Order.CLOCK_BACK:
                self.time_jumped = True
                # what is dated after this scan came from the old clock
                t = msg.header.stamp
                self.odom = [o for o in self.odom if o.header.stamp <= t]
                self.contacts = {k: v for k, v in self.contacts.items() if k <= t.to_nsec()}
                self.decisions = [d for d in self.decisions if d[1] <= t.to_nsec()]
            self.scan = msg
            self.cond.notify_all()
            return arrival

    def on_odom(self, msg: Odometry) -> bool:
        """False: a non-finite pose, dropped."""
        p = msg.pose.pose
        if not all(math.isfinite(v) for v in (p.position.x, p.position.y, p.orientation.z, p.orientation.w)):
            return False
        with self.cond:
            self.odom = [*self.odom[-(ODOM_KEPT - 1) :], msg]
            self.cond.notify_all()
        return True

    def on_contact(self, msg: Collision) -> None:
        with self.cond:
            _keep(self.contacts, msg.header.stamp.to_nsec(), msg.collided)
            self.cond.notify_all()

    def on_decision(self, msg: ArbiterState) -> None:
        with self.cond:
            self.decisions_received += 1
            self.decisions = [
                *self.decisions[-(STAMPED_KEPT - 1) :],
                (self.decisions_received, msg.header.stamp.to_nsec(), msg),
            ]
            self.cond.notify_all()

    # --- what the control loop waits for -------------------------------------------------------------------------
    def wait_ready(self, timeout: float) -> Odometry:
        """The latest odometry once a scan and odometry have come."""
        with self.cond:
            if not self.cond.wait_for(lambda: self.scan is not None and self.odom, timeout):
                raise RuntimeError(f"no /scan and /odom within {timeout:.0f} s: is the robot or simulator running?")
            return self.odom[-1]

    def observation_after(self, stamp: rospy.Time, after_step: bool = True) -> Observation:
        """The first scan newer than `stamp`, with the odometry (and, after a step, the contact state) of its
        instant. Raises EpisodeInterruptedError when no scan comes within step_timeout (wall) or the clock went
        back."""

        def scan_ready() -> bool:
            return self.time_jumped or (self.scan is not None and self.scan.header.stamp > stamp)

        with self.cond:
            if not self.cond.wait_for(scan_ready, self.step_timeout):
                raise EpisodeInterruptedError(
                    f"no new /scan within {self.step_timeout} s (wall): is the simulator (or the arbiter) running?"
                )
            if self.time_jumped:
                self.time_jumped = False
                self.last_stamp = rospy.Time(0)
                raise EpisodeInterruptedError("/scan went back in time")
            scan = self.scan
            t = scan.header.stamp
            want_contact = self.use_contacts and after_step

            def paired() -> bool:
                odom_ok = any(o.header.stamp >= t for o in self.odom)
                return odom_ok and (not want_contact or t.to_nsec() in self.contacts)

            # In lockstep odom and contact carry the scan's stamp; on a robot odom runs faster than the scan.
            ok = self.cond.wait_for(paired, self.pair_timeout)
            if not self.odom:
                raise EpisodeInterruptedError(f"no /odom for the scan at {t.to_sec():.2f}")
            odom = next((o for o in self.odom if o.header.stamp >= t), self.odom[-1])
            collided = self.contacts.get(t.to_nsec(), False)
        self.last_stamp = t
        ranges = self.resample(np.asarray(scan.ranges, dtype=np.float32), scan.angle_min, scan.angle_increment)
        return Observation(ranges, odom, collided, t, ok)

    def decision(self, stamp: rospy.Time, after: int) -> ArbiterState | None:
        """The arbiter's decision on the command sent after the scan stamped `stamp`, when decisions_received was
        `after`; None if none came within decision_timeout. The arbiter answers each command once, stamped with the
        scan it decided on: in lockstep the agent's, on a robot its own latest, which may be newer or older than the
        agent's (separate connections), and an older decision with that stamp answered the command before. So: of
        those that came since, the one stamped `stamp`, else the first."""
        key = stamp.to_nsec()

        def answer() -> ArbiterState | None:
            since = [(k, m) for n, k, m in self.decisions if n > after]
            exact = [m for k, m in since if k == key]
            return exact[0] if exact else since[0][1] if since else None

        with self.cond:
            self.cond.wait_for(lambda: answer() is not None, self.decision_timeout)
            return answer()

    def latest_stamp(self) -> rospy.Time:
        with self.cond:
            return max(self.last_stamp, self.scan.header.stamp)

    def settle(self, quiet: float = 0.05, limit: float = 1.0, after: rospy.Time | None = None) -> rospy.Time:
        """The latest stamp once a scan stamped after `after` has come (up to `limit` wall s; in lockstep it is the
        simulator's answer to the last command), or without `after` (or a zero one) once no scan has arrived for
        `quiet` wall s: a drive's last scans are in flight, and under load one can take longer than `quiet`."""
        if after is not None and not after.is_zero():
            with self.cond:
                self.cond.wait_for(lambda: self.scan is not None and self.scan.header.stamp > after, timeout=limit)
            return self.latest_stamp()
        for _ in range(round(limit / quiet)):
            with self.cond:
                before = self.scan.header.stamp
            threading.Event().wait(quiet)
            with self.cond:
                if self.scan.header.stamp == before:
                    break
        return self.latest_stamp()


def _keep(table: dict, key: int, value: object) -> None:
    table[key] = value
    if len(table) > STAMPED_KEPT:
        table.pop(next(iter(table)))
