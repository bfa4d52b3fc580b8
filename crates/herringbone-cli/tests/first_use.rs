//! What a newcomer meets first (issues 13 and 14): `--help` and the README agree
//! on which commands need a CASE; `geometry` runs without `[operating]` and says
//! what it omitted; `sweep --strict` refuses an implausible grid point before any
//! point runs; progress bars are drawn on a terminal only, and never with
//! `--quiet` or `--json`.

mod common;
use common::{assert_input_error, bin, example, json_of, run, stderr, write_case};
use std::collections::BTreeMap;

/// How a command line of the README's command list gives the case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum CaseForm {
    Optional, // `[CASE.toml]`
    Required, // `CASE.toml`
    Without,  // neither (`sweep --merge DIR`, `report OUT_DIR`, ...)
}

/// The README's command list: command → the forms its lines give the case in.
fn readme_commands() -> BTreeMap<String, Vec<CaseForm>> {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md"))
        .expect("README.md");
    let section = readme
        .split("## Commands")
        .nth(1)
        .expect("README has a Commands section");
    let block = section.split("```").nth(1).expect("a code block");
    let mut m: BTreeMap<String, Vec<CaseForm>> = BTreeMap::new();
    for line in block.lines().filter(|l| l.starts_with("herringbone ")) {
        let mut t = line.split_whitespace().skip(1);
        let cmd = t.next().expect("a command").to_string();
        let arg = t.next().unwrap_or("");
        let form = if arg.starts_with("[CASE") {
            CaseForm::Optional
        } else if arg.starts_with("CASE") {
            CaseForm::Required
        } else {
            CaseForm::Without
        };
        m.entry(cmd).or_default().push(form);
    }
    m
}

/// The usage line of `herringbone <cmd> --help`.
fn usage(cmd: &str) -> String {
    let o = run([cmd, "--help"]);
    assert!(o.status.success(), "{cmd} --help: {}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    text.lines()
        .find(|l| l.starts_with("Usage:"))
        .unwrap_or_else(|| panic!("{cmd} --help has no usage line: {text}"))
        .to_string()
}

#[test]
fn help_and_readme_agree_on_which_commands_need_a_case() {
    let readme = readme_commands();
    // Every command of `herringbone --help` is in the README's list.
    let top = run(["--help"]);
    let top = String::from_utf8_lossy(&top.stdout).into_owned();
    let commands: Vec<String> = top
        .split("Commands:")
        .nth(1)
        .expect("a command list")
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect();
    assert!(commands.len() >= 10, "{commands:?}");
    for c in &commands {
        assert!(
            readme.contains_key(c),
            "`{c}` is missing from the README's command list"
        );
    }
    for (cmd, forms) in &readme {
        let u = usage(cmd);
        let has = |f: CaseForm| forms.contains(&f);
        if has(CaseForm::Optional) {
            assert!(
                u.contains("[CASE]"),
                "README: `{cmd} [CASE.toml]`, help: {u}"
            );
        } else if has(CaseForm::Required) && !has(CaseForm::Without) {
            assert!(u.contains("<CASE>"), "README: `{cmd} CASE.toml`, help: {u}");
        } else if has(CaseForm::Required) {
            // Required unless another form is used (`sweep --merge DIR`).
            assert!(u.contains("CASE"), "README: `{cmd} CASE.toml`, help: {u}");
        } else {
            assert!(!u.contains("CASE]") && !u.contains("<CASE>"), "{cmd}: {u}");
        }
    }
    // The prose of both (`--help`'s description, the README's sentence after the
    // list) names every command whose CASE is required (it named response only,
    // or response and sweep: tolerance needs one too).
    let about = top.split("Usage:").next().unwrap_or("").replace('\n', " ");
    let prose = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md"))
        .unwrap()
        .split("Without `CASE.toml`")
        .nth(1)
        .expect("README: the sentence on a missing CASE")
        .split("\n\n")
        .next()
        .unwrap()
        .replace('\n', " ");
    for (cmd, forms) in &readme {
        if forms.contains(&CaseForm::Required) && !forms.contains(&CaseForm::Optional) {
            assert!(
                about.contains(cmd.as_str()),
                "--help does not say {cmd} needs a CASE: {about}"
            );
            assert!(
                prose.contains(&format!("`{cmd}`")),
                "README does not say {cmd} needs a CASE: {prose}"
            );
        }
    }
    // The built-in example stands in for a missing CASE (geometry: the fast one) ...
    let v = json_of(["geometry", "--json"]);
    assert_eq!(v["pinion"]["teeth"].as_u64().or(Some(17)), Some(17));
    assert!(v["total_contact_ratio"].as_f64().unwrap() > 1.0);
    // ... except for response, whose CASE is required (exit 2, a usage message).
    let o = run(["response"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("<CASE>"), "{}", stderr(&o));
}

/// paper 001's pair without its `[operating]` section.
fn without_operating() -> String {
    example("paper001_31x102.toml")
        .lines()
        .filter(|l| {
            !(l.starts_with("[operating]")
                || l.starts_with("pinion_speed_rpm")
                || l.starts_with("load_torque_nm"))
        })
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn geometry_without_operating_omits_the_forces_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let bare = write_case(dir.path(), "bare.toml", &without_operating());
    let full = write_case(dir.path(), "full.toml", &example("paper001_31x102.toml"));
    let v = json_of(["geometry".as_ref(), bare.as_os_str(), "--json".as_ref()]);
    let w = json_of(["geometry".as_ref(), full.as_os_str(), "--json".as_ref()]);
    // The forces and the mesh frequency need the operating point: absent, and why.
    assert!(v.get("forces").is_none(), "{v}");
    assert!(v.get("mesh_frequency_hz").is_none(), "{v}");
    assert!(
        v["omitted"].as_str().unwrap().contains("[operating]"),
        "{v}"
    );
    assert!(
        w.get("forces").is_some() && w.get("omitted").is_none(),
        "{w}"
    );
    // The geometry itself does not depend on the operating point: identical.
    for k in [
        "total_contact_ratio",
        "transverse_contact_ratio",
        "center_distance_mm",
        "pinion",
        "gear",
    ] {
        assert_eq!(v[k], w[k], "{k}");
    }
    // The text says it too.
    let o = run(["geometry".as_ref(), bare.as_os_str()]);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        text.contains("omitted: the case has no [operating] section"),
        "{text}"
    );
    assert!(!text.contains("nominal forces at"), "{text}");
    // The m_n line prints the module as given (not 4.500000000000001).
    assert!(text.contains("m_n = 4.5 mm"), "{text}");
    // Every other analysis needs it, and says so naming `operating`.
    let o = run(["stiffness".as_ref(), bare.as_os_str()]);
    assert_input_error(&o, "operating", "stiffness without [operating]");
    assert!(
        stderr(&o).contains("every analysis but geometry"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn sweep_strict_refuses_an_implausible_point_before_running() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "c.toml", &example("paper001_31x102.toml"));
    let args = |strict: bool| {
        let mut a = vec![
            "sweep".to_string(),
            case.display().to_string(),
            "--set".into(),
            // 600 GPa: inside the tool's hard limits, above any steel (50-450 GPa).
            "material.youngs_modulus_gpa=209,600".into(),
            "--analysis".into(),
            "geometry".into(),
        ];
        if strict {
            a.push("--strict".into());
        }
        a
    };
    let o = run(args(true));
    assert_input_error(&o, "material.youngs_modulus_gpa", "sweep --strict");
    assert!(
        stderr(&o).contains("sweep point material.youngs_modulus_gpa=600"),
        "{}",
        stderr(&o)
    );
    // Without --strict the grid runs (the point's value is only a warning).
    let o = run(args(false));
    assert!(o.status.success(), "{}", stderr(&o));
    // A plausible grid passes --strict.
    let mut a = args(true);
    a[3] = "material.youngs_modulus_gpa=209,210".into();
    let o = run(a);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `herringbone <args>` on a pseudo-terminal (util-linux `script`), its output
/// (stdout and stderr together, as the terminal shows them); None without `script`.
fn on_terminal(args: &[&str]) -> Option<String> {
    let exe = env!("CARGO_BIN_EXE_herringbone");
    let cmd = std::iter::once(exe)
        .chain(args.iter().copied())
        .map(|a| format!("'{a}'"))
        .collect::<Vec<_>>()
        .join(" ");
    let o = std::process::Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .env("TERM", "xterm")
        .output()
        .ok()?;
    if !o.status.success() {
        return None;
    }
    Some(String::from_utf8_lossy(&o.stdout).into_owned())
}

#[test]
fn progress_bars_count_on_a_terminal_and_are_silent_with_quiet_or_json() {
    // The built-in pair's LTCA at 16 positions: short, and it counts.
    let base = ["stiffness", "--positions", "16"];
    let Some(shown) = on_terminal(&base) else {
        eprintln!("skipped: util-linux `script` (a pseudo-terminal) is not available");
        return;
    };
    // A bar with a count (position/total and what it counts), not a spinner.
    assert!(shown.contains("LTCA"), "{shown}");
    assert!(shown.contains("mesh positions (per half)"), "{shown}");
    let counted = shown
        .split(|c: char| c.is_whitespace() || c == '\r')
        .any(|w| {
            w.split_once('/').is_some_and(|(a, b)| {
                a.parse::<u64>().is_ok() && b.parse::<u64>().is_ok_and(|n| n > 0)
            })
        });
    assert!(counted, "no done/total count: {shown}");
    for quiet in ["--quiet", "--json"] {
        let s = on_terminal(&[base[0], base[1], base[2], quiet]).expect("script ran once");
        assert!(!s.contains("mesh positions"), "{quiet}: {s}");
    }
    // Not a terminal (the test's pipe): no bar either.
    let o = bin().args(base).output().unwrap();
    assert!(!stderr(&o).contains("mesh positions"), "{}", stderr(&o));
}

/// A tolerance study counts its samples (it runs as a sweep over
/// `deviations.sample`, whose bar read `sweep … points`); a sweep still counts points.
#[test]
fn tolerance_progress_counts_samples_and_sweep_progress_counts_points() {
    let case = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/paper000_marine_17x44.toml"
    );
    let Some(shown) = on_terminal(&["tolerance", case, "--grade", "6", "--samples", "3"]) else {
        eprintln!("skipped: util-linux `script` (a pseudo-terminal) is not available");
        return;
    };
    assert!(shown.contains("tolerance study"), "{shown}");
    assert!(shown.contains("/3 samples"), "{shown}");
    assert!(!shown.contains(" points,"), "{shown}");
    let swept = on_terminal(&[
        "sweep",
        case,
        "--set",
        "run.keep_cycles=20,30",
        "--set",
        "run.discard_cycles=10",
    ])
    .expect("script ran once");
    assert!(swept.contains("/2 points"), "{swept}");
}
