//! `herringbone response CASE [--forces CSV]`: the housing's forced response to
//! bearing forces by modal superposition (paper 001 §5.2), or — for a case with
//! `[[shaft]]` and no `[housing]` — a shaft's response to a force at a disk
//! (a `simulate` time_series.csv mesh force, or a harmonic amplitude), with the
//! bearing forces it passes to the housing.

use crate::common::{CaseArgs, Output};
use herringbone::case::Case;
use herringbone::report::{num, write_atomic, write_csv, write_json};
use herringbone::structure::{config, study};
use herringbone::Error;
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Bearing forces CSV (`time_s`, then `<bearing>_fx_n,_fy_n,_fz_n`), or for a
    /// shaft case the force CSV (`time_s` and `response.force_columns`); overrides `response.forces_csv`.
    #[arg(long, value_name = "CSV")]
    pub forces: Option<PathBuf>,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let v = config::view(&case.text, &case.file)?;
    if v.housing.is_none() && v.shaft.is_some() {
        return run_shaft(case, args, &v);
    }
    let raw_h = v.housing.as_ref().ok_or_else(|| {
        Error::input(
            "housing",
            "<missing>",
            "a [housing] section (the housing's response) or [[shaft]] sections (a shaft's)",
        )
    })?;
    let hc = config::housing(raw_h, &case.file)?;
    let raw_r = v.response.clone().unwrap_or_default();
    let mut rc = config::response(&raw_r, &case.file)?;
    if let Some(f) = &args.forces {
        rc.forces_csv = Some(f.clone());
    }
    let csv = rc.forces_csv.clone().ok_or_else(|| {
        Error::input(
            "response.forces_csv",
            "<missing>",
            "a bearing-force CSV (or --forces CSV)",
        )
    })?;
    let names: Vec<String> = hc.bearings.iter().map(|b| b.0.clone()).collect();
    let forces = config::read_forces(&csv, &names)?;
    let hm = study::housing_modal(&hc)?;
    let r = study::housing_response(&hm, &rc, &forces)?;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "housing response: {} modes, {} DOFs, {} samples, dt = {:.3e} s",
        hm.modes.count(),
        hm.housing.map.n,
        r.time.len(),
        r.dt
    );
    let _ = writeln!(
        text,
        "{:<10} {:>3} {:>14} {:>14} {:>14} {:>12} {:>16}",
        "point",
        "dir",
        "peak disp um",
        "peak vel um/s",
        "peak acc m/s2",
        "dominant Hz",
        "at mesh freq um"
    );
    let mut points = Vec::new();
    for c in &r.channels {
        let pd = herringbone::structure::response::peak(&c.displacement);
        let pv = herringbone::structure::response::peak(&c.velocity);
        let pa = herringbone::structure::response::peak(&c.acceleration);
        let _ = writeln!(
            text,
            "{:<10} {:>3} {:>14.4} {:>14.2} {:>14.4} {:>12.1} {:>16.5}",
            c.point,
            c.direction,
            pd * 1e6,
            pv * 1e6,
            pa,
            c.dominant_frequency_hz,
            c.spectrum_at_mesh_m * 1e6
        );
        let harm: Vec<serde_json::Value> = c
            .harmonic_amplitude_m
            .iter()
            .map(|a| num("harmonic_amplitude_um", a * 1e6))
            .collect::<Result<_, _>>()?;
        points.push(json!({
            "point": c.point, "direction": c.direction.to_string(),
            "peak_displacement_um": num("peak_displacement_um", pd * 1e6)?,
            "peak_velocity_um_s": num("peak_velocity_um_s", pv * 1e6)?,
            "peak_acceleration_m_s2": num("peak_acceleration_m_s2", pa)?,
            "dominant_frequency_hz": num("dominant_frequency_hz", c.dominant_frequency_hz)?,
            "spectrum_amplitude_at_mesh_frequency_um": num("spectrum_amplitude_at_mesh_frequency_um", c.spectrum_at_mesh_m * 1e6)?,
            "harmonic_amplitude_um": harm,
        }));
    }
    let mut hs = Vec::new();
    let _ = writeln!(text, "stress hot spots (max von Mises over the run):");
    for h in &r.hot_spots {
        let _ = writeln!(
            text,
            "  element {:>7} at ({:.0}, {:.0}, {:.0}) mm: {:.3} MPa at t = {:.4} s, near {}",
            h.element,
            h.centroid[0] * 1e3,
            h.centroid[1] * 1e3,
            h.centroid[2] * 1e3,
            h.max_von_mises_pa * 1e-6,
            h.time_s,
            h.nearest_group
        );
        hs.push(json!({
            "element": h.element,
            "x_mm": num("x_mm", h.centroid[0] * 1e3)?, "y_mm": num("y_mm", h.centroid[1] * 1e3)?, "z_mm": num("z_mm", h.centroid[2] * 1e3)?,
            "max_von_mises_mpa": num("max_von_mises_mpa", h.max_von_mises_pa * 1e-6)?,
            "time_s": num("time_s", h.time_s)?, "near": h.nearest_group,
        }));
    }
    let pn: Vec<serde_json::Value> = r.point_nodes.iter().map(|(n, x, d)| json!({"name": n, "x_mm": x[0]*1e3, "y_mm": x[1]*1e3, "z_mm": x[2]*1e3, "distance_mm": d*1e3})).collect();
    let out_json = json!({
        "modes": hm.modes.count(),
        "natural_frequencies_hz": (0..hm.modes.count()).map(|k| num("natural_frequencies_hz", hm.modes.frequency_hz(k))).collect::<Result<Vec<_>, _>>()?,
        "dofs": hm.housing.map.n,
        "samples": r.time.len(),
        "time_step_s": num("time_step_s", r.dt)?,
        "points": points,
        "point_locations": pn,
        "hot_spots": hs,
    });
    let mut out_json = out_json;
    if let Some(f) = r.mesh_frequency_hz {
        out_json["mesh_frequency_hz"] = num("mesh_frequency_hz", f)?;
    }
    if let Some(dir) = &args.common.out {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let mut heads: Vec<String> = vec!["time_s".into()];
        let mut cols: Vec<&[f64]> = vec![&r.time];
        for c in &r.channels {
            heads.push(format!("{}_u{}_m", c.point, c.direction));
            cols.push(&c.displacement);
            heads.push(format!("{}_v{}_m_s", c.point, c.direction));
            cols.push(&c.velocity);
            heads.push(format!("{}_a{}_m_s2", c.point, c.direction));
            cols.push(&c.acceleration);
        }
        let hr: Vec<&str> = heads.iter().map(|s| s.as_str()).collect();
        write_csv(&dir.join("response.csv"), &hr, &cols)?;
        let mut pd = herringbone::report::plot::LinePlot::new(
            "housing displacement",
            "time (s)",
            "displacement (um)",
        );
        let mut ps = herringbone::report::plot::LinePlot::new(
            "displacement spectrum",
            "frequency (Hz)",
            "amplitude (um)",
        );
        for c in r.channels.iter().filter(|c| c.direction != 'z') {
            let u: Vec<f64> = c.displacement.iter().map(|v| v * 1e6).collect();
            pd.line(&format!("{} {}", c.point, c.direction), &r.time, &u);
            let fmax = r
                .mesh_frequency_hz
                .map(|f| 4.0 * f)
                .unwrap_or(f64::INFINITY);
            let n = c
                .spectrum_hz
                .iter()
                .take_while(|&&f| f <= fmax)
                .count()
                .max(2);
            let a: Vec<f64> = c.spectrum_m[..n].iter().map(|v| v * 1e6).collect();
            ps.line(
                &format!("{} {}", c.point, c.direction),
                &c.spectrum_hz[..n],
                &a,
            );
        }
        if let Some(f) = r.mesh_frequency_hz {
            ps.marker_x(f, "mesh frequency");
        }
        pd.write_svg(&dir.join("response_displacement.svg"))?;
        ps.write_svg(&dir.join("response_spectrum.svg"))?;
        let mut cells = vec![("max_von_mises_pa".to_string(), r.max_von_mises.clone())];
        for (t, s) in &r.stress_snapshots {
            cells.push((format!("von_mises_pa_t{t:.5}"), s.clone()));
        }
        write_atomic(
            &dir.join("housing_stress.vtu"),
            study::vtu(&hm.housing, &[], &cells).as_bytes(),
        )?;
        write_json(&dir.join("summary.json"), &out_json)?;
    }
    Ok(Output {
        json: out_json,
        text,
    })
}

/// The shaft case: modes of the chosen shaft, then its response.
fn run_shaft(case: &Case, args: &Args, v: &config::View) -> Result<Output, Error> {
    let shafts = config::shafts(v.shaft.as_deref().unwrap_or(&[]))?;
    let raw_r = v.response.clone().unwrap_or_default();
    let mut rc = config::response(&raw_r, &case.file)?;
    if let Some(f) = &args.forces {
        rc.forces_csv = Some(f.clone());
    }
    let mut load = rc.shaft.clone().ok_or_else(|| {
        Error::input(
            "response.force_at",
            "<missing>",
            "for a shaft case: the disk (or bearing) where the force acts",
        )
    })?;
    if args.forces.is_some() {
        // --forces replaces the case's force input, harmonic or CSV.
        load.harmonic_force = None;
    }
    let sc = match &load.shaft {
        Some(name) => shafts
            .iter()
            .find(|s| &s.shaft.name == name)
            .ok_or_else(|| {
                Error::input(
                    "response.shaft",
                    format!("\"{name}\""),
                    format!(
                        "one of the [[shaft]] names: {}",
                        shafts
                            .iter()
                            .map(|s| s.shaft.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?,
        None if shafts.len() == 1 => &shafts[0],
        None => {
            return Err(Error::input(
                "response.shaft",
                "<missing>",
                format!(
                    "the name of the shaft to load (the case has {}): {}",
                    shafts.len(),
                    shafts
                        .iter()
                        .map(|s| s.shaft.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ))
        }
    };
    let force = match (&rc.forces_csv, load.harmonic_force) {
        (Some(p), _) => Some(config::read_shaft_force(p, &load.columns)?),
        (None, Some(_)) => None,
        (None, None) => {
            return Err(Error::input(
                "response.forces_csv",
                "<missing>",
                "a force CSV (or --forces CSV), or response.harmonic_force_n",
            ))
        }
    };
    let sm = study::shaft_modal(sc)?;
    let r = study::shaft_response(
        &sm,
        sc,
        &rc,
        &load,
        force.as_ref().map(|(t, f)| (t.as_slice(), f.as_slice())),
    )?;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "shaft \"{}\" response: force at {} (z = {:.1} mm, direction [{:.3}, {:.3}, {:.3}]), {} modes{}",
        r.shaft,
        load.at,
        r.load_node_position * 1e3,
        load.direction[0],
        load.direction[1],
        load.direction[2],
        sm.modes.count(),
        if rc.residual_flexibility { " + residual flexibility" } else { "" }
    );
    if !r.time.is_empty() {
        let _ = writeln!(
            text,
            "{} samples, dt = {:.3e} s, window {:.4} … {:.4} s",
            r.time.len(),
            r.dt,
            r.time[0],
            r.time[r.time.len() - 1]
        );
    }
    let _ = writeln!(
        text,
        "{:<10} {:>3} {:>14} {:>16} {:>16} {:>18}",
        "node", "dir", "peak disp um", "peak bearing N", "mean bearing N", "harmonic um | N"
    );
    let mut chans = Vec::new();
    for c in &r.channels {
        let pd = c.displacement.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let pr = c.reaction.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let mr = if c.reaction.is_empty() {
            0.0
        } else {
            c.reaction.iter().sum::<f64>() / c.reaction.len() as f64
        };
        let harm: Vec<String> = c
            .harmonic_displacement_m
            .iter()
            .enumerate()
            .map(|(h, u)| match c.harmonic_reaction_n.get(h) {
                Some(f) => format!("{:.3e} | {:.3e}", u * 1e6, f),
                None => format!("{:.3e}", u * 1e6),
            })
            .collect();
        // A harmonic-only run has no time history: no peaks or means.
        let timed = !c.displacement.is_empty();
        let dash = |show: bool, v: f64| {
            if show {
                format!("{v:.4e}")
            } else {
                "-".to_string()
            }
        };
        let _ = writeln!(
            text,
            "{:<10} {:>3} {:>14} {:>16} {:>16} {:>18}",
            c.name,
            c.direction,
            dash(timed, pd * 1e6),
            dash(timed && c.is_bearing, pr),
            dash(timed && c.is_bearing, mr),
            harm.join(", ")
        );
        let mut j = json!({
            "node": c.name,
            "kind": if c.is_bearing { "bearing" } else { "disk" },
            "direction": c.direction.to_string(),
            "peak_displacement_um": num("peak_displacement_um", pd * 1e6)?,
            "harmonic_displacement_um": c.harmonic_displacement_m.iter().map(|u| num("harmonic_displacement_um", u * 1e6)).collect::<Result<Vec<_>, _>>()?,
        });
        if c.is_bearing {
            j["peak_bearing_force_n"] = num("peak_bearing_force_n", pr)?;
            j["mean_bearing_force_n"] = num("mean_bearing_force_n", mr)?;
            j["harmonic_bearing_force_n"] = c
                .harmonic_reaction_n
                .iter()
                .map(|f| num("harmonic_bearing_force_n", *f))
                .collect::<Result<Vec<_>, _>>()?
                .into();
        }
        chans.push(j);
    }
    let mut out_json = json!({
        "shaft": r.shaft,
        "force_at": load.at,
        "force_position_mm": num("force_position_mm", r.load_node_position * 1e3)?,
        "modes": sm.modes.count(),
        "natural_frequencies_hz": (0..sm.modes.count()).map(|k| num("natural_frequencies_hz", sm.modes.frequency_hz(k))).collect::<Result<Vec<_>, _>>()?,
        "residual_flexibility": rc.residual_flexibility,
        "samples": r.time.len(),
        "channels": chans,
    });
    if !r.time.is_empty() {
        out_json["time_step_s"] = num("time_step_s", r.dt)?;
    }
    if let Some(f) = r.mesh_frequency_hz {
        out_json["mesh_frequency_hz"] = num("mesh_frequency_hz", f)?;
    }
    if let Some(dir) = &args.common.out {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        if !r.time.is_empty() {
            let mut heads: Vec<String> = vec!["time_s".into(), "force_n".into()];
            let mut cols: Vec<&[f64]> = vec![&r.time, &r.force];
            for c in &r.channels {
                heads.push(format!("{}_u{}_m", c.name, c.direction));
                cols.push(&c.displacement);
            }
            // Bearing forces on the housing, in the bearing_forces.csv naming
            // the housing response reads (`<bearing>_f{x,y,z}_n`).
            for c in r.channels.iter().filter(|c| c.is_bearing) {
                heads.push(format!("{}_f{}_n", c.name, c.direction));
                cols.push(&c.reaction);
            }
            let hr: Vec<&str> = heads.iter().map(|s| s.as_str()).collect();
            write_csv(&dir.join("shaft_response.csv"), &hr, &cols)?;
            let mut pd = herringbone::report::plot::LinePlot::new(
                "shaft bearing forces",
                "time (s)",
                "force (N)",
            );
            for c in r
                .channels
                .iter()
                .filter(|c| c.is_bearing && c.direction != 'z')
            {
                pd.line(
                    &format!("{} f{}", c.name, c.direction),
                    &r.time,
                    &c.reaction,
                );
            }
            pd.write_svg(&dir.join("shaft_bearing_forces.svg"))?;
        }
        write_json(&dir.join("summary.json"), &out_json)?;
    }
    Ok(Output {
        json: out_json,
        text,
    })
}
