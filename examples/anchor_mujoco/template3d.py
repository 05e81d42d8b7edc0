"""The quartic running model in three dimensions, steered: the offline stand-in for the node's
3-D template (issue 17 §1), used by ``offline_trial3d.py`` and ``controller3d.py``.

A point mass on a massless leg, as ``template.py``, with the centre of mass free in 3-D:

    flight:  m·p̈ = −m·g·ẑ                                                     (14)
    VBLA:    𝒪 = (1 − μ)·ṗ − μ·g·ẑ,  leg along R(φ)·𝒪/‖𝒪‖ from p              (13)
    stance:  m·p̈ = F·û − m·g·ẑ,  F = k·s + c·(s⁴/δ² − s²)·ṡ                   (15)
             û = (p − p_χ)/‖p − p_χ‖,  s = ℓ0 − ‖p − p_χ‖,  ṡ = −ûᵀṗ,

where R(φ) turns the leg off the vertical plane through the velocity by the **steering offset** φ,
in one of two ways (``steering``):

* ``"azimuth"`` (issue 17's law): R = R_z(φ), a rotation about the vertical (positive
  anticlockwise seen from above); the foot lands at the same distance, off to the side;
* ``"lean"``: R = R_v(φ), a rotation about the horizontal velocity direction ê_v (positive
  turns the foot to the left of the velocity); the leg keeps its sagittal VBLA angle and leans
  sideways, as a runner leans into a turn.

Their difference matters for turning (NOTES.md, "The 3-D monopod"): rotating about ẑ also
shortens the foot's reach along the velocity, i.e. steepens the sagittal angle of attack, so a
turning stride gains speed and loses height; held at constant speed, the template's steady
0.5 rad/s turn at 5 m/s runs with a 16 ms flight (δ 0.069) with ``azimuth`` against 97 ms
(δ 0.098) with ``lean``.

With φ = 0 the leg lies in the vertical plane through the velocity and every stride stays in that
plane: the planar template along the current heading (pinned against ``template.next_apex`` to
1e-9 in ``test_anchor3d.py``). With φ ≠ 0 the foot lands off that plane and the stance force
turns the velocity: the heading change per stride Δψ(φ, v) is the **steering map**
(``steering_gain``; ``TurnGait`` solves the steady turn). A foot placed to the left of the
velocity pushes the body to the right, so Δψ/φ < 0.

The force law, the parameters and the 2-D VBLA come from ``template.py`` (imported, one model);
events are exact as there: touchdown when the VBLA foot point reaches the floor while
descending (root-found), liftoff s = 0 with ṡ < 0 and the fall guard (DOP853 events), apex ż = 0
(closed form).
State: position (x, y, z) and velocity (ẋ, ẏ, ż), world frame, z up, SI units; the heading ψ is
the direction of the horizontal velocity, atan2(ẏ, ẋ).

``HeadingController`` is the stride-to-stride heading controller this phase uses in place of the
node's (the Rust one is written on another branch): at each apex it sets φ for the next stride
from the heading error to a reference that advances at the commanded yaw rate, with the turn's
feed-forward from the steering map.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from template import (TemplateParams, integrate_stance, leg_force, regulated_gait,
                      touchdown_time)

__all__ = ["TemplateParams", "Stride3D", "vbla_direction3d", "next_apex3d", "steering_gain",
           "HeadingController", "TurnGait", "StrideReference", "STEERING_LAWS"]


STEERING_LAWS = ("azimuth", "lean")


def vbla_direction3d(mu: float, g: float, vx: float, vy: float, vz: float, phi: float,
                     steering: str = "azimuth") -> tuple[float, float, float]:
    """Unit leg direction (CoM → foot) of eq. (13), turned by the steering offset φ."""
    ox, oy, oz = (1.0 - mu) * vx, (1.0 - mu) * vy, (1.0 - mu) * vz - mu * g
    c, s = math.cos(phi), math.sin(phi)
    if steering == "azimuth":
        ox, oy = c * ox - s * oy, s * ox + c * oy
    elif steering == "lean":
        vh = math.hypot(vx, vy)
        if vh > 1e-12 and phi != 0.0:
            ex, ey = vx / vh, vy / vh          # forward; lateral (left) = (−ey, ex)
            f = ox * ex + oy * ey
            lat = -ox * ey + oy * ex           # 0 for 𝒪 of the velocity itself
            lat, oz = c * lat - s * oz, s * lat + c * oz
            ox, oy = f * ex - lat * ey, f * ey + lat * ex
    else:
        raise ValueError(f"steering must be one of {STEERING_LAWS}, not {steering!r}")
    n = math.sqrt(ox * ox + oy * oy + oz * oz)
    return ox / n, oy / n, oz / n


@dataclasses.dataclass
class Stride3D:
    """One apex-to-apex stride of the 3-D template (times from the start apex)."""

    state: tuple          # apex state at the end (x, y, z, ẋ, ẏ, 0), world
    speed: float          # horizontal apex speed at the end [m/s]
    height: float         # apex height above the floor at the end [m]
    heading_change: float  # Δψ over the stride [rad]
    period: float         # [s]
    contact_time: float   # [s]
    peak_force: float     # [N]
    t_touchdown: float
    t_liftoff: float
    foot: tuple           # foot point (x, y, z)
    friction_ratio: float  # largest |F_horizontal|/F_vertical in stance where F ≥ 10 % of peak


def _stance_rhs(p: TemplateParams, foot):
    k, c, d, m, g, l0 = p.stiffness, p.damping, p.amplitude, p.mass, p.gravity, p.leg_length

    def rhs(_t, X):
        dx, dy, dz = X[0] - foot[0], X[1] - foot[1], X[2] - foot[2]
        ell = math.sqrt(dx * dx + dy * dy + dz * dz)
        ux, uy, uz = dx / ell, dy / ell, dz / ell
        s = l0 - ell
        sd = -(ux * X[3] + uy * X[4] + uz * X[5])
        f = leg_force(k, c, d, s, sd) / m
        return [X[3], X[4], X[5], f * ux, f * uy, f * uz - g]

    return rhs


def next_apex3d(p: TemplateParams, apex, phi: float = 0.0, floor: float = 0.0,
                rtol: float = 1e-11, steering: str = "azimuth") -> Stride3D:
    """The 3-D apex-to-apex map from the apex state (x, y, z, ẋ, ẏ) with steering offset φ.

    The same construction as ``template.next_apex`` (touchdown by a root of the foot height,
    DOP853 stance with liftoff and fall events, ballistic rise to the apex), in 3-D.
    """
    return _stride3d(p, apex, phi, floor, rtol, steering)[0]


class StrideReference:
    """The template's stride from an apex, as a time function: the force-mode reference of a
    robot resynced at its own measured apex (what the node's ``feedback: resync`` publishes).
    ``at(τ)`` (τ = time since the apex) gives (in_stance, F, s, ṡ)."""

    def __init__(self, p: TemplateParams, apex, phi: float = 0.0, floor: float = 0.0,
                 steering: str = "azimuth"):
        self.p = p
        self.stride, self._sol, self._foot = _stride3d(p, apex, phi, floor, 1e-8, steering)

    def at(self, tau: float) -> tuple[bool, float, float, float]:
        st = self.stride
        if not st.t_touchdown <= tau < st.t_liftoff:
            return False, 0.0, 0.0, 0.0
        X = self._sol.sol(tau - st.t_touchdown)
        f = self._foot
        d = (X[0] - f[0], X[1] - f[1], X[2] - f[2])
        ell = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        s = self.p.leg_length - ell
        sd = -((d[0] * X[3] + d[1] * X[4] + d[2] * X[5]) / ell)
        return True, leg_force(self.p.stiffness, self.p.damping, self.p.amplitude, s, sd), s, sd


def _stride3d(p: TemplateParams, apex, phi: float, floor: float, rtol: float, steering: str):
    """next_apex3d's work; also returns the stance solution (dense, time from touchdown) and
    the foot point."""
    g, mu, l0 = p.gravity, p.vbla_mu, p.leg_length
    x0, y0, z0, vx, vy = (float(v) for v in apex[:5])
    speed = math.hypot(vx, vy)

    def foot_z(t):
        # The guard depends on the horizontal speed, not on the heading (a rotation about ẑ
        # leaves the vertical component alone; a lean shortens it).
        _, _, uz = vbla_direction3d(mu, g, speed, 0.0, -g * t, phi, steering)
        return z0 - 0.5 * g * t * t + l0 * uz - floor

    t_td = touchdown_time(foot_z, g)
    vz_td = -g * t_td
    ux, uy, uz = vbla_direction3d(mu, g, vx, vy, vz_td, phi, steering)
    X0 = [x0 + vx * t_td, y0 + vy * t_td, z0 - 0.5 * g * t_td * t_td, vx, vy, vz_td]
    foot = (X0[0] + l0 * ux, X0[1] + l0 * uy, X0[2] + l0 * uz)
    rhs = _stance_rhs(p, foot)

    sol, t_c, Xlo = integrate_stance(
        rhs, X0, rtol, lambda X: l0 - math.sqrt((X[0] - foot[0]) ** 2 + (X[1] - foot[1]) ** 2
                                                + (X[2] - foot[2]) ** 2),
        lambda X: X[2] - foot[2] - 0.05 * l0)
    fs, ratios = [], []
    for t in np.linspace(0.0, t_c, 401):
        X = sol.sol(t)
        d = (X[0] - foot[0], X[1] - foot[1], X[2] - foot[2])
        ell = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        sd = -((d[0] * X[3] + d[1] * X[4] + d[2] * X[5]) / ell)
        fs.append(leg_force(p.stiffness, p.damping, p.amplitude, l0 - ell, sd))
        ratios.append(math.hypot(d[0], d[1]) / max(d[2], 1e-9))
    f_peak = float(max(fs))
    fr = max((r for f, r in zip(fs, ratios) if f >= 0.1 * f_peak), default=0.0)
    if Xlo[5] <= 0.0:
        raise ValueError("template lifted off while descending (no flight)")
    t_up = Xlo[5] / g
    end = (Xlo[0] + Xlo[3] * t_up, Xlo[1] + Xlo[4] * t_up,
           Xlo[2] + Xlo[5] * t_up - 0.5 * g * t_up * t_up, Xlo[3], Xlo[4], 0.0)
    dpsi = math.atan2(Xlo[4], Xlo[3]) - math.atan2(vy, vx)
    dpsi = (dpsi + math.pi) % (2 * math.pi) - math.pi
    return Stride3D(state=tuple(float(v) for v in end), speed=float(math.hypot(Xlo[3], Xlo[4])),
                    height=float(end[2] - floor), heading_change=float(dpsi),
                    period=t_td + t_c + t_up, contact_time=t_c, peak_force=f_peak,
                    t_touchdown=t_td, t_liftoff=t_td + t_c, foot=foot,
                    friction_ratio=float(fr)), sol, foot


def steering_gain(p: TemplateParams, speed: float, height: float, phi: float = 0.0,
                  steering: str = "azimuth", h: float = 1e-4) -> float:
    """∂Δψ/∂φ at φ from the apex (speed, height): heading change per stride per radian of
    steering offset (central differences)."""
    a = next_apex3d(p, (0.0, 0.0, height, speed, 0.0), phi + h, steering=steering)
    b = next_apex3d(p, (0.0, 0.0, height, speed, 0.0), phi - h, steering=steering)
    return (a.heading_change - b.heading_change) / (2 * h)


@dataclasses.dataclass
class TurnGait:
    """The template's steady turn at speed v and yaw rate ψ̇ (the straight gait at ψ̇ = 0): the
    (δ, h, φ) whose stride returns to the same apex speed and height and turns by ψ̇·T, and the
    derivatives the stride-to-stride regulators need (as ``offline_trial.GaitTable`` for speed).
    """

    speed: float
    yaw_rate: float
    steering: str
    delta: float          # δ of the steady turn [m]
    apex_height: float    # h* [m]
    phi: float            # φ* [rad] (the turn's feed-forward)
    period: float         # T* [s]
    contact_time: float
    peak_force: float
    friction_ratio: float
    J0: tuple             # (∂v'/∂v, ∂v'/∂h) at (δ, φ) fixed
    b: float              # ∂v'/∂δ
    steering_gain: float  # ∂Δψ/∂φ at φ*

    def as_speed_gait(self, alpha: float) -> dict:
        """The dict ``offline_trial.delta_for_stride`` takes."""
        return dict(delta_ff=self.delta, v_star=self.speed, h_star=self.apex_height,
                    J0=list(self.J0), b=self.b, alpha=alpha)

    @classmethod
    def solve(cls, p: TemplateParams, speed: float, yaw_rate: float = 0.0,
              steering: str = "azimuth", guess=None) -> "TurnGait":
        from scipy.optimize import fsolve

        if guess is None:
            r = regulated_gait(p, speed)
            guess = (r["delta"], r["apex_height"], 0.0)

        def stride(d, h, phi):
            return next_apex3d(p.with_amplitude(d), (0.0, 0.0, h, speed, 0.0), phi,
                               steering=steering)

        def res(z):
            st = stride(*z)
            return [st.speed - speed, st.height - z[1], st.heading_change - yaw_rate * st.period]

        z, _, ier, msg = fsolve(res, np.array(guess, dtype=float), full_output=True, xtol=1e-12)
        if ier != 1 or max(abs(x) for x in res(z)) > 1e-8:
            raise ValueError(f"no steady turn at {speed} m/s, {yaw_rate} rad/s: {msg}")
        d, h, phi = (float(x) for x in z)
        st = stride(d, h, phi)
        e = 1e-6
        q = p.with_amplitude(d)
        dv = [(next_apex3d(q, (0, 0, h + dh, speed + dv_, 0), phi, steering=steering).speed
               - next_apex3d(q, (0, 0, h - dh, speed - dv_, 0), phi, steering=steering).speed)
              / (2 * e) for dv_, dh in ((e, 0.0), (0.0, e))]
        b = (stride(d + e, h, phi).speed - stride(d - e, h, phi).speed) / (2 * e)
        return cls(speed=speed, yaw_rate=yaw_rate, steering=steering, delta=d, apex_height=h,
                   phi=phi, period=st.period, contact_time=st.contact_time,
                   peak_force=st.peak_force, friction_ratio=st.friction_ratio, J0=tuple(dv), b=b,
                   steering_gain=steering_gain(q, speed, h, phi, steering))


class HeadingController:
    """Stride-to-stride heading controller (the stand-in for the node's, off the loop).

    A reference heading ψ_ref advances at the commanded yaw rate ψ̇_c (integrated over time, so
    a straight line is held when ψ̇_c = 0: the template's heading is neutral, nothing else holds
    it). At each apex k, with measured heading ψ_k:

        e = wrap(ψ_ref − ψ_k),   I ← clamp(I + k_i·e, ±I_max)
        φ = clamp(φ_ff + (k_p·e + I)/G, ±φ_max)

    φ_ff is the turn's feed-forward: the steady turn's φ* at the commanded speed and yaw rate
    (``TurnGait.phi``; without it ψ̇_c·T/G, the linear steering map), G = ∂Δψ/∂φ there. The
    proportional part removes a heading error by the fraction k_p per stride, the integral the
    robot's bias against the template's map.
    """

    def __init__(self, k_p: float = 0.5, k_i: float = 0.05, i_max: float = 0.1,
                 phi_max: float = 0.5, psi0: float = 0.0):
        self.k_p, self.k_i, self.i_max, self.phi_max = k_p, k_i, i_max, phi_max
        self.psi_ref = psi0
        self.t_ref = None
        self.integral = 0.0

    def advance(self, t: float, yaw_rate: float):
        """Moves the reference to time t at the commanded yaw rate (call every tick or apex)."""
        if self.t_ref is not None:
            self.psi_ref += yaw_rate * (t - self.t_ref)
        self.t_ref = t

    def error(self, psi: float, offset: float = 0.0) -> float:
        """wrap(ψ_ref + offset − ψ) [rad] (offset: a commanded direction of travel)."""
        return (self.psi_ref + offset - psi + math.pi) % (2 * math.pi) - math.pi

    def offset(self, t: float, psi: float, yaw_rate: float, gain: float,
               phi_ff: float | None = None, period: float | None = None,
               direction: float = 0.0) -> float:
        """φ for the stride that starts at the apex (t, heading ψ)."""
        self.advance(t, yaw_rate)
        e = self.error(psi, direction)
        self.integral = min(max(self.integral + self.k_i * e, -self.i_max), self.i_max)
        if phi_ff is None:
            phi_ff = yaw_rate * period / gain
        return min(max(phi_ff + (self.k_p * e + self.integral) / gain, -self.phi_max),
                   self.phi_max)
