//! Each tooth's manufacturing deviations in the multibody contact (issue 17 item 2):
//! a tooth standing out loads only its own pairs, once per pinion revolution, and
//! zero deviations are the ideal start-up bit for bit.

mod common;
use herringbone_geometry::deviation::PairDeviations;
use herringbone_geometry::GearPair;
use herringbone_multibody::config::MultibodyConfig;
use herringbone_multibody::flank::{FlankCoefficients, MeshDeviations};
use herringbone_multibody::mesh::BodyState;
use herringbone_multibody::{setup_with, simulate, simulate_with};
use std::f64::consts::PI;

fn inputs(end_s: f64, steps: usize) -> (GearPair, MultibodyConfig) {
    let path = format!(
        "{}/../../examples/paper002_startup_backlash_0.1.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace("end_time_s = 0.5", &format!("end_time_s = {end_s}"))
        .replace("output_steps = 10000", &format!("output_steps = {steps}"));
    common::inputs(&text)
}

/// Pinion tooth 7 (entry order) standing out by e·(1 − 1/z₁) through its single
/// pitch deviations f_pt,7 = e, f_pt,8 = −e (every other flank moves by −e/z₁, the
/// mean the positions are referred to). Along a rigid mesh motion with a few µm of
/// penetration, the gear torque differs from the same deviations with tooth 7
/// like the others exactly where tooth 7 is in mesh: one window per pinion
/// revolution, 2π apart, as long as a tooth stays in mesh, and larger (more
/// material, more force) — and bit for bit equal everywhere else.
#[test]
fn one_standing_out_tooth_changes_the_force_once_per_pinion_revolution() {
    let (pair, cfg) = inputs(0.01, 10);
    let (z1, z2) = (pair.pinion.teeth as usize, pair.gear.teeth as usize);
    let e = 10e-6;
    let mut dev = PairDeviations::zero(z1, z2);
    for h in 0..2 {
        dev.pinion.halves[h][7].f_pt = e;
        dev.pinion.halves[h][8].f_pt = -e;
    }
    let su = setup_with(&pair, &cfg, Some(&dev)).unwrap();
    let with = su.model.contact.clone();
    assert!(with.deviations().is_some());
    // The reference: the same coefficients with tooth 7 moved like tooth 0.
    let cos_at = pair.pinion.transverse_pressure_angle.cos();
    let table = |h: usize| {
        let pos = dev.pinion.pitch_positions(h);
        let mut v: Vec<FlankCoefficients> = pos
            .iter()
            .map(|p| FlankCoefficients {
                offset: cos_at * p,
                ..Default::default()
            })
            .collect();
        v[7] = v[0];
        [v, vec![FlankCoefficients::default(); z2]]
    };
    let mut reference = with.clone();
    reference.set_deviations(Some(MeshDeviations::from_coefficients(
        [table(0), table(1)],
        [Default::default(); 2],
        0.0,
    )));
    let (rb1, rb2) = (with.geom.pinion_base_radius, with.geom.gear_base_radius);
    let g0 = with.initial_drive_gap;
    let per_cycle = 40;
    let n = 3 * z1 * per_cycle;
    let step = 2.0 * PI / (z1 * per_cycle) as f64;
    let mut windows: Vec<(usize, usize)> = Vec::new();
    for i in 0..n {
        let th1 = i as f64 * step;
        let s = BodyState {
            angle: [th1, (rb1 * th1 - g0 - 5e-6) / rb2],
            ..Default::default()
        };
        let (a, b) = (with.forces(&s, None), reference.forces(&s, None));
        assert!(b.torque[1] > 0.0, "the mesh carries load at sample {i}");
        if a == b {
            continue;
        }
        // 10 µm more material on one pair of a mesh carrying ~5 µm: a large increase.
        assert!(a.torque[1] > b.torque[1], "sample {i}: {a:?} vs {b:?}");
        match windows.last_mut() {
            Some(w) if w.1 + 1 == i => w.1 = i,
            _ => windows.push((i, i)),
        }
    }
    assert_eq!(windows.len(), 3, "{windows:?}");
    let cycle = |k: usize| k as f64 / per_cycle as f64;
    for w in &windows {
        // In mesh for the total contact ratio of a half plus the halves' stagger:
        // between 1 and 6 mesh cycles for this pair (ε_α ≈ 1.7, ε_β ≈ 2).
        let len = cycle(w.1 - w.0 + 1);
        assert!((1.0..6.0).contains(&len), "{w:?}: {len} cycles");
    }
    // Once per pinion revolution: the windows start z₁ mesh cycles apart.
    for k in 1..3 {
        assert_eq!(windows[k].0 - windows[k - 1].0, z1 * per_cycle);
    }
}

/// Zero deviations: the start-up equals the ideal one bit for bit.
#[test]
fn zero_deviations_give_the_ideal_start_up() {
    let (pair, cfg) = inputs(0.02, 200);
    let ideal = simulate(&pair, &cfg, |_, _| {}).unwrap();
    let zero = PairDeviations::zero(pair.pinion.teeth as usize, pair.gear.teeth as usize);
    let mut with = simulate_with(&pair, &cfg, Some(&zero), |_, _| {}).unwrap();
    with.summary.wall_time_s = ideal.summary.wall_time_s;
    assert_eq!(with, ideal);
}

/// Runout e of the pinion: the drive and back gaps move by the eccentricity's
/// projections on their lines of action: e cos(θ₁ + φ) on the drive side,
/// −e cos(θ₁ + φ − 2α_w) on the back side (γ = 0), so the backlash changes by
/// −2 e sin α_w sin(θ₁ + φ − α_w): 2 e sin α_w less when e points at the gear.
#[test]
fn pinion_runout_moves_the_gaps_by_its_projections() {
    let (pair, cfg) = inputs(0.01, 10);
    let (z1, z2) = (pair.pinion.teeth as usize, pair.gear.teeth as usize);
    let mut dev = PairDeviations::zero(z1, z2);
    dev.pinion.runout.eccentricity = 8e-6;
    dev.pinion.runout.phase = 0.4;
    let ideal = setup_with(&pair, &cfg, None).unwrap().model.contact;
    let with = setup_with(&pair, &cfg, Some(&dev)).unwrap().model.contact;
    let rs = ideal.geom.pinion_base_radius + ideal.geom.gear_base_radius;
    let aw = (rs / ideal.geom.center_distance).acos();
    for i in 0..30 {
        let th1 = i as f64 * 0.21;
        let s = BodyState {
            angle: [
                th1,
                th1 * ideal.geom.pinion_base_radius / ideal.geom.gear_base_radius,
            ],
            ..Default::default()
        };
        let mut d0 = [Default::default(); 2];
        let mut d1 = [Default::default(); 2];
        ideal.forces(&s, Some(&mut d0));
        with.forces(&s, Some(&mut d1));
        let drive = 8e-6 * (th1 + 0.4).cos();
        let back = -8e-6 * (th1 + 0.4 - 2.0 * aw).cos();
        let (a0, a1): (&herringbone_multibody::mesh::HalfForces, _) = (&d0[0], &d1[0]);
        // 1e-15 m: round-off of gaps of ~50 µm (ε ≈ 1e-20 m) and of the cosines.
        assert!((a0.min_drive_gap - drive - a1.min_drive_gap).abs() < 1e-15);
        assert!((a0.min_back_gap - back - a1.min_back_gap).abs() < 1e-15);
    }
}

/// The first contact episode of a start-up run: its start time, peak total normal
/// force, impulse ∫F dt, and the largest normal force of each half in it.
struct FirstImpact {
    start: f64,
    peak: f64,
    impulse: f64,
    half_max: [f64; 2],
}

/// Integrate `model` to `cfg.end_time` at `cfg.output_steps` outputs and return its
/// first contact episode (the outputs with a positive total normal force).
fn first_impact(mut su: herringbone_multibody::Setup, cfg: &MultibodyConfig) -> FirstImpact {
    use herringbone_ode::OdeSystem;
    let n = su.model.dim();
    let dt = cfg.end_time / cfg.output_steps as f64;
    let t_out: Vec<f64> = (0..=cfg.output_steps).map(|i| i as f64 * dt).collect();
    let mut bdf = herringbone_ode::bdf::Bdf::new(n, su.options.clone()).unwrap();
    let y0 = su.model.initial_state();
    let mut states = Vec::new();
    bdf.integrate(&mut su.model, 0.0, &y0, &t_out, |_, y| {
        states.extend_from_slice(y);
        Ok(())
    })
    .unwrap();
    let mut out = FirstImpact {
        start: f64::NAN,
        peak: 0.0,
        impulse: 0.0,
        half_max: [0.0; 2],
    };
    for (i, y) in states.chunks(n).enumerate() {
        let mut det = [Default::default(); 2];
        su.model.contact_forces(t_out[i], y, Some(&mut det));
        let halves = [det[0].normal, det[1].normal];
        let total = halves[0] + halves[1];
        if total > 0.0 {
            if out.start.is_nan() {
                out.start = t_out[i];
            }
            out.peak = out.peak.max(total);
            out.impulse += total * dt;
            for (m, f) in out.half_max.iter_mut().zip(halves) {
                *m = m.max(f);
            }
        } else if !out.start.is_nan() {
            break;
        }
    }
    out
}

/// Why deviations lower the start-up peak of the light-load paper-002 start-up (a
/// physical effect, docs/validation.md "Deviations in the multibody start-up"):
/// every pinion drive flank of the left half stands out by e = 10 µm, and the gear
/// starts e further from the drive flanks, so the left half meets at the ideal
/// run's time and approach speed. The impact's approach (~3 µm) is smaller than e,
/// so the right half never touches: the same momentum is exchanged (impulse within
/// 10 %) through half the contact stiffness, which spreads it over a longer
/// contact at a lower peak — for F = k δ^1.5 the peak of an impact at speed v is
/// F_max = k^(2/5) (5 m v² / 4)^(3/5), so half the stiffness gives 2^(−2/5) = 0.76.
#[test]
fn one_half_standing_out_takes_the_first_impact_alone_at_a_lower_peak() {
    // 6 ms cover the first impact (at 4.3 ms); 5 µs outputs resolve its ~0.15 ms.
    let (pair, cfg) = inputs(0.006, 1200);
    let (z1, z2) = (pair.pinion.teeth as usize, pair.gear.teeth as usize);
    let ideal = setup_with(&pair, &cfg, None).unwrap();
    let jbt = ideal.transverse_backlash;
    let e = 10e-6;
    let mut cfg_dev = cfg.clone();
    cfg_dev.initial_backlash_fraction = cfg.initial_backlash_fraction + e / jbt;
    let mut dev = setup_with(&pair, &cfg_dev, None).unwrap();
    let out = FlankCoefficients {
        offset: e,
        ..Default::default()
    };
    let zero = FlankCoefficients::default();
    dev.model
        .contact
        .set_deviations(Some(MeshDeviations::from_coefficients(
            [
                [vec![out; z1], vec![zero; z2]],
                [vec![zero; z1], vec![zero; z2]],
            ],
            [Default::default(); 2],
            0.0,
        )));
    let a = first_impact(ideal, &cfg);
    let b = first_impact(dev, &cfg_dev);
    eprintln!(
        "first impact at {:.5} / {:.5} s: peak {:.1} / {:.1} N, impulse {:.5} / {:.5} N s, halves {:?} / {:?}",
        a.start, b.start, a.peak, b.peak, a.impulse, b.impulse, a.half_max, b.half_max
    );
    // Same start: the left half's gap is the ideal one, the kinematics before contact alike.
    assert!(
        (a.start - b.start).abs() < 1e-9,
        "{} vs {}",
        a.start,
        b.start
    );
    assert!(
        a.half_max[1] > 0.4 * a.peak,
        "ideal halves share: {:?}",
        a.half_max
    );
    assert_eq!(b.half_max[1], 0.0, "the right half stays open");
    // 10 %: the restitution of the lightly damped IMPACT differs a little with the
    // contact's duration; the momentum exchange is set by the approach speed.
    assert!(
        (b.impulse - a.impulse).abs() < 0.1 * a.impulse,
        "impulse {} vs {}",
        b.impulse,
        a.impulse
    );
    // 0.76 ± 0.1: the 2^(−2/5) of the closed form, with the pairs entering and
    // leaving during the impact and the 5 µs sampling of the peak.
    let ratio = b.peak / a.peak;
    assert!(
        (ratio - 0.758).abs() < 0.1,
        "peak {} vs {} ({ratio})",
        b.peak,
        a.peak
    );
}

/// The start-up peak moves continuously with the deviations' size: grade-6 deviations
/// (seed 1) scaled to a thousandth (flank offsets ≲ 0.03 µm, ~1 % of the ~3 µm
/// impact approach) leave the peak of the first 40 ms (the ramps and the impacts)
/// within 3 % of the ideal teeth's 1212 N, where the full deviations give 592 N
/// (a jump would mean a deviation shifting the contact by more than its size).
#[test]
fn tiny_deviations_leave_the_start_up_peak_near_the_ideal() {
    let (pair, cfg) = inputs(0.04, 800);
    let path = format!(
        "{}/../../examples/paper002_startup_backlash_0.1.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap() + "\n[deviations]\ngrade = 6\nseed = 1\n";
    let doc = herringbone_core::Doc::parse(&text, "test.toml").unwrap();
    let mut dev = herringbone_geometry::deviation::case::resolve_doc(&doc, Some(&pair))
        .unwrap()
        .unwrap()
        .deviations;
    let scale = 1e-3;
    for g in [&mut dev.pinion, &mut dev.gear] {
        for t in g.halves.iter_mut().flatten() {
            t.f_pt *= scale;
            t.f_ha *= scale;
            t.f_fa *= scale;
            t.f_hb *= scale;
        }
        g.runout.eccentricity *= scale;
    }
    let ideal = simulate(&pair, &cfg, |_, _| {}).unwrap();
    let with = simulate_with(&pair, &cfg, Some(&dev), |_, _| {}).unwrap();
    let (a, b) = (
        ideal.summary.startup_peak_mesh_force_n,
        with.summary.startup_peak_mesh_force_n,
    );
    eprintln!("start-up peak ideal {a:.1} N, grade 6 x 1e-3 {b:.1} N");
    assert!(b != a, "the deviations must reach the contact");
    // 3 %: the ~10 impacts of the start-up amplify any change of the first one; the
    // ideal run's own impacts 13–18 ms differ by 5–10 % (1212 / 1150 / 1096 N), so
    // the peak may move to a neighbouring impact (measured: −0.8 %).
    assert!((b - a).abs() < 0.03 * a, "peak {b} vs ideal {a}");
}
