"""ROS graph helpers for the tools (imports rosgraph, so not part of the ROS-free core)."""

from __future__ import annotations

import http.client
import xmlrpc.client

import rosgraph


class _Transport(xmlrpc.client.Transport):
    """An XML-RPC transport with a connect/read timeout, so a hung node cannot block the caller."""

    def __init__(self, timeout: float):
        super().__init__()
        self.timeout = timeout

    def make_connection(self, host: str) -> http.client.HTTPConnection:
        connection = super().make_connection(host)
        connection.timeout = self.timeout
        return connection


def node_pid(name: str, caller: str = "/tb_common", timeout: float = 2.0) -> int | None:
    """The process id of node `name` while it answers, else None. The master alone cannot tell: it keeps a node's
    record after the process exits if the node had subscribed to a parameter (rospy does so for /use_sim_time)."""
    try:
        uri = rosgraph.Master(caller).lookupNode(name)
    except (rosgraph.MasterError, OSError):
        return None
    try:
        code, _, pid = xmlrpc.client.ServerProxy(uri, transport=_Transport(timeout)).getPid(caller)
        return int(pid) if code == 1 else None
    except (OSError, xmlrpc.client.Error):
        return None


def node_alive(name: str, caller: str = "/tb_common", timeout: float = 2.0) -> bool:
    """True while node `name` answers (see node_pid)."""
    return node_pid(name, caller, timeout) is not None
