"""QoS with rclpy's profiles: a best-effort (sensor-data) subscriber and a reliable one both
receive the per-tick streams, and a late transient_local subscriber gets the retained events."""

import rosqg as r


def test_best_effort_and_reliable_subscribers_both_receive(peer):
    from geometry_msgs.msg import WrenchStamped
    from quartic_gait.msg import GaitState
    from rclpy.qos import qos_profile_sensor_data

    assert qos_profile_sensor_data.reliability == r.ReliabilityPolicy.BEST_EFFORT
    sensor = peer.subscribe(GaitState, "gait_state", qos_profile_sensor_data)
    sensor_force = peer.subscribe(WrenchStamped, "leg_force", qos_profile_sensor_data)
    reliable = peer.subscribe(GaitState, "gait_state", r.reliable(20000))
    with r.NodeProcess() as node:
        r.wait_until(lambda: sensor.count() and reliable.count() and sensor_force.count(),
                     what="samples on both subscribers")
        sensor.take(), reliable.take(), sensor_force.take()

        # Until each has its share: 1000 ticks on the reliable one, 100 on each best-effort one
        # (keep last 5: how many arrive depends on how fast this peer takes them, which under load
        # is a fraction of the 1 kHz), and the reliable stream past the 100th best-effort sample,
        # so that those are compared with it.
        def enough():
            be = sensor.peek()
            return (reliable.count() >= 1000 and len(be) >= 100 and sensor_force.count() >= 100
                    and r.stamp_ns(reliable.peek()[-1].header.stamp) >= r.stamp_ns(be[99].header.stamp))

        r.wait_until(enough, 2 * r.WAIT, what="1000 reliable and 100 best-effort samples of each topic")
        be, rel, bef = sensor.take(), reliable.take(), sensor_force.take()
        assert node.alive(), node.log()
    # Reliable: every tick (consecutive 1 ms stamps; the node published every one).
    r.assert_every_tick_published(node.summary)
    r.assert_ticks_received(r.tick_stamps(rel), what="reliable gait_state")
    # Best effort: what arrives is the node's ticks in order (later ones may be missing).
    for name, msgs in (("best-effort gait_state", be), ("best-effort leg_force", bef)):
        ns = r.tick_stamps(msgs)
        assert all(b > a and (b - a) % 1_000_000 == 0 for a, b in zip(ns, ns[1:])), name
    # The same data: the best-effort samples of the reliable stream's stamps equal its.
    rel_by = {r.stamp_ns(s.header.stamp): s for s in rel}
    common = [s for s in be if r.stamp_ns(s.header.stamp) in rel_by]
    assert len(common) >= 75, (len(common), len(be))
    for s in common:
        t = r.stamp_ns(s.header.stamp)
        assert s.force.x == rel_by[t].force.x and s.com_position.x == rel_by[t].com_position.x


def test_late_transient_local_subscriber_gets_retained_events(peer):
    from quartic_gait.msg import GaitEvent, GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(10))
    with r.NodeProcess() as node:
        r.wait_until(lambda: states.count(), what="first gait_state")
        # A few strides (≈ 0.7 s each) of the node's time before the late subscriber joins.
        first_ns = r.stamp_ns(states.peek()[0].header.stamp)
        r.wait_until(lambda: r.stamp_ns(states.peek()[-1].header.stamp) >= first_ns + 3_000_000_000,
                     what="3 s of ticks")
        joined_ns = r.stamp_ns(states.take()[-1].header.stamp)
        late = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True))
        volatile = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000))
        r.wait_until(lambda: len([e for e in late.peek() if r.stamp_ns(e.header.stamp) < joined_ns]) >= 9,
                     what="retained events for the late subscriber")
        r.wait_until(lambda: volatile.count(), what="events on the volatile subscriber")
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
