#!/usr/bin/env python3
"""Offline (no ROS) trials of the MuJoCo monopod anchored to the quartic running model.

A headless MuJoCo run of ``monopod.xml`` under ``controller.AnchorController``, with a Python
stand-in for what the node will do:

* ``--feedback speed`` (default): at each *measured* robot apex (CoM vertical velocity crossing
  zero downwards) the stride-to-stride speed regulator sets δ for the next stride from the
  robot's measured apex speed and height, ``delta_for_stride`` (deadbeat on the template's
  linearised apex map plus an integral term; the Rust node implements the same function);
* ``--feedback none``: the node regulates its own template, i.e. δ = δ_ff(v_c) (the robot's
  apex does not influence it);
* a lock-step template (``template.LockstepTemplate``) re-initialised at every measured apex
  ("resync"): the reference of force mode, and in impedance mode the shadow template the robot
  is compared with (contact time, period, peak force, CoM height per stride).

The regulated-gait constants (δ_ff, fixed point, apex-map Jacobian row, ∂v'/∂δ) come from the
project's CLI ``quartic_gait speed-regulate --json``; ∂v'/∂δ is not printed, so it is computed
from central finite differences of ``quartic_gait limit-cycle`` runs:
∂z'/∂δ = (I − J)·dz*/dδ (z* the fixed point; the CLI prints dẋ*/dδ but not dh*/dδ).

Example:
    offline_trial.py --sim-seconds 120 --cmd-vel 30:5.0 60:5.8 90:4.6 --json out.json
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import subprocess
import sys
import time

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from controller import (AnchorController, ForceReference, Gains, RobotModel,  # noqa: E402
                        RobotState, StrideParams, vbla_angle)
from template import LockstepTemplate, TemplateParams, regulated_gait  # noqa: E402

CLI = os.environ.get("QUARTIC_GAIT_CLI", "/work/bin/quartic_gait")


# ---------------------------------------------------------------------------------------------
# The node's regulated gait per commanded speed, and its stride-to-stride speed regulator
# ---------------------------------------------------------------------------------------------

class GaitTable:
    """δ_ff(v_c), fixed point z* = (v*, h*), J0 = (∂v'/∂v, ∂v'/∂h), b = ∂v'/∂δ per speed."""

    def __init__(self, base: TemplateParams, use_cli: bool = True):
        self.base = base
        self.use_cli = use_cli and os.access(CLI, os.X_OK)
        self.cache: dict[float, dict] = {}

    def _overrides(self, **extra):
        p = dataclasses.asdict(self.base)
        p.update(extra)
        args = []
        for k, v in p.items():
            args += ["-p", f"{k}:={v!r}"]
        return args

    def _cli(self, *args):
        out = subprocess.run([CLI, *args, "--json"], check=True, capture_output=True, text=True)
        return json.loads(out.stdout)

    def get(self, v_c: float) -> dict:
        key = round(v_c, 6)
        if key in self.cache:
            return self.cache[key]
        if self.use_cli:
            r = self._cli("speed-regulate", "--target-speed", repr(v_c), *self._overrides())
            d = r["amplitude"]
            J = np.array(r["return_map_jacobian"])
            h = 1e-5
            zp = self._cli("limit-cycle", *self._overrides(amplitude=d + h))
            zm = self._cli("limit-cycle", *self._overrides(amplitude=d - h))
            dz = np.array([zp["fixed_point"]["xdot"] - zm["fixed_point"]["xdot"],
                           zp["apex_height"] - zm["apex_height"]]) / (2 * h)
            bvec = (np.eye(2) - J) @ dz
            g = dict(source="cli", delta_ff=d, v_star=r["fixed_point"]["xdot"],
                     h_star=r["apex_height"], J0=J[0].tolist(), b=float(bvec[0]),
                     dspeed_ddelta=r["dspeed_damplitude"], period=r["period"],
                     contact_time=r["contact_time"], peak_force=r["peak_force"],
                     flight_time=r["flight_time"])
        else:
            r = regulated_gait(self.base, v_c)
            g = dict(source="python", delta_ff=r["delta"], v_star=r["speed"],
                     h_star=r["apex_height"], J0=r["jacobian"][0],
                     b=r["amplitude_sensitivity"][0], period=r["period"],
                     contact_time=r["contact_time"], peak_force=r["peak_force"])
        g["alpha"] = self.base.alpha
        self.cache[key] = g
        return g


def delta_for_stride(v_m: float, h_m: float, v_c: float, gait: dict, integ: float,
                     k_i: float) -> tuple[float, float]:
    """δ for the stride starting at a measured apex (speed v_m, CoM height h_m above the floor).

    Deadbeat on the template's linearised apex map about the regulated gait of v_c:
        predicted = v* + J0·(v_m − v*, h_m − h*),  Δδ_p = (v_c − predicted)/b,
    plus an integral part for the losses the template does not model (foot impact, swing):
        I ← clamp(I + k_I·(v_c − v_m)/b, ±0.6·δ_ff),
        δ = clamp(δ_ff + Δδ_p + I, δ_ff·(1 ± 0.6)),  δ ≥ 1.1·α.
    Returns (δ, I).
    """
    d_ff, b = gait["delta_ff"], gait["b"]
    predicted = (gait["v_star"] + gait["J0"][0] * (v_m - gait["v_star"])
                 + gait["J0"][1] * (h_m - gait["h_star"]))
    dp = (v_c - predicted) / b
    lim = 0.6 * d_ff
    integ = min(max(integ + k_i * (v_c - v_m) / b, -lim), lim)
    delta = min(max(d_ff + dp + integ, d_ff - lim), d_ff + lim)
    return max(delta, 1.1 * gait["alpha"]), integ


# ---------------------------------------------------------------------------------------------
# Model, floor steps, sensors
# ---------------------------------------------------------------------------------------------

def floor_profile(steps: list[tuple[float, float]]):
    """Piecewise-constant floor: [(x_start, height)], starting at 0 m height for x < first step.
    ``--step X:H`` changes the height by H at x = X (steps accumulate)."""
    segs = [(-math.inf, 0.0)]
    for x, dh in sorted(steps):
        segs.append((x, segs[-1][1] + dh))
    return segs


def floor_height(segs, x: float) -> float:
    h = segs[0][1]
    for xs, hs in segs:
        if x >= xs:
            h = hs
    return h


def build_model(steps: list[tuple[float, float]]) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(os.path.join(HERE, "monopod.xml"))
    segs = floor_profile(steps)
    base = min(h for _, h in segs)
    floor = [g for g in spec.worldbody.geoms if g.name == "floor"][0]
    floor.pos = [0, 0, base]
    far = 5000.0
    for i, (xs, hs) in enumerate(segs):
        if hs <= base:
            continue
        x0 = max(xs, -far)
        x1 = segs[i + 1][0] if i + 1 < len(segs) else far
        g = spec.worldbody.add_geom()
        g.name = f"floor_box{i}"
        g.type = mujoco.mjtGeom.mjGEOM_BOX
        g.size = [(x1 - x0) / 2, 2.0, 0.5]
        g.pos = [(x0 + x1) / 2, 0, hs - 0.5]
        g.contype = g.conaffinity = 1
        g.friction = [1.0, 0.005, 0.0001]
        g.rgba = [0.7, 0.7, 0.75, 1]
    return spec.compile()


class Sensors:
    """Reads a RobotState from the MuJoCo sensors (what a real robot measures)."""

    def __init__(self, model):
        def adr(name):
            i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
            return model.sensor_adr[i]
        self.a = {n: adr(n) for n in ("x", "z", "pitch", "hip_q", "leg_q", "pitch_rate",
                                     "hip_qd", "leg_qd", "com", "com_vel", "foot_touch",
                                     "foot_pos", "foot_vel")}

    def read(self, data) -> tuple[RobotState, np.ndarray]:
        sd, a = data.sensordata, self.a
        com = sd[a["com"]:a["com"] + 3]
        vel = sd[a["com_vel"]:a["com_vel"] + 3]
        st = RobotState(t=data.time, hip_x=sd[a["x"]], hip_z=sd[a["z"]], com_vx=vel[0],
                        com_vz=vel[2], pitch=sd[a["pitch"]], pitch_rate=sd[a["pitch_rate"]],
                        hip=sd[a["hip_q"]], hip_rate=sd[a["hip_qd"]], leg_s=sd[a["leg_q"]],
                        leg_sd=sd[a["leg_qd"]], foot_force=sd[a["foot_touch"]],
                        foot_z=sd[a["foot_pos"] + 2])
        return st, com

    def foot_velocity(self, data) -> np.ndarray:
        a = self.a["foot_vel"]
        return data.sensordata[a:a + 3].copy()


# ---------------------------------------------------------------------------------------------
# The trial
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class TrialConfig:
    sim_seconds: float = 30.0
    control: str = "impedance"
    feedback: str = "speed"
    cmd_vel: list = dataclasses.field(default_factory=list)   # [(t, v)]
    pushes: list = dataclasses.field(default_factory=list)    # [(t, impulse N·s)]
    steps: list = dataclasses.field(default_factory=list)     # [(x, dh)]
    eps: float = 30.0
    mu: float = 0.493
    k_i: float = 0.05
    v0: float = 5.46
    use_cli: bool = True
    gains: Gains = dataclasses.field(default_factory=Gains)
    trace: bool = False
    unilateral_template: bool = False  # experiment: reference force clipped at 0
    delta_delay_strides: int = 0  # δ reaches the robot this many strides late (robustness test)


def run_trial(cfg: TrialConfig) -> dict:
    base = TemplateParams(energy_regulation=cfg.eps, vbla_mu=cfg.mu)
    table = GaitTable(base, use_cli=cfg.use_cli)
    cmds = sorted(cfg.cmd_vel)
    v_c = cfg.v0
    gait = table.get(v_c)
    for _, v in cmds:  # precompute (the node does this off the real-time path)
        table.get(v)

    model = build_model(cfg.steps)
    data = mujoco.MjData(model)
    dt = model.opt.timestep
    segs = floor_profile(cfg.steps)
    sensors = Sensors(model)
    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")

    # Release at the template's apex state of the commanded gait: CoM at (0, h*), speed v*,
    # leg at rest length along the VBLA direction, torso upright.
    phi0 = vbla_angle(gait["v_star"], 0.0, cfg.mu, base.gravity)
    data.qpos[:] = [0.0, gait["h_star"], 0.0, phi0, 0.0]
    mujoco.mj_forward(model, data)
    data.qpos[1] += gait["h_star"] - data.subtree_com[torso][2]
    data.qvel[:] = [gait["v_star"], 0.0, 0.0, 0.0, 0.0]
    mujoco.mj_forward(model, data)

    delta = gait["delta_ff"]
    integ = 0.0
    delta_queue: list[float] = []

    def stride_params(d):
        q = base.with_amplitude(d)
        return StrideParams(leg_length=q.leg_length, stiffness=q.stiffness, damping=q.damping,
                            amplitude=d, vbla_mu=q.vbla_mu, gravity=q.gravity)

    params = stride_params(delta)
    ctrl = AnchorController(cfg.control, RobotModel(), cfg.gains)
    state, com = sensors.read(data)
    ctrl.reset(state, params, floor=0.0)
    tmpl = LockstepTemplate(base.with_amplitude(delta),
                            (com[0], state.com_vx, com[2], state.com_vz), floor=0.0,
                            unilateral=cfg.unilateral_template)

    strides = []
    blank = dict(peak=0.0, pitch=0.0, td=None, lo=None, dz2=0.0, n=0, e_impact=0.0, w_quartic=0.0,
                 w_leg_stance=0.0, w_hip_stance=0.0, w_hip_flight=0.0, w_leg_flight=0.0)
    cur = dict(blank, t0=0.0)
    m_unsprung = RobotModel().unsprung_mass
    foot_v_prev = sensors.foot_velocity(data)
    prev_vz = state.com_vz
    pending_pushes = sorted(cfg.pushes)
    push_until = -1.0
    push_force = 0.0
    fell, fall_time, fall_reason = False, None, None
    trace = []
    i_leg = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "leg")
    i_hip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "hip")
    n_steps = int(round(cfg.sim_seconds / dt))
    wall0 = time.perf_counter()
    wall_ctrl = wall_mj = 0.0
    cmd_i = 0
    phase_prev = ctrl.phase
    for k in range(n_steps):
        t = data.time
        state, com = sensors.read(data)
        while cmd_i < len(cmds) and t >= cmds[cmd_i][0]:
            v_c = cmds[cmd_i][1]
            gait = table.get(v_c)
            cmd_i += 1
        # ---- measured apex: the node's speed regulator (and resync of the shadow template)
        # The node sees only the odometry: an apex is the measured vertical CoM velocity
        # crossing zero downwards (whatever the robot's phase; debounced by 0.1 s).
        if prev_vz > 0.0 >= state.com_vz and t - cur["t0"] > 0.1:
            # CoM height above the floor estimate (the foot contact height at the last
            # touchdown: what the robot knows of the floor). Sampled at the tick after the zero
            # crossing: at most 0.5 ms late, i.e. ~1 µm below the apex.
            h_m = com[2] - ctrl.floor
            v_m = state.com_vx
            if cfg.feedback == "speed":
                delta, integ = delta_for_stride(v_m, h_m, v_c, gait, integ, cfg.k_i)
            else:
                delta = gait["delta_ff"]
            delta_queue.append(delta)
            delta_used = delta_queue.pop(0) if len(delta_queue) > cfg.delta_delay_strides \
                else delta_queue[0]
            params = stride_params(delta_used)
            tmpl.set_params(base.with_amplitude(delta_used))
            tmpl.resync((com[0], v_m, com[2], 0.0), floor=ctrl.floor)
            if strides or cur["td"] is not None:
                rec = dict(t_apex=t, x_apex=com[0], apex_speed=v_m, apex_height=h_m,
                           commanded_speed=v_c,
                           period=t - cur["t0"],
                           contact_time=(cur["lo"] - cur["td"]) if cur["lo"] and cur["td"]
                           else None,
                           peak_leg_force=cur["peak"], pitch_max_deg=math.degrees(cur["pitch"]),
                           delta=delta, integral=integ, touchdown=cur.get("td_state"),
                           energy=dict(impact=cur["e_impact"], quartic=cur["w_quartic"],
                                       leg_stance=cur["w_leg_stance"],
                                       hip_stance=cur["w_hip_stance"],
                                       leg_flight=cur["w_leg_flight"],
                                       hip_flight=cur["w_hip_flight"]),
                           template=dict(com_height_rms=math.sqrt(cur["dz2"] / max(cur["n"], 1))))
                strides.append(rec)
            cur = dict(blank, t0=t)
            if pending_pushes and t >= pending_pushes[0][0]:
                _, imp = pending_pushes.pop(0)
                push_until = t + 0.01
                push_force = imp / 0.01
        prev_vz = state.com_vz

        # ---- template (lock-step), force reference
        tmpl.step(dt)
        ref = ForceReference(tmpl.force, tmpl.compression, tmpl.compression_rate, tmpl.stance)

        # ---- controller
        tc0 = time.perf_counter()
        force, torque = ctrl.step(state, params, ref)
        wall_ctrl += time.perf_counter() - tc0
        data.ctrl[i_leg] = force
        data.ctrl[i_hip] = torque
        if ctrl.phase != phase_prev:
            if ctrl.phase == "stance":
                cur["td"] = t
                cur["td_state"] = dict(s=state.leg_s, sd=state.leg_sd,
                                       phi=state.pitch + state.hip,
                                       phi_vbla=vbla_angle(state.com_vx, state.com_vz, cfg.mu,
                                                           base.gravity),
                                       pitch=state.pitch)
            else:
                cur["lo"] = t
            phase_prev = ctrl.phase
        # Energy bookkeeping [J]: impact ½·m_u·|v_foot|² just before touchdown; the quartic
        # term's work on the body −∫d(s)·ṡ² dt; actuator work ∫F·(−ṡ) dt and ∫τ·q̇_hip dt.
        if ctrl.phase == "stance" and cur.get("td") == t:
            cur["e_impact"] += 0.5 * m_unsprung * float(foot_v_prev @ foot_v_prev)
        if ctrl.phase == "stance":
            lp = ctrl.latched
            x2 = state.leg_s * state.leg_s
            d_s = lp.damping * (x2 * x2 / (lp.amplitude * lp.amplitude) - x2)
            cur["w_quartic"] -= d_s * state.leg_sd * state.leg_sd * dt
            cur["w_leg_stance"] -= force * state.leg_sd * dt
            cur["w_hip_stance"] += torque * state.hip_rate * dt
        else:
            cur["w_leg_flight"] -= force * state.leg_sd * dt
            cur["w_hip_flight"] += torque * state.hip_rate * dt
        foot_v_prev = sensors.foot_velocity(data)
        if ctrl.phase == "stance":
            cur["peak"] = max(cur["peak"], force)
        cur["pitch"] = max(cur["pitch"], abs(state.pitch))
        dz = (com[2] - ctrl.floor) - (tmpl.X[2] - tmpl.floor)
        cur["dz2"] += dz * dz
        cur["n"] += 1

        data.xfrc_applied[torso, 0] = push_force if t < push_until else 0.0
        if cfg.trace and k % 2 == 0:
            trace.append((t, com[0], com[2], state.com_vx, state.com_vz, state.pitch,
                          state.pitch + state.hip, state.leg_s, force, torque,
                          state.foot_force, tmpl.X[2], tmpl.force, 1.0 if ctrl.phase == "stance"
                          else 0.0, delta, ctrl.debug[0], ctrl.debug[1]))
        tm0 = time.perf_counter()
        mujoco.mj_step(model, data)
        wall_mj += time.perf_counter() - tm0

        # ---- fall detection
        zf = floor_height(segs, com[0])
        if com[2] - zf < 0.55:
            fell, fall_reason = True, "CoM below 0.55 m"
        elif abs(state.pitch) > math.radians(60):
            fell, fall_reason = True, "pitch beyond 60 deg"
        elif ctrl.phase == "stance" and t - ctrl.t_touchdown > 1.0:
            fell, fall_reason = True, "stance longer than 1 s"
        elif not np.all(np.isfinite(data.qpos)):
            fell, fall_reason = True, "non-finite state"
        if fell:
            fall_time = t
            break
    wall = time.perf_counter() - wall0
    attach_template_metrics(strides, tmpl)
    sim = data.time
    return dict(fell=fell, fall_time=fall_time, fall_reason=fall_reason,
                force_ref_mismatch_s=ctrl.ref_mismatch_ticks * dt,
                sim_seconds=sim, wall_seconds=wall,
                ms_wall_per_sim_second=1000.0 * wall / max(sim, 1e-9),
                ms_wall_per_sim_second_mujoco=1000.0 * wall_mj / max(sim, 1e-9),
                ms_wall_per_sim_second_controller=1000.0 * wall_ctrl / max(sim, 1e-9),
                realtime_factor=sim / wall if wall > 0 else None,
                config=dict(control=cfg.control, feedback=cfg.feedback, eps=cfg.eps, mu=cfg.mu,
                            k_i=cfg.k_i, cmd_vel=cmds, pushes=cfg.pushes, steps=cfg.steps,
                            gains=dataclasses.asdict(cfg.gains)),
                gaits={str(k): v for k, v in table.cache.items()},
                strides=strides, trace=trace if cfg.trace else None)


def attach_template_metrics(strides: list[dict], tmpl: LockstepTemplate):
    """The resynced template's contact time, period and peak force for each robot stride.

    Robot stride k runs from measured apex k−1 (where the template was resynced) to apex k.
    The template's stride is its first stance after that resync and its first apex after that
    stance (recorded even if a later resync interrupted its rise)."""
    apexes = sorted(t for t, kind in tmpl.events if kind == "APEX")
    for rec in strides:
        t0 = rec["t_apex"] - rec["period"]
        st = next((x for x in tmpl.stances if x[0] >= t0 - 1e-9), None)
        tm = rec["template"]
        if st is None or st[0] > rec["t_apex"]:
            tm.update(contact_time=None, period=None, peak_leg_force=None)
            continue
        ap = next((t for t in apexes if t > st[1]), None)
        tm.update(contact_time=st[1] - st[0], peak_leg_force=st[2],
                  period=(ap - t0) if ap is not None else None)


def segment_metrics(res: dict, band: float = 0.02) -> list[dict]:
    """Per command segment: strides until the apex speed is (and stays) within `band` of the
    command, RMS relative error over the last 10 strides, mean of the last 10 strides."""
    strides = res["strides"]
    segs = []
    cmds = [(0.0, None)] + [tuple(c) for c in res["config"]["cmd_vel"]]
    bounds = [c[0] for c in cmds[1:]] + [math.inf]
    for (t0, _), t1 in zip(cmds, bounds):
        seg = [s for s in strides if t0 <= s["t_apex"] < t1]
        if not seg:
            continue
        vc = seg[-1]["commanded_speed"]
        err = [(s["apex_speed"] - vc) / vc for s in seg]
        settle = None
        for i in range(len(err)):
            if all(abs(e) <= band for e in err[i:]):
                settle = i + 1
                break
        last = err[-10:]
        segs.append(dict(t_start=t0, commanded=vc, strides=len(seg), settle_strides=settle,
                         rms_last10=math.sqrt(sum(e * e for e in last) / len(last)),
                         mean_speed_last10=sum(s["apex_speed"] for s in seg[-10:]) / len(last),
                         max_pitch_deg=max(s["pitch_max_deg"] for s in seg)))
    return segs


def template_comparison(res: dict, skip: int = 1) -> dict:
    """Robot vs resynced template per stride: relative differences of contact time, period and
    peak leg force, and the CoM height RMS difference (worst stride, and share within bounds).
    The first `skip` strides (release transient) are left out."""
    rows = res["strides"][skip:]
    out = {}
    for key in ("contact_time", "period", "peak_leg_force"):
        d = [abs(r[key] - r["template"][key]) / r["template"][key] for r in rows
             if r.get(key) and r["template"].get(key)]
        missing = sum(1 for r in rows if not (r.get(key) and r["template"].get(key)))
        out[key] = dict(max_rel=max(d) if d else None, mean_rel=sum(d) / len(d) if d else None,
                        within_10pct=sum(1 for x in d if x <= 0.10) / len(rows) if rows else None,
                        missing=missing)
    z = [r["template"]["com_height_rms"] for r in rows]
    out["com_height_rms"] = dict(max=max(z) if z else None, mean=sum(z) / len(z) if z else None,
                                 within_2cm=sum(1 for x in z if x <= 0.02) / len(z) if z else None)
    return out


def parse_pairs(items, name):
    out = []
    for it in items or []:
        a, b = it.split(":")
        out.append((float(a), float(b)))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim-seconds", type=float, default=30.0)
    ap.add_argument("--control", choices=("impedance", "force"), default="impedance")
    ap.add_argument("--feedback", choices=("none", "speed", "resync"), default="speed",
                    help="resync = speed + the reference re-initialised at each measured apex "
                         "(the shadow template is always resynced offline)")
    ap.add_argument("--cmd-vel", nargs="*", default=[], metavar="T:V")
    ap.add_argument("--push", nargs="*", default=[], metavar="T:IMPULSE",
                    help="forward impulse [N·s] on the torso at the first apex after T")
    ap.add_argument("--step", nargs="*", default=[], metavar="X:H",
                    help="floor height change H [m] at x = X [m]")
    ap.add_argument("--eps", type=float, default=30.0, help="energy regulation ε [1/m²]")
    ap.add_argument("--mu", type=float, default=0.493, help="VBLA μ")
    ap.add_argument("--k-i", type=float, default=0.05, help="integral gain of the regulator")
    ap.add_argument("--v0", type=float, default=5.46, help="initial command [m/s]")
    ap.add_argument("--no-cli", action="store_true", help="gait constants from template.py")
    ap.add_argument("--unilateral-template", action="store_true",
                    help="experiment: the stand-in template's leg force is clipped at 0")
    ap.add_argument("--delta-delay", type=int, default=0, metavar="N",
                    help="apply the regulator's δ N strides late (robustness to a late node)")
    ap.add_argument("--json", metavar="OUT")
    ap.add_argument("--trace", action="store_true", help="store a time series in the JSON")
    a = ap.parse_args(argv)
    cfg = TrialConfig(sim_seconds=a.sim_seconds, control=a.control,
                      feedback="none" if a.feedback == "none" else "speed",
                      cmd_vel=parse_pairs(a.cmd_vel, "cmd"), pushes=parse_pairs(a.push, "push"),
                      steps=parse_pairs(a.step, "step"), eps=a.eps, mu=a.mu, k_i=a.k_i,
                      v0=a.v0, use_cli=not a.no_cli, trace=a.trace,
                      delta_delay_strides=a.delta_delay,
                      unilateral_template=a.unilateral_template)
    res = run_trial(cfg)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    s = res["strides"]
    print(f"fell={res['fell']} ({res['fall_reason']} at {res['fall_time']}) strides={len(s)} "
          f"sim={res['sim_seconds']:.1f}s wall={res['wall_seconds']:.1f}s "
          f"({res['ms_wall_per_sim_second']:.0f} ms per sim s: MuJoCo "
          f"{res['ms_wall_per_sim_second_mujoco']:.0f}, controller "
          f"{res['ms_wall_per_sim_second_controller']:.0f}, the rest is the node stand-in "
          f"and logging)")
    for sg in segment_metrics(res):
        print(f"  segment t>={sg['t_start']:.0f}s v_c={sg['commanded']}: {sg['strides']} strides, "
              f"within 2 % after {sg['settle_strides']}, RMS(last 10) = "
              f"{100 * sg['rms_last10']:.2f} %, mean {sg['mean_speed_last10']:.3f} m/s, "
              f"max pitch {sg['max_pitch_deg']:.1f} deg")
    if s:
        tc = template_comparison(res)
        print("  vs template: " + ", ".join(
            f"{k} max {100 * v['max_rel']:.1f} % ({100 * v['within_10pct']:.0f} % of strides within 10 %)"
            for k, v in tc.items() if k != "com_height_rms" and v["max_rel"] is not None)
            + f", CoM height RMS max {100 * tc['com_height_rms']['max']:.2f} cm "
              f"({100 * tc['com_height_rms']['within_2cm']:.0f} % within 2 cm)")
    for r in s[:3] + s[-3:]:
        print(f"  t={r['t_apex']:7.3f} v={r['apex_speed']:.3f} h={r['apex_height']:.3f} "
              f"T={r['period']:.3f} tc={r['contact_time']} F={r['peak_leg_force']:.0f} "
              f"pitch={r['pitch_max_deg']:.1f} delta={r['delta']:.4f}")


if __name__ == "__main__":
    main()
