//! The one-dimensional models: eq. (2) tends to amplitude √2·δ and period 2π as ε → 0 and stays
//! inside the bounds of Corollary 1; eq. (3) tends to the amplitude of eq. (9); the hop in place,
//! eq. (12), flies exactly when α < A(α, δ).

use quartic_gait::analysis::oscillation::limit_cycle;
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vector;
use quartic_gait::model::closed_form::{
    corollary1_inner_radius, corollary1_outer_strip, has_flight, linearized_amplitude,
};
use quartic_gait::model::hop::{HopInPlace, HopPhase};
use quartic_gait::model::oscillator::QuarticOscillator;
use quartic_gait::sim::hop::HopSim;

#[test]
fn quartic_oscillator_tends_to_sqrt2_delta_and_2pi() {
    let delta = 0.5;
    let mut errors = Vec::new();
    for eps in [0.5, 0.1, 0.02] {
        let osc = QuarticOscillator::new(eps, delta).unwrap();
        let o = limit_cycle(&osc, Vector::<2>::new(0.7, 0.0), 1e-10, 20_000).unwrap();
        let amp_err = (o.amplitude / (2f64.sqrt() * delta) - 1.0).abs();
        let per_err = (o.period / std::f64::consts::TAU - 1.0).abs();
        errors.push((eps, amp_err, per_err));
    }
    // The error shrinks with ε and is small at ε = 0.02 (first-order averaging: O(ε)).
    for w in errors.windows(2) {
        assert!(w[1].1 < w[0].1 && w[1].2 <= w[0].2 + 1e-12, "{errors:?}");
    }
    let (_, amp, per) = errors[2];
    assert!(amp < 2e-3 && per < 2e-3, "{errors:?}");
}

#[test]
fn quartic_oscillator_stays_inside_corollary1_bounds() {
    for (eps, delta) in [(3.0, 0.5), (0.5, 0.5), (1.0, 1.0), (10.0, 0.2)] {
        let osc = QuarticOscillator::new(eps, delta).unwrap();
        let o = limit_cycle(&osc, Vector::<2>::new(delta, 0.0), 1e-11, 20_000).unwrap();
        assert!(
            o.min_radius > corollary1_inner_radius(delta),
            "ε={eps}: {o:?}"
        );
        assert!(o.x_max < corollary1_outer_strip(delta), "ε={eps}: {o:?}");
        assert!(-o.x_min < corollary1_outer_strip(delta), "ε={eps}: {o:?}");
    }
}

#[test]
fn accelerated_oscillator_tends_to_eq9() {
    for (delta, alpha) in [(0.5, 0.1), (0.5, 0.3), (0.1219, 0.0551)] {
        let a = linearized_amplitude(alpha, delta);
        let osc = QuarticOscillator::accelerated(0.01, delta, alpha).unwrap();
        let o = limit_cycle(&osc, Vector::<2>::new(alpha + a, 0.0), 1e-12, 20_000).unwrap();
        assert!(
            (o.amplitude / a - 1.0).abs() < 2e-3,
            "δ={delta} α={alpha}: {} vs eq. (9) {a}",
            o.amplitude
        );
        // Centred on α: x = α + A cos τ.
        assert!((0.5 * (o.x_max + o.x_min) - alpha).abs() < 2e-3 * a);
    }
}

/// Runs the hop for `t_end` seconds and reports whether the settled cycle has flight.
fn settles_with_flight(hop: HopInPlace) -> bool {
    let a = linearized_amplitude(hop.alpha, hop.delta);
    let mut sim = HopSim::new(
        hop,
        0.0,
        Vector::<2>::new(hop.alpha + a, 0.0),
        Tolerance::DEFAULT,
    );
    let t_settle = 400.0 / hop.omega;
    sim.run_until(t_settle, |_, _, _| {}).unwrap();
    let mut flew = false;
    sim.run_until(t_settle + 40.0 / hop.omega, |_, _, ph| {
        flew |= ph == HopPhase::Flight
    })
    .unwrap();
    flew
}

#[test]
fn hop_in_place_flies_exactly_when_alpha_below_a() {
    // ω = 13.34 s⁻¹, α = g/ω² ≈ 0.0551 m (Fig. 4); the threshold is δ = √2.1·α (A = α).
    let omega = 13.34;
    let alpha = 9.81 / (omega * omega);
    let threshold = 2.1f64.sqrt() * alpha;
    for factor in [0.9, 0.95, 1.05, 1.1, 1.5, 2.2] {
        let hop = HopInPlace::new(omega, 0.5, threshold * factor, 9.81).unwrap();
        let predicted = has_flight(hop.alpha, hop.delta);
        assert_eq!(predicted, factor > 1.0);
        assert_eq!(
            settles_with_flight(hop),
            predicted,
            "δ = {} ({factor}× threshold)",
            hop.delta
        );
    }
}
