//! A case file parsed once.
//!
//! [`Doc::parse`] turns the TOML text into one spanned tree; each stage then
//! deserialises its *view* (its own top-level sections, raw structs with
//! `#[serde(deny_unknown_fields)]`) from that tree with [`Doc::view`]. The tree keeps
//! the byte spans of every key and value, so errors still carry the line, the
//! column, the dotted key and a "did you mean" (see [`crate::input`]). The text is
//! parsed once per case, however many stages read it.

use crate::error::{Error, Result};
use crate::input::toml_error;
use serde::de::DeserializeOwned;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// The parsed case text, with its source name for messages.
#[derive(Debug, Clone)]
pub struct Doc<'a> {
    text: &'a str,
    file: &'a str,
    root: Spanned<DeTable<'a>>,
}

impl<'a> Doc<'a> {
    /// Parse `text` (named `file` in messages: a path or `<built-in example>`).
    pub fn parse(text: &'a str, file: &'a str) -> Result<Self> {
        let root = DeTable::parse(text).map_err(|e| toml_error(text, file, &e))?;
        Ok(Doc { text, file, root })
    }

    /// The case text.
    pub fn text(&self) -> &'a str {
        self.text
    }

    /// The source name.
    pub fn file(&self) -> &'a str {
        self.file
    }

    /// Deserialise a stage's view of the case from the parsed tree.
    pub fn view<T: DeserializeOwned>(&self) -> Result<T> {
        let de = toml::de::Deserializer::from(self.root.clone());
        T::deserialize(de).map_err(|e| toml_error(self.text, self.file, &e))
    }

    /// The top-level keys (section names), in file order.
    pub fn sections(&self) -> Vec<&str> {
        self.root
            .get_ref()
            .keys()
            .map(|k| k.get_ref().as_ref())
            .collect()
    }

    /// True if the case has the top-level section `name`.
    pub fn has_section(&self, name: &str) -> bool {
        self.root
            .get_ref()
            .keys()
            .any(|k| k.get_ref().as_ref() == name)
    }

    /// A string at a dotted path (`model.kind`), if present; an input error naming
    /// the path if the value there is not a string.
    pub fn get_str(&self, path: &str) -> Result<Option<String>> {
        let mut table = self.root.get_ref();
        let parts: Vec<&str> = path.split('.').collect();
        for (i, part) in parts.iter().enumerate() {
            let Some(v) = table
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == *part)
                .map(|(_, v)| v.get_ref())
            else {
                return Ok(None);
            };
            let last = i + 1 == parts.len();
            match (v, last) {
                (DeValue::String(s), true) => return Ok(Some(s.to_string())),
                (DeValue::Table(t), false) => table = t,
                (other, _) => {
                    return Err(Error::input(
                        path,
                        format!("<{}>", other.type_str()),
                        if last {
                            "must be a string"
                        } else {
                            "must be a table"
                        },
                    ))
                }
            }
        }
        Ok(None)
    }
}

/// Deserialise a view of `text` in one call (parse + [`Doc::view`]), for tests and
/// one-off readers.
pub fn view_of<T: DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    Doc::parse(text, file)?.view()
}

/// Keep the first error of each independent check, report them all together.
///
/// Stages validate independent parts of a case (the pair, `[stiffness]`, `[run]`, …)
/// through one `Collect`; [`Collect::finish`] returns one error listing every
/// problem (one per line), so a user fixes a case in one pass.
#[derive(Debug, Default)]
pub struct Collect {
    errors: Vec<Error>,
}

impl Collect {
    /// An empty collector.
    pub fn new() -> Self {
        Self::default()
    }

    /// Keep `r`'s value, or record its error and return `None`.
    pub fn take<T>(&mut self, r: Result<T>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                self.push(e);
                None
            }
        }
    }

    /// Record an error (a nested list is flattened; a repeat is dropped).
    pub fn push(&mut self, e: Error) {
        match e {
            Error::Many(list) => list.into_iter().for_each(|e| self.push(e)),
            e if self.errors.contains(&e) => {}
            e => self.errors.push(e),
        }
    }

    /// True if nothing failed so far.
    pub fn is_ok(&self) -> bool {
        self.errors.is_empty()
    }

    /// `Ok(v)` if nothing failed, else the one error (or [`Error::Many`]).
    pub fn finish<T>(mut self, v: T) -> Result<T> {
        match self.errors.len() {
            0 => Ok(v),
            1 => Err(self.errors.remove(0)),
            _ => Err(Error::Many(self.errors)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Pair {
        helix_angle_deg: f64,
    }
    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct PairView {
        pair: Pair,
    }
    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct RunView {
        run: Option<toml::Table>,
    }

    #[test]
    fn two_views_from_one_parse_keep_positions() {
        let text = "[pair]\nhelix_angel_deg = 3.0\n[run]\nx = 1\n";
        let doc = Doc::parse(text, "c.toml").unwrap();
        let e = doc.view::<PairView>().unwrap_err().to_string();
        assert!(e.starts_with("c.toml:2:"), "{e}");
        assert!(e.contains("did you mean `helix_angle_deg`"), "{e}");
        // A second view of the same tree; unknown sections are the facade's concern.
        assert!(doc.view::<RunView>().unwrap().run.is_some());
        assert_eq!(doc.sections(), vec!["pair", "run"]);
        assert!(doc.has_section("run") && !doc.has_section("model"));
    }

    #[test]
    fn get_str_reads_and_types() {
        let doc = Doc::parse("[model]\nkind = \"6dof\"\nn = 1\n", "c").unwrap();
        assert_eq!(doc.get_str("model.kind").unwrap().as_deref(), Some("6dof"));
        assert_eq!(doc.get_str("model.other").unwrap(), None);
        assert_eq!(doc.get_str("run.method").unwrap(), None);
        let e = doc.get_str("model.n").unwrap_err().to_string();
        assert!(
            e.starts_with("model.n = <integer>: must be a string"),
            "{e}"
        );
    }

    #[test]
    fn syntax_error_has_position() {
        let e = Doc::parse("[pair\nx = 1\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.toml:1:"), "{e}");
    }

    #[test]
    fn collect_reports_every_problem_once() {
        let mut c = Collect::new();
        let a = c.take(crate::check("a.x", -1.0).positive());
        let b = c.take(crate::check("b.y", 2.0).positive());
        c.push(Error::input("c.z", 5, "must be < 3"));
        c.push(Error::input("c.z", 5, "must be < 3"));
        assert_eq!((a, b), (None, Some(2.0)));
        let e = c.finish(()).unwrap_err();
        let msg = e.to_string();
        assert_eq!(msg.lines().count(), 2, "{msg}");
        assert!(msg.contains("a.x = -1") && msg.contains("c.z = 5"), "{msg}");
        assert!(e.is_input());
    }
}
