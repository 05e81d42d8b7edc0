"""Fixed-layout CDR for the anchor's three high-rate messages (no ROS import here).

Why: rclpy converts every message between Python objects and C structs field by field; for
``nav_msgs/Odometry`` (two 36-element covariance arrays) that costs ~130 µs a publish, for a
``GaitState`` take ~50 µs, i.e. most of the anchor's budget at 1 kHz on two shared cores.
rclpy also publishes and takes *serialized* messages (``publish(bytes)``, raw subscriptions),
so the anchor serializes ``/clock`` and ``measured_odom`` itself, patching a few fields of a
prebuilt buffer, and reads ``gait_state`` with one ``struct.unpack_from``.

XCDR1 little endian (what rmw_fastrtps and rclpy exchange): a 4-byte encapsulation header
``00 01 00 00``, then the fields in ``.msg`` order, each aligned to its own size relative to
the end of that header; a string is a uint32 length (including the NUL) and its bytes + NUL.
``test_anchor.py`` checks every function here against rclpy's own (de)serialization.
"""
from __future__ import annotations

import struct

ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR_LE


class _Buf:
    """A CDR payload being laid out; records where each field went."""

    def __init__(self):
        self.b = bytearray()

    def align(self, n: int):
        self.b.extend(b"\x00" * ((-len(self.b)) % n))

    def put(self, fmt: str, *vals) -> int:
        self.align(struct.calcsize(fmt[-1]))
        off = len(self.b)
        self.b.extend(struct.pack("<" + fmt, *vals))
        return off

    def string(self, s: str):
        raw = s.encode() + b"\x00"
        self.put("I", len(raw))
        self.b.extend(raw)


class ClockWriter:
    """rosgraph_msgs/msg/Clock: builtin_interfaces/Time clock."""

    def __init__(self):
        self.buf = bytearray(ENCAPSULATION + b"\x00" * 8)

    def pack(self, ns: int) -> bytes:
        struct.pack_into("<iI", self.buf, 4, ns // 1_000_000_000, ns % 1_000_000_000)
        return bytes(self.buf)


class OdometryWriter:
    """nav_msgs/msg/Odometry with fixed frames; ``pack`` fills the stamp, the CoM position
    (x, y, z) and velocity (ẋ, ẏ, ż; y and ẏ are 0 for the planar robot); the orientation
    (identity: the child frame's axes are the world's, so the twist is in world axes), the
    angular velocity and the covariances (0: unknown) stay as built."""

    def __init__(self, frame_id: str, child_frame_id: str = "com"):
        b = _Buf()
        self.o_stamp = b.put("iI", 0, 0)
        b.string(frame_id)
        b.string(child_frame_id)
        self.o_pos = b.put("ddd", 0.0, 0.0, 0.0)      # pose.pose.position
        b.put("dddd", 0.0, 0.0, 0.0, 1.0)              # pose.pose.orientation
        b.put("36d", *([0.0] * 36))                    # pose.covariance
        self.o_lin = b.put("ddd", 0.0, 0.0, 0.0)      # twist.twist.linear
        b.put("ddd", 0.0, 0.0, 0.0)                    # twist.twist.angular
        b.put("36d", *([0.0] * 36))                    # twist.covariance
        self.buf = bytearray(ENCAPSULATION) + b.b

    def pack(self, ns: int, x: float, z: float, vx: float, vz: float, y: float = 0.0,
             vy: float = 0.0) -> bytes:
        buf = self.buf
        struct.pack_into("<iI", buf, 4 + self.o_stamp, ns // 1_000_000_000, ns % 1_000_000_000)
        struct.pack_into("<ddd", buf, 4 + self.o_pos, x, y, z)
        struct.pack_into("<ddd", buf, 4 + self.o_lin, vx, vy, vz)
        return bytes(buf)


# quartic_gait/msg/GaitState after its header: uint8 phase, uint64 stride_index, then 34
# float64 in this order (msg/GaitState.msg; leg_dir_* is leg_direction).
GAIT_STATE_FLOATS = (
    "com_x", "com_y", "com_z", "vel_x", "vel_y", "vel_z", "foot_x", "foot_y", "foot_z",
    "leg_length", "compression", "compression_rate", "force_x", "force_y", "force_z",
    "rest_length", "stiffness", "damping", "amplitude", "energy_regulation",
    "damping_coefficient", "vbla_mu", "gravity", "commanded_speed", "last_apex_speed",
    "robot_amplitude", "heading", "yaw_rate", "side_slip", "steering_offset",
    "robot_steering_offset", "leg_dir_x", "leg_dir_y", "leg_dir_z")
_GS = struct.Struct(f"<{len(GAIT_STATE_FLOATS)}d")


class GaitStateView:
    """The fields of one serialized ``GaitState`` the anchor uses (attribute names as the
    message's, flattened: ``com_x`` is ``com_position.x``)."""

    __slots__ = ("stamp_ns", "frame_id", "phase", "stride_index") + GAIT_STATE_FLOATS

    @property
    def floats(self) -> tuple:
        return tuple(getattr(self, f) for f in GAIT_STATE_FLOATS)


def parse_gait_state(buf) -> GaitStateView:
    """A serialized quartic_gait/msg/GaitState (bytes from a raw subscription)."""
    if bytes(buf[:2]) != b"\x00\x01":
        raise ValueError("not little-endian CDR")
    v = GaitStateView()
    sec, nsec = struct.unpack_from("<iI", buf, 4)
    v.stamp_ns = sec * 1_000_000_000 + nsec
    (n,) = struct.unpack_from("<I", buf, 12)
    v.frame_id = bytes(buf[16:16 + n - 1]).decode()
    off = 12 + n                      # payload offset of `phase` (uint8, no alignment)
    v.phase = buf[4 + off]
    off += 1
    off += (-off) % 8                 # uint64 stride_index
    (v.stride_index,) = struct.unpack_from("<Q", buf, 4 + off)
    vals = _GS.unpack_from(buf, 4 + off + 8)
    for name, x in zip(GAIT_STATE_FLOATS, vals):
        setattr(v, name, x)
    return v
