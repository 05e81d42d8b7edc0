//! `-p name:=value` overrides: the name checked, the value typed as YAML.

use super::names::validate_param_name;
use super::value::ParameterValue;
use super::yaml::{Node, Pos, parse_documents};
use super::yaml_value::{ValueError, array_of, scalar_of};

/// Why a `name:=value` override was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// No `:=` in the argument.
    #[error("'{arg}': expected name:=value")]
    MissingAssign {
        /// The argument as given.
        arg: String,
    },
    /// Nothing before `:=`.
    #[error("'{arg}': empty parameter name before ':='")]
    EmptyName {
        /// The argument as given.
        arg: String,
    },
    /// A name that is not `token(.token)*` (tokens of letters, digits, `_`; `/` also separates).
    #[error("invalid parameter name '{name}': {reason}")]
    InvalidName {
        /// The name.
        name: String,
        /// The rule broken.
        reason: &'static str,
    },
    /// A value that is not a non-null YAML scalar or homogeneous flow sequence.
    #[error("invalid value for parameter '{name}': {reason}")]
    InvalidValue {
        /// The parameter.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// Parses `name:=value` as `-p` does: the value is typed as a YAML scalar or flow sequence by
/// the same rules as a parameter file (`60` integer, `true` bool, `odom` string,
/// `[1.0,2.0]` double array, `'60'` string).
///
/// ```
/// use quartic_gait::params::{ParameterValue, parse_override};
///
/// assert_eq!(parse_override("mass:=60")?, ("mass".into(), ParameterValue::Integer(60)));
/// assert_eq!(parse_override("gains.kp:=1e3")?.1, ParameterValue::Double(1000.0));
/// assert_eq!(parse_override("frame:='60'")?.1, ParameterValue::String("60".into()));
/// assert_eq!(parse_override("xs:=[1.0, 2.5]")?.1, ParameterValue::DoubleArray(vec![1.0, 2.5]));
/// assert_eq!(
///     parse_override("mass=60").unwrap_err().to_string(),
///     "'mass=60': expected name:=value"
/// );
/// # Ok::<(), quartic_gait::params::OverrideError>(())
/// ```
pub fn parse_override(s: &str) -> Result<(String, ParameterValue), OverrideError> {
    let Some((name, value)) = s.split_once(":=") else {
        return Err(OverrideError::MissingAssign { arg: s.to_owned() });
    };
    if name.is_empty() {
        return Err(OverrideError::EmptyName { arg: s.to_owned() });
    }
    validate_param_name(name).map_err(|reason| OverrideError::InvalidName {
        name: name.to_owned(),
        reason,
    })?;
    let value = parse_value_text(name, value).map_err(|reason| OverrideError::InvalidValue {
        name: name.to_owned(),
        reason,
    })?;
    Ok((name.to_owned(), value))
}

/// rcl's `rcl_parse_yaml_value`: one scalar or one sequence of scalars.
fn parse_value_text(name: &str, text: &str) -> Result<ParameterValue, String> {
    let docs = parse_documents(text).map_err(|e| format!("malformed YAML: {}", e.message))?;
    let node = match docs.as_slice() {
        [] => return Err("empty value (quote it, '', for an empty string)".into()),
        [node] => node,
        _ => return Err("more than one YAML document".into()),
    };
    let r = match node {
        Node::Scalar { .. } => scalar_of(node, Pos::default(), name).map(|s| s.into_value()),
        Node::Seq { items, .. } => array_of(items, Pos::default(), name),
        Node::Map { .. } => return Err("a mapping cannot be a parameter value".into()),
    };
    r.map_err(|e| match e {
        ValueError::Null { .. } => "null value".to_owned(),
        ValueError::Mixed { first, found, .. } => format!("mixed-type array ({first} and {found})"),
        ValueError::Empty { .. } => "empty array (its type cannot be inferred)".to_owned(),
        ValueError::Nested { found, .. } => {
            format!("array elements must be scalars, found {found}")
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_are_typed_as_yaml() {
        assert_eq!(
            parse_override("mass:=60").unwrap(),
            ("mass".into(), ParameterValue::Integer(60))
        );
        assert_eq!(
            parse_override("use_sim_time:=true").unwrap().1,
            ParameterValue::Bool(true)
        );
        assert_eq!(
            parse_override("frame:=odom").unwrap().1,
            ParameterValue::String("odom".into())
        );
        assert_eq!(
            parse_override("xs:=[1.0,2.0]").unwrap().1,
            ParameterValue::DoubleArray(vec![1.0, 2.0])
        );
        assert_eq!(
            parse_override("s:='60'").unwrap().1,
            ParameterValue::String("60".into())
        );
        assert_eq!(
            parse_override("s:=''").unwrap().1,
            ParameterValue::String(String::new())
        );
        assert_eq!(
            parse_override("url:=a:=b").unwrap().1,
            ParameterValue::String("a:=b".into())
        );
        assert_eq!(
            parse_override("gains.kp:=1e3").unwrap(),
            ("gains.kp".into(), ParameterValue::Double(1000.0))
        );
    }

    #[test]
    fn override_errors() {
        assert!(matches!(
            parse_override("mass=60"),
            Err(OverrideError::MissingAssign { .. })
        ));
        assert!(matches!(
            parse_override(":=60"),
            Err(OverrideError::EmptyName { .. })
        ));
        assert!(matches!(
            parse_override("ma ss:=60"),
            Err(OverrideError::InvalidName { .. })
        ));
        assert!(matches!(
            parse_override("a..b:=60"),
            Err(OverrideError::InvalidName { .. })
        ));
        for bad in [
            "x:=",
            "x:=~",
            "x:=[]",
            "x:=[1, a]",
            "x:={a: 1}",
            "x:=[[1]]",
            "x:=[1",
        ] {
            let e = parse_override(bad).unwrap_err();
            assert!(
                matches!(e, OverrideError::InvalidValue { .. }),
                "{bad}: {e}"
            );
        }
        assert_eq!(
            parse_override("xs:=[1, 2.0]").unwrap_err().to_string(),
            "invalid value for parameter 'xs': mixed-type array (integer and double)"
        );
    }
}
