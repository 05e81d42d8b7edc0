//! Linear stability of hybrid periodic orbits: the first variational equation along each smooth
//! phase and a saltation matrix at each guard crossing (Zelei & Insperger, eqs. 21–26; Leine
//! 2000; Dankowicz & Piiroinen 2002).
//!
//! Along a phase, Φ̇ = f_x(x)·Φ with Φ(t_init) = I (eq. 22), integrated together with ẋ = f(x)
//! (eq. 21). At a crossing of the guard h(x) = 0 with reset x⁺ = g(x⁻), the perturbations jump by
//!
//! S = g_x + (f⁺ − g_x·f⁻)·h_x / (h_x·f⁻)        (eq. 26; with g = id it is eq. 25),
//!
//! and a Poincaré section is the same formula with g = id and f⁺ = 0 on the section's normal
//! direction, i.e. the projection S = I − f·h_x/(h_x·f). The monodromy (or the return-map
//! Jacobian) is the product of the phase Jacobians and saltation matrices (eq. 23).

use crate::integrate::{self, Advance, DenseIntegrator, IntegrateError};
use crate::math::{Matrix, Vector};
pub use crate::model::Linearization;
use crate::model::{CrossingDirection, Guard, VectorField};
use nalgebra::{SMatrix, SVector};

/// Failures of the stability analysis.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SaltationError {
    /// The flow is (nearly) tangent to the guard: h_x·f⁻ ≈ 0, the crossing is grazing.
    #[error("grazing contact: the flow is tangent to the guard surface (h_x·f = {rate:e})")]
    Grazing {
        /// h_x·f⁻.
        rate: f64,
    },
    /// The augmented state has the wrong dimension (M must be N + N²).
    #[error("variational state of dimension {m} for a system of dimension {n} (need n + n²)")]
    Dimension {
        /// N.
        n: usize,
        /// M.
        m: usize,
    },
    /// The phase did not end at its guard.
    #[error("the phase did not reach its guard")]
    NoCrossing,
    /// Integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
}

/// The saltation matrix of eq. (26): S = g_x + (f⁺ − g_x f⁻) h_x / (h_x f⁻), for a reset from
/// dimension `N` to dimension `M` (g_x is M × N).
pub fn saltation_matrix<const N: usize, const M: usize>(
    reset_jacobian: &SMatrix<f64, M, N>,
    f_minus: &SVector<f64, N>,
    f_plus: &SVector<f64, M>,
    guard_gradient: &SMatrix<f64, 1, N>,
) -> Result<SMatrix<f64, M, N>, SaltationError> {
    let rate = (guard_gradient * f_minus)[0];
    let scale = guard_gradient.norm() * f_minus.norm();
    if rate.is_nan() || rate.abs() <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
        return Err(SaltationError::Grazing { rate });
    }
    let jump = f_plus - reset_jacobian * f_minus;
    Ok(reset_jacobian + jump * guard_gradient / rate)
}

/// The projection onto a Poincaré section h(x) = 0 (no reset): S = I − f·h_x / (h_x·f).
pub fn section_projection<const N: usize>(
    f: &Vector<N>,
    guard_gradient: &SMatrix<f64, 1, N>,
) -> Result<Matrix<N>, SaltationError> {
    saltation_matrix(
        &Matrix::<N>::identity(),
        f,
        &Vector::<N>::zeros(),
        guard_gradient,
    )
}

/// The variational system (eqs. 21–22) of a field of dimension `N`, as one field of dimension
/// `M = N + N²`: the state, then Φ column by column.
#[derive(Clone, Copy, Debug)]
pub struct Variational<'a, F, const N: usize, const M: usize> {
    field: &'a F,
}

impl<'a, F: Linearization<N>, const N: usize, const M: usize> Variational<'a, F, N, M> {
    /// Wraps `field`; fails unless M = N + N².
    pub fn new(field: &'a F) -> Result<Self, SaltationError> {
        if M != N + N * N {
            return Err(SaltationError::Dimension { n: N, m: M });
        }
        Ok(Self { field })
    }

    /// The augmented initial state (x0, Φ = I).
    pub fn initial(x0: &Vector<N>) -> Vector<M> {
        Self::pack(x0, &Matrix::<N>::identity())
    }

    /// Packs (x, Φ).
    pub fn pack(x: &Vector<N>, phi: &Matrix<N>) -> Vector<M> {
        let mut z = Vector::<M>::zeros();
        z.fixed_rows_mut::<N>(0).copy_from(x);
        for (i, v) in phi.iter().enumerate() {
            z[N + i] = *v;
        }
        z
    }

    /// Unpacks (x, Φ).
    pub fn unpack(z: &Vector<M>) -> (Vector<N>, Matrix<N>) {
        let x = Vector::<N>::from_fn(|i, _| z[i]);
        let phi = Matrix::<N>::from_iterator(z.iter().skip(N).copied());
        (x, phi)
    }
}

impl<F: Linearization<N>, const N: usize, const M: usize> VectorField<M>
    for Variational<'_, F, N, M>
{
    fn rhs(&self, t: f64, z: &Vector<M>) -> Vector<M> {
        let (x, phi) = Self::unpack(z);
        let dphi = self.field.dfdx(t, &x) * phi;
        Self::pack(&self.field.rhs(t, &x), &dphi)
    }
}

/// A guard of the base system evaluated on the variational state (its first N components).
#[derive(Clone, Copy, Debug)]
pub struct OnState<'a, G, const N: usize>(pub &'a G);

impl<G: Guard<N>, const N: usize, const M: usize> Guard<M> for OnState<'_, G, N> {
    fn value(&self, t: f64, z: &Vector<M>) -> f64 {
        self.0.value(t, &Vector::<N>::from_fn(|i, _| z[i]))
    }
    fn direction(&self) -> CrossingDirection {
        self.0.direction()
    }
}

/// Integrates one smooth phase with its variational equation from (t0, x0, Φ = I) until `guard`
/// fires; returns (t*, x⁻(t*), Φ(t*)).
pub fn flow_to_guard<const N: usize, const M: usize, F, G, I>(
    ig: &mut I,
    field: &F,
    guard: &G,
    t0: f64,
    x0: &Vector<N>,
    max_steps: usize,
) -> Result<(f64, Vector<N>, Matrix<N>), SaltationError>
where
    F: Linearization<N>,
    G: Guard<N>,
    I: DenseIntegrator<M>,
{
    let var = Variational::<F, N, M>::new(field)?;
    ig.init(&var, t0, Variational::<F, N, M>::initial(x0));
    let g = OnState::<G, N>(guard);
    match integrate::advance(ig, &var, &[&g], f64::INFINITY, max_steps)? {
        Advance::Event(c) => {
            let (x, phi) = Variational::<F, N, M>::unpack(&c.x);
            Ok((c.t, x, phi))
        }
        Advance::Reached | Advance::StepLimit => Err(SaltationError::NoCrossing),
    }
}

/// Central finite differences of a map, column by column (the oracle the tests use).
pub fn jacobian_fd<const N: usize, const K: usize, E>(
    mut map: impl FnMut(&Vector<N>) -> Result<SVector<f64, K>, E>,
    x: &Vector<N>,
    h: f64,
) -> Result<SMatrix<f64, K, N>, E> {
    let mut j = SMatrix::<f64, K, N>::zeros();
    for k in 0..N {
        let dk = h * x[k].abs().max(1.0);
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += dk;
        xm[k] -= dk;
        let col = (map(&xp)? - map(&xm)?) / (2.0 * dk);
        j.set_column(k, &col);
    }
    Ok(j)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{DormandPrince853, Tolerance};

    /// A bouncing ball with restitution e: ÿ = −g, reset ẏ⁺ = −e ẏ⁻ at y = 0.
    struct Fall;
    impl VectorField<2> for Fall {
        fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
            Vector::<2>::new(x[1], -9.81)
        }
    }
    impl Linearization<2> for Fall {
        fn dfdx(&self, _t: f64, _x: &Vector<2>) -> Matrix<2> {
            Matrix::<2>::new(0.0, 1.0, 0.0, 0.0)
        }
    }

    #[test]
    fn bouncing_ball_saltation_matches_finite_differences() {
        let e = 0.8;
        let ground = crate::model::FnGuard {
            g: |_t: f64, x: &Vector<2>| x[0],
            direction: CrossingDirection::PositiveToNonPositive,
        };
        // Flow from (y0, v0) to the ground, bounce, and stop at t = 1.2 s.
        let run = |x0: &Vector<2>| -> Result<(Vector<2>, Matrix<2>), SaltationError> {
            let mut ig = DormandPrince853::<6>::new(Tolerance {
                rtol: 1e-13,
                atol: 1e-14,
            });
            let (t1, xm, phi1) =
                flow_to_guard::<2, 6, _, _, _>(&mut ig, &Fall, &ground, 0.0, x0, 10_000)?;
            let xp = Vector::<2>::new(0.0, -e * xm[1]);
            let r = Matrix::<2>::new(1.0, 0.0, 0.0, -e);
            let h = SMatrix::<f64, 1, 2>::new(1.0, 0.0);
            let s = saltation_matrix(&r, &Fall.rhs(t1, &xm), &Fall.rhs(t1, &xp), &h)?;
            let tau = 1.2 - t1;
            let phi2 = Matrix::<2>::new(1.0, tau, 0.0, 1.0);
            let x_end =
                Vector::<2>::new(xp[0] + xp[1] * tau - 4.905 * tau * tau, xp[1] - 9.81 * tau);
            Ok((x_end, phi2 * s * phi1))
        };
        let x0 = Vector::<2>::new(1.0, 0.5);
        let (_, j) = run(&x0).unwrap();
        let fd = jacobian_fd(|x| run(x).map(|r| r.0), &x0, 1e-6).unwrap();
        assert!((j - fd).norm() < 1e-7, "variational {j} vs fd {fd}");
    }

    #[test]
    fn grazing_is_an_error() {
        let h = SMatrix::<f64, 1, 2>::new(1.0, 0.0);
        let f = Vector::<2>::new(0.0, -9.81);
        assert!(matches!(
            section_projection(&f, &h),
            Err(SaltationError::Grazing { .. })
        ));
    }

    #[test]
    fn dimension_is_checked() {
        assert!(Variational::<Fall, 2, 5>::new(&Fall).is_err());
        assert!(Variational::<Fall, 2, 6>::new(&Fall).is_ok());
    }
}
