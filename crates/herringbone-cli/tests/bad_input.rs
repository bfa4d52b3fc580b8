//! The bad-input promise (docs/reliability.md, "Bad input"), tested on the built
//! binary: every case is either run (exit 0, finite outputs) or refused (exit 2,
//! one message naming a key the user wrote) — never exit 1, a panic (101), a
//! signal or a timeout. Fixed regressions, one per finding of issue 16 / 13, then
//! a proptest over mutations of the examples.

mod common;
#[path = "bad_input/harness.rs"]
mod harness;

use common::example;
use harness::{judge_case, run, Verdict};
use proptest::prelude::*;

/// Paper 000's 17/44 marine case, `M` of issue 16.
fn m() -> String {
    example("paper000_marine_17x44.toml")
}

/// `text` with the value of `section.key` replaced by `value` (the first line
/// `key = ...` inside `[section]`); panics if the key is not there, so a test
/// cannot silently test the unchanged example.
fn set(text: &str, dotted: &str, value: &str) -> String {
    let (section, key) = dotted.rsplit_once('.').expect("section.key");
    let mut current = String::new();
    let mut done = false;
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            current = t
                .trim_matches(|c| c == '[' || c == ']')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
        }
        let is_key = t
            .split_once('=')
            .is_some_and(|(k, _)| k.trim() == key && !t.starts_with('#'));
        if !done && current == section && is_key {
            out.push_str(&format!("{key} = {value}\n"));
            done = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(done, "{dotted} not in the case");
    out
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

/// Run and judge; panic with the broken promise.
fn verdict(command: &str, text: &str) -> Verdict {
    verdict_bytes(command, text.as_bytes())
}

fn verdict_bytes(command: &str, text: &[u8]) -> Verdict {
    let d = tmp();
    judge_case(d.path(), command, text).unwrap_or_else(|e| panic!("{command}: {e}"))
}

/// The run is refused naming `key` exactly.
fn refused(command: &str, text: &str, key: &str) {
    match verdict(command, text) {
        Verdict::Refused(k) => assert_eq!(k, key, "{command}: names the wrong key"),
        Verdict::Ran => panic!("{command}: ran, expected a refusal naming {key}"),
    }
}

// ---- 16.1: hangs -------------------------------------------------------------

#[test]
fn huge_backlash_is_refused_not_a_hang() {
    for v in ["1e17", "1e20", "1e25", "1e300"] {
        let t = set(&m(), "pair.normal_backlash_mm", v);
        for c in ["geometry", "simulate"] {
            refused(c, &t, "pair.normal_backlash_mm");
        }
    }
    let t = set(
        &example("paper002_startup_backlash_0.1.toml"),
        "pair.normal_backlash_mm",
        "1e20",
    );
    refused("simulate", &t, "pair.normal_backlash_mm");
}

// ---- 16.2: allocation limits ---------------------------------------------------

#[test]
fn huge_face_width_is_refused_before_allocating() {
    for v in ["1e8", "1e12"] {
        let t = set(&m(), "pair.face_width_mm", v);
        refused("stiffness", &t, "pair.face_width_mm");
    }
}

// ---- 16.5: messages name the user's keys ------------------------------------------

#[test]
fn zero_speed_is_refused_naming_the_speed_not_the_mesh_period() {
    let t = set(&m(), "operating.pinion_speed_rpm", "0");
    refused("simulate", &t, "operating.pinion_speed_rpm");
}

#[test]
fn huge_face_width_in_simulate_names_face_width() {
    let t = set(&m(), "pair.face_width_mm", "1e300");
    match verdict("simulate", &t) {
        Verdict::Refused(k) => assert_eq!(k, "pair.face_width_mm"),
        Verdict::Ran => panic!("face width 1e300 ran"),
    }
}

#[test]
fn huge_torsional_support_fraction_names_it() {
    let t = set(&m(), "bearings.torsional_support_fraction", "1e300");
    refused("simulate", &t, "bearings.torsional_support_fraction");
}

#[test]
fn huge_torque_in_impact_names_the_torque() {
    let t = set(&m(), "operating.load_torque_nm", "1e9");
    refused("impact", &t, "operating.load_torque_nm");
}

#[test]
fn huge_module_names_module_in_scientific_form() {
    let t = set(&m(), "pair.normal_module_mm", "1e300");
    let d = tmp();
    let r = judge_case(d.path(), "geometry", t.as_bytes());
    assert_eq!(
        r,
        Ok(Verdict::Refused("pair.normal_module_mm".into())),
        "module 1e300"
    );
    let e = std::fs::read_to_string(d.path().join("stderr")).unwrap();
    assert!(
        !e.contains("000000000000000000"),
        "long decimal in the message: {e}"
    );
}

// ---- 16.6: documented ranges ----------------------------------------------------

#[test]
fn fluctuation_beyond_the_pairs_limit_is_refused_naming_fluctuation() {
    // Paper 000's shape is asymmetric about its mean: k >= 0 needs f < 0.84..., so
    // 0.999 (inside the generic [0, 1)) is refused naming mesh.fluctuation with
    // this pair's limit; 0.5 runs.
    let t = set(&m(), "mesh.fluctuation", "0.999");
    let d = tmp();
    let r = judge_case(d.path(), "simulate", t.as_bytes()).unwrap();
    assert_eq!(r, Verdict::Refused("mesh.fluctuation".into()));
    let e = std::fs::read_to_string(d.path().join("stderr")).unwrap();
    assert!(e.contains("must be in [0, 0."), "{e}");
    let t = set(&m(), "mesh.fluctuation", "0.5");
    assert_eq!(verdict("simulate", &t), Verdict::Ran);
    let t = set(&m(), "mesh.fluctuation", "1");
    refused("simulate", &t, "mesh.fluctuation");
}

// ---- 16.7: key paths ----------------------------------------------------------------

#[test]
fn array_of_tables_keys_print_with_indices() {
    let t = example("paper001_shafts.toml").replacen(
        "{ length_mm = 120.0, outer_diameter_mm = 70.0 }",
        "{ length_mm = -1.0, outer_diameter_mm = 70.0 }",
        1,
    );
    refused("modal", &t, "shaft[0].segments[0].length_mm");
    // A misspelt key inside an inline table of an array of tables.
    let t = example("paper001_shafts.toml").replacen(
        "{ length_mm = 60.0,  outer_diameter_mm = 80.0 },   # bearing seat A",
        "{ lenght_mm = 60.0,  outer_diameter_mm = 80.0 },   # bearing seat A",
        1,
    );
    let d = tmp();
    let r = judge_case(d.path(), "modal", t.as_bytes()).unwrap();
    assert!(matches!(r, Verdict::Refused(_)), "{r:?}");
    let e = std::fs::read_to_string(d.path().join("stderr")).unwrap();
    assert!(e.contains("shaft[0].segments[1].lenght_mm"), "{e}");
    assert!(e.contains("did you mean `length_mm`"), "{e}");
}

#[test]
fn header_comment_is_not_part_of_a_key() {
    let t = example("paper002_startup_backlash_0.1.toml");
    assert!(
        t.contains("[multibody"),
        "the example has multibody sections"
    );
    let t = t.replacen("[pair]", "[pair]   # the pair\nnormal_modul_mm = 3", 1);
    let d = tmp();
    let r = judge_case(d.path(), "simulate", t.as_bytes()).unwrap();
    let e = std::fs::read_to_string(d.path().join("stderr")).unwrap();
    assert!(!e.contains('#'), "comment inside the key: {e}");
    assert!(matches!(r, Verdict::Refused(_)), "{r:?}");
}

// ---- 16.8: every key validated -----------------------------------------------------

#[test]
fn run_steps_per_period_is_checked_even_for_dp54() {
    let base = set(&m(), "run.method", "\"dp54\"");
    for v in ["nan", "inf", "-1", "17.5", "9223372036854775807"] {
        let t = base.replacen("[run]\n", &format!("[run]\nsteps_per_period = {v}\n"), 1);
        refused("simulate", &t, "run.steps_per_period");
    }
}

// ---- 16.9: solver failures on values that pass validation ----------------------------

#[test]
fn absurd_speed_is_refused_up_front() {
    let t = set(&m(), "operating.pinion_speed_rpm", "1e300");
    for c in ["impact", "simulate"] {
        refused(c, &t, "operating.pinion_speed_rpm");
    }
}

#[test]
fn huge_lumped_damping_is_refused_naming_it() {
    // lumped.c_pt = 1e300 gave `modal` an infinite damped frequency (census, session 5).
    let lumped = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/bench_12dof_lumped.toml"),
    )
    .unwrap();
    let t = set(&lumped, "lumped.c_pt", "1e300");
    for c in ["modal", "simulate"] {
        refused(c, &t, "lumped.c_pt");
    }
}

#[test]
fn vanishing_speed_is_refused_up_front() {
    // 1e-300 rpm made the impact window's iteration fail naming an unwritten key
    // (census, session 5); 0 stays the static case.
    let t = set(&m(), "operating.pinion_speed_rpm", "1e-300");
    for c in ["impact", "simulate"] {
        refused(c, &t, "operating.pinion_speed_rpm");
    }
    let t = set(&m(), "operating.pinion_speed_rpm", "0");
    assert!(matches!(verdict("geometry", &t), Verdict::Ran));
}

#[test]
fn tiny_face_width_is_refused_or_runs() {
    let t = set(&m(), "pair.face_width_mm", "0.001");
    for c in ["simulate", "stiffness", "impact"] {
        verdict(c, &t);
    }
}

// ---- 16.9b: missing input files named by a key -----------------------------------

#[test]
fn missing_mesh_file_names_housing_mesh() {
    let t = example("paper001_housing.toml")
        .replacen("geo = \"housing/housing.geo\"", "mesh = \"missing.msh\"", 1)
        .replacen("mesh_size_mm = 40.0\n", "", 1);
    assert!(t.contains("missing.msh"));
    // (`response` reads its forces CSV first; `modal` reaches the mesh.)
    refused("modal", &t, "housing.mesh");
}

// ---- 16.10: finite outputs ------------------------------------------------------------

#[test]
fn tiny_mean_stiffness_never_writes_inf() {
    let t = set(&m(), "mesh.mean_stiffness_n_per_m", "1e-300");
    refused("simulate", &t, "mesh.mean_stiffness_n_per_m");
}

// ---- 16.4: text encoding ---------------------------------------------------------------

#[test]
fn non_utf8_case_is_exit_2_with_line_and_column() {
    let latin1 = m().replacen("# Paper 000", "# Paper 000 caf\u{e9}", 1);
    let mut bytes = latin1.into_bytes();
    // Re-encode the é as Latin-1 (one byte 0xe9).
    let at = bytes.windows(2).position(|w| w == [0xc3, 0xa9]).expect("é");
    bytes.splice(at..at + 2, [0xe9]);
    match verdict_bytes("geometry", &bytes) {
        Verdict::Refused(k) => assert!(k.ends_with(":1:16"), "{k}"),
        v => panic!("{v:?}"),
    }
    let utf16: Vec<u8> = [0xff, 0xfe]
        .into_iter()
        .chain(m().encode_utf16().flat_map(|u| u.to_le_bytes()))
        .collect();
    assert!(matches!(
        verdict_bytes("simulate", &utf16),
        Verdict::Refused(_)
    ));
    let binary: Vec<u8> = (0..=255u8).cycle().take(4096).collect();
    assert!(matches!(
        verdict_bytes("impact", &binary),
        Verdict::Refused(_)
    ));
}

#[test]
fn binary_forces_csv_is_exit_2() {
    let d = tmp();
    let csv = d.path().join("forces.csv");
    std::fs::write(&csv, [0x00u8, 0xff, 0xfe, 0x80, b'\n']).unwrap();
    let case = d.path().join("shafts.toml");
    std::fs::write(&case, example("paper001_shafts.toml")).unwrap();
    let r = run(
        d.path(),
        &[
            "response",
            case.to_str().unwrap(),
            "--forces",
            csv.to_str().unwrap(),
            "--json",
        ],
    );
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("forces.csv:1:"), "{}", r.stderr);
}

// ---- 13.12: --json errors, missing case file ----------------------------------------------

#[test]
fn json_error_is_one_object_on_stdout() {
    let d = tmp();
    let t = set(&m(), "pair.helix_angle_deg", "95");
    let case = d.path().join("c.toml");
    std::fs::write(&case, t).unwrap();
    let r = run(d.path(), &["geometry", case.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, Some(2));
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("one JSON object");
    let e = &v["error"];
    assert_eq!(e["key"], "pair.helix_angle_deg");
    assert_eq!(e["value"], "95");
    assert_eq!(e["allowed"], "must be in [0, 45)");
    assert!(e["message"]
        .as_str()
        .unwrap()
        .contains("pair.helix_angle_deg = 95"));
    assert!(r.stderr.contains("error: pair.helix_angle_deg = 95"));
}

#[test]
fn missing_case_file_is_exit_2() {
    let d = tmp();
    let r = run(d.path(), &["simulate", "no/such/case.toml", "--json"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("one JSON object");
    assert_eq!(v["error"]["key"], "CASE");
    assert!(r.stderr.contains("no/such/case.toml"));
}

// ---- 13.13: messages --------------------------------------------------------------------

#[test]
fn string_for_integer_says_must_be_an_integer() {
    let t = set(&m(), "pinion.teeth", "\"17\"");
    let d = tmp();
    let r = judge_case(d.path(), "geometry", t.as_bytes()).unwrap();
    assert!(matches!(r, Verdict::Refused(_)));
    let e = std::fs::read_to_string(d.path().join("stderr")).unwrap();
    assert!(
        e.contains("pinion.teeth = \"17\": must be an integer"),
        "{e}"
    );
}

/// A wrong type is a syntax error (with its line and column), and its JSON error
/// object still names the key, the value and what is allowed (they were null).
#[test]
fn json_error_of_a_wrong_type_names_key_value_and_allowed() {
    let d = tmp();
    let case = d.path().join("c.toml");
    std::fs::write(&case, set(&m(), "pinion.teeth", "\"17\"")).unwrap();
    let r = run(d.path(), &["geometry", case.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("one JSON object");
    let e = &v["error"];
    assert_eq!(e["kind"], "syntax");
    assert_eq!(e["key"], "pinion.teeth");
    assert_eq!(e["value"], "\"17\"");
    assert!(
        e["allowed"]
            .as_str()
            .unwrap()
            .starts_with("must be an integer"),
        "{e}"
    );
    assert!(e["location"]["line"].as_u64().unwrap() > 0, "{e}");
    // A TOML parse error names no key.
    std::fs::write(&case, "[pair\n").unwrap();
    let r = run(d.path(), &["geometry", case.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("one JSON object");
    assert!(v["error"]["key"].is_null(), "{v}");
}

#[test]
fn modal_multibody_kind_says_which_analyses_take_it() {
    let t = example("paper002_startup_backlash_0.1.toml");
    let d = tmp();
    let r = judge_case(d.path(), "modal", t.as_bytes()).unwrap();
    assert_eq!(r, Verdict::Refused("model.kind".into()));
    let e = std::fs::read_to_string(d.path().join("stderr")).unwrap();
    assert!(
        !e.contains("must be one of \"12dof\", \"6dof\", \"torsional\", \"multibody\""),
        "self-contradicting message: {e}"
    );
    // Which analysis takes which kinds: modal the lumped ones (or a structure
    // case); multibody simulate and stress.
    assert!(
        e.contains("modal analysis takes model.kind = \"12dof\", \"6dof\" or \"torsional\""),
        "{e}"
    );
    assert!(e.contains("[[shaft]] or [housing]"), "{e}");
    assert!(
        e.contains("\"multibody\" is taken by simulate") && e.contains("and stress"),
        "{e}"
    );
}

// ---- the fuzz test: proptest over mutations of the examples ----------------------------------

/// Values that break things: zero, signs, extremes, non-numbers, wrong types.
const NASTY: &[&str] = &[
    "0",
    "-1",
    "-0.0",
    "1e-300",
    "1e300",
    "-1e300",
    "nan",
    "inf",
    "-inf",
    "17.5",
    "9223372036854775807",
    "-9223372036854775808",
    "1e20",
    "1e8",
    "0.999",
    "1",
    "\"17\"",
    "\"\"",
    "true",
    "[]",
    "{}",
    "[1, 2]",
    "1979-05-27",
];

/// (example, commands to run on its mutations). Every command on these takes
/// well under a second unmutated.
const BASES: &[(&str, &[&str])] = &[
    (
        "paper000_marine_17x44.toml",
        &["geometry", "impact", "simulate", "stiffness", "modal"],
    ),
    ("paper001_31x102.toml", &["geometry", "simulate"]),
    ("bench_12dof_lumped.toml", &["simulate", "modal"]),
    ("paper001_shafts.toml", &["modal", "response"]),
];

/// The value positions of a case: byte ranges of each `key = value` value
/// (top-level key lines and values inside inline tables).
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        let bytes = code.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i] == b'=' {
                let start = i + 1;
                let mut end = start;
                while end < bytes.len() && !matches!(bytes[end], b',' | b'}' | b'\n' | b'\r') {
                    end += 1;
                }
                if code[start..end].trim().starts_with('[') {
                    // An array value: replace the whole rest of the line.
                    end = code.trim_end().len();
                }
                if start < end {
                    spans.push((offset + start, offset + end));
                }
                i = end;
            } else {
                i += 1;
            }
        }
        offset += line.len();
    }
    spans
}

/// One mutation of a case text.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the value at span index `i` by a nasty value.
    Value(usize, usize),
    /// Delete line `i`.
    DeleteLine(usize),
    /// Duplicate line `i`.
    DuplicateLine(usize),
    /// Overwrite byte `i` with `b`.
    Byte(usize, u8),
    /// Truncate at byte `i`.
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<usize>(), 0..NASTY.len()).prop_map(|(i, v)| Mutation::Value(i, v)),
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Byte(i, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &[u8], m: &Mutation) -> Vec<u8> {
    let s = String::from_utf8_lossy(text).into_owned();
    match *m {
        Mutation::Value(i, v) => {
            let spans = value_spans(&s);
            if spans.is_empty() {
                return text.to_vec();
            }
            let (a, b) = spans[i % spans.len()];
            format!("{} {}{}", &s[..a], NASTY[v], &s[b..]).into_bytes()
        }
        Mutation::DeleteLine(i) | Mutation::DuplicateLine(i) => {
            let lines: Vec<&str> = s.split_inclusive('\n').collect();
            let i = i % lines.len().max(1);
            let mut out = String::new();
            for (j, l) in lines.iter().enumerate() {
                if j != i || matches!(m, Mutation::DuplicateLine(_)) {
                    out.push_str(l);
                }
                if j == i && matches!(m, Mutation::DuplicateLine(_)) {
                    out.push_str(l);
                }
            }
            out.into_bytes()
        }
        Mutation::Byte(i, b) => {
            let mut t = text.to_vec();
            if !t.is_empty() {
                let n = t.len();
                t[i % n] = b;
            }
            t
        }
        Mutation::Truncate(i) => text[..i % (text.len() + 1)].to_vec(),
    }
}

/// Cases per proptest run: each is a few runs of the binary of well under a second,
/// so the whole test stays within a minute or two on CI.
const FUZZ_CASES: u32 = 96;

proptest! {
    #![proptest_config(ProptestConfig {
        cases: FUZZ_CASES,
        failure_persistence: None,
        // A fixed seed: CI runs the same cases every time (set PROPTEST_RNG_SEED
        // to explore others); shrinking is capped since each try runs the binary.
        rng_seed: proptest::test_runner::RngSeed::Fixed(16),
        max_shrink_iters: 16,
        .. ProptestConfig::default()
    })]

    #[test]
    fn mutated_examples_run_or_are_refused_naming_a_key(
        base in 0..BASES.len(),
        command in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..3),
    ) {
        let (file, commands) = BASES[base];
        let command = commands[command % commands.len()];
        let mut text = example(file).into_bytes();
        for m in &mutations {
            text = apply(&text, m);
        }
        // Relative paths in shaft/housing cases resolve against the case's folder.
        let d = tmp();
        let r = judge_case(d.path(), command, &text);
        prop_assert!(
            r.is_ok(),
            "{command} on {file} with {mutations:?}: {}\n--- case ---\n{}",
            r.unwrap_err(),
            String::from_utf8_lossy(&text)
        );
    }
}

/// The census behind the figures of docs/reliability.md ("Bad input"): `n`
/// mutated cases (seed 2026, `HERRINGBONE_FUZZ_CASES`, default 400), outcomes
/// counted by class, every one judged as in the proptest. Runs in CI since its
/// last broken case was fixed (16 s here); `--nocapture` prints the counts.
#[test]
fn census_of_mutated_examples() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngSeed, TestRunner};
    let n: usize = std::env::var("HERRINGBONE_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400);
    let mut runner = TestRunner::new(Config {
        rng_seed: RngSeed::Fixed(2026),
        ..Config::default()
    });
    let strategy = (
        0..BASES.len(),
        any::<usize>(),
        prop::collection::vec(mutation(), 1..3),
    );
    let (mut ran, mut refused, mut syntax) = (0, 0, 0);
    let mut broken = Vec::new();
    for _ in 0..n {
        let (base, command, mutations) = strategy.new_tree(&mut runner).unwrap().current();
        let (file, commands) = BASES[base];
        let command = commands[command % commands.len()];
        let mut text = example(file).into_bytes();
        for m in &mutations {
            text = apply(&text, m);
        }
        let d = tmp();
        match judge_case(d.path(), command, &text) {
            Ok(Verdict::Ran) => ran += 1,
            Ok(Verdict::Refused(k)) if k.contains(':') => syntax += 1,
            Ok(Verdict::Refused(_)) => refused += 1,
            Err(e) => broken.push(format!("{command} {file} {mutations:?}: {e}")),
        }
    }
    eprintln!(
        "census: {n} runs: exit 0 finite {ran}, exit 2 naming a key {refused}, \
         exit 2 with file:line:column {syntax}, promise broken {}",
        broken.len()
    );
    assert!(broken.is_empty(), "{broken:#?}");
}
