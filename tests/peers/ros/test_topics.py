"""Every topic of the node decoded by rclpy with rosidl's generated types (ours from the colcon
build), values checked: 1 kHz ticks on the 1 ms grid, stamps following the wall clock, event order
TOUCHDOWN → LIFTOFF → APEX, GaitState's impedance law against its own force to 1e-9 relative,
leg_force / com_odom / tf equal to gait_state at the same stamp, /diagnostics at 1 Hz."""

import math
import time

import rosqg as r


def _subscribe_all(peer):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from quartic_gait.msg import GaitEvent, GaitState

    return {
        "gait_state": peer.subscribe(GaitState, "gait_state", r.reliable(20000)),
        "leg_force": peer.subscribe(WrenchStamped, "leg_force", r.reliable(20000)),
        "com_odom": peer.subscribe(Odometry, "com_odom", r.reliable(20000)),
        "gait_events": peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True)),
        "diagnostics": peer.subscribe(DiagnosticArray, "/diagnostics", r.reliable(100)),
    }


def _vec(v):
    return (v.x, v.y, v.z)


def check_impedance_law(s):
    """msg/GaitState.msg: u = (com − foot)/leg_length, force = (k·s + c·ṡ)·u; zero in flight."""
    f = _vec(s.force)
    if s.phase == r.FLIGHT:
        assert f == (0.0, 0.0, 0.0), s
        return
    d = [a - b for a, b in zip(_vec(s.com_position), _vec(s.foot_position))]
    length = math.sqrt(sum(x * x for x in d))
    assert abs(length - s.leg_length) <= 1e-9 * s.leg_length, (length, s.leg_length)
    assert abs((s.rest_length - s.leg_length) - s.compression) <= 1e-12, s
    magnitude = s.stiffness * s.compression + s.damping * s.compression_rate
    rebuilt = [magnitude * x / s.leg_length for x in d]
    norm = math.sqrt(sum(x * x for x in f))
    err = math.sqrt(sum((a - b) ** 2 for a, b in zip(rebuilt, f)))
    assert err <= 1e-9 * norm + 1e-12, (err / max(norm, 1e-300), rebuilt, f)
    # The impedance fields themselves (eq. 15 of the quartic paper): k = m·ω², and
    # c = m·ω·ε·(s⁴/δ² − s²) with the published ε and δ.
    m_omega = math.sqrt(s.stiffness * r.MASS)
    c = m_omega * s.energy_regulation * (s.compression**4 / s.amplitude**2 - s.compression**2)
    scale = m_omega * s.energy_regulation * max(s.compression**2, s.compression**4 / s.amplitude**2)
    assert abs(c - s.damping) <= 1e-9 * scale + 1e-12, (c, s.damping)


def _common(a: list[int], b: list[int]) -> int:
    """How many stamps two per-tick streams have in common."""
    return len(set(a) & set(b))


def test_every_topic_decoded_with_values_checked(peer):
    subs = _subscribe_all(peer)
    t_start = time.time_ns()
    with r.NodeProcess() as node:
        r.wait_until(lambda: subs["gait_state"].count() > 0, what="first gait_state")
        for c in subs.values():
            if c is not subs["gait_events"]:
                c.take()
        states, forces, odoms = subs["gait_state"], subs["leg_force"], subs["com_odom"]
        events, diags = subs["gait_events"], subs["diagnostics"]

        # 2 s of the node's ticks (≈ 3 strides; a count, not a time: under load the peer
        # receives the streams late, at a few hundred a second in all, never out of order), 3
        # diagnostics, and the events up to the 1500th tick, so that every phase below has its
        # events.
        def enough():
            s = states.stamps()
            return (len(s) >= 2000 and forces.count() >= 2000 and odoms.count() >= 2000
                    and diags.count() >= 3 and events.count() >= 9
                    and events.stamps()[-1] > s[1500]
                    and _common(s, forces.stamps()) > 1500 and _common(s, odoms.stamps()) > 1500)

        try:
            r.wait_until(enough, 3 * r.WAIT, what="2000 ticks on each per-tick topic, 3 diagnostics, 9 events")
        except AssertionError:
            counts = {k: c.count() for k, c in subs.items()}
            raise AssertionError(f"received {counts}\n{node.log()[-2000:]}")
        got = {k: c.take() for k, c in subs.items()}
        t_end = time.time_ns()
        assert node.alive(), node.log()

    states, forces, odoms = got["gait_state"], got["leg_force"], got["com_odom"]
    events, diags = got["gait_events"], got["diagnostics"]

    # 1 kHz on the tick grid: every tick published (the node's account), consecutive 1 ms stamps
    # received.
    r.assert_every_tick_published(node.summary)
    ns = r.tick_stamps(states)
    r.assert_ticks_received(ns, what="gait_state", diags=diags)
    # Stamps are ROS (system) time: stamped while this test ran.
    assert t_start <= ns[0] and ns[-1] <= t_end, (t_start, ns[0], ns[-1], t_end)
    assert all(s.header.frame_id == "odom" for s in states)
    r.assert_ticks_received(r.tick_stamps(forces), what="leg_force", diags=diags)
    r.assert_ticks_received(r.tick_stamps(odoms), what="com_odom", diags=diags)

    # The impedance law of GaitState against its force, to 1e-9 relative.
    stance = [s for s in states if s.phase == r.STANCE]
    assert len(stance) > 300, len(stance)
    for s in states:
        check_impedance_law(s)
        for v in (*_vec(s.com_position), *_vec(s.com_velocity), s.amplitude, s.commanded_speed,
                  s.last_apex_speed, s.damping):
            assert math.isfinite(v), s
        assert s.amplitude == r.DELTA and s.energy_regulation == r.EPSILON
        assert s.stiffness == r.STIFFNESS and s.rest_length == r.LEG

    # leg_force and com_odom carry the gait state of the same tick.
    by_stamp = {r.stamp_ns(s.header.stamp): s for s in states}
    matched = 0
    for w in forces:
        s = by_stamp.get(r.stamp_ns(w.header.stamp))
        if s is not None:
            matched += 1
            assert _vec(w.wrench.force) == _vec(s.force)
            assert _vec(w.wrench.torque) == (0.0, 0.0, 0.0)
            assert w.header.frame_id == "odom"
    assert matched > 1500, matched
    matched = 0
    for o in odoms:
        s = by_stamp.get(r.stamp_ns(o.header.stamp))
        if s is not None:
            matched += 1
            assert _vec(o.pose.pose.position) == _vec(s.com_position)
            assert _vec(o.twist.twist.linear) == _vec(s.com_velocity)
            q = o.pose.pose.orientation
            assert (q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 1.0)
            assert o.child_frame_id == "com" and o.header.frame_id == "odom"
            assert len(o.pose.covariance) == 36
    assert matched > 1500, matched

    # Events: TOUCHDOWN → LIFTOFF → APEX repeating, stamps increasing, stride index +1 at each
    # touchdown; the apex has zero vertical speed and the foot lands on the floor.
    kinds = [e.kind for e in events]
    assert r.FALL not in kinds
    assert len(events) >= 9, kinds
    nxt = {r.TOUCHDOWN: r.LIFTOFF, r.LIFTOFF: r.APEX, r.APEX: r.TOUCHDOWN}
    for a, b in zip(events, events[1:]):
        assert nxt[a.kind] == b.kind, kinds
        assert r.stamp_ns(b.header.stamp) > r.stamp_ns(a.header.stamp)
        assert b.stride_index == a.stride_index + (1 if b.kind == r.TOUCHDOWN else 0)
    for e in events:
        if e.kind == r.APEX:
            assert abs(e.com_velocity.z) < 1e-9, e
        if e.kind == r.TOUCHDOWN:
            assert abs(e.foot_position.z) < 1e-9, e
    # The phase of every tick agrees with the events around it (ticks within 1 ms of an event
    # are skipped: the event time is exact, the tick grid is not; so are ticks after the last
    # event received, whose next event may still be on its way).
    ev = [(r.stamp_ns(e.header.stamp), e.kind) for e in events]
    checked = 0
    for t, s in by_stamp.items():
        before = [k for (te, k) in ev if te < t]
        if not before or t > ev[-1][0] or any(abs(te - t) < 1_000_000 for te, _ in ev):
            continue
        stance_expected = before[-1] == r.TOUCHDOWN
        assert (s.phase == r.STANCE) == stance_expected, (t, s.phase, before[-1])
        checked += 1
    assert checked > 1000, checked

    # /diagnostics at 1 Hz (stamped a second apart, give or take the publishing thread's wake-up),
    # one status of this node.
    r.assert_diagnostics_at_1hz(diags)
    st = diags[-1].status[0]
    assert st.hardware_id == r.fqn(), st.hardware_id
    values = {kv.key: kv.value for kv in st.values}
    for key in ("rate_hz_target", "rate_hz_achieved", "jitter_p99_us", "overruns", "dropped_samples",
                "rejected_commands", "commanded_speed", "actual_speed", "speed_regulation"):
        assert key in values, values
    r.assert_diagnostics_healthy(diags)


def test_tf_decoded_when_enabled(peer):
    from quartic_gait.msg import GaitState
    from tf2_msgs.msg import TFMessage

    tf = peer.subscribe(TFMessage, "/tf", r.reliable(5000),
                        stamp=lambda m: r.stamp_ns(m.transforms[0].header.stamp))
    states = peer.subscribe(GaitState, "gait_state", r.reliable(5000))
    with r.NodeProcess(args=["--ros-args", "-p", "publish_tf:=true", "-p", "world_frame:=map"]) as node:
        r.wait_until(lambda: _common(tf.stamps(), states.stamps()) > 1000,
                     what="1000 ticks on both /tf and gait_state")
        tfs, sts = tf.take(), states.take()
        assert node.alive(), node.log()
    by_stamp = {r.stamp_ns(s.header.stamp): s for s in sts}
    matched = 0
    for m in tfs:
        assert len(m.transforms) == 1
        t = m.transforms[0]
        assert (t.header.frame_id, t.child_frame_id) == ("map", "com")
        s = by_stamp.get(r.stamp_ns(t.header.stamp))
        if s is not None:
            matched += 1
            tr = t.transform.translation
            assert (tr.x, tr.y, tr.z) == _vec(s.com_position)
            q = t.transform.rotation
            assert (q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 1.0)
    assert matched > 1000, matched
    assert all(s.header.frame_id == "map" for s in sts)
