//! Feedback from the robot: the loop hears the measured centre-of-mass state of the rigid body
//! that runs on the template, finds the robot's own apexes in it, and closes two loops on them
//! (parameter `feedback`):
//!
//! - `speed`: the stride-to-stride speed regulator sets δ for the next template stride from the
//!   robot's measured apex instead of the template's, plus an integral of the measured speed
//!   error ([`MeasuredRegulator`]): the robot loses energy the template does not (foot impact,
//!   leg swing), which a regulator built on the template's linearization alone leaves as a
//!   steady speed error.
//! - `resync`: `speed`, and at each measured apex the template restarts from the measured apex
//!   state (x, ẋ, z, ż = 0), so its reference stays phase-locked to the robot. The template's
//!   leg force is zero in flight, so a resync made in the template's flight never makes the
//!   reference force jump; one that falls in a template stance waits for its liftoff
//!   ([`resync_deadline`]).
//!
//! Measured states reach the loop through an SPSC queue, checked on the I/O side
//! (`telemetry::measured`); stale feedback (no sample for [`STALE_AFTER`] s of loop time) lets
//! the template run free until good samples return. Nothing here allocates.

use crate::analysis::regulation::SpeedController;

/// No measured sample for this long (loop time, s): the feedback is stale and the template
/// runs free.
pub const STALE_AFTER: f64 = 0.05;

/// Two measured apexes closer than this (s) are one: a stride is ≥ 0.2 s at any running speed
/// the model reaches, and noise on ż near its zero must not count twice.
pub const APEX_REFRACTORY: f64 = 0.1;

/// Largest integral correction, as a fraction of the feed-forward δ (the deadbeat correction
/// has the same limit, `SpeedController::max_correction`).
pub const MAX_INTEGRAL: f64 = 0.6;

/// What the loop does with the robot's measured state (parameter `feedback`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FeedbackMode {
    /// The template runs free; speed regulation acts on its own apex.
    #[default]
    None,
    /// Speed regulation acts on the robot's measured apex.
    Speed,
    /// `Speed`, and the template restarts from every measured apex.
    Resync,
}

impl FeedbackMode {
    /// The parameter's value names.
    pub const NAMES: [&'static str; 3] = ["none", "speed", "resync"];

    /// Parses `none`, `speed` or `resync`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "none" => Some(Self::None),
            "speed" => Some(Self::Speed),
            "resync" => Some(Self::Resync),
            _ => None,
        }
    }

    /// The parameter value of this mode.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Speed => "speed",
            Self::Resync => "resync",
        }
    }
}

/// The feedback settings the loop runs (part of its [`super::Target`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeedbackSettings {
    /// The mode.
    pub mode: FeedbackMode,
    /// Integral gain k_I of the measured speed error, per stride (dimensionless: a gain of 1
    /// removes a constant error in one stride on the template's own sensitivity).
    pub integral_gain: f64,
    /// Largest change of δ from one measured stride to the next, as a fraction of the
    /// feed-forward δ_ff; 0 leaves it unlimited. A robot that tracks the template's force needs
    /// it: after a large speed step the deadbeat δ sits on its limit, and the template's stride
    /// then asks more force than a saturating leg gives (or a pull), which throws the robot out
    /// of the template's basin.
    pub max_amplitude_step: f64,
}

/// Default k_I: on a MuJoCo monopod at ε = 30 (examples/anchor_mujoco), 0.05 settles command
/// steps of ±0.8 m/s in 1–8 strides; 0.3 winds up on the δ limits during a step, 0.02 is slow.
pub const DEFAULT_INTEGRAL_GAIN: f64 = 0.05;

impl Default for FeedbackSettings {
    fn default() -> Self {
        Self {
            mode: FeedbackMode::None,
            integral_gain: DEFAULT_INTEGRAL_GAIN,
            max_amplitude_step: 0.0,
        }
    }
}

/// A measured centre-of-mass state in the world (REP-103 axes), in loop time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasuredState {
    /// Loop time of the measurement (s since the loop's origin).
    pub t: f64,
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Velocity ẋ (m/s).
    pub xdot: f64,
    /// Velocity ẏ (m/s).
    pub ydot: f64,
    /// Height z above the floor (m).
    pub z: f64,
    /// Vertical velocity ż (m/s).
    pub zdot: f64,
}

/// A measured apex: where the measured ż crosses zero downwards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasuredApex {
    /// Loop time (s).
    pub t: f64,
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Horizontal speed ‖(ẋ, ẏ)‖ (m/s).
    pub speed: f64,
    /// Heading of the horizontal velocity, atan2(ẏ, ẋ) (rad, in (−π, π]).
    pub heading: f64,
    /// Height above the floor (m).
    pub height: f64,
}

impl MeasuredApex {
    /// The horizontal velocity (ẋ, ẏ) (m/s).
    pub fn velocity(&self) -> (f64, f64) {
        let (s, c) = self.heading.sin_cos();
        (self.speed * c, self.speed * s)
    }
}

/// Finds apexes in a stream of measured states: ż > 0 at one sample and ż ≤ 0 at the next,
/// located by linear interpolation between them (over a 1 ms sample the error in time is
/// below 0.1 ms and in height below 2 µm). A gap longer than [`STALE_AFTER`] starts afresh;
/// samples out of time order are refused.
#[derive(Clone, Copy, Debug)]
pub struct ApexDetector {
    prev: Option<MeasuredState>,
    last_apex: f64,
}

impl Default for ApexDetector {
    fn default() -> Self {
        Self {
            prev: None,
            last_apex: f64::NEG_INFINITY,
        }
    }
}

/// What one measured sample did to the detector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Detection {
    /// Taken; no apex.
    Nothing,
    /// Taken; it completes an apex.
    Apex(MeasuredApex),
    /// Refused: not later than the previous sample.
    OutOfOrder,
}

impl ApexDetector {
    /// Takes the next sample.
    pub fn push(&mut self, s: MeasuredState) -> Detection {
        let Some(p) = self.prev else {
            self.prev = Some(s);
            return Detection::Nothing;
        };
        if s.t.partial_cmp(&p.t) != Some(std::cmp::Ordering::Greater) {
            return Detection::OutOfOrder;
        }
        self.prev = Some(s);
        if s.t - p.t > STALE_AFTER || !(p.zdot > 0.0 && s.zdot <= 0.0) {
            return Detection::Nothing;
        }
        let lambda = p.zdot / (p.zdot - s.zdot);
        let lerp = |a: f64, b: f64| a + lambda * (b - a);
        let (vx, vy) = (lerp(p.xdot, s.xdot), lerp(p.ydot, s.ydot));
        let apex = MeasuredApex {
            t: lerp(p.t, s.t),
            x: lerp(p.x, s.x),
            y: lerp(p.y, s.y),
            speed: vx.hypot(vy),
            heading: vy.atan2(vx),
            height: lerp(p.z, s.z),
        };
        if apex.t - self.last_apex < APEX_REFRACTORY {
            return Detection::Nothing;
        }
        self.last_apex = apex.t;
        Detection::Apex(apex)
    }

    /// Forgets the stream (after stale feedback).
    pub fn reset(&mut self) {
        self.prev = None;
    }
}

/// The measured-apex speed regulator: the controller's one-step deadbeat δ for the measured
/// apex (on the template's linearized apex map) plus an integral of the measured speed error,
/// I ← I + k_I·(v_c − v_m)/b with b = ∂v'/∂δ, limited to ±[`MAX_INTEGRAL`]·δ_ff; the sum is
/// limited as the controller's own correction, δ ∈ δ_ff·(1 ± 0.6), and δ ≥ 1.1·α; with
/// [`FeedbackSettings::max_amplitude_step`] r > 0, also |δ − δ_prev| ≤ r·δ_ff, δ_prev the δ of
/// the robot's last stance (a slew limit).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeasuredRegulator {
    integral: f64,
}

impl MeasuredRegulator {
    /// The integral correction now (m).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Forgets the integral (feedback off).
    pub fn reset(&mut self) {
        self.integral = 0.0;
    }

    /// δ for the stride that starts at the measured apex; `previous` is the δ of the robot's
    /// last stance (what the slew limit counts from).
    pub fn amplitude(
        &mut self,
        ctl: &SpeedController,
        apex: &MeasuredApex,
        settings: &FeedbackSettings,
        previous: f64,
    ) -> f64 {
        let gain = settings.integral_gain;
        let g = ctl.gait();
        let d_ff = g.params.amplitude;
        let b = g.stability.amplitude_sensitivity[0];
        let lim = ctl.max_correction * d_ff;
        if b.abs() > 1e-12 && gain.is_finite() {
            let step = gain * (ctl.commanded() - apex.speed) / b;
            let i_lim = MAX_INTEGRAL * d_ff;
            self.integral = (self.integral + step).clamp(-i_lim, i_lim);
        }
        let deadbeat = ctl.amplitude(apex.speed, apex.height);
        let mut delta = (deadbeat + self.integral).clamp(d_ff - lim, d_ff + lim);
        let r = settings.max_amplitude_step;
        if r > 0.0 && previous.is_finite() {
            delta = delta.clamp(previous - r * d_ff, previous + r * d_ff);
        }
        delta.max(g.params.alpha() * 1.1)
    }
}

/// The latest loop time at which a resync from `apex` is still made: while the robot, falling
/// from its apex, is above the template's touchdown height `touchdown_height`. Later, the robot
/// is in its stance and the next measured apex will resync.
pub fn resync_deadline(apex: &MeasuredApex, touchdown_height: f64, gravity: f64) -> f64 {
    let drop = apex.height - touchdown_height;
    if !(drop > 0.0 && gravity > 0.0) {
        return apex.t;
    }
    apex.t + (2.0 * drop / gravity).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::running::RunningParams;

    /// A ballistic arc through an apex at t = 0.2 s, height 0.92 m, sampled every `dt`.
    fn arc(dt: f64, n: usize) -> Vec<MeasuredState> {
        (0..n)
            .map(|i| {
                let t = 0.1 + i as f64 * dt;
                let tau = t - 0.2;
                MeasuredState {
                    t,
                    x: 5.0 * t,
                    y: 0.0,
                    xdot: 5.0,
                    ydot: 0.0,
                    z: 0.92 - 0.5 * 9.81 * tau * tau,
                    zdot: -9.81 * tau,
                }
            })
            .collect()
    }

    #[test]
    fn the_apex_of_a_ballistic_arc_is_found_to_its_sampling_error() {
        for dt in [1e-3, 0.7e-3, 2.5e-3] {
            let mut d = ApexDetector::default();
            let found: Vec<_> = arc(dt, 200)
                .into_iter()
                .filter_map(|s| match d.push(s) {
                    Detection::Apex(a) => Some(a),
                    _ => None,
                })
                .collect();
            assert_eq!(found.len(), 1, "dt {dt}");
            let a = found[0];
            // ż is linear in t on a ballistic arc: the interpolated zero is exact.
            assert!((a.t - 0.2).abs() < 1e-12, "t {}", a.t);
            assert!((a.speed - 5.0).abs() < 1e-12);
            assert!((a.x - 1.0).abs() < 1e-9);
            // z is quadratic: linear interpolation is low by at most g·dt²/8.
            assert!(a.height <= 0.92 + 1e-12 && a.height > 0.92 - 9.81 * dt * dt / 8.0 - 1e-12);
        }
    }

    #[test]
    fn gaps_out_of_order_samples_and_jitter_do_not_make_apexes() {
        let mut d = ApexDetector::default();
        let s = arc(1e-3, 200);
        // A gap longer than STALE_AFTER across the apex: no apex.
        assert_eq!(d.push(s[50]), Detection::Nothing);
        assert_eq!(d.push(s[150]), Detection::Nothing);
        // Out of order: refused, the state unchanged.
        assert_eq!(d.push(s[140]), Detection::OutOfOrder);
        // ż dithering about zero right after an apex: one apex only (refractory period).
        let mut d = ApexDetector::default();
        let mut n = 0;
        for i in 0..60 {
            let t = i as f64 * 1e-3;
            let zdot = if i < 10 {
                0.1
            } else if i % 2 == 0 {
                1e-4
            } else {
                -1e-4
            };
            let m = MeasuredState {
                t,
                x: 0.0,
                y: 0.0,
                xdot: 5.0,
                ydot: 0.0,
                z: 0.9,
                zdot,
            };
            if let Detection::Apex(_) = d.push(m) {
                n += 1;
            }
        }
        assert_eq!(n, 1);
    }

    fn gain(integral_gain: f64) -> FeedbackSettings {
        FeedbackSettings {
            mode: FeedbackMode::Speed,
            integral_gain,
            max_amplitude_step: 0.0,
        }
    }

    #[test]
    fn the_integral_removes_a_steady_speed_deficit() {
        let p = RunningParams::marathon();
        let ctl = SpeedController::new(&p, 5.0).expect("controller");
        let g = *ctl.gait();
        let d_ff = g.params.amplitude;
        let apex = |speed| MeasuredApex {
            t: 0.0,
            x: 0.0,
            y: 0.0,
            speed,
            heading: 0.0,
            height: g.cycle.apex_height,
        };
        // At the fixed point the deadbeat δ is the feed-forward one and the integral stays 0.
        let mut r = MeasuredRegulator::default();
        let d0 = r.amplitude(&ctl, &apex(g.cycle.fixed_point[1]), &gain(0.3), d_ff);
        assert!((d0 - g.params.amplitude).abs() < 1e-9, "{d0}");
        assert!(r.integral().abs() < 1e-9);
        // A robot that stays 1 % slow: the integral grows each stride by k_I·Δv/b, up to its limit.
        let b = g.stability.amplitude_sensitivity[0];
        let mut r = MeasuredRegulator::default();
        let mut last = 0.0;
        for k in 1..=5 {
            r.amplitude(&ctl, &apex(4.95), &gain(0.3), d_ff);
            let expect = (k as f64 * 0.3 * 0.05 / b).min(MAX_INTEGRAL * g.params.amplitude);
            assert!((r.integral() - expect).abs() < 1e-12, "stride {k}");
            assert!(r.integral() >= last);
            last = r.integral();
        }
        // Limits: δ stays within δ_ff·(1 ± 0.6) whatever the error.
        let mut r = MeasuredRegulator::default();
        for _ in 0..100 {
            let d = r.amplitude(&ctl, &apex(1.0), &gain(5.0), d_ff);
            assert!(d <= g.params.amplitude * 1.6 + 1e-12);
        }
        assert!((r.integral() - MAX_INTEGRAL * g.params.amplitude).abs() < 1e-12);
    }

    #[test]
    fn the_slew_limit_bounds_each_strides_change_of_delta() {
        // A 5.8 → 4.6 m/s command step seen from the robot's apex: unlimited, the deadbeat δ
        // jumps at once; with r = 0.25 it moves at most 0.25·δ_ff per stride from the robot's
        // last δ and reaches the unlimited value in a few strides.
        let p = RunningParams::marathon();
        let mut ctl = SpeedController::new(&p, 5.8).expect("controller");
        let h = ctl.gait().cycle.apex_height;
        let at = |speed| MeasuredApex {
            t: 0.0,
            x: 0.0,
            y: 0.0,
            speed,
            heading: 0.0,
            height: h,
        };
        let limited = FeedbackSettings {
            max_amplitude_step: 0.25,
            ..gain(0.0)
        };
        let d58 = ctl.gait().params.amplitude;
        let mut free = MeasuredRegulator::default();
        let mut slew = MeasuredRegulator::default();
        assert!((slew.amplitude(&ctl, &at(5.8), &limited, d58) - d58).abs() < 1e-9 * d58);
        ctl.command(4.6).expect("command");
        let d_ff = ctl.gait().params.amplitude;
        let jump = free.amplitude(&ctl, &at(5.8), &gain(0.0), d58);
        assert!((d58 - jump) > 0.5 * d_ff, "{d58} → {jump}");
        let mut prev = d58;
        let mut strides = 0;
        loop {
            let d = slew.amplitude(&ctl, &at(5.8), &limited, prev);
            assert!((d - prev).abs() <= 0.25 * d_ff + 1e-15, "{prev} → {d}");
            strides += 1;
            prev = d;
            if d == jump || strides > 10 {
                break;
            }
        }
        assert!((2..=6).contains(&strides), "{strides}");
        // r = 0: no limit whatever the previous δ.
        assert_eq!(free.amplitude(&ctl, &at(5.8), &gain(0.0), 10.0), jump);
    }

    #[test]
    fn a_resync_waits_no_longer_than_the_robots_fall_to_touchdown() {
        let a = MeasuredApex {
            t: 1.0,
            x: 0.0,
            y: 0.0,
            speed: 5.0,
            heading: 0.0,
            height: 0.92,
        };
        let t = resync_deadline(&a, 0.92 - 0.5 * 9.81 * 0.05 * 0.05, 9.81);
        assert!((t - 1.05).abs() < 1e-12);
        assert_eq!(resync_deadline(&a, 1.0, 9.81), 1.0);
    }

    #[test]
    fn modes_parse_and_print() {
        for n in FeedbackMode::NAMES {
            assert_eq!(FeedbackMode::parse(n).map(|m| m.name()), Some(n));
        }
        assert_eq!(FeedbackMode::parse("Speed"), None);
    }
}
