//! Parameter values and where they came from.

use std::fmt;
use std::path::PathBuf;

/// A parameter value, mirroring `rcl_interfaces/msg/ParameterType` (without the byte array).
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    /// `PARAMETER_BOOL`.
    Bool(bool),
    /// `PARAMETER_INTEGER`.
    Integer(i64),
    /// `PARAMETER_DOUBLE` (may be non-finite: `.inf`, `.nan`; consumers decide).
    Double(f64),
    /// `PARAMETER_STRING`.
    String(String),
    /// `PARAMETER_BOOL_ARRAY`.
    BoolArray(Vec<bool>),
    /// `PARAMETER_INTEGER_ARRAY`.
    IntegerArray(Vec<i64>),
    /// `PARAMETER_DOUBLE_ARRAY`.
    DoubleArray(Vec<f64>),
    /// `PARAMETER_STRING_ARRAY`.
    StringArray(Vec<String>),
}

impl ParameterValue {
    /// The type name as `ros2 param describe` prints it: `"bool"`, `"integer"`, `"double"`,
    /// `"string"`, `"bool_array"`, `"integer_array"`, `"double_array"`, `"string_array"`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::Bool(_) => "bool",
            Self::Integer(_) => "integer",
            Self::Double(_) => "double",
            Self::String(_) => "string",
            Self::BoolArray(_) => "bool_array",
            Self::IntegerArray(_) => "integer_array",
            Self::DoubleArray(_) => "double_array",
            Self::StringArray(_) => "string_array",
        }
    }

    /// The value as `f64`: a `Double`, or an `Integer` converted (users write `stiffness: 9824`).
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Self::Double(x) => Some(x),
            // Exact for |i| <= 2^53, the nearest double beyond.
            Self::Integer(i) => Some(i as f64),
            _ => None,
        }
    }

    /// The value of a `Bool`.
    pub fn as_bool(&self) -> Option<bool> {
        match *self {
            Self::Bool(b) => Some(b),
            _ => None,
        }
    }

    /// The value of an `Integer` (a `Double` is never truncated).
    pub fn as_i64(&self) -> Option<i64> {
        match *self {
            Self::Integer(i) => Some(i),
            _ => None,
        }
    }

    /// The value of a `String`.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Self::String(s) => Some(s),
            _ => None,
        }
    }

    /// The elements of a `DoubleArray`, or of an `IntegerArray` converted.
    pub fn as_f64_array(&self) -> Option<Vec<f64>> {
        match self {
            Self::DoubleArray(v) => Some(v.clone()),
            Self::IntegerArray(v) => Some(v.iter().map(|&i| i as f64).collect()),
            _ => None,
        }
    }
}

/// Doubles always show a decimal point or exponent (`1.0`, not `1`), so the type stays visible.
fn fmt_f64(f: &mut fmt::Formatter<'_>, x: f64) -> fmt::Result {
    write!(f, "{x:?}")
}

fn fmt_list<T>(
    f: &mut fmt::Formatter<'_>,
    items: &[T],
    mut each: impl FnMut(&mut fmt::Formatter<'_>, &T) -> fmt::Result,
) -> fmt::Result {
    f.write_str("[")?;
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        each(f, item)?;
    }
    f.write_str("]")
}

impl fmt::Display for ParameterValue {
    /// YAML-like: `true`, `9824`, `55.17`, `odom`, `[1.0, 2.0]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Bool(b) => write!(f, "{b}"),
            Self::Integer(i) => write!(f, "{i}"),
            Self::Double(x) => fmt_f64(f, *x),
            Self::String(s) => f.write_str(s),
            Self::BoolArray(v) => fmt_list(f, v, |f, b| write!(f, "{b}")),
            Self::IntegerArray(v) => fmt_list(f, v, |f, i| write!(f, "{i}")),
            Self::DoubleArray(v) => fmt_list(f, v, |f, x| fmt_f64(f, *x)),
            Self::StringArray(v) => fmt_list(f, v, |f, s| f.write_str(s)),
        }
    }
}

/// Where a parameter's value came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A parameter file; `line` is the 1-based line of the key.
    File {
        /// The file as given (not canonicalised).
        path: PathBuf,
        /// 1-based line of the parameter's key.
        line: usize,
    },
    /// A `-p name:=value` override.
    CommandLine,
    /// The consumer's built-in default.
    Default,
}

impl fmt::Display for Origin {
    /// `params/x.yaml:7`, `command line`, `default`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::File { path, line } => write!(f, "{}:{line}", path.display()),
            Self::CommandLine => f.write_str("command line"),
            Self::Default => f.write_str("default"),
        }
    }
}

/// A named, typed value and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Full name, nested maps joined by `.` (`gains.kp`).
    pub name: String,
    /// The typed value.
    pub value: ParameterValue,
    /// Where the value was set.
    pub origin: Origin,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accessors_and_display() {
        let v = ParameterValue::Integer(9824);
        assert_eq!(v.as_f64(), Some(9824.0));
        assert_eq!(v.as_i64(), Some(9824));
        assert_eq!(v.type_name(), "integer");
        assert_eq!(ParameterValue::Double(3.0).as_i64(), None);
        assert_eq!(ParameterValue::Double(1.0).to_string(), "1.0");
        assert_eq!(
            ParameterValue::StringArray(vec!["a".into(), "b".into()]).to_string(),
            "[a, b]"
        );
        assert_eq!(
            ParameterValue::DoubleArray(vec![1.0, 2.5]).to_string(),
            "[1.0, 2.5]"
        );
        assert_eq!(ParameterValue::Bool(true).as_bool(), Some(true));
        assert_eq!(ParameterValue::String("x".into()).as_str(), Some("x"));
        assert_eq!(
            ParameterValue::IntegerArray(vec![1, 2]).as_f64_array(),
            Some(vec![1.0, 2.0])
        );
        assert_eq!(ParameterValue::BoolArray(vec![]).type_name(), "bool_array");
        let o = Origin::File {
            path: "p/x.yaml".into(),
            line: 7,
        };
        assert_eq!(o.to_string(), "p/x.yaml:7");
    }
}
