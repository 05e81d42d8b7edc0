//! The node's declared parameters: defaults, one validation used at start-up and at run time.

use ros2_client::ParameterValue;

pub use super::frame_id::{MAX_FRAME_ID, check_frame_id};
use crate::model::running::{PARAMETER_NAMES, RunningParams};
use crate::rt::{FeedbackMode, FeedbackSettings, ResetPoint, SpeedLimits};

/// Parameters that only take effect at start-up; a run-time change to another value is refused.
pub const READ_ONLY: [&str; 7] = [
    "rate_hz",
    "use_sim_time",
    "realtime_priority",
    "dds_realtime_priority",
    "lock_memory",
    "lifecycle",
    "planar",
];

/// The node's own parameters (besides the model's [`PARAMETER_NAMES`]).
pub const NODE_PARAMETERS: [&str; 14] = [
    "rate_hz",
    "world_frame",
    "use_sim_time",
    "min_speed",
    "max_speed",
    "realtime_priority",
    "dds_realtime_priority",
    "lock_memory",
    "publish_tf",
    "feedback",
    "feedback_integral_gain",
    "feedback_max_amplitude_step",
    "lifecycle",
    "planar",
];

/// Every declared parameter name.
pub fn declared_names() -> impl Iterator<Item = &'static str> {
    PARAMETER_NAMES
        .iter()
        .chain(NODE_PARAMETERS.iter())
        .copied()
}

/// The node configuration: model parameters plus the loop and topic settings.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeConfig {
    /// Model parameters (m, ℓ0, k, ε, δ, μ, g).
    pub model: RunningParams,
    /// Loop rate (Hz; default 1000).
    pub rate_hz: f64,
    /// Frame of all published positions (default `odom`).
    pub world_frame: String,
    /// Tick on `/clock` (`rosgraph_msgs/msg/Clock`) instead of the steady clock.
    pub use_sim_time: bool,
    /// Accepted `cmd_vel.linear.x` range (m/s).
    pub limits: SpeedLimits,
    /// SCHED_FIFO priority of the loop thread, 0 = off.
    pub realtime_priority: u8,
    /// SCHED_FIFO priority of the DDS side (RustDDS's threads, the publishing thread, the
    /// command intake), below the loop's; 0 = off.
    pub dds_realtime_priority: u8,
    /// `mlockall` at start-up.
    pub lock_memory: bool,
    /// Publish `/tf` world_frame → `com`.
    pub publish_tf: bool,
    /// What the loop does with the robot's `measured_odom` (`feedback`,
    /// `feedback_integral_gain`, `feedback_max_amplitude_step`).
    pub feedback: FeedbackSettings,
    /// A managed (lifecycle) node: nothing runs until `configure` and `activate`.
    pub lifecycle: bool,
    /// Keep the template in its sagittal plane (x–z of the world): no heading control, and a
    /// `cmd_vel` with a nonzero `linear.y` or `angular.z` is rejected (a robot on a planarizing
    /// boom or a treadmill).
    pub planar: bool,
}

impl Default for NodeConfig {
    fn default() -> Self {
        Self {
            model: RunningParams::marathon(),
            rate_hz: 1000.0,
            world_frame: "odom".into(),
            use_sim_time: false,
            limits: SpeedLimits {
                min_speed: 0.5,
                max_speed: 10.0,
            },
            realtime_priority: 0,
            dds_realtime_priority: 0,
            lock_memory: false,
            publish_tf: false,
            feedback: FeedbackSettings::default(),
            lifecycle: false,
            planar: false,
        }
    }
}

fn as_f64(name: &str, v: &ParameterValue) -> Result<f64, String> {
    match v {
        ParameterValue::Double(x) => Ok(*x),
        ParameterValue::Integer(i) => Ok(*i as f64),
        other => Err(format!(
            "parameter `{name}` must be a double, got {other:?}"
        )),
    }
}

/// A SCHED_FIFO priority in [0, `max`] (0 = off).
fn as_priority(name: &str, v: &ParameterValue, max: u8) -> Result<u8, String> {
    match v {
        ParameterValue::Integer(i) if (0..=i64::from(max)).contains(i) => Ok(*i as u8),
        other => Err(format!(
            "parameter `{name}` must be an integer in [0, {max}] (0 = off), got {other:?}"
        )),
    }
}

fn as_bool(name: &str, v: &ParameterValue) -> Result<bool, String> {
    match v {
        ParameterValue::Boolean(b) => Ok(*b),
        other => Err(format!("parameter `{name}` must be a bool, got {other:?}")),
    }
}

impl NodeConfig {
    /// The current value of every declared parameter, in declaration order.
    pub fn values(&self) -> Vec<(&'static str, ParameterValue)> {
        let m = &self.model;
        let d = ParameterValue::Double;
        vec![
            ("mass", d(m.mass)),
            ("leg_length", d(m.leg_length)),
            ("stiffness", d(m.stiffness)),
            ("energy_regulation", d(m.energy_regulation)),
            ("amplitude", d(m.amplitude)),
            ("vbla_mu", d(m.vbla_mu)),
            ("gravity", d(m.gravity)),
            ("rate_hz", d(self.rate_hz)),
            (
                "world_frame",
                ParameterValue::String(self.world_frame.clone()),
            ),
            ("use_sim_time", ParameterValue::Boolean(self.use_sim_time)),
            ("min_speed", d(self.limits.min_speed)),
            ("max_speed", d(self.limits.max_speed)),
            (
                "realtime_priority",
                ParameterValue::Integer(i64::from(self.realtime_priority)),
            ),
            (
                "dds_realtime_priority",
                ParameterValue::Integer(i64::from(self.dds_realtime_priority)),
            ),
            ("lock_memory", ParameterValue::Boolean(self.lock_memory)),
            ("publish_tf", ParameterValue::Boolean(self.publish_tf)),
            (
                "feedback",
                ParameterValue::String(self.feedback.mode.name().into()),
            ),
            ("feedback_integral_gain", d(self.feedback.integral_gain)),
            (
                "feedback_max_amplitude_step",
                d(self.feedback.max_amplitude_step),
            ),
            ("lifecycle", ParameterValue::Boolean(self.lifecycle)),
            ("planar", ParameterValue::Boolean(self.planar)),
        ]
    }

    /// This configuration with `name` set to `value`, validated as a whole (the same check at
    /// start-up and for `ros2 param set`). The error says why.
    pub fn with(&self, name: &str, value: &ParameterValue) -> Result<NodeConfig, String> {
        let mut c = self.clone();
        c.set_one(name, value)?;
        c.check()?;
        Ok(c)
    }

    /// The start-up configuration from `(name, value, origin)`: each value set (its type and
    /// form checked), then the whole checked once, so that the order of `-p` and parameter
    /// files does not matter for checks that span parameters (`dds_realtime_priority` below
    /// `realtime_priority`, `min_speed` ≤ `max_speed`). An error names the origin of each
    /// parameter it is about.
    pub fn with_start_up<O: std::fmt::Display>(
        &self,
        params: impl IntoIterator<Item = (String, ParameterValue, O)>,
    ) -> Result<NodeConfig, String> {
        let mut c = self.clone();
        let mut origins = Vec::new();
        for (name, value, origin) in params {
            c.set_one(&name, &value)
                .map_err(|e| format!("{e} ({origin})"))?;
            origins.push((name, origin.to_string()));
        }
        c.check().map_err(|e| {
            let named: Vec<&str> = origins
                .iter()
                .filter(|(n, _)| e.contains(&format!("`{n}`")))
                .map(|(_, o)| o.as_str())
                .collect();
            if named.is_empty() {
                e
            } else {
                format!("{e} ({})", named.join(", "))
            }
        })?;
        Ok(c)
    }

    /// Sets `name` to `value` (its type and form checked), without checking the whole.
    fn set_one(&mut self, name: &str, value: &ParameterValue) -> Result<(), String> {
        let c = self;
        let m = &mut c.model;
        match name {
            "mass" => m.mass = as_f64(name, value)?,
            "leg_length" => m.leg_length = as_f64(name, value)?,
            "stiffness" => m.stiffness = as_f64(name, value)?,
            "energy_regulation" => m.energy_regulation = as_f64(name, value)?,
            "amplitude" => m.amplitude = as_f64(name, value)?,
            "vbla_mu" => m.vbla_mu = as_f64(name, value)?,
            "gravity" => m.gravity = as_f64(name, value)?,
            "rate_hz" => c.rate_hz = as_f64(name, value)?,
            "world_frame" => match value {
                ParameterValue::String(s) => c.world_frame = s.clone(),
                other => {
                    return Err(format!(
                        "parameter `world_frame` must be a string, got {other:?}"
                    ));
                }
            },
            "use_sim_time" => c.use_sim_time = as_bool(name, value)?,
            "min_speed" => c.limits.min_speed = as_f64(name, value)?,
            "max_speed" => c.limits.max_speed = as_f64(name, value)?,
            "realtime_priority" => c.realtime_priority = as_priority(name, value, 99)?,
            // At most 98: it must stay below the loop's, which is at most 99.
            "dds_realtime_priority" => c.dds_realtime_priority = as_priority(name, value, 98)?,
            "lock_memory" => c.lock_memory = as_bool(name, value)?,
            "publish_tf" => c.publish_tf = as_bool(name, value)?,
            "feedback" => {
                c.feedback.mode = match value {
                    ParameterValue::String(s) => FeedbackMode::parse(s),
                    _ => None,
                }
                .ok_or_else(|| {
                    format!(
                        "parameter `feedback` must be one of {}, got {value:?}",
                        FeedbackMode::NAMES.join(", ")
                    )
                })?
            }
            "feedback_integral_gain" => c.feedback.integral_gain = as_f64(name, value)?,
            "feedback_max_amplitude_step" => c.feedback.max_amplitude_step = as_f64(name, value)?,
            "lifecycle" => c.lifecycle = as_bool(name, value)?,
            "planar" => c.planar = as_bool(name, value)?,
            _ => return Err(format!("unknown parameter `{name}`")),
        }
        Ok(())
    }

    /// Like [`Self::with`], for a run-time change: read-only parameters must keep their value.
    pub fn with_at_run_time(
        &self,
        name: &str,
        value: &ParameterValue,
    ) -> Result<NodeConfig, String> {
        let c = self.with(name, value)?;
        if READ_ONLY.contains(&name) && c != *self {
            return Err(format!(
                "parameter `{name}` is read-only at run time; restart the node to change it"
            ));
        }
        Ok(c)
    }

    /// Checks the whole configuration.
    pub fn check(&self) -> Result<(), String> {
        self.model.validated().map_err(|e| e.to_string())?;
        if !(self.rate_hz.is_finite() && self.rate_hz >= 1.0 && self.rate_hz <= 10_000.0) {
            return Err(format!(
                "parameter `rate_hz` = {} is invalid: must be in [1, 10000] Hz",
                self.rate_hz
            ));
        }
        // The DDS side must never preempt the loop it delivers for.
        if self.dds_realtime_priority > 0 && self.dds_realtime_priority >= self.realtime_priority {
            return Err(format!(
                "parameter `dds_realtime_priority` = {} is invalid: must be below the loop's `realtime_priority` = {}{}",
                self.dds_realtime_priority,
                self.realtime_priority,
                if self.realtime_priority == 0 {
                    " (set the loop's first: a real-time DDS side above a loop at normal priority would preempt it)"
                } else {
                    ""
                }
            ));
        }
        let l = self.limits;
        if !(l.min_speed.is_finite() && l.min_speed > 0.0) {
            return Err(format!(
                "parameter `min_speed` = {} is invalid: must be > 0 m/s",
                l.min_speed
            ));
        }
        if !(l.max_speed.is_finite() && l.max_speed >= l.min_speed) {
            return Err(format!(
                "parameter `max_speed` = {} is invalid: must be finite and ≥ min_speed = {}",
                l.max_speed, l.min_speed
            ));
        }
        let k = self.feedback.integral_gain;
        if !(k.is_finite() && (0.0..=10.0).contains(&k)) {
            return Err(format!(
                "parameter `feedback_integral_gain` = {k} is invalid: must be in [0, 10] per stride"
            ));
        }
        let r = self.feedback.max_amplitude_step;
        if !(r.is_finite() && (0.0..=1.2).contains(&r)) {
            return Err(format!(
                "parameter `feedback_max_amplitude_step` = {r} is invalid: must be in [0, 1.2] \
                 (a fraction of δ_ff per stride; 0 = no limit)"
            ));
        }
        check_frame_id(&self.world_frame).map_err(|why| {
            let shown: String = self.world_frame.chars().take(40).collect();
            let more = if self.world_frame.chars().count() > 40 {
                "…"
            } else {
                ""
            };
            format!("parameter `world_frame` = {shown:?}{more} is invalid: {why}")
        })?;
        Ok(())
    }

    /// Like [`Self::with_at_run_time`], and the model must be one the loop can run: new model
    /// parameters need a limit cycle (Newton shooting, well under a millisecond), so that a set
    /// is refused with the reason rather than accepted and then not run.
    pub fn with_runnable(&self, name: &str, value: &ParameterValue) -> Result<NodeConfig, String> {
        self.with_all(&[ros2_client::Parameter {
            name: name.to_owned(),
            value: value.clone(),
        }])
    }

    /// The configuration with every parameter of one set request applied, checked as a whole
    /// (so parameters that must change together, such as `stiffness` and `amplitude` against
    /// α = g·m/k, can), with read-only parameters kept and the model runnable (see
    /// [`Self::with_runnable`]).
    pub fn with_all(&self, params: &[ros2_client::Parameter]) -> Result<NodeConfig, String> {
        let mut c = self.clone();
        for p in params {
            if READ_ONLY.contains(&p.name.as_str()) {
                self.with_at_run_time(&p.name, &p.value)?;
            }
            c.set_one(&p.name, &p.value)?;
        }
        c.check()?;
        if c.model != self.model {
            let names: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
            ResetPoint::limit_cycle(c.model).map_err(|e| {
                let names: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
                let (what, values) = if names.len() == 1 {
                    ("parameter", "this value")
                } else {
                    ("parameters", "these values")
                };
                format!(
                    "{what} {}: the model has no limit cycle with {values} ({e})",
                    names.join(", ")
                )
            })?;
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_complete() {
        let c = NodeConfig::default();
        assert!(c.check().is_ok());
        let names: Vec<_> = c.values().iter().map(|(n, _)| *n).collect();
        assert_eq!(names, declared_names().collect::<Vec<_>>());
        for (n, v) in c.values() {
            assert_eq!(c.with(n, &v).as_ref(), Ok(&c), "{n}");
        }
    }

    #[test]
    fn bad_values_say_why() {
        let c = NodeConfig::default();
        let e = c.with("amplitude", &ParameterValue::Double(0.01));
        assert!(e.as_ref().is_err_and(|e| e.contains("α")), "{e:?}");
        assert!(c.with("rate_hz", &ParameterValue::Double(0.0)).is_err());
        assert!(c.with("nope", &ParameterValue::Double(0.0)).is_err());
        assert!(c.with("publish_tf", &ParameterValue::Double(1.0)).is_err());
        assert!(
            c.with("max_speed", &ParameterValue::Double(0.1))
                .is_err_and(|e| e.contains("min_speed"))
        );
        assert!(
            c.with_at_run_time("rate_hz", &ParameterValue::Double(500.0))
                .is_err_and(|e| e.contains("read-only"))
        );
        assert!(
            c.with_at_run_time("amplitude", &ParameterValue::Double(0.13))
                .is_ok()
        );
        for bad in [-0.1, 1.5, f64::NAN] {
            assert!(
                c.with("feedback_max_amplitude_step", &ParameterValue::Double(bad))
                    .is_err_and(|e| e.contains("[0, 1.2]")),
                "{bad}"
            );
        }
        let slew = c
            .with_at_run_time("feedback_max_amplitude_step", &ParameterValue::Double(0.25))
            .expect("settable at run time");
        assert_eq!(slew.feedback.max_amplitude_step, 0.25);
    }

    #[test]
    fn a_model_without_a_limit_cycle_is_refused_with_the_reason() {
        let c = NodeConfig::default();
        // Valid on its own (finite, positive), but the model falls: no periodic orbit.
        let e = c.with_runnable("energy_regulation", &ParameterValue::Double(1e300));
        assert!(
            e.as_ref().is_err_and(|e| e.contains("no limit cycle")),
            "{e:?}"
        );
        assert!(
            c.with_runnable("amplitude", &ParameterValue::Double(0.125))
                .is_ok()
        );
        // Not a model parameter: no shooting needed.
        assert!(
            c.with_runnable("publish_tf", &ParameterValue::Boolean(true))
                .is_ok()
        );
    }

    #[test]
    fn the_dds_priority_stays_below_the_loops_in_any_order() {
        let c = NodeConfig::default();
        let i = |n: &str, v: i64| (n.to_string(), ParameterValue::Integer(v), "test");
        let both = c
            .with_start_up([i("dds_realtime_priority", 60), i("realtime_priority", 80)])
            .expect("60 below 80, given first");
        assert_eq!(
            (both.realtime_priority, both.dds_realtime_priority),
            (80, 60)
        );
        for (dds, rt) in [(80, 80), (81, 80), (10, 0)] {
            let e = c.with_start_up([i("realtime_priority", rt), i("dds_realtime_priority", dds)]);
            assert!(
                e.as_ref()
                    .is_err_and(|e| e.contains("must be below the loop's")),
                "{dds} / {rt}: {e:?}"
            );
        }
        assert!(
            c.with("dds_realtime_priority", &ParameterValue::Integer(99))
                .is_err_and(|e| e.contains("[0, 98]"))
        );
        assert!(
            both.with_at_run_time("dds_realtime_priority", &ParameterValue::Integer(50))
                .is_err_and(|e| e.contains("read-only"))
        );
    }

    #[test]
    fn a_set_is_judged_as_a_whole() {
        let c = NodeConfig::default();
        let p = |n: &str, v: f64| ros2_client::Parameter {
            name: n.into(),
            value: ParameterValue::Double(v),
        };
        // δ = 0.05 alone is below α = g·m/k = 0.0551; with k doubled (α = 0.0276) it is not.
        assert!(c.with_all(&[p("amplitude", 0.05)]).is_err());
        let both = c
            .with_all(&[p("stiffness", 19648.0), p("amplitude", 0.07)])
            .expect("valid together");
        assert_eq!(
            (both.model.stiffness, both.model.amplitude),
            (19648.0, 0.07)
        );
        // One bad member refuses all, and read-only parameters keep their value.
        assert!(
            c.with_all(&[p("amplitude", 0.125), p("rate_hz", 500.0)])
                .is_err_and(|e| e.contains("read-only"))
        );
        assert!(
            c.with_all(&[p("amplitude", 0.125), p("rate_hz", 1000.0)])
                .is_ok()
        );
        assert!(
            c.with_all(&[p("amplitude", 0.125), p("energy_regulation", 1e300)])
                .is_err_and(|e| e.contains("`amplitude`, `energy_regulation`")
                    && e.contains("no limit cycle"))
        );
    }

    #[test]
    fn a_long_world_frame_is_refused_in_a_short_message() {
        let c = NodeConfig::default();
        let e = c.with("world_frame", &ParameterValue::String("x".repeat(10_000)));
        assert!(e.is_err_and(|e| e.contains("256") && e.len() < 200));
    }
}
