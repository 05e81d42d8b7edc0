"""Reads a rosbag2 (MCAP) directory written by `quartic_gait simulate --bag` with two
independent readers, rosbags (AnyReader) and mcap + mcap-ros2-support, and compares every
message with the library's own trajectory.

argv:   BAG_DIR REFERENCE_JSON
        reference: {"tol": 1e-12, "frame": "odom", "hardware_id": "/quartic_gait_node",
                    "ticks": [[t, stride, phase, x, xd, y, yd, foot_x, foot_y, leg_length, s, sdot,
                               fx, fy, k, damping, l0, delta, eps, last_apex_speed, commanded], ...],
                    "events": [[t, kind, stride, x, xd, y, yd, foot_x, foot_y, angle], ...]}
stdout: {"ok": bool, "errors": [...], "readers": {"rosbags": {...counts}, "mcap": {...}}}
"""

import json
import math
import sys
from pathlib import Path

from rosbags.highlevel import AnyReader
from ruamel.yaml import YAML

EXPECTED_TYPES = {
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/leg_force': 'geometry_msgs/msg/WrenchStamped',
    '/com_odom': 'nav_msgs/msg/Odometry',
    '/gait_state': 'quartic_gait/msg/GaitState',
    '/gait_events': 'quartic_gait/msg/GaitEvent',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
}
DIAG_KEYS = [
    'rate_hz_target', 'rate_hz_achieved', 'jitter_p50_us', 'jitter_p99_us', 'jitter_max_us',
    'compute_p50_us', 'compute_p99_us', 'overruns', 'dropped_samples', 'dropped_events',
    'rejected_commands', 'faults', 'commanded_speed', 'actual_speed', 'speed_regulation',
    'regulated_strides', 'publish_errors', 'clipped_commands', 'commanded_yaw_rate', 'heading',
    'steered_strides', 'steering_clipped', 'watchdog_takeovers',
]



def same_ns(ns, t):
    """Whether the integer stamp ns is t seconds rounded to the nanosecond. A tie (t·1e9 ending
    in .5) may round either way: Rust rounds half away from zero, Python's round() to even."""
    return abs(ns - t * 1e9) <= 0.5 + 1e-3

class Checker:
    def __init__(self, ref):
        self.ref = ref
        self.tol = ref['tol']
        self.errors = []

    def fail(self, msg):
        if len(self.errors) < 50:
            self.errors.append(msg)

    def near(self, what, got, want):
        if not (abs(got - want) <= self.tol * max(1.0, abs(want))):
            self.fail(f'{what}: {got!r} != {want!r}')

    def stamp(self, what, header_stamp, t):
        ns = header_stamp.sec * 1_000_000_000 + header_stamp.nanosec
        if not same_ns(ns, t):
            self.fail(f'{what}: stamp {ns} ns != round({t!r} s)')
        return ns

    def check_stream(self, reader, msgs):
        """msgs: {topic: [(log_time_ns, msg)]} decoded by one reader."""
        ticks, events = self.ref['ticks'], self.ref['events']
        frame = self.ref['frame']
        for topic in EXPECTED_TYPES:
            if topic not in msgs:
                self.fail(f'{reader}: topic {topic} missing')
                return
        for name in ['/clock', '/leg_force', '/com_odom', '/gait_state']:
            if len(msgs[name]) != len(ticks):
                self.fail(f'{reader}: {name} has {len(msgs[name])} messages, expected {len(ticks)}')
                return
        for i, r in enumerate(ticks):
            t = r[0]
            ns_c, clock = msgs['/clock'][i]
            self.stamp(f'{reader} /clock[{i}]', clock.clock, t)
            if not same_ns(ns_c, t):
                self.fail(f'{reader} /clock[{i}]: log time {ns_c}')
            _, w = msgs['/leg_force'][i]
            self.stamp(f'{reader} /leg_force[{i}]', w.header.stamp, t)
            self.near(f'{reader} /leg_force[{i}].force.x', w.wrench.force.x, r[12])
            self.near(f'{reader} /leg_force[{i}].force.z', w.wrench.force.z, r[13])
            if w.header.frame_id != frame:
                self.fail(f'{reader} /leg_force[{i}] frame {w.header.frame_id!r}')
            _, o = msgs['/com_odom'][i]
            self.stamp(f'{reader} /com_odom[{i}]', o.header.stamp, t)
            p, v = o.pose.pose.position, o.twist.twist.linear
            for name, got, want in [('x', p.x, r[3]), ('z', p.z, r[5]), ('vx', v.x, r[4]),
                                    ('vz', v.z, r[6]), ('y', p.y, 0.0), ('vy', v.y, 0.0)]:
                self.near(f'{reader} /com_odom[{i}].{name}', got, want)
            if o.child_frame_id != 'com' or len(o.pose.covariance) != 36:
                self.fail(f'{reader} /com_odom[{i}]: child frame or covariance')
            _, g = msgs['/gait_state'][i]
            self.stamp(f'{reader} /gait_state[{i}]', g.header.stamp, t)
            if g.stride_index != r[1] or g.phase != r[2]:
                self.fail(f'{reader} /gait_state[{i}]: stride {g.stride_index} phase {g.phase}, '
                          f'expected {r[1]} {r[2]}')
            for name, got, want in [
                ('com_position.x', g.com_position.x, r[3]), ('com_velocity.x', g.com_velocity.x, r[4]),
                ('com_position.z', g.com_position.z, r[5]), ('com_velocity.z', g.com_velocity.z, r[6]),
                ('foot_position.x', g.foot_position.x, r[7]), ('foot_position.z', g.foot_position.z, r[8]),
                ('leg_length', g.leg_length, r[9]), ('compression', g.compression, r[10]),
                ('compression_rate', g.compression_rate, r[11]), ('force.x', g.force.x, r[12]),
                ('force.z', g.force.z, r[13]), ('stiffness', g.stiffness, r[14]),
                ('damping', g.damping, r[15]), ('rest_length', g.rest_length, r[16]),
                ('amplitude', g.amplitude, r[17]), ('energy_regulation', g.energy_regulation, r[18]),
                ('last_apex_speed', g.last_apex_speed, r[19]),
                ('commanded_speed', g.commanded_speed, r[20]),
            ]:
                self.near(f'{reader} /gait_state[{i}].{name}', got, want)
        ev = msgs['/gait_events']
        if len(ev) != len(events):
            self.fail(f'{reader}: /gait_events has {len(ev)} messages, expected {len(events)}')
        for i, (e, (_, m)) in enumerate(zip(events, ev)):
            self.stamp(f'{reader} /gait_events[{i}]', m.header.stamp, e[0])
            if m.kind != e[1] or m.stride_index != e[2]:
                self.fail(f'{reader} /gait_events[{i}]: kind {m.kind} stride {m.stride_index}')
            for name, got, want in [
                ('com_position.x', m.com_position.x, e[3]), ('com_velocity.x', m.com_velocity.x, e[4]),
                ('com_position.z', m.com_position.z, e[5]), ('com_velocity.z', m.com_velocity.z, e[6]),
                ('foot_position.x', m.foot_position.x, e[7]), ('foot_position.z', m.foot_position.z, e[8]),
                ('touchdown_angle', m.touchdown_angle, e[9]),
            ]:
                self.near(f'{reader} /gait_events[{i}].{name}', got, want)
        diags = msgs['/diagnostics']
        whole_seconds = math.floor(ticks[-1][0] + 1e-9)
        if len(diags) != whole_seconds:
            self.fail(f'{reader}: {len(diags)} /diagnostics, expected {whole_seconds} (1 Hz)')
        for i, (ns, d) in enumerate(diags):
            if ns != (i + 1) * 1_000_000_000:
                self.fail(f'{reader} /diagnostics[{i}] at {ns} ns')
            s = d.status[0]
            keys = [kv.key for kv in s.values]
            if keys != DIAG_KEYS or s.hardware_id != self.ref['hardware_id'] or s.level != 0:
                self.fail(f'{reader} /diagnostics[{i}]: {keys} {s.hardware_id} level {s.level}')


def read_rosbags(bag):
    out = {}
    hashes = {}
    with AnyReader([bag]) as reader:
        for c in reader.connections:
            hashes[c.topic] = (c.msgtype, reader.typestore.hash_rihs01(c.msgtype))
        for c, ts, raw in reader.messages():
            out.setdefault(c.topic, []).append((ts, reader.deserialize(raw, c.msgtype)))
    return out, hashes


def read_mcap(path):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    out = {}
    channels = {}
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        for ch in summary.channels.values():
            schema = summary.schemas[ch.schema_id]
            channels[ch.topic] = (schema.name, schema.encoding, ch.message_encoding, dict(ch.metadata))
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            out.setdefault(channel.topic, []).append((message.log_time, decoded))
    return out, channels, header.profile


def main():
    bag = Path(sys.argv[1])
    ref = json.loads(Path(sys.argv[2]).read_text())
    chk = Checker(ref)
    meta = YAML(typ='safe').load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    if meta['version'] not in (8, 9) or meta['storage_identifier'] != 'mcap':
        chk.fail(f"metadata version {meta['version']} storage {meta['storage_identifier']}")
    files = meta['relative_file_paths']
    if len(files) != 1 or not (bag / files[0]).is_file() or meta['files'][0]['path'] != files[0]:
        chk.fail(f'relative_file_paths {files}')
    topics = {t['topic_metadata']['name']: t for t in meta['topics_with_message_count']}
    if set(topics) != set(EXPECTED_TYPES):
        chk.fail(f'topics {sorted(topics)}')

    rb, rb_hashes = read_rosbags(bag)
    chk.check_stream('rosbags', rb)
    mc, channels, profile = read_mcap(bag / files[0])
    chk.check_stream('mcap', mc)
    if profile != 'ros2':
        chk.fail(f'MCAP profile {profile!r}')

    total = 0
    start, end = None, None
    for name, t in topics.items():
        tm = t['topic_metadata']
        n = t['message_count']
        total += n
        if tm['type'] != EXPECTED_TYPES.get(name) or tm['serialization_format'] != 'cdr':
            chk.fail(f'{name}: type {tm["type"]} format {tm["serialization_format"]}')
        for reader, msgs in [('rosbags', rb), ('mcap', mc)]:
            if len(msgs.get(name, [])) != n:
                chk.fail(f'{name}: metadata count {n}, {reader} read {len(msgs.get(name, []))}')
        times = [ts for ts, _ in rb.get(name, [])]
        if times:
            start = min(times) if start is None else min(start, min(times))
            end = max(times) if end is None else max(end, max(times))
        msgtype, rb_hash = rb_hashes.get(name, (None, None))
        if tm['type_description_hash'] != rb_hash:
            chk.fail(f'{name}: type_description_hash {tm["type_description_hash"]}, rosbags {rb_hash}')
        sname, senc, menc, cmeta = channels.get(name, (None, None, None, {}))
        if sname != tm['type'] or senc != 'ros2msg' or menc != 'cdr':
            chk.fail(f'{name}: MCAP schema {sname} {senc} {menc}')
        if cmeta.get('topic_type_hash') != tm['type_description_hash']:
            chk.fail(f'{name}: MCAP topic_type_hash {cmeta.get("topic_type_hash")}')
        qos_rb = YAML(typ='safe').load(cmeta.get('offered_qos_profiles', ''))
        if qos_rb != tm['offered_qos_profiles']:
            chk.fail(f'{name}: MCAP QoS {qos_rb} != metadata {tm["offered_qos_profiles"]}')
    if total != meta['message_count'] or total != meta['files'][0]['message_count']:
        chk.fail(f"message_count {meta['message_count']} vs {total}")
    if start != meta['starting_time']['nanoseconds_since_epoch']:
        chk.fail(f"starting_time {meta['starting_time']} vs {start}")
    if end - start != meta['duration']['nanoseconds']:
        chk.fail(f"duration {meta['duration']} vs {end - start}")
    ev = topics['/gait_events']['topic_metadata']['offered_qos_profiles'][0]
    if ev['durability'] != 'transient_local' or ev['depth'] != 1000:
        chk.fail(f'/gait_events QoS {ev}')

    json.dump({
        'ok': not chk.errors,
        'errors': chk.errors,
        'readers': {
            'rosbags': {k: len(v) for k, v in rb.items()},
            'mcap': {k: len(v) for k, v in mc.items()},
        },
        'message_count': total,
    }, sys.stdout)
    sys.stdout.write('\n')


if __name__ == '__main__':
    main()
