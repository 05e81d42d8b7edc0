//! Floquet multipliers of the 3-D running template's apex return map, from the variational
//! equations along the stride and the saltation matrices of its events (Zelei & Insperger,
//! eqs. 22–26, composed as in eq. 23), as [`crate::analysis::floquet`] does in the plane.
//!
//! The stride apex → touchdown → liftoff → apex runs on an extended state
//! X = (p, ṗ, p_χ, δ, φ) ∈ ℝ¹¹: the centre of mass, the foot point p_χ (constant, meaningful in
//! stance only), the amplitude δ and the steering offset φ (both constant), so that one
//! variational solution carries ∂/∂δ and ∂/∂φ as well. Flight is ballistic (Φ in closed form).
//! Touchdown is the guard h = p_z + ℓ0·d̂_z(ṗ, φ) (the foot point reaching the floor) with the
//! reset p_χ ← p + ℓ0·d̂(ṗ, φ): the reset Jacobian carries ∂d̂/∂ṗ of the VBLA law (eq. 13), as the
//! planar code does. Stance integrates Φ̇ = f_X·Φ with the stance field of eq. (14)–(15) in
//! space; translation invariance gives ∂f/∂p_χ = −∂f/∂p. Liftoff is s = ℓ0 − ‖p − p_χ‖ = 0 with
//! no reset. The apex is the section ż = 0.
//!
//! The map is reported on the apex coordinates z = (ẋ, h, ẏ, y) at heading 0: the sagittal pair
//! (speed, apex height) of the planar map, then the lateral pair (lateral velocity ẏ = v·ψ to
//! first order, lateral position y). The along-track position x is dropped (translation
//! invariance: nothing depends on it). Under both leg-placement laws the stride is symmetric
//! under the mirror y → −y, so at heading 0 the Jacobian is block-diagonal and its multipliers
//! are the sagittal pair and the lateral pair. Under VBLA the lateral block is
//! [[1, 0], [L/v, 1]]: the heading multiplier is exactly 1 (rotation symmetry: a turned stride is
//! the same stride) and so is the lateral-position one (translation symmetry), a Jordan block (a
//! lateral velocity ẏ carries the path aside by L·ẏ/v per stride, L the stride length). Under a
//! fixed leg placement ([`LegPlacement::FixedAttack`]) the rotation symmetry is broken: ∂ẏ'/∂ẏ is
//! no longer 1.
//!
//! φ perturbs the leg's azimuth about ẑ: for [`LegPlacement::Vbla`] it is the steering offset,
//! for [`LegPlacement::FixedAttack`] its azimuth ([`placement_jacobian`]).

use crate::analysis::AnalysisError;
use crate::analysis::floquet::{Multiplier, eigenvalues_2x2, salt};
use crate::analysis::saltation::{flow_to_guard, saltation_matrix, section_projection};
use crate::integrate::{DormandPrince853, Tolerance};
use crate::math::{Matrix, Vec3, Vector};
use crate::model::running::RunningParams;
use crate::model::running::spatial::{
    Ballistic3, LegPlacement, SpatialLeg, SpatialStance, vbla_orientation,
};
use crate::model::{CrossingDirection, Guard, Linearization, VectorField};
use crate::sim::SimError;
use nalgebra::{Matrix3, Matrix4, SMatrix, Vector4};

/// Dimension of the extended state X = (p, ṗ, p_χ, δ, φ).
const N: usize = 11;
/// Dimension of the variational state (X, Φ).
const M: usize = N + N * N;
type Ext = Vector<N>;

/// Indices into the extended state.
const P: usize = 0;
const V: usize = 3;
const FOOT: usize = 6;
const DELTA: usize = 9;
const PHI: usize = 10;

/// Linear stability of the 3-D apex map at an apex, with its sensitivities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialApexStability {
    /// The Jacobian of the full apex map on (x, y, z, ẋ, ẏ) → (x', y', z', ẋ', ẏ') (ż = 0 on the
    /// section), at any heading; the columns 5 and 6 are ∂/∂δ and ∂/∂φ.
    pub full: SMatrix<f64, 5, 7>,
    /// DP on z = (ẋ, h, ẏ, y) (x dropped): meaningful as the return map at heading 0.
    pub jacobian: Matrix4<f64>,
    /// The sagittal multipliers (the (ẋ, h) block), largest modulus first.
    pub sagittal: [Multiplier; 2],
    /// The lateral multipliers: the heading multiplier ∂ẏ'/∂ẏ, then the lateral-position one
    /// ∂y'/∂y. The (ẏ, y) block is triangular, ∂ẏ'/∂y = 0, by translation invariance (nothing
    /// depends on y), so these diagonal entries are its eigenvalues exactly; under VBLA the block
    /// is a Jordan block whose eigenvalues a general eigen-solver would split by √ε.
    pub lateral: [f64; 2],
    /// Largest entry of the blocks coupling (ẋ, h) and (ẏ, y), and |∂ẏ'/∂y|: zero by mirror and
    /// translation symmetry at heading 0 (the check that the sagittal pair and the lateral
    /// diagonal are the multipliers of the whole map).
    pub coupling: f64,
    /// ∂P/∂δ on z.
    pub amplitude_sensitivity: Vector4<f64>,
    /// ∂P/∂φ on z.
    pub steering_sensitivity: Vector4<f64>,
    /// ∂ψ'/∂φ, the heading change per stride per unit steering offset (rad/rad):
    /// (ẋ'·∂ẏ'/∂φ − ẏ'·∂ẋ'/∂φ)/(ẋ'² + ẏ'²) for ψ' = atan2(ẏ', ẋ').
    pub heading_steering_gain: f64,
    /// Apex-to-apex time of the stride (s).
    pub period: f64,
    /// Horizontal distance from apex to apex (m): under VBLA at heading 0, ∂y'/∂ẏ = this / ẋ (a
    /// heading error ẏ/ẋ carried over the stride).
    pub stride_length: f64,
}

fn flight_field(x: &Ext, g: f64) -> Ext {
    let mut f = Ext::zeros();
    f.fixed_rows_mut::<3>(P).copy_from(&x.fixed_rows::<3>(V));
    f[V + 2] = -g;
    f
}

fn flight_jacobian(tau: f64) -> Matrix<N> {
    let mut j = Matrix::<N>::identity();
    for i in 0..3 {
        j[(P + i, V + i)] = tau;
    }
    j
}

fn six(x: &Ext) -> Vector<6> {
    x.fixed_rows::<6>(0).into_owned()
}

fn foot(x: &Ext) -> Vec3 {
    x.fixed_rows::<3>(FOOT).into_owned()
}

/// The stance field about the foot carried in the state, with δ from the state.
struct ExtendedStance<'a> {
    params: &'a RunningParams,
}

impl ExtendedStance<'_> {
    fn params_at(&self, x: &Ext) -> RunningParams {
        RunningParams {
            amplitude: x[DELTA],
            ..*self.params
        }
    }
}

impl VectorField<N> for ExtendedStance<'_> {
    fn rhs(&self, t: f64, x: &Ext) -> Ext {
        let p = self.params_at(x);
        let f = SpatialStance::new(&p, foot(x)).rhs(t, &six(x));
        let mut out = Ext::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&f);
        out
    }
}

impl Linearization<N> for ExtendedStance<'_> {
    fn dfdx(&self, t: f64, x: &Ext) -> Matrix<N> {
        let p = self.params_at(x);
        let x6 = six(x);
        let j6 = SpatialStance::new(&p, foot(x)).dfdx(t, &x6);
        let mut j = Matrix::<N>::zeros();
        j.fixed_view_mut::<6, 6>(0, 0).copy_from(&j6);
        // The field depends on p − p_χ only.
        let da_dp = j6.fixed_view::<3, 3>(V, P).into_owned();
        j.fixed_view_mut::<3, 3>(V, FOOT).copy_from(&(-da_dp));
        // ∂a/∂δ = û·ω·ε·ṡ·∂h/∂δ with ∂h/∂δ = −2s⁴/δ³ (eq. 15 divided by m).
        let leg = SpatialLeg::new(&p, &foot(x), &x6);
        let s = leg.compression;
        let dfm = p.omega()
            * p.energy_regulation
            * leg.compression_rate
            * (-2.0 * s.powi(4) / x[DELTA].powi(3));
        j.fixed_view_mut::<3, 1>(V, DELTA)
            .copy_from(&(leg.direction * dfm));
        j
    }
}

/// Liftoff on the extended state: s = ℓ0 − ‖p − p_χ‖ from positive to non-positive.
struct ExtendedLiftoff(f64);

impl Guard<N> for ExtendedLiftoff {
    fn value(&self, _t: f64, x: &Ext) -> f64 {
        self.0 - (x.fixed_rows::<3>(P) - x.fixed_rows::<3>(FOOT)).norm()
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// The leg direction d̂ of `placement` at velocity `v`, its Jacobian ∂d̂/∂ṗ, and ∂d̂/∂φ: for
/// [`LegPlacement::Vbla`] the steering leans the leg by φ about the direction of travel (the
/// foot lands right of the path for φ > 0 and the body turns left), d̂ = F(û) of
/// [`leaned`](crate::model::running::spatial::leaned); for [`LegPlacement::FixedAttack`] φ is
/// its azimuth, ∂d̂/∂φ = ẑ × d̂.
pub fn placement_jacobian(
    params: &RunningParams,
    placement: &LegPlacement,
    v: &Vec3,
) -> (Vec3, Matrix3<f64>, Vec3) {
    let d = placement.direction(params, v);
    match *placement {
        LegPlacement::Vbla { steering } => {
            // û = 𝒪/‖𝒪‖ with 𝒪 = (1 − μ)·ṗ − μ·g·ẑ: ∂û/∂ṗ = (1 − μ)(I − ûûᵀ)/‖𝒪‖; then
            // d̂ = F(û) = (u_x − σ·u_y, u_y + σ·u_x, u_z·cos φ) with σ = u_z·sin φ/ρ,
            // ρ = ‖û_h‖, and ∂d̂/∂ṗ = (∂F/∂û)(∂û/∂ṗ).
            let o = vbla_orientation(params, v);
            let n = o.norm();
            let u = o / n;
            let du_dv = (Matrix3::identity() - u * u.transpose()) * ((1.0 - params.vbla_mu) / n);
            let rho = u.x.hypot(u.y);
            if rho == 0.0 {
                return (d, du_dv, Vec3::zeros());
            }
            let (s, c) = steering.sin_cos();
            let r3 = rho * rho * rho;
            let sz = s * u.z;
            #[rustfmt::skip]
            let df_du = Matrix3::new(
                1.0 + sz * u.x * u.y / r3, -sz * u.x * u.x / r3,       -s * u.y / rho,
                sz * u.y * u.y / r3,       1.0 - sz * u.x * u.y / r3,  s * u.x / rho,
                0.0,                       0.0,                        c,
            );
            let dd_dphi = Vec3::new(-c * u.z * u.y / rho, c * u.z * u.x / rho, -s * u.z);
            (d, df_du * du_dv, dd_dphi)
        }
        LegPlacement::FixedAttack { .. } => (d, Matrix3::zeros(), Vec3::new(-d.y, d.x, 0.0)),
    }
}

/// The Jacobian of the 3-D apex map at the apex `position` (z = apex height above the floor at
/// 0), `velocity` (ż = 0) under `placement`, by the variational equations and saltation
/// matrices; its multipliers and the sensitivities to δ and φ.
pub fn spatial_apex_stability(
    params: &RunningParams,
    placement: &LegPlacement,
    position: &Vec3,
    velocity: &Vec3,
    tol: Tolerance,
) -> Result<SpatialApexStability, AnalysisError> {
    let p = params.validated().map_err(SimError::from)?;
    let (g, l0) = (p.gravity, p.leg_length);
    let mut x_apex = Vector::<6>::zeros();
    x_apex.fixed_rows_mut::<3>(0).copy_from(position);
    x_apex
        .fixed_rows_mut::<2>(3)
        .copy_from(&velocity.fixed_rows::<2>(0));
    // Flight to touchdown.
    let arc = Ballistic3 {
        t0: 0.0,
        x0: x_apex,
        gravity: g,
    };
    let t_td = arc
        .touchdown_time(&p, placement, 0.0)
        .map_err(|_| SimError::NeverTouchesDown {
            t: 0.0,
            foot_height: f64::NAN,
        })?;
    let extend = |x6: &Vector<6>, foot: &Vec3| {
        let mut x = Ext::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(x6);
        x.fixed_rows_mut::<3>(FOOT).copy_from(foot);
        x[DELTA] = p.amplitude;
        x[PHI] = placement.steering();
        x
    };
    let x_td = extend(&arc.state_at(t_td), &Vec3::zeros());
    let v_td = Vec3::new(x_td[V], x_td[V + 1], x_td[V + 2]);
    let (d, dd_dv, dd_dphi) = placement_jacobian(&p, placement, &v_td);
    // Touchdown: h = p_z + ℓ0·d̂_z(ṗ, φ); reset p_χ = p + ℓ0·d̂(ṗ, φ).
    let mut h_td = SMatrix::<f64, 1, N>::zeros();
    h_td[P + 2] = 1.0;
    for k in 0..3 {
        h_td[V + k] = l0 * dd_dv[(2, k)];
    }
    h_td[PHI] = l0 * dd_dphi.z;
    let mut r_td = Matrix::<N>::identity();
    for i in 0..3 {
        r_td[(FOOT + i, FOOT + i)] = 0.0;
        r_td[(FOOT + i, P + i)] = 1.0;
        for k in 0..3 {
            r_td[(FOOT + i, V + k)] = l0 * dd_dv[(i, k)];
        }
        r_td[(FOOT + i, PHI)] = l0 * dd_dphi[i];
    }
    let foot_point = Vec3::new(x_td[P], x_td[P + 1], x_td[P + 2]) + d * l0;
    let x0_stance = extend(&six(&x_td), &foot_point);
    let stance = ExtendedStance { params: &p };
    let s_td = saltation_matrix(
        &r_td,
        &flight_field(&x_td, g),
        &stance.rhs(t_td, &x0_stance),
        &h_td,
    )
    .map_err(salt)?;
    // Stance with the variational equation, to liftoff.
    let mut ig = DormandPrince853::<M>::new(tol);
    let (t_lo, x_lo, phi_s) = flow_to_guard::<N, M, _, _, _>(
        &mut ig,
        &stance,
        &ExtendedLiftoff(l0),
        t_td,
        &x0_stance,
        100_000,
    )
    .map_err(salt)?;
    if x_lo[V + 2] <= 0.0 {
        return Err(SimError::NeverTouchesDown {
            t: t_lo,
            foot_height: f64::NAN,
        }
        .into());
    }
    // Liftoff: h = ℓ0 − ‖p − p_χ‖, ∂h/∂p = −û, ∂h/∂p_χ = û; no reset.
    let u = (x_lo.fixed_rows::<3>(P) - x_lo.fixed_rows::<3>(FOOT)).normalize();
    let mut h_lo = SMatrix::<f64, 1, N>::zeros();
    for i in 0..3 {
        h_lo[P + i] = -u[i];
        h_lo[FOOT + i] = u[i];
    }
    let s_lo = saltation_matrix(
        &Matrix::<N>::identity(),
        &stance.rhs(t_lo, &x_lo),
        &flight_field(&x_lo, g),
        &h_lo,
    )
    .map_err(salt)?;
    // Flight to the apex and the section ż = 0.
    let tau = x_lo[V + 2] / g;
    let phi_f2 = flight_jacobian(tau);
    let mut x_a = x_lo;
    for i in 0..3 {
        x_a[P + i] += x_lo[V + i] * tau;
    }
    x_a[P + 2] -= 0.5 * g * tau * tau;
    x_a[V + 2] = 0.0;
    let mut h_a = SMatrix::<f64, 1, N>::zeros();
    h_a[V + 2] = 1.0;
    let s_a = section_projection(&flight_field(&x_a, g), &h_a).map_err(salt)?;
    let phi = s_a * phi_f2 * s_lo * phi_s * s_td * flight_jacobian(t_td);
    // Rows and columns (x, y, z, ẋ, ẏ), then the columns δ and φ.
    let idx = [P, P + 1, P + 2, V, V + 1];
    let cols = [P, P + 1, P + 2, V, V + 1, DELTA, PHI];
    let full = SMatrix::<f64, 5, 7>::from_fn(|r, c| phi[(idx[r], cols[c])]);
    // z = (ẋ, h, ẏ, y) inside the full map's (x, y, z, ẋ, ẏ).
    let zi = [3, 2, 4, 1];
    let jacobian = Matrix4::from_fn(|r, c| full[(zi[r], zi[c])]);
    let amplitude_sensitivity = Vector4::from_fn(|r, _| full[(zi[r], 5)]);
    let steering_sensitivity = Vector4::from_fn(|r, _| full[(zi[r], 6)]);
    let sag = jacobian.fixed_view::<2, 2>(0, 0).into_owned();
    let lat = jacobian.fixed_view::<2, 2>(2, 2).into_owned();
    let coupling = jacobian
        .fixed_view::<2, 2>(0, 2)
        .abs()
        .max()
        .max(jacobian.fixed_view::<2, 2>(2, 0).abs().max())
        .max(lat[(0, 1)].abs());
    Ok(SpatialApexStability {
        full,
        jacobian,
        sagittal: eigenvalues_2x2(&sag),
        lateral: [lat[(0, 0)], lat[(1, 1)]],
        coupling,
        amplitude_sensitivity,
        steering_sensitivity,
        heading_steering_gain: (x_a[V] * full[(4, 6)] - x_a[V + 1] * full[(3, 6)])
            / (x_a[V] * x_a[V] + x_a[V + 1] * x_a[V + 1]),
        period: t_lo + tau,
        stride_length: (x_a.fixed_rows::<2>(P) - x_apex.fixed_rows::<2>(0)).norm(),
    })
}
