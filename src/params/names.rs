//! Name rules of rmw and rcl: parameter, node and namespace names, remap names, fully
//! qualified names and rcl's name expansion.

/// A parameter name as `-p` accepts it: `token(.token)*`, tokens of letters, digits and `_`,
/// not starting with a digit (`/` also separates tokens).
pub(crate) fn validate_param_name(name: &str) -> Result<(), &'static str> {
    for token in name.split(['.', '/']) {
        if token.is_empty() {
            return Err("empty component (leading, trailing or doubled '.' or '/')");
        }
        if !token
            .bytes()
            .all(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            return Err("only letters, digits, '_', '.' and '/' are allowed");
        }
        if token.as_bytes()[0].is_ascii_digit() {
            return Err("a component must not start with a digit");
        }
    }
    Ok(())
}

/// rmw's node-name rule: `[A-Za-z_][A-Za-z0-9_]*`, at most 255 characters.
pub fn validate_node_name(name: &str) -> Result<(), &'static str> {
    let Some(first) = name.bytes().next() else {
        return Err("must not be empty");
    };
    if !name.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'_') {
        return Err("only letters, digits and '_' are allowed");
    }
    if first.is_ascii_digit() {
        return Err("must not start with a digit");
    }
    if name.len() > 255 {
        return Err("longer than 255 characters");
    }
    Ok(())
}

/// rmw's namespace rule: absolute, levels `[A-Za-z_][A-Za-z0-9_]*` separated by single `/`,
/// no trailing `/` (except the root `/`).
pub fn validate_namespace(ns: &str) -> Result<(), &'static str> {
    if ns.is_empty() {
        return Err("must not be empty");
    }
    if !ns.starts_with('/') {
        return Err("must be absolute (start with '/')");
    }
    if ns == "/" {
        return Ok(());
    }
    if ns.ends_with('/') {
        return Err("must not end with '/'");
    }
    if ns.len() > 255 {
        return Err("longer than 255 characters");
    }
    for level in ns[1..].split('/') {
        if level.is_empty() {
            return Err("must not contain '//'");
        }
        if !level
            .bytes()
            .all(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            return Err("only letters, digits, '_' and '/' are allowed");
        }
        if level.as_bytes()[0].is_ascii_digit() {
            return Err("a level must not start with a digit");
        }
    }
    Ok(())
}

/// A topic or service name as rcl accepts it before expansion: levels of letters, digits and
/// `_`, separated by `/`, optionally starting with `/` or `~`, with `{node}`/`{ns}`.
pub(crate) fn validate_remap_name(name: &str) -> Result<(), &'static str> {
    if name.is_empty() {
        return Err("must not be empty");
    }
    let body = name.strip_prefix('~').unwrap_or(name);
    if body.starts_with('~') || body.contains('~') {
        return Err("'~' may only start a name");
    }
    let body = body.strip_prefix('/').unwrap_or(body);
    if body.is_empty() {
        return if name == "~" {
            Ok(())
        } else {
            Err("no name after the '/'")
        };
    }
    for level in body.split('/') {
        let ok = match level {
            "" => false,
            "{node}" | "{ns}" | "{namespace}" => true,
            _ => {
                level
                    .bytes()
                    .all(|c| c.is_ascii_alphanumeric() || c == b'_')
                    && !level.as_bytes()[0].is_ascii_digit()
            }
        };
        if !ok {
            return Err("levels are letters, digits and '_', not starting with a digit");
        }
    }
    Ok(())
}

/// `/node` in the root namespace, `/ns/node` otherwise; tolerates a missing leading or an
/// extra trailing `/` in `namespace`.
pub fn fully_qualified_name(namespace: &str, node: &str) -> String {
    let ns = namespace.trim_matches('/');
    if ns.is_empty() {
        format!("/{node}")
    } else {
        format!("/{ns}/{node}")
    }
}

/// rcl's name expansion: `~` is the node's FQN, `{node}`/`{ns}` are substituted, a relative
/// name goes under the namespace.
pub(crate) fn expand_name(name: &str, node: &str, ns: &str) -> String {
    let fqn = fully_qualified_name(ns, node);
    let ns_abs = fully_qualified_name(ns, "");
    let ns_abs = ns_abs.trim_end_matches('/');
    let ns_sub = if ns_abs.is_empty() { "/" } else { ns_abs };
    let name = name
        .replace("{node}", node)
        .replace("{namespace}", ns_sub)
        .replace("{ns}", ns_sub);
    if let Some(rest) = name.strip_prefix('~') {
        return format!("{fqn}{rest}");
    }
    if name.starts_with('/') {
        return name;
    }
    format!("{ns_abs}/{name}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(fully_qualified_name("/", "n"), "/n");
        assert_eq!(fully_qualified_name("", "n"), "/n");
        assert_eq!(fully_qualified_name("/robot", "n"), "/robot/n");
        assert_eq!(fully_qualified_name("robot/", "n"), "/robot/n");
        assert!(validate_namespace("/").is_ok());
        assert!(validate_namespace("/a/b_2").is_ok());
        assert!(validate_namespace("a").is_err());
        assert!(validate_namespace("/2a").is_err());
        assert!(validate_node_name("quartic_gait_node").is_ok());
        assert!(validate_node_name("_n").is_ok());
        assert!(validate_node_name("a-b").is_err());
        assert!(validate_node_name("").is_err());
    }
}
