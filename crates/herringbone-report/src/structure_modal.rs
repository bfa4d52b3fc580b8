//! Files and text of a structure `modal` ([`StructureModalOutcome`]):
//! `shaft_<name>_modes.csv` and `.svg` per shaft, `housing_modes.csv` and
//! `housing_modes.vtu` (mode shapes for ParaView), `summary.json`.

use crate::plot::LinePlot;
use crate::{vtu, write_atomic, write_csv, write_json};
use herringbone_core::{Error, Result};
use herringbone_structure::outcome::{ShaftModalSummary, StructureModalOutcome};
use std::fmt::Write;
use std::path::Path;

/// The human-readable summary.
pub fn text(o: &StructureModalOutcome) -> String {
    let mut text = String::new();
    for s in &o.summary.shafts {
        let _ = writeln!(
            text,
            "shaft {} ({:.1} kg): {} modes",
            s.name,
            s.mass_kg,
            s.modes.len()
        );
        for (k, m) in s.modes.iter().enumerate() {
            let _ = writeln!(
                text,
                "  {:>3}  {:>10.2} Hz  {}",
                k + 1,
                m.frequency_hz,
                m.kind
            );
        }
    }
    if let (Some(h), Some(d)) = (&o.summary.housing, &o.housing) {
        let _ = writeln!(
            text,
            "housing: {} nodes, {} {} elements, {} DOFs, {:.1} kg; assembly {:.2} s, eigen {:.2} s ({} Lanczos steps, M-orthogonality error {:.1e})",
            h.nodes,
            h.elements,
            d.element_kind,
            h.dofs,
            h.mass_kg,
            h.assembly_time_s,
            h.eigen_time_s,
            h.lanczos_steps,
            h.orthogonality_error
        );
        let t = d.free_mass_kg;
        for (k, m) in h.modes.iter().enumerate() {
            let e = &m.shape.effective_mass_kg;
            let _ = writeln!(
                text,
                "  {:>3}  {:>10.2} Hz  {:<9} effective mass x {:>5.1} %  y {:>5.1} %  z {:>5.1} %",
                k + 1,
                m.frequency_hz,
                m.kind,
                100.0 * e.x / t[0],
                100.0 * e.y / t[1],
                100.0 * e.z / t[2]
            );
        }
    }
    text
}

/// Write every file into `dir`.
pub fn write(dir: &Path, o: &StructureModalOutcome) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for s in &o.summary.shafts {
        write_shaft(dir, s)?;
    }
    if let (Some(h), Some(d)) = (&o.summary.housing, &o.housing) {
        let n = h.modes.len();
        let idx: Vec<f64> = (1..=n).map(|i| i as f64).collect();
        let fr: Vec<f64> = h.modes.iter().map(|m| m.frequency_hz).collect();
        let ex: Vec<f64> = h
            .modes
            .iter()
            .map(|m| m.shape.effective_mass_kg.x)
            .collect();
        let ey: Vec<f64> = h
            .modes
            .iter()
            .map(|m| m.shape.effective_mass_kg.y)
            .collect();
        let ez: Vec<f64> = h
            .modes
            .iter()
            .map(|m| m.shape.effective_mass_kg.z)
            .collect();
        write_csv(
            &dir.join("housing_modes.csv"),
            &[
                "mode",
                "frequency_hz",
                "effective_mass_x_kg",
                "effective_mass_y_kg",
                "effective_mass_z_kg",
            ],
            &[&idx, &fr, &ex, &ey, &ez],
        )?;
        let names: Vec<String> = fr
            .iter()
            .enumerate()
            .map(|(k, f)| format!("mode_{:02}_{:.1}Hz", k + 1, f))
            .collect();
        let vecs: Vec<(&str, &[[f64; 3]])> = names
            .iter()
            .zip(&d.mode_displacements)
            .map(|(n, u)| (n.as_str(), u.as_slice()))
            .collect();
        write_atomic(
            &dir.join("housing_modes.vtu"),
            vtu::vtu(&d.grid, &vecs, &[]).as_bytes(),
        )?;
    }
    let v = serde_json::to_value(&o.summary).map_err(|e| Error::io("summary.json", e))?;
    write_json(&dir.join("summary.json"), &v)
}

/// `shaft_<name>_modes.csv` and the lateral mode shapes (first 8 modes).
fn write_shaft(dir: &Path, s: &ShaftModalSummary) -> Result<()> {
    let n = s.modes.len();
    let idx: Vec<f64> = (1..=n).map(|i| i as f64).collect();
    let fr: Vec<f64> = s.modes.iter().map(|m| m.frequency_hz).collect();
    write_csv(
        &dir.join(format!("shaft_{}_modes.csv", s.name)),
        &["mode", "frequency_hz"],
        &[&idx, &fr],
    )?;
    let mut p = LinePlot::new(
        &format!("shaft {}: mode shapes (lateral)", s.name),
        "z (mm)",
        "normalised displacement",
    );
    for (k, m) in s.modes.iter().enumerate().take(n.min(8)) {
        let sh = &m.shape;
        let (y, lab) = match m.kind.as_str() {
            "bending_y" | "rigid_y" => (&sh.uy, "uy"),
            "axial" | "rigid_axial" => (&sh.uz, "uz"),
            "torsion" | "rigid_rotation" => (&sh.rz, "rz"),
            _ => (&sh.ux, "ux"),
        };
        p.line(
            &format!("{} {:.0} Hz {} ({lab})", k + 1, m.frequency_hz, m.kind),
            &sh.z_mm,
            y,
        );
    }
    p.write_svg(&dir.join(format!("shaft_{}_modes.svg", s.name)))
}
