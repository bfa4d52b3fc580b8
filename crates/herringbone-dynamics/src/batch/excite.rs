//! The excitations of [`LANES`] lanes at one time, and the mesh state a sample
//! records, computed across the lanes (structure of arrays).
//!
//! Per lane these are the scalar path's operations exactly
//! ([`crate::excitation::PhaseTable::at_fraction_fma`], [`phase_fraction0`],
//! [`phase_fraction`], the pulse's `at`; [`crate::twelve::Model12`]'s
//! `mesh_state` and `accelerations`):
//! ```text
//! φ = t/T_m − ⌊t/T_m⌋,  x = n φ,  i = clamp(trunc x, 0, n − 1),  w = x − i
//! k_m(φ) = k_i + w (k_{i+1} − k_i)                  (fused in the FMA copy of the RHS)
//! F_s(φ) = F̂ sin(π φ / w_s) for φ < w_s, else 0     (the mesh-in pulse)
//! ```
//! The phase, the truncation, the clamp and the weight are written across the
//! lanes so that the compiler vectorises them (it emits `vroundpd` for ⌊·⌋ and
//! trunc and `vmaxpd`/`vminpd` for the clamp, 2 or 4 lanes per instruction; the
//! clamp is done in floating point, the same integer as the scalar
//! `(x as i32).clamp(0, n − 1)` for every φ ≥ 0); only the two table loads per
//! lane remain per lane. The half-sine pulse is computed across the lanes too
//! (both paths take [`crate::half_sine`]'s sin, not libm's call), a force-table
//! pulse per lane, and the pulse is skipped at once when no lane is inside it.
//!
//! The record needs k_m unfused (the scalar `mesh_state` reads the table without
//! FMA): a sample reads the table again for it ([`HalfLanes::plain`]), so the
//! excitations of every step carry only what the stages use.

use super::LANES;
use crate::excitation::{PhaseTable, Pulse};
use crate::half_sine::half_wave_sin;
use crate::twelve::Params12;

/// One value per lane.
pub(crate) type V = [f64; LANES];

/// One lane's stiffness table as interval pairs (k_i, k_{i+1} − k_i) for
/// i = 0 … n − 1, k_n = k_0 (as [`PhaseTable`] repeats the first sample): the
/// read is one 16-byte load per lane, and the difference the scalar
/// `at_fraction_fma` forms at every call is the same IEEE subtraction done
/// once here.
#[derive(Debug, Clone)]
struct Table {
    pairs: Vec<[f64; 2]>,
}

impl Table {
    /// From the validated table (the same values [`PhaseTable::new`] keeps).
    fn of(t: &PhaseTable) -> Self {
        let s = t.samples();
        let next = s.iter().skip(1).chain(s.first());
        Table {
            pairs: s.iter().zip(next).map(|(&a, &b)| [a, b - a]).collect(),
        }
    }
}

/// The tables and pulses of one helical half of every lane.
#[derive(Debug, Clone)]
pub(crate) struct HalfLanes {
    /// In the struct, not behind a `Vec`: one pointer less to chase per read.
    tables: [Table; LANES],
    /// n and n − 1 per lane.
    nf: V,
    lastf: V,
    pulses: [Pulse; LANES],
    /// The pulse width per lane as a phase fraction (0 without a pulse: no
    /// φ ≥ 0 is inside).
    wfrac: V,
    /// (width fraction, peak, π/w) per lane when every lane's pulse is a half
    /// sine (or none): F_s is then computed across the lanes.
    sine: Option<[V; 3]>,
    /// Offset of this half's phase in periods (`None`: the left half's phase,
    /// without the addition).
    stagger: Option<V>,
}

impl HalfLanes {
    /// From the lanes' tables and pulses of this half.
    pub(crate) fn new(tables: &[PhaseTable], pulses: Vec<Pulse>, stagger: Option<V>) -> Self {
        debug_assert_eq!(tables.len(), LANES);
        let nf = std::array::from_fn(|l| tables[l].len() as f64);
        let lastf = std::array::from_fn(|l| tables[l].len().saturating_sub(1) as f64);
        let wfrac = std::array::from_fn(|l| pulses[l].window().map_or(0.0, |(_, end)| end));
        HalfLanes {
            tables: std::array::from_fn(|l| Table::of(&tables[l])),
            nf,
            lastf,
            sine: (0..LANES)
                .map(|l| pulses[l].half_sine())
                .collect::<Option<Vec<_>>>()
                .map(|p| {
                    [
                        std::array::from_fn(|l| p[l].0),
                        std::array::from_fn(|l| p[l].1),
                        std::array::from_fn(|l| p[l].2),
                    ]
                }),
            pulses: std::array::from_fn(|l| pulses[l].clone()),
            wfrac,
            stagger,
        }
    }

    /// The phase fraction of every lane at `t` (the scalar `phase_fraction0`, or
    /// `phase_fraction` with this half's offset).
    #[inline(always)]
    fn phase(&self, t: &V, inv_tm: &V) -> V {
        let mut fr = [0.0; LANES];
        match &self.stagger {
            None => {
                for l in 0..LANES {
                    let ph = t[l] * inv_tm[l];
                    fr[l] = ph - ph.floor();
                }
            }
            Some(off) => {
                for l in 0..LANES {
                    let ph = t[l] * inv_tm[l] + off[l];
                    fr[l] = ph - ph.floor();
                }
            }
        }
        fr
    }

    /// The phase fraction φ, the table interval (k_i, k_{i+1} − k_i) and the
    /// weight w of every lane at `t`.
    #[inline(always)]
    fn read(&self, t: &V, inv_tm: &V) -> (V, V, V, V) {
        let fr = self.phase(t, inv_tm);
        let mut fi = [0.0; LANES];
        let mut w = [0.0; LANES];
        for l in 0..LANES {
            let xt = fr[l] * self.nf[l];
            // `PhaseTable::at_fraction_fma`'s i = clamp(trunc x, 0, n − 1) (C's
            // `(int) xt`), in floating point so that it vectorises: the same
            // integer for every x (φ = y − ⌊y⌋ is never negative, so trunc x ≥ +0
            // and no −0 reaches the weight; NaN gives 0 in both), hence the same
            // weight w = x − i.
            let i = xt.trunc().max(0.0).min(self.lastf[l]);
            fi[l] = i;
            w[l] = xt - i;
        }
        let mut a = [0.0; LANES];
        let mut d = [0.0; LANES];
        // An integer in [0, n − 1] (n a table length, < 2³¹): the conversion is
        // exact. Through i32, whose saturating conversion is a few instructions
        // across the lanes; to usize it is a dozen per lane (the 2⁶³ case).
        let ii: [i32; LANES] = std::array::from_fn(|l| fi[l] as i32);
        for l in 0..LANES {
            let i = ii[l] as usize;
            if let Some(&[a0, d0]) = self.tables[l].pairs.get(i) {
                a[l] = a0;
                d[l] = d0;
            }
        }
        (fr, w, a, d)
    }

    /// k_m (fused if `FMA`) and F_s of every lane at `t`.
    #[inline(always)]
    pub(crate) fn at<const FMA: bool>(&self, t: &V, inv_tm: &V) -> Half {
        let (fr, w, a, d) = self.read(t, inv_tm);
        let mut km = [0.0; LANES];
        for l in 0..LANES {
            km[l] = herringbone_ode::mul_add_if(FMA, w[l], d[l], a[l]);
        }
        let mut inside = false;
        for l in 0..LANES {
            inside |= fr[l] < self.wfrac[l];
        }
        let mut fs = [0.0; LANES];
        if inside {
            match &self.sine {
                // The scalar `Pulse::at` of a half sine, across the lanes.
                Some([w, peak, pi_w]) => {
                    for l in 0..LANES {
                        let v = peak[l] * half_wave_sin(pi_w[l] * fr[l]);
                        fs[l] = if fr[l] < w[l] { v } else { 0.0 };
                    }
                }
                None => {
                    for l in 0..LANES {
                        fs[l] = self.pulses[l].at(fr[l]);
                    }
                }
            }
        }
        Half { km, fs }
    }

    /// k_m unfused (the record's, as the scalar `mesh_state` reads it) of
    /// every lane at `t`: read again at a sample rather than carried by every
    /// excitation of every step.
    #[inline(always)]
    pub(crate) fn plain(&self, t: &V, inv_tm: &V) -> V {
        let (_, w, a, d) = self.read(t, inv_tm);
        std::array::from_fn(|l| w[l] * d[l] + a[l])
    }
}

/// One half's excitation of every lane at one time.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Half {
    /// k_m as the RHS uses it (fused in the FMA copy).
    pub(crate) km: V,
    /// The mesh-in pulse F_s.
    pub(crate) fs: V,
}

/// Both halves' excitation of every lane at one time.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Exc {
    pub(crate) left: Half,
    pub(crate) right: Half,
}

/// What a sample records per lane (the scalar `Record` sink's values).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample {
    pub(crate) mesh_acceleration: V,
    pub(crate) axial_acceleration: V,
    pub(crate) delta: [V; 2],
    pub(crate) delta_dot: [V; 2],
    pub(crate) force: [V; 2],
    pub(crate) stiffness: V,
}

/// The parameters a sample needs, per lane.
#[derive(Debug, Clone)]
pub(crate) struct SampleLanes {
    cb: V,
    sbd: V,
    rp: V,
    rg: V,
    b: V,
    c_m: V,
}

impl SampleLanes {
    pub(crate) fn new(ps: &[&Params12]) -> Self {
        let lane = |f: &dyn Fn(&Params12) -> f64| -> V { std::array::from_fn(|l| f(ps[l])) };
        SampleLanes {
            cb: lane(&|p| p.beta_1_rad.cos()),
            sbd: lane(&|p| p.beta_1_rad.sin()),
            rp: lane(&|p| p.R_p),
            rg: lane(&|p| p.R_g),
            b: lane(&|p| p.half_backlash_m),
            c_m: lane(&|p| p.c_m),
        }
    }

    /// The scalar `accelerations(dydt)` and `mesh_state(t, y)` of every lane,
    /// with `km_plain` both halves' unfused k_m at the sample's time and `acc` the RHS's
    /// accelerations there. Plain multiplications and additions in the scalar
    /// expressions' order (no FMA: the scalar code has none; `− e` of the window
    /// tables is `− 0.0`, the identity, and left out).
    #[inline(always)]
    pub(crate) fn sample(&self, km_plain: &[V; 2], y: &[V; 24], acc: &[V; 12]) -> Sample {
        let (q, v) = y.split_at(12);
        let (cb, sbd, rp, rg, b, cm) = (self.cb, self.sbd, self.rp, self.rg, self.b, self.c_m);
        let mut s = Sample {
            mesh_acceleration: [0.0; LANES],
            axial_acceleration: acc[1],
            delta: [[0.0; LANES]; 2],
            delta_dot: [[0.0; LANES]; 2],
            force: [[0.0; LANES]; 2],
            stiffness: km_plain[0],
        };
        for l in 0..LANES {
            s.mesh_acceleration[l] = acc[0][l] - acc[3][l] + rp[l] * acc[2][l] - rg[l] * acc[5][l];
            let d1 = cb[l] * (q[0][l] - q[3][l] + rp[l] * q[2][l] - rg[l] * q[5][l])
                + sbd[l] * (q[1][l] - q[4][l]);
            let dd1 = cb[l] * (v[0][l] - v[3][l] + rp[l] * v[2][l] - rg[l] * v[5][l])
                + sbd[l] * (v[1][l] - v[4][l]);
            let d2 = cb[l] * (q[6][l] - q[9][l] + rp[l] * q[8][l] - rg[l] * q[11][l])
                - sbd[l] * (q[7][l] - q[10][l]);
            let dd2 = cb[l] * (v[6][l] - v[9][l] + rp[l] * v[8][l] - rg[l] * v[11][l])
                - sbd[l] * (v[7][l] - v[10][l]);
            s.delta[0][l] = d1;
            s.delta[1][l] = d2;
            s.delta_dot[0][l] = dd1;
            s.delta_dot[1][l] = dd2;
            s.force[0][l] = cm[l] * dd1 + km_plain[0][l] * dead_zone1(d1, b[l]);
            s.force[1][l] = cm[l] * dd2 + km_plain[1][l] * dead_zone1(d2, b[l]);
        }
        s
    }
}

/// f(Δ) = Δ − b (Δ > b), Δ + b (Δ < −b), 0 otherwise (the scalar `dead_zone`,
/// branch-free so that it vectorises; each branch is the same single rounding).
#[inline(always)]
pub(crate) fn dead_zone1(d: f64, b: f64) -> f64 {
    let hi = d - b;
    let lo = d + b;
    if d > b {
        hi
    } else if d < -b {
        lo
    } else {
        0.0
    }
}
