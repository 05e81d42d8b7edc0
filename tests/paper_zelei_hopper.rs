//! Zelei & Insperger, two-mass hopper with inelastic impact: the periodic orbit of §4.1, M of
//! eq. (27), Φ(t_G2F) of eq. (28), μ of eq. (29) and ν of eq. (30); both Jacobians against central
//! finite differences of the full-period map; bad input.
//!
//! Tolerances: the paper prints M to 2–3 significant digits, apparently truncated (0.0024 for
//! 0.00242…), so M is checked within 1 %; Φ(t_G2F) is printed to 3–4 significant digits and is
//! checked to half a unit of its last printed digit; μ₁ = ν₂ = 0.4714 to half a unit of the
//! fourth decimal. The multipliers ν₁ = 1 (flow direction) and ν₃ = ν₄ = 0 (the impact removes
//! the foot's two perturbation directions, so rank Φ̃ = 2) are structural: with the integration
//! tolerance 1e-12 they come out within ~1e-13, and are checked within 1e-9.

mod common;

use common::assert_rel;
use nalgebra::{Matrix2, Vector2};
use quartic_gait::analysis::hopper::{
    HopperError, HopperOrbit, Transition, flight_jacobian, flow_map, liftoff_state, period,
    periodic_orbit, return_map,
};
use quartic_gait::analysis::saltation::{jacobian_fd, section_projection};
use quartic_gait::model::ModelError;
use quartic_gait::model::VectorField;
use quartic_gait::model::two_mass_hopper::{HopperState, TwoMassHopper};

fn orbit() -> HopperOrbit {
    periodic_orbit(&TwoMassHopper::PAPER, None).expect("the paper's orbit")
}

/// Checks a printed number to half a unit of its last printed digit.
#[track_caller]
fn assert_printed(what: &str, got: f64, printed: &str) {
    let paper: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    let half_ulp = 0.5 * 10f64.powi(-(decimals as i32));
    assert!(
        (got - paper).abs() <= half_ulp * (1.0 + 1e-9),
        "{what}: got {got}, paper {printed} (±{half_ulp:e})"
    );
}

#[test]
fn fixed_point_is_periodic_and_lifts_off_at_zero_contact_force() {
    let o = orbit();
    assert!(o.residual < 1e-10, "residual {}", o.residual);
    let u = o.fixed_point;
    // On the liftoff line of eq. (9) and a hop: the body moves up, the foot leaves the ground.
    let p = TwoMassHopper::PAPER;
    assert!(p.contact_force(&liftoff_state(&u)).abs() < 1e-6);
    assert!(u[1] > 0.0);
    // Touchdown before liftoff, foot moving down at the impact.
    let per = &o.period;
    assert!(0.0 < per.touchdown_time && per.touchdown_time < per.period);
    assert!(per.touchdown_state[3] < 0.0);
    assert!(per.touchdown_state[1].abs() < 1e-9);
    // The hybrid flow over one period returns to u₀.
    let back = return_map(&p, &u).unwrap();
    assert!((back - u).norm() < 1e-9, "{back} vs {u}");
    println!(
        "u0* = ({:.6} m, {:.6} m/s), T = {:.6} s, t_F2G = {:.6} s, {} Newton iterations",
        u[0], u[1], per.period, per.touchdown_time, o.newton_iterations
    );
}

#[test]
fn m_of_eq_27_and_mu_of_eq_29() {
    let o = orbit();
    let m = o.return_map_jacobian;
    println!("M = {m}");
    assert_rel("M11", m[(0, 0)], 0.0175, 0.01);
    assert_rel("M12", m[(0, 1)], 0.0024, 0.01);
    assert_rel("M21", m[(1, 0)], 3.28, 0.01);
    assert_rel("M22", m[(1, 1)], 0.453, 0.01);
    // M = J + I (eq. 20).
    assert!((o.newton_jacobian + Matrix2::identity() - m).norm() < 1e-14);
    // μ = [0.4714, 0] (eq. 29).
    assert_printed("μ1", o.multipliers[0].re, "0.4714");
    assert_eq!(o.multipliers[0].im, 0.0);
    assert!(
        o.multipliers[1].modulus() < 1e-9,
        "μ2 = {:?}",
        o.multipliers[1]
    );
    assert!(o.is_stable());
}

#[test]
fn floquet_multipliers_of_eq_30() {
    let o = orbit();
    let nu = o.monodromy_multipliers;
    println!("ν = {nu:?}");
    assert!(
        (nu[0].re - 1.0).abs() < 1e-9 && nu[0].im.abs() < 1e-9,
        "ν1 = {:?}",
        nu[0]
    );
    assert_printed("ν2", nu[1].re, "0.4714");
    assert!(nu[1].im.abs() < 1e-9);
    assert!(
        nu[2].modulus() < 1e-9 && nu[3].modulus() < 1e-9,
        "ν3,4 = {nu:?}"
    );
    // The relevant multiplier of Φ̃ is the one of M (μ₁ = ν₂, §4.1).
    assert!((nu[1].re - o.multipliers[0].re).abs() < 1e-10);
    // ν₁ = 1 has the eigenvector f_F(x₀): Φ̃ f_F(x₀) = f_F(x₀).
    let p = TwoMassHopper::PAPER;
    let x0 = liftoff_state(&o.fixed_point);
    let f0 = p.flight().rhs(0.0, &x0);
    assert!((o.period.monodromy * f0 - f0).norm() < 1e-8 * f0.norm());
}

#[test]
fn monodromy_of_eq_28() {
    let o = orbit();
    let phi = o.period.monodromy;
    println!("Φ(t_G2F) = {phi}");
    let paper = [
        ["-0.729", "-0.134", "-0.248", "-0.0634"],
        ["0", "0", "0", "0"],
        ["11.41", "4.19", "3.18", "0.803"],
        ["-11.45", "-2.27", "-3.84", "-0.980"],
    ];
    for (i, row) in paper.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert_printed(&format!("Φ[{}][{}]", i + 1, j + 1), phi[(i, j)], v);
        }
    }
    // The foot's height row is exactly zero: the ground phase pins z₂.
    assert!(phi.row(1).norm() == 0.0);
}

#[test]
fn m_against_finite_differences_of_the_return_map() {
    let o = orbit();
    let p = TwoMassHopper::PAPER;
    let fd = jacobian_fd(|u: &Vector2<f64>| return_map(&p, u), &o.fixed_point, 1e-6).unwrap();
    println!("M = {}\nFD = {fd}", o.return_map_jacobian);
    let err = (o.return_map_jacobian - fd).norm() / fd.norm();
    assert!(err < 1e-6, "relative error {err:e}");
    // Also away from the orbit (the variational equations hold at any u₀).
    let u = o.fixed_point + Vector2::new(0.003, -0.05);
    let v = period(&p, &u).unwrap().return_map_jacobian;
    let fd = jacobian_fd(|u: &Vector2<f64>| return_map(&p, u), &u, 1e-6).unwrap();
    assert!((v - fd).norm() / fd.norm() < 1e-6, "{v} vs {fd}");
}

#[test]
fn monodromy_against_finite_differences_of_the_full_period_flow() {
    // Φ̃(t_G2F) is the Jacobian of the discontinuous solution φ(x₀, t) at t = t_G2F (eq. 24).
    // Exactly at t_G2F that map has a kink (perturbed orbits lift off on either side of it),
    // so compare slightly later, where every perturbed orbit has lifted off:
    // ∂φ(x₀, T + τ)/∂x₀ = Φ_F(τ) Φ̃(T).
    let o = orbit();
    let p = TwoMassHopper::PAPER;
    let x0 = liftoff_state(&o.fixed_point);
    let tau = 5e-3;
    let t_end = o.period.period + tau;
    let fd = jacobian_fd(|x: &HopperState| flow_map(&p, x, t_end, 2), &x0, 1e-7).unwrap();
    let var = flight_jacobian(&p, &o.period.liftoff_state, tau).unwrap() * o.period.monodromy;
    println!("Φ_F(τ)Φ̃ = {var}\nFD = {fd}");
    let err = (var - fd).norm() / fd.norm();
    assert!(err < 1e-5, "relative error {err:e}");
}

#[test]
fn m_is_the_monodromy_projected_on_the_liftoff_section() {
    let o = orbit();
    let p = TwoMassHopper::PAPER;
    let x = o.period.liftoff_state;
    let s = section_projection(&p.flight().rhs(0.0, &x), &p.contact_force_gradient()).unwrap()
        * o.period.monodromy;
    let m = Matrix2::new(s[(0, 0)], s[(0, 2)], s[(2, 0)], s[(2, 2)]);
    assert!((m - o.return_map_jacobian).norm() < 1e-10, "{m}");
    // And eq. (23) is the product of its factors.
    let per = &o.period;
    let prod =
        per.liftoff_saltation * per.ground_jacobian * per.touchdown_saltation * per.flight_jacobian;
    assert!((prod - per.monodromy).norm() < 1e-12);
}

fn with(f: impl FnOnce(&mut TwoMassHopper)) -> TwoMassHopper {
    let mut p = TwoMassHopper::PAPER;
    f(&mut p);
    p
}

#[test]
fn bad_parameters_are_typed_errors_naming_the_parameter() {
    let cases: [(TwoMassHopper, &str); 12] = [
        (with(|p| p.mass = 0.0), "mass"),
        (with(|p| p.mass = -75.0), "mass"),
        (with(|p| p.mass = f64::NAN), "mass"),
        (with(|p| p.stiffness = 0.0), "stiffness"),
        (with(|p| p.stiffness = -1.0), "stiffness"),
        (with(|p| p.mass_ratio = 0.0), "mass_ratio"),
        (with(|p| p.mass_ratio = 1.0), "mass_ratio"),
        (with(|p| p.mass_ratio = 1.3), "mass_ratio"),
        (with(|p| p.damping_flight = f64::NAN), "damping_flight"),
        (with(|p| p.damping_ground = f64::INFINITY), "damping_ground"),
        (with(|p| p.leg_length = 0.0), "leg_length"),
        (with(|p| p.gravity = f64::NAN), "gravity"),
    ];
    for (p, name) in cases {
        match periodic_orbit(&p, None) {
            Err(HopperError::InvalidParameter(ModelError::InvalidParameter {
                name: n, ..
            })) => {
                assert_eq!(n, name)
            }
            other => panic!("{name}: {other:?}"),
        }
    }
    let e = periodic_orbit(&with(|p| p.mass_ratio = 1.3), None).unwrap_err();
    assert!(e.to_string().contains("mass_ratio"), "{e}");
}

#[test]
fn no_periodic_orbit_is_a_typed_error() {
    // Positive ground damping: no energy is injected, the body comes to rest on the spring and
    // the foot never lifts off again.
    let e = periodic_orbit(&with(|p| p.damping_ground = 80.0), None).unwrap_err();
    println!("{e}");
    assert!(
        matches!(
            e,
            HopperError::NoTransition {
                transition: Transition::Liftoff,
                ..
            }
        ),
        "{e:?}"
    );
    // μ = 0.9 with d_G = −80: every hop is higher than the last (no bounded orbit from the start).
    let e = periodic_orbit(&with(|p| p.mass_ratio = 0.9), None).unwrap_err();
    println!("{e}");
    assert!(
        matches!(
            e,
            HopperError::NoPeriodicOrbit { .. } | HopperError::Integrate(_)
        ),
        "{e:?}"
    );
}

#[test]
fn non_finite_start_is_a_typed_error() {
    let p = TwoMassHopper::PAPER;
    assert!(matches!(
        period(&p, &Vector2::new(f64::NAN, 1.0)),
        Err(HopperError::InvalidParameter(ModelError::InvalidState(_)))
    ));
    // A start from which the foot is pushed into the ground is not a hop.
    assert!(matches!(
        period(&p, &Vector2::new(1.0, -1.0)),
        Err(HopperError::NotHopping { .. })
    ));
}

#[test]
fn newton_converges_quadratically_near_the_orbit() {
    let u = orbit().fixed_point;
    let o = periodic_orbit(&TwoMassHopper::PAPER, Some(u + Vector2::new(1e-3, 0.05))).unwrap();
    assert!((o.fixed_point - u).norm() < 1e-10);
    assert!(
        o.newton_iterations <= 5,
        "{} iterations",
        o.newton_iterations
    );
}
