//! REP-2011 type hashes: `RIHS01_<sha256 hex>` of a type's description.
//!
//! The description is that of `type_description_interfaces/msg/TypeDescription`: the type's
//! fields (name, `FieldType` id, capacity, string capacity, nested type name) and every type it
//! references, transitively, sorted by name. The hash is SHA-256 of its JSON as
//! `rosidl_generator_type_description` writes it (Python `json.dumps` with `", "` and `": "`
//! separators; no defaults, constants or comments).
//!
//! Type ids follow the IDL that rosidl makes of a `.msg`: `byte` is `octet` (BYTE = 16) and
//! `char` is `uint8` (UINT8 = 3). (rosbags maps `char` to CHAR = 13; no type here has a `char`.)

use super::defs;
use super::msgspec::{self, Cardinality, ElementType, MsgParseError, Primitive};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Why a type hash cannot be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TypeHashError {
    /// No definition for this type (or one it references).
    #[error("no .msg definition for {0}")]
    UnknownType(String),
    /// A definition does not parse.
    #[error("{type_name}: {source}")]
    Parse {
        /// The type whose `.msg` failed.
        type_name: String,
        /// The parse error.
        source: MsgParseError,
    },
}

/// `type_description_interfaces/msg/FieldType` of one field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldType {
    /// `FIELD_TYPE_*` id: element id, +48 for `[N]`, +96 for `[<=N]`, +144 for `[]`.
    pub type_id: u8,
    /// N of `[N]` or `[<=N]`, else 0.
    pub capacity: u64,
    /// N of `string<=N`, else 0.
    pub string_capacity: u64,
    /// `pkg/msg/Name` of a nested type, else empty.
    pub nested_type_name: String,
}

/// `type_description_interfaces/msg/Field` without its default value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldDescription {
    /// Field name.
    pub name: String,
    /// Field type.
    pub field_type: FieldType,
}

/// `type_description_interfaces/msg/IndividualTypeDescription`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndividualTypeDescription {
    /// `pkg/msg/Name`.
    pub type_name: String,
    /// Fields in order.
    pub fields: Vec<FieldDescription>,
}

/// `type_description_interfaces/msg/TypeDescription`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypeDescription {
    /// The type itself.
    pub type_description: IndividualTypeDescription,
    /// Every referenced type, transitively, sorted by name.
    pub referenced_type_descriptions: Vec<IndividualTypeDescription>,
}

/// `FIELD_TYPE_NESTED_TYPE`.
const NESTED_TYPE: u8 = 1;

fn primitive_id(p: Primitive) -> u8 {
    match p {
        Primitive::Int8 => 2,
        Primitive::UInt8 | Primitive::Char => 3,
        Primitive::Int16 => 4,
        Primitive::UInt16 => 5,
        Primitive::Int32 => 6,
        Primitive::UInt32 => 7,
        Primitive::Int64 => 8,
        Primitive::UInt64 => 9,
        Primitive::Float32 => 10,
        Primitive::Float64 => 11,
        Primitive::Bool => 15,
        Primitive::Byte => 16,
    }
}

fn field_type(element: &ElementType, cardinality: Cardinality) -> FieldType {
    let (base, string_capacity, nested_type_name) = match element {
        ElementType::Primitive(p) => (primitive_id(*p), 0, String::new()),
        ElementType::String { wide, bound: None } => {
            (if *wide { 18 } else { 17 }, 0, String::new())
        }
        ElementType::String {
            wide,
            bound: Some(n),
        } => (if *wide { 22 } else { 21 }, *n, String::new()),
        ElementType::Message(name) => (NESTED_TYPE, 0, name.clone()),
    };
    let (offset, capacity) = match cardinality {
        Cardinality::Scalar => (0, 0),
        Cardinality::Array(n) => (48, n),
        Cardinality::BoundedSequence(n) => (96, n),
        Cardinality::Sequence => (144, 0),
    };
    FieldType {
        type_id: base + offset,
        capacity,
        string_capacity,
        nested_type_name,
    }
}

/// The description of `type_name`, with `.msg` texts from `lookup` (by `pkg/msg/Name`).
pub fn type_description_with<'a, F>(
    type_name: &str,
    lookup: F,
) -> Result<TypeDescription, TypeHashError>
where
    F: Fn(&str) -> Option<&'a str>,
{
    let root = defs::normalize_type_name(type_name)
        .ok_or_else(|| TypeHashError::UnknownType(type_name.to_owned()))?;
    let mut done: BTreeMap<String, IndividualTypeDescription> = BTreeMap::new();
    let mut todo = vec![root.clone()];
    while let Some(name) = todo.pop() {
        if done.contains_key(&name) {
            continue;
        }
        let text = lookup(&name).ok_or_else(|| TypeHashError::UnknownType(name.clone()))?;
        let spec = msgspec::parse(&name, text).map_err(|source| TypeHashError::Parse {
            type_name: name.clone(),
            source,
        })?;
        let mut fields: Vec<FieldDescription> = spec
            .fields
            .iter()
            .map(|f| FieldDescription {
                name: f.name.clone(),
                field_type: field_type(&f.element, f.cardinality),
            })
            .collect();
        if fields.is_empty() {
            // rosidl gives an empty message one placeholder member.
            fields.push(FieldDescription {
                name: "structure_needs_at_least_one_member".to_owned(),
                field_type: field_type(
                    &ElementType::Primitive(Primitive::UInt8),
                    Cardinality::Scalar,
                ),
            });
        }
        for f in &fields {
            if !f.field_type.nested_type_name.is_empty() {
                todo.push(f.field_type.nested_type_name.clone());
            }
        }
        done.insert(
            name.clone(),
            IndividualTypeDescription {
                type_name: name,
                fields,
            },
        );
    }
    let type_description = done.remove(&root).ok_or(TypeHashError::UnknownType(root))?;
    Ok(TypeDescription {
        type_description,
        referenced_type_descriptions: done.into_values().collect(),
    })
}

/// The description of `type_name`, with the definitions of [`defs`].
pub fn type_description(type_name: &str) -> Result<TypeDescription, TypeHashError> {
    type_description_with(type_name, defs::definition)
}

impl TypeDescription {
    /// The JSON that is hashed, exactly as `rosidl_generator_type_description` writes it.
    pub fn to_hash_json(&self) -> String {
        let mut out = String::from("{\"type_description\": ");
        write_individual(&mut out, &self.type_description);
        out.push_str(", \"referenced_type_descriptions\": [");
        for (i, t) in self.referenced_type_descriptions.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            write_individual(&mut out, t);
        }
        out.push_str("]}");
        out
    }

    /// `RIHS01_` and the lowercase hex SHA-256 of [`Self::to_hash_json`].
    pub fn rihs01(&self) -> String {
        let digest = Sha256::digest(self.to_hash_json().as_bytes());
        let mut out = String::with_capacity(7 + 64);
        out.push_str("RIHS01_");
        for b in digest {
            let _ = write!(out, "{b:02x}");
        }
        out
    }
}

fn write_individual(out: &mut String, t: &IndividualTypeDescription) {
    out.push_str("{\"type_name\": ");
    write_json_string(out, &t.type_name);
    out.push_str(", \"fields\": [");
    for (i, f) in t.fields.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str("{\"name\": ");
        write_json_string(out, &f.name);
        let ft = &f.field_type;
        let _ = write!(
            out,
            ", \"type\": {{\"type_id\": {}, \"capacity\": {}, \"string_capacity\": {}, \"nested_type_name\": ",
            ft.type_id, ft.capacity, ft.string_capacity
        );
        write_json_string(out, &ft.nested_type_name);
        out.push_str("}}");
    }
    out.push_str("]}");
}

/// A JSON string as Python's `json.dumps` (ensure_ascii) writes it.
fn write_json_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            c if (c as u32) < 0x20 || (c as u32) > 0x7e => {
                let mut units = [0u16; 2];
                for u in c.encode_utf16(&mut units) {
                    let _ = write!(out, "\\u{u:04x}");
                }
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// The `RIHS01_…` hash of `type_name` (`pkg/msg/Name`), from the definitions of [`defs`].
pub fn rihs01(type_name: &str) -> Result<String, TypeHashError> {
    Ok(type_description(type_name)?.rihs01())
}

/// The `RIHS01_…` hash of `type_name`, with `.msg` texts from `lookup` (by `pkg/msg/Name`).
pub fn rihs01_with<'a, F>(type_name: &str, lookup: F) -> Result<String, TypeHashError>
where
    F: Fn(&str) -> Option<&'a str>,
{
    Ok(type_description_with(type_name, lookup)?.rihs01())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_layout_of_a_small_type() {
        let lookup = |n: &str| match n {
            "a/msg/A" => Some("b/B[<=3] bs\nstring<=5 s\n"),
            "b/msg/B" => Some(""),
            _ => None,
        };
        let d = type_description_with("a/A", lookup).unwrap();
        assert_eq!(
            d.to_hash_json(),
            "{\"type_description\": {\"type_name\": \"a/msg/A\", \"fields\": [\
             {\"name\": \"bs\", \"type\": {\"type_id\": 97, \"capacity\": 3, \"string_capacity\": 0, \
             \"nested_type_name\": \"b/msg/B\"}}, \
             {\"name\": \"s\", \"type\": {\"type_id\": 21, \"capacity\": 0, \"string_capacity\": 5, \
             \"nested_type_name\": \"\"}}]}, \
             \"referenced_type_descriptions\": [{\"type_name\": \"b/msg/B\", \"fields\": [\
             {\"name\": \"structure_needs_at_least_one_member\", \"type\": {\"type_id\": 3, \
             \"capacity\": 0, \"string_capacity\": 0, \"nested_type_name\": \"\"}}]}]}"
        );
        assert!(matches!(
            type_description_with("a/A", |_| None),
            Err(TypeHashError::UnknownType(_))
        ));
    }

    #[test]
    fn json_strings_escape_like_python() {
        let mut s = String::new();
        write_json_string(&mut s, "a\"\\\u{1}é");
        assert_eq!(s, "\"a\\\"\\\\\\u0001\\u00e9\"");
    }
}
