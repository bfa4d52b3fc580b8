//! `herringbone modal CASE [--json] [--out DIR]`: modes of the linearised lumped
//! model at the mean mesh stiffness, and the mesh-harmonic crossings (Campbell).

use crate::common::{CaseArgs, Output};
use herringbone::case::Case;
use herringbone::dynamics::case::{self as dcase, Kind};
use herringbone::dynamics::modal;
use herringbone::report::{self, num, plot::LinePlot};
use herringbone::Error;
use serde_json::{json, Map, Value};

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let dc = dcase::read(&case.text, &case.file)?;
    let pair = if dc.lumped.is_none() {
        Some(herringbone::geometry::from_case(&case.text, &case.file)?)
    } else {
        None
    };
    // The LTCA/impact stages do not change the mean stiffness model used here
    // unless the case asks for the LTCA table; without it the modes use the
    // case's own stiffness source.
    let p = dc
        .params12(pair.as_ref(), &Default::default())
        .map_err(|e| {
            if matches!(dc.stiffness, dcase::StiffnessSource::Ltca) {
                Error::input(
                    "mesh.stiffness",
                    "\"ltca\"",
                    format!("modal needs the mean stiffness; {e}"),
                )
            } else {
                e
            }
        })?;
    let lin = match dc.kind {
        Kind::TwelveDof => modal::linearize12(&p),
        Kind::SixDof => modal::linearize6(&p),
        Kind::Torsional => modal::linearize_torsional(&p),
    };
    let modes = modal::modes(&lin)?;
    // The damped state matrix's roots (12-DOF: the bench README lists |λ|/2π of
    // these; the damping couples close modes and moves them apart).
    let damped = match dc.kind {
        Kind::TwelveDof => Some(modal::damped_modes(&lin, &modal::damping12(&p))?),
        _ => None,
    };
    let f_m = 1.0 / p.mesh_period_s;
    let rpm = pair
        .as_ref()
        .map(|g| g.operating.pinion_speed * 60.0 / (2.0 * std::f64::consts::PI));
    let mut jm = Vec::new();
    for m in &modes {
        let mut shape = Map::new();
        for (n, v) in lin.names.iter().zip(&m.shape) {
            shape.insert((*n).to_string(), num(n, *v)?);
        }
        jm.push(json!({
            "frequency_hz": num("frequency_hz", m.frequency_hz)?,
            "kind": m.kind.name(),
            "shape": shape,
            "energy_fractions": { "lateral": num("lateral", m.energy_fractions[0])?, "axial": num("axial", m.energy_fractions[1])?, "torsional": num("torsional", m.energy_fractions[2])? },
        }));
    }
    let cross = modal::campbell(&modes, f_m, 3);
    let mut jc = Vec::new();
    for c in &cross {
        let mut o = Map::new();
        o.insert("mode".into(), json!(c.mode));
        o.insert("harmonic".into(), json!(c.harmonic));
        o.insert("frequency_hz".into(), num("frequency_hz", c.frequency_hz)?);
        o.insert("speed_ratio".into(), num("speed_ratio", c.speed_ratio)?);
        if let Some(n) = rpm {
            o.insert(
                "pinion_speed_rpm".into(),
                num("pinion_speed_rpm", n * c.speed_ratio)?,
            );
        }
        jc.push(Value::Object(o));
    }
    let freqs: Vec<Value> = modes
        .iter()
        .map(|m| num("natural_frequencies_hz", m.frequency_hz))
        .collect::<Result<_, _>>()?;
    let mut json = json!({
        "model": dc.kind.name(),
        "natural_frequencies_hz": freqs,
        "modes": jm,
        "mesh_frequency_hz": num("mesh_frequency_hz", f_m)?,
        "campbell": jc,
    });
    if let Some(d) = &damped {
        let jd = d
            .iter()
            .map(|m| {
                Ok(json!({
                    "frequency_hz": num("damped_modes.frequency_hz", m.frequency_hz)?,
                    "damped_frequency_hz": num("damped_modes.damped_frequency_hz", m.damped_frequency_hz)?,
                    "damping_ratio": num("damped_modes.damping_ratio", m.damping_ratio)?,
                }))
            })
            .collect::<Result<Vec<Value>, Error>>()?;
        json["damped_modes"] = Value::Array(jd);
    }
    let mut text = format!("herringbone modal: {} ({} model linearised at the mean mesh stiffness {:.4e} N/m per half)\n", case.file, dc.kind.name(), p.k_mean());
    text.push_str(
        "  mode  frequency_hz  kind       mesh-harmonic crossings (× case speed: 1×, 2×, 3× f_m)\n",
    );
    for (i, m) in modes.iter().enumerate() {
        let c: Vec<String> = cross
            .iter()
            .filter(|c| c.mode == i)
            .map(|c| format!("{:.3}", c.speed_ratio))
            .collect();
        text.push_str(&format!(
            "  {:>4}  {:>12.2}  {:<9}  {}\n",
            i + 1,
            m.frequency_hz,
            m.kind.name(),
            c.join(", ")
        ));
    }
    text.push_str(&format!(
        "  mesh frequency at the case speed: {f_m:.2} Hz\n"
    ));
    if let Some(d) = &damped {
        text.push_str(
            "  damped modes (state matrix): |λ|/2π Hz, damped Im λ/2π Hz, damping ratio\n",
        );
        for (i, m) in d.iter().enumerate() {
            text.push_str(&format!(
                "  {:>4}  {:>12.2}  {:>12.2}  {:.4}\n",
                i + 1,
                m.frequency_hz,
                m.damped_frequency_hz,
                m.damping_ratio
            ));
        }
    }
    if let Some(dir) = &args.common.out {
        report::write_json(&dir.join("summary.json"), &json)?;
        let idx: Vec<f64> = (1..=modes.len()).map(|i| i as f64).collect();
        let f: Vec<f64> = modes.iter().map(|m| m.frequency_hz).collect();
        report::write_csv(
            &dir.join("modes.csv"),
            &["mode", "frequency_hz"],
            &[&idx, &f],
        )?;
        // Campbell diagram: h f_m against speed ratio, with the natural frequencies.
        let s: Vec<f64> = (0..=40).map(|i| i as f64 * 0.05).collect();
        let mut plot = LinePlot::new("Campbell diagram", "speed / case speed", "frequency (Hz)");
        for h in 1..=3 {
            let y: Vec<f64> = s.iter().map(|x| x * h as f64 * f_m).collect();
            plot.line(&format!("{h}×f_m"), &s, &y);
        }
        for (i, m) in modes
            .iter()
            .enumerate()
            .filter(|(_, m)| m.frequency_hz > 0.0 && m.frequency_hz < 3.0 * 2.0 * f_m)
        {
            plot.line(
                &format!("mode {} ({})", i + 1, m.kind.name()),
                &[0.0, 2.0],
                &[m.frequency_hz, m.frequency_hz],
            );
        }
        plot.write_svg(&dir.join("campbell.svg"))?;
    }
    Ok(Output { json, text })
}
