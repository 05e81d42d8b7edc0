"""Anchoring controller in 3-D: the monopod of ``monopod3d.xml`` runs and turns on the 3-D
quartic template (issue 17 §3). Pure Python, no ROS and no MuJoCo import.

The planar controller (``controller.AnchorController``) does the leg's work in the **placement
plane**, the vertical plane through the robot's horizontal CoM velocity: stance force (impedance
or force mode, latched at touchdown), contact detection, the minimum-time swing of the leg's
sagittal angle with its shortening, extension and retraction, the touchdown prediction. It is
imported, not copied; only the two placement methods are overridden (``SagittalController``).
What the third dimension adds:

* **Leg angles.** The leg direction u (hip → foot, world) in the velocity frame (ê_v forward,
  ê_l left, ẑ) is written u = R_v(β)·(−sin α, 0, −cos α): α is the sagittal angle (the planar
  controller's φ, + foot behind), β the lateral lean (+ foot to the left).
* **Flight.** The template's 3-D placement direction of the robot's own velocity, with the
  template's steering offset φ (``template3d.vbla_direction3d``), gives the targets (α_T, β_T):
  with the ``lean`` law α_T is the VBLA angle and β_T = φ; with ``azimuth`` both follow from the
  rotated direction. α is swung by the planar controller (its torque acts about R_v(β)·ê_l);
  β by a critically damped computed-torque servo about ê_v. The touchdown prediction uses the
  steered direction's vertical component (the template's guard).
* **Stance posture.** Torso roll and pitch (the tilt of its z axis) are held by the hip torques:
  a PD on the rotation from the torso's z axis to the reference (upright, pitched by the planar
  ``pitch_ref`` about the lateral axis of travel), on the two horizontal components; the
  torso's yaw is free (no yaw joint; a point foot transmits no yaw moment).
* **Joint torques.** A desired torque on the leg T (flight) or on the torso (stance) is mapped
  to the gimbal's roll and pitch torques: the leg receives τ_r·ê_r + τ_p·ê_p (ê_r the torso's
  x axis, ê_p the rolled pitch axis), so τ_p = T·ê_p and τ_r = T·w/(ê_r·w), w = u × ê_p,
  reproduce T's two components perpendicular to the leg; in stance the torso receives the
  reaction, and the two horizontal components of the wanted torso torque are matched.

Vectors are 3-tuples in world axes; SI units.
"""
from __future__ import annotations

import dataclasses
import math

from controller import (STANCE, AnchorController, ForceReference, Gains,
                        RobotModel, RobotState, StrideParams, descending_root, vbla_angle)
from template3d import vbla_direction3d


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _add(*terms):
    """Σ cᵢ·vᵢ for terms (c, v)."""
    return tuple(sum(c * v[i] for c, v in terms) for i in range(3))


@dataclasses.dataclass
class RobotState3D:
    """What the robot measures each tick (world frame, z up)."""

    t: float
    hip_pos: tuple        # hip position (the torso frame origin) [m]
    com_vel: tuple        # CoM velocity [m/s]
    torso_axes: tuple     # the torso's x, y, z axes in world (columns of its rotation matrix)
    torso_angvel: tuple   # torso angular velocity [rad/s], world
    leg_dir: tuple        # unit leg direction hip → foot, world
    leg_angvel: tuple     # angular velocity of the leg (thigh), world [rad/s]
    hip_roll: float       # gimbal angles [rad]
    hip_pitch: float
    leg_s: float          # compression s = ℓ0 − ℓ [m]
    leg_sd: float
    foot_force: float     # foot normal contact force [N]
    foot_z: float         # foot centre height [m]


@dataclasses.dataclass
class Gains3D:
    """What the third dimension adds to ``controller.Gains`` (which keeps its meaning)."""

    # Lateral lean servo in flight: ω_n 80 rad/s, critically damped (settles in ~50 ms). The
    # lean target comes with φ at the apex, so the servo has only apex → touchdown (45-60 ms)
    # to move it; at the figure-8's reversal (Δφ ≈ 0.45 rad) a 40 rad/s servo touched down
    # 0.06-0.12 rad short of the target (NOTES.md). The torque limit makes it bang-bang for
    # large moves.
    lean_omega: float = 80.0
    lean_zeta: float = 1.0
    # Stance posture on both tilt axes: the planar pitch PD (1500 N·m/rad, 120 N·m·s/rad:
    # ω_n 18 rad/s, ζ 0.71 on 4.71 kg·m²; roll and pitch inertia are equal).


class SagittalController(AnchorController):
    """The planar controller in the placement plane, with the template's steered placement."""

    def __init__(self, *args, steering: str = "lean", **kw):
        super().__init__(*args, **kw)
        self.steering = steering
        self.offset = 0.0      # steering offset φ of the stride in progress [rad]
        self.lean_target = 0.0

    def placement(self, vx: float, vz: float, params: StrideParams) -> tuple[float, float]:
        """(α_T, β_T) of the steered placement direction for the planar velocity (vx, vz)."""
        if self.steering == "lean":
            return vbla_angle(vx, vz, params.vbla_mu, params.gravity), self.offset
        u = vbla_direction3d(params.vbla_mu, params.gravity, vx, 0.0, vz, self.offset,
                             self.steering)
        return math.asin(max(-1.0, min(1.0, -u[0]))), math.atan2(u[1], -u[2])

    def _placement_angle(self, vx: float, vz: float, params: StrideParams) -> float:
        alpha, self.lean_target = self.placement(vx, vz, params)
        return alpha

    def _time_to_touchdown(self, s: RobotState, params: StrideParams) -> float:
        """The template's guard with the steered direction's vertical component."""
        mu, g, l0, phi = params.vbla_mu, params.gravity, params.leg_length, self.offset
        vx, vz = s.com_vx, s.com_vz

        def f(t):
            uz = vbla_direction3d(mu, g, vx, 0.0, vz - g * t, phi, self.steering)[2]
            return s.hip_z + vz * t - 0.5 * g * t * t + l0 * uz - self.floor

        return descending_root(f, max(vz, 0.0) / g, g)


class AnchorController3D:
    """The 3-D anchoring controller (module docstring). One instance per robot."""

    def __init__(self, mode: str = "impedance", model: RobotModel | None = None,
                 gains: Gains | None = None, gains3d: Gains3D | None = None,
                 steering: str = "lean"):
        self.sag = SagittalController(mode, model, gains, steering=steering)
        self.g3 = gains3d or Gains3D()
        self.model = self.sag.model
        self.heading = 0.0   # direction of the horizontal CoM velocity [rad]
        self.angles = (0.0, 0.0)  # (α, β) of the leg, for logging

    @property
    def phase(self) -> str:
        return self.sag.phase

    @property
    def floor(self) -> float:
        return self.sag.floor

    def set_offset(self, phi: float):
        """Steering offset φ for the coming flight (set at the apex, by the heading controller)."""
        self.sag.offset = float(phi)

    def reset(self, s: RobotState3D, params: StrideParams, floor: float = 0.0):
        self.sag.reset(self._planar(s)[0], params, floor)

    def _planar(self, s: RobotState3D):
        """The robot seen in its placement plane: a planar RobotState, the frame and β, β̇."""
        vx, vy, vz = s.com_vel
        vh = math.hypot(vx, vy)
        if vh > 0.05:
            self.heading = math.atan2(vy, vx)
        c, sn = math.cos(self.heading), math.sin(self.heading)
        ef, el = (c, sn, 0.0), (-sn, c, 0.0)
        u = s.leg_dir
        uf, ul, uz = _dot(u, ef), _dot(u, el), u[2]
        ud = _cross(s.leg_angvel, u)
        udf, udl, udz = _dot(ud, ef), _dot(ud, el), ud[2]
        alpha = math.asin(max(-1.0, min(1.0, -uf)))
        alpha_d = -udf / max(math.sqrt(max(1.0 - uf * uf, 0.0)), 1e-6)
        beta = math.atan2(ul, -uz)
        beta_d = (udl * (-uz) + ul * udz) / max(ul * ul + uz * uz, 1e-9)
        self.angles = (alpha, beta)
        ps = RobotState(t=s.t, hip_x=_dot(s.hip_pos, ef), hip_z=s.hip_pos[2], com_vx=vh,
                        com_vz=vz, pitch=alpha, pitch_rate=alpha_d, hip=0.0, hip_rate=0.0,
                        leg_s=s.leg_s, leg_sd=s.leg_sd, foot_force=s.foot_force,
                        foot_z=s.foot_z)
        return ps, ef, el, beta, beta_d

    def step(self, s: RobotState3D, params: StrideParams,
             ref: ForceReference | None = None) -> tuple[float, float, float]:
        """One control tick: (leg force [N], + pushing; hip roll torque, hip pitch torque [N·m])."""
        ps, ef, el, beta, beta_d = self._planar(s)
        force, tau_alpha = self.sag.step(ps, params, ref)
        m, g = self.model, self.sag.g
        ex, ey, ez = s.torso_axes
        cr, sr = math.cos(s.hip_roll), math.sin(s.hip_roll)
        e_r = ex
        e_p = _add((cr, ey), (sr, ez))
        if self.sag.phase == STANCE:
            # Torso tilt: rotation from its z axis to the reference, PD on the horizontal part.
            th = g.pitch_ref
            z_ref = _add((math.sin(th), ef), (math.cos(th), (0.0, 0.0, 1.0)))
            err = _cross(ez, z_ref)
            w = s.torso_angvel
            want = (g.pitch_kp * err[0] - g.pitch_kd * w[0],
                    g.pitch_kp * err[1] - g.pitch_kd * w[1])
            # The torso receives −(τ_r·ê_r + τ_p·ê_p): match its x and y components.
            a11, a12, a21, a22 = e_r[0], e_p[0], e_r[1], e_p[1]
            det = a11 * a22 - a12 * a21
            if abs(det) < 1e-6:
                tr = tp = 0.0
            else:
                tr = (-want[0] * a22 + want[1] * a12) / det
                tp = (-want[1] * a11 + want[0] * a21) / det
        else:
            # Flight: the planar swing's torque about the sagittal axis R_v(β)·ê_l, and the lean
            # servo about ê_v, as a torque on the leg.
            beta_t = self.sag.lean_target
            J = m.leg_inertia(s.leg_s)
            w3, z3 = self.g3.lean_omega, self.g3.lean_zeta
            tau_beta = J * (w3 * w3 * (beta_t - beta) - 2.0 * z3 * w3 * beta_d)
            a_alpha = _add((math.cos(beta), el), (math.sin(beta), (0.0, 0.0, 1.0)))
            T = _add((tau_alpha, a_alpha), (tau_beta, ef))
            u = s.leg_dir
            wv = _cross(u, e_p)
            den = _dot(e_r, wv)
            tp = _dot(T, e_p)
            tr = _dot(T, wv) / den if abs(den) > 1e-3 else 0.0
        lim = m.max_hip_torque
        return (force, min(max(tr, -lim), lim), min(max(tp, -lim), lim))
