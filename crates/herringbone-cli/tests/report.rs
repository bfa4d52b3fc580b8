//! The report as a person would check it: every example kind run with `--out
//! --report`, then
//! * every SVG plot of every kind checked for overlapping text boxes (measured with
//!   the bundled font, `herringbone_report::textbox`);
//! * `herringbone report OUT_DIR` rebuilds the same page;
//! * each report loaded in headless Chromium: no console error, nothing fetched,
//!   every `<svg>` with a non-empty box, no text overlapping another (measured in
//!   the page), and a PNG screenshot written. Skipped, with the reason printed,
//!   where Chromium is absent (CI installs it: `.ci/run`).
//!
//! Plus `init` (the template parses and validates) and `completions`.

mod common;

use common::{assert_success, json_of, run, stderr};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// One cheap run of each kind of outcome (the whole set takes a few seconds).
const RUNS: &[(&str, &str, &[&str])] = &[
    ("geometry", "paper001_31x102.toml", &[]),
    (
        "stiffness",
        "paper001_stiffness_hub.toml",
        &["--positions", "16", "--slices", "12"],
    ),
    ("impact", "paper000_contact_ratio_study.toml", &[]),
    ("simulate", "paper000_contact_ratio_330.toml", &[]),
    ("simulate", "paper002_startup_backlash_0.1.toml", &[]),
    ("simulate", "paper001_multibody.toml", &[]),
    ("modal", "paper000_marine_17x44.toml", &[]),
    ("modal", "paper001_shafts.toml", &[]),
    // The stress plots (flank pressure maps, stress over a pass) are plot types
    // of their own for the overlap and Chromium checks.
    ("stress", "paper001_stress.toml", &[]),
    (
        "sweep",
        "paper000_marine_17x44.toml",
        &[
            "--set",
            "operating.pinion_speed_rpm=1800,2000",
            "--set",
            "run.keep_cycles=20",
            "--set",
            "run.discard_cycles=10",
        ],
    ),
];

/// Run every case once (shared by the tests of this file); returns the out dirs.
fn outputs() -> &'static Vec<(String, PathBuf)> {
    static OUT: OnceLock<Vec<(String, PathBuf)>> = OnceLock::new();
    OUT.get_or_init(|| {
        let root = std::env::temp_dir().join(format!("hb-report-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let mut v = Vec::new();
        for (k, (cmd, case, extra)) in RUNS.iter().enumerate() {
            let dir = root.join(format!("{k}_{cmd}_{}", case.trim_end_matches(".toml")));
            let case_path = examples().join(case);
            let mut args: Vec<String> = vec![
                cmd.to_string(),
                case_path.display().to_string(),
                "--out".into(),
                dir.display().to_string(),
                "--report".into(),
                "--quiet".into(),
            ];
            if k == 0 {
                args.push("--png".into());
            }
            args.extend(extra.iter().map(|s| s.to_string()));
            let out = run(&args);
            assert_success(&out);
            v.push((format!("{cmd} {case}"), dir));
        }
        // The housing response to the multibody run's bearing forces (needs gmsh;
        // ~20 s in a debug build).
        let gmsh = std::process::Command::new("gmsh")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
        if gmsh {
            let forces = v
                .iter()
                .find(|(n, _)| n.contains("paper001_multibody"))
                .map(|(_, d)| d.join("bearing_forces.csv"))
                .unwrap();
            let dir = root.join("response_housing");
            let out = run([
                "response".as_ref(),
                examples().join("housing/paper001_forces.toml").as_os_str(),
                "--forces".as_ref(),
                forces.as_os_str(),
                "--out".as_ref(),
                dir.as_os_str(),
                "--report".as_ref(),
                "--quiet".as_ref(),
            ]);
            assert_success(&out);
            v.push(("response housing/paper001_forces.toml".into(), dir));
        } else {
            eprintln!("skipped: the housing response report (gmsh not on PATH)");
        }
        v
    })
}

#[test]
fn every_run_writes_a_self_contained_report_with_its_sections() {
    for (name, dir) in outputs() {
        let html = std::fs::read_to_string(dir.join("report.html"))
            .unwrap_or_else(|e| panic!("{name}: no report.html: {e}"));
        assert!(html.starts_with("<!DOCTYPE html>"), "{name}");
        // Self-contained: no script, no external reference of any kind.
        for bad in ["<script", "src=", "href=\"http", "url(", "@import", "<link"] {
            assert!(!html.contains(bad), "{name}: report contains {bad}");
        }
        // The case as given, the provenance and every plot inline.
        let case = std::fs::read_to_string(dir.join("case.toml")).unwrap();
        assert!(html.contains("Inputs, assumptions and warnings"), "{name}");
        assert!(html.contains("case SHA-256"), "{name}");
        let first_line = case.lines().find(|l| !l.trim().is_empty()).unwrap();
        let esc = first_line
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
            .replace('\'', "&#39;");
        assert!(html.contains(&esc), "{name}: case text missing");
        let svgs = std::fs::read_dir(dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == "svg")
            })
            .count();
        assert!(svgs > 0, "{name}: no plots");
        assert_eq!(
            html.matches("<svg").count(),
            svgs,
            "{name}: every plot inline once"
        );
    }
    // Published values from the paper files beside the examples (not from the template).
    let by = |s: &str| &outputs().iter().find(|(n, _)| n.contains(s)).unwrap().1;
    let html =
        std::fs::read_to_string(by("paper000_contact_ratio_330").join("report.html")).unwrap();
    assert!(
        html.contains("Published values beside ours")
            && html.contains("RMS mesh acceleration, ε = 3.30 (Table 3)")
    );
    if let Some((_, d)) = outputs().iter().find(|(n, _)| n.starts_with("response")) {
        let html = std::fs::read_to_string(d.join("report.html")).unwrap();
        assert!(
            html.contains("housing displacement at f_m, point A, x (Table 14)"),
            "housing: paper 001 Table 14"
        );
    }
    let html = std::fs::read_to_string(by("sweep").join("report.html")).unwrap();
    assert!(
        html.contains("points (2 rows)"),
        "a sweep's report has one row per point"
    );
    // --png wrote a PNG beside every SVG.
    let geo = by("geometry");
    assert!(geo.join("mesh.png").is_file());
    let png = std::fs::read(geo.join("mesh.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn no_two_texts_overlap_in_any_plot() {
    let mut bad = Vec::new();
    for (name, dir) in outputs() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "svg"))
            .collect();
        files.sort();
        for f in files {
            let svg = std::fs::read_to_string(&f).unwrap();
            for (a, b) in herringbone::report::textbox::overlaps(&svg) {
                bad.push(format!(
                    "{name} {}: {:?} overlaps {:?}",
                    f.file_name().unwrap().to_string_lossy(),
                    a.text,
                    b.text
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The start-up's steady spectra mark every mesh order of their band (0-10 f_m):
/// the largest peaks of paper 002's start-up are at 7-9 f_m, where 1-5 were marked.
#[test]
fn startup_spectra_mark_every_mesh_order_of_their_band() {
    let (_, dir) = outputs()
        .iter()
        .find(|(n, _)| n.contains("paper002_startup"))
        .unwrap();
    for file in ["speed_spectrum.svg", "force_spectrum.svg"] {
        let svg = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(svg.contains(">1 f_m = 48.0 Hz</text>"), "{file}");
        for h in 2..=9 {
            assert!(svg.contains(&format!(">{h} f_m</text>")), "{file}: {h} f_m");
        }
    }
}

/// The shaft mode shapes hold a line in every corner (all start and end near 0,
/// the rigid mode runs along the top): the legend stands in a column right of
/// the plot area, right of every vertex of every mode shape.
#[test]
fn shaft_mode_legend_stands_right_of_every_mode_shape() {
    let (_, dir) = outputs()
        .iter()
        .find(|(n, _)| n.contains("paper001_shafts"))
        .unwrap();
    for shaft in ["active", "driven"] {
        let svg = std::fs::read_to_string(dir.join(format!("shaft_{shaft}_modes.svg"))).unwrap();
        let rect = svg
            .lines()
            .find(|l| l.contains("fill-opacity=\"0.88\""))
            .expect("a legend box");
        let x: f64 = rect
            .split(" x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let mut vertices = 0;
        for l in svg
            .lines()
            .filter(|l| l.starts_with("<polyline fill=\"none\" stroke=\""))
        {
            let pts = l
                .split(" points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            let xs: Vec<f64> = pts
                .split_whitespace()
                .map(|p| p.split(',').next().unwrap().parse().unwrap())
                .collect();
            // The legend's own samples start 5 px inside its box.
            if xs.iter().all(|v| *v > x) {
                continue;
            }
            vertices += xs.len();
            assert!(
                xs.iter().all(|v| *v < x),
                "{shaft}: a mode shape under the legend at x = {x}"
            );
        }
        assert!(
            vertices >= 8 * 2,
            "{shaft}: {vertices} vertices of mode shapes"
        );
    }
}

/// Paper 002's halves are alike: their tangential and radial forces (and the
/// normal force) coincide, so each is drawn once and named with the largest
/// difference; the axial forces are mirror images and keep a line each.
#[test]
fn identical_halves_are_drawn_once_with_their_largest_difference() {
    let (_, dir) = outputs()
        .iter()
        .find(|(n, _)| n.contains("paper002_startup"))
        .unwrap();
    let svg = std::fs::read_to_string(dir.join("mesh_force_components.svg")).unwrap();
    assert_eq!(
        svg.matches(">left = right half (max difference ").count(),
        2,
        "tangential and radial"
    );
    assert_eq!(svg.matches(">left half</text>").count(), 1, "axial only");
    assert_eq!(svg.matches(">right half</text>").count(), 1, "axial only");
    let normal = std::fs::read_to_string(dir.join("mesh_force.svg")).unwrap();
    assert!(normal.contains(">left = right half (max difference "));
    assert!(!normal.contains(">right half</text>"));
}

#[test]
fn report_command_rebuilds_the_same_page_and_refuses_a_non_run_dir() {
    for (name, dir) in outputs() {
        let before = std::fs::read(dir.join("report.html")).unwrap();
        let out = run(["report".as_ref(), dir.as_os_str()]);
        assert_success(&out);
        assert_eq!(
            before,
            std::fs::read(dir.join("report.html")).unwrap(),
            "{name}"
        );
    }
    let empty = std::env::temp_dir().join(format!("hb-report-empty-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let out = run(["report".as_ref(), empty.as_os_str()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("OUT_DIR"));
    // --report without --out is bad input naming the flag.
    let out = run(["geometry", "--report"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--report"), "{}", stderr(&out));
}

#[test]
fn init_writes_cases_that_validate_and_completions_are_printed() {
    let dir = std::env::temp_dir().join(format!("hb-init-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for example in [None, Some("paper000"), Some("paper001"), Some("paper002")] {
        let p = dir.join(format!("{}.toml", example.unwrap_or("template")));
        let mut args = vec!["init".to_string(), p.display().to_string()];
        if let Some(e) = example {
            args.extend(["--example".into(), e.into()]);
        }
        assert_success(&run(&args));
        let text = std::fs::read_to_string(&p).unwrap();
        // Parses and validates (the facade reads every stage's sections).
        let case = herringbone::Case::from_text(text.clone(), &p.display().to_string())
            .unwrap_or_else(|e| panic!("{example:?}: {e}"));
        herringbone::Inputs::from_case(&case).unwrap_or_else(|e| panic!("{example:?}: {e}"));
        if example.is_none() {
            // Every stage's section is there, commented or not, with units.
            for s in [
                "[pair]",
                "[stiffness]",
                "[impact]",
                "[model]",
                "[run]",
                "[multibody]",
                "[[shaft]]",
                "[housing]",
                "[response]",
            ] {
                assert!(text.contains(s), "template lacks {s}");
            }
            let g = json_of(["geometry", p.to_str().unwrap(), "--json"]);
            assert!(g["total_contact_ratio"].as_f64().unwrap() > 1.0);
        }
        // Never overwrites.
        let again = run(&args);
        assert_eq!(again.status.code(), Some(2));
    }
    for shell in ["bash", "zsh", "fish"] {
        let out = run(["completions", shell]);
        assert_success(&out);
        let s = String::from_utf8(out.stdout).unwrap();
        // fish spells long flags `-l report`.
        assert!(
            s.len() > 1000 && s.contains("simulate") && s.contains("report"),
            "{shell}"
        );
    }
}

/// The page's own measurement, injected into a copy of the report (the report
/// itself has no script): errors, fetched resources, SVG boxes, text overlaps.
const MEASURE: &str = r##"<script>
window.__errs = [];
window.addEventListener('error', e => __errs.push(String(e.message || e.type)), true);
const __ce = console.error; console.error = function (...a) { __errs.push(a.join(' ')); __ce.apply(console, a); };
window.addEventListener('load', () => {
  const svgs = [...document.querySelectorAll('body svg')].filter(s => !s.parentElement.closest('svg'));
  const empty = svgs.filter(s => { const r = s.getBoundingClientRect(); return !(r.width > 1 && r.height > 1); }).length;
  const boxes = [];
  document.querySelectorAll('svg text').forEach(t => {
    const r = t.getBoundingClientRect();
    if (t.textContent.trim() && r.width > 0) boxes.push({t: t.textContent.trim().slice(0, 50), n: boxes.length, x0: r.left, y0: r.top, x1: r.right, y1: r.bottom});
  });
  const w = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  let node, id = 0;
  while ((node = w.nextNode())) {
    id++;
    if (!node.textContent.trim() || node.parentElement.closest('svg')) continue;
    const rg = document.createRange(); rg.selectNodeContents(node);
    for (const r of rg.getClientRects()) if (r.width > 0 && r.height > 0)
      boxes.push({t: node.textContent.trim().slice(0, 50), n: 'h' + id, x0: r.left, y0: r.top, x1: r.right, y1: r.bottom});
  }
  boxes.sort((a, b) => a.y0 - b.y0);
  const over = [];
  for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length && boxes[j].y0 < boxes[i].y1; j++) {
    const a = boxes[i], b = boxes[j];
    if (a.n === b.n) continue;
    const ox = Math.min(a.x1, b.x1) - Math.max(a.x0, b.x0), oy = Math.min(a.y1, b.y1) - Math.max(a.y0, b.y0);
    if (ox > 1.5 && oy > 1.5) over.push(a.t + ' | ' + b.t);
  }
  // Resource Timing leaves out file:// loads, so also list every element that
  // would fetch something (src, href other than #anchors, stylesheet links).
  const res = performance.getEntriesByType('resource').map(e => e.name).concat(
    [...document.querySelectorAll('[src], link[href], a[href]:not([href^="#"]), object, embed, iframe')].map(e => e.outerHTML.slice(0, 80)));
  const pre = document.createElement('pre'); pre.id = 'hb-measure';
  pre.textContent = JSON.stringify({errors: __errs, resources: res, svgs: svgs.length, empty_svgs: empty, texts: boxes.length, overlaps: over.slice(0, 20), n_overlaps: over.length});
  document.body.appendChild(pre);
});
</script>"##;

fn chromium() -> Option<PathBuf> {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        if let Ok(o) = std::process::Command::new("which").arg(c).output() {
            if o.status.success() {
                return Some(PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
            }
        }
    }
    None
}

fn chromium_args(profile: &Path) -> Vec<String> {
    vec![
        "--headless".into(),
        "--no-sandbox".into(),
        "--disable-gpu".into(),
        "--no-first-run".into(),
        "--disable-extensions".into(),
        "--hide-scrollbars".into(),
        format!("--user-data-dir={}", profile.display()),
        "--virtual-time-budget=5000".into(),
        "--window-size=1100,1400".into(),
    ]
}

#[test]
fn every_report_loads_cleanly_in_headless_chromium() {
    let Some(chrome) = chromium() else {
        eprintln!("skipped: chromium not found on PATH (.ci/run installs it with apt-get install chromium)");
        return;
    };
    let measure = |page: &Path, profile: &Path| -> Result<serde_json::Value, String> {
        let out = std::process::Command::new(&chrome)
            .args(chromium_args(profile))
            .arg("--dump-dom")
            .arg(format!("file://{}", page.display()))
            .output()
            .expect("chromium starts");
        let dom = String::from_utf8_lossy(&out.stdout);
        let m = dom
            .split("<pre id=\"hb-measure\">")
            .nth(1)
            .and_then(|s| s.split("</pre>").next())
            .ok_or_else(|| {
                format!(
                    "no measurement in the DOM; stderr {}",
                    String::from_utf8_lossy(&out.stderr)
                )
            })?;
        let m = m
            .replace("&quot;", "\"")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&amp;", "&");
        serde_json::from_str(&m).map_err(|e| format!("{e}: {m}"))
    };
    // The probe itself must see what it looks for: a page with two overlapping
    // texts, a script error, an empty SVG and a fetched image (a failed fetch
    // shows as an error event).
    let control_dir = std::env::temp_dir().join(format!("hb-probe-control-{}", std::process::id()));
    std::fs::create_dir_all(&control_dir).unwrap();
    let control = control_dir.join("control.html");
    let png = herringbone::report::png::svg_to_png(
        "<svg xmlns='http://www.w3.org/2000/svg' width='4' height='4'><rect width='4' height='4'/></svg>",
    )
    .unwrap();
    std::fs::write(control_dir.join("present.png"), png).unwrap();
    std::fs::write(
        &control,
        format!(
            "<!DOCTYPE html><html><head>{MEASURE}<style></style></head><body>\
             <svg width=\"300\" height=\"100\"><text x=\"10\" y=\"50\" font-size=\"20\">overlapping</text>\
             <text x=\"30\" y=\"55\" font-size=\"20\">labels</text></svg><svg width=\"0\" height=\"0\"></svg>\
             <img src=\"present.png\"><script>no_such_function();</script></body></html>"
        ),
    )
    .unwrap();
    let v = measure(&control, &control_dir.join("profile")).unwrap();
    assert!(v["n_overlaps"].as_u64().unwrap() >= 1, "{v}");
    assert!(!v["errors"].as_array().unwrap().is_empty(), "{v}");
    assert_eq!(v["empty_svgs"].as_u64(), Some(1), "{v}");
    assert!(!v["resources"].as_array().unwrap().is_empty(), "{v}");
    let _ = std::fs::remove_dir_all(&control_dir);

    let mut failures = Vec::new();
    for (name, dir) in outputs() {
        let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
        let probe = dir.join("report_probe.html");
        std::fs::write(
            &probe,
            html.replacen("<style>", &format!("{MEASURE}<style>"), 1),
        )
        .unwrap();
        let profile = dir.join("chromium-profile");
        let v = match measure(&probe, &profile) {
            Ok(v) => v,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        eprintln!(
            "{name}: {} svgs, {} text boxes measured",
            v["svgs"], v["texts"]
        );
        if !v["errors"].as_array().unwrap().is_empty() {
            failures.push(format!("{name}: console errors {}", v["errors"]));
        }
        if !v["resources"].as_array().unwrap().is_empty() {
            failures.push(format!("{name}: fetched {}", v["resources"]));
        }
        if v["svgs"].as_u64().unwrap() == 0 || v["empty_svgs"].as_u64().unwrap() != 0 {
            failures.push(format!(
                "{name}: {} of {} svgs empty",
                v["empty_svgs"], v["svgs"]
            ));
        }
        if v["n_overlaps"].as_u64().unwrap() != 0 {
            failures.push(format!(
                "{name}: {} overlapping texts, e.g. {}",
                v["n_overlaps"], v["overlaps"]
            ));
        }
        // The screenshot (a person's view of the page).
        let shot = dir.join("report.png");
        let out = std::process::Command::new(&chrome)
            .args(chromium_args(&profile))
            .arg(format!("--screenshot={}", shot.display()))
            .arg(format!("file://{}", dir.join("report.html").display()))
            .output()
            .expect("chromium starts");
        match std::fs::read(&shot) {
            Ok(p) if p.len() > 1000 && &p[1..4] == b"PNG" => {}
            _ => failures.push(format!(
                "{name}: no screenshot; {}",
                String::from_utf8_lossy(&out.stderr)
            )),
        }
        let _ = std::fs::remove_dir_all(&profile);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
