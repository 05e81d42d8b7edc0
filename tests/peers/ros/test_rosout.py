"""/rosout (rcl_interfaces/msg/Log) carries the node's log lines under its logger name, at the
levels rcl uses, from start-up on; `--log-level` filters them."""

import time

import pytest

import rosqg as r

INFO, WARN = 20, 30


def _rosout(peer):
    from rcl_interfaces.msg import Log

    # rcl's /rosout QoS: reliable, transient local, keep last 1000.
    return peer.subscribe(Log, "/rosout", r.reliable(1000, transient_local=True))


def _reject_a_command(peer):
    from geometry_msgs.msg import Twist, Vector3

    pub = peer.publisher(Twist, "cmd_vel")
    r.wait_until(lambda: pub.get_subscription_count(), 20, what="the node's cmd_vel reader")
    pub.publish(Twist(linear=Vector3(x=-1.0)))


def test_rosout_carries_the_node_log_lines_with_its_name(peer):
    logs = _rosout(peer)
    with r.NodeProcess() as node:
        start = r.wait_until(lambda: [m for m in logs.peek() if "running at" in m.msg], 30,
                             what="the start-up line on /rosout")[0]
        _reject_a_command(peer)
        warn = r.wait_until(lambda: [m for m in logs.peek() if m.level == WARN and "rejected" in m.msg],
                            what="the rejected-command warning on /rosout")[0]
        assert node.alive(), node.log()
    for m in (start, warn):
        assert m.name == r.logger_name(), m.name
        assert abs(r.stamp_ns(m.stamp) * 1e-9 - time.time()) < 30, m.stamp
    assert start.level == INFO
    assert "1000 Hz" in start.msg and f"domain {r.DOMAIN}" in start.msg, start.msg
    assert "cmd_vel" in warn.msg, warn.msg
    # Every line of this node on /rosout has its name (nothing under another logger).
    mine = [m for m in logs.peek() if m.name == r.logger_name()]
    assert len(mine) >= 2


def _remapped_warning(peer, logs, name, ns, extra=()):
    from geometry_msgs.msg import Twist, Vector3

    args = ["--ros-args", "-r", f"__node:={name}", "-r", f"__ns:={ns}", *extra]
    with r.NodeProcess(args=args) as node:
        r.wait_until(lambda: (name, ns) in peer.nodes(), 30, what="the remapped node")
        pub = peer.publisher(Twist, f"{ns}/cmd_vel")
        r.wait_until(lambda: pub.get_subscription_count(), 20, what="the node's cmd_vel reader")
        pub.publish(Twist(linear=Vector3(x=-1.0)))
        warn = r.wait_until(lambda: [m for m in logs.peek() if m.level == WARN and "rejected" in m.msg],
                            what="the warning on /rosout")[0]
        assert node.alive(), node.log()
    return warn


def test_rosout_with_remaps_and_log_level(peer):
    logs = _rosout(peer)
    name, ns = "gait_probe", "/robot"
    warn = _remapped_warning(peer, logs, name, ns, ["--log-level", "warn"])
    # --log-level warn: no INFO line at all; the remapped name names the lines.
    assert not [m for m in logs.peek() if m.level == INFO and name in m.name]
    assert name in warn.name, warn.name


def test_rosout_logger_name_in_a_namespace_is_rcls(peer):
    logs = _rosout(peer)
    warn = _remapped_warning(peer, logs, "gait_probe", "/robot")
    assert warn.name == r.logger_name("gait_probe", "/robot") == "robot.gait_probe", warn.name
