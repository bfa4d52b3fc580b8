//! Which case keys a sweep may vary: a key the case has no place for, or one the
//! sweep's analysis never reads (every point would give the same result), is
//! refused before any point runs.

use super::{analysis_label, apply, SweepSpec};
use crate::case::Case;
use crate::inputs::Inputs;
use crate::run::Analysis;
use herringbone_core::{Error, Result};

/// The case inputs an analysis reads, as text: two points whose views are equal
/// give the same result. An analysis without its own entry here is taken to read
/// every section (a sweep over any key is then allowed).
fn reads(i: &Inputs, a: &Analysis) -> String {
    let d = &i.dynamics;
    let lumped = || {
        // The [deviations] section (grade/seed/sample) feeds the lumped models.
        let mut s = format!("{:?}|{:?}|{:?}", d, i.stiffness.stagger, i.deviations);
        if !d.is_lumped() {
            s += &format!("|{:?}", i.pair);
        }
        let impact = d.needs_impact();
        if d.needs_mesh_cycle() || (impact && crate::stages::impact_needs_cycle(i)) {
            s += &format!("|{:?}", i.stiffness);
        }
        if impact {
            s += &format!("|{:?}", i.impact);
        }
        s
    };
    match a {
        Analysis::Geometry => format!("{:?}", i.pair),
        Analysis::Stiffness => format!("{:?}|{:?}", i.pair, i.stiffness),
        Analysis::Impact => format!("{:?}|{:?}|{:?}", i.pair, i.stiffness, i.impact),
        // The start-up's contact takes each tooth's deviations (herringbone-multibody flank.rs).
        Analysis::Simulate if i.multibody.is_some() => {
            format!("{:?}|{:?}|{:?}", i.pair, i.multibody, i.deviations)
        }
        Analysis::Simulate => lumped(),
        Analysis::Modal if i.structure.has_structure() => format!("{:?}", i.structure),
        Analysis::Modal => lumped(),
        Analysis::Response { .. } => format!("{:?}", i.structure),
        _ => format!(
            "{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            i.pair, i.stiffness, i.impact, i.dynamics, i.multibody, i.structure
        ),
    }
}

/// The analysis of a case as messages name it (`simulate (multibody model)`).
fn analysis_of_case(i: &Inputs, a: &Analysis) -> String {
    let label = analysis_label(a);
    match a {
        Analysis::Simulate if i.multibody.is_some() => format!("{label} (multibody model)"),
        Analysis::Simulate | Analysis::Modal if !i.structure.has_structure() => {
            format!("{label} (lumped model)")
        }
        _ => label,
    }
}

/// Refuse a key the case has no place for, or that the analysis never reads
/// (every point would give the same result). Two or more distinct values are
/// needed to tell; a key set to one value is taken as read.
pub(super) fn check_keys(case: &Case, base: &Inputs, spec: &SweepSpec) -> Result<()> {
    for k in &spec.keys {
        let mut distinct: Vec<f64> = Vec::new();
        for v in &k.values {
            if !distinct.contains(v) {
                distinct.push(*v);
            }
        }
        let shown = || {
            let vals: Vec<String> = distinct.iter().map(|v| format!("{v}")).collect();
            vals.join(",")
        };
        let mut views: Vec<String> = Vec::new();
        for v in distinct.iter().take(3) {
            let text = apply(case, &[(k.key.clone(), *v)])?;
            match Case::from_text(text, &case.file).and_then(|c| Inputs::from_case(&c)) {
                Ok(i) => views.push(reads(&i, &spec.analysis)),
                // A key that does not exist in its section: no place for it.
                Err(Error::Syntax { message, .. }) => {
                    return Err(Error::input(
                        format!("--set {}", k.key),
                        shown(),
                        format!("is not a key of the case: {message}"),
                    ))
                }
                // A bad value is that point's error, reported with the point.
                Err(_) => {}
            }
        }
        if views.len() >= 2 && views.iter().all(|v| *v == views[0]) {
            return Err(Error::input(
                format!("--set {}", k.key),
                shown(),
                format!(
                    "`{}` is never read by the {} analysis of this case: every point would give the same result",
                    k.key,
                    analysis_of_case(base, &spec.analysis)
                ),
            ));
        }
    }
    Ok(())
}
