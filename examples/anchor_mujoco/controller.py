"""Anchoring controller: a rigid-body monopod runs on the quartic running model (issue 13).

Pure Python, no ROS and no MuJoCo import: ``anchor_node.py`` (later) and ``offline_trial.py``
(now) fill a :class:`RobotState` from the robot's sensors and a :class:`StrideParams` from the
node's ``gait_state`` each control tick, call :meth:`AnchorController.step`, and send the returned
leg force and hip torque to the actuators.

The three parts (Raibert's decomposition, with the template's force law and leg placement):

* **Stance, leg force.**
  ``impedance``: the template's law, eq. (15), evaluated on the robot's *own* leg,
  F = k·s + c·(s⁴/δ² − s²)·ṡ with s = ℓ0 − ℓ, k = m·ω², c = m·ω·ε. The parameters are latched
  at the robot's touchdown for the whole stance (the node may change δ at its own apex, which can
  fall inside the robot's stance; the force must not jump).
  ``force``: the leg actuator tracks the template's published force magnitude F_ref (the node
  runs with ``feedback: resync``, so its stance is phase-locked to the robot's), plus a weak
  spring on the compression error, F = F_ref + k_e·(s − s_ref). While the robot is on the
  ground and the template is not (touchdowns a few ms apart, a short flight after a
  disturbance) the leg falls back on the template's law on its own compression, so it never
  goes limp.
* **Stance, posture.** Hip torque regulates the torso pitch (PD on pitch and pitch rate; the
  torso gets the reaction −τ). In flight the torso cannot be controlled (angular momentum is
  conserved): the swing pitches it forward by about J_leg/I_torso times the swing angle, and the
  stance brings it back.
* **Flight, leg placement.** The hip places the leg along the VBLA direction of the robot's own
  CoM velocity, eq. (13), 𝒪 = (1 − μ)·v − μ·g·ẑ, in the world frame (leg world angle = torso
  pitch + hip angle), evaluated at the touchdown predicted from the measured CoM state with the
  template's own touchdown rule (§V). The swing is minimum-time under the hip torque limit, so
  the leg is on target as early as the flight allows (what the short flights of the slow gaits
  need; the net pitch disturbance of a swing does not depend on its speed). The leg is shortened
  while it swings (foot clearance, and less inertia about the hip), is back at ℓ0, still, before
  the predicted touchdown, and retracts (rotates backwards) into the touchdown so that the foot
  meets the floor moving back, which cuts the impact loss.

Angles: pitch positive nose-down (rotation about the world y axis, x towards −z); the leg's world
angle φ is positive with the foot behind the hip; foot = hip + ℓ·(−sin φ, −cos φ).
SI units throughout.
"""
from __future__ import annotations

import dataclasses
import math

FLIGHT, STANCE = "flight", "stance"


@dataclasses.dataclass
class StrideParams:
    """The template parameters the node publishes in ``gait_state`` (per stride)."""

    leg_length: float   # ℓ0 [m]
    stiffness: float    # k = m·ω² [N/m]
    damping: float      # c = m·ω·ε [N·s/m³]; quartic damping d(s) = c·(s⁴/δ² − s²)
    amplitude: float    # δ [m]
    vbla_mu: float      # μ of eq. (13)
    gravity: float      # g [m/s²]


@dataclasses.dataclass
class ForceReference:
    """The template's published stance reference (force mode; node in ``feedback: resync``)."""

    force: float             # leg-force magnitude F_ref [N] (0 in the template's flight)
    compression: float       # template leg compression s_ref [m]
    compression_rate: float  # template ṡ_ref [m/s]
    in_stance: bool          # template phase


@dataclasses.dataclass
class RobotState:
    """What the robot measures each tick (world frame, z up)."""

    t: float            # time [s]
    hip_x: float        # hip position [m] (the torso frame origin)
    hip_z: float
    com_vx: float       # CoM velocity [m/s]
    com_vz: float
    pitch: float        # torso pitch [rad], + nose-down
    pitch_rate: float   # [rad/s]
    hip: float          # hip joint angle (leg relative to torso) [rad], + foot behind
    hip_rate: float     # [rad/s]
    leg_s: float        # leg compression s = ℓ0 − ℓ (prismatic joint) [m]
    leg_sd: float       # ṡ [m/s]
    foot_force: float   # foot normal contact force [N] (contact sensor)
    foot_z: float       # foot centre height [m] (kinematics)


@dataclasses.dataclass
class RobotModel:
    """Mass properties the feed-forward terms need (values of ``monopod.xml``)."""

    leg_rest_length: float = 1.0   # mechanical rest length (the q = 0 stop) [m]
    foot_radius: float = 0.025     # [m]
    torso_inertia: float = 4.73    # torso pitch inertia about its CoM [kg·m²]
    hip_side_inertia: float = 0.047  # thigh about the hip (2·0.1² + 0.007) + hip armature 0.02
    unsprung_mass: float = 1.10    # shank + foot [kg]
    unsprung_axial_extra: float = 0.05  # leg-transmission armature (axial only) [kg]
    unsprung_com: float = 0.7023   # shank+foot CoM distance from the hip at s = 0 [m]
    unsprung_inertia: float = 0.0478  # about its own CoM [kg·m²]
    max_leg_force: float = 3000.0  # actuator limits [N], [N·m]
    max_hip_torque: float = 300.0

    def leg_inertia(self, s: float) -> float:
        """Leg (thigh + shank + foot) inertia about the hip at compression s [kg·m²]."""
        r = self.unsprung_com - s
        return self.hip_side_inertia + self.unsprung_inertia + self.unsprung_mass * r * r


@dataclasses.dataclass
class Gains:
    """Controller gains (the values used for the NOTES.md results)."""

    # Contact detection.
    touchdown_force: float = 5.0     # foot force that starts a stance [N]
    min_flight: float = 0.02         # debounce: a stance cannot start sooner after liftoff [s]
    min_stance: float = 0.03         # debounce: a liftoff cannot come sooner after touchdown [s]
    liftoff_s: float = 0.0015        # s below which a stance may end (with ṡ ≤ 0) [m]
    # Stance posture: PD on torso pitch (torque on the torso). With I_torso = 4.73 kg·m²:
    # ω_n = √(1500/4.73) ≈ 18 rad/s, ζ = 120/(2·√(1500·4.73)) ≈ 0.71, i.e. about half a period
    # within a 0.18 s stance; 10° of error asks for 260 N·m (below the 300 N·m limit).
    pitch_kp: float = 1500.0         # [N·m/rad]
    pitch_kd: float = 120.0          # [N·m·s/rad]
    # Reference −0.055 rad (−3.2°): half the torso's pitch-up over one flight measured with a
    # 0 reference (6.6° ≈ J_leg·Δφ/I_torso summed over the swing and its braking), so the torso
    # oscillates about upright instead of between 0° and +6.6°.
    pitch_ref: float = -0.055        # stance pitch reference [rad]
    # Flight: minimum-time swing servo on the leg's world angle, leg-length servo.
    control_period: float = 0.0005   # tick of the controller [s] (rate limits)
    swing_brake_share: float = 0.7   # braking acceleration / (τ_max/J) of the swing
    swing_kp: float = 40.0           # rate reference per angle error near the target [1/s]
    swing_kv: float = 120.0          # rate-error gain of the computed torque [1/s]
    retraction_rate: float = 2.0     # backward leg rotation into the touchdown [rad/s]
    retraction_time: float = 0.04    # over the last ... before the predicted touchdown [s]
    replan_period: float = 0.005     # touchdown prediction refresh in flight [s]
    leg_omega: float = 150.0         # leg-length servo bandwidth [rad/s]
    leg_zeta: float = 1.0
    clearance: float = 0.04          # foot clearance while swinging [m]
    clear_window: float = 0.25       # the clearance fades over this angle before the target
    final_window: float = 0.05       # within this angle of the target the leg goes to ℓ0 [rad]
    swing_shortening: float = 0.30   # leg shortening while swinging (cuts the inertia) [m]
    max_shortening: float = 0.35     # [m]
    extend_rate: float = 8.0         # fastest extension to ℓ0 [m/s]
    extend_decel: float = 400.0      # deceleration of the extension into ℓ0 [m/s²]
    t_still: float = 0.012           # leg at ℓ0 and still this long before touchdown [s]
    lift_rate: float = 1.0           # foot lift rate assumed by the angle safety [m/s]
    # Force mode: spring on the compression error (a quarter of k: enough to absorb a few ms
    # of touchdown phase error, weak enough that the template's force dominates).
    force_k_err: float = 2500.0      # k_e [N/m]
    force_c_err: float = 0.0         # [N·s/m]


def vbla_angle(vx: float, vz: float, mu: float, g: float) -> float:
    """World leg angle φ of the VBLA direction 𝒪 = (1 − μ)·v − μ·g·ẑ, eq. (13).

    foot direction = 𝒪/‖𝒪‖ = (−sin φ, −cos φ)  ⇒  φ = atan2(−𝒪x, −𝒪z).
    """
    ox = (1.0 - mu) * vx
    oz = (1.0 - mu) * vz - mu * g
    return math.atan2(-ox, -oz)


def predict_touchdown(hip_z: float, vx: float, vz: float, floor: float, l0: float, mu: float,
                      g: float) -> float:
    """Time from now to the template's touchdown (the VBLA foot point at ℓ0 reaching the floor
    while descending), for a ballistic hip; the template's guard of §V applied to the robot."""
    t_a = max(vz, 0.0) / g

    def f(t):
        vzt = vz - g * t
        ox, oz = (1.0 - mu) * vx, (1.0 - mu) * vzt - mu * g
        return hip_z + vz * t - 0.5 * g * t * t + l0 * oz / math.hypot(ox, oz) - floor

    return descending_root(f, t_a, g)


def descending_root(f, t_a: float, g: float) -> float:
    """The time at which the foot clearance f(t) (> 0 above the floor) reaches 0 after the apex
    t_a, by bisection (40 halvings of the free-fall bound); t_a if there is no clearance at the
    apex (touchdown is imminent)."""
    fa = f(t_a)
    if fa <= 0.0:
        return t_a
    lo, hi = t_a, t_a + math.sqrt(2.0 * fa / g) + 1e-6
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if f(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


class AnchorController:
    """The anchoring controller (see the module docstring). One instance per robot."""

    def __init__(self, mode: str = "impedance", model: RobotModel | None = None,
                 gains: Gains | None = None):
        if mode not in ("impedance", "force"):
            raise ValueError("mode must be 'impedance' or 'force'")
        self.mode = mode
        self.model = model or RobotModel()
        self.g = gains or Gains()
        self.phase = FLIGHT
        self.latched: StrideParams | None = None
        self.floor = 0.0            # floor height estimate (foot contact at the last touchdown)
        self.t_touchdown = -1.0
        self.s_touchdown = 0.0      # leg compression at touchdown (logged)
        self.ref_mismatch_ticks = 0  # force mode: stance ticks with the reference in flight
        self.t_liftoff = -1.0
        self.plan = None            # flight plan (see _plan_swing)
        self.last_force = 0.0
        self.debug = (0.0, 0.0)     # last swing targets (φ_d, s_d), for logging
        self.events: list[tuple[float, str]] = []

    # ------------------------------------------------------------------ public interface
    def reset(self, state: RobotState, params: StrideParams, floor: float = 0.0):
        """Start in flight (e.g. released at an apex) with the leg held on the VBLA target."""
        self.phase = FLIGHT
        self.floor = floor
        self.t_liftoff = state.t
        self._plan_swing(state, params)

    def step(self, s: RobotState, params: StrideParams,
             ref: ForceReference | None = None) -> tuple[float, float]:
        """One control tick: returns (leg force [N], + pushing; hip torque [N·m] on the leg)."""
        g = self.g
        if self.phase == FLIGHT:
            if s.foot_force > g.touchdown_force and s.t - self.t_liftoff > g.min_flight:
                self._touchdown(s, params)
        else:
            if s.t - self.t_touchdown > g.min_stance and s.leg_s <= g.liftoff_s and s.leg_sd <= 0.0:
                self._liftoff(s, params)
        if self.phase == STANCE:
            force = self._stance_force(s, ref)
            torque = self._posture_torque(s)
        else:
            force, torque = self._swing(s, params)
        m = self.model
        force = min(max(force, -m.max_leg_force), m.max_leg_force)
        torque = min(max(torque, -m.max_hip_torque), m.max_hip_torque)
        self.last_force = force
        return force, torque

    # ------------------------------------------------------------------ events
    def _touchdown(self, s: RobotState, params: StrideParams):
        self.phase = STANCE
        self.t_touchdown = s.t
        # Latch the template parameters for the whole stance: the node may change δ at its own
        # apex, which can fall inside the robot's stance; the robot's force must not jump.
        self.latched = dataclasses.replace(params)
        self.floor = s.foot_z - self.model.foot_radius
        # A leg that meets the floor shorter than ℓ0 (a flight too short for the swing) gets
        # the template's law on s = ℓ0 − ℓ as it is: the force starts at k·s_td. (Restarting s
        # from the touchdown length instead, no force step, was tried: each such stance lifts
        # off lower and the next flight is shorter still; see NOTES.md.)
        self.s_touchdown = max(s.leg_s, 0.0)
        self.events.append((s.t, "touchdown"))

    def _liftoff(self, s: RobotState, params: StrideParams):
        self.phase = FLIGHT
        self.t_liftoff = s.t
        self.events.append((s.t, "liftoff"))
        self._plan_swing(s, params)

    # ------------------------------------------------------------------ stance
    def _stance_force(self, s: RobotState, ref: ForceReference | None) -> float:
        p = self.latched
        if self.mode == "force" and ref is not None and ref.in_stance:
            f = (ref.force + self.g.force_k_err * (s.leg_s - ref.compression)
                 + self.g.force_c_err * (s.leg_sd - ref.compression_rate))
        else:
            # Impedance mode; and force mode while the reference is out of phase with the robot
            # (the robot is on the ground, the template is not, e.g. a touchdown a few ms apart
            # or a short flight after a disturbance): the template's own law on the robot's leg,
            # so the leg never goes limp. Counted in `ref_mismatch_ticks`.
            if self.mode == "force" and ref is not None:
                self.ref_mismatch_ticks += 1
            x, xd = s.leg_s, s.leg_sd
            x2 = x * x
            f = p.stiffness * x + p.damping * (x2 * x2 / (p.amplitude * p.amplitude) - x2) * xd
        # A foot can only push on the ground.
        return max(f, 0.0)

    def _posture_torque(self, s: RobotState) -> float:
        g = self.g
        u = g.pitch_kp * (g.pitch_ref - s.pitch) - g.pitch_kd * s.pitch_rate
        return -u  # the hip torque acts on the leg; the torso gets −τ

    # ------------------------------------------------------------------ flight
    def _time_to_touchdown(self, s: RobotState, params: StrideParams) -> float:
        """Time from now to the template's touchdown from the measured CoM state (the template's
        touchdown rule applied to the robot's own CoM state and floor estimate)."""
        return predict_touchdown(s.hip_z, s.com_vx, s.com_vz, self.floor, params.leg_length,
                                 params.vbla_mu, params.gravity)

    def _placement_angle(self, vx: float, vz: float, params: StrideParams) -> float:
        """World leg angle of the placement law for the CoM velocity (vx, vz): VBLA, eq. (13)."""
        return vbla_angle(vx, vz, params.vbla_mu, params.gravity)

    def _plan_swing(self, s: RobotState, params: StrideParams):
        """Predict the flight that is coming from the measured state."""
        t_fl = self._time_to_touchdown(s, params)
        self.plan = dict(t_td=s.t + t_fl, t_pred=s.t, q_cmd=max(s.leg_s, 0.0))

    def _swing(self, s: RobotState, params: StrideParams) -> tuple[float, float]:
        """Flight: minimum-time swing to the VBLA angle, leg shortened while swinging."""
        g, m, p = self.g, self.model, self.plan
        grav, l0 = params.gravity, params.leg_length
        t = s.t
        phi = s.pitch + s.hip
        phid = s.pitch_rate + s.hip_rate
        # Refresh the touchdown prediction now and then (a push changes the velocity).
        if t - p["t_pred"] >= g.replan_period:
            t_fl = self._time_to_touchdown(s, params)
            p["t_td"], p["t_pred"] = t + t_fl, t
        to_td = p["t_td"] - t
        # Target: the VBLA angle, eq. (13), of the velocity predicted at touchdown, and ahead of
        # it by ω_r·(time to touchdown) in the last `retraction_time`, so that the leg retracts
        # (rotates backwards) at ω_r into the touchdown: the foot meets the floor moving back,
        # which cuts the impact loss ½·m_u·v_foot².
        lead = min(max(to_td, 0.0), g.retraction_time)
        phi_T = self._placement_angle(s.com_vx, s.com_vz - grav * max(to_td, 0.0), params)
        phi_T -= g.retraction_rate * lead
        phid_T = g.retraction_rate if 0.0 < to_td < g.retraction_time else 0.0
        # Angle servo, minimum time under the torque limit: the rate reference brakes on the
        # stopping curve √(2·a_b·|e|) (a_b a share of τ_max/J) and becomes proportional near the
        # target; computed torque J·k_v·(rate error) + J̇·φ̇ (d(J·φ̇)/dt = τ in flight, the torso
        # takes the reaction −τ, so the swing speed does not change the net pitch change).
        J = m.leg_inertia(s.leg_s)
        e = phi - phi_T
        a_b = g.swing_brake_share * m.max_hip_torque / m.leg_inertia(g.swing_shortening)
        v_ref = phid_T - math.copysign(min(math.sqrt(2.0 * a_b * abs(e)), g.swing_kp * abs(e)), e)
        # Angle safety: a foot behind the hip is not rotated forward (down) into the floor while
        # the leg is still too long to pass: ℓ·cos φ ≤ z_hip − floor − h, h growing from 0 at
        # liftoff (the leg retracts first, at the length servo's speed).
        if phi > 0.0 and v_ref < 0.0:
            h = min(0.5 * g.clearance, g.lift_rate * (t - self.t_liftoff))
            ratio = (s.hip_z - self.floor - h) / (l0 - s.leg_s)
            if ratio < 1.0:
                phi_min = math.acos(max(ratio, -1.0))
                v_ref = max(v_ref, g.swing_kp * (phi_min - phi))
        r_u = m.unsprung_com - s.leg_s
        J_dot = -2.0 * m.unsprung_mass * r_u * s.leg_sd
        torque = J * g.swing_kv * (v_ref - phid) + J_dot * phid
        # Leg length = the longer of two shortenings:
        # (i) inertia: `swing_shortening` while the angle is more than `final_window` from the
        #     target (cuts the leg's inertia about the hip: a faster swing for the same torque;
        #     the extension at the end also brakes the swing through J̇·φ̇), capped by a ramp at
        #     `extend_rate` ending `t_still` before the predicted touchdown, so that the leg is
        #     at ℓ0 and still before touchdown even if the swing is late;
        # (ii) clearance: the foot stays `clearance` above the floor at the actual hip height and
        #     leg angle (tied to the actual angle, not the clock, so that length and angle cannot
        #     disagree when the swing lags), looking ahead to the vertical while the foot is
        #     still behind the hip (it has to pass under it); the clearance fades to 0 over the
        #     last `clear_window` of angle. Not overridden by the deadline: if the flight is too
        #     short for the swing, the foot comes down where the angle is instead of being thrown
        #     at the floor.
        # Extension is rate-limited to `extend_rate`; retraction is immediate.
        lag = e
        hc = g.clearance * min(max(lag / g.clear_window, 0.0), 1.0)
        phi_eff = 0.0 if phi > 0.0 else phi
        room = s.hip_z - self.floor - hc               # height available for the leg [m]
        q_cl = q_sw = 0.0
        if lag > g.final_window:
            # Only while swinging: on target the leg is at ℓ0 even if the hip is already lower
            # than the estimated floor allows (the floor is lower: a step down; reach for it).
            q_cl = max(l0 - room / math.cos(phi_eff), 0.0)
            q_sw = min(g.swing_shortening, g.extend_rate * max(to_td - g.t_still, 0.0))
        q_target = min(max(q_sw, q_cl), g.max_shortening)
        # Extension at most `extend_rate`, slowing on the stopping curve √(2·a·Δq) so that the
        # leg arrives at the ℓ0 stop at rest instead of hitting it (a leg still bouncing on its
        # stop at touchdown is not "still").
        v_ext = min(g.extend_rate, math.sqrt(2.0 * g.extend_decel * max(p["q_cmd"] - q_target, 0.0)))
        q_cmd = max(q_target, p["q_cmd"] - v_ext * g.control_period)
        qd_cmd = (q_cmd - p["q_cmd"]) / g.control_period if q_cmd < p["q_cmd"] else 0.0
        p["q_cmd"] = q_cmd
        # Leg-length servo on the unsprung mass, with the centrifugal load of the swing.
        mu_ax = m.unsprung_mass + m.unsprung_axial_extra
        wl, zl = g.leg_omega, g.leg_zeta
        qdd_cmd = wl * wl * (q_cmd - s.leg_s) + 2 * zl * wl * (qd_cmd - s.leg_sd)
        force = -mu_ax * qdd_cmd - m.unsprung_mass * r_u * phid * phid
        self.debug = (phi_T, q_cmd)
        return force, torque
