//! `-r [node:]from:=to` remapping rules, and how they resolve a node's name, its namespace and
//! the topic and service names it uses, as rcl does.

use super::names::{expand_name, validate_namespace, validate_node_name, validate_remap_name};

/// One `-r [node:]from:=to` rule. `from` is `__node` (also written `__name`) or `__ns` for the
/// node-name and namespace rules, else a topic/service name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remap {
    /// The node the rule is restricted to (`nodename:from:=to`), matched against the node's name.
    pub node: Option<String>,
    /// The name to replace (relative, absolute or `~/private`), or `__node`/`__ns`.
    pub from: String,
    /// The replacement (for `__ns`, normalised to an absolute namespace).
    pub to: String,
}

impl Remap {
    /// Parses `[node:]from:=to`, including `__node`/`__name` and `__ns`; the error is the
    /// reason it was rejected.
    pub(super) fn parse(arg: &str) -> Result<Remap, String> {
        let Some((lhs, to)) = arg.split_once(":=") else {
            return Err("expected from:=to".into());
        };
        let (node, from) = match lhs.split_once(':') {
            Some((node, from)) => {
                validate_node_name(node).map_err(|r| format!("invalid node name '{node}': {r}"))?;
                (Some(node.to_owned()), from)
            }
            None => (None, lhs),
        };
        let (from, to) = match from {
            "__node" | "__name" => {
                validate_node_name(to).map_err(|r| format!("invalid node name '{to}': {r}"))?;
                ("__node".to_owned(), to.to_owned())
            }
            "__ns" => {
                // rcl/rclcpp make a relative namespace absolute.
                let ns = if to.starts_with('/') {
                    to.to_owned()
                } else {
                    format!("/{to}")
                };
                validate_namespace(&ns).map_err(|r| format!("invalid namespace '{to}': {r}"))?;
                ("__ns".to_owned(), ns)
            }
            _ => {
                validate_remap_name(from).map_err(|r| format!("invalid name '{from}': {r}"))?;
                validate_remap_name(to).map_err(|r| format!("invalid name '{to}': {r}"))?;
                (from.to_owned(), to.to_owned())
            }
        };
        Ok(Remap { node, from, to })
    }
}

/// The `to` of the first `from` rule (`__node` or `__ns`) that applies to the node created as
/// `node_name`.
pub(super) fn first_rule<'a>(remaps: &'a [Remap], from: &str, node_name: &str) -> Option<&'a str> {
    remaps
        .iter()
        .find(|r| r.from == from && r.node.as_deref().is_none_or(|n| n == node_name))
        .map(|r| r.to.as_str())
}

/// `name` expanded for the node `node` in the namespace `ns`, then replaced by the first topic
/// or service rule that applies to the node and whose expanded `from` equals it (its `to`
/// expanded too).
pub(super) fn remap_name(remaps: &[Remap], node: &str, ns: &str, name: &str) -> String {
    let expanded = expand_name(name, node, ns);
    remaps
        .iter()
        .filter(|r| !r.from.starts_with("__"))
        .filter(|r| r.node.as_deref().is_none_or(|n| n == node))
        .find(|r| expand_name(&r.from, node, ns) == expanded)
        .map_or(expanded.clone(), |r| expand_name(&r.to, node, ns))
}
