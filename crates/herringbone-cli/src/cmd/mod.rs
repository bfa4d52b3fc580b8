//! One file per command; each owns its flags and its output files.

pub mod completions;
pub mod geometry;
pub mod impact;
pub mod init;
pub mod modal;
pub mod report;
pub mod response;
pub mod simulate;
pub mod stiffness;
pub mod stress;
pub mod study;
pub mod sweep;
pub mod tolerance;
