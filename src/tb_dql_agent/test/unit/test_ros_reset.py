"""The reset strategies against a fake service and a fake drive_home client: what each sends, the stamp the next
episode's first scan must be newer than, and the fallbacks."""

import threading

import pytest
import rospy
from geometry_msgs.msg import Pose2D
from ros_fakes import odom, scan, stamp

from tb_dql_agent.env import EpisodeInterruptedError
from tb_dql_agent.ros.reset import DriveHomeReset, NoReset, ServiceReset
from tb_dql_agent.ros.sync import StreamSync
from tb_msgs.msg import DriveHomeResult


class FakeService:
    def __init__(self, fails: bool = False, up: bool = True):
        self.calls, self.fails, self.up = 0, fails, up

    def __call__(self) -> object:
        self.calls += 1
        if self.fails:
            raise rospy.ServiceException("service [/stage_sim/reset] unavailable")
        return None

    def wait_for_service(self, timeout: float) -> None:
        if not self.up:
            raise rospy.ROSException(f"timeout exceeded while waiting for service {timeout}")


class FakeDrive:
    def __init__(self, up: bool = True, success: bool | None = True, outcome: str = "reached"):
        self.up, self.sent, self.cancelled = up, [], False
        self._result = None
        if success is not None:
            self._result = DriveHomeResult(
                success=success, outcome=outcome, distance=1.25, start=Pose2D(2.6, 1.9, -1.5708), controller="stuck"
            )

    def server_up(self) -> bool:
        return self.up

    def wait_for_server(self, timeout: float) -> bool:
        return self.up

    def send(self, x: float, y: float) -> None:
        self.sent.append((x, y))

    def done(self) -> bool:
        return self._result is not None

    def cancel(self) -> None:
        self.cancelled = True

    def result(self) -> object | None:
        return self._result


@pytest.fixture
def streams() -> StreamSync:
    s = StreamSync(360, False, False)
    s.on_odom(odom(3.0))
    s.on_scan(scan(3.0), stamp(3.0))
    s.observation_after(stamp(2.8))
    return s


def test_none_stops_and_waits_for_a_scan_after_the_latest(streams):
    still = []
    assert NoReset()(streams, lambda: still.append(1)) == stamp(3.0)
    assert still == [1]


def test_the_service_is_called_after_noting_the_latest_stamp(streams):
    service, still = FakeService(), []
    assert ServiceReset(service, "/stage_sim/reset")(streams, lambda: still.append(1)) == stamp(3.0)
    assert service.calls == 1 and still == []


def test_a_failing_service_interrupts_the_episode(streams):
    with pytest.raises(EpisodeInterruptedError, match="/stage_sim/reset: service"):
        ServiceReset(FakeService(fails=True), "/stage_sim/reset")(streams, lambda: None)


def test_a_service_that_never_comes_up_is_one_error_naming_it():
    with pytest.raises(RuntimeError, match="~reset_service /stage_sim/reset did not come up"):
        ServiceReset(FakeService(up=False), "/stage_sim/reset").wait_ready(0.1)


def test_drive_home_drives_to_home_then_takes_one_still_step(streams):
    drive, service, still = FakeDrive(), FakeService(), []
    reset = DriveHomeReset(drive, (0.5, -0.5), ServiceReset(service, "/stage_sim/reset"))
    assert reset(streams, lambda: still.append(1)) == stamp(3.0)
    assert drive.sent == [(0.5, -0.5)] and still == [1] and service.calls == 0
    assert reset.report() == {"drive_home": 1, "failed": 0, "fallback": True}


def test_a_failed_drive_falls_back_to_the_service(streams):
    drive, service, still = FakeDrive(success=False, outcome="no_path"), FakeService(), []
    reset = DriveHomeReset(drive, (0.0, 0.0), ServiceReset(service, "/stage_sim/reset"))
    reset(streams, lambda: still.append(1))
    assert service.calls == 1 and still == []
    assert reset.report() == {"drive_home": 1, "failed": 1, "fallback": True}


def test_a_failed_drive_is_logged_with_where_it_started_and_what_drove(streams, monkeypatch):
    warned = []
    monkeypatch.setattr(rospy, "logwarn", warned.append)
    DriveHomeReset(FakeDrive(success=False, outcome="timeout"), (0.0, 0.0))(streams, lambda: None)
    assert warned == [
        "drive home failed (timeout from (2.60, 1.90, -1.57 rad), 1.25 m left, controller stuck); starting here"
    ]


def test_without_a_service_a_failed_drive_starts_the_episode_where_the_robot_is(streams):
    drive, still = FakeDrive(success=False, outcome="timeout"), []
    reset = DriveHomeReset(drive, (0.0, 0.0))
    reset(streams, lambda: still.append(1))
    assert still == [1] and reset.report() == {"drive_home": 1, "failed": 1, "fallback": False}


def test_no_arbiter_is_a_failed_drive_not_a_hang(streams):
    drive = FakeDrive(up=False)
    reset = DriveHomeReset(drive, (0.0, 0.0), server_wait=0.1)
    reset(streams, lambda: None)
    assert drive.sent == [] and reset.report() == {"drive_home": 1, "failed": 1, "fallback": False}
    with pytest.raises(RuntimeError, match="no drive_home action server answered"):
        reset.wait_ready(0.1)


def test_an_arbiter_that_dies_with_the_goal_cancels_it(streams):
    class DiesDriving(FakeDrive):
        def send(self, x: float, y: float) -> None:
            super().send(x, y)
            self.up = False

    drive = DiesDriving(success=None)
    reset = DriveHomeReset(drive, (0.0, 0.0), result_wait=0.1)
    reset(streams, lambda: None)
    assert drive.cancelled and reset.report()["failed"] == 1


def test_nothing_to_report_before_the_first_drive():
    assert DriveHomeReset(FakeDrive(), (0.0, 0.0)).report() is None
    assert NoReset().report() is None


def test_the_episode_starts_after_the_scan_answering_the_drives_closing_stop(streams):
    """The result names the scan of the drive's last decision; its closing stop is answered by the next scan,
    however late that comes (a quiet period alone would take the one before it on a loaded machine)."""
    drive = FakeDrive()
    drive._result.last_scan = stamp(3.0)

    def answer() -> None:
        threading.Event().wait(0.3)
        streams.on_scan(scan(3.2), stamp(3.2))

    threading.Thread(target=answer).start()
    still = []
    assert DriveHomeReset(drive, (0.0, 0.0))(streams, lambda: still.append(1)) == stamp(3.2)
    assert still == [1]
