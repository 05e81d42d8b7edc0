#!/usr/bin/env python3
"""Records every topic on the ROS 2 graph into an MCAP rosbag2 (``ros2 bag record -a`` without
a ROS installation): rclpy raw subscriptions, written with ``rosbags``.

There is no rosbag2 wheel on PyPI; this is the smallest correct stand-in:

* topics are discovered every 0.2 s; each topic with a publisher gets one *raw* subscription
  (the CDR bytes as the publisher sent them, never deserialized), with the publishers' QoS
  (reliable and transient local when all of them are, as rosbag2 adapts), and one bag
  connection whose message definition comes from the ``rosbags`` Jazzy type store plus our own
  ``msg/*.msg`` (registered from the repository's files);
* the subscriptions are polled with ``take_message`` (no executor, no callback per message);
* the bag's log time is the receive time (system clock, ns), as ``ros2 bag record`` without
  ``--use-sim-time``; the messages carry their sim-time stamps.

    bag_recorder.py OUT_DIR [--msg-dir DIR] [--ready-file F]

Stops on SIGINT or SIGTERM and closes the bag (``metadata.yaml`` written). Readable with
``rosbags`` (``rosbags.highlevel.AnyReader``) and ``ros2 bag info`` / ``play``.
"""
from __future__ import annotations

import argparse
import glob
import importlib
import os
import signal
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

_stop = False


def _on_signal(_sig, _frm):
    global _stop
    _stop = True


def typestore_with(msg_dir: str):
    """The rosbags Jazzy type store plus the ``.msg`` files of ``msg_dir`` (quartic_gait/msg)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    add = {}
    for path in sorted(glob.glob(os.path.join(msg_dir, "*.msg"))):
        name = os.path.splitext(os.path.basename(path))[0]
        with open(path) as f:
            add.update(get_types_from_msg(f.read(), f"quartic_gait/msg/{name}"))
    store.register(add)
    return store


def python_type(ros_type: str):
    """The rosidl Python class of ``pkg/msg/Name`` (needed for the type support, even raw)."""
    pkg, kind, name = ros_type.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="bag directory (must not exist)")
    ap.add_argument("--msg-dir", default=os.path.join(ROOT, "msg"))
    ap.add_argument("--ready-file", help="touched once the recorder is up")
    a = ap.parse_args(argv)

    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)

    import rclpy
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)
    from rosbags.rosbag2 import StoragePlugin, Writer

    store = typestore_with(a.msg_dir)
    ctx = rclpy.Context()
    rclpy.init(args=[], context=ctx, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("anchor_bag_recorder", context=ctx, start_parameter_services=False,
                             enable_rosout=False)
    writer = Writer(a.out, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    subs = {}      # topic -> (subscription, connection)
    skipped = {}   # topic -> reason
    counts = {}
    if a.ready_file:
        open(a.ready_file, "w").close()

    def discover():
        for topic, types in node.get_topic_names_and_types():
            if topic in subs or topic in skipped:
                continue
            pubs = [p for p in node.get_publishers_info_by_topic(topic)
                    if p.node_name != "anchor_bag_recorder"]
            if not pubs:
                continue  # subscribers only (e.g. ros2-client's own /clock reader)
            ros_type = pubs[0].topic_type
            if ros_type not in store.fielddefs:
                skipped[topic] = f"type {ros_type} unknown to the type store"
                continue
            try:
                cls = python_type(ros_type)
            except (ImportError, AttributeError) as e:
                skipped[topic] = f"no Python type support for {ros_type}: {e}"
                continue
            rel = all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in pubs)
            tl = all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in pubs)
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                             reliability=ReliabilityPolicy.RELIABLE if rel
                             else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if tl
                             else DurabilityPolicy.VOLATILE)
            sub = node.create_subscription(cls, topic, lambda _m: None, qos, raw=True)
            zero = QosTime(0, 0)
            offered = Qos(QosHistory.KEEP_LAST, 1000,
                          QosReliability.RELIABLE if rel else QosReliability.BEST_EFFORT,
                          QosDurability.TRANSIENT_LOCAL if tl else QosDurability.VOLATILE,
                          zero, zero, QosLiveliness.AUTOMATIC, zero, False)
            conn = writer.add_connection(topic, ros_type, typestore=store,
                                         offered_qos_profiles=[offered])
            subs[topic] = (sub, conn)
            counts[topic] = 0

    last_discovery = 0.0
    try:
        while not _stop:
            now = time.monotonic()
            if now - last_discovery > 0.2:
                discover()
                last_discovery = now
            n = 0
            for topic, (sub, conn) in subs.items():
                with sub.handle:
                    while True:
                        r = sub.handle.take_message(sub.msg_type, True)
                        if r is None:
                            break
                        writer.write(conn, time.time_ns(), r[0])
                        counts[topic] += 1
                        n += 1
            if n == 0:
                time.sleep(0.001)
    finally:
        writer.close()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        summary = ", ".join(f"{t} {c}" for t, c in sorted(counts.items()))
        print(f"bag_recorder: {a.out}: {summary}", file=sys.stderr)
        for t, why in skipped.items():
            print(f"bag_recorder: skipped {t}: {why}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
