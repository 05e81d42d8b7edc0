//! Logging from any thread of the node: to `/rosout` and stderr at or above `--log-level`,
//! and the rate-limited warning of rejected commands.

use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::ros2::LogLevel;
use ros2_client::{NodeLoggingHandle, RosoutRaw};

use super::lock;
use crate::telemetry::IoCounters;

/// Logs to `/rosout` and stderr (where rcl's console output goes), from any thread.
pub(crate) struct Logger {
    handle: NodeLoggingHandle,
    /// rcl's logger name: the namespace with `.` for `/`, then the node's name
    /// (`/robot` + `quartic_gait_node` → `robot.quartic_gait_node`).
    name: String,
    min_level: u8,
}

/// rcl's logger name of the node `base_name` in `namespace`.
pub(crate) fn logger_name(namespace: &str, base_name: &str) -> String {
    let ns = namespace.trim_matches('/').replace('/', ".");
    if ns.is_empty() {
        base_name.to_owned()
    } else {
        format!("{ns}.{base_name}")
    }
}

impl Logger {
    pub fn new(node: &ros2_client::Node, min_level: u8) -> Self {
        let handle = node.logging_handle();
        let name = logger_name(node.namespace(), handle.base_name());
        Self {
            handle,
            name,
            min_level,
        }
    }

    /// Logs `msg` at `level` if at or above the `--log-level`.
    pub fn log(&self, level: LogLevel, msg: &str) {
        let l = level as u8;
        if l < self.min_level {
            return;
        }
        eprintln!("[{}] [{}]: {msg}", level_name(l), self.name);
        self.handle.rosout_raw(
            ros2_client::builtin_interfaces::Time::now(),
            level,
            &self.name,
            msg,
            file!(),
            "quartic_gait_node",
            line!(),
        );
    }
}

fn level_name(l: u8) -> &'static str {
    match l {
        0..=10 => "DEBUG",
        11..=20 => "INFO",
        21..=30 => "WARN",
        31..=40 => "ERROR",
        _ => "FATAL",
    }
}

/// A warning that repeats is logged at most once a second, with the count of the ones it
/// held back, so a flood of bad input cannot flood the log.
pub(crate) struct WarnLimiter {
    inner: Mutex<LimiterState>,
}

struct LimiterState {
    log: Logger,
    last_warn: Option<Instant>,
    suppressed: u64,
}

impl WarnLimiter {
    pub fn new(log: Logger) -> Self {
        Self {
            inner: Mutex::new(LimiterState {
                log,
                last_warn: None,
                suppressed: 0,
            }),
        }
    }

    /// Warns `msg` (with "(N more … since the last warning)" appended), or holds it back.
    pub fn warn(&self, msg: &str, what_more: &str) {
        let mut r = lock(&self.inner);
        let now = Instant::now();
        if r.last_warn
            .is_some_and(|t| now.duration_since(t) < Duration::from_secs(1))
        {
            r.suppressed += 1;
            return;
        }
        let more = if r.suppressed > 0 {
            format!(
                " ({} more {what_more} since the last warning)",
                r.suppressed
            )
        } else {
            String::new()
        };
        r.log.log(LogLevel::Warn, &format!("{msg}{more}"));
        r.last_warn = Some(now);
        r.suppressed = 0;
    }
}

/// Rejected commands: counted, and warned about at most once a second.
pub(crate) struct Rejections {
    counters: Arc<IoCounters>,
    limiter: WarnLimiter,
    clips: WarnLimiter,
}

impl Rejections {
    /// `log` warns of rejections, `clip_log` of clipped commands (each rate-limited on its own).
    pub fn new(counters: Arc<IoCounters>, log: Logger, clip_log: Logger) -> Self {
        Self {
            counters,
            limiter: WarnLimiter::new(log),
            clips: WarnLimiter::new(clip_log),
        }
    }

    /// Counts a rejected `topic` command and warns (rate-limited) with the reason.
    pub fn reject(&self, topic: &str, why: &str) {
        self.counters.rejected.fetch_add(1, Ordering::Relaxed);
        self.limiter
            .warn(&format!("rejected {topic} command: {why}"), "rejected");
    }

    /// Counts a `topic` command taken but clipped, and warns (rate-limited) with what was done.
    pub fn clip(&self, topic: &str, what: &str) {
        self.counters.clipped.fetch_add(1, Ordering::Relaxed);
        self.clips
            .warn(&format!("clipped {topic} command: {what}"), "clipped");
    }
}

#[cfg(test)]
mod tests {
    use super::logger_name;

    #[test]
    fn logger_names_are_rcls() {
        assert_eq!(logger_name("/", "quartic_gait_node"), "quartic_gait_node");
        assert_eq!(logger_name("/robot", "n"), "robot.n");
        assert_eq!(logger_name("/a/b/", "n"), "a.b.n");
    }
}
