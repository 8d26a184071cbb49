"""tb_common.stamps on rospy times."""

from __future__ import annotations

import rospy

from tb_common.stamps import FUTURE_TOLERANCE_NS, Order, order


def stamp_order(
    stamp: rospy.Time, last: rospy.Time | None, now: rospy.Time | None = None, check_ahead: bool = True
) -> Order:
    """Order of a message stamp against the last accepted one and the node's clock (default: now)."""
    now = rospy.Time.now() if now is None else now
    tolerance = FUTURE_TOLERANCE_NS if check_ahead else None
    return order(stamp.to_nsec(), None if last is None else last.to_nsec(), now.to_nsec(), tolerance)
