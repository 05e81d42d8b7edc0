//! What the two adaptive methods share in their step-size control: the error tolerances, the
//! scaled RMS norm the error is measured in, and the limits at which a step gives up.

use crate::math::Vector;

/// Error tolerances: a step is accepted when ‖err_i / (atol + rtol·max(|x_i|, |x̂_i|))‖_rms ≤ 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the state's units).
    pub atol: f64,
}

impl Tolerance {
    /// The default used by the tests and the node: rtol = 1e-11, atol = 1e-12. With DOP853 this keeps the
    /// event times within 1e-9 s and the adaptive and real-time trajectories within 1e-8 m
    /// after 100 strides (see `tests/realtime_mode.rs`).
    pub const DEFAULT: Tolerance = Tolerance {
        rtol: 1e-11,
        atol: 1e-12,
    };
}

impl Default for Tolerance {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The RMS norm of `v` scaled component-wise by `scale` (the step-size controllers' norm).
pub(super) fn rms<const N: usize>(v: &Vector<N>, scale: &Vector<N>) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let r = v[i] / scale[i];
        s += r * r;
    }
    (s / N as f64).sqrt()
}

/// Smallest step relative to t before an integrator gives up.
pub(super) const MIN_STEP_FACTOR: f64 = 1e3 * f64::EPSILON;
/// Rejections of one step before giving up.
pub(super) const MAX_REJECTIONS: usize = 60;
