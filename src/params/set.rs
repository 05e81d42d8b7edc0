//! Layering of defaults, parameter files and `-p` overrides.

use std::collections::HashMap;
use std::path::PathBuf;

use super::file::open_params_file;
use super::file_error::ParamFileError;
use super::value::{Origin, Parameter, ParameterValue};

/// Parameters by name, in order of first appearance; each remembers where its value came from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParameterSet {
    params: Vec<Parameter>,
    index: HashMap<String, usize>,
    unmatched: Vec<UnmatchedFile>,
}

/// A parameter file without a block for the node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnmatchedFile {
    /// The file.
    pub path: PathBuf,
    /// The node's fully qualified name.
    pub node: String,
    /// The blocks the file has.
    pub blocks: Vec<String>,
}

impl std::fmt::Display for UnmatchedFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let blocks = if self.blocks.is_empty() {
            "none".to_owned()
        } else {
            self.blocks.join(", ")
        };
        write!(
            f,
            "parameter file {} has no block for node {} (its blocks: {blocks}), so none of its values apply; name a block after the node, or /** for every node",
            self.path.display(),
            self.node
        )
    }
}

impl ParameterSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Layers `defaults` < each of `files` in order < `overrides` (`-p`, in order; later wins).
    ///
    /// Files take the blocks matching `node_fqn` (see
    /// [`parse_params_file`](super::parse_params_file)). Names are not checked here: see
    /// [`ParameterSet::unknown`].
    pub fn from_sources(
        defaults: impl IntoIterator<Item = Parameter>,
        files: &[PathBuf],
        overrides: &[(String, ParameterValue)],
        node_fqn: &str,
    ) -> Result<ParameterSet, ParamFileError> {
        let mut set = ParameterSet::new();
        for p in defaults {
            set.insert(p);
        }
        for path in files {
            let file = open_params_file(path, node_fqn)?;
            if !file.matched {
                set.unmatched.push(UnmatchedFile {
                    path: path.clone(),
                    node: node_fqn.to_owned(),
                    blocks: file.blocks,
                });
            }
            for p in file.params {
                set.insert(p);
            }
        }
        for (name, value) in overrides {
            set.insert(Parameter {
                name: name.clone(),
                value: value.clone(),
                origin: Origin::CommandLine,
            });
        }
        Ok(set)
    }

    /// The files that have no block for the node: none of their values apply (rcl's rule), which
    /// is almost always a misnamed block, so callers warn.
    pub fn unmatched_files(&self) -> &[UnmatchedFile] {
        &self.unmatched
    }

    /// Sets a parameter, replacing any value of the same name (its position is kept).
    pub fn insert(&mut self, p: Parameter) {
        match self.index.get(&p.name) {
            Some(&i) => self.params[i] = p,
            None => {
                self.index.insert(p.name.clone(), self.params.len());
                self.params.push(p);
            }
        }
    }

    /// The parameter called `name`.
    pub fn get(&self, name: &str) -> Option<&Parameter> {
        self.index.get(name).map(|&i| &self.params[i])
    }

    /// The value of `name`.
    pub fn value(&self, name: &str) -> Option<&ParameterValue> {
        self.get(name).map(|p| &p.value)
    }

    /// All parameters, in order of first appearance.
    pub fn iter(&self) -> impl Iterator<Item = &Parameter> {
        self.params.iter()
    }

    /// The number of parameters.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// The parameters whose names are not in `known`, for an error that names them and their
    /// [`Origin`] (`params/x.yaml:7`).
    pub fn unknown(&self, known: &[&str]) -> Vec<&Parameter> {
        self.params
            .iter()
            .filter(|p| !known.contains(&p.name.as_str()))
            .collect()
    }
}

impl<'a> IntoIterator for &'a ParameterSet {
    type Item = &'a Parameter;
    type IntoIter = std::slice::Iter<'a, Parameter>;
    fn into_iter(self) -> Self::IntoIter {
        self.params.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(name: &str, v: f64, origin: Origin) -> Parameter {
        Parameter {
            name: name.into(),
            value: ParameterValue::Double(v),
            origin,
        }
    }

    #[test]
    fn later_wins_and_order_is_kept() {
        let mut s = ParameterSet::new();
        s.insert(p("a", 1.0, Origin::Default));
        s.insert(p("b", 2.0, Origin::Default));
        s.insert(p("a", 3.0, Origin::CommandLine));
        let names: Vec<_> = s.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert_eq!(s.value("a"), Some(&ParameterValue::Double(3.0)));
        assert_eq!(s.get("a").map(|p| &p.origin), Some(&Origin::CommandLine));
        assert_eq!(s.len(), 2);
        assert!(s.unknown(&["a", "b"]).is_empty());
        assert_eq!(s.unknown(&["a"])[0].name, "b");
    }

    #[test]
    fn overrides_beat_defaults_without_files() {
        let s = ParameterSet::from_sources(
            [p("mass", 55.17, Origin::Default)],
            &[],
            &[("mass".into(), ParameterValue::Integer(60))],
            "/quartic_gait_node",
        )
        .unwrap();
        assert_eq!(s.value("mass").and_then(ParameterValue::as_f64), Some(60.0));
    }

    #[test]
    fn a_file_for_another_node_is_reported_with_its_blocks() {
        let dir = std::env::temp_dir().join(format!("qg_unmatched_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let other = dir.join("other.yaml");
        std::fs::write(&other, "quartic_gait:\n  ros__parameters:\n    mass: 60.0\n/x/y:\n  ros__parameters:\n    mass: 61.0\n").unwrap();
        let wild = dir.join("wild.yaml");
        std::fs::write(&wild, "/**:\n  ros__parameters:\n    mass: 62.0\n").unwrap();
        let s = ParameterSet::from_sources([], &[other.clone(), wild], &[], "/quartic_gait_node")
            .unwrap();
        assert_eq!(s.value("mass").and_then(ParameterValue::as_f64), Some(62.0));
        let u = s.unmatched_files();
        assert_eq!(u.len(), 1);
        assert_eq!(u[0].path, other);
        assert_eq!(u[0].blocks, ["/quartic_gait", "/x/y"]);
        let text = u[0].to_string();
        assert!(
            text.contains("/quartic_gait_node") && text.contains("/quartic_gait, /x/y"),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
