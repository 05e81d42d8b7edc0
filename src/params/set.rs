//! Layering of defaults, parameter files and `-p` overrides.

use std::collections::HashMap;
use std::path::PathBuf;

use super::file::load_params_file;
use super::file_error::ParamFileError;
use super::value::{Origin, Parameter, ParameterValue};

/// Parameters by name, in order of first appearance; each remembers where its value came from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParameterSet {
    params: Vec<Parameter>,
    index: HashMap<String, usize>,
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
            for p in load_params_file(path, node_fqn)? {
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
}
