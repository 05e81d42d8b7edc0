"""The quartic running model (point mass on a massless leg), eqs. (13)-(15) of the quartic paper.

This is the offline stand-in for what the Rust node integrates: used by ``offline_trial.py``

* to produce the *reference* of force mode (the template's leg force, CoM state and events),
  advanced in lock-step with the MuJoCo simulation and re-initialised at every robot apex
  ("resync"), exactly as the node's ``feedback: resync`` mode will do; and
* as a fallback source of the regulated-gait constants (δ_ff, fixed point, apex-map Jacobian,
  ∂v'/∂δ) when the project's CLI ``/work/bin/quartic_gait`` is not available.

Conventions (as in the Rust crate): state X = (x, ẋ, z, ż) of the centre of mass in the world,
z up; SI units throughout.

    flight:  m·p̈ = −m·g·ẑ                                              (14)
    VBLA:    𝒪 = (1 − μ)·ṗ − μ·g·ẑ,  foot point p + ℓ0·𝒪/‖𝒪‖            (13)
    stance:  m·p̈ = F·û − m·g·ẑ,  F = k·s + c·(s⁴/δ² − s²)·ṡ            (15)
             with k = m·ω², c = m·ω·ε, s = ℓ0 − ‖p − p_χ‖, ṡ = −ûᵀṗ.
Touchdown: the VBLA foot point reaches the floor while descending. Liftoff: s = 0, ṡ < 0.
Apex: ż crosses zero downwards in flight.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class TemplateParams:
    """Parameters of the quartic running model (names as in the node's parameter file)."""

    mass: float = 55.17            # m [kg]                      (Table II)
    leg_length: float = 1.0        # ℓ0 [m]                      (Table II)
    stiffness: float = 9824.0      # k [N/m], eq. (18)           (Table II)
    energy_regulation: float = 5.0  # ε [1/m²], eq. (15)
    amplitude: float = 0.1219      # δ [m], eq. (23)             (Table II)
    vbla_mu: float = 0.493         # μ, eq. (22)                 (Table II)
    gravity: float = 9.81          # g [m/s²]

    @property
    def omega(self) -> float:
        """Stance frequency ω = √(k/m) [rad/s], eq. (11)."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def alpha(self) -> float:
        """Acceleration bias α = g/ω² [m], eq. (11)."""
        return self.gravity / self.omega ** 2

    @property
    def damping(self) -> float:
        """c = m·ω·ε [N·s/m³]: the quartic damping is d(s) = c·(s⁴/δ² − s²)."""
        return self.mass * self.omega * self.energy_regulation

    def with_amplitude(self, delta: float) -> "TemplateParams":
        return dataclasses.replace(self, amplitude=float(delta))


def leg_force(k: float, c: float, delta: float, s: float, sd: float) -> float:
    """Leg-force magnitude of eq. (15), F = k·s + c·(s⁴/δ² − s²)·ṡ [N] (along û, pushing)."""
    s2 = s * s
    return k * s + c * (s2 * s2 / (delta * delta) - s2) * sd


def vbla_direction(mu: float, g: float, vx: float, vz: float) -> tuple[float, float]:
    """Unit VBLA leg direction (from the CoM towards the foot), eq. (13)."""
    ox, oz = (1.0 - mu) * vx, (1.0 - mu) * vz - mu * g
    n = math.hypot(ox, oz)
    return ox / n, oz / n


# --------------------------------------------------------------------------------------------
# Accurate apex-to-apex map (for the fixed point and its derivatives): scipy DOP853 with events.
# --------------------------------------------------------------------------------------------

def _stance_rhs(p: TemplateParams, foot: tuple[float, float]):
    k, c, d, m, g, l0 = p.stiffness, p.damping, p.amplitude, p.mass, p.gravity, p.leg_length

    def rhs(_t, X):
        dx, dz = X[0] - foot[0], X[2] - foot[1]
        ell = math.hypot(dx, dz)
        ux, uz = dx / ell, dz / ell
        s = l0 - ell
        sd = -(ux * X[1] + uz * X[3])
        f = leg_force(k, c, d, s, sd) / m
        return [X[1], f * ux, X[3], f * uz - g]

    return rhs


@dataclasses.dataclass
class Stride:
    """One apex-to-apex stride of the template."""

    speed: float          # apex speed at the end [m/s]
    height: float         # apex height above the floor at the end [m]
    period: float         # apex to apex [s]
    contact_time: float   # touchdown to liftoff [s]
    peak_force: float     # max leg force in stance [N]
    t_touchdown: float    # from the start apex [s]
    t_liftoff: float      # from the start apex [s]


def touchdown_time(foot_z, g: float) -> float:
    """Flight time from the apex to touchdown: the root of the VBLA foot point's height above
    the floor, foot_z(t), within the free-fall bound."""
    from scipy.optimize import brentq

    if foot_z(0.0) <= 0.0:
        raise ValueError("no clearance: the VBLA foot point is below the floor at the apex")
    t_hi = math.sqrt(2.0 * foot_z(0.0) / g) * (1 + 1e-9) + 1e-12
    return brentq(foot_z, 0.0, t_hi, xtol=1e-14)


def integrate_stance(rhs, X0, rtol: float, compression, fall_margin):
    """The stance from touchdown, DOP853 with dense output, to liftoff (the compression s(X)
    crossing 0 downwards); a ValueError if the CoM drops to the fall margin (fall_margin(X) ≤ 0)
    first, or no liftoff comes within 3 s. Returns (solution, contact time, liftoff state)."""
    from scipy.integrate import solve_ivp

    def liftoff(_t, X):
        return compression(X)
    liftoff.terminal, liftoff.direction = True, -1

    def fell(_t, X):
        return fall_margin(X)
    fell.terminal, fell.direction = True, -1

    # Start a hair after touchdown (s = 0 exactly there would trigger the liftoff event).
    sol = solve_ivp(rhs, (0.0, 3.0), X0, method="DOP853", rtol=rtol, atol=1e-12,
                    events=(liftoff, fell), dense_output=True, first_step=1e-6)
    if sol.t_events[1].size or not sol.t_events[0].size:
        raise ValueError("template fell in stance")
    return sol, float(sol.t_events[0][0]), sol.y_events[0][0]


def next_apex(p: TemplateParams, speed: float, height: float, floor: float = 0.0,
              rtol: float = 1e-11) -> Stride:
    """The template's apex-to-apex map from the apex (speed, height above the floor)."""
    g, mu, l0 = p.gravity, p.vbla_mu, p.leg_length
    z0 = floor + height

    # Flight from the apex: ballistic, touchdown when the VBLA foot point reaches the floor.
    def foot_z(t):
        vz = -g * t
        ux, uz = vbla_direction(mu, g, speed, vz)
        return z0 - 0.5 * g * t * t + l0 * uz - floor

    t_td = touchdown_time(foot_z, g)
    vz_td = -g * t_td
    ux, uz = vbla_direction(mu, g, speed, vz_td)
    x_td, z_td = speed * t_td, z0 - 0.5 * g * t_td * t_td
    foot = (x_td + l0 * ux, z_td + l0 * uz)

    rhs = _stance_rhs(p, foot)

    X0 = [x_td, speed, z_td, vz_td]
    sol, t_c, Xlo = integrate_stance(
        rhs, X0, rtol, lambda X: l0 - math.hypot(X[0] - foot[0], X[2] - foot[1]),
        lambda X: X[2] - foot[1] - 0.05 * l0)
    # Peak force: sample the dense output finely, refine with a parabola.
    ts = np.linspace(0.0, t_c, 401)
    fs = []
    for t in ts:
        X = sol.sol(t)
        dx, dz = X[0] - foot[0], X[2] - foot[1]
        ell = math.hypot(dx, dz)
        s = l0 - ell
        sd = -((dx * X[1] + dz * X[3]) / ell)
        fs.append(leg_force(p.stiffness, p.damping, p.amplitude, s, sd))
    f_peak = float(max(fs))
    if Xlo[3] <= 0.0:
        raise ValueError("template lifted off while descending (no flight)")
    t_up = Xlo[3] / g
    h1 = Xlo[2] + Xlo[3] * t_up - 0.5 * g * t_up * t_up - floor
    return Stride(speed=float(Xlo[1]), height=float(h1), period=t_td + t_c + t_up,
                  contact_time=t_c, peak_force=f_peak, t_touchdown=t_td, t_liftoff=t_td + t_c)


def fixed_point(p: TemplateParams, guess: tuple[float, float] | None = None, tol: float = 1e-10):
    """Apex fixed point (v*, h*) by Newton's method with a finite-difference Jacobian."""
    z = np.array(guess if guess is not None else (5.46, 0.92), dtype=float)
    if guess is None:  # a few plain iterations pull an arbitrary start into the basin
        for _ in range(30):
            st = next_apex(p, *z)
            z = np.array((st.speed, st.height))
    for _ in range(30):
        st = next_apex(p, *z)
        r = np.array((st.speed, st.height)) - z
        if np.linalg.norm(r) < tol:
            return z, st
        J = apex_jacobian(p, z)
        z = z - np.linalg.solve(J - np.eye(2), r)
    raise RuntimeError("fixed point did not converge")


def apex_jacobian(p: TemplateParams, z, h: float = 1e-6) -> np.ndarray:
    """∂(v', h')/∂(v, h) by central differences."""
    J = np.zeros((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        a, b = next_apex(p, *(z + e)), next_apex(p, *(z - e))
        J[:, j] = (np.array((a.speed, a.height)) - np.array((b.speed, b.height))) / (2 * h)
    return J


def amplitude_sensitivity(p: TemplateParams, z, h: float = 1e-7) -> np.ndarray:
    """∂(v', h')/∂δ at the apex z (one stride, other parameters fixed), central differences."""
    a = next_apex(p.with_amplitude(p.amplitude + h), *z)
    b = next_apex(p.with_amplitude(p.amplitude - h), *z)
    return np.array(((a.speed - b.speed) / (2 * h), (a.height - b.height) / (2 * h)))


def regulated_gait(p: TemplateParams, target_speed: float) -> dict:
    """δ whose limit cycle runs at target_speed, its fixed point, Jacobian and ∂v'/∂δ.

    Same quantities as ``quartic_gait speed-regulate --json`` (used only as a fallback).
    """
    from scipy.optimize import brentq

    cache: dict[float, tuple] = {}

    def err(d):
        z, _ = fixed_point(p.with_amplitude(d), guess=cache.get("g"))
        cache["g"] = tuple(z)
        return z[0] - target_speed

    d0 = p.amplitude
    f0 = err(d0)
    step = 1.02 if f0 < 0 else 1 / 1.02
    a, fa = d0, f0
    for _ in range(60):
        b = a * step
        fb = err(b)
        if np.sign(fb) != np.sign(fa):
            break
        a, fa = b, fb
    else:
        raise RuntimeError("target speed out of reach by δ")
    d = brentq(err, min(a, b), max(a, b), xtol=1e-12)
    q = p.with_amplitude(d)
    z, st = fixed_point(q)
    J = apex_jacobian(q, z)
    bvec = amplitude_sensitivity(q, z)
    return dict(delta=d, speed=float(z[0]), apex_height=float(z[1]), jacobian=J.tolist(),
                amplitude_sensitivity=bvec.tolist(), period=st.period,
                contact_time=st.contact_time, peak_force=st.peak_force)


# --------------------------------------------------------------------------------------------
# Lock-step template (the node's real-time loop): RK4 at the control period, events on ticks.
# --------------------------------------------------------------------------------------------

class LockstepTemplate:
    """The template advanced one control period at a time, like the node's real-time loop.

    Publishes (as the node's ``gait_state`` does) the phase, the CoM state, the leg force and the
    leg compression. ``resync(...)`` re-initialises the state from a measured apex; a resync that
    would fall inside a template stance waits for the template's flight (the published force never
    jumps inside a stance), as specified in issue 13.
    """

    def __init__(self, params: TemplateParams, X0, floor: float = 0.0, unilateral: bool = False):
        self.unilateral = unilateral
        self.p = params           # parameters of the stride in progress (latched at touchdown)
        self.next_p = params      # parameters to use from the next touchdown on
        self.X = np.array(X0, dtype=float)
        self.floor = floor
        self.stance = False
        self.foot = None
        self.force = 0.0
        self.compression = 0.0
        self.compression_rate = 0.0
        self.t = 0.0
        self.pending = None       # a resync waiting for the template's flight
        self.events: list[tuple[float, str]] = []
        self.stances: list[tuple[float, float, float]] = []  # (t_touchdown, t_liftoff, peak F)
        self._peak = 0.0
        self._t_td = None

    def set_params(self, p: TemplateParams):
        """New parameters (e.g. δ from the speed regulator): take effect at the next touchdown."""
        self.next_p = p

    def resync(self, X, floor: float):
        """Re-initialise from a measured apex state (x, ẋ, z, ż=0); wait if in stance.

        A deferred resync is applied at the template's liftoff, propagated ballistically from the
        measured apex to that instant (the robot is in flight too between its apex and touchdown).
        """
        if self.stance:
            self.pending = (np.array(X, dtype=float), floor, self.t)
        else:
            if self.X[3] > 0.0:
                # Still rising: its own apex would have come later; record when.
                self.events.append((self.t + self.X[3] / self.p.gravity, "APEX"))
            self.X = np.array(X, dtype=float)
            self.floor = floor
            self.events.append((self.t, "RESYNC"))

    def _acc(self, X):
        """(Ẋ, F, s, ṡ) in stance, eqs. (14)-(15); plain floats (this runs 4× per tick)."""
        p, foot = self.p, self.foot
        dx, dz = X[0] - foot[0], X[2] - foot[1]
        ell = math.hypot(dx, dz)
        ux, uz = dx / ell, dz / ell
        s = p.leg_length - ell
        sd = -(ux * X[1] + uz * X[3])
        f = leg_force(p.stiffness, p.damping, p.amplitude, s, sd)
        if self.unilateral and f < 0.0:
            f = 0.0   # experiment: a template that cannot pull on the ground (see NOTES.md)
        fm = f / p.mass
        return (X[1], fm * ux, X[3], fm * uz - p.gravity), f, s, sd

    def step(self, dt: float):
        X, p = self.X, self.p
        if not self.stance:
            # Closed-form ballistic flight; touchdown when the VBLA foot point crosses the floor.
            t = dt
            Xn = np.array((X[0] + X[1] * t, X[1], X[2] + X[3] * t - 0.5 * p.gravity * t * t,
                           X[3] - p.gravity * t))
            q = self.next_p
            ux, uz = vbla_direction(q.vbla_mu, q.gravity, Xn[1], Xn[3])
            if Xn[3] < 0 and Xn[2] + q.leg_length * uz <= self.floor:
                # Touchdown inside this tick: bisect for the crossing, start the stance there.
                lo, hi = 0.0, dt
                for _ in range(40):
                    mid = 0.5 * (lo + hi)
                    vz = X[3] - q.gravity * mid
                    _, uzm = vbla_direction(q.vbla_mu, q.gravity, X[1], vz)
                    zm = X[2] + X[3] * mid - 0.5 * q.gravity * mid * mid
                    if zm + q.leg_length * uzm <= self.floor:
                        hi = mid
                    else:
                        lo = mid
                tau = hi
                Xt = np.array((X[0] + X[1] * tau, X[1], X[2] + X[3] * tau
                               - 0.5 * q.gravity * tau * tau, X[3] - q.gravity * tau))
                uxt, uzt = vbla_direction(q.vbla_mu, q.gravity, Xt[1], Xt[3])
                self.p = q
                self.foot = (Xt[0] + q.leg_length * uxt, Xt[2] + q.leg_length * uzt)
                self.stance = True
                self.events.append((self.t + tau, "TOUCHDOWN"))
                self._peak, self._t_td = 0.0, self.t + tau
                self.X = Xt
                self._rk4(dt - tau)
            else:
                if X[3] > 0 >= Xn[3]:
                    self.events.append((self.t + X[3] / p.gravity, "APEX"))
                self.X = Xn
                self.force = self.compression = self.compression_rate = 0.0
        else:
            self._rk4(dt)
        self.t += dt

    def _rk4(self, h: float):
        X = tuple(float(v) for v in self.X)
        k1, *_ = self._acc(X)
        k2, *_ = self._acc(tuple(x + 0.5 * h * k for x, k in zip(X, k1)))
        k3, *_ = self._acc(tuple(x + 0.5 * h * k for x, k in zip(X, k2)))
        k4, *_ = self._acc(tuple(x + h * k for x, k in zip(X, k3)))
        Xn = np.array([x + h / 6.0 * (a + 2 * b + 2 * c + d)
                       for x, a, b, c, d in zip(X, k1, k2, k3, k4)])
        _, f, s, sd = self._acc(Xn)
        if s <= 0.0 and sd < 0.0:
            # Liftoff: the force returns to zero, flight starts (event located to the tick).
            self.stance = False
            self.foot = None
            self.force = self.compression = self.compression_rate = 0.0
            self.events.append((self.t + h, "LIFTOFF"))
            self.stances.append((self._t_td, self.t + h, self._peak))
            if self.pending is not None:
                Xp, floor, t_meas = self.pending
                self.pending = None
                tau = self.t + h - t_meas
                g = self.p.gravity
                self.X = np.array((Xp[0] + Xp[1] * tau, Xp[1],
                                   Xp[2] + Xp[3] * tau - 0.5 * g * tau * tau, Xp[3] - g * tau))
                self.floor = floor
                self.events.append((self.t + h, "RESYNC"))
                return
        else:
            self.force, self.compression, self.compression_rate = f, s, sd
            self._peak = max(self._peak, f)
        self.X = Xn
