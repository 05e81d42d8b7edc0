//! The full message definition of a type as rosbag2 stores it in a `ros2msg` schema: the
//! type's own `.msg` text, then each type it uses (directly or not) once, each after a line of
//! 80 `=` and a `MSG: pkg/Name` line.

use super::defs;
use super::msgspec::{self, ElementType, MsgParseError};

/// The separator line before each dependency.
pub const SEPARATOR: &str =
    "================================================================================";

/// Why a definition could not be assembled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MsgDefError {
    /// A type that [`defs`] does not hold.
    #[error("no .msg definition for {0}")]
    Unknown(String),
    /// A definition that does not parse.
    #[error("{type_name}: {source}")]
    Parse {
        /// The type.
        type_name: String,
        /// The parser's complaint.
        source: MsgParseError,
    },
}

/// The concatenated definition of `type_name` (`pkg/msg/Name`), dependencies in depth-first
/// order of first use.
pub fn concatenated(type_name: &str) -> Result<String, MsgDefError> {
    let root = defs::normalize_type_name(type_name)
        .ok_or_else(|| MsgDefError::Unknown(type_name.to_owned()))?;
    let mut order: Vec<String> = Vec::new();
    visit(&root, &mut order)?;
    let mut out = String::new();
    for (i, name) in order.iter().enumerate() {
        let text = defs::definition(name).ok_or_else(|| MsgDefError::Unknown(name.clone()))?;
        if i > 0 {
            if !out.ends_with('\n') {
                out.push('\n');
            }
            out.push_str(SEPARATOR);
            out.push('\n');
            out.push_str("MSG: ");
            out.push_str(&name.replacen("/msg/", "/", 1));
            out.push('\n');
        }
        out.push_str(text);
    }
    Ok(out)
}

fn visit(name: &str, order: &mut Vec<String>) -> Result<(), MsgDefError> {
    if order.iter().any(|n| n == name) {
        return Ok(());
    }
    order.push(name.to_owned());
    let text = defs::definition(name).ok_or_else(|| MsgDefError::Unknown(name.to_owned()))?;
    let spec = msgspec::parse(name, text).map_err(|source| MsgDefError::Parse {
        type_name: name.to_owned(),
        source,
    })?;
    for f in &spec.fields {
        if let ElementType::Message(dep) = &f.element {
            visit(dep, order)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odometry_lists_every_dependency_once() {
        let d = concatenated("nav_msgs/msg/Odometry").expect("known type");
        assert!(d.starts_with(defs::NAV_MSGS_ODOMETRY));
        for dep in [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
        ] {
            let line = format!("{SEPARATOR}\nMSG: {dep}\n");
            assert_eq!(d.matches(&line).count(), 1, "{dep}");
        }
        assert_eq!(d.matches("MSG: ").count(), 9);
    }

    #[test]
    fn a_type_without_dependencies_is_its_text() {
        let d = concatenated("std_msgs/msg/Float64").expect("known type");
        assert_eq!(d, defs::STD_MSGS_FLOAT64);
        assert!(concatenated("nope/msg/Nope").is_err());
    }
}
