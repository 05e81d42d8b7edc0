//! rcl's typing of YAML nodes as parameter values: one scalar, or a homogeneous sequence of
//! scalars. Shared by parameter files and `-p` overrides, which report its errors each in
//! their own terms.

use super::scalar::{Scalar, is_null, type_scalar};
use super::value::ParameterValue;
use super::yaml::{CoreTag, Node, Pos, Style};

/// A value that cannot be a parameter; shared with `-p` parsing.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ValueError {
    Null {
        pos: Pos,
        name: String,
    },
    Mixed {
        pos: Pos,
        name: String,
        first: &'static str,
        found: &'static str,
    },
    Empty {
        pos: Pos,
        name: String,
    },
    Nested {
        pos: Pos,
        name: String,
        found: &'static str,
    },
}

/// Types one scalar node; an omitted value is reported at its key.
pub(crate) fn scalar_of(node: &Node, key_pos: Pos, name: &str) -> Result<Scalar, ValueError> {
    let Node::Scalar {
        text,
        style,
        tag,
        pos,
    } = node
    else {
        return Err(ValueError::Nested {
            pos: node.pos(),
            name: name.to_owned(),
            found: node.kind(),
        });
    };
    let quoted = *style == Style::Quoted;
    if is_null(text, quoted, *style == Style::Plain, *tag == CoreTag::Null) {
        // An omitted value has no position of its own worth showing: point at the key.
        let pos = if text.is_empty() { key_pos } else { *pos };
        return Err(ValueError::Null {
            pos,
            name: name.to_owned(),
        });
    }
    Ok(type_scalar(text, quoted, *tag == CoreTag::Str))
}

/// Types a sequence: all elements scalars of one type, at least one (rcl's rules).
pub(crate) fn array_of(
    items: &[Node],
    key_pos: Pos,
    name: &str,
) -> Result<ParameterValue, ValueError> {
    let mut scalars = Vec::with_capacity(items.len());
    for item in items {
        let s = scalar_of(item, item.pos(), name)?;
        if let Some(first) = scalars.first().map(Scalar::type_name)
            && first != s.type_name()
        {
            return Err(ValueError::Mixed {
                pos: item.pos(),
                name: name.to_owned(),
                first,
                found: s.type_name(),
            });
        }
        scalars.push(s);
    }
    let Some(first) = scalars.first() else {
        return Err(ValueError::Empty {
            pos: key_pos,
            name: name.to_owned(),
        });
    };
    // All elements share the first one's type, checked above.
    Ok(match first {
        Scalar::Bool(_) => ParameterValue::BoolArray(
            scalars
                .iter()
                .filter_map(|s| match s {
                    Scalar::Bool(b) => Some(*b),
                    _ => None,
                })
                .collect(),
        ),
        Scalar::Integer(_) => ParameterValue::IntegerArray(
            scalars
                .iter()
                .filter_map(|s| match s {
                    Scalar::Integer(i) => Some(*i),
                    _ => None,
                })
                .collect(),
        ),
        Scalar::Double(_) => ParameterValue::DoubleArray(
            scalars
                .iter()
                .filter_map(|s| match s {
                    Scalar::Double(x) => Some(*x),
                    _ => None,
                })
                .collect(),
        ),
        Scalar::String(_) => ParameterValue::StringArray(
            scalars
                .into_iter()
                .filter_map(|s| match s {
                    Scalar::String(x) => Some(x),
                    _ => None,
                })
                .collect(),
        ),
    })
}
