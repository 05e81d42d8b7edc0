"""Shared helpers for the DDS peer tests of quartic_gait_node.

The peer is Eclipse Cyclone DDS (PyPI `cyclonedds`, the DDS of rmw_cyclonedds_cpp), with the ROS 2
naming rules: topics `rt/<name>`, types `pkg::msg::dds_::Type_`, XCDR1 (plain CDR).

Environment:
  QG_NODE_BIN   path of the quartic_gait_node binary (default: target/release, then target/debug)
  QG_DOMAIN_ID  DDS domain of the tests (default 77)
Traffic stays on loopback: run inside `tests/netns_run.sh` (private network namespace), and
both sides are configured for 127.0.0.1 only anyway.
"""


import json
import math
import os
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOMAIN = int(os.environ.get("QG_DOMAIN_ID", "77"))

CYCLONE_CONFIG = """<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1" multicast="true"/></Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery><Peers><Peer address="127.0.0.1"/></Peers><ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex></Discovery>
  </Domain>
</CycloneDDS>
"""
os.environ.setdefault("CYCLONEDDS_URI", CYCLONE_CONFIG)

from cyclonedds.core import Policy, Qos  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.idl import IdlStruct  # noqa: E402
from cyclonedds.internal import InvalidSample  # noqa: E402
import cyclonedds.idl.types as t  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402

# Waits and checks on the node's stamps and counters, shared with the rclpy peers
# (tests/peers/ros/node_checks.py, on PYTHONPATH).
from node_checks import (WAIT, assert_contiguous, assert_diagnostics_at_1hz,  # noqa: E402,F401
                         assert_diagnostics_healthy, assert_every_tick_published,
                         assert_ticks_received, header_ns, wait_until)
from node_checks import diagnostics_values as diag_values  # noqa: E402,F401

# The default model (RunningParams::marathon) and node parameters.
MASS, LEG, STIFFNESS, EPSILON, DELTA, MU, GRAVITY = 55.17, 1.0, 9824.0, 5.0, 0.1219, 0.493, 9.81
OMEGA = math.sqrt(STIFFNESS / MASS)
ALPHA = GRAVITY * MASS / STIFFNESS  # same operations as RunningParams::alpha


def dds(pkg: str, name: str, kind: str = "msg") -> str:
    return f"{pkg}::{kind}::dds_::{name}_"


# ---- message types (field order = .msg order) ----
@dataclass
class Time(IdlStruct, typename=dds("builtin_interfaces", "Time")):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header(IdlStruct, typename=dds("std_msgs", "Header")):
    stamp: Time
    frame_id: str


@dataclass
class Float64(IdlStruct, typename=dds("std_msgs", "Float64")):
    data: t.float64


@dataclass
class Point(IdlStruct, typename=dds("geometry_msgs", "Point")):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Vector3(IdlStruct, typename=dds("geometry_msgs", "Vector3")):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Quaternion(IdlStruct, typename=dds("geometry_msgs", "Quaternion")):
    x: t.float64
    y: t.float64
    z: t.float64
    w: t.float64


@dataclass
class Pose(IdlStruct, typename=dds("geometry_msgs", "Pose")):
    position: Point
    orientation: Quaternion


@dataclass
class PoseWithCovariance(IdlStruct, typename=dds("geometry_msgs", "PoseWithCovariance")):
    pose: Pose
    covariance: t.array[t.float64, 36]


@dataclass
class Twist(IdlStruct, typename=dds("geometry_msgs", "Twist")):
    linear: Vector3
    angular: Vector3


@dataclass
class TwistWithCovariance(IdlStruct, typename=dds("geometry_msgs", "TwistWithCovariance")):
    twist: Twist
    covariance: t.array[t.float64, 36]


@dataclass
class Wrench(IdlStruct, typename=dds("geometry_msgs", "Wrench")):
    force: Vector3
    torque: Vector3


@dataclass
class WrenchStamped(IdlStruct, typename=dds("geometry_msgs", "WrenchStamped")):
    header: Header
    wrench: Wrench


@dataclass
class Odometry(IdlStruct, typename=dds("nav_msgs", "Odometry")):
    header: Header
    child_frame_id: str
    pose: PoseWithCovariance
    twist: TwistWithCovariance


@dataclass
class KeyValue(IdlStruct, typename=dds("diagnostic_msgs", "KeyValue")):
    key: str
    value: str


@dataclass
class DiagnosticStatus(IdlStruct, typename=dds("diagnostic_msgs", "DiagnosticStatus")):
    level: t.uint8
    name: str
    message: str
    hardware_id: str
    values: t.sequence[KeyValue]


@dataclass
class DiagnosticArray(IdlStruct, typename=dds("diagnostic_msgs", "DiagnosticArray")):
    header: Header
    status: t.sequence[DiagnosticStatus]


@dataclass
class Transform(IdlStruct, typename=dds("geometry_msgs", "Transform")):
    translation: Vector3
    rotation: Quaternion


@dataclass
class TransformStamped(IdlStruct, typename=dds("geometry_msgs", "TransformStamped")):
    header: Header
    child_frame_id: str
    transform: Transform


@dataclass
class TFMessage(IdlStruct, typename=dds("tf2_msgs", "TFMessage")):
    transforms: t.sequence[TransformStamped]


@dataclass
class Clock(IdlStruct, typename=dds("rosgraph_msgs", "Clock")):
    clock: Time


@dataclass
class Log(IdlStruct, typename=dds("rcl_interfaces", "Log")):
    stamp: Time
    level: t.uint8
    name: str
    msg: str
    file: str
    function: str
    line: t.uint32


@dataclass
class GaitState(IdlStruct, typename=dds("quartic_gait", "GaitState")):
    header: Header
    phase: t.uint8
    stride_index: t.uint64
    com_position: Point
    com_velocity: Vector3
    foot_position: Point
    leg_length: t.float64
    compression: t.float64
    compression_rate: t.float64
    force: Vector3
    rest_length: t.float64
    stiffness: t.float64
    damping: t.float64
    amplitude: t.float64
    energy_regulation: t.float64
    damping_coefficient: t.float64
    vbla_mu: t.float64
    gravity: t.float64
    commanded_speed: t.float64
    last_apex_speed: t.float64
    robot_amplitude: t.float64
    heading: t.float64
    yaw_rate: t.float64
    side_slip: t.float64
    steering_offset: t.float64
    robot_steering_offset: t.float64
    leg_direction: Vector3


@dataclass
class GaitEvent(IdlStruct, typename=dds("quartic_gait", "GaitEvent")):
    header: Header
    kind: t.uint8
    stride_index: t.uint64
    com_position: Point
    com_velocity: Vector3
    foot_position: Point
    touchdown_angle: t.float64
    position_correction: Vector3
    velocity_correction: Vector3
    heading: t.float64
    steering_offset: t.float64


TOUCHDOWN, LIFTOFF, APEX, FALL, RESYNC = 0, 1, 2, 3, 4

# ---- rcl_interfaces parameter services (Fast DDS request layout: no header in the payload) ----
@dataclass
class ParameterValue(IdlStruct, typename=dds("rcl_interfaces", "ParameterValue")):
    type: t.uint8
    bool_value: bool
    integer_value: t.int64
    double_value: t.float64
    string_value: str
    byte_array_value: t.sequence[t.uint8]
    bool_array_value: t.sequence[bool]
    integer_array_value: t.sequence[t.int64]
    double_array_value: t.sequence[t.float64]
    string_array_value: t.sequence[str]


def pdouble(x: float) -> ParameterValue:
    return ParameterValue(3, False, 0, x, "", [], [], [], [], [])


@dataclass
class Parameter(IdlStruct, typename=dds("rcl_interfaces", "Parameter")):
    name: str
    value: ParameterValue


@dataclass
class SetParametersResult(IdlStruct, typename=dds("rcl_interfaces", "SetParametersResult")):
    successful: bool
    reason: str


@dataclass
class GetParametersRequest(IdlStruct, typename=dds("rcl_interfaces", "GetParameters_Request", "srv")):
    names: t.sequence[str]


@dataclass
class GetParametersResponse(IdlStruct, typename=dds("rcl_interfaces", "GetParameters_Response", "srv")):
    values: t.sequence[ParameterValue]


@dataclass
class SetParametersRequest(IdlStruct, typename=dds("rcl_interfaces", "SetParameters_Request", "srv")):
    parameters: t.sequence[Parameter]


@dataclass
class SetParametersResponse(IdlStruct, typename=dds("rcl_interfaces", "SetParameters_Response", "srv")):
    results: t.sequence[SetParametersResult]


@dataclass
class ListParametersResult(IdlStruct, typename=dds("rcl_interfaces", "ListParametersResult")):
    names: t.sequence[str]
    prefixes: t.sequence[str]


@dataclass
class ListParametersRequest(IdlStruct, typename=dds("rcl_interfaces", "ListParameters_Request", "srv")):
    prefixes: t.sequence[str]
    depth: t.uint64


@dataclass
class ListParametersResponse(IdlStruct, typename=dds("rcl_interfaces", "ListParameters_Response", "srv")):
    result: ListParametersResult


@dataclass
class FloatingPointRange(IdlStruct, typename=dds("rcl_interfaces", "FloatingPointRange")):
    from_value: t.float64
    to_value: t.float64
    step: t.float64


@dataclass
class IntegerRange(IdlStruct, typename=dds("rcl_interfaces", "IntegerRange")):
    from_value: t.int64
    to_value: t.int64
    step: t.uint64


@dataclass
class ParameterDescriptor(IdlStruct, typename=dds("rcl_interfaces", "ParameterDescriptor")):
    name: str
    type: t.uint8
    description: str
    additional_constraints: str
    read_only: bool
    dynamic_typing: bool
    floating_point_range: t.sequence[FloatingPointRange]
    integer_range: t.sequence[IntegerRange]


@dataclass
class DescribeParametersRequest(IdlStruct, typename=dds("rcl_interfaces", "DescribeParameters_Request", "srv")):
    names: t.sequence[str]


@dataclass
class DescribeParametersResponse(IdlStruct, typename=dds("rcl_interfaces", "DescribeParameters_Response", "srv")):
    descriptors: t.sequence[ParameterDescriptor]


# ---- QoS ----
XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)


def qos_reliable(depth: int = 10, transient_local: bool = False) -> Qos:
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)),
        Policy.Durability.TransientLocal if transient_local else Policy.Durability.Volatile,
        Policy.History.KeepLast(depth),
        XCDR1,
    )


# Topics the node publishes: name → (type, QoS of our reader).
PUBLISHED = {
    "leg_force": (WrenchStamped, lambda: qos_reliable(20000)),
    "com_odom": (Odometry, lambda: qos_reliable(20000)),
    "gait_state": (GaitState, lambda: qos_reliable(20000)),
    "gait_events": (GaitEvent, lambda: qos_reliable(1000, transient_local=True)),
    "diagnostics": (DiagnosticArray, lambda: qos_reliable(10)),
}


def qos_rosout() -> Qos:
    """A /rosout reader's QoS: reliable and transient-local, what `ros2 topic echo /rosout`
    picks for a transient-local publisher. The node's /rosout writer (ros2-client's) is reliable and
    transient-local with a history of 1 and a 10 s lifespan, so a reader it matches only after a
    warning (discovery on a loaded machine) still gets the latest line; a volatile one gets
    nothing written before the match. A test also waits for the reader to match the node's
    writer before causing the line it looks for."""
    return qos_reliable(1000, transient_local=True)


class Peer:
    """A Cyclone DDS participant on the test domain."""

    def __init__(self, domain: int = DOMAIN):
        self.dp = DomainParticipant(domain)
        self.topics: dict[str, Topic] = {}

    def topic(self, name: str, typ) -> Topic:
        key = f"{name}:{typ.__name__}"
        if key not in self.topics:
            self.topics[key] = Topic(self.dp, name, typ)
        return self.topics[key]

    def reader(self, ros_name: str, typ, qos: Qos | None = None) -> DataReader:
        return DataReader(self.dp, self.topic(f"rt/{ros_name.lstrip('/')}", typ), qos=qos or qos_reliable())

    def writer(self, ros_name: str, typ, qos: Qos | None = None) -> DataWriter:
        return DataWriter(self.dp, self.topic(f"rt/{ros_name.lstrip('/')}", typ), qos=qos or qos_reliable())

    def close(self):
        self.topics.clear()
        self.dp = None


def take_all(reader: DataReader, n: int = 10000, rounds: int = 4) -> list:
    """What the reader holds: takes of up to `n` until one comes back short, at most `rounds`
    (more than any reader's depth here). Bounded: on a loaded machine samples can arrive about
    as fast as this peer decodes them, and "until empty" then takes minutes."""
    out = []
    for _ in range(rounds):
        got = reader.take(N=n)
        # An InvalidSample (an instance disposed or unregistered, as when the node's writer goes
        # away) is a dataclass too: test for it by type, or it reaches code that reads fields.
        out.extend(s for s in got if not isinstance(s, InvalidSample))
        if len(got) < n:
            break
    return out


def resend_until(send, poll, timeout: float = 10.0, every: float = 1.0, what: str = "reply"):
    """Calls `send()`, then polls `poll()` until it returns a truthy value; sends again every
    `every` seconds, all bounded by `timeout`. For service requests: a peer's own endpoint
    matches do not say the node's reply writer has matched its reader yet, and a volatile
    reply written before that is lost (the service race of any DDS client, rcl's too)."""
    end = time.monotonic() + timeout
    while True:
        send()
        resend_at = min(end, time.monotonic() + every)
        while time.monotonic() < resend_at:
            v = poll()
            if v:
                return v
            time.sleep(0.05)
        if time.monotonic() >= end:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def stamp_s(h: Header) -> float:
    return h.stamp.sec + h.stamp.nanosec * 1e-9


def stamp_ns(h: Header) -> int:
    return h.stamp.sec * 1_000_000_000 + h.stamp.nanosec


def node_binary() -> str:
    env = os.environ.get("QG_NODE_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "quartic_gait_node"
        if p.exists():
            return str(p)
    raise RuntimeError("set QG_NODE_BIN or build: cargo build --release --bin quartic_gait_node")


@dataclass
class NodeProcess:
    """The node as a child process; always stopped on exit (SIGINT, then SIGKILL)."""

    args: list[str] = field(default_factory=list)
    env: dict[str, str] = field(default_factory=dict)
    proc: subprocess.Popen | None = None
    log_path: str = ""
    summary: dict | None = None
    returncode: int | None = None

    def __enter__(self) -> "NodeProcess":
        fd, self.log_path = tempfile.mkstemp(prefix="qg_node_", suffix=".log")
        os.close(fd)
        env = dict(os.environ)
        env.update({"ROS_DOMAIN_ID": str(DOMAIN), "ROS_LOCALHOST_ONLY": "1"})
        env.update(self.env)
        self._log = open(self.log_path, "wb")
        self.proc = subprocess.Popen([node_binary(), *self.args], env=env, stdout=self._log, stderr=subprocess.STDOUT)
        return self

    def log(self) -> str:
        try:
            return Path(self.log_path).read_text(errors="replace")
        except OSError:
            return ""

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def stop(self, timeout: float = 10.0) -> int | None:
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)
        self.returncode = self.proc.returncode
        self._log.close()
        for line in self.log().splitlines():
            if line.startswith("QG_SUMMARY "):
                self.summary = json.loads(line[len("QG_SUMMARY "):])
        return self.returncode

    def __exit__(self, *exc):
        self.stop()
        try:
            os.unlink(self.log_path)
        except OSError:
            pass
        return False


def run_node_to_exit(args: list[str], timeout: float = 30.0, env: dict | None = None) -> tuple[int, str]:
    """Runs the node expecting it to exit by itself (bad configuration); kills it at `timeout`."""
    e = dict(os.environ)
    e.update({"ROS_DOMAIN_ID": str(DOMAIN), "ROS_LOCALHOST_ONLY": "1"})
    e.update(env or {})
    try:
        p = subprocess.run([node_binary(), *args], env=e, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired as ex:
        raise AssertionError(f"the node did not exit within {timeout} s") from ex
    return p.returncode, (p.stdout + p.stderr).decode(errors="replace")


def eq15_force(s: float, sdot: float) -> float:
    """Leg force magnitude of eq. (15): m·ω·ε·(s⁴/δ² − s²)·ṡ + m·ω²·s (default parameters)."""
    return MASS * OMEGA * EPSILON * (s**4 / DELTA**2 - s**2) * sdot + MASS * OMEGA**2 * s
