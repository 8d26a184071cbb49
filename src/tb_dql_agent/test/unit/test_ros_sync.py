"""The timing rules of the agent's input streams, on messages built here: which odometry and contact a scan is
paired with, which scans are dropped, when the episode is interrupted."""

import threading
import time

import numpy as np
import pytest
from ros_fakes import BEAMS, contact, decision, odom, scan, stamp

from tb_common.stamps import Order
from tb_dql_agent.env import EpisodeInterruptedError
from tb_dql_agent.ros.sync import StreamSync
from tb_msgs.msg import ArbiterState


def streams(contacts: bool = False, arbiter: bool = False) -> StreamSync:
    return StreamSync(360, contacts, arbiter, step_timeout=0.3, pair_timeout=0.2)


def test_a_scan_is_paired_with_the_odometry_of_its_stamp_not_the_latest():
    s = streams()
    for t, x in ((1.0, 0.1), (1.2, 0.2), (1.4, 0.3)):
        s.on_odom(odom(t, x=x))
    s.on_scan(scan(1.2), stamp(1.4))
    obs = s.observation_after(stamp(1.0))
    assert obs.paired and obs.stamp == stamp(1.2)
    assert obs.odom.pose.pose.position.x == 0.2


def test_on_a_robot_the_first_odometry_after_the_scan_is_taken():
    s = streams()
    for t, x in ((0.95, 0.1), (1.03, 0.2), (1.11, 0.3)):  # odometry at 30 Hz, not at the scan's instants
        s.on_odom(odom(t, x=x))
    s.on_scan(scan(1.0), stamp(1.1))
    assert s.observation_after(stamp(0.0)).odom.pose.pose.position.x == 0.2


def test_odometry_that_has_not_come_yet_is_waited_for():
    s = streams()
    s.on_odom(odom(1.0))
    s.on_scan(scan(1.2), stamp(1.2))
    threading.Timer(0.05, s.on_odom, (odom(1.2, x=0.5),)).start()
    obs = s.observation_after(stamp(1.0))
    assert obs.paired and obs.odom.pose.pose.position.x == 0.5


def test_without_the_odometry_of_its_instant_the_latest_is_used_and_said():
    s = streams()
    s.on_odom(odom(1.0, x=0.1))
    s.on_scan(scan(1.2), stamp(1.2))
    obs = s.observation_after(stamp(1.0))
    assert not obs.paired and obs.odom.pose.pose.position.x == 0.1


def test_after_a_step_the_contact_of_the_scans_stamp_is_used():
    s = streams(contacts=True)
    s.on_odom(odom(1.2))
    s.on_contact(contact(1.0, True))
    s.on_contact(contact(1.2, False))
    s.on_scan(scan(1.2), stamp(1.2))
    assert s.observation_after(stamp(1.0)).collided is False
    s.on_odom(odom(1.4))
    s.on_contact(contact(1.4, True))
    s.on_scan(scan(1.4), stamp(1.4))
    obs = s.observation_after(stamp(1.2))
    assert obs.collided is True and obs.paired


def test_the_observation_after_a_reset_does_not_wait_for_a_contact():
    s = streams(contacts=True)
    s.on_odom(odom(1.2))
    s.on_scan(scan(1.2), stamp(1.2))
    started = time.monotonic()
    obs = s.observation_after(stamp(1.0), after_step=False)
    assert obs.paired and not obs.collided and time.monotonic() - started < 0.1


def test_a_late_scan_is_dropped():
    s = streams()
    s.on_odom(odom(2.0))
    assert s.on_scan(scan(2.0), stamp(2.0)) is Order.NEW
    assert s.on_scan(scan(1.8), stamp(2.0)) is Order.LATE
    assert s.scan.header.stamp == stamp(2.0)
    assert s.observation_after(stamp(1.0)).stamp == stamp(2.0)
    with pytest.raises(EpisodeInterruptedError, match="no new /scan"):  # the late one is not the next
        s.observation_after(stamp(2.0))


def test_a_scan_from_a_dead_clock_far_ahead_is_dropped():
    s = streams()
    s.on_scan(scan(5.0), stamp(5.0))
    assert s.on_scan(scan(50.0), stamp(5.0)) is Order.AHEAD
    assert s.scan.header.stamp == stamp(5.0)


def test_scans_of_any_beam_count_become_the_states_beams_and_a_bad_layout_is_dropped():
    s = streams()
    for i, beams in enumerate((231, 259, 244)):  # an LDS-02: a different count every scan
        t = 1.0 + 0.2 * i
        s.on_odom(odom(t))
        assert s.on_scan(scan(t, beams=beams, value=0.5), stamp(t)) is Order.NEW
        obs = s.observation_after(stamp(t - 0.1), after_step=False)
        assert obs.ranges.shape == (BEAMS,) and np.all(obs.ranges == np.float32(0.5))
    no_increment = scan(2.0)
    no_increment.angle_increment = 0.0
    assert s.on_scan(no_increment, stamp(2.0)) is None
    assert s.on_scan(scan(2.0, beams=0), stamp(2.0)) is None
    assert s.scan.header.stamp == stamp(1.4)


def test_a_clock_that_went_back_interrupts_the_episode_and_forgets_the_old_clocks_messages():
    s = streams(contacts=True, arbiter=True)
    for t in (100.0, 100.2):
        s.on_odom(odom(t))
        s.on_contact(contact(t))
        s.on_decision(decision(t))
    s.on_scan(scan(100.2), stamp(100.2))
    assert s.observation_after(stamp(100.0)).stamp == stamp(100.2)
    assert s.on_scan(scan(0.2), stamp(0.2)) is Order.CLOCK_BACK  # the simulator restarted: its clock is at 0.2
    with pytest.raises(EpisodeInterruptedError, match="went back in time"):
        s.observation_after(stamp(100.2))
    assert s.odom == [] and s.contacts == {} and s.decisions == []
    assert s.last_stamp == stamp(0.0)
    s.on_odom(odom(0.2))
    assert s.observation_after(s.last_stamp, after_step=False).stamp == stamp(0.2)  # the next episode starts


def test_a_clock_gone_back_wakes_a_step_that_is_waiting():
    s = streams()
    s.on_odom(odom(100.0))
    s.on_scan(scan(100.0), stamp(100.0))
    threading.Timer(0.05, s.on_scan, (scan(0.2), stamp(0.2))).start()
    started = time.monotonic()
    with pytest.raises(EpisodeInterruptedError, match="went back in time"):
        s.observation_after(stamp(100.0))
    assert time.monotonic() - started < 0.25  # not the step timeout


def test_no_new_scan_within_the_step_timeout_interrupts_the_episode():
    s = streams()
    s.on_odom(odom(1.0))
    s.on_scan(scan(1.0), stamp(1.0))
    with pytest.raises(EpisodeInterruptedError, match=r"no new /scan within 0.3 s"):
        s.observation_after(stamp(1.0))


def test_non_finite_odometry_is_dropped():
    s = streams()
    assert not s.on_odom(odom(1.0, x=float("nan")))
    assert s.odom == []
    assert s.on_odom(odom(1.0))


def test_the_arbiters_decision_is_found_by_the_stamp_of_the_scan_the_command_answered():
    s = streams(arbiter=True)
    s.on_decision(decision(1.0, "dqn"))
    s.on_decision(decision(1.2, "dwa"))
    assert s.decision(stamp(1.2), 0).controller == ArbiterState.DWA
    s.decision_timeout = 0.05
    assert s.decision(stamp(1.4), s.decisions_received) is None  # none since the command


def test_on_a_robot_the_answer_is_the_first_decision_since_the_command_even_on_a_newer_scan():
    s = streams(arbiter=True)
    s.decision_timeout = 0.05
    s.on_decision(decision(1.2, "dqn"))  # the previous command's, answered on the scan the agent now has
    sent = s.decisions_received
    assert s.decision(stamp(1.2), sent) is None  # not that one: it came before the command went out
    s.on_decision(decision(1.4, "held"))  # the arbiter had a newer scan when the command came
    assert s.decision(stamp(1.2), sent).controller == ArbiterState.HELD
    sent = s.decisions_received
    s.on_decision(decision(1.2, "dwa"))  # or an older one: its connection was behind the agent's
    assert s.decision(stamp(1.4), sent).controller == ArbiterState.DWA
    sent = s.decisions_received
    s.on_decision(decision(1.6, "dwa"))
    s.on_decision(decision(1.4, "dqn"))  # late, and keyed with the agent's scan: the exact one wins
    assert s.decision(stamp(1.4), sent).controller == ArbiterState.DQN


def test_only_recent_contacts_and_decisions_are_kept():
    s = streams(contacts=True, arbiter=True)
    for k in range(150):
        s.on_contact(contact(k * 0.2))
        s.on_decision(decision(k * 0.2))
        s.on_odom(odom(k * 0.2))
    assert len(s.contacts) == 100 and len(s.decisions) == 100 and len(s.odom) == 21
    assert s.decisions[0][0] == 51  # the 51st to arrive is the oldest kept
    assert min(s.contacts) == stamp(50 * 0.2).to_nsec()


def test_wait_ready_needs_a_scan_and_odometry():
    s = streams()
    s.on_scan(scan(1.0), stamp(1.0))
    with pytest.raises(RuntimeError, match="no /scan and /odom within 0 s"):
        s.wait_ready(0.05)
    s.on_odom(odom(1.0, x=0.3))
    assert s.wait_ready(0.05).pose.pose.position.x == 0.3


def test_settle_returns_the_last_stamp_once_scans_stop():
    s = streams()
    s.on_scan(scan(1.0), stamp(1.0))
    done = threading.Event()

    def drive() -> None:
        for k in range(1, 6):
            s.on_scan(scan(1.0 + 0.2 * k), stamp(1.0 + 0.2 * k))
            time.sleep(0.01)
        done.set()

    threading.Thread(target=drive).start()
    time.sleep(0.005)
    assert s.settle(quiet=0.2) == stamp(2.0)
    assert done.is_set()


def test_settle_after_a_stamp_waits_for_the_scan_after_it_however_late():
    s = streams()
    s.on_scan(scan(1.0), stamp(1.0))

    def late() -> None:
        time.sleep(0.2)  # four quiet periods: the quiet rule alone would return 1.0
        s.on_scan(scan(1.2), stamp(1.2))

    threading.Thread(target=late).start()
    assert s.settle(quiet=0.05, after=stamp(1.0)) == stamp(1.2)
    assert s.settle(quiet=0.05, after=stamp(1.2), limit=0.1) == stamp(1.2)  # none comes: at the limit, the latest
