//! ROS 2 parameter files (`--params-file`), with rcl's semantics.
//!
//! Follows `rcl_yaml_param_parser` (structure, typing, node-name validation) and rclcpp's
//! `parameter_map_from` (wildcard matching), with these deliberate differences:
//! duplicate keys in one mapping, and one parameter set twice in one block, are errors
//! (libyaml and rcl silently keep the last); `~`/`null` values are errors (rcl keeps the
//! string `"null"`); keys beside `ros__parameters` are errors; blocks are applied in file
//! order (rcl groups repeated node names at their first occurrence).

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

use super::value::{Origin, Parameter, ParameterValue, Scalar, is_null, type_scalar};
use super::yaml::{CoreTag, Node, Pos, Style, parse_documents};

/// The key under a node name that holds its parameters.
pub const PARAMS_KEY: &str = "ros__parameters";

/// Where in a file an error is: `path:line:col`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileLocation {
    /// The file as given.
    pub path: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
}

impl fmt::Display for FileLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.path.display(), self.line, self.col)
    }
}

/// Why a parameter file was rejected. Every variant but [`ParamFileError::Io`] carries the
/// `path:line:col` of the offending key or value.
#[derive(Debug, thiserror::Error)]
pub enum ParamFileError {
    /// The file could not be read.
    #[error("{}: cannot read parameter file: {source}", path.display())]
    Io {
        /// The file as given.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Not valid YAML, or an alias (rcl: "Will not support aliasing").
    #[error("{at}: malformed YAML: {message}")]
    Syntax {
        /// Position reported by the YAML parser.
        at: FileLocation,
        /// The parser's message.
        message: String,
    },
    /// The document is not a mapping of node names.
    #[error("{at}: expected a mapping of node names at the top level, found {found}")]
    NotNodeMap {
        /// The document's start.
        at: FileLocation,
        /// What was found instead (`a sequence`, `a scalar`).
        found: &'static str,
    },
    /// A node block without `ros__parameters` (rcl: "Cannot have a value before
    /// ros__parameters").
    #[error("{at}: block '{node}' has no 'ros__parameters'{}", found_suffix(found))]
    NoRosParameters {
        /// The node block's key, or the key found where `ros__parameters` was expected.
        at: FileLocation,
        /// The node name so far (`robot/quartic_gait_node`).
        node: String,
        /// The unexpected key, if any.
        found: Option<String>,
    },
    /// `ros__parameters` at the top level (rcl: "There are no node names before
    /// ros__parameters").
    #[error("{at}: 'ros__parameters' needs a node name above it")]
    NoNodeName {
        /// The `ros__parameters` key.
        at: FileLocation,
    },
    /// `ros__parameters` is not a mapping.
    #[error("{at}: 'ros__parameters' of '{node}' must be a mapping, found {found}")]
    ParamsNotMapping {
        /// The `ros__parameters` key.
        at: FileLocation,
        /// The node name.
        node: String,
        /// What was found instead.
        found: &'static str,
    },
    /// A key other than `ros__parameters` next to it in a node block.
    #[error("{at}: key '{key}' next to 'ros__parameters' of '{node}' (put parameters under it)")]
    KeyBesideParams {
        /// The stray key.
        at: FileLocation,
        /// The stray key's text.
        key: String,
        /// The node name.
        node: String,
    },
    /// A node name rcl would reject (it validates namespace and name with rmw's rules).
    #[error("{at}: invalid node name '{name}': {reason}")]
    InvalidNodeName {
        /// The node block's key.
        at: FileLocation,
        /// The full name as written (`robot/node-1`).
        name: String,
        /// The rule broken.
        reason: &'static str,
    },
    /// A key that is empty or not a scalar (rcl: "No key at line").
    #[error("{at}: invalid key: {reason}")]
    InvalidKey {
        /// The key.
        at: FileLocation,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The same key twice in one mapping, or one parameter set twice in one block.
    #[error("{at}: duplicate key '{key}' (first at line {first_line})")]
    DuplicateKey {
        /// The second occurrence.
        at: FileLocation,
        /// The key (for parameters, the full dotted name).
        key: String,
        /// 1-based line of the first occurrence.
        first_line: usize,
    },
    /// A null or empty value (rcl: "No value at line").
    #[error("{at}: null value for parameter '{name}'")]
    NullValue {
        /// The value, or its key when the value is omitted.
        at: FileLocation,
        /// The parameter.
        name: String,
    },
    /// Array elements of different types (rcl: "Sequence should be of same type").
    #[error("{at}: mixed-type array for parameter '{name}' ({first} and {found})")]
    MixedArray {
        /// The first element whose type differs.
        at: FileLocation,
        /// The parameter.
        name: String,
        /// Type of the first element.
        first: &'static str,
        /// Type of the offending element.
        found: &'static str,
    },
    /// `[]`: its element type cannot be inferred (rclcpp: "No parameter value set").
    #[error("{at}: empty array for parameter '{name}' (its type cannot be inferred)")]
    EmptyArray {
        /// The parameter's key.
        at: FileLocation,
        /// The parameter.
        name: String,
    },
    /// An array element that is itself a sequence or mapping.
    #[error("{at}: parameter '{name}': array elements must be scalars, found {found}")]
    NestedArray {
        /// The element.
        at: FileLocation,
        /// The parameter.
        name: String,
        /// What was found.
        found: &'static str,
    },
}

fn found_suffix(found: &Option<String>) -> String {
    match found {
        Some(k) => format!(" (found '{k}'; parameters go under 'ros__parameters')"),
        None => String::new(),
    }
}

impl ParamFileError {
    /// The location, if the error has one (all but `Io`).
    pub fn location(&self) -> Option<&FileLocation> {
        match self {
            Self::Io { .. } => None,
            Self::Syntax { at, .. }
            | Self::NotNodeMap { at, .. }
            | Self::NoRosParameters { at, .. }
            | Self::NoNodeName { at }
            | Self::ParamsNotMapping { at, .. }
            | Self::KeyBesideParams { at, .. }
            | Self::InvalidNodeName { at, .. }
            | Self::InvalidKey { at, .. }
            | Self::DuplicateKey { at, .. }
            | Self::NullValue { at, .. }
            | Self::MixedArray { at, .. }
            | Self::EmptyArray { at, .. }
            | Self::NestedArray { at, .. } => Some(at),
        }
    }
}

/// One `ros__parameters` block: the node name as written and its parameters.
struct Block {
    /// With a leading `/` added, as rclcpp does before matching.
    name: String,
    params: Vec<Parameter>,
}

/// The node name so far: keys joined by `/` (rcl's nested-namespace form).
fn join(prefix: &[(String, Pos)]) -> String {
    prefix
        .iter()
        .map(|(s, _)| s.as_str())
        .collect::<Vec<_>>()
        .join("/")
}

struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    fn at(&self, pos: Pos) -> FileLocation {
        FileLocation {
            path: self.path.to_path_buf(),
            line: pos.line,
            col: pos.col,
        }
    }

    /// The text of a mapping key; rejects empty and non-scalar keys.
    fn key<'n>(&self, key: &'n Node) -> Result<&'n str, ParamFileError> {
        match key {
            Node::Scalar { text, .. } if !text.is_empty() => Ok(text),
            Node::Scalar { pos, .. } => Err(ParamFileError::InvalidKey {
                at: self.at(*pos),
                reason: "empty key",
            }),
            other => Err(ParamFileError::InvalidKey {
                at: self.at(other.pos()),
                reason: "keys must be scalars",
            }),
        }
    }

    /// Rejects the second occurrence of a key in one mapping.
    fn check_unique(&self, entries: &[(Node, Node)]) -> Result<(), ParamFileError> {
        let mut seen: HashMap<&str, usize> = HashMap::new();
        for (k, _) in entries {
            let text = self.key(k)?;
            if let Some(&first_line) = seen.get(text) {
                return Err(ParamFileError::DuplicateKey {
                    at: self.at(k.pos()),
                    key: text.to_owned(),
                    first_line,
                });
            }
            seen.insert(text, k.pos().line);
        }
        Ok(())
    }

    /// Walks the node-name levels down to each `ros__parameters`.
    fn walk_nodes(
        &self,
        entries: &[(Node, Node)],
        prefix: &mut Vec<(String, Pos)>,
        out: &mut Vec<Block>,
    ) -> Result<(), ParamFileError> {
        self.check_unique(entries)?;
        let params_entry = entries
            .iter()
            .find(|(k, _)| matches!(k, Node::Scalar { text, .. } if text == PARAMS_KEY));
        if let Some((k, v)) = params_entry {
            let Some(&(_, node_pos)) = prefix.last() else {
                return Err(ParamFileError::NoNodeName {
                    at: self.at(k.pos()),
                });
            };
            let name = join(prefix);
            if let Some((stray, _)) = entries.iter().find(|(k2, _)| !std::ptr::eq(k2, k)) {
                return Err(ParamFileError::KeyBesideParams {
                    at: self.at(stray.pos()),
                    key: self.key(stray)?.to_owned(),
                    node: name,
                });
            }
            validate_yaml_node_name(&name).map_err(|reason| ParamFileError::InvalidNodeName {
                at: self.at(node_pos),
                name: name.clone(),
                reason,
            })?;
            let Node::Map {
                entries: params, ..
            } = v
            else {
                return Err(ParamFileError::ParamsNotMapping {
                    at: self.at(k.pos()),
                    node: name,
                    found: v.kind(),
                });
            };
            let mut block = Vec::new();
            let mut seen = HashMap::new();
            self.flatten(params, "", &mut block, &mut seen)?;
            let name = if name.starts_with('/') {
                name
            } else {
                format!("/{name}")
            };
            out.push(Block {
                name,
                params: block,
            });
            return Ok(());
        }
        if entries.is_empty()
            && let Some((_, pos)) = prefix.last()
        {
            return Err(ParamFileError::NoRosParameters {
                at: self.at(*pos),
                node: join(prefix),
                found: None,
            });
        }
        for (k, v) in entries {
            let key = self.key(k)?;
            match v {
                Node::Map { entries: inner, .. } => {
                    prefix.push((key.to_owned(), k.pos()));
                    let r = self.walk_nodes(inner, prefix, out);
                    prefix.pop();
                    r?;
                }
                _ if prefix.is_empty() => {
                    return Err(ParamFileError::NoRosParameters {
                        at: self.at(k.pos()),
                        node: key.to_owned(),
                        found: None,
                    });
                }
                _ => {
                    return Err(ParamFileError::NoRosParameters {
                        at: self.at(k.pos()),
                        node: join(prefix),
                        found: Some(key.to_owned()),
                    });
                }
            }
        }
        Ok(())
    }

    /// Flattens nested maps under `ros__parameters` into dotted names (as rcl does).
    fn flatten(
        &self,
        entries: &[(Node, Node)],
        prefix: &str,
        out: &mut Vec<Parameter>,
        seen: &mut HashMap<String, usize>,
    ) -> Result<(), ParamFileError> {
        self.check_unique(entries)?;
        for (k, v) in entries {
            let key = self.key(k)?;
            let name = if prefix.is_empty() {
                key.to_owned()
            } else {
                format!("{prefix}.{key}")
            };
            let value = match v {
                Node::Map { entries: inner, .. } => {
                    self.flatten(inner, &name, out, seen)?;
                    continue;
                }
                Node::Scalar { .. } => self.scalar(v, k.pos(), &name)?.into_value(),
                Node::Seq { items, .. } => self.array(items, k.pos(), &name)?,
            };
            if let Some(&first_line) = seen.get(&name) {
                return Err(ParamFileError::DuplicateKey {
                    at: self.at(k.pos()),
                    key: name,
                    first_line,
                });
            }
            seen.insert(name.clone(), k.pos().line);
            out.push(Parameter {
                name,
                value,
                origin: Origin::File {
                    path: self.path.to_path_buf(),
                    line: k.pos().line,
                },
            });
        }
        Ok(())
    }

    fn scalar(&self, node: &Node, key_pos: Pos, name: &str) -> Result<Scalar, ParamFileError> {
        scalar_of(node, key_pos, name).map_err(|e| self.value_error(e))
    }

    fn array(
        &self,
        items: &[Node],
        key_pos: Pos,
        name: &str,
    ) -> Result<ParameterValue, ParamFileError> {
        array_of(items, key_pos, name).map_err(|e| self.value_error(e))
    }

    fn value_error(&self, e: ValueError) -> ParamFileError {
        match e {
            ValueError::Null { pos, name } => ParamFileError::NullValue {
                at: self.at(pos),
                name,
            },
            ValueError::Mixed {
                pos,
                name,
                first,
                found,
            } => ParamFileError::MixedArray {
                at: self.at(pos),
                name,
                first,
                found,
            },
            ValueError::Empty { pos, name } => ParamFileError::EmptyArray {
                at: self.at(pos),
                name,
            },
            ValueError::Nested { pos, name, found } => ParamFileError::NestedArray {
                at: self.at(pos),
                name,
                found,
            },
        }
    }
}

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

/// rcl's `_validate_name`: `/**` as a whole, else namespace (`/**` allowed) and node name
/// (`*` allowed) are checked with rmw's rules; a relative namespace is made absolute.
fn validate_yaml_node_name(name: &str) -> Result<(), &'static str> {
    if name == "/**" {
        return Ok(());
    }
    let (ns, node) = match name.rfind('/') {
        None => (None, name),
        Some(i) => (Some(&name[..i]), &name[i + 1..]),
    };
    if let Some(ns) = ns {
        let abs = if ns.starts_with('/') {
            ns.to_owned()
        } else {
            format!("/{ns}")
        };
        if abs != "/**" {
            super::args::validate_namespace(&abs)?;
        }
    }
    if node != "*" {
        super::args::validate_node_name(node)?;
    }
    Ok(())
}

/// rclcpp's matching of a YAML node name against a node's fully qualified name: `/*` is one
/// namespace level or the name (`(/\w+)`), `/**` any number of levels (`(/\w+)*`), anything
/// else literal. A name without a leading `/` is rooted (`node` matches only `/node`).
pub fn node_name_matches(pattern: &str, node_fqn: &str) -> bool {
    #[derive(Clone, Copy)]
    enum Tok {
        Lit(u8),
        One,
        Many,
    }
    let pattern = if pattern.starts_with('/') {
        pattern.to_owned()
    } else {
        format!("/{pattern}")
    };
    let fqn = if node_fqn.starts_with('/') {
        node_fqn.to_owned()
    } else {
        format!("/{node_fqn}")
    };
    let p = pattern.as_bytes();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < p.len() {
        if p[i] == b'/' && p.get(i + 1) == Some(&b'*') {
            if p.get(i + 2) == Some(&b'*') {
                toks.push(Tok::Many);
                i += 3;
            } else {
                toks.push(Tok::One);
                i += 2;
            }
        } else {
            toks.push(Tok::Lit(p[i]));
            i += 1;
        }
    }
    let s = fqn.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    // m[t][j]: toks[t..] matches s[j..]. Filled from the end, no recursion.
    let (nt, ns) = (toks.len(), s.len());
    let mut m = vec![vec![false; ns + 1]; nt + 1];
    m[nt][ns] = true;
    for t in (0..nt).rev() {
        for j in (0..=ns).rev() {
            // Ends k of one "/\w+" group starting at j.
            let group_ends = || {
                let ok = s.get(j) == Some(&b'/');
                (j + 2..=ns).take_while(move |&k| ok && word(s[k - 1]))
            };
            m[t][j] = match toks[t] {
                Tok::Lit(c) => s.get(j) == Some(&c) && m[t + 1][j + 1],
                Tok::One => group_ends().any(|k| m[t + 1][k]),
                Tok::Many => m[t + 1][j] || group_ends().any(|k| m[t][k]),
            };
        }
    }
    m[0][0]
}

/// Parses a parameter file and returns the parameters of every block matching `node_fqn`
/// (`/quartic_gait_node`, `/robot/quartic_gait_node`; a missing leading `/` is added), in
/// file order, a later block overriding an earlier one (the value moves, the position of first
/// appearance stays). The whole file is validated, as rcl does, matching or not.
pub fn parse_params_file(
    text: &str,
    path: &Path,
    node_fqn: &str,
) -> Result<Vec<Parameter>, ParamFileError> {
    let ctx = Ctx { path };
    let docs = parse_documents(text).map_err(|e| ParamFileError::Syntax {
        at: ctx.at(e.pos),
        message: e.message,
    })?;
    let mut blocks = Vec::new();
    for doc in &docs {
        let Node::Map { entries, .. } = doc else {
            return Err(ParamFileError::NotNodeMap {
                at: ctx.at(doc.pos()),
                found: doc.kind(),
            });
        };
        ctx.walk_nodes(entries, &mut Vec::new(), &mut blocks)?;
    }
    let mut out: Vec<Parameter> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    for block in blocks {
        if !node_name_matches(&block.name, node_fqn) {
            continue;
        }
        for p in block.params {
            match index.get(&p.name) {
                Some(&i) => out[i] = p,
                None => {
                    index.insert(p.name.clone(), out.len());
                    out.push(p);
                }
            }
        }
    }
    Ok(out)
}

/// Reads `path` and calls [`parse_params_file`].
pub fn load_params_file(path: &Path, node_fqn: &str) -> Result<Vec<Parameter>, ParamFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| ParamFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_params_file(&text, path, node_fqn)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wildcards_like_rclcpp() {
        assert!(node_name_matches("/**", "/node"));
        assert!(node_name_matches("/**", "/a/b/node"));
        assert!(node_name_matches("/**/node", "/node"));
        assert!(node_name_matches("/**/node", "/a/b/node"));
        assert!(!node_name_matches("/**/node", "/a/other"));
        assert!(!node_name_matches("/**/node", "/a/xnode"));
        assert!(node_name_matches("/ns/*", "/ns/node"));
        assert!(!node_name_matches("/ns/*", "/ns/a/node"));
        assert!(!node_name_matches("/ns/*", "/other/node"));
        assert!(node_name_matches("/**/*", "/x"));
        assert!(node_name_matches("node", "/node"));
        assert!(!node_name_matches("node", "/robot/node"));
        assert!(node_name_matches("robot/node", "/robot/node"));
        assert!(node_name_matches("/robot/node", "robot/node"));
        assert!(!node_name_matches("/robot/node", "/robot/node2"));
    }

    #[test]
    fn yaml_node_names_validated_like_rcl() {
        assert!(validate_yaml_node_name("/**").is_ok());
        assert!(validate_yaml_node_name("/**/node").is_ok());
        assert!(validate_yaml_node_name("/ns/*").is_ok());
        assert!(validate_yaml_node_name("robot/node").is_ok());
        assert!(validate_yaml_node_name("node-1").is_err());
        assert!(validate_yaml_node_name("/a/**/node").is_err());
        assert!(validate_yaml_node_name("1node").is_err());
    }
}
