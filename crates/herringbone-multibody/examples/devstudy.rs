//! Developer tool: the start-up with one kind of deviation at a time, scaled, and
//! its contact episodes (for the study of the start-up peak with deviations).
//! `cargo run -p herringbone-multibody --example devstudy -- CASE KIND SCALE SEED [sym] [csv=FILE]`
//! KIND: all | pitch | profile | form | helix | runout | none; the deviations are the
//! case's `[deviations]` grade (6 if the case has none) drawn with SEED, the other
//! kinds set to zero and the rest multiplied by SCALE. `sym`: the right half's teeth
//! take the left half's deviations (the halves alike).
use herringbone_geometry::deviation::{PairDeviations, Runout};
use std::io::Write;

fn keep(dev: &mut PairDeviations, kind: &str, scale: f64, sym: bool) {
    for g in [&mut dev.pinion, &mut dev.gear] {
        for h in 0..2 {
            for t in g.halves[h].iter_mut() {
                let k = |on: bool, v: f64| if on || kind == "all" { v * scale } else { 0.0 };
                t.f_pt = k(kind == "pitch", t.f_pt);
                t.f_ha = k(kind == "profile", t.f_ha);
                t.f_fa = k(kind == "form", t.f_fa);
                t.f_hb = k(kind == "helix", t.f_hb);
            }
        }
        if kind == "runout" || kind == "all" {
            g.runout.eccentricity *= scale;
        } else {
            g.runout = Runout::default();
        }
        if sym {
            g.halves[1] = g.halves[0].clone();
        }
    }
}

const USAGE: &str = "usage: devstudy CASE KIND SCALE SEED [sym] [stats] [ep] [gap=F] [csv=FILE]";

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        return Err(USAGE.into());
    }
    let (path, kind) = (&args[1], args[2].as_str());
    const KINDS: [&str; 7] = ["all", "pitch", "profile", "form", "helix", "runout", "none"];
    if !KINDS.contains(&kind) {
        return Err(format!("KIND = {kind:?}: must be one of {KINDS:?}").into());
    }
    let scale: f64 = args[3]
        .parse()
        .map_err(|_| format!("SCALE = {:?}: must be a number", args[3]))?;
    let seed: u64 = args[4]
        .parse()
        .map_err(|_| format!("SEED = {:?}: must be a non-negative integer", args[4]))?;
    let sym = args.iter().any(|a| a == "sym");
    let csv = args.iter().find_map(|a| a.strip_prefix("csv="));
    let episodes = args.iter().any(|a| a == "ep");
    let fraction = args.iter().find_map(|a| a.strip_prefix("gap="));
    let mut text = std::fs::read_to_string(path).map_err(|e| format!("CASE = {path:?}: {e}"))?;
    if !text.contains("[deviations]") {
        text.push_str(&format!("\n[deviations]\ngrade = 6\nseed = {seed}\n"));
    }
    if let Some(f) = fraction {
        text = text.replace(
            "initial_backlash_fraction = 0.5",
            &format!("initial_backlash_fraction = {f}"),
        );
    }
    let doc = herringbone_core::Doc::parse(&text, path)?;
    let pair = herringbone_geometry::case::from_doc(&doc)?;
    let cfg = herringbone_multibody::config::MultibodyConfig::from_doc(
        &doc,
        pair.operating.pinion_speed,
        pair.operating.load_torque,
        2.0 * pair.face_width + pair.groove_width,
    )?;
    let mut dev = herringbone_geometry::deviation::case::resolve_doc(&doc, Some(&pair))?
        .ok_or("the case has no [deviations] after adding grade 6")?
        .deviations;
    keep(&mut dev, kind, scale, sym);
    if args.iter().any(|a| a == "stats") {
        for (name, g) in [("pinion", &dev.pinion), ("gear", &dev.gear)] {
            for h in 0..2 {
                let big = |f: &dyn Fn(&herringbone_geometry::deviation::ToothDeviation) -> f64| {
                    g.halves[h].iter().map(|t| f(t).abs()).fold(0.0, f64::max) * 1e6
                };
                let pos = g.pitch_positions(h);
                let (lo, hi) = pos
                    .iter()
                    .fold((0.0f64, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
                println!(
                    "{name} half {h}: max |f_pt| {:.2} um, positions {:.2}..{:.2} um, max |f_Ha| {:.2} |f_fa| {:.2} |f_Hb| {:.2} um, e {:.2} um",
                    big(&|t| t.f_pt), lo * 1e6, hi * 1e6, big(&|t| t.f_ha), big(&|t| t.f_fa), big(&|t| t.f_hb),
                    g.runout.eccentricity * 1e6
                );
            }
        }
    }
    let use_dev = if kind == "none" { None } else { Some(&dev) };
    let sim = herringbone_multibody::simulate_with(&pair, &cfg, use_dev, |_, _| {})?;
    let s = &sim.series;
    let sm = &sim.summary;
    let (ip, _) = s
        .total_normal
        .iter()
        .enumerate()
        .filter(|(i, _)| s.time[*i] <= 0.05)
        .fold((0, 0.0), |a, (i, &f)| if f > a.1 { (i, f) } else { a });
    // Steady share of the halves (after 0.1 s) and the first contact.
    let i0 = s.time.iter().position(|&t| t >= 0.1).unwrap_or(0);
    let mean = |v: &[f64]| v[i0..].iter().sum::<f64>() / (v.len() - i0).max(1) as f64;
    let (ml, mr) = (mean(&s.normal[0]), mean(&s.normal[1]));
    let first = s.total_normal.iter().position(|&f| f > 0.0).unwrap_or(0);
    print!(
        "first contact {:.5} s drive gap at t=0 {:.2} um | steady normal L {:.1} R {:.1} | ",
        s.time[first], s.drive_gap_um[0], ml, mr
    );
    println!(
        "{kind} x{scale} seed {seed}{}: peak {:.1} N at {:.5} s (halves {:.1} / {:.1}, pairs {} + {}, drive gap {:.2} back {:.2} um) | steady {:.1}..{:.1} (range {:.1}) | mean Ft {:.2} | axial resultant {:.2}",
        if sym { " sym" } else { "" },
        sm.startup_peak_mesh_force_n,
        s.time[ip],
        s.normal[0][ip],
        s.normal[1][ip],
        s.pairs[0][ip],
        s.pairs[1][ip],
        s.drive_gap_um[ip],
        s.back_gap_um[ip],
        sm.steady_mesh_force_min_n,
        sm.steady_mesh_force_max_n,
        sm.steady_mesh_force_max_n - sm.steady_mesh_force_min_n,
        sm.mean_tangential_force_n,
        sm.mean_axial_resultant_n
    );
    // Contact episodes before 50 ms: start, end, peak, its time and split, the flank.
    let mut i = 0;
    let n = s.time.len();
    let mut k = 0;
    while episodes && i < n && s.time[i] <= 0.05 && k < 12 {
        if s.total_normal[i] > 0.0 {
            let i0 = i;
            let mut im = i;
            let mut impulse = 0.0;
            while i < n && s.total_normal[i] > 0.0 {
                impulse += s.total_normal[i] * (s.time[1] - s.time[0]);
                if s.total_normal[i] > s.total_normal[im] {
                    im = i;
                }
                i += 1;
            }
            let flank = if s.drive_gap_um[im] < s.back_gap_um[im] {
                "drive"
            } else {
                "back"
            };
            // Approach speed at the start: the transmission error's rate (µm per output step).
            let dte = if i0 > 0 {
                (s.transmission_error_um[i0] - s.transmission_error_um[i0 - 1])
                    / (s.time[i0] - s.time[i0 - 1])
                    * 1e-6
            } else {
                0.0
            };
            println!(
                "  contact {:.5}..{:.5} s {flank}: peak {:.1} N at {:.5} (L {:.1} R {:.1}, pairs {} + {}), impulse {:.4} N s, TE rate at start {:.4} m/s, pinion {:.2} deg/s",
                s.time[i0],
                s.time[i.min(n - 1)],
                s.total_normal[im],
                s.time[im],
                s.normal[0][im],
                s.normal[1][im],
                s.pairs[0][im],
                s.pairs[1][im],
                impulse,
                dte,
                s.pinion_speed_deg_s[i0]
            );
            k += 1;
        } else {
            i += 1;
        }
    }
    if let Some(f) = csv {
        let mut w = std::io::BufWriter::new(
            std::fs::File::create(f).map_err(|e| format!("csv = {f:?}: {e}"))?,
        );
        writeln!(
            w,
            "t,normal_l,normal_r,drive_gap_um,back_gap_um,te_um,axial"
        )?;
        for i in 0..n {
            if s.time[i] > 0.06 {
                break;
            }
            writeln!(
                w,
                "{},{},{},{},{},{},{}",
                s.time[i],
                s.normal[0][i],
                s.normal[1][i],
                s.drive_gap_um[i],
                s.back_gap_um[i],
                s.transmission_error_um[i],
                s.axial_resultant[i]
            )?;
        }
    }
    Ok(())
}
