//! The standard ROS 2 command line (`--ros-args ... --`), parsed as rcl's `arguments.c` does.

use std::fmt;
use std::path::PathBuf;

use super::file::{ValueError, array_of, scalar_of};
use super::value::ParameterValue;
use super::yaml::{Node, Pos, parse_documents};

/// Why a `name:=value` override was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// No `:=` in the argument.
    #[error("'{arg}': expected name:=value")]
    MissingAssign {
        /// The argument as given.
        arg: String,
    },
    /// Nothing before `:=`.
    #[error("'{arg}': empty parameter name before ':='")]
    EmptyName {
        /// The argument as given.
        arg: String,
    },
    /// A name that is not `token(.token)*` (tokens of letters, digits, `_`; `/` also separates).
    #[error("invalid parameter name '{name}': {reason}")]
    InvalidName {
        /// The name.
        name: String,
        /// The rule broken.
        reason: &'static str,
    },
    /// A value that is not a non-null YAML scalar or homogeneous flow sequence.
    #[error("invalid value for parameter '{name}': {reason}")]
    InvalidValue {
        /// The parameter.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// Parses `name:=value` as `-p` does: the value is typed as a YAML scalar or flow sequence by
/// the same rules as a parameter file (`60` integer, `true` bool, `odom` string,
/// `[1.0,2.0]` double array, `'60'` string).
pub fn parse_override(s: &str) -> Result<(String, ParameterValue), OverrideError> {
    let Some((name, value)) = s.split_once(":=") else {
        return Err(OverrideError::MissingAssign { arg: s.to_owned() });
    };
    if name.is_empty() {
        return Err(OverrideError::EmptyName { arg: s.to_owned() });
    }
    validate_param_name(name).map_err(|reason| OverrideError::InvalidName {
        name: name.to_owned(),
        reason,
    })?;
    let value = parse_value_text(name, value).map_err(|reason| OverrideError::InvalidValue {
        name: name.to_owned(),
        reason,
    })?;
    Ok((name.to_owned(), value))
}

/// rcl's `rcl_parse_yaml_value`: one scalar or one sequence of scalars.
fn parse_value_text(name: &str, text: &str) -> Result<ParameterValue, String> {
    let docs = parse_documents(text).map_err(|e| format!("malformed YAML: {}", e.message))?;
    let node = match docs.as_slice() {
        [] => return Err("empty value (quote it, '', for an empty string)".into()),
        [node] => node,
        _ => return Err("more than one YAML document".into()),
    };
    let r = match node {
        Node::Scalar { .. } => scalar_of(node, Pos::default(), name).map(|s| s.into_value()),
        Node::Seq { items, .. } => array_of(items, Pos::default(), name),
        Node::Map { .. } => return Err("a mapping cannot be a parameter value".into()),
    };
    r.map_err(|e| match e {
        ValueError::Null { .. } => "null value".to_owned(),
        ValueError::Mixed { first, found, .. } => format!("mixed-type array ({first} and {found})"),
        ValueError::Empty { .. } => "empty array (its type cannot be inferred)".to_owned(),
        ValueError::Nested { found, .. } => {
            format!("array elements must be scalars, found {found}")
        }
    })
}

fn validate_param_name(name: &str) -> Result<(), &'static str> {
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

/// A logger severity (`--log-level`), matched case-insensitively as rcutils does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum LogLevel {
    /// `debug`.
    Debug,
    /// `info`.
    Info,
    /// `warn` (also `warning`).
    Warn,
    /// `error`.
    Error,
    /// `fatal`.
    Fatal,
}

impl LogLevel {
    /// Parses `debug`/`info`/`warn`/`warning`/`error`/`fatal` in any case.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s.to_ascii_lowercase().as_str() {
            "debug" => Self::Debug,
            "info" => Self::Info,
            "warn" | "warning" => Self::Warn,
            "error" => Self::Error,
            "fatal" => Self::Fatal,
            _ => return None,
        })
    }
}

impl fmt::Display for LogLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Debug => "debug",
            Self::Info => "info",
            Self::Warn => "warn",
            Self::Error => "error",
            Self::Fatal => "fatal",
        })
    }
}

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

/// A `-p nodename:name:=value` override, for one node only.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeParam {
    /// The node name it targets.
    pub node: String,
    /// The parameter.
    pub name: String,
    /// Its value.
    pub value: ParameterValue,
}

/// What `--ros-args` sections held, and the arguments outside them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RosArgs {
    /// Arguments outside `--ros-args ... --`, in order (`argv[0]` too, if it was passed).
    pub user_args: Vec<String>,
    /// `-p name:=value` for any node, in order (later wins when layered).
    pub params: Vec<(String, ParameterValue)>,
    /// `-p nodename:name:=value`, in order.
    pub node_params: Vec<NodeParam>,
    /// `--params-file FILE`, in order.
    pub params_files: Vec<PathBuf>,
    /// Every `-r` rule in order, including `__node`/`__ns` ones (the first match wins, as in rcl).
    pub remaps: Vec<Remap>,
    /// The first untargeted `__node:=` rule's name.
    pub node_name: Option<String>,
    /// The first untargeted `__ns:=` rule's namespace (a missing leading `/` added).
    pub namespace: Option<String>,
    /// `--log-level LEVEL` (the last one wins).
    pub log_level: Option<LogLevel>,
    /// `--log-level name:=LEVEL`, in order.
    pub logger_levels: Vec<(String, LogLevel)>,
    /// `--enable-rosout-logs` / `--disable-rosout-logs` (the last one wins).
    pub rosout_logs: Option<bool>,
    /// `--enable-stdout-logs` / `--disable-stdout-logs` (the last one wins).
    pub stdout_logs: Option<bool>,
    /// `--enable-external-lib-logs` / `--disable-external-lib-logs` (the last one wins).
    pub external_lib_logs: Option<bool>,
}

/// Why the ROS part of a command line was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RosArgsError {
    /// A flag inside `--ros-args` that rcl does not know (or this crate does not support).
    #[error("unknown ROS argument '{flag}' (inside --ros-args; end the section with --)")]
    UnknownFlag {
        /// The argument.
        flag: String,
    },
    /// A flag at the end without its value.
    #[error("ROS argument '{flag}' needs a value")]
    MissingValue {
        /// The flag.
        flag: String,
    },
    /// A bad `-p` argument.
    #[error("-p {arg}: {source}")]
    Param {
        /// The argument after `-p`.
        arg: String,
        /// What is wrong.
        #[source]
        source: OverrideError,
    },
    /// A bad `-r` argument.
    #[error("-r {arg}: {reason}")]
    Remap {
        /// The argument after `-r`.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// A bad `--log-level` argument.
    #[error("--log-level {arg}: expected debug, info, warn, error or fatal")]
    LogLevel {
        /// The argument after `--log-level`.
        arg: String,
    },
}

/// Parses a command line in the standard ROS 2 form.
///
/// As in rcl, `--ros-args` opens a section (several allowed), `--` closes it, `--ros-args`
/// inside a section is ignored and `--` outside one is a user argument.
pub fn parse_ros_args(args: &[String]) -> Result<RosArgs, RosArgsError> {
    let mut out = RosArgs::default();
    let mut in_ros = false;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if !in_ros {
            if arg == "--ros-args" {
                in_ros = true;
            } else {
                out.user_args.push(arg.clone());
            }
            continue;
        }
        let flag = arg.as_str();
        let mut value = || {
            it.next().ok_or_else(|| RosArgsError::MissingValue {
                flag: flag.to_owned(),
            })
        };
        match flag {
            "--ros-args" => {}
            "--" => in_ros = false,
            "-p" | "--param" => parse_param_arg(value()?, &mut out)?,
            "--params-file" => out.params_files.push(PathBuf::from(value()?)),
            "-r" | "--remap" => parse_remap_arg(value()?, &mut out)?,
            "--log-level" => {
                let v = value()?;
                let bad = || RosArgsError::LogLevel { arg: v.clone() };
                match v.split_once(":=") {
                    Some((logger, level)) if !logger.is_empty() => {
                        let level = LogLevel::parse(level).ok_or_else(bad)?;
                        out.logger_levels.push((logger.to_owned(), level));
                    }
                    Some(_) => return Err(bad()),
                    None => out.log_level = Some(LogLevel::parse(v).ok_or_else(bad)?),
                }
            }
            "--enable-rosout-logs" => out.rosout_logs = Some(true),
            "--disable-rosout-logs" => out.rosout_logs = Some(false),
            "--enable-stdout-logs" => out.stdout_logs = Some(true),
            "--disable-stdout-logs" => out.stdout_logs = Some(false),
            "--enable-external-lib-logs" => out.external_lib_logs = Some(true),
            "--disable-external-lib-logs" => out.external_lib_logs = Some(false),
            _ => {
                return Err(RosArgsError::UnknownFlag {
                    flag: flag.to_owned(),
                });
            }
        }
    }
    Ok(out)
}

/// `-p [node:]name:=value`.
fn parse_param_arg(arg: &str, out: &mut RosArgs) -> Result<(), RosArgsError> {
    let err = |source| RosArgsError::Param {
        arg: arg.to_owned(),
        source,
    };
    let lhs = arg.split_once(":=").map_or(arg, |(l, _)| l);
    match lhs.split_once(':') {
        Some((node, _)) => {
            validate_node_name(node).map_err(|reason| {
                err(OverrideError::InvalidName {
                    name: lhs.to_owned(),
                    reason,
                })
            })?;
            let (name, value) = parse_override(&arg[node.len() + 1..]).map_err(err)?;
            out.node_params.push(NodeParam {
                node: node.to_owned(),
                name,
                value,
            });
        }
        None => out.params.push(parse_override(arg).map_err(err)?),
    }
    Ok(())
}

/// `-r [node:]from:=to`, including `__node`/`__name` and `__ns`.
fn parse_remap_arg(arg: &str, out: &mut RosArgs) -> Result<(), RosArgsError> {
    let err = |reason: String| RosArgsError::Remap {
        arg: arg.to_owned(),
        reason,
    };
    let Some((lhs, to)) = arg.split_once(":=") else {
        return Err(err("expected from:=to".into()));
    };
    let (node, from) = match lhs.split_once(':') {
        Some((node, from)) => {
            validate_node_name(node)
                .map_err(|r| err(format!("invalid node name '{node}': {r}")))?;
            (Some(node.to_owned()), from)
        }
        None => (None, lhs),
    };
    let (from, to) = match from {
        "__node" | "__name" => {
            validate_node_name(to).map_err(|r| err(format!("invalid node name '{to}': {r}")))?;
            ("__node".to_owned(), to.to_owned())
        }
        "__ns" => {
            // rcl/rclcpp make a relative namespace absolute.
            let ns = if to.starts_with('/') {
                to.to_owned()
            } else {
                format!("/{to}")
            };
            validate_namespace(&ns).map_err(|r| err(format!("invalid namespace '{to}': {r}")))?;
            ("__ns".to_owned(), ns)
        }
        _ => {
            validate_remap_name(from).map_err(|r| err(format!("invalid name '{from}': {r}")))?;
            validate_remap_name(to).map_err(|r| err(format!("invalid name '{to}': {r}")))?;
            (from.to_owned(), to.to_owned())
        }
    };
    if node.is_none() {
        match from.as_str() {
            "__node" if out.node_name.is_none() => out.node_name = Some(to.clone()),
            "__ns" if out.namespace.is_none() => out.namespace = Some(to.clone()),
            _ => {}
        }
    }
    out.remaps.push(Remap { node, from, to });
    Ok(())
}

/// A topic or service name as rcl accepts it before expansion: levels of letters, digits and
/// `_`, separated by `/`, optionally starting with `/` or `~`, with `{node}`/`{ns}`.
fn validate_remap_name(name: &str) -> Result<(), &'static str> {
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

impl RosArgs {
    /// The node's name after remapping: the first `__node` rule for `original` or for any node.
    pub fn resolved_node_name<'a>(&'a self, original: &'a str) -> &'a str {
        self.first_rule("__node", original).unwrap_or(original)
    }

    /// The node's namespace after remapping (`/` if no `__ns` rule applies).
    pub fn resolved_namespace<'a>(&'a self, original_node_name: &str) -> &'a str {
        self.first_rule("__ns", original_node_name).unwrap_or("/")
    }

    /// `-p` overrides for `node_name`: the untargeted ones, then those targeting it.
    pub fn params_for(&self, node_name: &str) -> Vec<(String, ParameterValue)> {
        let targeted = self
            .node_params
            .iter()
            .filter(|p| p.node == node_name)
            .map(|p| (p.name.clone(), p.value.clone()));
        self.params.iter().cloned().chain(targeted).collect()
    }

    fn first_rule(&self, from: &str, node_name: &str) -> Option<&str> {
        self.remaps
            .iter()
            .find(|r| r.from == from && r.node.as_deref().is_none_or(|n| n == node_name))
            .map(|r| r.to.as_str())
    }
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
fn expand_name(name: &str, node: &str, ns: &str) -> String {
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

/// Applies the `-r` rules to a topic or service `name` used by the node created as
/// `node_name` (its original name), returning the fully qualified result.
///
/// As in rcl: the node's final name and namespace come from the `__node`/`__ns` rules; the
/// name and each rule's `from` are expanded against them (so `leg_force` and
/// `/ns/leg_force` are the same name in namespace `/ns`); rules targeted at another node are
/// skipped (targets match the final name); the first matching rule wins and its `to` is
/// expanded too. With no match the expanded name is returned.
pub fn apply_remap(args: &RosArgs, node_name: &str, name: &str) -> String {
    let node = args.resolved_node_name(node_name);
    let ns = args.resolved_namespace(node_name);
    let expanded = expand_name(name, node, ns);
    args.remaps
        .iter()
        .filter(|r| !r.from.starts_with("__"))
        .filter(|r| r.node.as_deref().is_none_or(|n| n == node))
        .find(|r| expand_name(&r.from, node, ns) == expanded)
        .map_or(expanded.clone(), |r| expand_name(&r.to, node, ns))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn overrides_are_typed_as_yaml() {
        assert_eq!(
            parse_override("mass:=60").unwrap(),
            ("mass".into(), ParameterValue::Integer(60))
        );
        assert_eq!(
            parse_override("use_sim_time:=true").unwrap().1,
            ParameterValue::Bool(true)
        );
        assert_eq!(
            parse_override("frame:=odom").unwrap().1,
            ParameterValue::String("odom".into())
        );
        assert_eq!(
            parse_override("xs:=[1.0,2.0]").unwrap().1,
            ParameterValue::DoubleArray(vec![1.0, 2.0])
        );
        assert_eq!(
            parse_override("s:='60'").unwrap().1,
            ParameterValue::String("60".into())
        );
        assert_eq!(
            parse_override("s:=''").unwrap().1,
            ParameterValue::String(String::new())
        );
        assert_eq!(
            parse_override("url:=a:=b").unwrap().1,
            ParameterValue::String("a:=b".into())
        );
        assert_eq!(
            parse_override("gains.kp:=1e3").unwrap(),
            ("gains.kp".into(), ParameterValue::Double(1000.0))
        );
    }

    #[test]
    fn override_errors() {
        assert!(matches!(
            parse_override("mass=60"),
            Err(OverrideError::MissingAssign { .. })
        ));
        assert!(matches!(
            parse_override(":=60"),
            Err(OverrideError::EmptyName { .. })
        ));
        assert!(matches!(
            parse_override("ma ss:=60"),
            Err(OverrideError::InvalidName { .. })
        ));
        assert!(matches!(
            parse_override("a..b:=60"),
            Err(OverrideError::InvalidName { .. })
        ));
        for bad in [
            "x:=",
            "x:=~",
            "x:=[]",
            "x:=[1, a]",
            "x:={a: 1}",
            "x:=[[1]]",
            "x:=[1",
        ] {
            let e = parse_override(bad).unwrap_err();
            assert!(
                matches!(e, OverrideError::InvalidValue { .. }),
                "{bad}: {e}"
            );
        }
        assert_eq!(
            parse_override("xs:=[1, 2.0]").unwrap_err().to_string(),
            "invalid value for parameter 'xs': mixed-type array (integer and double)"
        );
    }

    #[test]
    fn sections_and_user_args() {
        let a = parse_ros_args(&args(
            "prog run --ros-args -p mass:=60 --params-file a.yaml -- --steps 3 \
             --ros-args --params-file b.yaml --param frame:=odom",
        ))
        .unwrap();
        assert_eq!(a.user_args, args("prog run --steps 3"));
        assert_eq!(
            a.params,
            vec![
                ("mass".into(), ParameterValue::Integer(60)),
                ("frame".into(), ParameterValue::String("odom".into()))
            ]
        );
        assert_eq!(
            a.params_files,
            vec![PathBuf::from("a.yaml"), PathBuf::from("b.yaml")]
        );
        // `--` outside a section is a user argument.
        let a = parse_ros_args(&args("prog -- x")).unwrap();
        assert_eq!(a.user_args, args("prog -- x"));
    }

    #[test]
    fn remaps_node_and_namespace() {
        let a = parse_ros_args(&args(
            "--ros-args -r __node:=gait -r __ns:=robot -r __name:=later \
             -r other:__ns:=/x -r leg_force:=/robot/force -r gait:odom:=odom2",
        ))
        .unwrap();
        assert_eq!(a.node_name.as_deref(), Some("gait"));
        assert_eq!(a.namespace.as_deref(), Some("/robot"));
        assert_eq!(a.remaps.len(), 6);
        assert_eq!(
            a.remaps[3],
            Remap {
                node: Some("other".into()),
                from: "__ns".into(),
                to: "/x".into()
            }
        );
        assert_eq!(a.resolved_node_name("quartic_gait_node"), "gait");
        // The first matching rule wins, so the untargeted `__ns` shadows `other:__ns`.
        assert_eq!(a.resolved_namespace("other"), "/robot");
        let b = parse_ros_args(&args("--ros-args -r other:__ns:=/x -r __ns:=/y")).unwrap();
        assert_eq!(b.resolved_namespace("other"), "/x");
        assert_eq!(b.resolved_namespace("mine"), "/y");
        assert_eq!(
            apply_remap(&a, "quartic_gait_node", "leg_force"),
            "/robot/force"
        );
        assert_eq!(apply_remap(&a, "quartic_gait_node", "odom"), "/robot/odom2");
        assert_eq!(
            apply_remap(&a, "quartic_gait_node", "~/state"),
            "/robot/gait/state"
        );
        assert_eq!(apply_remap(&a, "quartic_gait_node", "/abs"), "/abs");
    }

    #[test]
    fn absolute_from_matches_relative_name() {
        let a = parse_ros_args(&args("--ros-args -r __ns:=/ns -r /ns/leg_force:=x")).unwrap();
        assert_eq!(apply_remap(&a, "n", "leg_force"), "/ns/x");
        assert_eq!(apply_remap(&a, "n", "/ns/leg_force"), "/ns/x");
        assert_eq!(apply_remap(&a, "n", "other"), "/ns/other");
        let a = parse_ros_args(&args("--ros-args -r leg_force:=/robot/force")).unwrap();
        assert_eq!(apply_remap(&a, "n", "leg_force"), "/robot/force");
        assert_eq!(apply_remap(&a, "n", "/leg_force"), "/robot/force");
        // First matching rule wins.
        let a = parse_ros_args(&args("--ros-args -r a:=b -r a:=c")).unwrap();
        assert_eq!(apply_remap(&a, "n", "a"), "/b");
    }

    #[test]
    fn log_flags_and_node_params() {
        let a = parse_ros_args(&args(
            "--ros-args --log-level DEBUG --log-level rcl:=Warn --disable-rosout-logs \
             --enable-stdout-logs -p gait:mass:=70 -p mass:=60",
        ))
        .unwrap();
        assert_eq!(a.log_level, Some(LogLevel::Debug));
        assert_eq!(a.logger_levels, vec![("rcl".into(), LogLevel::Warn)]);
        assert_eq!(a.rosout_logs, Some(false));
        assert_eq!(a.stdout_logs, Some(true));
        assert_eq!(
            a.node_params,
            vec![NodeParam {
                node: "gait".into(),
                name: "mass".into(),
                value: ParameterValue::Integer(70)
            }]
        );
        assert_eq!(
            a.params_for("gait"),
            vec![
                ("mass".into(), ParameterValue::Integer(60)),
                ("mass".into(), ParameterValue::Integer(70))
            ]
        );
        assert_eq!(a.params_for("other").len(), 1);
    }

    #[test]
    fn ros_args_errors() {
        let e = |s: &str| parse_ros_args(&args(s)).unwrap_err();
        assert_eq!(
            e("--ros-args --frobnicate"),
            RosArgsError::UnknownFlag {
                flag: "--frobnicate".into()
            }
        );
        assert_eq!(
            e("--ros-args -p"),
            RosArgsError::MissingValue { flag: "-p".into() }
        );
        assert!(matches!(
            e("--ros-args -p mass"),
            RosArgsError::Param { .. }
        ));
        assert!(matches!(e("--ros-args -r a"), RosArgsError::Remap { .. }));
        assert!(matches!(
            e("--ros-args -r __node:=9lives"),
            RosArgsError::Remap { .. }
        ));
        assert!(matches!(
            e("--ros-args -r __ns:=/a//b"),
            RosArgsError::Remap { .. }
        ));
        assert!(matches!(
            e("--ros-args -r __ns:=/a/"),
            RosArgsError::Remap { .. }
        ));
        assert!(matches!(
            e("--ros-args --log-level loud"),
            RosArgsError::LogLevel { .. }
        ));
        assert_eq!(
            e("--ros-args -p mass").to_string(),
            "-p mass: 'mass': expected name:=value"
        );
    }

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
