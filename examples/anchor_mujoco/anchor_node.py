#!/usr/bin/env python3
"""The MuJoCo monopod as a ROS 2 node: a rigid body runs on the quartic_gait_node's template.

The anchor owns simulated time. Each 0.5 ms MuJoCo step it

1. takes what the node published (``gait_state`` every node tick, ``gait_events``), without an
   executor: the subscriptions are polled with ``take_message``, so nothing waits in a queue
   and no callback thread competes with the physics for the two cores;
2. runs ``controller.AnchorController`` (no ROS in there) with the template's parameters from
   the latest ``gait_state`` (latched by the controller at the robot's own touchdown), and in
   ``force`` mode the template's leg force and compression as the reference;
3. steps MuJoCo and, every millisecond (every second step), publishes ``measured_odom``
   (nav_msgs/Odometry: the robot's CoM in ``world_frame``, z = height above the floor estimate
   = foot contact height at the last touchdown, velocity in world axes, stamped with the sim
   time of the measurement, as the node requires) and then ``/clock`` (rosgraph_msgs/Clock).
   The node ticks at 1 kHz, so a /clock between its ticks would only cost a DDS write (~40 µs).

The node runs with ``use_sim_time:=true`` and ticks at 1 kHz on that ``/clock``.

**Lock-step.** The anchor never runs more than ``--max-lag`` (default 2 ms) ahead of the node:
before a step at sim time t it waits (bounded by ``--node-timeout`` of wall time) for a
``gait_state`` stamped ≥ t − max_lag. The controller thus uses a state 0.5–2 ms old: fine for
impedance mode (the parameters change once a stride and are latched at touchdown); in force mode
the reference is extrapolated over that age with its own rate. The node can only tick up to the
latest ``/clock``, so this is the whole coupling: any ``--realtime-factor`` gives the same run,
up to the scheduling of the two processes (which samples the node has when it ticks).

**Pacing.** ``--realtime-factor R``: sim time advances at R × wall-clock time (1 = real time);
0 = as fast as the node and the anchor can go together. The report's ``realtime_factor`` is
what was achieved, ``behind_max_s`` how far sim time fell behind the schedule.

**Scenario.** ``--cmd-vel T:V`` (cmd_vel at sim time T; the first one at 0 defaults to the
template's own apex speed), ``--push T:IMPULSE`` (forward impulse on the torso over 10 ms at the
first robot apex after T), ``--step X:H`` (floor height change H at x = X),
``--inject-bad-odom T:DURATION[:KIND]`` (KIND nan | stale | frame | mixed: measured_odom replaced
by bad messages for DURATION seconds; the node must reject them and keep running).

Standalone (the node already running with use_sim_time on the same domain)::

    anchor_node.py --sim-seconds 20 --control impedance --out raw.json

``run_anchor.py`` starts the node and this anchor in a private network namespace and writes
the report. SI units throughout; angles in rad unless named _deg.
"""
from __future__ import annotations

import argparse
import array
import dataclasses
import json
import math
import os
import sys
import time

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from anchor_lockstep import (Lockstep, NodeSilent, diag_values, odom_floats,  # noqa: E402,F401
                             wrench_floats)
from anchor_report import EVENT_COLS, ROBOT_COLS, TEMPLATE_COLS  # noqa: E402
from cdr import ClockWriter, OdometryWriter, parse_gait_state  # noqa: E402
from controller import (AnchorController, ForceReference, Gains, RobotModel,  # noqa: E402
                        StrideParams, vbla_angle)
from offline_trial import Sensors, build_model, floor_height, floor_profile  # noqa: E402

# ROS time of sim time 0 [ns]: not 0, which ROS reads as "no time".
T0_NS = 100 * 1_000_000_000
# The torso push lasts this long [s] (the impulse is spread over it).
PUSH_DURATION = 0.01
BAD_ODOM_KINDS = ("nan", "stale", "frame")


@dataclasses.dataclass
class AnchorConfig:
    """One anchoring run (see the module docstring)."""

    sim_seconds: float = 30.0
    control: str = "impedance"
    cmd_vel: list = dataclasses.field(default_factory=list)    # [(t, v)]
    pushes: list = dataclasses.field(default_factory=list)     # [(t, impulse N·s)]
    steps: list = dataclasses.field(default_factory=list)      # [(x, dh)]
    bad_odom: list = dataclasses.field(default_factory=list)   # [(t, duration, kind)]
    realtime_factor: float = 1.0
    max_lag: float = 0.002
    odom_period: float = 0.001
    world_frame: str = "odom"
    domain_id: int | None = None     # ROS domain (None: $ROS_DOMAIN_ID, else 0)
    check_outputs: bool = False      # also subscribe leg_force, com_odom, /rosout (bad input)
    startup_timeout: float = 30.0    # wall s for discovery and the node's first gait_state
    node_timeout: float = 10.0       # wall s without the gait_state the next step needs
    gains: Gains = dataclasses.field(default_factory=Gains)


# ---------------------------------------------------------------------------------------------
# ROS side
# ---------------------------------------------------------------------------------------------

def stamp_to_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class RosIO:
    """The anchor's endpoints. QoS as the node's table (README "Topics and QoS"): everything
    reliable; gait_events transient local (a late reader gets the last 1000)."""

    def __init__(self, cfg: AnchorConfig, node_name: str = "anchor_mujoco"):
        import rclpy
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
        from rclpy.signals import SignalHandlerOptions
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import Twist, WrenchStamped
        from nav_msgs.msg import Odometry
        from rcl_interfaces.msg import Log
        from rosgraph_msgs.msg import Clock
        from quartic_gait.msg import GaitEvent, GaitState

        self.rclpy = rclpy

        def qos(depth, transient=False):
            return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                              reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.TRANSIENT_LOCAL if transient
                              else DurabilityPolicy.VOLATILE)

        self.context = rclpy.Context()
        # No rclpy signal handler: SIGINT stays Python's KeyboardInterrupt, so a stopped run
        # still writes what it measured.
        domain = cfg.domain_id if cfg.domain_id is not None else \
            int(os.environ.get("ROS_DOMAIN_ID", "0"))
        # args=[]: rcl would otherwise read this script's argv, where run_anchor.py's
        # `--node-param NAME:=VALUE` look like remap rules for the anchor itself.
        rclpy.init(args=[], context=self.context, domain_id=domain,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(node_name, context=self.context,
                                      start_parameter_services=False)
        n = self.node
        # Writer history 1000: a reliable reader that falls behind for a moment (a bag recorder
        # on a loaded machine) gets the samples resent instead of losing them (keep last 10
        # lost a fifth of them in a recorder at 2× real time).
        self.clock_pub = n.create_publisher(Clock, "/clock", qos(1000))
        self.odom_pub = n.create_publisher(Odometry, "measured_odom", qos(1000))
        self.cmd_pub = n.create_publisher(Twist, "cmd_vel", qos(100, transient=True))
        # Deep reader queues: a short stall of this process loses nothing. gait_state (1 kHz)
        # is taken serialized and read by cdr.parse_gait_state (see cdr.py: why).
        self.state_sub = n.create_subscription(GaitState, "gait_state", lambda _m: None,
                                               qos(2000), raw=True)
        self.event_sub = n.create_subscription(GaitEvent, "gait_events", lambda _m: None,
                                               qos(1000, transient=True))
        self.diag_sub = n.create_subscription(DiagnosticArray, "/diagnostics", lambda _m: None,
                                              qos(50))
        self.extra_subs = {}
        if cfg.check_outputs:
            self.extra_subs["leg_force"] = n.create_subscription(
                WrenchStamped, "leg_force", lambda _m: None, qos(2000))
            self.extra_subs["com_odom"] = n.create_subscription(
                Odometry, "com_odom", lambda _m: None, qos(2000))
            self.extra_subs["rosout"] = n.create_subscription(
                Log, "/rosout", lambda _m: None, qos(1000, transient=True))
        self.clock_w = ClockWriter()
        self.odom_w: dict[str, OdometryWriter] = {}
        self.twist_msg = Twist()

    @staticmethod
    def take(sub, limit: int = 100000) -> list:
        """Everything waiting on a subscription (no executor; see the module docstring)."""
        out = []
        with sub.handle:
            for _ in range(limit):
                r = sub.handle.take_message(sub.msg_type, sub.raw)
                if r is None:
                    break
                out.append(r[0])
        return out

    def take_states(self) -> list:
        """The gait_state samples waiting, parsed (cdr.GaitStateView)."""
        return [parse_gait_state(b) for b in self.take(self.state_sub)]

    def publish_clock(self, ns: int):
        self.clock_pub.publish(self.clock_w.pack(ns))

    def publish_cmd_vel(self, v: float, vy: float = 0.0, wz: float = 0.0):
        """cmd_vel: (v, vy) the velocity in the template's base frame, wz its yaw rate."""
        self.twist_msg.linear.x = float(v)
        self.twist_msg.linear.y = float(vy)
        self.twist_msg.angular.z = float(wz)
        self.cmd_pub.publish(self.twist_msg)

    def publish_odom(self, ns: int, frame: str, x: float, z: float, vx: float, vz: float,
                     y: float = 0.0, vy: float = 0.0):
        w = self.odom_w.get(frame)
        if w is None:
            w = self.odom_w[frame] = OdometryWriter(frame, "com")
        self.odom_pub.publish(w.pack(ns, x, z, vx, vz, y, vy))

    def wait_for_node(self, timeout: float):
        """Discovery, bounded: the node reads /clock, measured_odom, cmd_vel and writes
        gait_state and gait_events."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if (self.clock_pub.get_subscription_count() and self.odom_pub.get_subscription_count()
                    and self.cmd_pub.get_subscription_count()
                    and self.state_sub.handle.get_publisher_count()
                    and self.event_sub.handle.get_publisher_count()):
                return
            time.sleep(0.02)
        raise NodeSilent(f"the template node was not discovered within {timeout} s "
                         "(is it running with use_sim_time:=true on this ROS domain?)")

    def wait_for_reader(self, node_name: str, topics, timeout: float):
        """Until ``node_name`` (e.g. the bag recorder) has a subscription on each of
        ``topics`` (bounded), so that it records from sim time 0."""
        end = time.monotonic() + timeout
        missing = list(topics)
        while time.monotonic() < end:
            missing = [t for t in topics if not any(
                i.node_name == node_name for i in self.node.get_subscriptions_info_by_topic(t))]
            if not missing:
                time.sleep(0.5)   # discovery seen here; give the endpoints time to match
                return
            time.sleep(0.05)
        raise NodeSilent(f"{node_name} did not subscribe to {missing} within {timeout} s")

    def close(self):
        try:
            self.node.destroy_node()
        finally:
            if self.context.ok():
                self.rclpy.shutdown(context=self.context)


# Every float of a GaitEvent / Odometry / WrenchStamped, for the non-finite check (a
# GaitState's are cdr.GaitStateView.floats).
def gait_event_floats(e) -> tuple:
    p, v, fp = e.com_position, e.com_velocity, e.foot_position
    pc, vc = e.position_correction, e.velocity_correction
    return (p.x, p.y, p.z, v.x, v.y, v.z, fp.x, fp.y, fp.z, e.touchdown_angle, pc.x, pc.y,
            pc.z, vc.x, vc.y, vc.z)


# ---------------------------------------------------------------------------------------------
# The run
# ---------------------------------------------------------------------------------------------

def stride_params_of(m) -> StrideParams:
    """The template parameters a gait_state (cdr.GaitStateView) carries: the impedance law
    and the leg placement. δ is `robot_amplitude`, the one the node chose at this robot's last
    measured apex for its coming stance (the template's own `amplitude` changes at the
    template's apex, which need not come before the robot's touchdown)."""
    return StrideParams(leg_length=m.rest_length, stiffness=m.stiffness,
                        damping=m.damping_coefficient, amplitude=m.robot_amplitude,
                        vbla_mu=m.vbla_mu, gravity=m.gravity)


def leg_force_of(m) -> float:
    """Signed leg-force magnitude of a gait_state (cdr.GaitStateView): k·s + d(s)·ṡ
    (GaitState.msg), + pushing."""
    return m.stiffness * m.compression + m.damping * m.compression_rate


class ReferenceTrack:
    """The force reference at the robot's time between template samples: the latest
    gait_state extrapolated over its age (at most 3 ms) with the rates of leg force and
    compression between the last two stance samples (at touchdown, the node's own compression
    rate and no force rate); zero out of stance."""

    MAX_AGE = 0.003

    def __init__(self):
        self._prev = None          # (t, F, s, in stance) of the previous gait_state
        self._rate = (0.0, 0.0)    # (dF/dt, ds/dt)

    def add(self, ts: float, m) -> None:
        """Takes a received gait_state stamped ts (s)."""
        f, stance = leg_force_of(m), m.phase == 1
        prev = self._prev
        if prev is not None and ts > prev[0] and stance and prev[3]:
            h = ts - prev[0]
            self._rate = ((f - prev[1]) / h, (m.compression - prev[2]) / h)
        else:
            self._rate = (0.0, m.compression_rate if stance else 0.0)
        self._prev = (ts, f, m.compression, stance)

    def at(self, latest, latest_t: float, t: float) -> ForceReference:
        """The reference at time t from the latest gait_state (stamped latest_t)."""
        age = min(max(t - latest_t, 0.0), self.MAX_AGE)
        on = latest.phase == 1
        f_ref = leg_force_of(latest) + self._rate[0] * age if on else 0.0
        s_ref = latest.compression + self._rate[1] * age if on else 0.0
        return ForceReference(f_ref, s_ref, latest.compression_rate, on)


class BadOdom:
    """Which measured_odom to corrupt: windows [(t, duration, kind)]."""

    def __init__(self, windows):
        self.windows = [(float(t), float(d), k) for t, d, k in windows]
        self.sent = {k: 0 for k in BAD_ODOM_KINDS}
        self.n = 0

    def kind_at(self, t: float) -> str | None:
        for t0, d, k in self.windows:
            if t0 <= t < t0 + d:
                if k == "mixed":
                    k = BAD_ODOM_KINDS[self.n % len(BAD_ODOM_KINDS)]
                self.n += 1
                return k
        return None


def run(cfg: AnchorConfig, io: RosIO | None = None, log=print) -> dict:
    """Runs the anchor against the node on the graph; returns the raw result (report input)."""
    own_io = io is None
    io = io or RosIO(cfg)
    try:
        return _run(cfg, io, log)
    finally:
        if own_io:
            io.close()


def _run(cfg: AnchorConfig, io: RosIO, log) -> dict:
    model = build_model(cfg.steps)
    data = mujoco.MjData(model)
    dt = model.opt.timestep
    segs = floor_profile(cfg.steps)
    sensors = Sensors(model)
    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    i_leg = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "leg")
    i_hip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "hip")
    odom_every = max(1, int(round(cfg.odom_period / dt)))

    # ---- discovery, then the first /clock: the node's loop starts at its start-up apex and
    # publishes that state; the robot is released there.
    io.wait_for_node(cfg.startup_timeout)
    first = None
    end = time.monotonic() + cfg.startup_timeout
    while first is None:
        # Repeated until the node answers: its /clock reader is best effort.
        io.publish_clock(T0_NS)
        deadline = time.monotonic() + 0.05
        while first is None and time.monotonic() < deadline:
            got = io.take_states()
            if got:
                first = got[0]
                pending_states = got
            else:
                time.sleep(0.0005)
        if first is None and time.monotonic() > end:
            raise NodeSilent("no gait_state after the first /clock (use_sim_time:=true?)")
    if first.stamp_ns != T0_NS:
        # The node's loop starts at its first /clock: any other stamp means it does not follow
        # this clock (no use_sim_time) or has run before (its origin is an older /clock).
        raise NodeSilent(f"the first gait_state is stamped {(first.stamp_ns - T0_NS) * 1e-9:+.3f}"
                         " s from this anchor's first /clock: start a fresh node with "
                         "use_sim_time:=true for each run")
    params = stride_params_of(first)
    x0, z0, vx0, vz0 = first.com_x, first.com_z, first.vel_x, first.vel_z
    initial = dict(x=x0, z=z0, vx=vx0, vz=vz0, phase=int(first.phase),
                   parameters=dataclasses.asdict(params),
                   energy_regulation=first.energy_regulation,
                   commanded_speed=first.commanded_speed)

    # Release at the template's apex state: CoM at (x0, z0), speed vx0, leg at rest length
    # along the VBLA direction, torso upright (as offline_trial.py).
    phi0 = vbla_angle(vx0, vz0, params.vbla_mu, params.gravity)
    data.qpos[:] = [x0, z0, 0.0, phi0, 0.0]
    mujoco.mj_forward(model, data)
    data.qpos[1] += z0 - data.subtree_com[torso][2]
    data.qpos[0] += x0 - data.subtree_com[torso][0]
    data.qvel[:] = [vx0, vz0, 0.0, 0.0, 0.0]
    mujoco.mj_forward(model, data)

    ctrl = AnchorController(cfg.control, RobotModel(), cfg.gains)
    state, com = sensors.read(data)
    ctrl.reset(state, params, floor=0.0)

    # ---- commands: the initial one at t = 0 is the template's own speed unless given.
    cmds = sorted((float(t), float(v)) for t, v in cfg.cmd_vel)
    if not cmds or cmds[0][0] > 0.0:
        cmds.insert(0, (0.0, float(vx0)))
    cmd_i = 0
    v_c = cmds[0][1]
    sent_cmds = []

    rtrace = array.array("d")
    ttrace = array.array("d")
    events: list[tuple] = []
    nonfinite = {"gait_state": 0, "gait_events": 0}
    received = {"gait_state": 0, "gait_events": 0}
    bad = BadOdom(cfg.bad_odom)
    good_odom = 0

    latest = first
    latest_t = 0.0
    track = ReferenceTrack()

    def take_node_output():
        nonlocal latest, latest_t, pending_states
        msgs = pending_states + io.take_states()
        pending_states = []
        for m in msgs:
            received["gait_state"] += 1
            if not all(math.isfinite(v) for v in m.floats):
                nonfinite["gait_state"] += 1
                continue  # never act on a non-finite state
            ts = (m.stamp_ns - T0_NS) * 1e-9
            f = leg_force_of(m)
            stance = 1.0 if m.phase == 1 else 0.0
            ttrace.extend((ts, m.com_x, m.com_z, m.vel_x, m.vel_z, stance, f, m.compression,
                           m.amplitude, m.commanded_speed, float(m.stride_index)))
            track.add(ts, m)
            if ts >= latest_t:
                latest, latest_t = m, ts
        for e in io.take(io.event_sub):
            received["gait_events"] += 1
            if not all(math.isfinite(v) for v in gait_event_floats(e)):
                nonfinite["gait_events"] += 1
            p, v = e.com_position, e.com_velocity
            pc, vc = e.position_correction, e.velocity_correction
            events.append(((stamp_to_ns(e.header.stamp) - T0_NS) * 1e-9, int(e.kind),
                           int(e.stride_index), p.x, p.z, v.x, v.z, pc.x, pc.z, vc.x, vc.z))

    lock = Lockstep(io, cfg.max_lag, cfg.node_timeout, cfg.realtime_factor, take_node_output,
                    lambda: latest_t, lambda: data.time)

    strides = []
    cur = dict(t0=0.0, peak=0.0, pitch=0.0, td=None, lo=None)
    prev_vz = state.com_vz
    pending_pushes = sorted(cfg.pushes)
    pushes_done = []
    push_until = -1.0
    push_force = 0.0
    fell, fall_time, fall_reason = False, None, None
    error = None
    n_steps = int(round(cfg.sim_seconds / dt))
    phase_prev = ctrl.phase
    R = cfg.realtime_factor
    log(f"anchor: released at x={x0:.3f} z={z0:.4f} vx={vx0:.4f} (template apex); "
        f"control={cfg.control}, realtime factor target {R if R > 0 else 'max'}")

    try:
        for k in range(n_steps):
            t = data.time
            # ---- the command schedule (sim time)
            while cmd_i < len(cmds) and t >= cmds[cmd_i][0] - 1e-12:
                v_c = cmds[cmd_i][1]
                io.publish_cmd_vel(v_c)
                sent_cmds.append((t, v_c))
                cmd_i += 1
            # ---- what the node published; wait (bounded) if it is more than max_lag behind
            lock.wait(t)
            state, com = sensors.read(data)
            params = stride_params_of(latest)
            ref = None
            if cfg.control == "force":
                ref = track.at(latest, latest_t, t)

            # ---- measured apex of the robot (what the node also finds in measured_odom)
            if prev_vz > 0.0 >= state.com_vz and t - cur["t0"] > 0.1:
                h_m = com[2] - ctrl.floor
                if cur["td"] is not None:
                    strides.append(dict(
                        t_apex=t, x_apex=float(com[0]), apex_speed=float(state.com_vx),
                        apex_height=float(h_m), commanded_speed=v_c, period=t - cur["t0"],
                        contact_time=(cur["lo"] - cur["td"]) if cur["lo"] and cur["td"]
                        else None,
                        peak_leg_force=cur["peak"], pitch_max_deg=math.degrees(cur["pitch"]),
                        t_touchdown=cur["td"],
                        # δ the stance ran on: the template's, latched at the robot's touchdown.
                        delta=ctrl.latched.amplitude if ctrl.latched else None,
                        floor_estimate=ctrl.floor))
                cur = dict(t0=t, peak=0.0, pitch=0.0, td=None, lo=None)
                if pending_pushes and t >= pending_pushes[0][0]:
                    _, imp = pending_pushes.pop(0)
                    push_until = t + PUSH_DURATION
                    push_force = imp / PUSH_DURATION
                    pushes_done.append((t, imp))
            prev_vz = state.com_vz

            # ---- control
            force, torque = ctrl.step(state, params, ref)
            data.ctrl[i_leg] = force
            data.ctrl[i_hip] = torque
            if ctrl.phase != phase_prev:
                if ctrl.phase == "stance":
                    cur["td"] = t
                else:
                    cur["lo"] = t
                phase_prev = ctrl.phase
            if ctrl.phase == "stance":
                cur["peak"] = max(cur["peak"], force)
            cur["pitch"] = max(cur["pitch"], abs(state.pitch))
            data.xfrc_applied[torso, 0] = push_force if t < push_until else 0.0

            # ---- trace (1 kHz, at the measured_odom instants)
            if k % odom_every == 0:
                rtrace.extend((t, float(com[0]), float(com[2]), ctrl.floor,
                               floor_height(segs, float(com[0])), state.com_vx, state.com_vz,
                               state.pitch, state.pitch + state.hip, state.leg_s, force, torque,
                               1.0 if ctrl.phase == "stance" else 0.0,
                               ctrl.debug[0] if ctrl.phase != "stance" else math.nan))

            mujoco.mj_step(model, data)
            t_new = data.time
            ns = T0_NS + int(round(t_new * 1e9))

            # ---- fall detection (on the new state)
            zc = float(data.subtree_com[torso][2])
            if zc - floor_height(segs, float(data.subtree_com[torso][0])) < 0.55:
                fell, fall_reason = True, "CoM below 0.55 m"
            elif abs(data.qpos[2]) > math.radians(60):
                fell, fall_reason = True, "pitch beyond 60 deg"
            elif ctrl.phase == "stance" and t_new - ctrl.t_touchdown > 1.0:
                fell, fall_reason = True, "stance longer than 1 s"
            elif not np.all(np.isfinite(data.qpos)):
                fell, fall_reason = True, "non-finite state"
            if fell:
                fall_time = t_new
                break

            # ---- measured_odom first (the node takes samples up to its tick's time), then
            # /clock: the node ticks on it.
            if (k + 1) % odom_every == 0:
                st2, com2 = sensors.read(data)
                x, z, vx, vz = float(com2[0]), float(com2[2]) - ctrl.floor, st2.com_vx, st2.com_vz
                kind = bad.kind_at(t_new)
                frame, stamp = cfg.world_frame, ns
                if kind == "nan":
                    x = math.nan
                elif kind == "stale":
                    stamp = ns - 200_000_000   # 200 ms old: beyond the node's 50 ms
                elif kind == "frame":
                    frame = "map"
                if kind:
                    bad.sent[kind] += 1
                else:
                    good_odom += 1
                io.publish_odom(stamp, frame, x, z, vx, vz)
                io.publish_clock(ns)

            # ---- pacing and the side topics (anchor_lockstep)
            if (k + 1) % odom_every == 0:
                lock.pace(t_new)
    except NodeSilent as e:
        error = str(e)
        log(f"anchor: {error}")
    except KeyboardInterrupt:
        error = "interrupted"
    wall = lock.finish(error)
    sim = data.time

    return dict(
        fell=fell, fall_time=fall_time, fall_reason=fall_reason, error=error,
        sim_seconds=sim, wall_seconds=wall, realtime_factor=sim / wall if wall > 0 else None,
        **lock.result(cfg.max_lag),
        initial=initial, commands=sent_cmds, pushes=pushes_done,
        steps=[list(s) for s in cfg.steps],
        bad_odom=dict(windows=cfg.bad_odom, sent=bad.sent, good_sent=good_odom),
        received={**received, **lock.received}, non_finite={**nonfinite, **lock.nonfinite},
        force_ref_mismatch_s=ctrl.ref_mismatch_ticks * dt,
        strides=strides, events=events,
        robot_trace=np.frombuffer(rtrace, dtype=float).reshape(-1, len(ROBOT_COLS)),
        template_trace=np.frombuffer(ttrace, dtype=float).reshape(-1, len(TEMPLATE_COLS)),
        event_cols=EVENT_COLS)


# ---------------------------------------------------------------------------------------------
# CLI
# ---------------------------------------------------------------------------------------------

def parse_pairs(items) -> list[tuple[float, float]]:
    out = []
    for it in items or []:
        a, b = it.split(":")
        out.append((float(a), float(b)))
    return out


def parse_bad_odom(items) -> list[tuple[float, float, str]]:
    out = []
    for it in items or []:
        parts = it.split(":")
        kind = parts[2] if len(parts) > 2 else "mixed"
        if kind not in BAD_ODOM_KINDS + ("mixed",):
            raise argparse.ArgumentTypeError(f"bad-odom kind {kind!r}")
        out.append((float(parts[0]), float(parts[1]), kind))
    return out


def add_scenario_args(ap: argparse.ArgumentParser):
    """The scenario options shared with run_anchor.py."""
    ap.add_argument("--sim-seconds", type=float, default=30.0)
    ap.add_argument("--control", choices=("impedance", "force"), default="impedance")
    ap.add_argument("--cmd-vel", nargs="*", default=[], metavar="T:V",
                    help="cmd_vel V [m/s] at sim time T [s] (default at 0: the template's speed)")
    ap.add_argument("--push", nargs="*", default=[], metavar="T:IMPULSE",
                    help="forward impulse [N·s] on the torso at the first robot apex after T")
    ap.add_argument("--step", nargs="*", default=[], metavar="X:H",
                    help="floor height change H [m] at x = X [m] (steps accumulate)")
    ap.add_argument("--inject-bad-odom", nargs="*", default=[], metavar="T:DURATION[:KIND]",
                    help="measured_odom replaced by bad messages (nan|stale|frame|mixed)")
    ap.add_argument("--realtime-factor", type=float, default=1.0,
                    help="sim time per wall time (1 = real time, 0 = as fast as possible)")
    ap.add_argument("--max-lag", type=float, default=0.002,
                    help="largest age of the gait_state the controller uses [s]")
    ap.add_argument("--world-frame", default="odom")


def config_from_args(a) -> AnchorConfig:
    return AnchorConfig(sim_seconds=a.sim_seconds, control=a.control,
                        cmd_vel=parse_pairs(a.cmd_vel), pushes=parse_pairs(a.push),
                        steps=parse_pairs(a.step), bad_odom=parse_bad_odom(a.inject_bad_odom),
                        realtime_factor=a.realtime_factor, max_lag=a.max_lag,
                        world_frame=a.world_frame, check_outputs=bool(a.inject_bad_odom),
                        domain_id=getattr(a, "domain_id", None))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_scenario_args(ap)
    ap.add_argument("--out", metavar="RAW.json", help="write the raw result (no traces)")
    a = ap.parse_args(argv)
    res = run(config_from_args(a))
    s = res["strides"]
    print(f"fell={res['fell']} ({res['fall_reason']}) strides={len(s)} sim={res['sim_seconds']:.1f}"
          f" s wall={res['wall_seconds']:.1f} s realtime factor {res['realtime_factor']:.2f}")
    if a.out:
        out = {k: v for k, v in res.items() if not k.endswith("_trace")}
        with open(a.out, "w") as f:
            json.dump(out, f, indent=1)
    return 0 if res["error"] is None else 1


if __name__ == "__main__":
    sys.exit(main())
