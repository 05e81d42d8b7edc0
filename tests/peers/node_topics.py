"""A Cyclone DDS peer discovers the node, receives every topic and checks the values.

- discovery: the node's publications carry the ROS topic and type names (rt/…, pkg::msg::dds_::T_);
- every topic decodes; the leg force obeys eq. (15) against the published compression, and
  GaitState's impedance fields rebuild it; odometry and leg_force agree with gait_state;
- events arrive TOUCHDOWN → LIFTOFF → APEX with increasing stamps and stride indices;
- stamps are on the 1 ms tick grid; /diagnostics arrives at 1 Hz with the documented keys;
- nothing non-finite is published.
"""

import math

import qg_peer as q


# (Cyclone Python 11.0.1 crashes when taking from the DCPS built-in topic readers, so the names
# are read from the matched-endpoint data, which carries the same DCPSPublication fields.)
TYPES = {
    "leg_force": "geometry_msgs::msg::dds_::WrenchStamped_",
    "com_odom": "nav_msgs::msg::dds_::Odometry_",
    "gait_state": "quartic_gait::msg::dds_::GaitState_",
    "gait_events": "quartic_gait::msg::dds_::GaitEvent_",
    "diagnostics": "diagnostic_msgs::msg::dds_::DiagnosticArray_",
}
SUBSCRIBED = {
    "cmd_vel": (q.Twist, "geometry_msgs::msg::dds_::Twist_"),
    "cmd_amplitude": (q.Float64, "std_msgs::msg::dds_::Float64_"),
    "clock": (q.Clock, "rosgraph_msgs::msg::dds_::Clock_"),
}


def test_discovery_topics_and_values():
    peer = q.Peer()
    readers = {name: peer.reader(name, typ, qos()) for name, (typ, qos) in q.PUBLISHED.items()}
    writers = {name: peer.writer(name, typ) for name, (typ, _) in SUBSCRIBED.items()}
    with q.NodeProcess() as node:
        q.wait_until(lambda: all(r.get_matched_publications() for r in readers.values())
                     and all(w.get_matched_subscriptions() for w in writers.values()), 20,
                     what="matching every topic")
        for name, r in readers.items():
            d = r.get_matched_publication_data(r.get_matched_publications()[0])
            assert (d.topic_name, d.type_name) == (f"rt/{name}", TYPES[name])
        for name, w in writers.items():
            d = w.get_matched_subscription_data(w.get_matched_subscriptions()[0])
            assert (d.topic_name, d.type_name) == (f"rt/{name}", SUBSCRIBED[name][1])

        q.wait_until(lambda: readers["gait_state"].take(N=1), 20, what="first gait_state")
        got = {name: [] for name in readers}

        # 4 s of the node's ticks on each per-tick topic and the diagnostics of those seconds: a
        # count, not a time (under load the peer takes them late, never with gaps).
        def enough():
            for name, r in readers.items():
                got[name].extend(q.take_all(r))
            return (all(len(got[n]) >= 4000 for n in ("gait_state", "leg_force", "com_odom"))
                    and len(got["diagnostics"]) >= 3 and len(got["gait_events"]) >= 9)

        q.wait_until(enough, 2 * q.WAIT, what="4000 ticks on each per-tick topic, 3 diagnostics, 9 events")
        assert node.alive(), node.log()

    states, forces, odoms = got["gait_state"], got["leg_force"], got["com_odom"]
    events, diags = got["gait_events"], got["diagnostics"]
    # Every sample received (reliable, deep enough for the peer's delays).
    assert len(forces) > 3000 and len(odoms) > 3000

    # Stamps on the tick grid: every tick published (the node's account), received 1 ms apart.
    q.assert_every_tick_published(node.summary)
    ns = [q.stamp_ns(s.header) for s in states]
    q.assert_ticks_received(ns, what="gait_state", diags=diags)
    assert all(s.header.frame_id == "odom" for s in states)

    # Eq. (15) against the published compression, with the default parameters.
    stance = [s for s in states if s.phase == 1]
    assert len(stance) > 300
    for s in stance:
        f = math.hypot(s.force.x, s.force.z)
        expect = q.eq15_force(s.compression, s.compression_rate)
        assert abs(f - expect) <= 1e-6 * max(1.0, abs(expect)), (f, expect, s)
        # Direction: along û = (p − p_foot)/ℓ.
        ux = (s.com_position.x - s.foot_position.x) / s.leg_length
        uz = (s.com_position.z - s.foot_position.z) / s.leg_length
        assert abs(s.force.x - expect * ux) < 1e-6 * max(1, abs(expect))
        assert abs(s.force.z - expect * uz) < 1e-6 * max(1, abs(expect))
        # The impedance fields rebuild the force (the message's promise).
        assert abs(s.stiffness - q.STIFFNESS) < 1e-9
        assert abs(s.damping - q.MASS * q.OMEGA * q.EPSILON * (s.compression**4 / q.DELTA**2 - s.compression**2)) < 1e-6
        rebuilt = s.stiffness * s.compression + s.damping * s.compression_rate
        assert abs(rebuilt - expect) <= 1e-6 * max(1.0, abs(expect))
    for s in states:
        if s.phase == 0:
            assert s.force.x == 0.0 and s.force.z == 0.0
        values = [s.com_position.x, s.com_position.z, s.com_velocity.x, s.com_velocity.z, s.compression,
                  s.compression_rate, s.damping, s.amplitude, s.commanded_speed, s.last_apex_speed]
        assert all(math.isfinite(v) for v in values)

    # leg_force and com_odom carry the same states at the same stamps.
    by_stamp = {q.stamp_ns(s.header): s for s in states}
    matched = 0
    for w in forces:
        s = by_stamp.get(q.stamp_ns(w.header))
        if s is not None:
            matched += 1
            assert w.wrench.force.x == s.force.x and w.wrench.force.z == s.force.z
    assert matched > 3000
    for o in odoms[:500]:
        s = by_stamp.get(q.stamp_ns(o.header))
        if s is not None:
            assert o.pose.pose.position.x == s.com_position.x
            assert o.twist.twist.linear.z == s.com_velocity.z
            assert o.child_frame_id == "com"

    # Events: TOUCHDOWN → LIFTOFF → APEX, increasing stamps, stride indices not decreasing.
    kinds = [e.kind for e in events]
    assert q.FALL not in kinds
    assert len(events) >= 9, kinds
    order = {q.TOUCHDOWN: q.LIFTOFF, q.LIFTOFF: q.APEX, q.APEX: q.TOUCHDOWN}
    for a, b in zip(events, events[1:]):
        assert order[a.kind] == b.kind, kinds
        assert q.stamp_ns(b.header) > q.stamp_ns(a.header)
        assert b.stride_index >= a.stride_index
        if b.kind == q.TOUCHDOWN:
            assert b.stride_index == a.stride_index + 1
    # Exact event stamps: not on the 1 ms grid in general.
    assert any(q.stamp_ns(e.header) % 1_000_000 != 0 for e in events)
    # The apex event has zero vertical velocity; touchdown puts the foot on the floor.
    for e in events:
        if e.kind == q.APEX:
            assert abs(e.com_velocity.z) < 1e-9
        if e.kind == q.TOUCHDOWN:
            assert abs(e.foot_position.z) < 1e-9

    # Diagnostics at 1 Hz with the documented keys.
    q.assert_diagnostics_at_1hz(diags)
    d = q.diag_values(diags[-1])
    for key in ("rate_hz_achieved", "jitter_p50_us", "jitter_p99_us", "jitter_max_us", "overruns",
                "dropped_samples", "rejected_commands", "commanded_speed", "actual_speed"):
        assert key in d, d
    q.assert_diagnostics_healthy(diags)
