//! The Dormand–Prince 8(5,3) embedded Runge–Kutta method (Hairer's DOP853) with its
//! 7th-order dense output.
//!
//! Twelve stages of order 8, first-same-as-last (the thirteenth evaluation, at the new point,
//! is the next step's first stage), and three more stages for the continuous extension of
//! order 7, built only for a step that needs it ([`DormandPrince853::prepare_dense`]). The local
//! error is estimated by the embedded 5th- and 3rd-order solutions combined as
//! err = err₅² / √(err₅² + 0.01·err₃²) (Hairer–Nørsett–Wanner I, §II.10), which behaves like an
//! 8th-order estimate for the step-size controller. No allocation: all
//! stages are fixed-size vectors on the stack.
//!
//! Per accepted step this costs 12 evaluations (11 stages and the FSAL point; 15 with the dense
//! output) against DOPRI5's 6, but at tight tolerances it takes several times fewer steps, and
//! the event scan in [`advance`](super::advance) (guards and interpolation) scales with steps.
//!
//! One concept, the method, in one file (over 400 lines because its step and its dense output
//! are written out stage by stage); its coefficients are in `dop853_tableau.rs`.
//!
//! # References
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!   J. Comp. Appl. Math. 6 (1980) 19–26; P. J. Prince, J. R. Dormand, "High order embedded
//!   Runge–Kutta formulae", J. Comp. Appl. Math. 7 (1981) 67–75.
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//!   Springer (1993): §II.5 (the 8(7) pair), §II.6 (its dense output), §II.10 (the 8(5,3)
//!   error estimator of DOP853), §II.4 (starting step).
//! - E. Hairer, G. Wanner, `dop853.f`, version of April 25, 1996 (corrections March 4, 2002),
//!   <https://www.unige.ch/~hairer/software.html>: the coefficients (`DP86CO`, in
//!   `dop853_tableau.rs`), the controller (safety 0.9, 1/3 ≤ h_new/h ≤ 6) and the dense-output
//!   formula (`CONTD8`).

use super::dense::hermite;
use super::dop853_tableau::*;
use super::step_control::{MAX_REJECTIONS, MIN_STEP_FACTOR, rms};
use super::{DenseIntegrator, IntegrateError, Stats, Tolerance};
use crate::math::{Vector, add_scaled_when};
use crate::model::VectorField;

/// Safety factor of the step-size prediction. Hairer's 0.9 with the exact e^(−1/8); with
/// [`inv_eighth_root`] 0.87 took the fewest evaluations over seven gaits (marathon at four
/// starts and ε values, Table I at ε = 1, 5, 25; 200 strides each).
const SAFE: f64 = 0.87;
/// Lower bound of h_new/h (Hairer's FAC1).
const MIN_GROWTH: f64 = 0.333;
/// Upper bound of h_new/h (Hairer's FAC2).
const MAX_GROWTH: f64 = 6.0;
/// An accepted error below this fraction of the previous one counts as a drop of the estimate.
const DROP: f64 = 0.7;
/// Largest h_new/h right after such a drop.
const DROP_GROWTH: f64 = 1.1;

/// e^(−1/8) for e = p/√q (the controller's exponent), without a square root or division: the
/// bits of a positive float, less those of 1.0, are 2⁵²·log₂ of it to within 0.09·2⁵², so the
/// power is two shifts (within 1.1 %, which the safety factor absorbs). The next step waits on
/// this factor; three square roots and two divisions there cost about a tenth of the stride.
#[inline]
fn inv_eighth_root(p: f64, q: f64) -> f64 {
    const ONE: i64 = 0x3ff0_0000_0000_0000;
    let log = |x: f64| x.to_bits() as i64 - ONE;
    f64::from_bits((ONE - (log(p) >> 3) + (log(q) >> 4)) as u64)
}

/// DOP853 integrator state for a system of dimension `N`: Hairer's Dormand–Prince 8(5,3)
/// method with its 7th-order dense output, built only for the steps that need it
/// (Hairer–Nørsett–Wanner I, §II.5, §II.6, §II.10, and `dop853.f`). It is stepped through
/// [`DenseIntegrator`].
///
/// After a successful [`step`](Self::step) the solution is at [`t`](Self::t) and the dense
/// output covers `[t_prev, t]`; after an error the state is unchanged.
#[derive(Clone, Debug)]
pub struct DormandPrince853<const N: usize> {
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
    /// End of the last accepted step and the state there (kept across [`rewind_to`](Self::rewind_to),
    /// so that the dense output is exact at the step's end).
    t_next: f64,
    x_next: Vector<N>,
    /// Dense-output coefficients of the last step (Hairer's `CONT`, 8 vectors); `cont[0]` is the
    /// step's start state, the rest are valid once `dense_ready`.
    cont: [Vector<N>; 8],
    /// Stages k1, k6–k12 of the last accepted step and its step size, kept for the dense output
    /// (k13, the FSAL evaluation at its end, is `f`).
    stages: [Vector<N>; 8],
    h_stage: f64,
    /// Whether `cont` holds the last step's dense output.
    dense_ready: bool,
    /// Error ratio of the last accepted step (0 after `init`).
    err_old: f64,
    /// Size of the first accepted, unclamped step since `init` (0 before it).
    first_step: f64,
    stats: Stats,
}

impl<const N: usize> DormandPrince853<N> {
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
            t_next: 0.0,
            x_next: z,
            cont: [z; 8],
            stages: [z; 8],
            h_stage: 0.0,
            dense_ready: true,
            err_old: 0.0,
            first_step: 0.0,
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

    /// The size of the first accepted step since [`init`](Self::init) that was not shortened to
    /// land on a target: a good first step for a phase that starts like this one did.
    pub fn first_step(&self) -> Option<f64> {
        (self.first_step > 0.0).then_some(self.first_step)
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
        }
        .min(self.h_max);
        let x1 = self.x + self.f * h0;
        let f1 = sys.rhs(self.t + h0, &x1);
        self.stats.evaluations += 1;
        let d2 = rms(&(f1 - self.f), &sk) / h0;
        let dm = d1.max(d2);
        let h1 = if dm <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dm).sqrt().sqrt().sqrt()
        };
        (100.0 * h0).min(h1).min(self.h_max)
    }

    /// f(t, x) at the current state.
    pub fn dxdt(&self) -> &Vector<N> {
        &self.f
    }
}

impl<const N: usize> DenseIntegrator<N> for DormandPrince853<N> {
    /// Starts (or restarts after a reset) at (t0, x0); keeps the last proposed step size if any,
    /// else chooses one by Hairer's starting-step heuristic (§II.4, `HINIT` with order 8).
    fn init<S: VectorField<N>>(&mut self, sys: &S, t0: f64, x0: Vector<N>) {
        self.t = t0;
        self.t_prev = t0;
        self.x = x0;
        self.f = sys.rhs(t0, &x0);
        self.stats.evaluations += 1;
        self.h_dense = 0.0;
        self.t_next = t0;
        self.x_next = x0;
        self.cont = [Vector::zeros(); 8];
        self.cont[0] = x0;
        self.dense_ready = true;
        self.first_step = 0.0;
        self.err_old = 0.0;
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
        let mut rejected = false;
        for _ in 0..MAX_REJECTIONS {
            if h >= remaining * (1.0 - 1e-12) {
                h = remaining;
                clamped = true;
            }
            if h <= MIN_STEP_FACTOR * self.t.abs().max(1.0) * 1e-3 {
                return Err(IntegrateError::StepSizeTooSmall { t: self.t, h });
            }
            let (t, x) = (self.t, self.x);
            let fused = sys.fused_multiply_add();
            // Each stage point is x + h·Σⱼ a_ij·k_j with the newest stage added last, scaled
            // by a precomputed a_ij·h: the next evaluation waits on one multiply–add only
            // (fused where the target has FMA).
            let k1 = self.f;
            let k2 = sys.rhs(t + C2 * h, &add_scaled_when(fused, x, A21 * h, &k1));
            let k3 = sys.rhs(
                t + C3 * h,
                &add_scaled_when(fused, x + k1 * (A31 * h), A32 * h, &k2),
            );
            let k4 = sys.rhs(
                t + C4 * h,
                &add_scaled_when(fused, x + k1 * (A41 * h), A43 * h, &k3),
            );
            let k5 = sys.rhs(
                t + C5 * h,
                &add_scaled_when(fused, x + (k1 * A51 + k3 * A53) * h, A54 * h, &k4),
            );
            let k6 = sys.rhs(
                t + C6 * h,
                &add_scaled_when(fused, x + (k1 * A61 + k4 * A64) * h, A65 * h, &k5),
            );
            let k7 = sys.rhs(
                t + C7 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A71 + k4 * A74 + k5 * A75) * h,
                    A76 * h,
                    &k6,
                ),
            );
            let k8 = sys.rhs(
                t + C8 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A81 + k4 * A84 + k5 * A85 + k6 * A86) * h,
                    A87 * h,
                    &k7,
                ),
            );
            let k9 = sys.rhs(
                t + C9 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A91 + k4 * A94 + k5 * A95 + k6 * A96 + k7 * A97) * h,
                    A98 * h,
                    &k8,
                ),
            );
            let k10 = sys.rhs(
                t + C10 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A101 + k4 * A104 + k5 * A105 + k6 * A106 + k7 * A107 + k8 * A108) * h,
                    A109 * h,
                    &k9,
                ),
            );
            let k11 = sys.rhs(
                t + C11 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A111
                        + k4 * A114
                        + k5 * A115
                        + k6 * A116
                        + k7 * A117
                        + k8 * A118
                        + k9 * A119)
                        * h,
                    A1110 * h,
                    &k10,
                ),
            );
            let t1 = if clamped { t_end } else { t + h };
            let k12 = sys.rhs(
                t1,
                &add_scaled_when(
                    fused,
                    x + (k1 * A121
                        + k4 * A124
                        + k5 * A125
                        + k6 * A126
                        + k7 * A127
                        + k8 * A128
                        + k9 * A129
                        + k10 * A1210)
                        * h,
                    A1211 * h,
                    &k11,
                ),
            );
            self.stats.evaluations += 11;
            // The 8th-order increment (divided by h) and the new point.
            let incr =
                k1 * B1 + k6 * B6 + k7 * B7 + k8 * B8 + k9 * B9 + k10 * B10 + k11 * B11 + k12 * B12;
            let x1 = x + incr * h;
            // Error estimates (divided by h): 5th order (ER), and 3rd order (b − b̂).
            let err5 = k1 * ER1
                + k6 * ER6
                + k7 * ER7
                + k8 * ER8
                + k9 * ER9
                + k10 * ER10
                + k11 * ER11
                + k12 * ER12;
            let err3 = incr - k1 * BHH1 - k9 * BHH2 - k12 * BHH3;
            let mut e5 = 0.0;
            let mut e3 = 0.0;
            for i in 0..N {
                let sk = self.tol.atol + self.tol.rtol * x[i].abs().max(x1[i].abs());
                let r5 = err5[i] / sk;
                let r3 = err3[i] / sk;
                e5 += r5 * r5;
                e3 += r3 * r3;
            }
            let mut deno = e5 + 0.01 * e3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            // e = p/√q. The next step waits on the step-size factor, so it is computed from p
            // and q without a square root or division; e itself is only compared.
            let (p, q) = (h * e5, N as f64 * deno);
            let e = p / q.sqrt();
            if !e.is_finite() || !x1.iter().all(|v| v.is_finite()) {
                if !(x1.iter().all(|v| v.is_finite())) && h < 1e-12 {
                    return Err(IntegrateError::NonFinite { t });
                }
                self.stats.rejected += 1;
                h *= 0.1;
                clamped = false;
                rejected = true;
                continue;
            }
            let growth = SAFE * inv_eighth_root(p, q);
            if p * p <= q {
                let k13 = sys.rhs(t1, &x1);
                self.stats.evaluations += 1;
                // The dense output is built from these on demand (`prepare_dense`).
                self.stages = [k1, k6, k7, k8, k9, k10, k11, k12];
                self.h_stage = h;
                self.dense_ready = false;
                self.cont[0] = x;
                self.t_prev = t;
                self.h_dense = t1 - t;
                self.t_next = t1;
                self.x_next = x1;
                self.t = t1;
                self.x = x1;
                self.f = k13;
                self.stats.accepted += 1;
                if !clamped && self.first_step == 0.0 {
                    self.first_step = t1 - t;
                }
                // Hairer's controller: 1/3 ≤ h_new/h ≤ 6, and no growth right after a rejection.
                // DOP853's error estimate now and then drops far below its trend (a component of
                // err₅ passing through zero); growing the step on such a drop mostly ends in a
                // rejection, so after a drop below DROP·err_old the growth is capped at 1.1.
                let dropped = p * p < (DROP * self.err_old).powi(2) * q;
                let max_growth = if dropped { DROP_GROWTH } else { MAX_GROWTH };
                self.err_old = e;
                let mut h_new = h * growth.clamp(MIN_GROWTH, max_growth);
                if rejected {
                    h_new = h_new.min(h);
                }
                let h_new = h_new.min(self.h_max);
                // A step shortened to hit `t_end` does not shrink the next proposal.
                self.h = if clamped { self.h.max(h_new) } else { h_new };
                return Ok(());
            }
            self.stats.rejected += 1;
            h *= growth.max(MIN_GROWTH);
            clamped = false;
            rejected = true;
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

    /// Builds the 7th-order dense output of the last accepted step (Hairer's `CONTD8`): three
    /// more stages (14–16) and the coefficients `cont`. [`step`](Self::step) leaves this undone,
    /// since most steps need no interpolation; call it before [`interpolate`](Self::interpolate).
    fn prepare_dense<S: VectorField<N>>(&mut self, sys: &S) {
        if self.dense_ready {
            return;
        }
        self.dense_ready = true;
        let [k1, k6, k7, k8, k9, k10, k11, k12] = self.stages;
        let k13 = self.f;
        let (t, x, x1, h) = (self.t_prev, self.cont[0], self.x_next, self.h_stage);
        // The three extra stages of the continuous extension.
        let k14 = sys.rhs(
            t + C14 * h,
            &(x + (k1 * A141
                + k7 * A147
                + k8 * A148
                + k9 * A149
                + k10 * A1410
                + k11 * A1411
                + k12 * A1412
                + k13 * A1413)
                * h),
        );
        let k15 = sys.rhs(
            t + C15 * h,
            &(x + (k1 * A151
                + k6 * A156
                + k7 * A157
                + k8 * A158
                + k11 * A1511
                + k12 * A1512
                + k13 * A1513
                + k14 * A1514)
                * h),
        );
        let k16 = sys.rhs(
            t + C16 * h,
            &(x + (k1 * A161
                + k6 * A166
                + k7 * A167
                + k8 * A168
                + k9 * A169
                + k13 * A1613
                + k14 * A1614
                + k15 * A1615)
                * h),
        );
        self.stats.evaluations += 3;
        let dx = x1 - x;
        let bspl = k1 * h - dx;
        self.cont = [
            x,
            dx,
            bspl,
            dx - k13 * h - bspl,
            (k1 * D41
                + k6 * D46
                + k7 * D47
                + k8 * D48
                + k9 * D49
                + k10 * D410
                + k11 * D411
                + k12 * D412
                + k13 * D413
                + k14 * D414
                + k15 * D415
                + k16 * D416)
                * h,
            (k1 * D51
                + k6 * D56
                + k7 * D57
                + k8 * D58
                + k9 * D59
                + k10 * D510
                + k11 * D511
                + k12 * D512
                + k13 * D513
                + k14 * D514
                + k15 * D515
                + k16 * D516)
                * h,
            (k1 * D61
                + k6 * D66
                + k7 * D67
                + k8 * D68
                + k9 * D69
                + k10 * D610
                + k11 * D611
                + k12 * D612
                + k13 * D613
                + k14 * D614
                + k15 * D615
                + k16 * D616)
                * h,
            (k1 * D71
                + k6 * D76
                + k7 * D77
                + k8 * D78
                + k9 * D79
                + k10 * D710
                + k11 * D711
                + k12 * D712
                + k13 * D713
                + k14 * D714
                + k15 * D715
                + k16 * D716)
                * h,
        ];
    }

    /// Dense output at `t` in the last accepted step `[t_prev, t_prev + h]` (7th order,
    /// continuous, exact at both ends), also after [`rewind_to`](Self::rewind_to).
    ///
    /// Needs [`prepare_dense`](Self::prepare_dense) after the step (checked in debug builds).
    fn interpolate(&self, t: f64) -> Vector<N> {
        let h = self.h_dense;
        if h == 0.0 || t == self.t_prev {
            return self.cont[0];
        }
        if t == self.t_next {
            return self.x_next;
        }
        debug_assert!(
            self.dense_ready,
            "DOP853 dense output used before prepare_dense"
        );
        let s = (t - self.t_prev) / h;
        let s1 = 1.0 - s;
        let c = &self.cont;
        let conpar = c[4] + (c[5] + (c[6] + c[7] * s) * s1) * s;
        c[0] + (c[1] + (c[2] + (c[3] + conpar * s1) * s) * s1) * s
    }

    /// The cubic Hermite interpolant of the last step through its end states and slopes (the
    /// first stage and the FSAL evaluation): 3rd order, exact at both ends, no extra evaluation.
    fn hermite(&self, t: f64) -> Vector<N> {
        let h = self.h_dense;
        if h == 0.0 || t == self.t_prev {
            return self.cont[0];
        }
        if t == self.t_next {
            return self.x_next;
        }
        hermite(
            (t - self.t_prev) / h,
            h,
            (&self.cont[0], &self.stages[0]),
            (&self.x_next, &self.f),
        )
    }

    /// Moves the current point back to `t` in the last step's interval (after an event), taking
    /// the state from the dense output (prepared first); the caller re-`init`s with the (reset)
    /// state.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;

    struct Harmonic;
    impl VectorField<2> for Harmonic {
        fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
            Vector::<2>::new(x[1], -x[0])
        }
    }

    #[test]
    fn takes_fewer_steps_than_dopri5_at_tight_tolerance() {
        let t_end = 20.0 * std::f64::consts::PI;
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        let mut ig5 = super::super::DormandPrince54::<2>::new(Tolerance::DEFAULT);
        ig5.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        while ig.t() < t_end {
            ig.step(&Harmonic, t_end).unwrap();
        }
        while ig5.t() < t_end {
            ig5.step(&Harmonic, t_end).unwrap();
        }
        assert!(
            3 * ig.stats().accepted < ig5.stats().accepted,
            "{:?} vs {:?}",
            ig.stats(),
            ig5.stats()
        );
        // On this smooth problem the controller never overshoots.
        assert_eq!(ig.stats().rejected, 0);
    }

    #[test]
    fn dense_output_is_built_on_demand_and_the_hermite_interpolant_is_third_order() {
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.set_initial_step(0.2);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        let (t0, t1) = ig.last_step();
        // 12 evaluations per step (11 stages + FSAL), plus the first one at init.
        assert_eq!(ig.stats().evaluations, 1 + 12 * ig.stats().accepted);
        // Exact at the ends, error ≈ h⁴/384·max|x⁗| inside.
        assert_eq!(ig.hermite(t0), Vector::<2>::new(1.0, 0.0));
        assert_eq!(ig.hermite(t1), *ig.x());
        let h = t1 - t0;
        let tm = 0.5 * (t0 + t1);
        let err = (ig.hermite(tm)[0] - tm.cos()).abs();
        assert!(err < h.powi(4) / 384.0 * 1.01 && err > 1e-9, "{err}");
        ig.prepare_dense(&Harmonic);
        ig.prepare_dense(&Harmonic);
        assert_eq!(ig.stats().evaluations, 1 + 12 * ig.stats().accepted + 3);
        assert!((ig.interpolate(tm)[0] - tm.cos()).abs() < 1e-10);
    }

    #[test]
    fn dense_output_is_exact_at_the_step_start_and_survives_rewind() {
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        ig.prepare_dense(&Harmonic);
        let x0 = Vector::<2>::new(1.0, 0.0);
        let (t0, t1) = ig.last_step();
        assert_eq!(ig.interpolate(t0), x0);
        let x1 = *ig.x();
        let tm = 0.5 * (t0 + t1);
        let xm = ig.interpolate(tm);
        assert_eq!(ig.rewind_to(tm), xm);
        assert_eq!(ig.t(), tm);
        assert_eq!(*ig.x(), xm);
        // The step's dense output is still there, ends included.
        assert_eq!(ig.interpolate(t1), x1);
        assert_eq!(ig.interpolate(t0), x0);
        assert_eq!(ig.last_step(), (t0, t1));
    }

    #[test]
    fn lands_on_t_end_without_shrinking_the_next_proposal() {
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        let h_free = ig.t() - ig.t_prev();
        let t_end = ig.t() + 1e-3 * h_free;
        ig.step(&Harmonic, t_end).unwrap();
        assert_eq!(ig.t(), t_end);
        // The next free step is as long as an unclamped one would have been (or longer).
        let t = ig.t();
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        assert!(ig.t() - t >= h_free, "{} < {h_free}", ig.t() - t);
    }

    #[test]
    fn reports_a_singular_field() {
        struct Blowup;
        impl VectorField<1> for Blowup {
            fn rhs(&self, _t: f64, x: &Vector<1>) -> Vector<1> {
                Vector::<1>::new(x[0] * x[0])
            }
        }
        // x' = x², x(0) = 1 blows up at t = 1.
        let mut ig = DormandPrince853::<1>::new(Tolerance::DEFAULT);
        ig.init(&Blowup, 0.0, Vector::<1>::new(1.0));
        let mut result = Ok(());
        for _ in 0..100_000 {
            result = ig.step(&Blowup, 2.0);
            if result.is_err() {
                break;
            }
        }
        // It stops at the singularity (to the accuracy of the solution) with a finite state.
        assert!(
            matches!(result, Err(IntegrateError::StepSizeTooSmall { .. })),
            "{result:?}"
        );
        assert!((ig.t() - 1.0).abs() < 1e-9, "stopped at t = {}", ig.t());
        assert!(ig.x()[0].is_finite() && ig.x()[0] > 1e9);
    }
}
