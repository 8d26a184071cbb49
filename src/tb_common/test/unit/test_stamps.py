from tb_common.stamps import CLOCK_BACK_NS, FUTURE_TOLERANCE_NS, Order, order

S = 1_000_000_000


def test_newer_and_equal_stamps_are_used():
    assert order(5 * S, 4 * S, 5 * S) is Order.NEW
    assert order(5 * S, 5 * S, 5 * S) is Order.NEW
    assert order(5 * S, None, 5 * S) is Order.NEW


def test_an_older_stamp_is_late_while_the_clock_is_near_the_last_one():
    assert order(4 * S, 5 * S, 5 * S) is Order.LATE
    assert order(4 * S, 5 * S, 5 * S - CLOCK_BACK_NS) is Order.LATE


def test_an_older_stamp_with_the_clock_far_behind_means_time_went_back():
    assert order(1 * S, 50 * S, 1 * S) is Order.CLOCK_BACK
    assert order(4 * S, 5 * S, 5 * S - CLOCK_BACK_NS - 1) is Order.CLOCK_BACK


def test_a_stamp_far_ahead_of_the_clock_is_dropped_unless_there_is_no_clock():
    assert order(100 * S, None, 100 * S - FUTURE_TOLERANCE_NS - 1) is Order.AHEAD
    assert order(100 * S, None, 100 * S - FUTURE_TOLERANCE_NS) is Order.NEW
    assert order(100 * S, None, 0) is Order.NEW  # before the first /clock
    assert order(100 * S, None, 1 * S, future_tolerance_ns=None) is Order.NEW
