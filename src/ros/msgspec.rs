//! A parser for ROS 2 `.msg` definitions: fields (with array forms and defaults) and constants.
//!
//! One declaration per line, `#` starts a comment:
//! `TYPE name`, `TYPE name DEFAULT`, `TYPE NAME=VALUE` (constant). `TYPE` is a primitive
//! (`bool byte char float32 float64 int8 uint8 … uint64`), `string`/`wstring` with an optional
//! bound `<=N`, or a message (`Name` of the same package, `pkg/Name`, `pkg/msg/Name`), followed by
//! an optional `[]`, `[N]` or `[<=N]`.

/// A primitive type of `.msg`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// `bool`.
    Bool,
    /// `byte` (IDL `octet`).
    Byte,
    /// `char` (IDL `uint8`).
    Char,
    /// `float32`.
    Float32,
    /// `float64`.
    Float64,
    /// `int8`.
    Int8,
    /// `uint8`.
    UInt8,
    /// `int16`.
    Int16,
    /// `uint16`.
    UInt16,
    /// `int32`.
    Int32,
    /// `uint32`.
    UInt32,
    /// `int64`.
    Int64,
    /// `uint64`.
    UInt64,
}

impl Primitive {
    /// From its `.msg` spelling.
    pub fn from_name(name: &str) -> Option<Primitive> {
        Some(match name {
            "bool" => Primitive::Bool,
            "byte" => Primitive::Byte,
            "char" => Primitive::Char,
            "float32" => Primitive::Float32,
            "float64" => Primitive::Float64,
            "int8" => Primitive::Int8,
            "uint8" => Primitive::UInt8,
            "int16" => Primitive::Int16,
            "uint16" => Primitive::UInt16,
            "int32" => Primitive::Int32,
            "uint32" => Primitive::UInt32,
            "int64" => Primitive::Int64,
            "uint64" => Primitive::UInt64,
            _ => return None,
        })
    }

    /// Its `.msg` spelling.
    pub fn name(self) -> &'static str {
        match self {
            Primitive::Bool => "bool",
            Primitive::Byte => "byte",
            Primitive::Char => "char",
            Primitive::Float32 => "float32",
            Primitive::Float64 => "float64",
            Primitive::Int8 => "int8",
            Primitive::UInt8 => "uint8",
            Primitive::Int16 => "int16",
            Primitive::UInt16 => "uint16",
            Primitive::Int32 => "int32",
            Primitive::UInt32 => "uint32",
            Primitive::Int64 => "int64",
            Primitive::UInt64 => "uint64",
        }
    }
}

/// The element type of a field.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ElementType {
    /// A primitive.
    Primitive(Primitive),
    /// `string` or `wstring`, optionally bounded (`string<=N`).
    String {
        /// `wstring`.
        wide: bool,
        /// The bound N of `string<=N`.
        bound: Option<u64>,
    },
    /// A message, by full name `pkg/msg/Name`.
    Message(String),
}

/// Scalar, fixed array or sequence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cardinality {
    /// One value.
    Scalar,
    /// `[N]`.
    Array(u64),
    /// `[<=N]`.
    BoundedSequence(u64),
    /// `[]`.
    Sequence,
}

/// A field declaration.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Field name.
    pub name: String,
    /// Element type.
    pub element: ElementType,
    /// Scalar, array or sequence.
    pub cardinality: Cardinality,
    /// The default value as written, if any.
    pub default: Option<String>,
}

/// A constant declaration `TYPE NAME=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constant {
    /// Constant name.
    pub name: String,
    /// Its type (a primitive or string).
    pub element: ElementType,
    /// The value as written.
    pub value: String,
}

/// A parsed `.msg`.
#[derive(Clone, Debug, PartialEq)]
pub struct MsgSpec {
    /// Full name `pkg/msg/Name`.
    pub type_name: String,
    /// Fields in declaration order (the CDR order).
    pub fields: Vec<Field>,
    /// Constants in declaration order.
    pub constants: Vec<Constant>,
}

/// A `.msg` that does not parse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MsgParseError {
    /// The type name is not `pkg/msg/Name` or `pkg/Name`.
    #[error("bad type name {0:?}: expected pkg/msg/Name")]
    TypeName(String),
    /// A line that is not a declaration.
    #[error("line {line}: {reason}: {text:?}")]
    Line {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: &'static str,
        /// The line.
        text: String,
    },
}

/// Parses the `.msg` text of `type_name` (`pkg/msg/Name` or `pkg/Name`).
pub fn parse(type_name: &str, text: &str) -> Result<MsgSpec, MsgParseError> {
    let full = super::defs::normalize_type_name(type_name)
        .ok_or_else(|| MsgParseError::TypeName(type_name.to_owned()))?;
    let package = full.split('/').next().unwrap_or_default().to_owned();
    let mut spec = MsgSpec {
        type_name: full,
        fields: Vec::new(),
        constants: Vec::new(),
    };
    for (i, raw) in text.lines().enumerate() {
        let err = |reason| MsgParseError::Line {
            line: i + 1,
            reason,
            text: raw.to_owned(),
        };
        let line = strip_comment(raw).trim();
        if line.is_empty() {
            continue;
        }
        let (type_str, rest) = split_token(line);
        let rest = rest.trim_start();
        if rest.is_empty() {
            return Err(err("missing field name"));
        }
        let (element, cardinality) =
            parse_type(type_str, &package).ok_or_else(|| err("bad type"))?;
        // A constant is NAME=VALUE (spaces allowed around '=').
        if let Some((name, value)) = rest.split_once('=')
            && is_identifier(name.trim())
        {
            if cardinality != Cardinality::Scalar || matches!(element, ElementType::Message(_)) {
                return Err(err("a constant must be a primitive or a string"));
            }
            spec.constants.push(Constant {
                name: name.trim().to_owned(),
                element,
                value: value.trim().to_owned(),
            });
            continue;
        }
        let (name, default) = split_token(rest);
        if !is_identifier(name) {
            return Err(err("bad field name"));
        }
        let default = default.trim();
        spec.fields.push(Field {
            name: name.to_owned(),
            element,
            cardinality,
            default: (!default.is_empty()).then(|| default.to_owned()),
        });
    }
    Ok(spec)
}

/// The line up to a `#` that is not inside quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '#') => return &line[..i],
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            _ => {}
        }
    }
    line
}

/// The first whitespace-separated token and the rest.
fn split_token(s: &str) -> (&str, &str) {
    match s.find(char::is_whitespace) {
        Some(i) => (&s[..i], &s[i..]),
        None => (s, ""),
    }
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn parse_type(s: &str, package: &str) -> Option<(ElementType, Cardinality)> {
    let (base, cardinality) = match s.find('[') {
        None => (s, Cardinality::Scalar),
        Some(i) => {
            let inner = s[i + 1..].strip_suffix(']')?;
            let cardinality = if inner.is_empty() {
                Cardinality::Sequence
            } else if let Some(n) = inner.strip_prefix("<=") {
                Cardinality::BoundedSequence(n.parse().ok()?)
            } else {
                Cardinality::Array(inner.parse().ok()?)
            };
            (&s[..i], cardinality)
        }
    };
    if let Some(p) = Primitive::from_name(base) {
        return Some((ElementType::Primitive(p), cardinality));
    }
    for (prefix, wide) in [("string", false), ("wstring", true)] {
        if let Some(rest) = base.strip_prefix(prefix) {
            if rest.is_empty() {
                return Some((ElementType::String { wide, bound: None }, cardinality));
            }
            if let Some(n) = rest.strip_prefix("<=") {
                return Some((
                    ElementType::String {
                        wide,
                        bound: Some(n.parse().ok()?),
                    },
                    cardinality,
                ));
            }
        }
    }
    let parts: Vec<&str> = base.split('/').collect();
    let full = match parts.as_slice() {
        // A bare Header is std_msgs' (the ROS 1 rule rosbags also follows).
        ["Header"] if package != "std_msgs" => "std_msgs/msg/Header".to_owned(),
        [name] => format!("{package}/msg/{name}"),
        [pkg, name] => format!("{pkg}/msg/{name}"),
        [pkg, "msg", name] => format!("{pkg}/msg/{name}"),
        _ => return None,
    };
    full.split('/')
        .all(is_identifier)
        .then_some((ElementType::Message(full), cardinality))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_fields_constants_defaults_and_arrays() {
        let text = "byte OK=0 # ok\nstring  S = \"a#b\"\nfloat64 w 1\nKeyValue[] values\n\
                    float64[36] cov\nstring<=8[<=3] names\nstd_msgs/Header h\n";
        let spec = parse("diagnostic_msgs/DiagnosticStatus", text).unwrap();
        assert_eq!(spec.type_name, "diagnostic_msgs/msg/DiagnosticStatus");
        assert_eq!(spec.constants.len(), 2);
        assert_eq!(spec.constants[1].value, "\"a#b\"");
        let f = &spec.fields;
        assert_eq!(f[0].default.as_deref(), Some("1"));
        assert_eq!(
            f[1].element,
            ElementType::Message("diagnostic_msgs/msg/KeyValue".into())
        );
        assert_eq!(f[1].cardinality, Cardinality::Sequence);
        assert_eq!(f[2].cardinality, Cardinality::Array(36));
        assert_eq!(
            f[3].element,
            ElementType::String {
                wide: false,
                bound: Some(8)
            }
        );
        assert_eq!(f[3].cardinality, Cardinality::BoundedSequence(3));
        assert_eq!(
            f[4].element,
            ElementType::Message("std_msgs/msg/Header".into())
        );
    }

    #[test]
    fn rejects_garbage() {
        assert!(parse("a/B", "float64").is_err());
        assert!(parse("a/B", "floot[x] y").is_err());
        assert!(parse("a/B", "Point[] 1x").is_err());
        assert!(parse("nope", "").is_err());
    }
}
