//! The standard ROS 2 command line (`--ros-args ... --`), parsed as rcl's `arguments.c` does.

use std::fmt;
use std::path::PathBuf;

use super::names::validate_node_name;
use super::overrides::{OverrideError, parse_override};
use super::remap::{Remap, first_rule, remap_name};
use super::value::ParameterValue;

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
    /// `-e`/`--enclave NAME`: the security enclave (the last one wins). rcl validates it as a
    /// fully qualified name when it resolves the enclave; so does the node (`node::secure`).
    pub enclave: Option<String>,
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
///
/// ```
/// use quartic_gait::params::{LogLevel, ParameterValue, parse_ros_args};
///
/// let argv: Vec<String> = "node --steps 3 --ros-args -p mass:=60 -r __ns:=robot \
///                          -r leg_force:=force --log-level WARN -- extra"
///     .split_whitespace()
///     .map(String::from)
///     .collect();
/// let a = parse_ros_args(&argv)?;
/// assert_eq!(a.user_args, ["node", "--steps", "3", "extra"]);
/// assert_eq!(a.params, [("mass".to_string(), ParameterValue::Integer(60))]);
/// assert_eq!(a.namespace.as_deref(), Some("/robot"));
/// assert_eq!(a.log_level, Some(LogLevel::Warn));
/// let node = "quartic_gait_node";
/// assert_eq!(quartic_gait::params::apply_remap(&a, node, "leg_force"), "/robot/force");
/// # Ok::<(), quartic_gait::params::RosArgsError>(())
/// ```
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
            "-e" | "--enclave" => out.enclave = Some(value()?.clone()),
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
/// `-r [node:]from:=to`: the rule, and the node name and namespace it sets if it is the first
/// untargeted `__node` or `__ns` rule.
fn parse_remap_arg(arg: &str, out: &mut RosArgs) -> Result<(), RosArgsError> {
    let rule = Remap::parse(arg).map_err(|reason| RosArgsError::Remap {
        arg: arg.to_owned(),
        reason,
    })?;
    if rule.node.is_none() {
        match rule.from.as_str() {
            "__node" if out.node_name.is_none() => out.node_name = Some(rule.to.clone()),
            "__ns" if out.namespace.is_none() => out.namespace = Some(rule.to.clone()),
            _ => {}
        }
    }
    out.remaps.push(rule);
    Ok(())
}

impl RosArgs {
    /// The node's name after remapping: the first `__node` rule for `original` or for any node.
    pub fn resolved_node_name<'a>(&'a self, original: &'a str) -> &'a str {
        first_rule(&self.remaps, "__node", original).unwrap_or(original)
    }

    /// The node's namespace after remapping (`/` if no `__ns` rule applies).
    pub fn resolved_namespace<'a>(&'a self, original_node_name: &str) -> &'a str {
        first_rule(&self.remaps, "__ns", original_node_name).unwrap_or("/")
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
    remap_name(&args.remaps, node, ns, name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn enclave_flag_last_wins() {
        let a = parse_ros_args(&args("--ros-args -e /a --enclave /b/c")).unwrap();
        assert_eq!(a.enclave.as_deref(), Some("/b/c"));
        assert!(parse_ros_args(&args("--ros-args --enclave")).is_err());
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
}
