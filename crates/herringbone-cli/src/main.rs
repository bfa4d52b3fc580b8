//! `herringbone`: the command-line front end. A thin layer: it parses flags,
//! loads the case, calls the library and prints or writes what it returns.
//! Exit status 0 on success, 2 on bad input, 1 on any other failure.

mod cmd;
mod common;
mod progress;

use clap::{Parser, Subcommand};
use common::{CaseArgs, Output};
use herringbone::case::Case;
use herringbone::Error;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "herringbone",
    version,
    about = "Vibration of herringbone (double-helical) gear transmissions",
    long_about = "Vibration of herringbone (double-helical) gear transmissions: geometry, \
                  TCA/LTCA mesh stiffness, mesh-in impact, nonlinear dynamics with backlash, \
                  multibody start-up with tooth contact, and shaft/housing structural dynamics. \
                  Without CASE a case command runs the built-in example (paper 000's 17/44 \
                  pair); response (a case with [housing] or [[shaft]]), sweep and tolerance \
                  need a CASE."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Gear pair geometry, contact ratios, backlash and nominal forces.
    Geometry(CaseArgs),
    /// TCA/LTCA: mesh stiffness, load sharing and loaded transmission error over a mesh cycle.
    Stiffness(cmd::stiffness::Args),
    /// Mesh-in (corner contact) impact force.
    Impact(CaseArgs),
    /// Dynamic response (lumped models, or the contact multibody model with `[model] kind = "multibody"`).
    /// Without CASE: the built-in 17/44 marine example.
    Simulate(cmd::simulate::Args),
    /// Natural frequencies and mode shapes (lumped model, or shaft/housing FE with `[shaft]`/`[housing]`).
    Modal(cmd::modal::Args),
    /// Housing forced response by modal superposition (bearing forces from a simulation or a CSV).
    Response(cmd::response::Args),
    /// A study over one or more parameters: `--set KEY=V1,V2,...` or `KEY=start:stop:count`.
    Sweep(cmd::sweep::Args),
    /// Build report.html (one self-contained page) from a finished run's --out directory.
    Report(cmd::report::Args),
    /// Write a commented case template (or a paper's example) to start from.
    Init(cmd::init::Args),
    /// Print shell completions (bash, zsh, fish, elvish, powershell) on stdout.
    Completions(cmd::completions::Args),
    /// Tooth contact and root stress over the mesh cycle (LTCA), or through a run (`--from RUN_DIR`).
    Stress(cmd::stress::Args),
    /// A tolerance study: K random gearboxes of an ISO 1328-1:2013 grade (`--grade N --samples K`).
    Tolerance(cmd::tolerance::Args),
}

fn load(case: &Option<std::path::PathBuf>) -> Result<Case, Error> {
    match case {
        Some(p) => Case::load(p),
        None => Ok(Case::builtin()),
    }
}

fn run(cli: Cli) -> Result<Output, Error> {
    match cli.command {
        Command::Geometry(a) => cmd::geometry::run(&load(&a.case)?, &a),
        Command::Stiffness(a) => cmd::stiffness::run(&load(&a.common.case)?, &a),
        Command::Impact(a) => cmd::impact::run(&load(&a.case)?, &a),
        Command::Simulate(a) => cmd::simulate::run(&load(&a.common.case)?, &a),
        Command::Modal(a) => cmd::modal::run(&load(&a.common.case)?, &a),
        Command::Response(a) => cmd::response::run(&load(&a.common.case)?, &a),
        Command::Sweep(a) => cmd::sweep::run(&a),
        Command::Report(a) => cmd::report::run(&a),
        Command::Init(a) => cmd::init::run(&a),
        Command::Completions(a) => cmd::completions::run(&a),
        Command::Stress(a) => cmd::stress::run(&load(&a.common.case)?, &a),
        Command::Tolerance(a) => cmd::tolerance::run(&a),
    }
}

fn main() -> ExitCode {
    herringbone_core::heap::keep_freed_memory();
    let cli = Cli::parse();
    let json = common::wants_json(&cli);
    common::set_file_flags(common::file_flags_of(&cli), json);
    common::set_strict(common::wants_strict(&cli));
    match run(cli) {
        Ok(out) => match out.print(json) {
            // 0, or a sweep's status when some of its points failed.
            Ok(()) => common::exit_code(),
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(1)
            }
        },
        Err(e) => {
            eprintln!("error: {e}");
            if json {
                // One JSON object on stdout for scripts, beside the line on stderr.
                println!("{}", error_json(&e));
            }
            ExitCode::from(if e.is_input() { 2 } else { 1 })
        }
    }
}

/// `{"error": {"key", "value", "allowed", "message", "kind"}}` for `--json`: the
/// first input error's key, value and what is allowed (null for other kinds), and
/// the whole message (every problem, one per line).
fn error_json(e: &Error) -> serde_json::Value {
    fn first_input(e: &Error) -> Option<&Error> {
        match e {
            Error::Input { .. } => Some(e),
            Error::Many(list) => list.iter().find_map(first_input),
            _ => None,
        }
    }
    let kind = match e {
        Error::Input { .. } | Error::Many(_) if e.is_input() => "input",
        Error::Syntax { .. } => "syntax",
        Error::Solver { .. } => "solver",
        Error::Io { .. } => "io",
        _ => "other",
    };
    let named = match (first_input(e), e) {
        (
            Some(Error::Input {
                key,
                value,
                allowed,
            }),
            _,
        ) => Some((key.clone(), value.clone(), allowed.clone())),
        (None, Error::Syntax { message, .. }) => syntax_parts(message),
        _ => None,
    };
    let (key, value, allowed) = match named {
        Some((key, value, allowed)) => (
            serde_json::json!(key),
            serde_json::json!(value),
            serde_json::json!(allowed),
        ),
        None => (
            serde_json::Value::Null,
            serde_json::Value::Null,
            serde_json::Value::Null,
        ),
    };
    let mut obj = serde_json::json!({
        "key": key,
        "value": value,
        "allowed": allowed,
        "message": e.to_string(),
        "kind": kind,
    });
    if let Error::Syntax {
        file, line, column, ..
    } = e
    {
        obj["location"] = serde_json::json!({"file": file, "line": line, "column": column});
    }
    serde_json::json!({ "error": obj })
}

/// The key, value and what is allowed of a syntax error that names them: the case
/// loader's type messages read `pinion.teeth = "17": must be an integer (without
/// quotes)`. A parse error of the TOML itself names no key: `None`.
fn syntax_parts(message: &str) -> Option<(String, String, String)> {
    let (key, rest) = message.split_once(" = ")?;
    let is_key = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._-[]".contains(c));
    let (value, allowed) = rest.split_once(": ")?;
    is_key.then(|| (key.to_string(), value.to_string(), allowed.to_string()))
}
