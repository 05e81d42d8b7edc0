//! Geyer, Seyfarth & Blickhan (2005), "Spring-mass running: simple approximate solution and
//! application to gait stability": the numbers of §4.3.2 (Fig. 4) and §4.4 (Fig. 5).
//!
//! Fig. 5 set-up: m = 80 kg, ℓ0 = 1 m, g = 9.81 m/s², start at the apex y0 = ℓ0 with speed
//! ẋ0 = 5 m/s, E_s = m/2·ẋ0² + m·g·ℓ0; stable = more than 24 successful steps.

mod common;
use common::assert_near;
use quartic_gait::analysis::slip::{
    ApexReturnMap, NumericalSlipMap, StepOutcome, compare_stance, count_steps, fixed_point,
    is_stable, stability_edge,
};
use quartic_gait::analysis::slip_approx::{
    ApproxSlipMap, a0_apex_height, a0_fixed_point, a0_min_energy, a0_stiffness,
};
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::slip::SlipParams;

const SPEED: f64 = 5.0;
const TOL: Tolerance = Tolerance::DEFAULT;

fn stable_k(k: f64, approx: bool) -> bool {
    is_stable(SlipParams::human(k, 60.0).unwrap(), SPEED, approx, TOL).unwrap()
}

fn stable_angle(deg: f64, approx: bool) -> bool {
    is_stable(
        SlipParams::human(11_000.0, deg).unwrap(),
        SPEED,
        approx,
        TOL,
    )
    .unwrap()
}

/// The edges of the stable stiffness interval around 11.5 kN/m at α0 = 60° [N/m]: marched on a
/// 50 N/m grid, then bisected to 2 N/m.
fn stiffness_range(approx: bool) -> (f64, f64) {
    let f = |k: f64| Ok(stable_k(k, approx));
    (
        stability_edge(f, 11_500.0, 9_000.0, 50.0, 2.0).unwrap(),
        stability_edge(f, 11_500.0, 14_000.0, 50.0, 2.0).unwrap(),
    )
}

/// The edges of the stable angle interval around 59.5° at k = 11 kN/m [deg]: marched on a
/// 0.05° grid, then bisected to 0.002°.
fn angle_range(approx: bool) -> (f64, f64) {
    let f = |a: f64| Ok(stable_angle(a, approx));
    (
        stability_edge(f, 59.5, 56.0, 0.05, 0.002).unwrap(),
        stability_edge(f, 59.5, 63.0, 0.05, 0.002).unwrap(),
    )
}

#[test]
fn fig5d_numerical_stiffness_range_is_10_5_to_12_5_kn_per_m() {
    let (lo, hi) = stiffness_range(false);
    assert_near("numerical k_min [kN/m]", lo / 1e3, 10.5, 0.15);
    assert_near("numerical k_max [kN/m]", hi / 1e3, 12.5, 0.15);
}

#[test]
fn fig5a_approximate_stiffness_range_is_10_6_to_12_2_kn_per_m() {
    let (lo, hi) = stiffness_range(true);
    assert_near("approximate k_min [kN/m]", lo / 1e3, 10.6, 0.15);
    assert_near("approximate k_max [kN/m]", hi / 1e3, 12.2, 0.15);
}

#[test]
fn fig5e_numerical_angle_range_is_58_0_to_60_7_degrees() {
    let (lo, hi) = angle_range(false);
    assert_near("numerical α0_min [deg]", lo, 58.0, 0.25);
    assert_near("numerical α0_max [deg]", hi, 60.7, 0.25);
}

#[test]
fn fig5b_approximate_angle_range_is_58_6_to_60_3_degrees() {
    let (lo, hi) = angle_range(true);
    assert_near("approximate α0_min [deg]", lo, 58.6, 0.25);
    assert_near("approximate α0_max [deg]", hi, 60.3, 0.25);
}

#[test]
fn stable_runs_stay_stable_for_many_more_steps() {
    // Inside both ranges the apex converges: 200 steps, not just 25.
    let p = SlipParams::human(11_500.0, 60.0).unwrap();
    let num = NumericalSlipMap::from_apex(p, 1.0, SPEED, TOL).unwrap();
    let app = ApproxSlipMap::from_apex(p, 1.0, SPEED).unwrap();
    assert_eq!(count_steps(&num, 1.0, 200, &mut |_| {}).unwrap().steps, 200);
    assert_eq!(count_steps(&app, 1.0, 200, &mut |_| {}).unwrap().steps, 200);
}

#[test]
fn s4_4_stance_approximation_within_1_percent_compression_and_0_6_degrees() {
    // The steady state (fixed point of the numerical map) at k = 11 kN/m, α0 = 60°, with the
    // energy of ẋ0 = 5 m/s at y0 = ℓ0.
    let p = SlipParams::human(11_000.0, 60.0).unwrap();
    let map = NumericalSlipMap::from_apex(p, 1.0, SPEED, TOL).unwrap();
    let mut last = 1.0;
    count_steps(&map, 1.0, 60, &mut |y| last = y).unwrap();
    let y_star = fixed_point(&map, last).unwrap();
    let StepOutcome::Apex(back) = map.step(y_star).unwrap() else {
        panic!("fixed point fails")
    };
    assert!((back - y_star).abs() < 1e-10);
    let c = compare_stance(p, map.energy(), y_star, TOL, 2000).unwrap();
    let (n, a) = (c.numerical, c.approximate);
    eprintln!(
        "steady state y* = {y_star:.5} m; Δℓ_max: numerical {:.5} m, approximate {:.5} m \
         (relative error {:.3} %); Δφ: numerical {:.3}°, approximate {:.3}° (error {:.3}°); \
         t_c: numerical {:.5} s, approximate {:.5} s; max |Δr|(t) = {:.5} ℓ0, max |Δφ|(t) = {:.3}°",
        n.max_compression,
        a.max_compression,
        100.0 * (a.max_compression / n.max_compression - 1.0),
        n.swept_angle.to_degrees(),
        a.swept_angle.to_degrees(),
        (a.swept_angle - n.swept_angle).to_degrees(),
        n.contact_time,
        a.contact_time,
        c.max_radial_error / p.leg_length,
        c.max_angle_error.to_degrees()
    );
    // The paper: "a maximum spring compression of 20 %" (ρ = −0.2; 18.6 % here, so the printed
    // figure is rounded) and |Δφ| = 60° (exactly 2α0 − π at a fixed point, §4.3).
    assert!((n.max_compression / p.leg_length - 0.20).abs() < 0.015);
    assert!((n.swept_angle.to_degrees() + 60.0).abs() < 1e-6);
    // "better than 1 % in spring compression", compression in units of ℓ0 as the paper counts
    // it (ρ): the largest compression and the whole radial trajectory r(t) within 0.01·ℓ0.
    // (Relative to Δℓ_max itself the largest compression is 1.6 % off.)
    assert!((a.max_compression - n.max_compression).abs() / p.leg_length < 0.01);
    assert!(c.max_radial_error / p.leg_length < 0.01);
    // "and 0.6° for the angle swept during stance" (the trajectory φ(t) is within 0.61°).
    assert!((a.swept_angle - n.swept_angle).abs().to_degrees() < 0.6);
}

#[test]
fn fig4_a0_example_k_10_8_and_fixed_point_0_872() {
    let alpha0 = 60f64.to_radians();
    let e = 1.61;
    let fp = a0_fixed_point(alpha0, e).unwrap();
    eprintln!(
        "Fig. 4: k̃ = {:.4} (paper 10.8), y* = {:.4} ℓ0 (paper 0.872), Ẽs_min = {:.4}, k̃_min = {:.3}",
        fp.k_tilde, fp.apex_height, fp.min_energy, fp.min_k_tilde
    );
    // Printed to three digits: within half a unit of the last digit.
    assert!((fp.k_tilde - 10.8).abs() <= 0.05, "k̃ = {}", fp.k_tilde);
    assert!(
        (fp.apex_height - 0.872).abs() <= 0.0005,
        "y* = {}",
        fp.apex_height
    );
    assert!(e > a0_min_energy(alpha0).unwrap());

    // The point is a fixed point of the approximate map (eq. 26) at that stiffness, and a stable
    // one: the paper chose Ẽs so that ∂y* = 0 (to the printed k̃ = 10.8; eq. 33 gives 10.82).
    let k = SlipParams::stiffness_from_dimensionless(fp.k_tilde, 80.0, 1.0, 9.81);
    let p = SlipParams::human(k, 60.0).unwrap();
    let map = ApproxSlipMap::new(p, e * 80.0 * 9.81).unwrap();
    let y = fp.apex_height;
    let next = |y: f64| match map.next_apex(y) {
        StepOutcome::Apex(v) => v,
        StepOutcome::Failed(f) => panic!("{f}"),
    };
    assert!((next(y) - y).abs() < 1e-12);
    let h = 1e-6;
    let slope = (next(y + h) - next(y - h)) / (2.0 * h);
    eprintln!("Fig. 4: slope ∂y* of eq. (26) at the fixed point = {slope:.4}");
    assert!(slope.abs() < 0.2, "slope {slope}");
    // Neighbouring apexes are attracted "within a few steps".
    let mut z = y + 0.01;
    for _ in 0..5 {
        z = next(z);
    }
    assert!((z - y).abs() < 1e-4, "{z}");
}

#[test]
fn eq33_and_eq30_reject_energies_below_eq32() {
    let a = 60f64.to_radians();
    let min = a0_min_energy(a).unwrap();
    assert!(a0_stiffness(a, min - 1e-3).is_err());
    assert!(a0_apex_height(a, min - 1e-3).is_err());
    // At Ẽs_min the apex is the landing height (§4.3.1).
    assert!((a0_apex_height(a, min).unwrap() - a.sin()).abs() < 1e-12);
}
