#!/usr/bin/env python3
"""Offline (no ROS) trials of the 3-D MuJoCo monopod anchored to the 3-D quartic template
(issue 17 §3, first phase), and the acceptance scenarios.

A headless MuJoCo run of ``monopod3d.xml`` under ``controller3d.AnchorController3D``, with a
Python stand-in for what the node will do in 3-D (as ``offline_trial.py`` is for the planar one):

* at each **measured** robot apex (CoM vertical velocity crossing zero downwards, debounced
  0.1 s) the speed regulator ``offline_trial.delta_for_stride`` sets δ from the measured apex
  speed (horizontal) and height, about the template's steady gait of the commanded speed and yaw
  rate (``template3d.TurnGait``: δ, h*, the apex-map row J0 and ∂v'/∂δ of the turning stride),
  and the heading controller ``template3d.HeadingController`` sets the steering offset φ from the
  measured apex heading (feed-forward φ* of the steady turn, feedback through ∂Δψ/∂φ);
* the template's stride from the robot's measured apex with the same δ and φ
  (``template3d.next_apex3d``) is the per-stride comparison ("template" in the report, and the
  template's points in ``--figure``).

Scenarios (``--scenario``; or build one with ``--cmd-vel T:VX[:VY[:WZ]] ...``,
``--push T:IX[:IY] ...``): ``straight`` (300 strides at 5.46 m/s), ``circles`` (three circles at
5.0 m/s, ψ̇ = 0.5 rad/s), ``figure8``, ``speed_turn`` (5.0 → 5.8 m/s in a turn), ``pushes``
(15 N·s sideways, then 15 N·s forward), ``limit`` (the largest ψ̇ at 5 m/s kept for a full
circle); ``all`` runs every one and writes ``results/summary3d.md``.

    offline_trial3d.py --scenario circles --json out.json --figure out.png
    offline_trial3d.py --scenario all
"""
from __future__ import annotations

import argparse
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

from controller import Gains, RobotModel, StrideParams  # noqa: E402
from controller3d import AnchorController3D, Gains3D, RobotState3D  # noqa: E402
from offline_trial import delta_for_stride  # noqa: E402
from template3d import (HeadingController, StrideReference, TemplateParams,  # noqa: E402
                        TurnGait, next_apex3d)
from controller import ForceReference  # noqa: E402

RESULTS = os.path.join(HERE, "results")


# ---------------------------------------------------------------------------------------------
# Gaits, sensors
# ---------------------------------------------------------------------------------------------

class TurnTable:
    """TurnGait per (speed, yaw rate) on a grid of ``step`` in ψ̇, solved once (the node does this
    off the loop): a continuation in ψ̇ from the straight gait (the steady turn's basin is
    narrow), every grid point kept, so that a ramped yaw rate finds its gait."""

    def __init__(self, base: TemplateParams, steering: str, step: float = 0.05):
        self.base, self.steering, self.step = base, steering, step
        self.cache: dict[tuple, TurnGait] = {}

    def get(self, v: float, wz: float) -> TurnGait:
        n = int(round(wz / self.step))
        key = (round(v, 6), n)
        if key not in self.cache:
            g = self.cache.get((key[0], 0))
            if g is None:
                g = TurnGait.solve(self.base, v, 0.0, self.steering)
                self.cache[(key[0], 0)] = g
            sign = 1 if n > 0 else -1
            for i in range(1, abs(n) + 1):
                k = (key[0], sign * i)
                if k not in self.cache:
                    self.cache[k] = TurnGait.solve(self.base, v, sign * i * self.step,
                                                   self.steering,
                                                   guess=(g.delta, g.apex_height, g.phi))
                g = self.cache[k]
        return self.cache[key]


class Sensors3D:
    """Reads a RobotState3D from the sensors of monopod3d.xml."""

    NAMES = ("torso_quat", "torso_angvel", "hip_pos", "hip_roll_q", "hip_pitch_q", "leg_q",
             "hip_roll_qd", "hip_pitch_qd", "leg_qd", "leg_zaxis", "leg_angvel", "com",
             "com_vel", "foot_touch", "foot_pos", "foot_vel")

    def __init__(self, model):
        self.a = {n: model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, n)]
                  for n in self.NAMES}
        self.mat = np.zeros(9)

    def read(self, data):
        sd, a = data.sensordata, self.a

        def v3(n):
            i = a[n]
            return (float(sd[i]), float(sd[i + 1]), float(sd[i + 2]))

        q = sd[a["torso_quat"]:a["torso_quat"] + 4]
        mujoco.mju_quat2Mat(self.mat, q)
        R = self.mat
        axes = ((R[0], R[3], R[6]), (R[1], R[4], R[7]), (R[2], R[5], R[8]))
        lz = v3("leg_zaxis")
        st = RobotState3D(t=float(data.time), hip_pos=v3("hip_pos"), com_vel=v3("com_vel"),
                          torso_axes=axes, torso_angvel=v3("torso_angvel"),
                          leg_dir=(-lz[0], -lz[1], -lz[2]), leg_angvel=v3("leg_angvel"),
                          hip_roll=float(sd[a["hip_roll_q"]]),
                          hip_pitch=float(sd[a["hip_pitch_q"]]),
                          leg_s=float(sd[a["leg_q"]]), leg_sd=float(sd[a["leg_qd"]]),
                          foot_force=float(sd[a["foot_touch"]]),
                          foot_z=float(sd[a["foot_pos"] + 2]))
        return st, v3("com")


def fall_reason3d(state, com, ctrl, t: float, data) -> str | None:
    """Why the 3-D robot counts as fallen at time t (None: it has not): its CoM below 0.55 m,
    the torso tilted beyond 60°, a stance longer than 1 s, or a non-finite state."""
    if com[2] < 0.55:
        return "CoM below 0.55 m"
    if state.torso_axes[2][2] < math.cos(math.radians(60)):
        return "torso tilt beyond 60 deg"
    if ctrl.phase == "stance" and t - ctrl.sag.t_touchdown > 1.0:
        return "stance longer than 1 s"
    if not np.all(np.isfinite(data.qpos)):
        return "non-finite state"
    return None


def load_monopod3d():
    """monopod3d.xml loaded: (model, data, sensors, torso body id, actuator ids by name, qpos
    addresses of the hip and leg joints)."""
    model = mujoco.MjModel.from_xml_path(os.path.join(HERE, "monopod3d.xml"))
    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    act = {n: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
           for n in ("leg", "hip_roll", "hip_pitch")}
    jadr = {n: model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]
            for n in ("hip_roll", "hip_pitch", "leg")}
    return model, mujoco.MjData(model), Sensors3D(model), torso, act, jadr


def tilt_angles(axes, heading: float) -> tuple[float, float]:
    """Torso (roll, pitch) in the travel frame [rad]: pitch + nose-down about the lateral axis,
    roll + right side down about the direction of travel."""
    z = axes[2]
    c, s = math.cos(heading), math.sin(heading)
    zf, zl = c * z[0] + s * z[1], -s * z[0] + c * z[1]
    return math.atan2(-zl, z[2]), math.atan2(zf, z[2])


# ---------------------------------------------------------------------------------------------
# The trial
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Trial3DConfig:
    sim_seconds: float = 30.0
    control: str = "impedance"
    cmd_vel: list = dataclasses.field(default_factory=list)   # [(t, vx, vy, wz)]
    pushes: list = dataclasses.field(default_factory=list)    # [(t, ix, iy)] N·s, world
    eps: float = 30.0
    mu: float = 0.493
    k_i: float = 0.05
    v0: float = 5.46
    steering: str = "lean"
    heading_kp: float = 0.5
    heading_ki: float = 0.05
    yaw_accel: float = 2.0    # largest change of the commanded yaw rate [rad/s²]
    # The heading reference advances at the shaped yaw rate ("shaped"), or at the commanded one
    # ("command": the shaping then only eases the feed-forward, and the heading feedback has
    # to catch up the ramp's lag, 0.25 rad at a ±0.5 rad/s reversal: fell, NOTES.md).
    heading_reference: str = "shaped"
    gains: Gains = dataclasses.field(default_factory=Gains)
    gains3d: Gains3D = dataclasses.field(default_factory=Gains3D)
    trace: bool = False


def command_at(cmds, t, v0):
    """(speed, direction offset, yaw rate) commanded at t: the last (T, VX, VY, WZ) with T ≤ t."""
    vx, vy, wz = v0, 0.0, 0.0
    for c in cmds:
        if c[0] <= t:
            vx, vy, wz = c[1], c[2], c[3]
    return math.hypot(vx, vy), math.atan2(vy, vx), wz


def run_trial3d(cfg: Trial3DConfig) -> dict:
    base = TemplateParams(energy_regulation=cfg.eps, vbla_mu=cfg.mu)
    table = TurnTable(base, cfg.steering)
    cmds = sorted(tuple(c) for c in cfg.cmd_vel)
    v_c, dir_c, _ = command_at(cmds, 0.0, cfg.v0)
    wz_c = 0.0   # the shaped yaw rate (released running straight)
    for c in cmds:  # precompute off the loop
        table.get(math.hypot(c[1], c[2]), c[3])

    model, data, sensors, torso, act, jadr = load_monopod3d()
    dt = model.opt.timestep

    # Release at the template's apex of the commanded straight gait: CoM at (0, 0, h*), speed v*
    # along x, leg at rest length along the VBLA direction, torso upright.
    straight = table.get(v_c, 0.0)
    from controller import vbla_angle
    alpha0 = vbla_angle(straight.speed, 0.0, cfg.mu, base.gravity)
    data.qpos[:] = 0.0
    data.qpos[3] = 1.0
    data.qpos[jadr["hip_pitch"]] = alpha0
    mujoco.mj_forward(model, data)
    data.qpos[2] += straight.apex_height - data.subtree_com[torso][2]
    data.qvel[:] = 0.0
    data.qvel[0] = straight.speed
    mujoco.mj_forward(model, data)

    def stride_params(d):
        q = base.with_amplitude(d)
        return StrideParams(leg_length=q.leg_length, stiffness=q.stiffness, damping=q.damping,
                            amplitude=d, vbla_mu=q.vbla_mu, gravity=q.gravity)

    delta, integ = straight.delta, 0.0
    params = stride_params(delta)
    ctrl = AnchorController3D(cfg.control, RobotModel(), cfg.gains, cfg.gains3d, cfg.steering)
    heading_ctl = HeadingController(k_p=cfg.heading_kp, k_i=cfg.heading_ki)
    state, com = sensors.read(data)
    ctrl.reset(state, params, floor=0.0)
    heading_ctl.advance(0.0, 0.0)
    phi = 0.0

    strides = []
    blank = dict(peak=0.0, pitch=0.0, roll=0.0, td=None, lo=None, fric=0.0)
    cur = dict(blank, t0=0.0)
    prev_vz = state.com_vz if hasattr(state, "com_vz") else state.com_vel[2]
    heading_prev, heading_unwrapped = 0.0, 0.0
    pending_pushes = sorted(tuple(p) for p in cfg.pushes)
    push_until, push_f = -1.0, (0.0, 0.0)
    fell, fall_time, fall_reason = False, None, None
    trace, qpos_trace = [], []
    n_steps = int(round(cfg.sim_seconds / dt))
    wall0 = time.perf_counter()
    phase_prev = ctrl.phase
    last_apex = None
    reference, t_ref0 = None, 0.0
    for k in range(n_steps):
        t = data.time
        state, com = sensors.read(data)
        v = state.com_vel
        v_c, dir_c, wz_cmd = command_at(cmds, t, cfg.v0)
        # Command shaping: the yaw rate follows the command at most at `yaw_accel` (a step of
        # ψ̇ would ask the first turning stride for the whole steady turn's lean and δ at once).
        dw = cfg.yaw_accel * dt
        wz_c = min(max(wz_cmd, wz_c - dw), wz_c + dw)
        wz_ref = wz_cmd if cfg.heading_reference == "command" else wz_c
        heading_ctl.advance(t, wz_ref)
        # ---- measured apex: speed regulator, heading controller, the template's stride from it
        if prev_vz > 0.0 >= v[2] and t - cur["t0"] > 0.1:
            h_m = com[2] - ctrl.floor
            v_m = math.hypot(v[0], v[1])
            psi = math.atan2(v[1], v[0])
            heading_unwrapped += (psi - heading_prev + math.pi) % (2 * math.pi) - math.pi
            heading_prev = psi
            gait = table.get(v_c, wz_c)
            delta, integ = delta_for_stride(v_m, h_m, v_c, gait.as_speed_gait(base.alpha),
                                            integ, cfg.k_i)
            # Heading: the reference plus the commanded direction of travel atan2(VY, VX).
            phi = heading_ctl.offset(t, heading_unwrapped, wz_ref, gait.steering_gain,
                                     phi_ff=gait.phi, direction=dir_c)
            ctrl.set_offset(phi)
            params = stride_params(delta)
            roll_now, pitch_now = tilt_angles(state.torso_axes, psi)
            if strides or cur["td"] is not None:
                tmpl = template_stride(base, last_apex) if last_apex else None
                rec = dict(t_apex=t, x=com[0], y=com[1], apex_speed=v_m, apex_height=h_m,
                           heading=heading_unwrapped, commanded_speed=v_c,
                           commanded_yaw_rate=wz_cmd, shaped_yaw_rate=wz_c,
                           heading_ref=heading_ctl.psi_ref + dir_c,
                           heading_integral=heading_ctl.integral,
                           period=t - cur["t0"],
                           contact_time=(cur["lo"] - cur["td"]) if cur["lo"] and cur["td"]
                           else None,
                           peak_leg_force=cur["peak"], pitch_max_deg=math.degrees(cur["pitch"]),
                           roll_max_deg=math.degrees(cur["roll"]),
                           friction_ratio_max=cur["fric"],
                           delta=delta, integral=integ, phi=phi,
                           touchdown_leg=cur.get("td_leg"),
                           template=tmpl)
                strides.append(rec)
            last_apex = dict(state=(com[0], com[1], h_m, v[0], v[1]), delta=delta, phi=phi,
                             steering=cfg.steering)
            if cfg.control == "force":
                # Force mode: the template resynced at this measured apex (feedback: resync).
                try:
                    reference = StrideReference(base.with_amplitude(delta), last_apex["state"],
                                                phi, steering=cfg.steering)
                    t_ref0 = t
                except ValueError:
                    reference = None
            cur = dict(blank, t0=t)
            if pending_pushes and t >= pending_pushes[0][0]:
                _, ix, iy = pending_pushes.pop(0)
                push_until, push_f = t + 0.01, (ix / 0.01, iy / 0.01)
        prev_vz = v[2]

        ref = None
        if cfg.control == "force":
            ref = ForceReference(0.0, 0.0, 0.0, False)
            if reference is not None:
                on, f_ref, s_ref, sd_ref = reference.at(t - t_ref0)
                ref = ForceReference(f_ref, s_ref, sd_ref, on)
        force, tau_r, tau_p = ctrl.step(state, params, ref)
        data.ctrl[act["leg"]] = force
        data.ctrl[act["hip_roll"]] = tau_r
        data.ctrl[act["hip_pitch"]] = tau_p
        if ctrl.phase != phase_prev:
            cur["td" if ctrl.phase == "stance" else "lo"] = t
            if ctrl.phase == "stance":
                # The leg at touchdown against its target: sagittal angle and lean [rad].
                cur["td_leg"] = dict(alpha=ctrl.angles[0], beta=ctrl.angles[1],
                                     alpha_target=ctrl.sag.debug[0],
                                     beta_target=ctrl.sag.lean_target, s=state.leg_s)
            phase_prev = ctrl.phase
        roll, pitch = tilt_angles(state.torso_axes, ctrl.heading)
        cur["roll"] = max(cur["roll"], abs(roll))
        cur["pitch"] = max(cur["pitch"], abs(pitch))
        if ctrl.phase == "stance":
            cur["peak"] = max(cur["peak"], force)
            fn = state.foot_force
            # The stance's friction demand, leaving out the first 10 ms (the touchdown impact:
            # the retracting foot meets the floor moving and slides for a tick or two).
            if fn > 300.0 and cur["td"] is not None and t - cur["td"] > 0.01:
                cur["fric"] = max(cur["fric"], contact_friction_ratio(model, data))
        on = t < push_until
        data.xfrc_applied[torso, 0] = push_f[0] if on else 0.0
        data.xfrc_applied[torso, 1] = push_f[1] if on else 0.0
        if cfg.trace and k % 10 == 0:
            qpos_trace.append(data.qpos.tolist())
            trace.append((t, com[0], com[1], com[2], v[0], v[1], v[2], roll, pitch,
                          *state.hip_pos, *state.leg_dir, state.leg_s,
                          1.0 if ctrl.phase == "stance" else 0.0, force, tau_r, tau_p))
        mujoco.mj_step(model, data)
        fall_reason = fall_reason3d(state, com, ctrl, t, data)
        if fall_reason is not None:
            fell, fall_time = True, t
            break
    wall = time.perf_counter() - wall0
    res = dict(fell=fell, fall_time=fall_time, fall_reason=fall_reason, sim_seconds=data.time,
               force_ref_mismatch_s=ctrl.sag.ref_mismatch_ticks * dt,
               wall_seconds=wall, realtime_factor=data.time / wall if wall else None,
               config=dict(control=cfg.control, eps=cfg.eps, mu=cfg.mu, k_i=cfg.k_i,
                           steering=cfg.steering, heading_kp=cfg.heading_kp,
                           yaw_accel=cfg.yaw_accel, heading_reference=cfg.heading_reference,
                           heading_ki=cfg.heading_ki, v0=cfg.v0, cmd_vel=cmds,
                           pushes=cfg.pushes, gains=dataclasses.asdict(cfg.gains),
                           gains3d=dataclasses.asdict(cfg.gains3d)),
               gaits={f"{g.speed}:{g.yaw_rate:.3f}": dataclasses.asdict(g)
                      for g in table.cache.values()},
               strides=strides, trace=trace if cfg.trace else None,
               qpos=qpos_trace if cfg.trace else None)
    return res


def contact_friction_ratio(model, data) -> float:
    """|F_tangential| / F_normal of the foot's contact (0 without one)."""
    f6 = np.zeros(6)
    best = 0.0
    for i in range(data.ncon):
        mujoco.mj_contactForce(model, data, i, f6)
        if f6[0] > 1.0:
            best = max(best, math.hypot(f6[1], f6[2]) / f6[0])
    return best


def template_stride(base: TemplateParams, apex: dict) -> dict | None:
    """The template's stride from the robot's measured apex with the robot's δ and φ."""
    try:
        st = next_apex3d(base.with_amplitude(apex["delta"]), apex["state"], apex["phi"],
                         steering=apex["steering"])
    except ValueError:
        return None
    return dict(apex_speed=st.speed, period=st.period, contact_time=st.contact_time,
                peak_leg_force=st.peak_force, heading_change=st.heading_change,
                friction_ratio=st.friction_ratio, x=st.state[0], y=st.state[1])


# ---------------------------------------------------------------------------------------------
# Metrics
# ---------------------------------------------------------------------------------------------

def fit_circle(x, y) -> tuple[float, float, float]:
    """Least-squares circle (Kåsa): centre (a, b), radius r."""
    x, y = np.asarray(x), np.asarray(y)
    A = np.c_[2 * x, 2 * y, np.ones_like(x)]
    sol, *_ = np.linalg.lstsq(A, x * x + y * y, rcond=None)
    a, b, c = sol
    return float(a), float(b), float(math.sqrt(c + a * a + b * b))


def circle_metrics(strides, t0: float, t1: float, shift: float = 0.0,
                   fit_until: float = math.inf, fit_from: float = -math.inf) -> list[dict]:
    """Per full circle of the command given at t0 (until t1): windows [t0 + k·T, t0 + (k+1)·T],
    T = 2π/|ψ̇_c|. Mean yaw rate = the robot's heading change over the window / T (heading
    interpolated linearly between measured apexes: it turns only in stance, which is centred
    between two apexes, so the interpolation is good to ~10 % of one stride's turn), radius
    fitted (Kåsa) to the apexes inside the window, mean apex speed. ``shift`` moves the windows
    later: by half the yaw-rate ramp of the command shaping, they are the circles of the shaped
    command (a linear ramp over τ turns the heading as a step at τ/2 would); the radius is
    fitted to the apexes before ``fit_until`` only (a speed step right after the segment) and
    after ``fit_from`` (the end of the yaw-rate ramp: a path whose curvature is still ramping is
    not a circle)."""
    seg = [s for s in strides if t0 <= s["t_apex"] < t1]
    if not seg or seg[0]["commanded_yaw_rate"] == 0.0:
        return []
    wz = seg[0]["commanded_yaw_rate"]
    period = 2 * math.pi / abs(wz)
    t = np.array([s["t_apex"] for s in strides])
    psi = np.array([s["heading"] for s in strides])
    out = []
    k = 0
    while True:
        a, b = t0 + shift + k * period, t0 + shift + (k + 1) * period
        if b > min(t1, t[-1]) + 1e-9:
            break
        pts = [s for s in strides if max(a, fit_from) <= s["t_apex"] <= min(b, fit_until)]
        if len(pts) < 3:
            break
        dpsi = float(np.interp(b, t, psi) - np.interp(a, t, psi))
        _, _, r = fit_circle([p["x"] for p in pts], [p["y"] for p in pts])
        out.append(dict(t_start=a, t_end=b, strides=len(pts), yaw_rate=dpsi / period,
                        heading_change=dpsi, commanded_yaw_rate=wz, radius=r,
                        commanded_radius=pts[-1]["commanded_speed"] / abs(wz),
                        mean_speed=float(np.mean([p["apex_speed"] for p in pts]))))
        k += 1
    return out


def speed_settle(strides, t0: float, t1: float, band: float = 0.02) -> dict:
    seg = [s for s in strides if t0 <= s["t_apex"] < t1]
    if not seg:
        return dict(settle_strides=None)
    err = [(s["apex_speed"] - s["commanded_speed"]) / s["commanded_speed"] for s in seg]
    settle = next((i + 1 for i in range(len(err)) if all(abs(e) <= band for e in err[i:])), None)
    return dict(settle_strides=settle, max_err_after_25=max((abs(e) for e in err[25:]),
                                                          default=None),
                rms_last10=math.sqrt(sum(e * e for e in err[-10:]) / len(err[-10:])))


def heading_error(s) -> float:
    return s["heading"] - s["heading_ref"]


def summarise(name: str, res: dict) -> dict:
    st = res["strides"]
    out = dict(scenario=name, fell=res["fell"], fall_reason=res["fall_reason"],
               fall_time=res["fall_time"], strides=len(st), sim_seconds=res["sim_seconds"],
               wall_seconds=res["wall_seconds"])
    if not st:
        return out
    out["max_roll_deg"] = max(s["roll_max_deg"] for s in st)
    out["max_pitch_deg"] = max(s["pitch_max_deg"] for s in st)
    out["max_friction_ratio"] = max(s["friction_ratio_max"] for s in st)
    out["max_peak_leg_force"] = max(s["peak_leg_force"] for s in st)
    out["max_abs_heading_error_deg"] = math.degrees(max(abs(heading_error(s)) for s in st))
    cmds = res["config"]["cmd_vel"]
    bounds = sorted({0.0, *(c[0] for c in cmds)}) + [math.inf]
    segs = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        seg = [s for s in st if a <= s["t_apex"] < b]
        if not seg:
            continue
        d = dict(t_start=a, commanded_speed=seg[-1]["commanded_speed"],
                 commanded_yaw_rate=seg[-1]["commanded_yaw_rate"], strides=len(seg),
                 **speed_settle(st, a, b))
        if seg[0]["commanded_yaw_rate"] != 0.0:
            d["circles"] = circle_metrics(st, a, b)
            prev = [s for s in st if s["t_apex"] < a]
            w0 = prev[-1]["commanded_yaw_rate"] if prev else 0.0
            accel = res["config"].get("yaw_accel", 2.0)
            shift = abs(seg[0]["commanded_yaw_rate"] - w0) / (2 * accel)
            d["circles_of_shaped_command"] = circle_metrics(st, a, b + shift, shift, b)
        d["max_abs_heading_error_deg_after_25"] = math.degrees(max(
            (abs(heading_error(s)) for s in seg[25:]), default=0.0))
        segs.append(d)
    out["segments"] = segs
    return out


# ---------------------------------------------------------------------------------------------
# Scenarios
# ---------------------------------------------------------------------------------------------

CIRCLE_T = 2 * math.pi / 0.5   # one circle at 0.5 rad/s [s]


def scenario(name: str) -> Trial3DConfig:
    if name == "straight":
        return Trial3DConfig(sim_seconds=112.0, v0=5.46)
    if name == "circles":
        return Trial3DConfig(sim_seconds=3.0 + 3 * CIRCLE_T + 1.0, v0=5.0,
                             cmd_vel=[(3.0, 5.0, 0.0, 0.5)])
    if name == "circles_cw":
        return Trial3DConfig(sim_seconds=3.0 + 3 * CIRCLE_T + 1.0, v0=5.0,
                             cmd_vel=[(3.0, 5.0, 0.0, -0.5)])
    if name == "figure8":
        t1 = 3.0 + CIRCLE_T
        return Trial3DConfig(sim_seconds=t1 + CIRCLE_T + 3.0, v0=5.0,
                             cmd_vel=[(3.0, 5.0, 0.0, 0.5), (t1, 5.0, 0.0, -0.5),
                                      (t1 + CIRCLE_T, 5.0, 0.0, 0.0)])
    if name == "speed_turn":
        return Trial3DConfig(sim_seconds=3.0 + 3 * CIRCLE_T, v0=5.0,
                             cmd_vel=[(3.0, 5.0, 0.0, 0.5), (3.0 + CIRCLE_T, 5.8, 0.0, 0.5)])
    if name == "pushes":
        return Trial3DConfig(sim_seconds=30.0, v0=5.0, pushes=[(8.0, 0.0, 15.0),
                                                               (18.0, 15.0, 0.0)])
    raise ValueError(f"unknown scenario {name!r}")


def push_recovery(res: dict, window: int = 15, bound_deg: float = 5.0) -> list[dict]:
    st = res["strides"]
    out = []
    for p in res["config"]["pushes"]:
        after = [i for i, s in enumerate(st) if s["t_apex"] > p[0]]
        if not after:
            continue
        i0 = after[0]
        errs = [math.degrees(abs(heading_error(s))) for s in st[i0:]]
        back = next((i for i in range(len(errs)) if all(e <= bound_deg for e in
                                                          errs[i:i + 30])), None)
        back1 = next((i for i in range(len(errs)) if all(e <= 1.0 for e in errs[i:i + 30])),
                     None)
        out.append(dict(t=p[0], impulse=p[1:], max_heading_error_deg=max(errs[:30]),
                        strides_until_within_5deg=back, strides_until_within_1deg=back1,
                        max_speed_dev=max(abs(s["apex_speed"] - s["commanded_speed"])
                                          / s["commanded_speed"] for s in st[i0:i0 + 30])))
    return out


# ---------------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------------

def figure(path: str, res: dict, title: str = ""):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    st = res["strides"]
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.2))
    ax[0].plot([0] + [s["x"] for s in st], [0] + [s["y"] for s in st], ".-", ms=2, lw=0.8,
               label="robot (measured apexes)")
    # The template's stride from each measured robot apex (resynced, with the robot's δ, φ).
    tm = [(s["template"]["x"], s["template"]["y"]) for s in st
          if s.get("template") and "x" in s["template"]]
    if tm:
        tm = np.array(tm)
        ax[0].plot(tm[:, 0], tm[:, 1], "x", ms=3, color="tab:orange",
                   label="template's next apex from each robot apex")
    # Commanded path: the reference heading integrated at the commanded speed.
    t_prev, x, y, pts = 0.0, 0.0, 0.0, [(0.0, 0.0)]
    for s in st:
        dtt = s["t_apex"] - t_prev
        x += s["commanded_speed"] * math.cos(s["heading_ref"]) * dtt
        y += s["commanded_speed"] * math.sin(s["heading_ref"]) * dtt
        t_prev = s["t_apex"]
        pts.append((x, y))
    pts = np.array(pts)
    ax[0].plot(pts[:, 0], pts[:, 1], "k:", lw=1, label="commanded (reference heading × speed)")
    ax[0].set_aspect("equal")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("y [m]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("top view " + title)
    t = [s["t_apex"] for s in st]
    ax[1].plot(t, [s["heading"] for s in st], ".-", ms=2, label="robot heading (apex)")
    ax[1].plot(t, [s["heading_ref"] for s in st], "k:", label="reference heading")
    th = [(s["t_apex"], prev["heading"] + s["template"]["heading_change"])
          for prev, s in zip(st, st[1:]) if s.get("template")]
    if th:
        th = np.array(th)
        ax[1].plot(th[:, 0], th[:, 1], "x", ms=3, color="tab:orange",
                   label="template (stride from the robot's last apex)")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("heading ψ [rad]")
    ax2 = ax[1].twinx()
    ax2.plot(t, [s["apex_speed"] for s in st], "g.", ms=2, label="apex speed")
    ax2.set_ylabel("apex speed [m/s]", color="g")
    ax[1].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def animation(path: str, cfg: Trial3DConfig, t_from: float = 3.0, t_to: float = 9.0,
              fps: int = 20) -> str:
    """A short animation of the robot from t_from to t_to: MuJoCo's offscreen renderer where it
    works here (MUJOCO_GL=egl; osmesa is tried too), otherwise a stick figure drawn from the
    trace with matplotlib's 'pillow' writer. Returns which of the two it made."""
    cfg = dataclasses.replace(cfg, sim_seconds=t_to, trace=True)
    res = run_trial3d(cfg)
    every = max(int(round(1.0 / fps / 0.005)), 1)
    keep = [i for i, r in enumerate(res["trace"]) if r[0] >= t_from][::every]
    try:
        _render_mujoco(path, [res["qpos"][i] for i in keep], fps)
        return "MuJoCo offscreen renderer (MUJOCO_GL=" + os.environ.get("MUJOCO_GL", "") + ")"
    except Exception as e:  # noqa: BLE001 - any renderer failure falls back to the drawing
        print(f"MuJoCo offscreen rendering unavailable ({type(e).__name__}: {e}); "
              "drawing a stick figure")
    tr = np.array(res["trace"])
    frames = tr[keep]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    fig = plt.figure(figsize=(5, 4))
    ax = fig.add_subplot(projection="3d")

    def draw(i):
        ax.cla()
        r = frames[i]
        hip, d = r[10:13], r[13:16]
        foot = hip + (1.0 - r[16]) * d
        ax.plot(tr[:, 1], tr[:, 2], 0 * tr[:, 1], "k:", lw=0.5)
        ax.plot([hip[0], foot[0]], [hip[1], foot[1]], [hip[2], foot[2]], "-", lw=3,
                color="tab:red" if r[17] > 0.5 else "tab:orange")
        ax.plot([hip[0]] * 2, [hip[1]] * 2, [hip[2], hip[2] + 0.5], "-", lw=6, color="tab:blue")
        ax.set_xlim(hip[0] - 1.5, hip[0] + 1.5)
        ax.set_ylim(hip[1] - 1.5, hip[1] + 1.5)
        ax.set_zlim(0, 2)
        ax.set_title(f"t = {r[0]:.2f} s")

    FuncAnimation(fig, draw, frames=len(frames)).save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return "stick figure (matplotlib)"


def _render_mujoco(path: str, qposes, fps: int):
    """Replays the recorded joint positions through MuJoCo's renderer, camera following the
    torso; writes a GIF with Pillow."""
    if "MUJOCO_GL" not in os.environ:
        os.environ["MUJOCO_GL"] = "egl"
    from PIL import Image

    model = mujoco.MjModel.from_xml_path(os.path.join(HERE, "monopod3d.xml"))
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, 240, 320)
    cam = mujoco.MjvCamera()
    cam.distance, cam.elevation, cam.azimuth = 4.5, -20.0, 135.0
    images = []
    for q in qposes:
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        cam.lookat[:] = (data.qpos[0], data.qpos[1], 0.6)
        renderer.update_scene(data, camera=cam)
        images.append(Image.fromarray(renderer.render()).convert("P", palette=Image.ADAPTIVE,
                                                                  colors=64))
    renderer.close()
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps),
                   loop=0, optimize=True)


# ---------------------------------------------------------------------------------------------
# main
# ---------------------------------------------------------------------------------------------

def parse_cmd(items):
    out = []
    for it in items or []:
        f = [float(x) for x in it.split(":")]
        if len(f) < 2 or len(f) > 4:
            raise SystemExit(f"--cmd-vel wants T:VX[:VY[:WZ]], got {it!r}")
        out.append((f[0], f[1], f[2] if len(f) > 2 else 0.0, f[3] if len(f) > 3 else 0.0))
    return out


def parse_push(items):
    out = []
    for it in items or []:
        f = [float(x) for x in it.split(":")]
        if len(f) not in (2, 3):
            raise SystemExit(f"--push wants T:IX[:IY], got {it!r}")
        out.append((f[0], f[1], f[2] if len(f) > 2 else 0.0))
    return out


def template_limit(base: TemplateParams, steering: str, v: float = 5.0, step: float = 0.05,
                   friction: float = 0.8, max_force: float = 3000.0) -> dict:
    """The template's largest steady yaw rate at speed v: continuation of the steady turn in ψ̇
    until it stops existing, or its stance leaves the friction cone μ_f, or its peak leg force
    exceeds the leg's limit. Returns the last admissible turn and what ended the sweep."""
    g = TurnGait.solve(base, v, 0.0, steering)
    last, reason, wz = g, None, 0.0
    while wz < 5.0:
        wz += step
        try:
            g = TurnGait.solve(base, v, wz, steering, guess=(g.delta, g.apex_height, g.phi))
        except ValueError as e:
            reason = f"no steady turn beyond: {e}"
            break
        if g.friction_ratio > friction:
            reason = f"friction ratio {g.friction_ratio:.3f} > {friction}"
            break
        if g.peak_force > max_force:
            reason = f"peak force {g.peak_force:.0f} N > {max_force:.0f} N"
            break
        last = g
    return dict(yaw_rate=last.yaw_rate, radius=v / last.yaw_rate if last.yaw_rate else None,
                gait=dataclasses.asdict(last), ended_by=reason)


def robot_limit(rates, v: float = 5.0, steering: str = "lean") -> list[dict]:
    """For each ψ̇: does the robot keep it for a full circle (no fall, the mean yaw rate of the
    shaped command's first circle within 2 % of the command)? Entry 3 s straight, one circle
    and a third."""
    out = []
    for wz in rates:
        circle_t = 2 * math.pi / wz
        cfg = Trial3DConfig(sim_seconds=3.0 + 8.0 + 1.3 * circle_t, v0=v, steering=steering,
                            cmd_vel=[(3.0, v, 0.0, wz)])
        try:
            res = run_trial3d(cfg)
        except ValueError as e:
            out.append(dict(yaw_rate=wz, kept=False, reason=str(e)))
            continue
        # The circle of the shaped command (the ramp's lag is the shaping's, not the robot's).
        circles = circle_metrics(res["strides"], 3.0, math.inf, wz / (2 * cfg.yaw_accel))
        ok = (not res["fell"]) and bool(circles) and \
            abs(circles[0]["yaw_rate"] / wz - 1) <= 0.02
        out.append(dict(yaw_rate=wz, kept=ok, fell=res["fell"], fall_reason=res["fall_reason"],
                        circle=circles[0] if circles else None,
                        max_roll_deg=max((s["roll_max_deg"] for s in res["strides"]), default=None),
                        max_friction_ratio=max((s["friction_ratio_max"] for s in res["strides"]),
                                               default=None)))
        print(out[-1], flush=True)
    return out


SCENARIOS = ("straight", "circles", "circles_cw", "figure8", "speed_turn", "pushes")


def _circles_text(summ: dict, key: str = "circles") -> str:
    rows = []
    for seg in summ["segments"]:
        for c in seg.get(key, []):
            rows.append(f"ψ̇ {c['commanded_yaw_rate']:+.1f}: {c['yaw_rate']:+.4f} rad/s "
                        f"({100 * (c['yaw_rate'] / c['commanded_yaw_rate'] - 1):+.2f} %), "
                        f"R {c['radius']:.2f} m ({100 * (c['radius'] / c['commanded_radius'] - 1):+.1f} %), "
                        f"v {c['mean_speed']:.3f} m/s")
    return "; ".join(rows)


def write_summary(path: str = os.path.join(RESULTS, "summary3d.md")):
    """results/summary3d.md from the scenario JSONs of results/ (run them first)."""
    lines = ["# 3-D monopod, offline (offline_trial3d.py)", "",
             "Impedance control unless noted; ε = 30, μ = 0.493, k_I = 0.05, lean steering, "
             "heading k_p = 0.5, k_i = 0.05. Regenerate: `offline_trial3d.py --scenario X` for "
             "each scenario, then `--summary`.", "",
             "| scenario | fell | strides | max roll / pitch [°] | friction max | "
             "peak leg force max [N] | result |", "|---|---|---|---|---|---|---|"]
    for name in (*SCENARIOS, "figure8_force"):
        f = os.path.join(RESULTS, f"{name}3d.json")
        if not os.path.exists(f):
            continue
        with open(f) as fh:
            summ = full_summary(name, json.load(fh))
        extra = []
        if name == "straight":
            extra.append(f"max |heading| {summ['max_abs_heading_deg']:.4f}°, lateral drift "
                         f"{100 * summ['lateral_drift_m']:.2f} cm, speed RMS(last 10) "
                         f"{100 * summ['segments'][0]['rms_last10']:.3f} %")
        for seg in summ["segments"]:
            if seg["t_start"] > 0 and seg.get("settle_strides") is not None:
                extra.append(f"from {seg['t_start']:.1f} s (v {seg['commanded_speed']}, ψ̇ "
                             f"{seg['commanded_yaw_rate']:+.1f}): speed within 2 % after "
                             f"{seg['settle_strides']} strides, max |e| after 25 "
                             f"{100 * (seg['max_err_after_25'] or 0):.2f} %, heading error after 25"
                             f" ≤ {seg['max_abs_heading_error_deg_after_25']:.2f}°")
        c = _circles_text(summ)
        if c:
            extra.append("circles from the command's time: " + c)
        c = _circles_text(summ, "circles_of_shaped_command")
        if c:
            extra.append("circles of the shaped command: " + c)
        if "figure8_closure_m" in summ:
            extra.append(f"figure-8 ends {summ['figure8_closure_m']:.2f} m from its start")
        for p in summ.get("pushes", []):
            extra.append(f"push {p['impulse']} N·s at {p['t']:.0f} s: heading error max "
                         f"{p['max_heading_error_deg']:.1f}°, within 5° after "
                         f"{p['strides_until_within_5deg']} strides (within 1° after "
                         f"{p.get('strides_until_within_1deg')}), speed dev max "
                         f"{100 * p['max_speed_dev']:.1f} %")
        lines.append(f"| {name} | {summ['fell']} | {summ['strides']} | "
                     f"{summ['max_roll_deg']:.1f} / {summ['max_pitch_deg']:.1f} | "
                     f"{summ['max_friction_ratio']:.2f} | {summ['max_peak_leg_force']:.0f} | "
                     + "<br>".join(extra) + " |")
    f = os.path.join(RESULTS, "limit3d.json")
    if os.path.exists(f):
        with open(f) as fh:
            lim = json.load(fh)
        tl = lim["template"]
        lines += ["", "## The limit at 5 m/s", "",
                  f"Template (steady turns, continuation in ψ̇): largest {tl['yaw_rate']:.2f} rad/s "
                  f"(radius {tl['radius']:.2f} m); the sweep ended by: {tl['ended_by']}.", "",
                  "| ψ̇ [rad/s] | robot keeps it | circle's mean yaw rate | radius [m] | "
                  "max roll [°] | friction max |", "|---|---|---|---|---|---|"]
        for r in lim["robot"]:
            c = r.get("circle") or {}
            lines.append(f"| {r['yaw_rate']} | {r['kept']} {r.get('fall_reason') or ''} | "
                         f"{c.get('yaw_rate', float('nan')):.4f} | {c.get('radius', float('nan')):.2f} | "
                         f"{r.get('max_roll_deg') or float('nan'):.1f} | "
                         f"{r.get('max_friction_ratio') or float('nan'):.2f} |")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


def full_summary(name: str, res: dict) -> dict:
    """The scenario's acceptance figures: ``summarise`` plus pushes, figure-8 closure, drift."""
    summ = summarise(name, res)
    st = res["strides"]
    cfg = res["config"]
    if cfg["pushes"]:
        summ["pushes"] = push_recovery(res)
    if name.startswith("figure8") and st:
        cmds = cfg["cmd_vel"]
        start = next(s for s in reversed(st) if s["t_apex"] <= cmds[0][0])
        end = next((s for s in st if s["t_apex"] >= cmds[2][0]), st[-1])
        summ["figure8_closure_m"] = math.hypot(end["x"] - start["x"], end["y"] - start["y"])
    if name == "straight" and st:
        summ["lateral_drift_m"] = st[-1]["y"]
        summ["max_abs_heading_deg"] = math.degrees(max(abs(s["heading"]) for s in st))
    return summ


def run_named(name: str, control: str = "impedance", steering: str = "lean") -> dict:
    cfg = dataclasses.replace(scenario(name), control=control, steering=steering)
    res = run_trial3d(cfg)
    res["summary"] = full_summary(name + ("_force" if control == "force" else ""), res)
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", help="straight|circles|circles_cw|figure8|speed_turn|pushes|"
                                       "limit|all")
    ap.add_argument("--sim-seconds", type=float, default=30.0)
    ap.add_argument("--control", choices=("impedance", "force"), default="impedance")
    ap.add_argument("--cmd-vel", nargs="*", default=[], metavar="T:VX[:VY[:WZ]]")
    ap.add_argument("--push", nargs="*", default=[], metavar="T:IX[:IY]",
                    help="impulse [N·s], world frame, on the torso at the first apex after T")
    ap.add_argument("--v0", type=float, default=5.46)
    ap.add_argument("--steering", choices=("lean", "azimuth"), default="lean")
    ap.add_argument("--json", metavar="OUT")
    ap.add_argument("--figure", metavar="OUT.png")
    ap.add_argument("--animation", metavar="OUT.gif")
    ap.add_argument("--summary", action="store_true",
                    help="write results/summary3d.md from the scenario JSONs in results/")
    a = ap.parse_args(argv)
    if a.summary:
        print(write_summary())
        return
    if a.scenario == "limit":
        base = TemplateParams(energy_regulation=30.0)
        tl = template_limit(base, a.steering)
        print("template:", json.dumps(tl))
        rl = robot_limit([0.6, 0.7, 0.8, 0.85, 0.9], steering=a.steering)
        out = dict(template=tl, robot=rl)
        with open(a.json or os.path.join(RESULTS, "limit3d.json"), "w") as f:
            json.dump(out, f, indent=1)
        return
    if a.scenario in SCENARIOS:
        res = run_named(a.scenario, a.control, a.steering)
        tag = a.scenario + ("_force" if a.control == "force" else "")
        with open(a.json or os.path.join(RESULTS, f"{tag}3d.json"), "w") as f:
            json.dump(res, f, indent=1)
        figure(a.figure or os.path.join(RESULTS, f"{tag}3d.png"), res, tag)
        print(json.dumps(res["summary"], indent=1))
        if a.animation:
            cfg = dataclasses.replace(scenario(a.scenario), control=a.control,
                                      steering=a.steering)
            t_from = cfg.cmd_vel[0][0] if cfg.cmd_vel else 0.0
            print("animation:", animation(a.animation, cfg, t_from, t_from + 6.0))
        return
    if a.scenario:
        cfg = scenario(a.scenario)
    else:
        cfg = Trial3DConfig(sim_seconds=a.sim_seconds, v0=a.v0, cmd_vel=parse_cmd(a.cmd_vel),
                            pushes=parse_push(a.push))
    cfg = dataclasses.replace(cfg, control=a.control, steering=a.steering)
    res = run_trial3d(cfg)
    summ = summarise(a.scenario or "custom", res)
    if cfg.pushes:
        summ["pushes"] = push_recovery(res)
    res["summary"] = summ
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    if a.figure:
        figure(a.figure, res, a.scenario or "")
    if a.animation:
        t_from = cfg.cmd_vel[0][0] if cfg.cmd_vel else 0.0
        print("animation:", animation(a.animation, cfg, t_from, t_from + 6.0))
    print(json.dumps(summ, indent=1))


if __name__ == "__main__":
    main()
