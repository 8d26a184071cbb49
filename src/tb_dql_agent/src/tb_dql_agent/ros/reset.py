"""How an episode is reset: the simulator's reset service, driving home through the arbiter's action (the service,
if there is one, the fallback when the drive fails), or not at all (stop and go on from where the robot is).

Each strategy returns the stamp that the next episode's first scan must be newer than: the observation the
episode starts from must come after the reset, not be the latched or in-flight one from before it. The service
proxy and the action client are handed in, so the strategies run in a test against fakes."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Protocol

import rospy

from tb_dql_agent.env import EpisodeInterruptedError
from tb_dql_agent.ros.sync import StreamSync


class ServiceProxy(Protocol):
    def __call__(self) -> object: ...

    def wait_for_service(self, timeout: float) -> None: ...


class DriveHomeClient(Protocol):
    """The drive_home action as the strategy uses it (tb_dql_agent.ros.graph wraps actionlib's client)."""

    def server_up(self) -> bool: ...

    def wait_for_server(self, timeout: float) -> bool: ...

    def send(self, x: float, y: float) -> None: ...

    def done(self) -> bool: ...

    def cancel(self) -> None: ...

    def result(self) -> object | None: ...  # DriveHomeResult: success, outcome


class Reset:
    def wait_ready(self, timeout: float) -> None:
        pass

    def __call__(self, streams: StreamSync, still: Callable[[], None]) -> rospy.Time:
        """Reset; `still` sends one stop command (a step that does not move the robot)."""
        raise NotImplementedError

    def report(self) -> dict | None:
        """What the run's record keeps of the resets (resets.json), if anything."""
        return None


class NoReset(Reset):
    def __call__(self, streams: StreamSync, still: Callable[[], None]) -> rospy.Time:
        stamp = streams.latest_stamp()
        still()
        return stamp


class ServiceReset(Reset):
    def __init__(self, proxy: ServiceProxy, name: str):
        self.proxy, self.name = proxy, name

    def wait_ready(self, timeout: float) -> None:
        try:
            self.proxy.wait_for_service(timeout)
        except rospy.ROSException:
            raise RuntimeError(f"~reset_service {self.name} did not come up within {timeout:.0f} s") from None

    def call(self) -> None:
        try:
            self.proxy()
        except (rospy.ServiceException, rospy.ROSException) as exc:  # the simulator restarting
            raise EpisodeInterruptedError(f"{self.name}: {exc}") from None

    def __call__(self, streams: StreamSync, still: Callable[[], None]) -> rospy.Time:
        stamp = streams.latest_stamp()
        self.call()
        return stamp


def describe_failure(result) -> str:
    """A failed drive_home result as the log line reads it: outcome, start pose, what was left, what drove."""
    if result is None:
        return "no result"
    start = result.start
    return (
        f"{result.outcome} from ({start.x:.2f}, {start.y:.2f}, {start.theta:.2f} rad), "
        f"{result.distance:.2f} m left, controller {result.controller or 'unknown'}"
    )


class DriveHomeReset(Reset):
    def __init__(
        self,
        client: DriveHomeClient,
        home: tuple[float, float],
        fallback: ServiceReset | None = None,
        server_wait: float = 5.0,
        drive_timeout: float = 600.0,
        result_wait: float = 1.0,
    ):
        self.client, self.home, self.fallback = client, home, fallback
        self.server_wait = server_wait  # wall s for an arbiter that is (re)starting
        self.drive_timeout = drive_timeout  # wall s: the action bounds itself in sim time
        self.result_wait = result_wait  # the status can report the end before the result message has arrived
        self.resets = 0
        self.failures = 0
        self.last_result: object | None = None  # the last drive's DriveHomeResult, if one came

    def wait_ready(self, timeout: float) -> None:
        if not self.client.wait_for_server(timeout):
            raise RuntimeError("~reset is 'drive' but no drive_home action server answered (is dwa_arbiter running?)")

    def __call__(self, streams: StreamSync, still: Callable[[], None]) -> rospy.Time:
        driven = self.drive()
        # The drive's closing stop is answered by the scan after its last decision's: the episode starts from there.
        # Without a result (the arbiter died), once scans stop coming.
        last = self.last_result.last_scan if self.last_result is not None else None
        stamp = streams.settle(after=last)
        if driven or self.fallback is None:
            still()  # one still step: the observation the next episode starts from
        else:
            self.fallback.call()
        return stamp

    def drive(self) -> bool:
        """Drive home; False (counted, warned) if the arbiter is absent, fails, or dies with the goal."""
        client = self.client
        self.resets += 1
        self.last_result = None
        up_by = time.monotonic() + self.server_wait
        while not client.server_up() and time.monotonic() < up_by and not rospy.is_shutdown():
            threading.Event().wait(0.05)
        if not client.server_up():
            self.failures += 1
            rospy.logwarn("drive home: no drive_home action server (is dwa_arbiter running?)")
            return False
        client.send(*self.home)
        deadline = time.monotonic() + self.drive_timeout
        while not client.done() and time.monotonic() < deadline and not rospy.is_shutdown():
            if not client.server_up():  # the arbiter died with the goal: no result will come
                break
            threading.Event().wait(0.01)
        if not client.done():
            client.cancel()  # or the arbiter keeps ignoring the DQN
            threading.Event().wait(0.5)
        result = client.result()
        for _ in range(round(self.result_wait / 0.05)):
            if result is not None:
                break
            threading.Event().wait(0.05)
            result = client.result()
        self.last_result = result
        if result is not None and result.success:
            return True
        self.failures += 1
        rospy.logwarn(
            f"drive home failed ({describe_failure(result)}); " + ("teleporting" if self.fallback else "starting here")
        )
        return False

    def report(self) -> dict | None:
        if not self.resets:
            return None
        return {"drive_home": self.resets, "failed": self.failures, "fallback": self.fallback is not None}
