//! Flags shared by the commands and the printing of their results.

use herringbone::Error;
use std::path::PathBuf;

/// The flags every case command takes.
#[derive(clap::Args, Debug, Clone)]
pub struct CaseArgs {
    /// The case file (TOML). Without it, the built-in example (paper 000's 17/44 pair).
    pub case: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write tables (CSV), plots (SVG) and summary.json into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub files: FileFlags,
    /// Treat implausible values (a module of 0.006 mm, E = 2060 GPa, ...: see
    /// docs/config.md, "Plausibility") as errors (exit 2) instead of warnings.
    #[arg(long)]
    pub strict: bool,
}

/// What to write besides the tables and plots (needs `--out`), and whether to
/// draw progress. Read by [`finish`] through [`set_file_flags`].
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct FileFlags {
    /// Also write report.html into the --out directory (one self-contained page).
    #[arg(long)]
    pub report: bool,
    /// Also write a PNG beside every SVG plot in the --out directory.
    #[arg(long)]
    pub png: bool,
    /// No progress bar on stderr.
    #[arg(long)]
    pub quiet: bool,
}

static FILE_FLAGS: std::sync::OnceLock<(FileFlags, bool)> = std::sync::OnceLock::new();

/// Record the command's [`FileFlags`] and `--json` for [`finish`] (main, once).
pub fn set_file_flags(flags: FileFlags, json: bool) {
    let _ = FILE_FLAGS.set((flags, json));
}

fn file_flags() -> (FileFlags, bool) {
    FILE_FLAGS.get().copied().unwrap_or_default()
}

/// `--report`/`--png` without `--out` is bad input.
pub fn check_file_flags(out: Option<&std::path::Path>) -> Result<(), Error> {
    let (f, _) = file_flags();
    if out.is_none() && (f.report || f.png) {
        let flag = if f.report { "--report" } else { "--png" };
        return Err(Error::input(
            flag,
            "given without --out",
            "--out DIR as well: the report and PNGs are written into DIR",
        ));
    }
    Ok(())
}

/// After a run's files are in `dir`: the case as given (`case.toml`), the PNGs and
/// the report, as the flags ask.
pub fn write_extras(dir: &std::path::Path, case_text: &str) -> Result<(), Error> {
    herringbone::report::write_atomic(&dir.join("case.toml"), case_text.as_bytes())?;
    let (f, _) = file_flags();
    if f.png {
        herringbone::report::png::write_pngs(dir)?;
    }
    if f.report {
        herringbone::report::html::write_report(dir, None)?;
    }
    Ok(())
}

/// `--strict` of the running command (set once by `main` before the command runs).
static STRICT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Record `--strict` for [`finish`].
pub fn set_strict(strict: bool) {
    STRICT.store(strict, std::sync::atomic::Ordering::Relaxed);
}

/// True if the command line asked for `--strict`.
pub fn wants_strict(cli: &crate::Cli) -> bool {
    use crate::Command::*;
    match &cli.command {
        Geometry(a) | Impact(a) => a.strict,
        Stiffness(a) => a.common.strict,
        Simulate(a) => a.common.strict,
        Modal(a) => a.common.strict,
        Response(a) => a.common.strict,
        Stress(a) => a.common.strict,
        Sweep(a) => a.study.strict,
        Tolerance(a) => a.study.strict,
        Report(_) | Init(_) | Completions(_) => false,
    }
}

/// What a command returns: the JSON summary and the human-readable text.
pub struct Output {
    pub json: serde_json::Value,
    pub text: String,
}

impl Output {
    /// Print the JSON (one object, checked finite) or the text. A closed pipe
    /// (`| head`) ends the output quietly instead of failing.
    pub fn print(&self, json: bool) -> Result<(), Error> {
        use std::io::Write;
        let body = if json {
            herringbone::report::check_finite_json(&self.json, "")?;
            let mut s =
                serde_json::to_string_pretty(&self.json).map_err(|e| Error::io("<stdout>", e))?;
            s.push('\n');
            s
        } else {
            let mut s = self.text.clone();
            if !s.ends_with('\n') {
                s.push('\n');
            }
            s
        };
        let mut out = std::io::stdout().lock();
        match out.write_all(body.as_bytes()).and_then(|()| out.flush()) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            Err(e) => Err(Error::io("<stdout>", e)),
        }
    }
}

/// Run `analysis` on `inputs`, print the warnings on stderr, write the files into
/// `out` if given, and return what to print. (The one tail of every case command.)
pub fn finish(
    inputs: &herringbone::Inputs,
    analysis: &herringbone::Analysis,
    out: Option<&std::path::Path>,
) -> Result<Output, Error> {
    check_file_flags(out)?;
    if STRICT.load(std::sync::atomic::Ordering::Relaxed) {
        inputs.check_strict()?;
    }
    for w in &inputs.warnings {
        eprintln!("warning: {w}");
    }
    let argv: Vec<String> = std::env::args().collect();
    // `--out` checked (a file? writable?) and locked before any computation.
    let prepared = out
        .map(|d| herringbone::outdir::prepare(d, None, &argv))
        .transpose()?;
    let mut outcome = run_with_bar(inputs, analysis)?;
    outcome.provenance.command_line = argv;
    for w in outcome.warnings() {
        eprintln!("warning: {w}");
    }
    for a in &outcome.assumptions {
        eprintln!("note: {a}");
    }
    if let Some(p) = &prepared {
        outcome.commit_with(p, &|stage| write_extras(stage, &inputs.case.text))?;
    }
    Ok(Output {
        json: outcome.to_json()?,
        text: outcome.text(),
    })
}

/// [`herringbone::run`] with the progress bars of [`crate::progress`] (none when
/// stderr is not a terminal, with `--json` or `--quiet`).
pub fn run_with_bar(
    inputs: &herringbone::Inputs,
    analysis: &herringbone::Analysis,
) -> Result<herringbone::Outcome, Error> {
    let (flags, json) = file_flags();
    crate::progress::run(inputs, analysis, json, flags.quiet)
}

/// The exit status of a command that printed its output but must still report a
/// failure (a sweep with failed points): 0 unless set.
static DEFERRED_EXIT: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);
/// Set the exit status [`exit_code`] returns after the output is printed.
pub fn defer_exit(code: u8) {
    DEFERRED_EXIT.store(code, std::sync::atomic::Ordering::Relaxed);
}

/// The exit status of a command whose output was printed.
pub fn exit_code() -> std::process::ExitCode {
    std::process::ExitCode::from(DEFERRED_EXIT.load(std::sync::atomic::Ordering::Relaxed))
}

/// True if the command line asked for `--json`.
pub fn wants_json(cli: &crate::Cli) -> bool {
    use crate::Command::*;
    match &cli.command {
        Geometry(a) | Impact(a) => a.json,
        Stiffness(a) => a.common.json,
        Simulate(a) => a.common.json,
        Modal(a) => a.common.json,
        Response(a) => a.common.json,
        Sweep(a) => a.study.json,
        Tolerance(a) => a.study.json,
        Stress(a) => a.common.json,
        Report(_) | Init(_) | Completions(_) => false,
    }
}

/// The [`FileFlags`] of the command line.
pub fn file_flags_of(cli: &crate::Cli) -> FileFlags {
    use crate::Command::*;
    match &cli.command {
        Geometry(a) | Impact(a) => a.files,
        Stiffness(a) => a.common.files,
        Simulate(a) => a.common.files,
        Modal(a) => a.common.files,
        Response(a) => a.common.files,
        Sweep(a) => a.study.files,
        Tolerance(a) => a.study.files,
        Stress(a) => a.common.files,
        Report(_) | Init(_) | Completions(_) => FileFlags::default(),
    }
}
