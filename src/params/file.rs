//! ROS 2 parameter files (`--params-file`), with rcl's semantics: each matching node block's
//! `ros__parameters`, nested maps flattened to dotted names, values typed as rcl types them.
//!
//! Follows `rcl_yaml_param_parser` (structure, typing, node-name validation) and rclcpp's
//! `parameter_map_from` (wildcard matching), with these deliberate differences:
//! duplicate keys in one mapping, and one parameter set twice in one block, are errors
//! (libyaml and rcl silently keep the last); `~`/`null` values are errors (rcl keeps the
//! string `"null"`); keys beside `ros__parameters` are errors; blocks are applied in file
//! order (rcl groups repeated node names at their first occurrence).

use std::collections::HashMap;
use std::path::Path;

use super::file_error::{Ctx, ParamFileError};
use super::node_blocks::{node_name_matches, walk_blocks};
use super::value::{Origin, Parameter};
use super::yaml::{Node, parse_documents};
use super::yaml_value::{ValueError, array_of, scalar_of};

/// One `ros__parameters` block: the node name as written and its parameters.
struct Block {
    /// With a leading `/` added, as rclcpp does before matching.
    name: String,
    params: Vec<Parameter>,
}

/// Flattens nested maps under `ros__parameters` into dotted names (as rcl does).
fn flatten(
    ctx: &Ctx<'_>,
    entries: &[(Node, Node)],
    prefix: &str,
    out: &mut Vec<Parameter>,
    seen: &mut HashMap<String, usize>,
) -> Result<(), ParamFileError> {
    ctx.check_unique(entries)?;
    for (k, v) in entries {
        let key = ctx.key(k)?;
        let name = if prefix.is_empty() {
            key.to_owned()
        } else {
            format!("{prefix}.{key}")
        };
        let value = match v {
            Node::Map { entries: inner, .. } => {
                flatten(ctx, inner, &name, out, seen)?;
                continue;
            }
            Node::Scalar { .. } => scalar_of(v, k.pos(), &name)
                .map_err(|e| value_error(ctx, e))?
                .into_value(),
            Node::Seq { items, .. } => {
                array_of(items, k.pos(), &name).map_err(|e| value_error(ctx, e))?
            }
        };
        if let Some(&first_line) = seen.get(&name) {
            return Err(ParamFileError::DuplicateKey {
                at: ctx.at(k.pos()),
                key: name,
                first_line,
            });
        }
        seen.insert(name.clone(), k.pos().line);
        out.push(Parameter {
            name,
            value,
            origin: Origin::File {
                path: ctx.path.to_path_buf(),
                line: k.pos().line,
            },
        });
    }
    Ok(())
}

/// A value that cannot be a parameter, located in the file.
fn value_error(ctx: &Ctx<'_>, e: ValueError) -> ParamFileError {
    match e {
        ValueError::Null { pos, name } => ParamFileError::NullValue {
            at: ctx.at(pos),
            name,
        },
        ValueError::Mixed {
            pos,
            name,
            first,
            found,
        } => ParamFileError::MixedArray {
            at: ctx.at(pos),
            name,
            first,
            found,
        },
        ValueError::Empty { pos, name } => ParamFileError::EmptyArray {
            at: ctx.at(pos),
            name,
        },
        ValueError::Nested { pos, name, found } => ParamFileError::NestedArray {
            at: ctx.at(pos),
            name,
            found,
        },
    }
}

/// Parses a parameter file and returns the parameters of every block matching `node_fqn`
/// (`/quartic_gait_node`, `/robot/quartic_gait_node`; a missing leading `/` is added), in
/// file order, a later block overriding an earlier one (the value moves, the position of first
/// appearance stays). The whole file is validated, as rcl does, matching or not.
///
/// ```
/// use quartic_gait::params::{ParameterValue, parse_params_file};
/// use std::path::Path;
///
/// let yaml = "\
/// /**:
///   ros__parameters:
///     mass: 60
///     gains:
///       kp: 1.5e3
/// robot/quartic_gait_node:
///   ros__parameters:
///     mass: 70.5
/// ";
/// let path = Path::new("gait.yaml");
/// let p = parse_params_file(yaml, path, "/robot/quartic_gait_node")?;
/// // Both blocks match: the second one's `mass` wins and keeps the first one's place.
/// assert_eq!(p.len(), 2);
/// assert_eq!((p[0].name.as_str(), &p[0].value), ("mass", &ParameterValue::Double(70.5)));
/// assert_eq!(p[0].origin.to_string(), "gait.yaml:8");
/// assert_eq!((p[1].name.as_str(), &p[1].value), ("gains.kp", &ParameterValue::Double(1500.0)));
///
/// let bad = parse_params_file("n:\n  ros__parameters:\n    x: ~\n", path, "/n").unwrap_err();
/// assert_eq!(bad.to_string(), "gait.yaml:3:8: null value for parameter 'x'");
/// # Ok::<(), quartic_gait::params::ParamFileError>(())
/// ```
pub fn parse_params_file(
    text: &str,
    path: &Path,
    node_fqn: &str,
) -> Result<Vec<Parameter>, ParamFileError> {
    read_params_file(text, path, node_fqn).map(|f| f.params)
}

/// What a parameter file holds for one node: its parameters (as [`parse_params_file`]) and the
/// names of every node-name block in it, to tell a file that addresses another node (which
/// applies nothing, as in rcl) from one that sets nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamsFile {
    /// The parameters of the blocks that match the node.
    pub params: Vec<Parameter>,
    /// Every block's node name (with a leading `/`), in file order.
    pub blocks: Vec<String>,
    /// Whether any block matched the node.
    pub matched: bool,
}

/// Parses a parameter file for the node `node_fqn`; see [`parse_params_file`].
pub fn read_params_file(
    text: &str,
    path: &Path,
    node_fqn: &str,
) -> Result<ParamsFile, ParamFileError> {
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
        walk_blocks(&ctx, entries, &mut |name, entries| {
            let mut params = Vec::new();
            flatten(&ctx, entries, "", &mut params, &mut HashMap::new())?;
            blocks.push(Block { name, params });
            Ok(())
        })?;
    }
    let mut out: Vec<Parameter> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    let names: Vec<String> = blocks.iter().map(|b| b.name.clone()).collect();
    let mut matched = false;
    for block in blocks {
        if !node_name_matches(&block.name, node_fqn) {
            continue;
        }
        matched = true;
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
    Ok(ParamsFile {
        params: out,
        blocks: names,
        matched,
    })
}

/// Reads `path` and calls [`parse_params_file`].
pub fn load_params_file(path: &Path, node_fqn: &str) -> Result<Vec<Parameter>, ParamFileError> {
    open_params_file(path, node_fqn).map(|f| f.params)
}

/// Reads `path` and calls [`read_params_file`].
pub fn open_params_file(path: &Path, node_fqn: &str) -> Result<ParamsFile, ParamFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| ParamFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_params_file(&text, path, node_fqn)
}
