"""Faults and edge cases: a peer that leaves and rejoins gets data again; simulated time from
/clock (rosgraph_msgs/Clock) drives the loop; a malformed parameter file, an unknown parameter
or an invalid value stops the node with exit code 2 and a message naming the problem.
"""

import gc
import os
import tempfile
import time

import qg_peer as q


def test_peer_leaves_and_rejoins():
    with q.NodeProcess() as node:
        peer = q.Peer()
        r = peer.reader("gait_state", q.GaitState, q.qos_reliable(100))
        q.wait_until(lambda: q.take_all(r), 20, what="data for the first peer")
        del r
        peer.close()
        del peer
        gc.collect()
        time.sleep(2.0)
        assert node.alive(), node.log()
        peer2 = q.Peer()
        r2 = peer2.reader("gait_state", q.GaitState, q.qos_reliable(5000))
        got = q.wait_until(lambda: q.take_all(r2), 20, what="data after rejoining")
        assert got
        more: list = []
        q.wait_until(lambda: more.extend(q.take_all(r2)) or len(more) >= 1000, what="1000 ticks after rejoining")
        q.assert_ticks_received([q.stamp_ns(s.header) for s in more], what="gait_state after rejoining")
        assert node.alive(), node.log()


def test_sim_time_drives_the_loop():
    peer = q.Peer()
    clock_w = peer.writer("clock", q.Clock, q.qos_reliable(1))
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
    t0 = 1000 * 1_000_000_000
    with q.NodeProcess(args=["--ros-args", "-p", "use_sim_time:=true"]) as node:
        q.wait_until(lambda: clock_w.get_matched_subscriptions() and states_r.get_matched_publications(), 20,
                     what="clock reader and gait_state writer")
        # Nothing is published before the first /clock.
        time.sleep(0.5)
        assert not q.take_all(states_r)
        # The node's /clock reader is best effort, keep last 1: a value written once can be lost
        # or overwritten before the node takes it, so the first and the last values are held
        # (written again) until the node's stamps show it has them.
        sim = t0
        states = q.resend_until(lambda: clock_w.write(q.Clock(q.Time(sim // 1_000_000_000, 0))),
                                lambda: q.take_all(states_r), q.WAIT, every=0.01, what="the first tick")
        for _ in range(300):  # 300 × 5 ms of sim time, at about 2× real time
            sim += 5_000_000
            clock_w.write(q.Clock(q.Time(sim // 1_000_000_000, sim % 1_000_000_000)))
            time.sleep(0.0025)
        last = sim
        q.resend_until(lambda: clock_w.write(q.Clock(q.Time(last // 1_000_000_000, last % 1_000_000_000))),
                       lambda: states.extend(q.take_all(states_r)) or
                       (states and q.stamp_ns(states[-1].header) >= last), q.WAIT, every=0.01,
                       what="the tick of the last /clock")
        diags: list = []
        q.wait_until(lambda: diags.extend(q.take_all(diag_r)) or
                     [d for d in diags if q.stamp_ns(d.header) == last], what="diagnostics at the last /clock")
        states.extend(q.take_all(states_r))
        assert node.alive(), node.log()
    # /diagnostics is stamped with sim time too: 0 before the first /clock (as rclcpp), then the
    # latest /clock value; never the system time.
    dstamps = [q.stamp_ns(d.header) for d in diags]
    assert dstamps, "no diagnostics"
    assert all(d == 0 or t0 <= d <= last for d in dstamps), dstamps
    assert any(t0 <= d <= last for d in dstamps), dstamps
    # One tick per simulated ms from the first /clock to the last, none beyond.
    ns = [q.stamp_ns(s.header) for s in states]
    assert (ns[0], ns[-1]) == (t0, last), (ns[0], ns[-1], t0, last)
    q.assert_contiguous(ns, what="gait_state under simulated time")


def test_malformed_params_file_exits_naming_file_and_line():
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write("/**:\n  ros__parameters:\n    amplitude: 0.13\n    mass: [1, 2\n")
        path = f.name
    try:
        code, out = q.run_node_to_exit(["--ros-args", "--params-file", path])
    finally:
        os.unlink(path)
    assert code == 2, out
    assert f"{path}:" in out, out


def test_unknown_parameter_is_an_error():
    code, out = q.run_node_to_exit(["--ros-args", "-p", "no_such_parameter:=1.0"])
    assert code == 2, out
    assert "unknown parameter" in out and "no_such_parameter" in out, out


def test_invalid_value_says_why():
    code, out = q.run_node_to_exit(["--ros-args", "-p", "amplitude:=0.01"])
    assert code == 2, out
    assert "amplitude" in out and "α" in out, out


def test_params_file_namespace_and_remap_are_applied():
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write("/robot/quartic_gait_node:\n  ros__parameters:\n    amplitude: 0.13\n    world_frame: world\n"
                "    publish_tf: true\n")
        path = f.name
    peer = q.Peer()
    states_r = peer.reader("remapped_state", q.GaitState, q.qos_reliable(100))
    tf_r = peer.reader("tf", q.TFMessage, q.qos_reliable(100))
    try:
        with q.NodeProcess(args=["--ros-args", "--params-file", path, "-r", "__ns:=/robot", "-r", "gait_state:=/remapped_state"]) as node:
            got = q.wait_until(lambda: q.take_all(states_r), 20, what="gait_state")
            tfs = q.wait_until(lambda: q.take_all(tf_r), 20, what="/tf")
            assert node.alive(), node.log()
    finally:
        os.unlink(path)
    assert got[-1].amplitude == 0.13
    assert got[-1].header.frame_id == "world"
    t = tfs[-1].transforms[0]
    assert (t.header.frame_id, t.child_frame_id) == ("world", "com")
    assert t.transform.translation.z > 0.5
