"""A Cyclone DDS peer steers the node's 3-D template with a whole geometry_msgs/Twist.

- `angular.z` turns the template: its published heading (`gait_state.heading`, on the node's own
  stamps) advances at the commanded yaw rate, `yaw_rate` reports it, `com_odom`'s orientation is
  the heading's yaw;
- a yaw rate beyond the steering limit is clipped to it (`clipped_commands`, a /rosout warning,
  `yaw_rate` at the limit); a NaN one is rejected (`rejected_commands`); nothing non-finite is
  published;
- with `planar:=true` a turning Twist is rejected with its reason and the template stays exactly
  in its plane; a plain `linear.x` is still followed.

Every wait is for a condition on what the node published (its stamps, its counters), bounded.
"""

import math

import qg_peer as q


def _diag(reader, into: list) -> dict:
    into.extend(q.take_all(reader))
    return q.diag_values(into[-1]) if into else {}


def _wait_diag(reader, pred, timeout, what):
    seen: list = []
    return q.wait_until(lambda: (lambda d: d if d and pred(d) else None)(_diag(reader, seen)), timeout,
                        what=what)


def _twist(vx, vy=0.0, wz=0.0):
    return q.Twist(q.Vector3(vx, vy, 0.0), q.Vector3(0.0, 0.0, wz))


def _logs_until(reader, text, timeout, what):
    """Takes /rosout records until one contains `text` (bounded); returns them all."""
    out: list = []

    def step():
        out.extend(q.take_all(reader))
        return out if any(text in log.msg for log in out) else None

    return q.wait_until(step, timeout, what=what)


def _states_until(reader, pred, timeout, what):
    """Takes gait_state samples until `pred(samples)` holds (bounded); returns them all."""
    out: list = []

    def step():
        out.extend(q.take_all(reader))
        return out if out and pred(out) else None

    return q.wait_until(step, timeout, what=what)


def test_a_twist_steers_the_template_and_bad_turns_are_clipped_or_rejected():
    peer = q.Peer()
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    odom_r = peer.reader("com_odom", q.Odometry, q.qos_reliable(100))
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
    rosout_r = peer.reader("rosout", q.Log, q.qos_rosout())
    vel_w = peer.writer("cmd_vel", q.Twist)
    with q.NodeProcess() as node:
        q.wait_until(lambda: states_r.take(N=1), 30, what="first gait_state")
        q.wait_until(lambda: vel_w.get_matched_subscriptions() and rosout_r.get_matched_publications(), 30,
                     what="the node's cmd_vel reader and /rosout")
        # The heading controller of the start gait holds the line first.
        _wait_diag(diag_r, lambda d: int(d.get("steered_strides", "0")) >= 1, 30, "steered strides")
        vel_w.write(_twist(5.46, 0.0, 0.3))
        turning = _states_until(states_r, lambda s: s[-1].yaw_rate == 0.3, 30, "yaw_rate 0.3 published")
        t0 = q.stamp_ns(turning[-1].header)
        # 2 s for the controller's ramp and the first strides, then 8 s of the node's time.
        states = _states_until(states_r, lambda s: q.stamp_ns(s[-1].header) >= t0 + 10_000_000_000, 60,
                               what="10 s of turning on the node's stamps")
        window = [s for s in states if q.stamp_ns(s.header) >= t0 + 2_000_000_000]
        a, b = window[0], window[-1]
        dt = (q.stamp_ns(b.header) - q.stamp_ns(a.header)) * 1e-9
        rate = (b.heading - a.heading) / dt
        assert abs(rate / 0.3 - 1.0) < 0.03, f"mean yaw rate {rate} rad/s over {dt} s"
        odom = q.take_all(odom_r)
        assert odom, "com_odom"
        o = odom[-1].pose.pose.orientation
        assert abs(o.x) < 1e-12 and abs(o.y) < 1e-12 and abs(o.z ** 2 + o.w ** 2 - 1.0) < 1e-9

        # A NaN yaw rate: rejected; 5 rad/s: clipped to the limit at this speed.
        before = _diag(diag_r, [])
        vel_w.write(_twist(5.46, 0.0, math.nan))
        _wait_diag(diag_r, lambda d: int(d["rejected_commands"]) >= int(before.get("rejected_commands", "0")) + 1,
                   20, "the NaN turn rejected")
        vel_w.write(_twist(5.46, 0.0, 5.0))
        d = _wait_diag(diag_r, lambda d: int(d.get("clipped_commands", "0")) >= 1, 20, "the 5 rad/s turn clipped")
        clipped = _states_until(states_r, lambda s: 0.3 < s[-1].yaw_rate < 5.0, 20, "the clipped yaw rate")
        limit = clipped[-1].yaw_rate
        assert 0.4 < limit < 2.0, limit
        _logs_until(rosout_r, "clipped cmd_vel", 10, "the clip warned on /rosout")
        assert node.alive(), node.log()
    numbers = [v for s in states + clipped for v in (s.heading, s.yaw_rate, s.steering_offset,
                                                     s.com_position.y, s.force.y, s.leg_direction.y)]
    assert all(math.isfinite(v) for v in numbers)
    assert int(d["clipped_commands"]) >= 1


def test_planar_mode_rejects_a_turn_and_stays_in_its_plane():
    peer = q.Peer()
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
    rosout_r = peer.reader("rosout", q.Log, q.qos_rosout())
    vel_w = peer.writer("cmd_vel", q.Twist)
    with q.NodeProcess(args=["--ros-args", "-p", "planar:=true"]) as node:
        q.wait_until(lambda: states_r.take(N=1), 30, what="first gait_state")
        q.wait_until(lambda: vel_w.get_matched_subscriptions() and rosout_r.get_matched_publications(), 30,
                     what="the node's cmd_vel reader and /rosout")
        vel_w.write(_twist(5.46, 0.0, 0.3))
        vel_w.write(_twist(5.46, 0.5, 0.0))
        _wait_diag(diag_r, lambda d: d["rejected_commands"] == "2", 20, "both turns rejected")
        vel_w.write(_twist(5.0))
        states = _states_until(states_r, lambda s: s[-1].commanded_speed == 5.0, 30, "5.0 m/s followed")
        _logs_until(rosout_r, "planar:=true", 10, "the planar rejection warned on /rosout")
        assert node.alive(), node.log()
    for s in states:
        assert (s.com_position.y, s.com_velocity.y, s.foot_position.y, s.force.y) == (0.0, 0.0, 0.0, 0.0)
        assert (s.heading, s.yaw_rate, s.steering_offset) == (0.0, 0.0, 0.0)
