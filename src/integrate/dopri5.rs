//! The Dormand–Prince 5(4) embedded Runge–Kutta method with its 4th-order dense output.
//!
//! Seven stages, first-same-as-last (six evaluations per accepted step), the local error estimated
//! by the embedded 4th-order solution, and a continuous extension on each accepted step.
//! No allocation: all stages are fixed-size vectors held in the integrator.
//!
//! # References
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!   J. Comp. Appl. Math. 6 (1980) 19–26.
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//!   §II.4 (step-size control, starting step) and §II.6 (dense output of DOPRI5).

use super::step_control::{MAX_REJECTIONS, MIN_STEP_FACTOR, rms};
use super::{DenseIntegrator, IntegrateError, Stats, Tolerance};
use crate::math::Vector;
use crate::model::VectorField;

// Butcher tableau (Hairer–Nørsett–Wanner, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's `contd5`).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Dormand–Prince 5(4) integrator state for a system of dimension `N`: DOPRI5 with its
/// 4th-order dense output (Dormand & Prince 1980; Hairer–Nørsett–Wanner I, §II.4–II.6),
/// stepped through [`DenseIntegrator`].
///
/// After a successful [`step`](Self::step) the solution is at [`t`](Self::t) and the dense
/// output covers `[t_prev, t]`; after an error the state is unchanged.
///
/// # Example
///
/// One step of ẋ = −x from x(0) = 1, at a loose tolerance:
///
/// ```
/// use quartic_gait::integrate::{DenseIntegrator, DormandPrince54, Tolerance};
/// use quartic_gait::math::Vector;
/// use quartic_gait::model::VectorField;
///
/// struct Decay;
/// impl VectorField<1> for Decay {
///     fn rhs(&self, _t: f64, x: &Vector<1>) -> Vector<1> {
///         -x
///     }
/// }
///
/// let mut ig = DormandPrince54::<1>::new(Tolerance { rtol: 1e-6, atol: 1e-9 });
/// ig.set_initial_step(0.1);
/// ig.init(&Decay, 0.0, Vector::<1>::new(1.0));
/// ig.step(&Decay, 1.0)?;
/// assert_eq!(ig.last_step(), (0.0, 0.1));
/// assert!((ig.x()[0] - (-0.1f64).exp()).abs() < 1e-8);
/// assert!((ig.interpolate(0.05)[0] - (-0.05f64).exp()).abs() < 1e-8);
/// # Ok::<(), quartic_gait::integrate::IntegrateError>(())
/// ```
#[derive(Clone, Debug)]
pub struct DormandPrince54<const N: usize> {
    tol: Tolerance,
    t: f64,
    x: Vector<N>,
    f: Vector<N>,
    t_prev: f64,
    /// Proposed size of the next step (unclamped by step-end targets).
    h: f64,
    h_max: f64,
    /// Length of the last accepted step (the dense output's interval is `[t_prev, t_prev + h_dense]`).
    h_dense: f64,
    // Dense-output coefficients of the last step.
    r1: Vector<N>,
    r2: Vector<N>,
    r3: Vector<N>,
    r4: Vector<N>,
    r5: Vector<N>,
    stats: Stats,
}

impl<const N: usize> DormandPrince54<N> {
    /// A new integrator; call [`init`](Self::init) before stepping.
    pub fn new(tol: Tolerance) -> Self {
        let z = Vector::<N>::zeros();
        Self {
            tol,
            t: 0.0,
            x: z,
            f: z,
            t_prev: 0.0,
            h: 0.0,
            h_max: f64::INFINITY,
            h_dense: 0.0,
            r1: z,
            r2: z,
            r3: z,
            r4: z,
            r5: z,
            stats: Stats::default(),
        }
    }

    /// The tolerances in use.
    pub fn tolerance(&self) -> Tolerance {
        self.tol
    }

    /// Sets the size of the first step (otherwise chosen by the starting-step heuristic).
    pub fn set_initial_step(&mut self, h: f64) {
        self.h = h;
    }

    /// Caps the step size (e.g. to compare with a fixed-step reference).
    pub fn set_max_step(&mut self, h_max: f64) {
        self.h_max = h_max;
    }
    fn initial_step<S: VectorField<N>>(&mut self, sys: &S) -> f64 {
        let sk = self.x.map(|v| self.tol.atol + self.tol.rtol * v.abs());
        let d0 = rms(&self.x, &sk);
        let d1 = rms(&self.f, &sk);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let x1 = self.x + self.f * h0;
        let f1 = sys.rhs(self.t + h0, &x1);
        self.stats.evaluations += 1;
        let d2 = rms(&(f1 - self.f), &sk) / h0;
        let dm = d1.max(d2);
        let h1 = if dm <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dm).powf(0.2)
        };
        (100.0 * h0).min(h1).min(self.h_max)
    }

    /// f(t, x) at the current state.
    pub fn dxdt(&self) -> &Vector<N> {
        &self.f
    }
}

impl<const N: usize> DenseIntegrator<N> for DormandPrince54<N> {
    /// Starts (or restarts after a reset) at (t0, x0); keeps the last proposed step size if any,
    /// else chooses one by Hairer's starting-step heuristic (§II.4).
    fn init<S: VectorField<N>>(&mut self, sys: &S, t0: f64, x0: Vector<N>) {
        self.t = t0;
        self.t_prev = t0;
        self.x = x0;
        self.f = sys.rhs(t0, &x0);
        self.stats.evaluations += 1;
        self.h_dense = 0.0;
        self.r1 = x0;
        self.r2 = Vector::zeros();
        self.r3 = Vector::zeros();
        self.r4 = Vector::zeros();
        self.r5 = Vector::zeros();
        if !(self.h > 0.0 && self.h.is_finite()) {
            self.h = self.initial_step(sys);
        }
    }

    /// Takes one accepted step, ending no later than `t_end` (exactly at `t_end` if it is
    /// reached). On error the state is unchanged.
    fn step<S: VectorField<N>>(&mut self, sys: &S, t_end: f64) -> Result<(), IntegrateError> {
        let remaining = t_end - self.t;
        if remaining <= 0.0 {
            return Err(IntegrateError::NoProgress { t: self.t, t_end });
        }
        let mut h = self.h.min(self.h_max);
        let mut clamped = false;
        for _ in 0..MAX_REJECTIONS {
            if h >= remaining * (1.0 - 1e-12) {
                h = remaining;
                clamped = true;
            }
            if h <= MIN_STEP_FACTOR * self.t.abs().max(1.0) * 1e-3 {
                return Err(IntegrateError::StepSizeTooSmall { t: self.t, h });
            }
            let (t, x, f) = (self.t, self.x, self.f);
            let k1 = f;
            let k2 = sys.rhs(t + C2 * h, &(x + (k1 * A21) * h));
            let k3 = sys.rhs(t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h));
            let k4 = sys.rhs(t + C4 * h, &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h));
            let k5 = sys.rhs(
                t + C5 * h,
                &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
            );
            let k6 = sys.rhs(
                t + h,
                &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
            );
            let x1 = x + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
            let t1 = if clamped { t_end } else { t + h };
            let k7 = sys.rhs(t1, &x1);
            self.stats.evaluations += 6;
            let err = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            let sk = x.zip_map(&x1, |a, b| {
                self.tol.atol + self.tol.rtol * a.abs().max(b.abs())
            });
            let e = rms(&err, &sk);
            if !e.is_finite() || !x1.iter().all(|v| v.is_finite()) {
                if !(x1.iter().all(|v| v.is_finite())) && h < 1e-12 {
                    return Err(IntegrateError::NonFinite { t });
                }
                self.stats.rejected += 1;
                h *= 0.1;
                clamped = false;
                continue;
            }
            // Elementary controller with safety factor 0.9 and factor bounds [0.2, 10].
            let fac = (0.9 * e.max(1e-10).powf(-0.2)).clamp(0.2, 10.0);
            if e <= 1.0 {
                let dx = x1 - x;
                let bspl = k1 * h - dx;
                self.r1 = x;
                self.r2 = dx;
                self.r3 = bspl;
                self.r4 = dx - k7 * h - bspl;
                self.r5 = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
                self.t_prev = t;
                self.h_dense = t1 - t;
                self.t = t1;
                self.x = x1;
                self.f = k7;
                self.stats.accepted += 1;
                // A step shortened to hit `t_end` does not shrink the next proposal.
                let h_new = (h * fac).min(self.h_max);
                self.h = if clamped { self.h.max(h_new) } else { h_new };
                return Ok(());
            }
            self.stats.rejected += 1;
            h *= fac.min(1.0);
            clamped = false;
        }
        Err(IntegrateError::StepSizeTooSmall { t: self.t, h })
    }

    /// Current time.
    fn t(&self) -> f64 {
        self.t
    }

    /// Start of the last step (the dense output covers `[t_prev, t]`).
    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// Current state.
    fn x(&self) -> &Vector<N> {
        &self.x
    }

    /// The dense output is built by every step: nothing to do.
    fn prepare_dense<S: VectorField<N>>(&mut self, _sys: &S) {}

    /// Dense output at `t` in the last accepted step `[t_prev, t_prev + h]` (4th order,
    /// continuous), also after [`rewind_to`](Self::rewind_to).
    fn interpolate(&self, t: f64) -> Vector<N> {
        let h = self.h_dense;
        if h == 0.0 {
            return self.r1;
        }
        let th = (t - self.t_prev) / h;
        let th1 = 1.0 - th;
        self.r1 + (self.r2 + (self.r3 + (self.r4 + self.r5 * th1) * th) * th1) * th
    }

    /// DOPRI5's dense output needs no extra evaluation: it serves as the cheap interpolant too.
    fn hermite(&self, t: f64) -> Vector<N> {
        self.interpolate(t)
    }

    /// Moves the current point back to `t` in the last step's interval (after an event), taking
    /// the state from the dense output; the caller re-`init`s with the (reset) state.
    fn rewind_to(&mut self, t: f64) -> Vector<N> {
        let x = self.interpolate(t);
        self.t = t;
        self.x = x;
        x
    }

    /// The interval `[t_prev, t_prev + h]` covered by the last accepted step's dense output.
    fn last_step(&self) -> (f64, f64) {
        (self.t_prev, self.t_prev + self.h_dense)
    }

    /// Work counters.
    fn stats(&self) -> Stats {
        self.stats
    }
}
