//! Neither apex map allocates: a counting global allocator sees nothing over 25 numerical
//! steps and 110,000 approximate ones. Allocations are counted per thread, so the test
//! harness's own threads do not count.

mod common;
use common::alloc::{Counting, allocations};
use quartic_gait::analysis::slip::{NumericalSlipMap, StepOutcome, count_steps};
use quartic_gait::analysis::slip_approx::ApproxSlipMap;
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::slip::SlipParams;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn apex_maps_do_not_allocate() {
    let p = SlipParams::human(11_000.0, 60.0).unwrap();
    let num = NumericalSlipMap::from_apex(p, 1.0, 5.0, Tolerance::DEFAULT).unwrap();
    let app = ApproxSlipMap::from_apex(p, 1.0, 5.0).unwrap();
    let before = allocations();
    let a = count_steps(&num, 1.0, 25, &mut |_| {}).unwrap();
    let b = count_steps(&app, 1.0, 10_000, &mut |_| {}).unwrap();
    let mut y = 0.9;
    for _ in 0..100_000 {
        if let StepOutcome::Apex(v) = app.next_apex(y) {
            y = v;
        }
    }
    let after = allocations();
    assert_eq!(after - before, 0, "allocations in the apex maps");
    assert_eq!((a.steps, b.steps), (25, 10_000));
    assert!(y.is_finite());
}
