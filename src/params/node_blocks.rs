//! The node-name blocks of a parameter file: the levels of node names down to each
//! `ros__parameters`, validated as rcl does, and rclcpp's wildcard matching of a block's name
//! against a node.

use super::file_error::{Ctx, ParamFileError};
use super::names::{validate_namespace, validate_node_name};
use super::yaml::{Node, Pos};

/// The key under a node name that holds its parameters.
pub const PARAMS_KEY: &str = "ros__parameters";

/// What is done with each `ros__parameters` block, in file order: its node name (a leading
/// `/` added, as rclcpp does before matching) and the entries of its mapping.
pub(super) type OnBlock<'f> = dyn FnMut(String, &[(Node, Node)]) -> Result<(), ParamFileError> + 'f;

/// Walks the node-name levels of one document's top-level mapping down to each
/// `ros__parameters`, calling `on_block` for each as it is reached.
pub(super) fn walk_blocks(
    ctx: &Ctx<'_>,
    entries: &[(Node, Node)],
    on_block: &mut OnBlock<'_>,
) -> Result<(), ParamFileError> {
    walk_nodes(ctx, entries, &mut Vec::new(), on_block)
}

/// The node name so far: keys joined by `/` (rcl's nested-namespace form).
fn join(prefix: &[(String, Pos)]) -> String {
    prefix
        .iter()
        .map(|(s, _)| s.as_str())
        .collect::<Vec<_>>()
        .join("/")
}

/// Walks the node-name levels down to each `ros__parameters`.
fn walk_nodes(
    ctx: &Ctx<'_>,
    entries: &[(Node, Node)],
    prefix: &mut Vec<(String, Pos)>,
    on_block: &mut OnBlock<'_>,
) -> Result<(), ParamFileError> {
    ctx.check_unique(entries)?;
    let params_entry = entries
        .iter()
        .find(|(k, _)| matches!(k, Node::Scalar { text, .. } if text == PARAMS_KEY));
    if let Some((k, v)) = params_entry {
        let Some(&(_, node_pos)) = prefix.last() else {
            return Err(ParamFileError::NoNodeName {
                at: ctx.at(k.pos()),
            });
        };
        let name = join(prefix);
        if let Some((stray, _)) = entries.iter().find(|(k2, _)| !std::ptr::eq(k2, k)) {
            return Err(ParamFileError::KeyBesideParams {
                at: ctx.at(stray.pos()),
                key: ctx.key(stray)?.to_owned(),
                node: name,
            });
        }
        validate_yaml_node_name(&name).map_err(|reason| ParamFileError::InvalidNodeName {
            at: ctx.at(node_pos),
            name: name.clone(),
            reason,
        })?;
        let Node::Map {
            entries: params, ..
        } = v
        else {
            return Err(ParamFileError::ParamsNotMapping {
                at: ctx.at(k.pos()),
                node: name,
                found: v.kind(),
            });
        };
        let name = if name.starts_with('/') {
            name
        } else {
            format!("/{name}")
        };
        return on_block(name, params);
    }
    if entries.is_empty()
        && let Some((_, pos)) = prefix.last()
    {
        return Err(ParamFileError::NoRosParameters {
            at: ctx.at(*pos),
            node: join(prefix),
            found: None,
        });
    }
    for (k, v) in entries {
        let key = ctx.key(k)?;
        match v {
            Node::Map { entries: inner, .. } => {
                prefix.push((key.to_owned(), k.pos()));
                let r = walk_nodes(ctx, inner, prefix, on_block);
                prefix.pop();
                r?;
            }
            _ if prefix.is_empty() => {
                return Err(ParamFileError::NoRosParameters {
                    at: ctx.at(k.pos()),
                    node: key.to_owned(),
                    found: None,
                });
            }
            _ => {
                return Err(ParamFileError::NoRosParameters {
                    at: ctx.at(k.pos()),
                    node: join(prefix),
                    found: Some(key.to_owned()),
                });
            }
        }
    }
    Ok(())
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
            validate_namespace(&abs)?;
        }
    }
    if node != "*" {
        validate_node_name(node)?;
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
