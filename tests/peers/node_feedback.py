"""The node hears a robot on `measured_odom` (nav_msgs/msg/Odometry) and closes its loops on it.

The "robot" here is the template itself: the peer echoes the node's own `com_odom` back as
`measured_odom`, so the measured apexes are known exactly.

- bad odometry (NaN, wrong frame, stale stamps, out of range) is rejected, counted by reason in
  /diagnostics and warned about on /rosout; the node keeps running on the template and never
  publishes a non-finite number;
- good odometry makes the feedback live and its apexes are the template's own;
- `feedback:=resync` with the echo shifted 0.3 m forward restarts the template at each measured
  apex: RESYNC events carry a position correction of 0.3 m.
"""

import math
import time

import qg_peer as q


def _odom(frame: str, stamp_ns: int, x: float, z: float, vx: float, vz: float) -> q.Odometry:
    zero36 = [0.0] * 36
    return q.Odometry(
        q.Header(q.Time(stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000), frame),
        "com",
        q.PoseWithCovariance(q.Pose(q.Point(x, 0.0, z), q.Quaternion(0, 0, 0, 1)), zero36),
        q.TwistWithCovariance(q.Twist(q.Vector3(vx, 0, vz), q.Vector3(0, 0, 0)), zero36),
    )


def _diag(reader, into: list) -> dict:
    into.extend(q.take_all(reader))
    return q.diag_values(into[-1]) if into else {}


def _finite_state(s: q.GaitState) -> bool:
    vals = [s.com_position.x, s.com_position.z, s.com_velocity.x, s.com_velocity.z, s.force.x, s.force.z,
            s.damping, s.damping_coefficient, s.amplitude, s.vbla_mu, s.gravity, s.last_apex_speed]
    return all(math.isfinite(v) for v in vals)


def test_bad_odometry_is_rejected_and_good_odometry_makes_feedback_live():
    peer = q.Peer()
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    odom_r = peer.reader("com_odom", q.Odometry, q.qos_reliable(2000))
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
    rosout_r = peer.reader("rosout", q.Log, q.qos_rosout())
    meas_w = peer.writer("measured_odom", q.Odometry)
    with q.NodeProcess(args=["--ros-args", "-p", "feedback:=speed"]) as node:
        q.wait_until(lambda: states_r.take(N=1), 20, what="first gait_state")
        q.wait_until(lambda: meas_w.get_matched_subscriptions() and rosout_r.get_matched_publications(), 20,
                     what="measured_odom reader and /rosout")
        now = time.time_ns()
        bad = [
            _odom("odom", now, math.nan, 0.9, 5.0, 0.0),
            _odom("odom", now, 0.0, 0.9, math.inf, 0.0),
            _odom("map", now, 0.0, 0.9, 5.0, 0.0),
            _odom("odom", now - 2_000_000_000, 0.0, 0.9, 5.0, 0.0),
            _odom("odom", now, 0.0, 7.0, 5.0, 0.0),
            _odom("odom", now, 0.0, 0.9, 500.0, 0.0),
        ]
        for m in bad:
            meas_w.write(m)
        diags: list = []
        want = {"measured_rejected_non_finite": "2", "measured_rejected_wrong_frame": "1",
                "measured_rejected_stale": "1", "measured_rejected_out_of_range": "2"}
        try:
            d = q.wait_until(lambda: (lambda v: v if all(v.get(k) == n for k, n in want.items()) else None)(
                _diag(diag_r, diags)), 10, what="rejections counted")
        except AssertionError:
            raise AssertionError(f"diagnostics: {_diag(diag_r, diags)}\n{node.log()}")
        assert d["feedback"] == "speed" and d["feedback_live"] == "no", d
        assert d["measured_rejected"] == "6", d
        logs: list = []
        try:
            q.wait_until(lambda: logs.extend(q.take_all(rosout_r)) or
                         any("rejected measured_odom" in m.msg for m in logs), what="the warning on /rosout")
        except AssertionError:
            raise AssertionError([m.msg for m in logs])

        # Now a good robot: the template's own centre of mass, echoed back until the node reports
        # live feedback and 8 measured apexes (≈ 6 s; bounded).
        q.take_all(odom_r)
        diags.clear()
        end = time.monotonic() + q.WAIT
        d = {}
        while time.monotonic() < end:
            # The newest of what came since the last look: the node takes a measured state at
            # most 50 ms old (STALE_AFTER), and under load this peer cannot echo all 1000 a second.
            got = q.take_all(odom_r)
            if got:
                o = got[-1]
                o.header.frame_id = "odom"
                meas_w.write(o)
            d = _diag(diag_r, diags)
            if d.get("feedback_live") == "yes" and int(d.get("measured_apexes", "0")) >= 8:
                break
            time.sleep(0.002)
        states = q.wait_until(lambda: q.take_all(states_r), what="gait_state")
        assert node.alive(), node.log()
    assert int(d["measured_apexes"]) >= 8, str(d)
    # The measured apex speed is the template's own apex speed (the echo is the template).
    apex_speed = float(d["measured_apex_speed"])
    assert abs(apex_speed - states[-1].last_apex_speed) < 2e-3, (apex_speed, states[-1].last_apex_speed)
    assert all(_finite_state(s) for s in states)
    assert all(math.isclose(s.damping_coefficient, q.MASS * q.OMEGA * q.EPSILON, rel_tol=1e-12) for s in states)


def test_resync_restarts_the_template_from_the_measured_apex():
    peer = q.Peer()
    odom_r = peer.reader("com_odom", q.Odometry, q.qos_reliable(2000))
    events_r = peer.reader("gait_events", q.GaitEvent, q.qos_reliable(1000, transient_local=True))
    meas_w = peer.writer("measured_odom", q.Odometry)
    with q.NodeProcess(args=["--ros-args", "-p", "feedback:=resync"]) as node:
        q.wait_until(lambda: odom_r.take(N=1), 20, what="first com_odom")
        q.wait_until(lambda: meas_w.get_matched_subscriptions(), 20, what="measured_odom reader")
        # Echoed until the node has resynced 4 times (≈ 4 strides, 3 s; bounded).
        events: list = []
        end = time.monotonic() + q.WAIT
        while time.monotonic() < end:
            got = q.take_all(odom_r)  # the newest, as above
            if got:
                o = got[-1]
                o.pose.pose.position.x += 0.3
                meas_w.write(o)
            events.extend(q.take_all(events_r))
            if sum(1 for e in events if e.kind == q.RESYNC) >= 4 and events[-1].kind != q.RESYNC:
                break
            time.sleep(0.002)
        assert node.alive(), node.log()
    resyncs = [e for e in events if e.kind == q.RESYNC]
    assert len(resyncs) >= 4, [e.kind for e in events]
    for e in resyncs:
        # Each measured apex is the template's apex 0.3 m ahead: the template jumps 0.3 m forward
        # (and by the interpolation and the echo's delay, nothing else).
        assert abs(e.position_correction.x - 0.3) < 0.02, e.position_correction
        assert abs(e.position_correction.z) < 0.01, e.position_correction
        assert abs(e.velocity_correction.x) < 0.05, e.velocity_correction
        assert abs(e.com_velocity.z) == 0.0
    # Order: a RESYNC is followed by the template's touchdown of the next stride.
    kinds = [e.kind for e in events]
    i = kinds.index(q.RESYNC)
    assert q.TOUCHDOWN in kinds[i + 1:], kinds
