//! Paper 000's pair over its hunting period (17/44 teeth, 748 mesh cycles,
//! examples/paper000_marine_17x44.toml, default LTCA 64 positions × 48 slices) with
//! deterministic grade-6-sized deviations: what benches/deviations.rs times and
//! examples/hunting_period_run.rs runs once under callgrind.

// The example reads only the model and run settings; the bench reads all.
#![allow(dead_code)]

use herringbone_contact::{MeshPeriod, PeriodModel, StiffnessSettings};
use herringbone_dynamics::params::{long_excitation, External, Upstream};
use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{Atol, Method, RunSettings};
use herringbone_dynamics::twelve::Model12;
use herringbone_geometry::deviation::PairDeviations;

const CASE: &str = include_str!("../../../../examples/paper000_marine_17x44.toml");

/// Mesh cycles of the hunting period: 17 · 44 / gcd(17, 44).
pub const CYCLES: usize = 748;

/// Deterministic deviations of grade-6 size (a few µm): pitch, slopes, form,
/// runout on both gears.
pub fn deviations() -> PairDeviations {
    let mut d = PairDeviations::zero(17, 44);
    let mut x = 0x9e3779b97f4a7c15u64;
    let mut r = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for g in [&mut d.pinion, &mut d.gear] {
        for h in 0..2 {
            for t in g.halves[h].iter_mut() {
                t.f_pt = 6e-6 * r();
                t.f_ha = 8e-6 * r();
                t.f_fa = 4e-6 * (r() + 0.5);
                t.f_hb = 8e-6 * r();
            }
            let m = g.halves[h].iter().map(|t| t.f_pt).sum::<f64>() / g.halves[h].len() as f64;
            g.halves[h].iter_mut().for_each(|t| t.f_pt -= m);
        }
        g.runout.eccentricity = 8e-6;
        g.runout.phase = 0.3;
    }
    d
}

/// Everything a hunting-period run needs.
pub struct Hunting {
    pub model: PeriodModel,
    pub dev: PairDeviations,
    pub period: MeshPeriod,
    /// The 12-DOF model on the window's tables.
    pub m12: Model12,
    /// 748 kept cycles (none discarded), 100 samples per cycle, the example's DP54
    /// (rtol 1e-6, atol 1e-12 m).
    pub dp54: RunSettings,
    /// The same grid with RK4, 200 steps per cycle.
    pub rk4: RunSettings,
}

pub fn setup() -> Hunting {
    let doc = herringbone_core::Doc::parse(CASE, "paper000_marine_17x44.toml").unwrap();
    let pair = herringbone_geometry::from_doc(&doc).unwrap();
    let st = StiffnessSettings::from_doc(&doc).unwrap();
    let (cycle, model) = PeriodModel::new(&pair, &st).unwrap();
    let dev = deviations();
    let period = model.evaluate(&dev, CYCLES).unwrap();
    let ds = DynamicsSettings::from_doc(&doc).unwrap();
    let p = ds.params12(Some(&pair), &External::default()).unwrap();
    let up = Upstream {
        cycle: Some(&cycle),
        period: Some(&period),
        ..Default::default()
    };
    let (long, _) = long_excitation(&up, &p).unwrap().unwrap();
    let m12 = Model12::new(p).unwrap().with_long(long);
    let dp54 = RunSettings {
        discard_cycles: 0,
        keep_cycles: CYCLES as u32,
        samples_per_period: 100,
        method: Method::Dp54 {
            rtol: 1e-6,
            atol: Atol::Scale(1e-12),
        },
        ..RunSettings::default()
    };
    let rk4 = RunSettings {
        method: Method::Rk4 {
            steps_per_period: 200,
        },
        ..dp54.clone()
    };
    Hunting {
        model,
        dev,
        period,
        m12,
        dp54,
        rk4,
    }
}
