"""ROS graph helpers for the tools (imports rosgraph, so not part of the ROS-free core)."""

from __future__ import annotations

import socket
import xmlrpc.client

import rosgraph


def node_alive(name: str, caller: str = "/tb_slam") -> bool:
    """True while node `name` answers. The master alone cannot tell: it keeps a node's record after the process
    exits if the node had subscribed to a parameter (rospy does so for /use_sim_time)."""
    try:
        uri = rosgraph.Master(caller).lookupNode(name)
    except (rosgraph.MasterError, OSError):
        return False
    old = socket.getdefaulttimeout()
    socket.setdefaulttimeout(2.0)
    try:
        code, _, _ = xmlrpc.client.ServerProxy(uri).getPid(caller)
        return code == 1
    except (OSError, xmlrpc.client.Error):
        return False
    finally:
        socket.setdefaulttimeout(old)
