//! The spring-mass (SLIP) model of Geyer, Seyfarth & Blickhan (2005): its numerical apex return
//! map (§2.2), the approximate one (eq. 26, public as [`crate::analysis::slip_approx`]) and the
//! step counting of its Fig. 5.
//!
//! At a fixed system energy E_s the apex state is the apex height y alone (§2.2): ẋ follows
//! from E_s (eq. 24). One step maps the apex y_i to the next apex y_{i+1}: the flight to
//! touchdown in closed form (eq. 24), the stance integrated by Dormand–Prince 8(5,3) with the
//! liftoff and ground guards located on its dense output, and the flight to the apex in closed
//! form (eq. 25). Fig. 5 counts the *successful steps* from y0 = ℓ0 with E_s = m/2·ẋ0² + m·g·ℓ0;
//! a run is *stable* with more than [`STABLE_STEPS`] of them.
//!
//! A step fails (a [`StepFailure`], not an error) when the body cannot land (apex below
//! ℓ0·sin α0, or above E_s/(m·g)), falls (the centre of mass reaches the ground), or takes off
//! with a negative horizontal or vertical velocity (Fig. 5, interruption (i)).
//!
//! The files, each importing only those before it: `step` (what a step yields, the errors, the
//! [`ApexReturnMap`] trait), `numerical`, `sin_cos`, `a0` (the special case a = 0), `approx`,
//! `runs` (step counts, stability edges, fixed points), `compare` (approximate against
//! numerical stance).

pub(crate) mod a0;
pub(crate) mod approx;
mod compare;
mod numerical;
mod runs;
mod sin_cos;
mod step;

pub use compare::{StanceComparison, StanceSummary, compare_stance};
pub use numerical::{NumericalSlipMap, NumericalStance, StanceEnd};
pub use runs::{STABLE_STEPS, StepCount, count_steps, fixed_point, is_stable, stability_edge};
pub use step::{ApexReturnMap, SlipError, StepFailure, StepOutcome, apex_energy};
