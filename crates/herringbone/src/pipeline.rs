//! The lumped dynamics across stages: geometry → (LTCA mesh cycle, impact) →
//! [`herringbone_dynamics::simulate`] / [`herringbone_dynamics::lumped_modal`].
//! The LTCA runs at most once per case and is handed to the impact stage and the
//! dynamics ([`crate::stages`]). [`crate::run`] calls these for
//! `Analysis::Simulate` (lumped models) and `Analysis::Modal` (lumped cases).

use crate::case::Case;
use crate::inputs::Inputs;
use crate::stages;
use herringbone_contact::{MeshCycle, MeshPeriod};
use herringbone_core::Result;
use herringbone_dynamics::progress::RunProgress;
use herringbone_dynamics::{LumpedModalOutcome, SimulateOutcome, Upstream};
use herringbone_impact::ImpactAnalysis;
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// The upstream stages a lumped analysis of `inputs` needs, each computed once:
/// the LTCA's cycle when `[mesh] stiffness = "ltca"` (or the impact needs it), the
/// impact when `[mesh] impact = "impact"` and `with_impact`.
fn upstream(
    inputs: &Inputs,
    with_impact: bool,
    progress: crate::run::Progress,
) -> Result<(
    Option<MeshCycle>,
    Option<ImpactAnalysis>,
    Option<MeshPeriod>,
)> {
    let d = &inputs.dynamics;
    if d.is_lumped() {
        if stages::has_deviations(inputs) {
            return Err(herringbone_core::Error::input(
                "deviations",
                "<given>",
                "per-tooth deviations need the gear geometry and its LTCA, not [lumped] parameters",
            ));
        }
        return Ok((None, None, None));
    }
    let impact = with_impact && d.needs_impact();
    let (cycle, period) = if stages::has_deviations(inputs) {
        progress(crate::run::STAGE_LTCA, 0.0, 0.0);
        match stages::mesh_period(inputs)? {
            Some((c, p)) => (Some(c), Some(p)),
            None => (None, None),
        }
    } else if d.needs_mesh_cycle() || (impact && stages::impact_needs_cycle(inputs)) {
        progress(crate::run::STAGE_LTCA, 0.0, 0.0);
        (Some(stages::mesh_cycle(inputs)?), None)
    } else {
        (None, None)
    };
    let ia = if impact {
        progress("impact", 0.0, 0.0);
        Some(stages::impact(inputs, cycle.as_ref())?)
    } else {
        None
    };
    Ok((cycle, ia, period))
}

/// The pair the dynamics use: none for `[lumped]`, else the case's (an input
/// error naming `[pair]` when it has none).
fn pair(inputs: &Inputs) -> Result<Option<&herringbone_geometry::GearPair>> {
    if inputs.dynamics.is_lumped() {
        Ok(None)
    } else {
        inputs.pair().map(Some)
    }
}

/// `simulate` of a lumped model (12-DOF, 6-DOF, torsional).
pub fn simulate_inputs(inputs: &Inputs) -> Result<SimulateOutcome> {
    let pair = pair(inputs)?;
    let (cycle, impact, period) = upstream(inputs, true, &mut |_, _, _| {})?;
    let up = Upstream {
        cycle: cycle.as_ref(),
        impact: impact.as_ref(),
        stagger: inputs.stiffness.stagger,
        period: period.as_ref(),
    };
    herringbone_dynamics::simulate(pair, &up, &inputs.dynamics)
}

/// [`simulate_inputs`], reporting each stage as it starts (`total` 0: a stage
/// without a measure of its progress).
pub fn simulate_inputs_with(
    inputs: &Inputs,
    progress: crate::run::Progress,
) -> Result<SimulateOutcome> {
    let pair = pair(inputs)?;
    let (cycle, impact, period) = upstream(inputs, true, progress)?;
    progress(STAGE_LUMPED, 0.0, 0.0);
    let up = Upstream {
        cycle: cycle.as_ref(),
        impact: impact.as_ref(),
        stagger: inputs.stiffness.stagger,
        period: period.as_ref(),
    };
    // The integration runs on a worker thread so that this one can report its
    // progress (kept samples, herringbone_dynamics::progress); the numbers are
    // the same as on this thread.
    let watch = Arc::new(RunProgress::default());
    let me = std::thread::current();
    // Set by the worker before it wakes this thread: `is_finished` turns true only
    // once the worker has exited, a little after the wake-up, and a loop on it would
    // sleep one more poll interval (100 ms a point, most of a small sweep's wall time).
    let finished = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|sc| {
        let w = Arc::clone(&watch);
        let (up, me, fin) = (&up, &me, &finished);
        let worker = std::thread::Builder::new()
            .name("lumped simulation".into())
            .stack_size(8 << 20)
            .spawn_scoped(sc, move || {
                let r = herringbone_dynamics::progress::with(w, || {
                    herringbone_dynamics::simulate(pair, up, &inputs.dynamics)
                });
                fin.store(true, Ordering::Release);
                me.unpark();
                r
            })
            .map_err(|e| herringbone_core::Error::io("<thread>", e))?;
        while !finished.load(Ordering::Acquire) && !worker.is_finished() {
            let (done, total) = (
                watch.done.load(Ordering::Relaxed),
                watch.total.load(Ordering::Relaxed),
            );
            if total > 0 {
                progress(STAGE_LUMPED, done as f64, total as f64);
            }
            std::thread::park_timeout(std::time::Duration::from_millis(100));
        }
        match worker.join() {
            Ok(r) => r,
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}

/// The progress name of the lumped integration.
pub const STAGE_LUMPED: &str = "lumped simulation (kept cycles)";

/// `modal` of a lumped model (the impact does not enter the linearised model).
pub fn lumped_modal_inputs(inputs: &Inputs) -> Result<LumpedModalOutcome> {
    let pair = pair(inputs)?;
    let (cycle, _, _) = upstream(inputs, false, &mut |_, _, _| {})?;
    let up = Upstream {
        cycle: cycle.as_ref(),
        impact: None,
        stagger: inputs.stiffness.stagger,
        period: None,
    };
    herringbone_dynamics::lumped_modal(pair, &up, &inputs.dynamics)
}

/// Validate a case and simulate its lumped model (used by sweeps).
pub fn simulate(case: &Case) -> Result<SimulateOutcome> {
    simulate_inputs(&Inputs::from_case(case)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use herringbone_dynamics::params::{right_on_common_phase, External};
    use herringbone_dynamics::simulate::run_model;
    use herringbone_dynamics::twelve::Model12;

    const CASE_330: &str = include_str!("../../../examples/paper000_contact_ratio_330.toml");

    /// The ε 3.30 case, short run, a coarse LTCA (the right half's handling is
    /// what is tested, not the LTCA's resolution), plus `extra` TOML.
    fn case(extra: &str) -> Case {
        let text = CASE_330
            .replace("discard_cycles = 100", "discard_cycles = 10")
            .replace("keep_cycles = 200", "keep_cycles = 20")
            + "\n[stiffness]\npositions = 32\nslices = 16\n"
            + extra;
        Case {
            text,
            file: "test.toml".into(),
        }
    }

    /// The upstream data of a case as the dynamics see them.
    fn external(inputs: &Inputs) -> (External, MeshCycle) {
        let (cycle, impact, _) = upstream(inputs, true, &mut |_, _, _| {}).unwrap();
        let up = Upstream {
            cycle: cycle.as_ref(),
            impact: impact.as_ref(),
            stagger: inputs.stiffness.stagger,
            period: None,
        };
        let (ext, _) =
            External::from_upstream(inputs.pair.as_ref(), &up, &inputs.dynamics).unwrap();
        (ext, cycle.unwrap())
    }

    fn rms(v: &[f64]) -> f64 {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }

    #[test]
    fn misaligned_right_half_gives_different_half_forces() {
        let c = case("[stiffness.right]\nlead_slope_deviation_um = 8.0\n");
        let inputs = Inputs::from_case(&c).unwrap();
        let (ext, _) = external(&inputs);
        let (l, r) = (
            ext.stiffness.as_ref().unwrap(),
            ext.stiffness_right.as_ref().unwrap(),
        );
        let diff = rms(&l.iter().zip(r).map(|(a, b)| a - b).collect::<Vec<_>>());
        // An 8 µm lead slope deviation changes the loaded contact of a 75 mm
        // face markedly: the tables must differ by more than 1 % RMS.
        assert!(diff > 0.01 * rms(l), "tables differ by {diff}");
        assert_ne!(ext.impact, ext.impact_right);
        let out = simulate_inputs(&inputs).unwrap();
        let f = &out.record.force;
        let d = rms(&f[0]
            .iter()
            .zip(&f[1])
            .map(|(a, b)| a - b)
            .collect::<Vec<_>>());
        assert!(
            d > 0.01 * rms(&f[0]),
            "dynamic forces of the halves differ by {d} N RMS only"
        );
    }

    #[test]
    fn identical_halves_give_the_single_table_result() {
        let c = case("");
        let inputs = Inputs::from_case(&c).unwrap();
        let (ext, _) = external(&inputs);
        // Both halves alike: the LTCA computes the same numbers for each.
        assert_eq!(ext.stiffness, ext.stiffness_right);
        assert_eq!(ext.impact, ext.impact_right);
        assert_eq!(ext.stagger, Some(0.0));
        let out = simulate_inputs(&inputs).unwrap();
        // The same model fed only the left half's data (the previous pipeline).
        let left_only = External {
            stiffness_right: None,
            impact_right: None,
            stagger: None,
            ..ext.clone()
        };
        let p = inputs
            .dynamics
            .params12(inputs.pair.as_ref(), &left_only)
            .unwrap();
        assert!(p.k_table_right.is_empty() && p.impact_right.is_none());
        let old = run_model(Model12::new(p).unwrap(), &inputs.dynamics, vec![], vec![]).unwrap();
        // Bitwise: the right half's excitation is the same numbers either way.
        assert_eq!(out.record.force, old.record.force);
        // (The pipeline adds the pinion's rigid-body axial acceleration, 0 here.)
        let mut want = old.summary.clone();
        want.rms_pinion_axial_com_acceleration_m_s2 = Some(0.0);
        want.wall_time_s = out.summary.wall_time_s;
        assert_eq!(out.summary, want);
        // And the halves stay equal.
        assert_eq!(out.record.force[0], out.record.force[1]);
    }

    #[test]
    fn ltca_stagger_is_applied_once() {
        // Stagger 0.25 = 8 of 32 LTCA positions: the right half's own-phase table
        // is the left's exactly (identical halves), and the model's stagger is 0.25.
        let c = case("stagger = 0.25\n");
        let inputs = Inputs::from_case(&c).unwrap();
        let (ext, cycle) = external(&inputs);
        assert_eq!(ext.stagger, Some(0.25));
        let (l, r) = (
            ext.stiffness.as_ref().unwrap(),
            ext.stiffness_right.as_ref().unwrap(),
        );
        for (a, b) in l.iter().zip(r) {
            // Rounding of k/n + 0.25 in the phase shift only.
            assert!((a - b).abs() < 1e-9 * a, "{a} vs {b}");
        }
        let p = inputs
            .dynamics
            .params12(inputs.pair.as_ref(), &ext)
            .unwrap();
        assert_eq!(p.stagger, 0.25);
        // Common-phase view of the right half = the LTCA's right column.
        let common = right_on_common_phase(&p);
        let n = common.len();
        for k in 0..32 {
            let j = k * n / 32;
            let want = cycle.halves[1].stiffness[k];
            assert!((common[j] - want).abs() < 1e-6 * want, "k {k}");
        }
        // A second, different stagger in [model] is an input error naming the key.
        let c2 = case("stagger = 0.25\n");
        let c2 = Case {
            text: c2.text.replace(
                "floating_pinion = true",
                "floating_pinion = true\nstagger_fraction = 0.5",
            ),
            ..c2
        };
        let e = simulate(&c2).unwrap_err().to_string();
        assert!(e.contains("model.stagger_fraction"), "{e}");
    }

    #[test]
    fn modal_with_ltca_stiffness_uses_the_ltca_mean() {
        let c = case("");
        let inputs = Inputs::from_case(&c).unwrap();
        let (_, cycle) = external(&inputs);
        let o = lumped_modal_inputs(&inputs).unwrap();
        assert_eq!(o.summary.natural_frequencies_hz.len(), 12);
        // Linearised at the mean of the LTCA's left-half table (resampled).
        let k = cycle.halves[0].mean_stiffness;
        assert!(
            (o.mean_mesh_stiffness_n_per_m / k - 1.0).abs() < 1e-2,
            "{} vs {k}",
            o.mean_mesh_stiffness_n_per_m
        );
        assert!(o.notes.iter().any(|n| n.contains("from the LTCA")));
    }
}
