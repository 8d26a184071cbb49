"""How a node tells a late message from a clock that went back (a restarted simulator), on integer nanoseconds.

Every node that orders its input by stamp applies the same rule: a stamp older than the last one is a late
message (drop it) while the node's clock is still near the last stamp; when the clock itself is more than
CLOCK_BACK_NS behind the last stamp, time went back and the node starts over. A stamp far ahead of the clock came
buffered from a clock that is gone."""

from __future__ import annotations

import enum

CLOCK_BACK_NS = 1_000_000_000  # the clock this far behind the last stamp: it went back
FUTURE_TOLERANCE_NS = 10_000_000_000  # how far a message may be dated ahead of the clock (whose thread may lag)


class Order(enum.Enum):
    NEW = "new"  # as recent as the last one or newer: use it
    LATE = "late"  # older than the last one, the clock did not go back: drop it
    CLOCK_BACK = "clock_back"  # time went back (simulator restarted): start over from it
    AHEAD = "ahead"  # dated ahead of the clock: from a clock that is gone; drop it


def order(
    stamp_ns: int, last_ns: int | None, now_ns: int, future_tolerance_ns: int | None = FUTURE_TOLERANCE_NS
) -> Order:
    """Where a message stamped `stamp_ns` stands, given the last accepted stamp and the node's clock (0: no clock
    yet, as ROS time before the first /clock). `future_tolerance_ns` None: never AHEAD (checked elsewhere)."""
    if future_tolerance_ns is not None and now_ns != 0 and stamp_ns - now_ns > future_tolerance_ns:
        return Order.AHEAD
    if last_ns is not None and stamp_ns < last_ns:
        return Order.LATE if last_ns - now_ns <= CLOCK_BACK_NS else Order.CLOCK_BACK
    return Order.NEW
