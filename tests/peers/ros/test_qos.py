"""QoS with rclpy's profiles: a best-effort (sensor-data) subscriber and a reliable one both
receive the per-tick streams, and a late transient_local subscriber gets the retained events."""

import time

import rosqg as r


def test_best_effort_and_reliable_subscribers_both_receive(peer):
    from geometry_msgs.msg import WrenchStamped
    from quartic_gait.msg import GaitState
    from rclpy.qos import qos_profile_sensor_data

    assert qos_profile_sensor_data.reliability == r.ReliabilityPolicy.BEST_EFFORT
    sensor = peer.subscribe(GaitState, "gait_state", qos_profile_sensor_data)
    sensor_force = peer.subscribe(WrenchStamped, "leg_force", qos_profile_sensor_data)
    reliable = peer.subscribe(GaitState, "gait_state", r.reliable(10000))
    with r.NodeProcess() as node:
        r.wait_until(lambda: sensor.count() and reliable.count() and sensor_force.count(), 30,
                     what="samples on both subscribers")
        sensor.take(), reliable.take(), sensor_force.take()
        time.sleep(2.0)
        be, rel, bef = sensor.take(), reliable.take(), sensor_force.take()
        assert node.alive(), node.log()
    # Reliable: every tick (consecutive 1 ms stamps). Best effort: most of them on loopback
    # (keep last 5 in rclpy's sensor-data profile; typically all of them here).
    ns = [r.stamp_ns(s.header.stamp) for s in rel]
    assert {b - a for a, b in zip(ns, ns[1:])} == {1_000_000}
    assert len(rel) > 1800, len(rel)
    assert len(be) > 0.5 * len(rel), (len(be), len(rel))
    assert len(bef) > 0.5 * len(rel), (len(bef), len(rel))
    # The same data: every best-effort sample is one of the reliable stream's.
    rel_by = {r.stamp_ns(s.header.stamp): s for s in rel}
    common = [s for s in be if r.stamp_ns(s.header.stamp) in rel_by]
    assert len(common) > 0.5 * len(be)
    for s in common:
        assert s.force.x == rel_by[r.stamp_ns(s.header.stamp)].force.x


def test_late_transient_local_subscriber_gets_retained_events(peer):
    from quartic_gait.msg import GaitEvent, GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(10))
    with r.NodeProcess() as node:
        r.wait_until(lambda: states.count(), 30, what="first gait_state")
        # A few strides (≈ 0.7 s each) before the late subscriber joins.
        time.sleep(3.0)
        joined_ns = r.stamp_ns(states.take()[-1].header.stamp)
        late = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True))
        volatile = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000))
        r.wait_until(lambda: late.count() >= 9, 20, what="retained events for the late subscriber")
        time.sleep(0.5)
        got, vol = late.take(), volatile.take()
        assert node.alive(), node.log()
    before = [e for e in got if r.stamp_ns(e.header.stamp) < joined_ns]
    # Everything since start-up (keep last 1000 ≫ the events of 3 s), in order, from stride 0.
    assert len(before) >= 9, [(e.kind, e.stride_index) for e in got]
    nxt = {r.TOUCHDOWN: r.LIFTOFF, r.LIFTOFF: r.APEX, r.APEX: r.TOUCHDOWN}
    for a, b in zip(got, got[1:]):
        assert nxt[a.kind] == b.kind
        assert r.stamp_ns(b.header.stamp) > r.stamp_ns(a.header.stamp)
    assert got[0].stride_index <= 1, got[0]
    # (A volatile subscriber joining at the same moment gets the old events as well: RustDDS
    # 0.15.1 decides what a new reader gets from the writer's durability alone
    # (rtps/writer.rs, matched_reader_update), where Fast DDS also honours the reader's.
    # Harmless for a reader of events; not asserted, reported in docs/ros2-interop.md.)
    assert vol
