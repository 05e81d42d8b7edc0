"""The peer records the node's samples into rosbag2 bags (MCAP and sqlite3) with `rosbags`,
which reads them back with its Jazzy typestore plus our `.msg` definitions.

The recorded bytes are the plain-CDR (XCDR1) serialization of each received sample; rosbags
decodes them independently of both the node and Cyclone.
"""

import math
import tempfile
from pathlib import Path

import pytest
from rosbags.rosbag2 import Reader, Writer
from rosbags.rosbag2.enums import StoragePlugin
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

import qg_peer as q

TOPICS = {
    "/leg_force": ("geometry_msgs/msg/WrenchStamped", q.WrenchStamped),
    "/com_odom": ("nav_msgs/msg/Odometry", q.Odometry),
    "/gait_state": ("quartic_gait/msg/GaitState", q.GaitState),
    "/gait_events": ("quartic_gait/msg/GaitEvent", q.GaitEvent),
    "/diagnostics": ("diagnostic_msgs/msg/DiagnosticArray", q.DiagnosticArray),
}


def typestore():
    ts = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name in ("GaitState", "GaitEvent"):
        text = (q.ROOT / "msg" / f"{name}.msg").read_text()
        types.update(get_types_from_msg(text, f"quartic_gait/msg/{name}"))
    ts.register(types)
    return ts


@pytest.fixture(scope="module")
def recorded():
    peer = q.Peer()
    readers = {}
    for topic, (_, typ) in TOPICS.items():
        qos = q.qos_reliable(1000, transient_local=True) if topic == "/gait_events" else q.qos_reliable(5000)
        readers[topic] = peer.reader(topic, typ, qos)
    with q.NodeProcess() as node:
        q.wait_until(lambda: readers["/gait_state"].take(N=1), 20, what="first gait_state")
        data = {topic: [] for topic in TOPICS}

        # 2.5 s of ticks on each per-tick topic (a count: under load they come late), the events
        # of those strides and a diagnostics window.
        def enough():
            for topic, r in readers.items():
                data[topic].extend(q.take_all(r))
            return (all(len(data[t]) >= 2500 for t in ("/leg_force", "/com_odom", "/gait_state"))
                    and len(data["/gait_events"]) >= 3 and data["/diagnostics"])

        q.wait_until(enough, what="2500 ticks per topic, 3 events, a diagnostics window")
        assert node.alive(), node.log()
    return data


@pytest.mark.parametrize("plugin", [StoragePlugin.MCAP, StoragePlugin.SQLITE3])
def test_record_and_read_back(recorded, plugin):
    ts = typestore()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bag"
        with Writer(path, version=9, storage_plugin=plugin) as w:
            conns = {t: w.add_connection(t, mt, typestore=ts) for t, (mt, _) in TOPICS.items()}
            count = 0
            for topic, samples in recorded.items():
                for s in samples:
                    raw = s.serialize(use_version_2=False)
                    w.write(conns[topic], q.stamp_ns(s.header), raw)
                    count += 1
        assert count > 2000
        back = {t: [] for t in TOPICS}
        with Reader(path) as r:
            assert {c.topic for c in r.connections} == set(TOPICS)
            for conn, stamp, raw in r.messages():
                back[conn.topic].append((stamp, ts.deserialize_cdr(raw, conn.msgtype)))
    for topic, samples in recorded.items():
        assert len(back[topic]) == len(samples), topic
    for (stamp, m), s in zip(back["/gait_state"], recorded["/gait_state"]):
        assert stamp == q.stamp_ns(s.header)
        assert m.header.stamp.sec == s.header.stamp.sec and m.header.stamp.nanosec == s.header.stamp.nanosec
        assert m.stride_index == s.stride_index and m.phase == s.phase
        assert m.compression == s.compression and m.damping == s.damping
        assert m.force.x == s.force.x and m.force.z == s.force.z
        assert m.last_apex_speed == s.last_apex_speed and math.isfinite(m.last_apex_speed)
    for (_, m), s in zip(back["/leg_force"], recorded["/leg_force"]):
        assert m.wrench.force.z == s.wrench.force.z
    for (_, m), s in zip(back["/com_odom"], recorded["/com_odom"]):
        assert m.pose.pose.position.x == s.pose.pose.position.x
        assert m.child_frame_id == "com"
    for (_, m), s in zip(back["/gait_events"], recorded["/gait_events"]):
        assert m.kind == s.kind and m.touchdown_angle == s.touchdown_angle
    assert back["/diagnostics"], "at least one diagnostics message recorded"


def test_type_hashes_of_our_messages_are_rihs01():
    ts = typestore()
    for name in ("GaitState", "GaitEvent"):
        h = ts.hash_rihs01(f"quartic_gait/msg/{name}")
        assert h.startswith("RIHS01_") and len(h) == 7 + 64
