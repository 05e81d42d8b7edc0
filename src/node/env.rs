//! The DDS environment as rcl reads it: `ROS_DOMAIN_ID`, `ROS_LOCALHOST_ONLY` and
//! `ROS_AUTOMATIC_DISCOVERY_RANGE` (ros2-client reads none of them).

use super::NodeError;

/// What `ROS_DOMAIN_ID`, `ROS_LOCALHOST_ONLY` and `ROS_AUTOMATIC_DISCOVERY_RANGE` say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DdsEnv {
    /// DDS domain (0–232).
    pub domain_id: u16,
    /// Loopback-only participant.
    pub localhost_only: bool,
}

impl DdsEnv {
    /// Reads the environment; a malformed `ROS_DOMAIN_ID` is an error.
    pub fn from_env() -> Result<Self, NodeError> {
        Self::from_vars(|k| std::env::var(k).ok())
    }

    /// Reads the variables through `get` (testable).
    pub fn from_vars(get: impl Fn(&str) -> Option<String>) -> Result<Self, NodeError> {
        let domain_id = match get("ROS_DOMAIN_ID").map(|s| s.trim().to_string()) {
            None => 0,
            Some(s) if s.is_empty() => 0,
            Some(s) => match s.parse::<u16>() {
                Ok(d) if d <= 232 => d,
                _ => {
                    return Err(NodeError::Config(format!(
                        "ROS_DOMAIN_ID={s:?} is invalid: must be an integer in [0, 232]"
                    )));
                }
            },
        };
        let localhost_only = get("ROS_LOCALHOST_ONLY").is_some_and(|v| v.trim() == "1")
            || get("ROS_AUTOMATIC_DISCOVERY_RANGE")
                .is_some_and(|v| v.trim().eq_ignore_ascii_case("LOCALHOST"));
        Ok(Self {
            domain_id,
            localhost_only,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment_is_read_like_rcl() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            DdsEnv::from_vars(move |k| {
                pairs
                    .iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            })
        };
        let e = env(&[]).ok();
        assert_eq!(
            e,
            Some(DdsEnv {
                domain_id: 0,
                localhost_only: false
            })
        );
        let e = env(&[("ROS_DOMAIN_ID", "42"), ("ROS_LOCALHOST_ONLY", "1")]).ok();
        assert_eq!(
            e,
            Some(DdsEnv {
                domain_id: 42,
                localhost_only: true
            })
        );
        let e = env(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")]).ok();
        assert!(e.is_some_and(|e| e.localhost_only));
        assert!(env(&[("ROS_DOMAIN_ID", "300")]).is_err());
        assert!(env(&[("ROS_DOMAIN_ID", "x")]).is_err());
    }
}
