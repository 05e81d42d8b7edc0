//! Floquet multipliers of the running model's apex return map P: (ẋ, h) → (ẋ', h'), from the
//! variational equations along the stride and the saltation matrices of its events (Zelei &
//! Insperger, eqs. 22–26), composed as in eq. (23).
//!
//! The stride apex → touchdown → liftoff → apex: ballistic flight (Φ in closed form); touchdown
//! saltation with the foot-placement reset (the stance is written about the foot, q = p − p_χ,
//! p_χ = p + ℓ0·𝒪̂ of eq. 13, so the reset carries the Jacobian of the VBLA direction); stance
//! with Φ̇ = f_x Φ; liftoff saltation (no reset); flight; projection on the apex section ẏ = 0.

use super::AnalysisError;
use super::saltation::{SaltationError, flow_to_guard, saltation_matrix, section_projection};
use crate::integrate::{DormandPrince853, Tolerance};
use crate::math::{Matrix, Vec2, Vector};
use crate::model::running::{Ballistic, LegKinematics, RunningParams, Stance};
use crate::model::{CrossingDirection, Guard, Linearization, VectorField};
use crate::sim::SimError;
use nalgebra::{Matrix2, SMatrix};

/// A Floquet multiplier (an eigenvalue of the return-map Jacobian), possibly complex.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// |λ|.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// Linear stability of the apex map at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApexStability {
    /// DP, the 2 × 2 Jacobian of the apex map on (ẋ, apex height).
    pub jacobian: Matrix2<f64>,
    /// Its eigenvalues, largest modulus first.
    pub multipliers: [Multiplier; 2],
    /// ∂P/∂δ: how the next apex (ẋ', h') moves with the amplitude δ.
    pub amplitude_sensitivity: nalgebra::Vector2<f64>,
}

/// Imaginary parts below this times ‖M‖ are roundoff: a double real eigenvalue is perturbed by
/// up to about √ε·‖M‖ ≈ 1.5e-8·‖M‖, in general, and a complex pair that close to the real axis
/// cannot be told from a real pair in floating point.
pub(crate) const REAL_PAIR_TOLERANCE: f64 = 1e-8;

/// The eigenvalues of a 2 × 2 matrix, largest modulus first; a pair whose imaginary parts are
/// within 1e-8·‖M‖ (`REAL_PAIR_TOLERANCE`) of zero is reported as a double real eigenvalue.
pub fn eigenvalues_2x2(m: &Matrix2<f64>) -> [Multiplier; 2] {
    let tr = m.trace();
    let det = m.determinant();
    let mut disc = 0.25 * tr * tr - det;
    let split = REAL_PAIR_TOLERANCE * m.norm().max(1.0);
    if disc < 0.0 && -disc <= split * split {
        disc = 0.0;
    }
    let mut ev = if disc >= 0.0 {
        let r = disc.sqrt();
        [
            Multiplier {
                re: 0.5 * tr + r,
                im: 0.0,
            },
            Multiplier {
                re: 0.5 * tr - r,
                im: 0.0,
            },
        ]
    } else {
        let i = (-disc).sqrt();
        [
            Multiplier {
                re: 0.5 * tr,
                im: i,
            },
            Multiplier {
                re: 0.5 * tr,
                im: -i,
            },
        ]
    };
    if ev[1].modulus() > ev[0].modulus() {
        ev.swap(0, 1);
    }
    ev
}

/// The state extended by the amplitude δ (δ̇ = 0), so that the variational equation also
/// carries ∂x/∂δ: x = (x, ẋ, y, ẏ, δ).
type Ext = Vector<5>;

fn flight_field(x: &Ext, g: f64) -> Ext {
    Ext::new(x[1], 0.0, x[3], -g, 0.0)
}

fn flight_jacobian(tau: f64) -> Matrix<5> {
    let mut j = Matrix::<5>::identity();
    j[(0, 1)] = tau;
    j[(2, 3)] = tau;
    j
}

fn extend(x: &Vector<4>, delta: f64) -> Ext {
    Ext::new(x[0], x[1], x[2], x[3], delta)
}

/// The stance field about the foot at the origin with δ taken from the state.
struct StanceWithAmplitude<'a> {
    params: &'a RunningParams,
}

impl StanceWithAmplitude<'_> {
    fn stance(&self, delta: f64) -> (RunningParams, Vec2) {
        (
            RunningParams {
                amplitude: delta,
                ..*self.params
            },
            Vec2::zeros(),
        )
    }
}

impl VectorField<5> for StanceWithAmplitude<'_> {
    fn rhs(&self, t: f64, x: &Ext) -> Ext {
        let (p, foot) = self.stance(x[4]);
        let f = Stance::new(&p, foot).rhs(t, &x.fixed_rows::<4>(0).into_owned());
        Ext::new(f[0], f[1], f[2], f[3], 0.0)
    }
}

impl Linearization<5> for StanceWithAmplitude<'_> {
    fn dfdx(&self, t: f64, x: &Ext) -> Matrix<5> {
        let (p, foot) = self.stance(x[4]);
        let x4 = x.fixed_rows::<4>(0).into_owned();
        let j4 = Stance::new(&p, foot).dfdx(t, &x4);
        let mut j = Matrix::<5>::zeros();
        j.fixed_view_mut::<4, 4>(0, 0).copy_from(&j4);
        // ∂a/∂δ = û·ω·ε·ṡ·∂h/∂δ with ∂h/∂δ = −2s⁴/δ³ (eq. 15 divided by m).
        let leg = LegKinematics::new(&p, &foot, &x4);
        let s = leg.compression;
        let dfm = p.omega()
            * p.energy_regulation
            * leg.compression_rate
            * (-2.0 * s.powi(4) / x[4].powi(3));
        j[(1, 4)] = leg.direction.x * dfm;
        j[(3, 4)] = leg.direction.y * dfm;
        j
    }
}

/// Liftoff on the extended state: s = ℓ0 − ‖q‖ from positive to non-positive.
struct ExtLiftoff(f64);

impl Guard<5> for ExtLiftoff {
    fn value(&self, _t: f64, x: &Ext) -> f64 {
        self.0 - x[0].hypot(x[2])
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// ∂𝒪̂/∂v of the VBLA direction (eq. 13): (1 − μ)(I − 𝒪̂𝒪̂ᵀ)/‖𝒪‖.
fn vbla_direction_jacobian(p: &RunningParams, v: Vec2) -> (Vec2, Matrix2<f64>) {
    let o = Vec2::new(
        (1.0 - p.vbla_mu) * v.x,
        (1.0 - p.vbla_mu) * v.y - p.vbla_mu * p.gravity,
    );
    let n = o.norm();
    let u = o / n;
    (
        u,
        (Matrix2::identity() - u * u.transpose()) * ((1.0 - p.vbla_mu) / n),
    )
}

/// A saltation failure as an analysis error (an integration failure is the simulator's).
pub(crate) fn salt(e: SaltationError) -> AnalysisError {
    match e {
        SaltationError::Integrate(i) => AnalysisError::Sim(SimError::Integrate(i)),
        other => AnalysisError::Saltation(other),
    }
}

/// The apex-map Jacobian DP at the apex (ẋ = `speed`, height `height` above the floor) by the
/// variational equations and saltation matrices, its Floquet multipliers, and ∂P/∂δ.
pub fn apex_stability(
    params: &RunningParams,
    speed: f64,
    height: f64,
    tol: Tolerance,
) -> Result<ApexStability, AnalysisError> {
    let p = params.validated().map_err(SimError::from)?;
    let (g, l0, delta) = (p.gravity, p.leg_length, p.amplitude);
    let x_apex = Vector::<4>::new(0.0, speed, height, 0.0);
    // Flight to touchdown.
    let arc = Ballistic {
        t0: 0.0,
        x0: x_apex,
        gravity: g,
    };
    let t_td = arc
        .touchdown_time(&p, 0.0)
        .map_err(|_| SimError::NeverTouchesDown {
            t: 0.0,
            foot_height: f64::NAN,
        })?;
    let x_td = extend(&arc.state_at(t_td), delta);
    let phi_f1 = flight_jacobian(t_td);
    // Touchdown: guard h = y + ℓ0·𝒪̂_y(v) (floor 0); reset to stance coordinates
    // q = (−ℓ0·𝒪̂_x(v), y), velocities and δ unchanged.
    let (u, du) = vbla_direction_jacobian(&p, Vec2::new(x_td[1], x_td[3]));
    let h_td = SMatrix::<f64, 1, 5>::new(0.0, l0 * du[(1, 0)], 1.0, l0 * du[(1, 1)], 0.0);
    let mut r_td = Matrix::<5>::identity();
    r_td[(0, 0)] = 0.0;
    r_td[(0, 1)] = -l0 * du[(0, 0)];
    r_td[(0, 3)] = -l0 * du[(0, 1)];
    let q0 = Ext::new(-l0 * u.x, x_td[1], x_td[2], x_td[3], delta);
    let stance = StanceWithAmplitude { params: &p };
    let s_td = saltation_matrix(
        &r_td,
        &flight_field(&x_td, g),
        &stance.rhs(t_td, &q0),
        &h_td,
    )
    .map_err(salt)?;
    // Stance with the variational equation, to liftoff.
    let mut ig = DormandPrince853::<30>::new(tol);
    let (t_lo, q_lo, phi_s) =
        flow_to_guard::<5, 30, _, _, _>(&mut ig, &stance, &ExtLiftoff(l0), t_td, &q0, 100_000)
            .map_err(salt)?;
    if q_lo[3] <= 0.0 {
        return Err(SimError::NeverTouchesDown {
            t: t_lo,
            foot_height: f64::NAN,
        }
        .into());
    }
    // Liftoff: guard h = s = ℓ0 − ‖q‖, no reset (back to world coordinates by a translation).
    let ql = Vec2::new(q_lo[0], q_lo[2]);
    let uq = ql / ql.norm();
    let h_lo = SMatrix::<f64, 1, 5>::new(-uq.x, 0.0, -uq.y, 0.0, 0.0);
    let s_lo = saltation_matrix(
        &Matrix::<5>::identity(),
        &stance.rhs(t_lo, &q_lo),
        &flight_field(&q_lo, g),
        &h_lo,
    )
    .map_err(salt)?;
    // Flight to the apex and the section ẏ = 0.
    let tau = q_lo[3] / g;
    let phi_f2 = flight_jacobian(tau);
    let x_a = extend(
        &Ballistic {
            t0: 0.0,
            x0: q_lo.fixed_rows::<4>(0).into_owned(),
            gravity: g,
        }
        .state_at(tau),
        delta,
    );
    let s_a = section_projection(
        &flight_field(&x_a, g),
        &SMatrix::<f64, 1, 5>::new(0.0, 0.0, 0.0, 1.0, 0.0),
    )
    .map_err(salt)?;
    let phi = s_a * phi_f2 * s_lo * phi_s * s_td * phi_f1;
    // Restrict to z = (ẋ, y): components 1 and 2; δ is component 4.
    let jacobian = Matrix2::new(phi[(1, 1)], phi[(1, 2)], phi[(2, 1)], phi[(2, 2)]);
    let amplitude_sensitivity = nalgebra::Vector2::new(phi[(1, 4)], phi[(2, 4)]);
    Ok(ApexStability {
        jacobian,
        multipliers: eigenvalues_2x2(&jacobian),
        amplitude_sensitivity,
    })
}

/// The sensitivity of the fixed point z* = (ẋ*, h*) to δ: dz*/dδ = (I − DP)⁻¹·∂P/∂δ.
pub fn fixed_point_amplitude_sensitivity(
    st: &ApexStability,
) -> Result<nalgebra::Vector2<f64>, AnalysisError> {
    (Matrix2::identity() - st.jacobian)
        .lu()
        .solve(&st.amplitude_sensitivity)
        .ok_or(AnalysisError::SingularJacobian {
            speed: f64::NAN,
            height: f64::NAN,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_double_real_eigenvalue_split_by_roundoff_is_reported_real() {
        // Q·J·Q⁻¹ for the Jordan block J = [[0.4, 1], [0, 0.4]] and a few rotations Q: the
        // discriminant comes out at roundoff level, of either sign.
        for k in 1..=12 {
            let th = 0.37 * k as f64;
            let q = Matrix2::new(th.cos(), -th.sin(), th.sin(), th.cos());
            let m = q * Matrix2::new(0.4, 1.0, 0.0, 0.4) * q.transpose();
            for ev in eigenvalues_2x2(&m) {
                assert_eq!(ev.im, 0.0, "rotation {th}: {ev:?}");
                assert!((ev.re - 0.4).abs() < 1e-7, "rotation {th}: {ev:?}");
            }
        }
    }

    #[test]
    fn a_genuine_complex_pair_is_kept() {
        // A rotation by 0.3 rad scaled by 0.9: multipliers 0.9·e^{±0.3i}.
        let (c, s) = (0.9 * 0.3f64.cos(), 0.9 * 0.3f64.sin());
        let ev = eigenvalues_2x2(&Matrix2::new(c, -s, s, c));
        assert!((ev[0].re - c).abs() < 1e-14 && (ev[0].im.abs() - s).abs() < 1e-14);
        assert_eq!(ev[0].im, -ev[1].im);
        assert!((ev[0].modulus() - 0.9).abs() < 1e-14);
        // A pair above the roundoff rule stays complex: im = 1e-6 with ‖M‖ ≈ 0.7 (the closed form
        // loses digits to the cancellation in tr²/4 − det: about ε·0.25/(2·1e-6) ≈ 1e-11).
        let ev = eigenvalues_2x2(&Matrix2::new(0.5, -1e-6, 1e-6, 0.5));
        assert!((ev[0].im.abs() - 1e-6).abs() < 1e-10, "{ev:?}");
    }
}
