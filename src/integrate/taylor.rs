//! A Taylor-series integrator with variable order, for fields with Taylor recurrences
//! ([`TaylorField`]).
//!
//! Each step computes the solution's coefficients c_0, c_1, … at the step's start by the
//! field's recurrences and sums the polynomial. The step size comes from the coefficients'
//! decay, as in Jorba & Zou (2005): at order p (20 at rtol = 1e-11), the step is the largest h with
//! ‖c_{p−1}‖·h^{p−1} ≤ 1 and ‖c_p‖·h^p ≤ 1 in the tolerance-scaled max norm, so the truncated
//! terms stay below the tolerance and no step is ever rejected. A step that can reach its target
//! at a lower order stops there (the real-time mode's 1 ms steps take about 5 orders).
//! The polynomial itself is the dense output: exact at both ends, accurate to the tolerance in
//! between, and cheap to evaluate, so it also serves as the guard pre-scan's interpolant.
//! No allocation: the coefficients are fixed-size arrays.
//!
//! # References
//! - À. Jorba, M. Zou, "A software package for the numerical integration of ODEs by means of
//!   high-order Taylor methods", Experimental Mathematics 14 (2005) 99–117, §2–3.

use super::{DenseIntegrator, IntegrateError, Stats, Tolerance};
use crate::math::Vector;
use crate::model::{MAX_TAYLOR_ORDER, TaylorField};

/// Smallest step relative to t before the integrator gives up.
const MIN_STEP_FACTOR: f64 = 1e3 * f64::EPSILON;
/// Lowest order at which a step may stop early on reaching its target.
const MIN_ORDER: usize = 2;
/// Lowest order chosen from a tolerance.
const MIN_DEFAULT_ORDER: usize = 8;

/// Taylor-series integrator state for a system of dimension `N`.
///
/// After a successful [`step`](Self::step) the solution is at [`t`](Self::t) and the Taylor
/// polynomial of the step covers `[t_prev, t]`; after an error the state is unchanged.
#[derive(Clone, Debug)]
pub struct TaylorIntegrator<const N: usize> {
    tol: Tolerance,
    /// Order of the full-length steps.
    order: usize,
    t: f64,
    x: Vector<N>,
    t_prev: f64,
    /// Length of the last step, and its end point (before any rewind).
    h_last: f64,
    t_end_last: f64,
    x_end_last: Vector<N>,
    /// Coefficients c_0..c_{order_last} of the last step, about `t_prev`.
    coeffs: [Vector<N>; MAX_TAYLOR_ORDER + 1],
    order_last: usize,
    /// The last step size chosen by the decay rule (∞ before the first).
    h_full: f64,
    /// First full-length step since `init` (0 before it).
    first_step: f64,
    stats: Stats,
}

impl<const N: usize> TaylorIntegrator<N> {
    /// A new integrator with the order chosen for `tol`: p = round(−0.8·ln rtol), 20 at
    /// rtol = 1e-11. Jorba–Zou's p = ⌈−½·ln rtol⌉ + 1 (14) minimizes the recurrences' O(p²)
    /// work alone; with the per-step cost of the guard scan, the marathon stride is fastest at
    /// 18–20 (8 steps of order 20 against 16 of order 14, `benches/strides.rs`).
    /// Call [`init`](Self::init) before stepping.
    pub fn new(tol: Tolerance) -> Self {
        let p = (-0.8 * tol.rtol.ln()).round() as usize;
        Self::with_order(tol, p)
    }

    /// A new integrator with full-length steps of order `order` (clamped to
    /// `MIN_DEFAULT_ORDER..=MAX_TAYLOR_ORDER`).
    pub fn with_order(tol: Tolerance, order: usize) -> Self {
        let z = Vector::<N>::zeros();
        Self {
            tol,
            order: order.clamp(MIN_DEFAULT_ORDER, MAX_TAYLOR_ORDER),
            t: 0.0,
            x: z,
            t_prev: 0.0,
            h_last: 0.0,
            t_end_last: 0.0,
            x_end_last: z,
            coeffs: [z; MAX_TAYLOR_ORDER + 1],
            order_last: 0,
            h_full: f64::INFINITY,
            first_step: 0.0,
            stats: Stats::default(),
        }
    }

    /// The order of full-length steps.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The tolerances in use.
    pub fn tolerance(&self) -> Tolerance {
        self.tol
    }

    /// Starts (or restarts after a reset) at (t0, x0).
    pub fn init(&mut self, t0: f64, x0: Vector<N>) {
        self.t = t0;
        self.t_prev = t0;
        self.x = x0;
        self.h_last = 0.0;
        self.t_end_last = t0;
        self.x_end_last = x0;
        self.coeffs[0] = x0;
        self.order_last = 0;
        self.first_step = 0.0;
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Start of the last step.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }
    /// Current state.
    pub fn x(&self) -> &Vector<N> {
        &self.x
    }
    /// The interval of the last step.
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_prev, self.t_end_last)
    }
    /// Work counters; `evaluations` counts Taylor orders computed (each costs about one field
    /// evaluation plus the Cauchy sums over the lower orders).
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// The order of the last step's polynomial.
    pub fn last_order(&self) -> usize {
        self.order_last
    }
    /// The first full-length step since [`init`](Self::init).
    pub fn first_step(&self) -> Option<f64> {
        (self.first_step > 0.0).then_some(self.first_step)
    }

    /// Takes one step, ending no later than `t_end` (exactly at `t_end` if reached).
    pub fn step<S: TaylorField<N>>(&mut self, sys: &S, t_end: f64) -> Result<(), IntegrateError> {
        let h_max = t_end - self.t;
        if h_max.is_nan() || h_max <= 0.0 {
            return Err(IntegrateError::NoProgress { t: self.t, t_end });
        }
        // Inverse error scales 1/(atol + rtol·|x_i|) of the max norm.
        let mut inv_scale = Vector::<N>::zeros();
        for i in 0..N {
            inv_scale[i] = 1.0 / (self.tol.atol + self.tol.rtol * self.x[i].abs());
        }
        let norm = |c: &Vector<N>| {
            let mut n: f64 = 0.0;
            for i in 0..N {
                n = n.max((c[i] * inv_scale[i]).abs());
            }
            n
        };
        let mut jet = sys.jet(self.t, &self.x, &mut self.coeffs);
        let p = self.order;
        let (mut h, mut order) = (h_max, p);
        let (mut norm_prev, mut h_pow_prev, mut h_pow) = (f64::INFINITY, 1.0, 1.0);
        // The early stop needs every order's norm; a step whose target is beyond twice the last
        // full-order step (as in the offline mode) will not stop early and only needs the last two.
        let may_stop_early = !(h_max > 2.0 * self.h_full);
        for k in 1..=p {
            sys.next_coefficient(&mut jet, &mut self.coeffs, k);
            if !may_stop_early && k + 1 < p {
                continue;
            }
            let n = norm(&self.coeffs[k]);
            h_pow *= h_max;
            if k >= MIN_ORDER && norm_prev * h_pow_prev <= 1.0 && n * h_pow <= 1.0 {
                order = k;
                break;
            }
            if k == p {
                // The largest h with both last terms within tolerance.
                let rho = |n: f64, j: usize| (n.ln() / j as f64).exp().recip();
                h = rho(norm_prev, p - 1).min(rho(n, p));
                self.h_full = h;
                h = h.min(h_max);
            }
            norm_prev = n;
            h_pow_prev = h_pow;
        }
        self.stats.evaluations += order as u64;
        if h.is_nan() {
            return Err(IntegrateError::NonFinite { t: self.t });
        }
        if h <= MIN_STEP_FACTOR * self.t.abs().max(1.0) && h < h_max {
            return Err(IntegrateError::StepSizeTooSmall { t: self.t, h });
        }
        let x_new = Self::sum(&self.coeffs[..=order], h);
        if !x_new.iter().all(|v| v.is_finite()) {
            return Err(IntegrateError::NonFinite { t: self.t });
        }
        self.order_last = order;
        self.t_prev = self.t;
        self.h_last = h;
        self.t = if h == h_max { t_end } else { self.t + h };
        self.x = x_new;
        self.t_end_last = self.t;
        self.x_end_last = x_new;
        if self.first_step == 0.0 && h < h_max {
            self.first_step = h;
        }
        self.stats.accepted += 1;
        Ok(())
    }

    /// Σₖ cₖ·τᵏ by Horner's rule.
    #[inline]
    fn sum(c: &[Vector<N>], tau: f64) -> Vector<N> {
        let mut acc = c[c.len() - 1];
        for ck in c[..c.len() - 1].iter().rev() {
            acc = acc * tau + ck;
        }
        acc
    }

    /// The last step's Taylor polynomial at `t` in `[t_prev, t]` (exact at both ends).
    pub fn interpolate(&self, t: f64) -> Vector<N> {
        if t == self.t_end_last {
            return self.x_end_last;
        }
        Self::sum(&self.coeffs[..=self.order_last], t - self.t_prev)
    }

    /// Moves the current point back to `t` in the last step; the polynomial stays valid.
    pub fn rewind_to(&mut self, t: f64) -> Vector<N> {
        let x = self.interpolate(t);
        self.t = t;
        self.x = x;
        x
    }
}

impl<const N: usize, S: TaylorField<N>> DenseIntegrator<N, S> for TaylorIntegrator<N> {
    fn init(&mut self, _sys: &S, t0: f64, x0: Vector<N>) {
        TaylorIntegrator::init(self, t0, x0)
    }
    fn step(&mut self, sys: &S, t_end: f64) -> Result<(), IntegrateError> {
        TaylorIntegrator::step(self, sys, t_end)
    }
    /// The polynomial is always there.
    fn prepare_dense(&mut self, _sys: &S) {}
}

impl<const N: usize> super::DenseOutput<N> for TaylorIntegrator<N> {
    fn t(&self) -> f64 {
        self.t
    }
    fn t_prev(&self) -> f64 {
        self.t_prev
    }
    fn x(&self) -> &Vector<N> {
        &self.x
    }
    fn interpolate(&self, t: f64) -> Vector<N> {
        TaylorIntegrator::interpolate(self, t)
    }
    /// The Taylor polynomial is as cheap as a Hermite cubic, and exact at the ends too.
    fn hermite(&self, t: f64) -> Vector<N> {
        TaylorIntegrator::interpolate(self, t)
    }
    fn rewind_to(&mut self, t: f64) -> Vector<N> {
        TaylorIntegrator::rewind_to(self, t)
    }
    fn last_step(&self) -> (f64, f64) {
        TaylorIntegrator::last_step(self)
    }
    fn stats(&self) -> Stats {
        self.stats
    }
}
