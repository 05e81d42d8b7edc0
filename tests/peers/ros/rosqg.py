"""Shared helpers of the rclpy peer tests: real ROS 2 Jazzy (rclpy on rcl and rmw_fastrtps_cpp,
from the PyPI wheels) against the running quartic_gait_node.

The peer uses rosidl's own generated Python types: ours (quartic_gait/msg) from the colcon build of
.ci/ros_venv.sh, the others from the ros-jazzy-* wheels. Run inside tests/netns_run.sh (private
network namespace with only loopback); tests/node_rclpy.rs sets the environment:

  QG_NODE_BIN       path of the quartic_gait_node binary (default: target/release, then debug)
  QG_ROS_DOMAIN_ID  ROS domain of these tests (default 78; the Cyclone peer tests use 77)

Every wait is bounded; every node process is stopped (SIGINT, then SIGKILL) when its `with`
block ends, whatever happened inside it.
"""

import json
import math
import os
import re
import signal
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

# The node's name: the one place is node_name.py (shared with the Cyclone peer test).
from node_name import NAMESPACE, NODE_NAME, fqn, logger_name  # noqa: E402,F401
# Waits and checks on the node's stamps and counters, shared with the Cyclone peers.
from node_checks import (WAIT, assert_contiguous, assert_diagnostics_at_1hz,  # noqa: E402,F401
                         assert_diagnostics_healthy, assert_every_tick_published,
                         assert_ticks_received, header_ns, wait_until)
from node_checks import diagnostics_values as diag_values  # noqa: E402,F401

ROOT = Path(__file__).resolve().parents[3]
DOMAIN = int(os.environ.get("QG_ROS_DOMAIN_ID", "78"))
# rcl reads the domain at rclpy.init; set it before anything initialises.
os.environ["ROS_DOMAIN_ID"] = str(DOMAIN)

import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import (  # noqa: E402
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

# The default model (RunningParams::marathon) and node parameters.
MASS, LEG, STIFFNESS, EPSILON, DELTA, MU, GRAVITY = 55.17, 1.0, 9824.0, 5.0, 0.1219, 0.493, 9.81
OMEGA = math.sqrt(STIFFNESS / MASS)
ALPHA = GRAVITY * MASS / STIFFNESS
RATE_HZ = 1000.0

# GaitEvent kinds and GaitState phases (msg/*.msg).
TOUCHDOWN, LIFTOFF, APEX, FALL = 0, 1, 2, 3
FLIGHT, STANCE = 0, 1

# Every declared parameter (src/node/config.rs), model ones first.
MODEL_PARAMETERS = ["mass", "leg_length", "stiffness", "energy_regulation", "amplitude", "vbla_mu", "gravity"]
NODE_PARAMETERS = ["rate_hz", "world_frame", "use_sim_time", "min_speed", "max_speed",
                   "realtime_priority", "lock_memory", "publish_tf"]


# ---- QoS of the peer's endpoints ----
def reliable(depth: int = 10, transient_local: bool = False) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if transient_local else DurabilityPolicy.VOLATILE,
    )


def best_effort(depth: int = 5) -> QoSProfile:
    """rclpy's sensor-data profile (best effort, keep last 5) with a chosen depth."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.VOLATILE,
    )


# ---- time ----
def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def wait_count(collector, n: int, timeout: float = WAIT, what: str = "samples"):
    """Waits until `collector` holds at least `n` messages (bounded); returns the count."""
    return wait_until(lambda: collector.count() >= n and collector.count(), timeout, what=f"{n} {what}")


def tick_stamps(msgs) -> list[int]:
    """The header stamps (ns) of stamped messages."""
    return [header_ns(m) for m in msgs]


# ---- the rclpy peer ----
def _header_ns_or_none(msg):
    return header_ns(msg) if hasattr(msg, "header") else None


class Collector:
    """Messages of one subscription, appended by the executor thread, with their stamps.

    The stamp (ns) of each message is read once, as it arrives, by `stamp` (the header's by
    default; None for a message without one), so that a wait on stamps costs the waiting
    thread a copy of a list of ints, not a pass over every message received so far: under load
    such a pass, every poll, took the GIL from the executor thread and slowed what it waited for.
    """

    def __init__(self, stamp=None):
        self._lock = threading.Lock()
        self._msgs = []
        self._ns = []
        self._stamp = stamp or _header_ns_or_none

    def __call__(self, msg):
        ns = self._stamp(msg)
        with self._lock:
            self._msgs.append(msg)
            if ns is not None:
                self._ns.append(ns)

    def take(self) -> list:
        with self._lock:
            out, self._msgs, self._ns = self._msgs, [], []
        return out

    def stamps(self) -> list[int]:
        """The stamps (ns) of the messages held, in arrival order."""
        with self._lock:
            return list(self._ns)

    def peek(self) -> list:
        with self._lock:
            return list(self._msgs)

    def count(self) -> int:
        with self._lock:
            return len(self._msgs)


class Peer:
    """An rclpy node in its own context, spun by a background executor thread, so that no
    sample is lost while the test waits (a blocking wait without spinning loses keep-last
    samples, which looks like a lossy node and is not)."""

    def __init__(self, name: str = "qg_rclpy_peer", parameter_overrides=None):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=DOMAIN)
        self.node = rclpy.create_node(name, context=self.context,
                                      parameter_overrides=parameter_overrides or [])
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, name=f"spin-{name}", daemon=True)
        self._thread.start()

    def _spin(self):
        while not self._stop.is_set() and self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 (shutting down)
                if self._stop.is_set():
                    return
                raise

    def subscribe(self, typ, topic: str, qos: QoSProfile, stamp=None) -> Collector:
        """A subscription collecting every message; `stamp(msg)` gives a message's stamp (ns)
        for `Collector.stamps` (default: its header's)."""
        c = Collector(stamp)
        self.node.create_subscription(typ, topic, c, qos)
        return c

    def publisher(self, typ, topic: str, qos: QoSProfile | None = None):
        return self.node.create_publisher(typ, topic, qos or reliable())

    def call(self, srv_type, service: str, request, timeout: float = WAIT, resend: float = 3.0):
        """One service call as `ros2 service call` / `ros2 param` make it; bounded.

        Until a client has had its first reply the request is sent again every `resend` seconds:
        `wait_for_service` sees the peer's own matches only, and a reply the node writes before
        its reply writer has matched our reader is lost (the service race of any DDS client;
        under load discovery takes longer). rclpy pairs each reply with its request by sequence
        number, so a late reply to an earlier send is dropped, never taken for this one. After
        the first reply the reply path is matched and a request is sent once."""
        client = self._client(srv_type, service)
        if not client.wait_for_service(timeout_sec=timeout):
            raise AssertionError(f"service {service} not available within {timeout} s")
        warm = self._answered.get(id(client), False)
        end = time.monotonic() + timeout
        while True:
            done = threading.Event()
            future = client.call_async(request)
            future.add_done_callback(lambda _f: done.set())
            left = end - time.monotonic()
            if done.wait(left if warm else min(resend, left)):
                self._answered[id(client)] = True
                return future.result()
            client.remove_pending_request(future)
            future.cancel()
            if time.monotonic() >= end:
                raise AssertionError(f"no reply from {service} within {timeout} s")

    def _client(self, srv_type, service: str):
        key = (srv_type, service)
        if not hasattr(self, "_clients"):
            self._clients = {}
            self._answered = {}
        if key not in self._clients:
            self._clients[key] = self.node.create_client(srv_type, service)
        return self._clients[key]

    def service_available(self, srv_type, service: str, timeout: float) -> bool:
        return self._client(srv_type, service).wait_for_service(timeout_sec=timeout)

    def nodes(self) -> list[tuple[str, str]]:
        return self.node.get_node_names_and_namespaces()

    def topics(self) -> dict[str, list[str]]:
        return dict(self.node.get_topic_names_and_types())

    def services(self) -> dict[str, list[str]]:
        return dict(self.node.get_service_names_and_types())

    def close(self):
        self._stop.set()
        self._thread.join(timeout=5)
        try:
            self.executor.shutdown(timeout_sec=1)
            self.node.destroy_node()
        finally:
            if self.context.ok():
                rclpy.shutdown(context=self.context)

    def __enter__(self) -> "Peer":
        return self

    def __exit__(self, *exc):
        self.close()
        return False


# ---- parameters, as `ros2 param` does them ----
class Params:
    """The rcl_interfaces parameter services of one node, called like ros2param's api."""

    def __init__(self, peer: Peer, node: str = None):
        from rcl_interfaces import srv

        self.peer = peer
        self.node = node or fqn()
        self.srv = srv

    def _call(self, name, typ, req, timeout=WAIT):
        return self.peer.call(typ, f"{self.node}/{name}", req, timeout)

    def ready(self, timeout: float = WAIT):
        for name, typ in (("list_parameters", self.srv.ListParameters),
                          ("get_parameters", self.srv.GetParameters),
                          ("set_parameters", self.srv.SetParameters),
                          ("set_parameters_atomically", self.srv.SetParametersAtomically),
                          ("describe_parameters", self.srv.DescribeParameters),
                          ("get_parameter_types", self.srv.GetParameterTypes)):
            assert self.peer.service_available(typ, f"{self.node}/{name}", timeout), name

    def list(self, prefixes=(), depth: int = 0):
        req = self.srv.ListParameters.Request()
        req.prefixes = list(prefixes)
        req.depth = depth
        return self._call("list_parameters", self.srv.ListParameters, req).result

    def get(self, *names):
        from rclpy.parameter import parameter_value_to_python

        req = self.srv.GetParameters.Request()
        req.names = list(names)
        values = self._call("get_parameters", self.srv.GetParameters, req).values
        return [parameter_value_to_python(v) for v in values], values

    def get1(self, name):
        return self.get(name)[0][0]

    def types(self, *names):
        req = self.srv.GetParameterTypes.Request()
        req.names = list(names)
        return list(self._call("get_parameter_types", self.srv.GetParameterTypes, req).types)

    def describe(self, *names):
        req = self.srv.DescribeParameters.Request()
        req.names = list(names)
        return self._call("describe_parameters", self.srv.DescribeParameters, req).descriptors

    @staticmethod
    def msg(name: str, value):
        """A Parameter message: `value` a Python value, or a string parsed as `ros2 param set`
        parses its argument (YAML), when given as ('yaml', text)."""
        from rcl_interfaces.msg import Parameter as PMsg
        from rclpy.parameter import Parameter, get_parameter_value

        if isinstance(value, tuple) and value[0] == "yaml":
            return PMsg(name=name, value=get_parameter_value(string_value=value[1]))
        return Parameter(name, value=value).to_parameter_msg()

    def set(self, **values):
        """`ros2 param set` for each (one SetParameters request with all of them)."""
        req = self.srv.SetParameters.Request()
        req.parameters = [self.msg(k, v) for k, v in values.items()]
        return list(self._call("set_parameters", self.srv.SetParameters, req).results)

    def set_atomically(self, **values):
        req = self.srv.SetParametersAtomically.Request()
        req.parameters = [self.msg(k, v) for k, v in values.items()]
        return self._call("set_parameters_atomically", self.srv.SetParametersAtomically, req).result


# ---- the node under test ----
def node_binary() -> str:
    env = os.environ.get("QG_NODE_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "quartic_gait_node"
        if p.exists():
            return str(p)
    raise RuntimeError("set QG_NODE_BIN or build: cargo build --release --bin quartic_gait_node")


def node_env(extra: dict | None = None) -> dict:
    env = dict(os.environ)
    env.update({"ROS_DOMAIN_ID": str(DOMAIN), "ROS_LOCALHOST_ONLY": "1"})
    # The node chooses its parameter-service layout from RMW_IMPLEMENTATION: the tests say
    # which one they mean.
    env.pop("RMW_IMPLEMENTATION", None)
    env.update(extra or {})
    return env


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
        fd, self.log_path = tempfile.mkstemp(prefix="qg_rclpy_node_", suffix=".log")
        os.close(fd)
        self._log = open(self.log_path, "wb")
        self.proc = subprocess.Popen([node_binary(), *self.args], env=node_env(self.env),
                                     stdout=self._log, stderr=subprocess.STDOUT)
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
        if not self._log.closed:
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
    """Runs the node expecting it to exit by itself; kills it at `timeout`."""
    try:
        p = subprocess.run([node_binary(), *args], env=node_env(env), capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired as ex:
        raise AssertionError(f"the node did not exit within {timeout} s") from ex
    return p.returncode, (p.stdout + p.stderr).decode(errors="replace")


def params_file_blocks(path: Path) -> list[str]:
    """Top-level keys of a ROS parameter file (the node names its blocks are for)."""
    return re.findall(r"^([^\s#][^:]*):\s*$", path.read_text(), flags=re.M)

