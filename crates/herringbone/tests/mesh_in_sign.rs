//! The sign and reference of the per-pair mesh-in deflection δ_in(c) (issue 17,
//! crates/herringbone-dynamics/src/cycle_pulse.rs) against the corner-contact
//! model's closed form: the entering pair must close the approach δ_r the loaded
//! pairs have already taken, δ_in = δ_r − g_in (g_in its own unloaded gap at the
//! mesh-in point). A pinion flank standing out by a (more material; normal
//! projection a_n = cos β_b cos α_t a) has a gap smaller by a_n: its pair meets the
//! mesh with a_n more to close (harder impact), one standing in with a_n less; the
//! pairs entering while that flank carries load meet a smaller δ_r (the flank
//! carries more, the gear runs ahead): less to close.

use herringbone::contact::{MeshCycle, MeshPeriod, PeriodModel};
use herringbone::dynamics::cycle_pulse::CyclePulse;
use herringbone::geometry::deviation::PairDeviations;
use herringbone::impact::ImpactAnalysis;
use herringbone::{Case, Inputs};

const PAPER000: &str = include_str!("../../../examples/paper000_marine_17x44.toml");

/// Paper 000's 17/44 pair, the impact stage's pulse, a coarse LTCA (32 positions,
/// 16 slices), gear torque `torque` (N m).
fn inputs(torque: f64) -> Inputs {
    let text = PAPER000.replace("impact = \"half_sine\"", "impact = \"impact\"")
        + "\n[stiffness]\npositions = 32\nslices = 16\n";
    let mut i = Inputs::from_case(&Case {
        text,
        file: std::env::temp_dir()
            .join("mesh_in_sign.toml")
            .display()
            .to_string(),
    })
    .unwrap();
    i.stiffness.load_torque = Some(torque);
    i
}

/// Pinion tooth index 5 with its flank at +a from all others (f_pt,5 = a,
/// f_pt,6 = −a), both halves: it enters at window cycle 5.
fn one_tooth(a: f64) -> PairDeviations {
    let mut dv = PairDeviations::zero(17, 44);
    for h in 0..2 {
        dv.pinion.halves[h][5].f_pt = a;
        dv.pinion.halves[h][6].f_pt = -a;
    }
    dv
}

struct Run {
    cycle: MeshCycle,
    ia: ImpactAnalysis,
    period: MeshPeriod,
    cp: CyclePulse,
    note: String,
    /// a_n (m).
    a_n: f64,
}

fn run(torque: f64, a: f64) -> Run {
    let inp = inputs(torque);
    let pair = inp.pair().unwrap();
    let (cycle, model) = PeriodModel::new(pair, &inp.stiffness).unwrap();
    let ia = herringbone::impact::analyse_cycle(pair, Some(&cycle), &inp.stiffness, &inp.impact)
        .unwrap();
    let period = model.evaluate(&one_tooth(a), 17).unwrap();
    let stagger = inp.stiffness.stagger.rem_euclid(1.0);
    let (cp, note) = CyclePulse::new(pair, &ia, &cycle, &period, stagger).unwrap();
    let a_n = pair.base_helix_angle.cos() * pair.pinion.transverse_pressure_angle.cos() * a;
    Run {
        cycle,
        ia,
        period,
        cp,
        note,
        a_n,
    }
}

impl Run {
    /// δ_in(c) − δ_in,ideal of half h (m).
    fn change(&self, h: usize, c: usize) -> f64 {
        self.period.halves[h].mesh_in_deflection[c] - self.cycle.mesh_in[h].loaded_te
    }
}

/// The entering pair of the displaced tooth: δ_in moves by exactly +a_n (the
/// loaded pairs are all ideal then; the mean-free pitch positions move every
/// flank, loaded and entering, by a/17 alike, which cancels), with the sign of a,
/// at a heavy and a light load. Flipping the sign gives −a_n; taking δ_r with the
/// entering pair's own load in it (session 6) gave 0.943 a_n at 800 N m.
#[test]
fn a_standing_out_entering_flank_has_its_stand_out_more_to_close() {
    for torque in [800.0, 100.0] {
        for a in [1e-6, -1e-6, 3e-6] {
            let r = run(torque, a);
            for h in 0..2 {
                let d = r.change(h, 5);
                // Rounding of µm-sized sums of separations (1e-6 m × 1e-9).
                assert!(
                    (d - r.a_n).abs() <= 1e-15,
                    "T {torque} a {a:e} half {h}: δ_in change {d:e} vs a_n {:e}",
                    r.a_n
                );
                // Cycles before the tooth's entry are unchanged (the common shift
                // cancels).
                assert!(r.change(h, 3).abs() <= 1e-15, "{:e}", r.change(h, 3));
            }
        }
    }
    // Which hits harder: out 1 µm vs in 1 µm, the impact stage's peak force.
    let (out, inn) = (run(800.0, 1e-6), run(800.0, -1e-6));
    for h in 0..2 {
        assert!(out.cp.scale[h][5] > 1.05 && inn.cp.scale[h][5] < 0.95);
        assert!(out.cp.deflection[h][5] > inn.cp.deflection[h][5]);
    }
}

/// The pairs entering while the displaced flank carries load: at a light load
/// (100 N m, δ₀ ≈ 0.28 µm) and a = 5 µm (a_n = 4.32 µm ≫ δ₀) that flank's pair
/// carries the whole load at the next mesh-in, so δ_r falls by a_n less the
/// single pair's own elastic approach: δ_in(6) − δ_in,ideal = −a_n + O(δ).
/// In the linear regime (a = ±1 µm at 800 N m, every pair loaded) it moves
/// against a by a share of a_n (the flank's stiffness share of the loaded set).
#[test]
fn the_pair_after_a_standing_out_flank_has_less_to_close() {
    let r = run(100.0, 5e-6);
    let d0 = r.ia.halves[0].state.normal_deflection;
    assert!(d0 < 0.1 * r.a_n, "δ₀ {d0:e}");
    for h in 0..2 {
        let d = r.change(h, 6);
        // The single pair's elastic approach under 100 N m, and δ_r,ideal, are
        // each below 0.2 a_n (0.86 µm); a flipped sign would give +a_n.
        assert!(
            (d + r.a_n).abs() <= 0.2 * r.a_n,
            "half {h}: change {d:e}, a_n {:e}",
            r.a_n
        );
        // Nothing left to close: no impact.
        assert_eq!(r.cp.deflection[h][6], 0.0);
        assert_eq!(r.cp.peak[h][6], 0.0);
    }
    for a in [1e-6, -1e-6] {
        let r = run(800.0, a);
        for h in 0..2 {
            let d = r.change(h, 6);
            assert!(
                d * a < 0.0 && d.abs() < r.a_n.abs(),
                "a {a:e} half {h}: change {d:e}, a_n {:e}",
                r.a_n
            );
        }
    }
}

/// A flank standing in by more than the loaded approach (a = −2.6 µm at 800 N m:
/// a_n = 2.25 µm > δ₀ = 2.08 µm) enters late: its pair is not loaded at the ideal
/// mesh-in point, there is no corner contact and so no impact (peak and width 0,
/// the run's note counts it); it picks up load later, inside the zone, on its
/// involute flank, where the flanks meet at zero relative normal velocity and the
/// window's loaded TE and tangent stiffness already carry the load transfer.
#[test]
fn a_late_entering_pair_has_no_impact_and_picks_up_load_later() {
    let r = run(800.0, -2.6e-6);
    let n = r.cycle.positions;
    for h in 0..2 {
        assert!(r.change(h, 5) + r.ia.halves[h].state.normal_deflection < 0.0);
        assert_eq!(r.cp.deflection[h][5], 0.0);
        assert_eq!((r.cp.peak[h][5], r.cp.width[h][5]), (0.0, 0.0));
        let kin = (r.cycle.mesh_in[h].phase * n as f64).round() as usize;
        // The first sample (cycle, position) at which tooth 5's pair (label
        // c − 5 at cycle c) carries load.
        let first = |act: &[u64], c0: usize| {
            (c0 * n..act.len()).find(|&i| act[i] & (1u64 << (i / n - c0)) != 0)
        };
        let ideal_first = first(&r.period.halves[h].active_pairs, 3).unwrap();
        assert!(
            ideal_first - 3 * n <= kin,
            "ideal pair 0 loaded from {ideal_first}"
        );
        let late = first(&r.period.halves[h].active_pairs, 5).unwrap() - 5 * n;
        assert!(
            late > kin + 1,
            "half {h}: pair first loaded {late} positions into cycle 5, mesh-in position {kin}"
        );
        eprintln!(
            "half {h}: loaded from {late} / {n} positions after its cycle's start (ideal {kin})"
        );
    }
    assert!(r.note.contains("entering late"), "{}", r.note);
    assert!(r.note.contains("left 1 / right 1 of 17"), "{}", r.note);
}

/// Each cycle's pulse is the impact stage's pulse at its deflection: peak and
/// width (corner-contact time t_D(δ)) from the same F_s grid; a standing-out
/// tooth's pulse is longer, and cycles at δ₀ keep the ideal pulse exactly.
#[test]
fn each_cycles_pulse_width_is_the_impact_stages_corner_contact_time() {
    let inp = inputs(800.0);
    let pair = inp.pair().unwrap();
    let r = run(800.0, 2e-6);
    for h in 0..2 {
        let w0 = r.ia.halves[h].width_fraction();
        for c in 0..17 {
            let mut states = [r.ia.halves[0].state, r.ia.halves[1].state];
            states[h].normal_deflection = r.cp.deflection[h][c];
            let exact = herringbone::impact::analyse(pair, states, &r.ia.options).unwrap();
            let want = exact.halves[h].width_fraction();
            // 33 nodes over the window's deflection range: the linear
            // interpolation error of the smooth t_D(δ) is below 0.5 %.
            let w = r.cp.width[h][c];
            assert!(
                (w - want).abs() <= 5e-3 * want,
                "half {h} cycle {c}: width {w} vs {want}"
            );
            if r.cp.deflection[h][c] == r.ia.halves[h].state.normal_deflection {
                assert_eq!(w, w0);
                assert_eq!(r.cp.peak[h][c], r.ia.halves[h].pulse.peak_force);
            }
        }
        assert!(r.cp.width[h][5] > 1.1 * w0, "{} vs {w0}", r.cp.width[h][5]);
    }
}
