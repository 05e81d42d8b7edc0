//! The stance integration and its run-time dispatch: one [`StanceRun`] (the field, its guards
//! and monitors, the time cap), integrated by [`advance_stance`] with the code compiled for AVX2
//! and FMA when the CPU has them, else with the baseline build.
//!
//! The crate's one `unsafe` block is here: the call of the FMA build after checking the CPU.

use super::running::MAX_STEPS_PER_CALL;
use crate::integrate::{self, Advance, DormandPrince853, IntegrateError};
use crate::model::running::{FusedStance, Stance};

/// One stance integration: the field, its guards and monitors (as for
/// [`integrate::advance_monitored`]) and the time to stop at.
pub(super) struct StanceRun<'a> {
    pub(super) stance: &'a Stance<'a>,
    pub(super) guards: &'a [&'a dyn crate::model::Guard<4>],
    pub(super) monitors: &'a [&'a dyn crate::model::Guard<4>],
    pub(super) t_cap: f64,
}

impl StanceRun<'_> {
    /// [`integrate::advance_monitored`] with the vector field `sys` (this stance's, or its fused
    /// copy); always inlined, so that it is compiled with its caller's target features.
    #[inline(always)]
    fn advance<S: crate::model::VectorField<4>>(
        &self,
        ig: &mut DormandPrince853<4>,
        sys: &S,
        on_monitor: &mut dyn FnMut(integrate::Crossing<4>),
    ) -> Result<Advance<4>, IntegrateError> {
        integrate::advance_monitored(
            ig,
            sys,
            self.guards,
            self.monitors,
            on_monitor,
            self.t_cap,
            MAX_STEPS_PER_CALL,
        )
    }
}

/// Integrates the stance to `run.t_cap` or the first guard crossing. On an x86-64 CPU with AVX2
/// and FMA, in the default build (for any x86-64), the same code runs compiled for those
/// ([`advance_stance_fused`]): fused multiply–adds shorten the dependent chain from one stage
/// to the next, which is what the stance loop waits on.
pub(super) fn advance_stance(
    ig: &mut DormandPrince853<4>,
    run: &StanceRun,
    on_monitor: &mut dyn FnMut(integrate::Crossing<4>),
) -> Result<Advance<4>, IntegrateError> {
    #[cfg(target_arch = "x86_64")]
    if !crate::math::FUSED
        && std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma")
    {
        // SAFETY: the CPU has both target features (detected just above).
        #[allow(unsafe_code)]
        return unsafe { advance_stance_fused(ig, run, on_monitor) };
    }
    run.advance(ig, run.stance, on_monitor)
}

/// [`advance_stance`] compiled for AVX2 and FMA, with the stance field's and the integrator's
/// multiply–adds fused ([`FusedStance`]); the integrator inlines here, so it gets them too.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn advance_stance_fused(
    ig: &mut DormandPrince853<4>,
    run: &StanceRun,
    on_monitor: &mut dyn FnMut(integrate::Crossing<4>),
) -> Result<Advance<4>, IntegrateError> {
    run.advance(ig, &FusedStance(*run.stance), on_monitor)
}
