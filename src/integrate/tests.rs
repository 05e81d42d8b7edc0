//! Accuracy and event-location tests of the integrators and the event driver.

use super::*;
use crate::math::Vector;
use crate::model::{CrossingDirection as Dir, FnGuard, Guard, VectorField};

struct Harmonic;
impl VectorField<2> for Harmonic {
    fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
        Vector::<2>::new(x[1], -x[0])
    }
}

/// The accuracy and event-location tests, run for each integrator: `$order` is the method's
/// order, `$ten_periods` its error bound after ten periods at rtol 1e-11, and fixed steps of
/// `$h` and `$h`/2 over `$t_end` show the order.
macro_rules! integrator_tests {
    ($name:ident, $ty:ident, order: $order:expr, ten_periods: $ten_periods:expr,
     h: $h:expr, t_end: $t_end:expr) => {
        mod $name {
            use super::*;
            type Ig = $ty<2>;

            #[test]
            fn harmonic_oscillator_over_ten_periods() {
                let mut ig = Ig::new(Tolerance {
                    rtol: 1e-11,
                    atol: 1e-12,
                });
                ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                let t_end = 20.0 * std::f64::consts::PI;
                while ig.t() < t_end {
                    ig.step(&Harmonic, t_end).unwrap();
                }
                assert_eq!(ig.t(), t_end);
                assert!(
                    (ig.x()[0] - 1.0).abs() < $ten_periods,
                    "{}",
                    ig.x()[0] - 1.0
                );
                assert!(ig.x()[1].abs() < $ten_periods, "{}", ig.x()[1]);
            }

            #[test]
            fn dense_output_matches_the_exact_solution_inside_steps() {
                let mut ig = Ig::new(Tolerance {
                    rtol: 1e-10,
                    atol: 1e-12,
                });
                ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                let mut worst: f64 = 0.0;
                while ig.t() < 6.0 {
                    ig.step(&Harmonic, 6.0).unwrap();
                    ig.prepare_dense(&Harmonic);
                    for k in 0..=10 {
                        let t = ig.t_prev() + (ig.t() - ig.t_prev()) * k as f64 / 10.0;
                        let x = ig.interpolate(t);
                        worst = worst
                            .max((x[0] - t.cos()).abs())
                            .max((x[1] + t.sin()).abs());
                    }
                    // The interpolant is exact at both ends of the step.
                    assert_eq!(ig.interpolate(ig.t()), *ig.x());
                    let (t0, t1) = ig.last_step();
                    assert_eq!(t1, ig.t());
                    assert!(t0 < t1);
                }
                assert!(worst < 1e-9, "dense output error {worst}");
            }

            #[test]
            fn error_ratio_shows_the_order() {
                // Fixed steps (h_max, loose tolerance): halving h divides the global error
                // by about 2^order.
                let run = |h: f64| {
                    let mut ig = Ig::new(Tolerance {
                        rtol: 1.0,
                        atol: 1.0,
                    });
                    ig.set_max_step(h);
                    ig.set_initial_step(h);
                    ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                    while ig.t() < $t_end {
                        ig.step(&Harmonic, $t_end).unwrap();
                    }
                    assert_eq!(ig.stats().accepted as f64, ($t_end / h).round());
                    (ig.x()[0] - f64::cos($t_end)).abs()
                };
                let ratio = run($h) / run($h / 2.0);
                assert!(
                    (ratio.log2() - $order).abs() < 0.5,
                    "observed order {}",
                    ratio.log2()
                );
            }

            #[test]
            fn locates_a_crossing_to_machine_precision_on_the_dense_output() {
                let mut ig = Ig::new(Tolerance::DEFAULT);
                ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                let g = FnGuard {
                    g: |_t: f64, x: &Vector<2>| x[0],
                    direction: Dir::PositiveToNonPositive,
                };
                let Advance::Event(c) =
                    advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
                else {
                    panic!("no event");
                };
                assert!((c.t - std::f64::consts::FRAC_PI_2).abs() < 1e-10, "{}", c.t);
                // On the interpolant itself the root is exact to a few ulps.
                assert!(ig.interpolate(c.t)[0].abs() < 1e-15);
            }

            #[test]
            fn respects_the_direction() {
                let mut ig = Ig::new(Tolerance::DEFAULT);
                ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                // x = cos t rises through zero first at 3π/2.
                let g = FnGuard {
                    g: |_t: f64, x: &Vector<2>| x[0],
                    direction: Dir::NegativeToNonNegative,
                };
                let Advance::Event(c) =
                    advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
                else {
                    panic!("no event");
                };
                assert!((c.t - 1.5 * std::f64::consts::PI).abs() < 1e-10);
            }

            #[test]
            fn finds_two_crossings_inside_one_step() {
                // A guard that crosses down and back up inside one large step: the oscillator
                // forced to take a step of 1.0 s covering both zeros of cos t − cos 0.3.
                let mut ig = Ig::new(Tolerance {
                    rtol: 0.1,
                    atol: 0.1,
                });
                ig.set_initial_step(1.0);
                ig.init(
                    &Harmonic,
                    -0.5,
                    Vector::<2>::new(0.5f64.cos(), 0.5f64.sin()),
                );
                let c03 = 0.3f64.cos();
                let g = FnGuard {
                    g: move |_t: f64, x: &Vector<2>| x[0] - c03,
                    direction: Dir::NegativeToNonNegative,
                };
                let Advance::Event(c) =
                    advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
                else {
                    panic!("no event");
                };
                // One step covers both zeros (−0.3 up, +0.3 down), and both ends are below the guard.
                assert_eq!(ig.last_step(), (-0.5, 0.5));
                assert!((c.t + 0.3).abs() < 1e-3, "{}", c.t);
            }

            #[test]
            fn reaches_the_target_exactly() {
                let mut ig = Ig::new(Tolerance::DEFAULT);
                ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                let mut t = 0.0;
                for _ in 0..1000 {
                    t += 1e-3;
                    assert_eq!(
                        advance(&mut ig, &Harmonic, &[], t, 100).unwrap(),
                        Advance::Reached
                    );
                    assert_eq!(ig.t(), t);
                }
                assert!((ig.x()[0] - 1.0f64.cos()).abs() < 1e-10);
            }
        }
    };
}

integrator_tests!(dopri5, DormandPrince54, order: 5.0, ten_periods: 1e-9, h: 0.1, t_end: 2.0);
integrator_tests!(dop853, DormandPrince853, order: 8.0, ten_periods: 1e-10, h: 0.4, t_end: 8.0);

#[test]
fn shared_samples_find_crossings_of_several_guards_in_one_step() {
    // Two guards crossing in the same step: the earliest wins, whatever the guard order,
    // and both methods agree on it to the dense-output accuracy.
    for order in [[0usize, 1], [1, 0]] {
        let g_a = FnGuard {
            g: |_t: f64, x: &Vector<2>| x[0] - 0.5,
            direction: Dir::PositiveToNonPositive,
        };
        let g_b = FnGuard {
            g: |_t: f64, x: &Vector<2>| x[0] - 0.4,
            direction: Dir::PositiveToNonPositive,
        };
        let both: [&dyn Guard<2>; 2] = [&g_a, &g_b];
        let guards = [both[order[0]], both[order[1]]];
        let tol = Tolerance {
            rtol: 1e-12,
            atol: 1e-12,
        };
        let mut ig5 = DormandPrince54::<2>::new(tol);
        let mut ig8 = DormandPrince853::<2>::new(tol);
        ig5.set_initial_step(1.5);
        ig8.set_initial_step(1.5);
        ig5.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig8.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        let Advance::Event(c8) =
            advance(&mut ig8, &Harmonic, &guards, f64::INFINITY, 10_000).unwrap()
        else {
            panic!("no event");
        };
        let Advance::Event(c5) =
            advance(&mut ig5, &Harmonic, &guards, f64::INFINITY, 10_000).unwrap()
        else {
            panic!("no event");
        };
        // cos t = 0.5 at t = π/3 comes before cos t = 0.4.
        assert_eq!(c8.guard, order.iter().position(|&o| o == 0).unwrap());
        assert_eq!(c5.guard, c8.guard);
        assert!(
            (c8.t - std::f64::consts::FRAC_PI_3).abs() < 1e-11,
            "{}",
            c8.t
        );
        assert!((c5.t - c8.t).abs() < 1e-9);
        assert_eq!(ig8.t(), c8.t);
    }
}

#[test]
fn an_event_at_the_end_of_a_step_fires_once() {
    // The guard t − 1 = 0 is met exactly at the end of a step landing on t_end = 1: it
    // fires there ((t_prev, t] includes t), and not again from the next step's start.
    let g = FnGuard {
        g: |t: f64, _x: &Vector<2>| t - 1.0,
        direction: Dir::NegativeToNonNegative,
    };
    let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
    ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
    let Advance::Event(c) = advance(&mut ig, &Harmonic, &[&g], 1.0, 10_000).unwrap() else {
        panic!("no event");
    };
    assert_eq!(c.t, 1.0);
    assert_eq!(c.x, *ig.x());
    ig.init(&Harmonic, c.t, c.x);
    assert_eq!(
        advance(&mut ig, &Harmonic, &[&g], 2.0, 10_000).unwrap(),
        Advance::Reached
    );
}
