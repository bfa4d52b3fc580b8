//! Shared foundations of herringbone: the error type every stage returns, the
//! helpers that turn TOML text into validated section structs with messages that
//! name the key, the value and what is allowed, and the involute function.
//!
//! Every stage crate reads its own sections of a case file from the same text
//! with [`parse_sections`]; the facade crate checks the top-level section names
//! against the union of all stages' [`SectionList`]s, so a misspelt section name
//! is caught too.

pub mod assumption;
pub mod doc;
pub mod error;
pub mod heap;
pub mod input;
pub mod involute;
pub mod progress;
pub mod size;

pub use assumption::Assumption;
pub use doc::{view_of, Collect, Doc};
pub use error::{Error, Result};
pub use input::{check, parse_sections, Check};
