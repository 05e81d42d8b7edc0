#!/usr/bin/env python3
"""The 3-D MuJoCo monopod as a ROS 2 node: a free rigid body runs and turns on the
quartic_gait_node's 3-D template (issue 17 §3).

What ``anchor_node.py`` is for the planar monopod, for ``monopod3d.xml``: the anchor owns
simulated time, steps MuJoCo at 2 kHz, publishes ``measured_odom`` (3-D: CoM position and
velocity in world axes, identity orientation) and ``/clock`` every millisecond, commands the node
with whole Twists on ``cmd_vel``, and never runs more than ``max_lag`` ahead of the node's
``gait_state`` (the same lock-step, the same ``RosIO``). The robot's controller is
``controller3d.AnchorController3D`` (no ROS in there); what it takes from the node, each tick,
from the latest ``gait_state``:

* the impedance law and δ (``robot_amplitude``: the node's δ for the stride from the robot's
  last measured apex), latched at the robot's touchdown as in the plane;
* the steering offset φ (``robot_steering_offset``: the node's heading controller's φ for that
  stride, from the robot's measured apex heading). The node's lean law turns the VBLA direction
  by −φ about the horizontal direction of travel (φ > 0: foot right of the path, turns left);
  the controller's lean β is + foot to the left, so its target is β_T = −φ. It is taken in
  flight only: the stance keeps the lean it landed with.

The node does the rest: speed regulation on the robot's apex (``feedback: speed``), the heading
controller on the robot's apex heading, the yaw-rate ramp and the clip to the steering limit.

Scenario (``AnchorConfig3D``): ``cmd_vel`` [(T, VX, VY, WZ)] (sim time T), ``pushes``
[(T, IX, IY)] (N·s, world frame, over 10 ms at the first robot apex after T), ``bad_twists``
[(T, KIND, DURATION)] (KIND nan | inf | limit: Twists with a NaN speed, an infinite yaw rate, a
yaw rate of 5 rad/s, every 10 ms for DURATION, then the scenario's command again).

Per measured apex the run records a stride: ``t_apex``, ``x``, ``y`` (CoM, world), ``apex_speed``
(horizontal), ``apex_height``, ``heading`` (direction of the apex velocity, unwrapped),
``heading_ref`` (the commanded heading: the integral of the commanded yaw rate ramped at the
node's ``YAW_ACCEL``, plus the side-slip, from the release heading), ``commanded_speed``,
``commanded_yaw_rate``, ``roll_max_deg``, ``pitch_max_deg``, ``period``, ``contact_time``,
``peak_leg_force``, ``friction_ratio_max``, ``delta`` and ``phi`` (what the stance ran on), and
``template`` (the node's template at the same instant: its heading and yaw rate). SI units.
"""
from __future__ import annotations

import array
import dataclasses
import math
import os
import sys
import time

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from anchor_lockstep import Lockstep, NodeSilent  # noqa: E402
from anchor_node import (T0_NS, ReferenceTrack, RosIO, gait_event_floats, leg_force_of,  # noqa: E402
                         stride_params_of)
from controller import Gains, RobotModel, vbla_angle  # noqa: E402
from controller3d import AnchorController3D, Gains3D  # noqa: E402
from offline_trial3d import (contact_friction_ratio, fall_reason3d, load_monopod3d,  # noqa: E402
                             tilt_angles)

# The node's yaw-rate ramp (analysis::spatial::heading: the reference's yaw acceleration): the
# commanded heading of the report advances at the command ramped this way, as the node's does.
YAW_ACCEL = 0.5
PUSH_DURATION = 0.01
BAD_TWIST_KINDS = ("nan", "inf", "limit")
# The 1 kHz traces (one row per millisecond of sim time).
ROBOT3_COLS = ("t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "stance", "leg_force",
               "tau_roll", "tau_pitch", "lean", "lean_target")
TEMPLATE3_COLS = ("t", "x", "y", "z", "vx", "vy", "vz", "stance", "force", "heading",
                  "yaw_rate", "steering_offset", "robot_steering_offset", "amplitude",
                  "commanded_speed")
EVENT3_COLS = ("t", "kind", "stride", "x", "y", "z", "vx", "vy", "vz")


@dataclasses.dataclass
class AnchorConfig3D:
    """One 3-D anchoring run (module docstring)."""

    sim_seconds: float = 30.0
    control: str = "impedance"
    cmd_vel: list = dataclasses.field(default_factory=list)     # [(t, vx, vy, wz)]
    pushes: list = dataclasses.field(default_factory=list)      # [(t, ix, iy)] N·s, world
    bad_twists: list = dataclasses.field(default_factory=list)  # [(t, kind, duration)]
    realtime_factor: float = 1.0
    max_lag: float = 0.002
    odom_period: float = 0.001
    world_frame: str = "odom"
    domain_id: int | None = None
    check_outputs: bool = True       # also read leg_force, com_odom, /rosout (non-finite check)
    startup_timeout: float = 30.0
    node_timeout: float = 10.0
    qpos_every: float = 0.0          # keep the joint positions every this many s (animation)
    gains: Gains = dataclasses.field(default_factory=Gains)
    gains3d: Gains3D = dataclasses.field(default_factory=Gains3D)


class CommandSchedule:
    """The Twists of the scenario and the bad ones, in sim time; and the commanded heading."""

    def __init__(self, cmds, bad, v0: float, heading0: float):
        self.cmds = sorted(tuple(float(x) for x in c) for c in cmds)
        if not self.cmds or self.cmds[0][0] > 0.0:
            self.cmds.insert(0, (0.0, float(v0), 0.0, 0.0))
        self.bad = sorted((float(t), k, float(d)) for t, k, d in bad)
        self.i = 0
        self.current = self.cmds[0][1:]
        self.sent: list[tuple] = []
        self.bad_sent = {k: 0 for k in BAD_TWIST_KINDS}
        self.next_bad = 0.0
        self.in_bad = False
        self.shaped = 0.0
        self.psi_ref = heading0
        self.slip = 0.0

    def step(self, t: float, dt: float, io: RosIO):
        """Publishes what is due at t and advances the commanded heading by dt."""
        while self.i < len(self.cmds) and t >= self.cmds[self.i][0] - 1e-12:
            self.current = self.cmds[self.i][1:]
            io.publish_cmd_vel(*self.current)
            self.sent.append((t, *self.current))
            self.i += 1
        bad_now = next((b for b in self.bad if b[0] <= t < b[0] + b[2]), None)
        if bad_now is not None and t >= self.next_bad:
            vx, vy, wz = self.current
            kind = bad_now[1]
            if kind == "nan":
                vx = math.nan
            elif kind == "inf":
                wz = math.inf
            else:
                wz = math.copysign(5.0, wz or 1.0)
            io.publish_cmd_vel(vx, vy, wz)
            self.bad_sent[kind] += 1
            self.next_bad = t + 0.01
            self.in_bad = True
        elif bad_now is None and self.in_bad:
            io.publish_cmd_vel(*self.current)   # the scenario's command again
            self.sent.append((t, *self.current))
            self.in_bad = False
        vx, vy, wz = self.current
        dw = YAW_ACCEL * dt
        self.shaped = min(max(wz, self.shaped - dw), self.shaped + dw)
        self.psi_ref += self.shaped * dt
        self.slip = math.atan2(vy, vx) if (vx or vy) else 0.0


def run3d(cfg: AnchorConfig3D, io: RosIO | None = None, log=print) -> dict:
    """Runs the 3-D anchor against the node on the graph; returns the raw result."""
    own_io = io is None
    io = io or RosIO(_io_config(cfg))
    try:
        return _run3d(cfg, io, log)
    finally:
        if own_io:
            io.close()


def _io_config(cfg: AnchorConfig3D):
    from anchor_node import AnchorConfig
    return AnchorConfig(domain_id=cfg.domain_id, check_outputs=cfg.check_outputs)


def _first_state(io: RosIO, timeout: float):
    """The node's first gait_state after the first /clock (as anchor_node)."""
    end = time.monotonic() + timeout
    while True:
        io.publish_clock(T0_NS)
        deadline = time.monotonic() + 0.05
        while time.monotonic() < deadline:
            got = io.take_states()
            if got:
                return got
            time.sleep(0.0005)
        if time.monotonic() > end:
            raise NodeSilent("no gait_state after the first /clock (use_sim_time:=true?)")


def _run3d(cfg: AnchorConfig3D, io: RosIO, log) -> dict:
    model, data, sensors, torso, act, jadr = load_monopod3d()
    dt = model.opt.timestep
    odom_every = max(1, int(round(cfg.odom_period / dt)))

    io.wait_for_node(cfg.startup_timeout)
    pending_states = _first_state(io, cfg.startup_timeout)
    first = pending_states[0]
    if first.stamp_ns != T0_NS:
        raise NodeSilent(f"the first gait_state is stamped {(first.stamp_ns - T0_NS) * 1e-9:+.3f}"
                         " s from this anchor's first /clock: start a fresh node with "
                         "use_sim_time:=true for each run")
    params = stride_params_of(first)
    p0 = (first.com_x, first.com_y, first.com_z)
    v0 = (first.vel_x, first.vel_y, first.vel_z)
    heading0 = math.atan2(v0[1], v0[0])
    speed0 = math.hypot(v0[0], v0[1])
    initial = dict(x=p0[0], y=p0[1], z=p0[2], vx=v0[0], vy=v0[1], vz=v0[2], heading=heading0,
                   phase=int(first.phase), parameters=dataclasses.asdict(params),
                   energy_regulation=first.energy_regulation,
                   commanded_speed=first.commanded_speed)

    # Release at the template's apex: CoM at p0 with velocity v0, torso upright and yawed to the
    # heading, the leg at rest length along the VBLA direction (as offline_trial3d).
    alpha0 = vbla_angle(speed0, v0[2], params.vbla_mu, params.gravity)
    data.qpos[:] = 0.0
    data.qpos[3:7] = (math.cos(heading0 / 2), 0.0, 0.0, math.sin(heading0 / 2))
    data.qpos[jadr["hip_pitch"]] = alpha0
    mujoco.mj_forward(model, data)
    for i in range(3):
        data.qpos[i] += p0[i] - data.subtree_com[torso][i]
    data.qvel[:] = 0.0
    data.qvel[0:3] = v0
    mujoco.mj_forward(model, data)

    ctrl = AnchorController3D(cfg.control, RobotModel(), cfg.gains, cfg.gains3d, "lean")
    state, com = sensors.read(data)
    ctrl.reset(state, params, floor=0.0)

    sched = CommandSchedule(cfg.cmd_vel, cfg.bad_twists, speed0, heading0)
    rtrace = array.array("d")
    ttrace = array.array("d")
    qposes: list[list[float]] = []
    events: list[tuple] = []
    nonfinite = {"gait_state": 0, "gait_events": 0}
    received = {"gait_state": 0, "gait_events": 0}
    latest, latest_t = first, 0.0
    track = ReferenceTrack()

    def take_node_output():
        nonlocal latest, latest_t, pending_states
        msgs = pending_states + io.take_states()
        pending_states = []
        for m in msgs:
            received["gait_state"] += 1
            if not all(math.isfinite(v) for v in m.floats):
                nonfinite["gait_state"] += 1
                continue
            ts = (m.stamp_ns - T0_NS) * 1e-9
            f = leg_force_of(m)
            stance = 1.0 if m.phase == 1 else 0.0
            ttrace.extend((ts, m.com_x, m.com_y, m.com_z, m.vel_x, m.vel_y, m.vel_z, stance, f,
                           m.heading, m.yaw_rate, m.steering_offset, m.robot_steering_offset,
                           m.amplitude, m.commanded_speed))
            track.add(ts, m)
            if ts >= latest_t:
                latest, latest_t = m, ts
        for e in io.take(io.event_sub):
            received["gait_events"] += 1
            if not all(math.isfinite(v) for v in gait_event_floats(e)):
                nonfinite["gait_events"] += 1
            p, v = e.com_position, e.com_velocity
            events.append(((e.header.stamp.sec * 1_000_000_000 + e.header.stamp.nanosec - T0_NS)
                           * 1e-9, int(e.kind), int(e.stride_index), p.x, p.y, p.z, v.x, v.y,
                           v.z))

    lock = Lockstep(io, cfg.max_lag, cfg.node_timeout, cfg.realtime_factor, take_node_output,
                    lambda: latest_t, lambda: data.time)

    strides = []
    blank = dict(peak=0.0, pitch=0.0, roll=0.0, td=None, lo=None, fric=0.0, delta=None,
                 phi=None)
    cur = dict(blank, t0=0.0)
    prev_vz = state.com_vel[2]
    heading_prev, heading_unwrapped = heading0, heading0
    pending_pushes = sorted(tuple(float(x) for x in p) for p in cfg.pushes)
    pushes_done = []
    push_until, push_f = -1.0, (0.0, 0.0)
    fell, fall_time, fall_reason, error = False, None, None, None
    n_steps = int(round(cfg.sim_seconds / dt))
    qpos_every = int(round(cfg.qpos_every / dt)) if cfg.qpos_every > 0 else 0
    phase_prev = ctrl.phase
    log(f"anchor3d: released at ({p0[0]:.3f}, {p0[1]:.3f}, {p0[2]:.4f}) speed {speed0:.4f} "
        f"heading {heading0:.4f} (template apex); control={cfg.control}")

    try:
        for k in range(n_steps):
            t = data.time
            sched.step(t, dt, io)
            lock.wait(t)
            state, com = sensors.read(data)
            v = state.com_vel
            params = stride_params_of(latest)
            if ctrl.phase != "stance":
                # The node's lean −φ about the travel direction is the controller's β (+ left).
                ctrl.set_offset(-latest.robot_steering_offset)
            ref = None
            if cfg.control == "force":
                ref = track.at(latest, latest_t, t)

            # ---- measured apex (what the node also finds in measured_odom)
            if prev_vz > 0.0 >= v[2] and t - cur["t0"] > 0.1:
                psi = math.atan2(v[1], v[0])
                heading_unwrapped += (psi - heading_prev + math.pi) % (2 * math.pi) - math.pi
                heading_prev = psi
                if cur["td"] is not None:
                    vx_c, vy_c, wz_c = sched.current
                    strides.append(dict(
                        t_apex=t, x=float(com[0]), y=float(com[1]),
                        apex_speed=math.hypot(v[0], v[1]),
                        apex_height=float(com[2]) - ctrl.floor, heading=heading_unwrapped,
                        heading_ref=sched.psi_ref + sched.slip,
                        commanded_speed=math.hypot(vx_c, vy_c), commanded_yaw_rate=wz_c,
                        shaped_yaw_rate=sched.shaped, period=t - cur["t0"],
                        contact_time=(cur["lo"] - cur["td"]) if cur["lo"] else None,
                        t_touchdown=cur["td"], peak_leg_force=cur["peak"],
                        pitch_max_deg=math.degrees(cur["pitch"]),
                        roll_max_deg=math.degrees(cur["roll"]),
                        friction_ratio_max=cur["fric"], delta=cur["delta"], phi=cur["phi"],
                        template=dict(heading=latest.heading, yaw_rate=latest.yaw_rate,
                                      x=latest.com_x, y=latest.com_y,
                                      apex_speed=latest.last_apex_speed)))
                cur = dict(blank, t0=t)
                if pending_pushes and t >= pending_pushes[0][0]:
                    _, ix, iy = pending_pushes.pop(0)
                    push_until = t + PUSH_DURATION
                    push_f = (ix / PUSH_DURATION, iy / PUSH_DURATION)
                    pushes_done.append((t, ix, iy))
            prev_vz = v[2]

            force, tau_r, tau_p = ctrl.step(state, params, ref)
            data.ctrl[act["leg"]] = force
            data.ctrl[act["hip_roll"]] = tau_r
            data.ctrl[act["hip_pitch"]] = tau_p
            if ctrl.phase != phase_prev:
                if ctrl.phase == "stance":
                    cur["td"] = t
                    cur["delta"] = params.amplitude
                    cur["phi"] = latest.robot_steering_offset
                else:
                    cur["lo"] = t
                phase_prev = ctrl.phase
            roll, pitch = tilt_angles(state.torso_axes, ctrl.heading)
            cur["roll"] = max(cur["roll"], abs(roll))
            cur["pitch"] = max(cur["pitch"], abs(pitch))
            if ctrl.phase == "stance":
                cur["peak"] = max(cur["peak"], force)
                # The stance's friction demand, 10 ms after touchdown (offline_trial3d: why).
                if state.foot_force > 300.0 and t - cur["td"] > 0.01:
                    cur["fric"] = max(cur["fric"], contact_friction_ratio(model, data))
            on = t < push_until
            data.xfrc_applied[torso, 0] = push_f[0] if on else 0.0
            data.xfrc_applied[torso, 1] = push_f[1] if on else 0.0

            if k % odom_every == 0:
                rtrace.extend((t, float(com[0]), float(com[1]), float(com[2]), v[0], v[1], v[2],
                               roll, pitch, 1.0 if ctrl.phase == "stance" else 0.0, force,
                               tau_r, tau_p, ctrl.angles[1], ctrl.sag.lean_target))
            if qpos_every and k % qpos_every == 0:
                qposes.append(data.qpos.tolist())

            mujoco.mj_step(model, data)
            t_new = data.time
            ns = T0_NS + int(round(t_new * 1e9))

            fall_reason = fall_reason3d(state, com, ctrl, t_new, data)
            if fall_reason is not None:
                fell, fall_time = True, t_new
                break

            if (k + 1) % odom_every == 0:
                st2, com2 = sensors.read(data)
                vv = st2.com_vel
                io.publish_odom(ns, cfg.world_frame, float(com2[0]), float(com2[2]) - ctrl.floor,
                                vv[0], vv[2], y=float(com2[1]), vy=vv[1])
                io.publish_clock(ns)
                lock.pace(t_new)
    except NodeSilent as e:
        error = str(e)
        log(f"anchor3d: {error}")
    except KeyboardInterrupt:
        error = "interrupted"
    wall = lock.finish(error)
    return dict(
        fell=fell, fall_time=fall_time, fall_reason=fall_reason, error=error,
        sim_seconds=data.time, wall_seconds=wall,
        realtime_factor=data.time / wall if wall > 0 else None, **lock.result(cfg.max_lag),
        initial=initial, commands=sched.cmds, commands_sent=sched.sent, pushes=pushes_done,
        bad_twists=dict(windows=[list(b) for b in sched.bad], sent=sched.bad_sent),
        received={**received, **lock.received}, non_finite={**nonfinite, **lock.nonfinite},
        force_ref_mismatch_s=ctrl.sag.ref_mismatch_ticks * dt,
        strides=strides, events=events,
        robot_trace=np.frombuffer(rtrace, dtype=float).reshape(-1, len(ROBOT3_COLS)),
        template_trace=np.frombuffer(ttrace, dtype=float).reshape(-1, len(TEMPLATE3_COLS)),
        qpos=qposes, yaw_accel=YAW_ACCEL)
