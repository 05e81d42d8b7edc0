//! Why a parameter file was rejected, and where: `path:line:col` locations, and the checks on
//! keys that every level of a file shares.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

use super::yaml::{Node, Pos};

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

/// The file being read: turns YAML positions into [`FileLocation`]s and checks keys.
pub(super) struct Ctx<'a> {
    pub(super) path: &'a Path,
}

impl Ctx<'_> {
    /// The location of `pos` in this file.
    pub(super) fn at(&self, pos: Pos) -> FileLocation {
        FileLocation {
            path: self.path.to_path_buf(),
            line: pos.line,
            col: pos.col,
        }
    }

    /// The text of a mapping key; rejects empty and non-scalar keys.
    pub(super) fn key<'n>(&self, key: &'n Node) -> Result<&'n str, ParamFileError> {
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
    pub(super) fn check_unique(&self, entries: &[(Node, Node)]) -> Result<(), ParamFileError> {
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
}
