//! Closed forms of the quartic paper: the linearized amplitude, the flight criterion, the bounds of
//! Corollary 1 and δ from the maximum compression.

/// Amplitude A(α, δ) of the accelerated quartic oscillator's linearized solution, eq. (9):
/// A = √(δ² − 6α² + √(28α⁴ − 4α²δ² + δ⁴)). With α = 0 it is √2·δ.
pub fn linearized_amplitude(alpha: f64, delta: f64) -> f64 {
    let a2 = alpha * alpha;
    let d2 = delta * delta;
    (d2 - 6.0 * a2 + (28.0 * a2 * a2 - 4.0 * a2 * d2 + d2 * d2).sqrt()).sqrt()
}

/// The flight criterion of §IV: the linearized hop leaves the ground when α < A(α, δ).
pub fn has_flight(alpha: f64, delta: f64) -> bool {
    alpha < linearized_amplitude(alpha, delta)
}

/// Corollary 1: the limit cycle of eq. (2) lies outside the disc x² + ẋ² ≤ δ² (inner bound) …
pub fn corollary1_inner_radius(delta: f64) -> f64 {
    delta
}

/// … and inside the strip |x| < √(7/3)·δ (outer bound, from Theorem 2).
pub fn corollary1_outer_strip(delta: f64) -> f64 {
    (7.0f64 / 3.0).sqrt() * delta
}

/// δ that gives a maximum compression Δℓ = α + A(α, δ), eq. (23):
/// δ = (1/√2)·√(9α² − 2αΔℓ + Δℓ² − 24α⁴ / (5α² − 2αΔℓ + Δℓ²)).
pub fn amplitude_from_max_compression(alpha: f64, max_compression: f64) -> f64 {
    let (a, l) = (alpha, max_compression);
    let q = 5.0 * a * a - 2.0 * a * l + l * l;
    ((9.0 * a * a - 2.0 * a * l + l * l - 24.0 * a.powi(4) / q) / 2.0).sqrt()
}

/// The paper's rule of thumb below eq. (15): δ ≳ √(21/10)·α implies flight.
pub fn flight_amplitude_threshold(alpha: f64) -> f64 {
    (2.1f64).sqrt() * alpha
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitude_without_bias_is_sqrt2_delta() {
        assert!((linearized_amplitude(0.0, 0.3) - 2f64.sqrt() * 0.3).abs() < 1e-15);
    }

    #[test]
    fn eq23_inverts_eq9() {
        for &(alpha, delta) in &[(0.0551, 0.1219), (0.02, 0.1), (0.01, 0.5)] {
            let dl = alpha + linearized_amplitude(alpha, delta);
            assert!((amplitude_from_max_compression(alpha, dl) - delta).abs() < 1e-12);
        }
    }

    #[test]
    fn flight_threshold_matches_alpha_equals_a() {
        // At δ = √2.1·α, A(α, δ) = α exactly: 2.1 − 6 + √(28 − 8.4 + 4.41) = −3.9 + 4.9 = 1.
        let alpha = 0.05;
        let d = flight_amplitude_threshold(alpha);
        assert!((linearized_amplitude(alpha, d) - alpha).abs() < 1e-15);
        assert!(has_flight(alpha, d * 1.01) && !has_flight(alpha, d * 0.99));
    }
}
