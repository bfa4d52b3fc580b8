//! Paper 000's 12-DOF bending–torsion–axial model of a herringbone pair.
//!
//! DOFs `q = [y_p1, z_p1, θ_p1, y_g1, z_g1, θ_g1, y_p2, z_p2, θ_p2, y_g2, z_g2, θ_g2]`
//! (p/g pinion/gear, 1/2 left/right half; y along the line of action, z axial,
//! θ rotation), state `[q, q̇]`. For the left half, with cb = cos β₁, sb = sin β₁
//! (paper 000, section 2; ../shared/bench/README.md):
//!
//! ```text
//! m_p ÿ_p1 + c_py ẏ_p1 + k_py y_p1                          = −F_y1
//! m_p z̈_p1 + c_pz ż_p1 + k_pz z_p1 + c_pz12 (ż_p1 − ż_p2) + k_pz12 (z_p1 − z_p2) = −F_z1
//! I_p θ̈_p1 + c_pt θ̇_p1 + k_pt θ_p1                          = −F_y1 R_p + T_p − F_s R_p
//! m_g ÿ_g1 + c_gy ẏ_g1 + k_gy y_g1                          =  F_y1
//! m_g z̈_g1 + c_gz ż_g1 + k_gz z_g1 + c_gz12 (ż_g1 − ż_g2) + k_gz12 (z_g1 − z_g2) = F_z1
//! I_g θ̈_g1 + c_gt θ̇_g1 + k_gt θ_g1                          =  F_y1 R_g − T_g + F_s R_g
//! Δ₁ = cb (y_p1 − y_g1 + R_p θ_p1 − R_g θ_g1) + sb (z_p1 − z_g1)
//! W₁ = c_m Δ̇₁ + k_m(t) f(Δ₁),  F_y1 = cb W₁,  F_z1 = sb W₁
//! f(Δ) = Δ − b (Δ > b), 0 (|Δ| ≤ b), Δ + b (Δ < −b)
//! ```
//! The right half has β₂ = −β₁. `k_pz`, `c_pz` is a pinion axial bearing (zero: the
//! floating pinion of the paper and the bench). The right half's stiffness and
//! impact can be staggered by a fraction of the mesh period (`stagger`), which
//! breaks the halves' symmetry as manufacturing would.

use crate::bearing::{BearingChannel, BearingStats};
use crate::excitation::{phase_fraction, phase_fraction0, MeshInPulse, PhaseTable, Pulse};
use crate::long::LongExcitation;
use crate::sim::{GearModel, MeshState};
use herringbone_core::{check, Error, Result};
use herringbone_ode::OdeSystem;

/// Every lumped parameter of the 12-DOF model, SI units, named as the `model`
/// object of ../shared/bench/params.json (plus the optional extensions at the end).
#[derive(Debug, Clone, PartialEq)]
#[allow(non_snake_case)]
pub struct Params12 {
    pub m_p: f64,
    pub I_p: f64,
    pub m_g: f64,
    pub I_g: f64,
    /// Base radii (y lies along the line of action).
    pub R_p: f64,
    pub R_g: f64,
    pub beta_1_rad: f64,
    pub half_backlash_m: f64,
    /// Torques per half (N m).
    pub T_p: f64,
    pub T_g: f64,
    pub k_py: f64,
    pub c_py: f64,
    pub k_pz12: f64,
    pub c_pz12: f64,
    pub k_pt: f64,
    pub c_pt: f64,
    pub k_gy: f64,
    pub c_gy: f64,
    pub k_gz: f64,
    pub c_gz: f64,
    pub k_gz12: f64,
    pub c_gz12: f64,
    pub k_gt: f64,
    pub c_gt: f64,
    pub c_m: f64,
    pub mesh_period_s: f64,
    /// Mesh stiffness per half over one mesh period (N/m), phase j/n.
    pub k_table: Vec<f64>,
    /// Impact force per half.
    pub impact: MeshInPulse,
    /// Pinion axial bearing (0 = floating pinion).
    pub k_pz: f64,
    pub c_pz: f64,
    /// Phase offset of the right half's excitation, in mesh periods.
    pub stagger: f64,
    /// The right half's own stiffness table (phase j/n of the right half's
    /// phase, i.e. after `stagger`); empty: the right half uses `k_table`.
    /// A table computed by the LTCA with the halves' stagger already in it is
    /// given here with `stagger = 0`.
    pub k_table_right: Vec<f64>,
    /// The right half's own impact pulse; `None`: the right half uses `impact`.
    pub impact_right: Option<MeshInPulse>,
}

impl Params12 {
    /// Validate every value; `section` prefixes the keys in errors (`lumped`).
    pub fn validate(&self, section: &str) -> Result<()> {
        let k = |n: &str| format!("{section}.{n}");
        for (name, v) in [
            ("m_p", self.m_p),
            ("I_p", self.I_p),
            ("m_g", self.m_g),
            ("I_g", self.I_g),
            ("R_p", self.R_p),
            ("R_g", self.R_g),
            ("mesh_period_s", self.mesh_period_s),
        ] {
            check(&k(name), v).positive()?;
        }
        check(&k("beta_1_rad"), self.beta_1_rad)
            .in_closed_open(0.0, std::f64::consts::FRAC_PI_4)?;
        for (name, v) in [
            ("half_backlash_m", self.half_backlash_m),
            ("k_py", self.k_py),
            ("c_py", self.c_py),
            ("k_pz12", self.k_pz12),
            ("c_pz12", self.c_pz12),
            ("k_pt", self.k_pt),
            ("c_pt", self.c_pt),
            ("k_gy", self.k_gy),
            ("c_gy", self.c_gy),
            ("k_gz", self.k_gz),
            ("c_gz", self.c_gz),
            ("k_gz12", self.k_gz12),
            ("c_gz12", self.c_gz12),
            ("k_gt", self.k_gt),
            ("c_gt", self.c_gt),
            ("c_m", self.c_m),
            ("k_pz", self.k_pz),
            ("c_pz", self.c_pz),
        ] {
            check(&k(name), v).non_negative()?;
        }
        check(&k("T_p"), self.T_p).finite()?;
        check(&k("T_g"), self.T_g).finite()?;
        check(&k("stagger"), self.stagger).in_closed_open(0.0, 1.0)?;
        if self.k_table.len() < 2 {
            return Err(Error::input(
                k("k_table"),
                format!("<{} values>", self.k_table.len()),
                "needs at least 2 samples",
            ));
        }
        for (i, v) in self.k_table.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(Error::input(
                    format!("{}[{i}]", k("k_table")),
                    v,
                    "must be a finite stiffness >= 0 (N/m)",
                ));
            }
        }
        for (i, v) in self.k_table_right.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(Error::input(
                    format!("{}[{i}]", k("k_table_right")),
                    v,
                    "must be a finite stiffness >= 0 (N/m)",
                ));
            }
        }
        if self.k_table_right.len() == 1 {
            return Err(Error::input(
                k("k_table_right"),
                "<1 value>",
                "needs at least 2 samples, or none (the right half then uses k_table)",
            ));
        }
        self.impact.validate(section)?;
        if let Some(imp) = &self.impact_right {
            imp.validate(section)?;
        }
        self.validate_time_scales(section)
    }

    /// Refuse parameters no integrator can follow (issue 16 item 9): every
    /// stiffness and damping ≤ [`MAX_STIFFNESS`], and the fastest natural period
    /// 2π/ω (ω² = 2 k_max / m_min over the translational masses and I/R²) at most
    /// [`MAX_PERIODS_PER_MESH`] times shorter than the mesh period — beyond that
    /// an adaptive method needs more than ~1e7 steps per mesh period and fails
    /// with "step size fell below the limit".
    fn validate_time_scales(&self, section: &str) -> Result<()> {
        let k = |n: &str| format!("{section}.{n}");
        let rp2 = self.R_p * self.R_p;
        let rg2 = self.R_g * self.R_g;
        let k_tab = self
            .k_table
            .iter()
            .chain(&self.k_table_right)
            .fold(0.0_f64, |a, &b| a.max(b));
        let springs = [
            ("k_table", k_tab),
            ("k_py", self.k_py),
            ("k_gy", self.k_gy),
            ("k_gz", self.k_gz),
            ("k_pz12", self.k_pz12),
            ("k_gz12", self.k_gz12),
            ("k_pz", self.k_pz),
            ("k_pt", self.k_pt / rp2),
            ("k_gt", self.k_gt / rg2),
            ("c_py", self.c_py),
            ("c_gy", self.c_gy),
            ("c_m", self.c_m),
            // The other dampings too (c_pt = 1e300 gave a modal analysis with an
            // infinite damped frequency); not in k_max (springs[..9]).
            ("c_pz12", self.c_pz12),
            ("c_gz", self.c_gz),
            ("c_gz12", self.c_gz12),
            ("c_pz", self.c_pz),
            ("c_pt", self.c_pt / rp2),
            ("c_gt", self.c_gt / rg2),
        ];
        for (name, v) in springs {
            if v > MAX_STIFFNESS {
                return Err(Error::input(
                    k(name),
                    herringbone_core::input::fmt_num(v),
                    format!(
                        "must be <= {} (SI; torsional ones over R^2)",
                        herringbone_core::input::fmt_num(MAX_STIFFNESS)
                    ),
                ));
            }
        }
        let k_max = springs[..9].iter().fold(0.0_f64, |a, s| a.max(s.1));
        let masses = [
            ("m_p", self.m_p),
            ("m_g", self.m_g),
            ("I_p", self.I_p / rp2),
            ("I_g", self.I_g / rg2),
        ];
        let (name, m_min) =
            masses
                .into_iter()
                .fold(("m_p", f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let omega = (2.0 * k_max / m_min).sqrt();
        let periods = omega * self.mesh_period_s / (2.0 * std::f64::consts::PI);
        if !(periods <= MAX_PERIODS_PER_MESH) {
            return Err(Error::input(
                k(name),
                herringbone_core::input::fmt_num(
                    masses.iter().find(|m| m.0 == name).map_or(m_min, |m| m.1),
                ),
                format!(
                    "is too small for the stiffness {} N/m: the fastest natural period would be \
                     {:.3e} of the mesh period ({} s); at most 1/{} is allowed",
                    herringbone_core::input::fmt_num(k_max),
                    1.0 / periods,
                    herringbone_core::input::fmt_num(self.mesh_period_s),
                    herringbone_core::input::fmt_num(MAX_PERIODS_PER_MESH)
                ),
            ));
        }
        Ok(())
    }

    /// Mean of the stiffness table.
    pub fn k_mean(&self) -> f64 {
        self.k_table.iter().sum::<f64>() / self.k_table.len() as f64
    }
}

/// Largest stiffness (N/m, torsional over R²) or damping (N s/m) accepted.
pub const MAX_STIFFNESS: f64 = 1e18;
/// Most natural periods of the fastest mode per mesh period accepted.
pub const MAX_PERIODS_PER_MESH: f64 = 1e5;

/// The 12-DOF model, ready to integrate (precomputed inverses, table with wrap).
#[derive(Debug, Clone)]
pub struct Model12 {
    pub params: Params12,
    cb: f64,
    sb: f64,
    /// sin β₁ in Δ (0 when the axial coupling of the mesh is removed).
    sb_delta: f64,
    inv_tm: f64,
    table: PhaseTable,
    pulse: Pulse,
    /// The right half's table and pulse (copies of the left's unless given).
    table_right: PhaseTable,
    pulse_right: Pulse,
    /// Whether the right half's excitation differs from the left's at the same
    /// phase (own table or pulse, or a stagger).
    halves_differ: bool,
    /// Support damping, stiffness and inverse inertia per DOF, in DOF order, so
    /// the twelve equations of motion run as one vectorisable loop.
    c_dof: [f64; 12],
    k_dof: [f64; 12],
    inv_dof: [f64; 12],
    /// Counts right-hand-side calls (the integrators' own count is separate).
    pub rhs_calls: u64,
    /// The excitation over a window of many mesh cycles (deviations per tooth,
    /// [`crate::long`]); replaces the tables, adds the displacement excitation.
    long: Option<Box<LongExcitation>>,
}

impl Model12 {
    /// Build from validated parameters.
    pub fn new(params: Params12) -> Result<Self> {
        params.validate("lumped")?;
        let table = PhaseTable::new(&params.k_table, "lumped.k_table")?;
        let table_right = if params.k_table_right.is_empty() {
            table.clone()
        } else {
            PhaseTable::new(&params.k_table_right, "lumped.k_table_right")?
        };
        let pulse_right = Pulse::new(params.impact_right.as_ref().unwrap_or(&params.impact));
        let halves_differ = params.stagger != 0.0
            || !params.k_table_right.is_empty()
            || params.impact_right.is_some();
        let p = &params;
        let half_c = [p.c_py, p.c_pz, p.c_pt, p.c_gy, p.c_gz, p.c_gt];
        let half_k = [p.k_py, p.k_pz, p.k_pt, p.k_gy, p.k_gz, p.k_gt];
        let half_inv = [
            1.0 / p.m_p,
            1.0 / p.m_p,
            1.0 / p.I_p,
            1.0 / p.m_g,
            1.0 / p.m_g,
            1.0 / p.I_g,
        ];
        let both = |h: [f64; 6]| std::array::from_fn(|i| h[i % 6]);
        let (c_dof, k_dof, inv_dof) = (both(half_c), both(half_k), both(half_inv));
        Ok(Model12 {
            c_dof,
            k_dof,
            inv_dof,
            table_right,
            pulse_right,
            halves_differ,
            cb: params.beta_1_rad.cos(),
            sb: params.beta_1_rad.sin(),
            sb_delta: params.beta_1_rad.sin(),
            inv_tm: 1.0 / params.mesh_period_s,
            pulse: Pulse::new(&params.impact),
            table,
            params,
            rhs_calls: 0,
            long: None,
        })
    }

    /// Drive the mesh with the window tables `long` (stiffness and displacement
    /// excitation of each half) instead of the one-cycle tables.
    pub fn with_long(mut self, long: LongExcitation) -> Self {
        self.long = Some(Box::new(long));
        self
    }

    /// The window tables, if any.
    pub fn long(&self) -> Option<&LongExcitation> {
        self.long.as_deref()
    }

    /// Remove the axial term sin β (z_p − z_g) from the mesh deflections Δ: the
    /// bending–torsion motion then no longer feels the axial DOFs, which is paper
    /// 001's 6-DOF simplification (axial forces of the halves cancel).
    pub fn without_axial_coupling(mut self) -> Self {
        self.sb_delta = 0.0;
        self
    }

    /// k_m and F_s of both halves at time t, and the displacement excitations
    /// (e₁, ė₁, e₂, ė₂) of both halves (0 without window tables).
    #[inline(always)]
    fn excitation(&self, t: f64) -> (f64, f64, f64, f64, [f64; 4]) {
        self.excitation_fma::<false>(t)
    }

    /// [`Model12::excitation`], the table interpolation fused if `FMA`.
    #[inline(always)]
    fn excitation_fma<const FMA: bool>(&self, t: f64) -> (f64, f64, f64, f64, [f64; 4]) {
        let fr = phase_fraction0(t, self.inv_tm);
        let fs1 = self.pulse.at(fr);
        if let Some(l) = &self.long {
            let fr2 = phase_fraction(t, self.inv_tm, self.params.stagger);
            let [k1, e1, de1, k2, e2, de2] = l.at::<FMA>(t);
            let (mut fs1, mut fs2) = (fs1, self.pulse_right.at(fr2));
            if let Some(cp) = &l.pulse {
                // Each tooth pair's own pulse (crate::cycle_pulse): the cycle of
                // the pulse from the same phases as fr and fr2.
                fs1 = cp.force(0, &self.pulse, t * self.inv_tm, fr);
                fs2 = cp.force(
                    1,
                    &self.pulse_right,
                    t * self.inv_tm + self.params.stagger,
                    fr2,
                );
            }
            return (k1, fs1, k2, fs2, [e1, de1, e2, de2]);
        }
        let km1 = self.table.at_fraction_fma::<FMA>(fr);
        if !self.halves_differ {
            (km1, fs1, km1, fs1, [0.0; 4])
        } else {
            let fr2 = phase_fraction(t, self.inv_tm, self.params.stagger);
            (
                km1,
                fs1,
                self.table_right.at_fraction_fma::<FMA>(fr2),
                self.pulse_right.at(fr2),
                [0.0; 4],
            )
        }
    }

    /// The equations of motion; with `FMA`, every `a b + c` is one fused
    /// multiply-add (the contraction gcc applies to the C reference), else two
    /// roundings in the order the equations are written.
    #[inline(always)]
    fn rhs_impl<const FMA: bool>(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let fmadd = |a: f64, b: f64, c: f64| herringbone_ode::mul_add_if(FMA, a, b, c);
        let y: &[f64; 24] = y.try_into().expect("12-DOF state has 24 entries");
        let dy: &mut [f64; 24] = dy.try_into().expect("12-DOF derivative has 24 entries");
        let p = &self.params;
        let (km1, fs1, km2, fs2, [e1, de1, e2, de2]) = self.excitation_fma::<FMA>(t);
        let (cb, sbd, rp, rg, b) = (self.cb, self.sb_delta, p.R_p, p.R_g, p.half_backlash_m);
        let (q, v) = y.split_at(12);
        // cb (x0 − x3 + R_p x2 − R_g x5) ± sb (x1 − x4) of one half's q or v.
        let mesh = |x: &[f64], sign: f64| {
            let s = fmadd(-rg, x[5], fmadd(rp, x[2], x[0] - x[3]));
            fmadd(cb, s, sign * sbd * (x[1] - x[4]))
        };
        let d1 = mesh(&q[..6], 1.0);
        let dd1 = mesh(&v[..6], 1.0);
        let d2 = mesh(&q[6..], -1.0);
        let dd2 = mesh(&v[6..], -1.0);
        // (x − 0.0 is x bit for bit: without window tables nothing changes.)
        let w1 = fmadd(p.c_m, dd1 - de1, km1 * dead_zone(d1 - e1, b));
        let w2 = fmadd(p.c_m, dd2 - de2, km2 * dead_zone(d2 - e2, b));
        let pz = fmadd(p.c_pz12, v[1] - v[7], p.k_pz12 * (q[1] - q[7]));
        let gz = fmadd(p.c_gz12, v[4] - v[10], p.k_gz12 * (q[4] - q[10]));
        let (tq_p1, tq_g1) = (fmadd(-fs1, rp, p.T_p), fmadd(fs1, rg, -p.T_g));
        let (tq_p2, tq_g2) = (fmadd(-fs2, rp, p.T_p), fmadd(fs2, rg, -p.T_g));
        let (fy1, fz1, fy2, fz2) = (cb * w1, self.sb * w1, cb * w2, -self.sb * w2);
        // Generalised forces from the meshes and torques: every equation then
        // reads ((F − c v) − k q + G) / m, in the order the equations above are
        // written, with G the gear's axial coupling (rows 4 and 10 only).
        let f = [
            -fy1,
            -fz1 - pz,
            fmadd(-fy1, rp, tq_p1),
            fy1,
            fz1,
            fmadd(fy1, rg, tq_g1),
            -fy2,
            -fz2 + pz,
            fmadd(-fy2, rp, tq_p2),
            fy2,
            fz2,
            fmadd(fy2, rg, tq_g2),
        ];
        let (dq, a) = dy.split_at_mut(12);
        dq.copy_from_slice(v);
        let (c, k, inv) = (&self.c_dof, &self.k_dof, &self.inv_dof);
        for i in 0..12 {
            let mut s = fmadd(-k[i], q[i], fmadd(-c[i], v[i], f[i]));
            // Unrolled, these are constants: only two rows add the coupling.
            if i == 4 {
                s -= gz;
            } else if i == 10 {
                s += gz;
            }
            a[i] = s * inv[i];
        }
    }

    /// The static equilibrium in contact under the table mean and the time-mean
    /// impact force, both halves loaded alike (../shared/bench/README.md,
    /// "Initial state"), with the pinion axial bearing added in parallel to the
    /// coupling. Fails if the static load does not close the backlash.
    pub fn static_state(&self, y: &mut [f64]) -> Result<f64> {
        let p = &self.params;
        let (cb, sb, rp, rg) = (self.cb, self.sb, p.R_p, p.R_g);
        // With window tables: their mean stiffness, and the mean excitation
        // added to the backlash (f(Δ − e) closes at Δ = b + e).
        let (k0, half_backlash) = match &self.long {
            Some(l) => (l.stiffness[0].mean(), p.half_backlash_m + l.te[0].mean()),
            None => (self.table.mean(), p.half_backlash_m),
        };
        let fs_mean = p.impact.mean();
        let f0p = p.T_p - fs_mean * rp;
        let f0g = p.T_g - fs_mean * rg;
        let inv = |k: f64| if k > 0.0 { 1.0 / k } else { f64::INFINITY };
        let a = cb * (rp * f0p * inv(p.k_pt) + rg * f0g * inv(p.k_gt));
        let kpz_eff = p.k_pz + 2.0 * p.k_pz12;
        let kgz_eff = p.k_gz + 2.0 * p.k_gz12;
        let b_flex =
            cb * cb * (inv(p.k_py) + inv(p.k_gy) + rp * rp * inv(p.k_pt) + rg * rg * inv(p.k_gt))
                + sb * self.sb_delta * (inv(kpz_eff) + inv(kgz_eff));
        if !b_flex.is_finite() || !a.is_finite() {
            return Err(Error::input(
                "bearings",
                "<supports>",
                "the static equilibrium needs every support stiffness (k_py, k_gy, k_pt, k_gt, and an axial path for each gear) > 0",
            ));
        }
        let w = k0 * (a - half_backlash) / (1.0 + k0 * b_flex);
        if !(w > 0.0) {
            return Err(Error::input(
                "operating.load_torque_nm",
                herringbone_core::input::fmt_num(p.T_g * 2.0),
                "the static load does not close the backlash (mesh force at equilibrium <= 0); raise the load or lower the backlash",
            ));
        }
        let yp = -cb * w * inv(p.k_py);
        let yg = cb * w * inv(p.k_gy);
        let tp = (f0p - cb * w * rp) * inv(p.k_pt);
        let tg = (cb * w * rg - f0g) * inv(p.k_gt);
        let zp = -sb * w * inv(kpz_eff);
        let zg = sb * w * inv(kgz_eff);
        let q = [yp, zp, tp, yg, zg, tg, yp, -zp, tp, yg, -zg, tg];
        y[..12].copy_from_slice(&q);
        y[12..24].fill(0.0);
        Ok(w)
    }
}

#[inline(always)]
fn dead_zone(d: f64, b: f64) -> f64 {
    if d > b {
        d - b
    } else if d < -b {
        d + b
    } else {
        0.0
    }
}

/// The backlash function f(Δ) of paper 000 (public for tests and other models).
pub fn backlash(d: f64, b: f64) -> f64 {
    dead_zone(d, b)
}

impl OdeSystem for Model12 {
    fn dim(&self) -> usize {
        24
    }

    // Always inlined: the integrators' loops are compiled for the CPU's best
    // instruction set (herringbone_ode::with_native_isa), and the right-hand side
    // only gets those instructions where it is inlined into them.
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs_impl::<false>(t, y, dy)
    }

    #[inline(always)]
    fn rhs_fma(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs_impl::<true>(t, y, dy)
    }

    fn switching_count(&self) -> usize {
        4
    }

    /// Δ₁ − b, Δ₁ + b, Δ₂ − b, Δ₂ + b: the backlash boundaries where f(Δ) kinks
    /// (contact loss and regain on the drive side, back-side contact).
    #[inline]
    fn switching(&self, t: f64, y: &[f64], g: &mut [f64]) -> usize {
        let p = &self.params;
        let (cb, rp, rg, b) = (self.cb, p.R_p, p.R_g, p.half_backlash_m);
        let q = &y[..12];
        let (e1, e2) = match &self.long {
            Some(l) => {
                let a = l.at::<false>(t);
                (a[1], a[4])
            }
            None => (0.0, 0.0),
        };
        let d1 = cb * (q[0] - q[3] + rp * q[2] - rg * q[5]) + self.sb_delta * (q[1] - q[4]) - e1;
        let d2 = cb * (q[6] - q[9] + rp * q[8] - rg * q[11]) - self.sb_delta * (q[7] - q[10]) - e2;
        g[..4].copy_from_slice(&[d1 - b, d1 + b, d2 - b, d2 + b]);
        4
    }

    /// The start and end of each half's impact pulse (phases 0 and w of the left
    /// half, shifted by the stagger for the right). The kinks of the stiffness
    /// table (its samples) are not events: linear interpolation between 256
    /// samples makes them small and many.
    fn next_time_event(&self, t: f64) -> f64 {
        let tm = self.params.mesh_period_s;
        if let Some(cp) = self.long.as_ref().and_then(|l| l.pulse.as_ref()) {
            // Each cycle's own pulse width (crate::cycle_pulse).
            return cp
                .next_edge(0, t, tm, 0.0)
                .min(cp.next_edge(1, t, tm, self.params.stagger));
        }
        self.pulse
            .next_edge(t, tm, 0.0)
            .min(self.pulse_right.next_edge(t, tm, self.params.stagger))
    }
}

impl GearModel for Model12 {
    fn name(&self) -> &'static str {
        "12dof"
    }
    fn mesh_period(&self) -> f64 {
        self.params.mesh_period_s
    }
    fn initial_state(&self, y: &mut [f64]) -> Result<()> {
        match self.static_state(y) {
            Ok(_) => Ok(()),
            // The time-mean impact force can exceed the transmitted force (long
            // pulses from the impact stage): then there is no loaded equilibrium
            // with it, and the run starts from the equilibrium under the torques
            // alone (the pipeline notes this).
            Err(e) if self.params.impact.mean() > 0.0 => {
                let mut m = self.clone();
                m.params.impact = MeshInPulse::None;
                m.static_state(y).map(|_| ()).map_err(|_| e)
            }
            Err(e) => Err(e),
        }
    }
    #[inline(always)]
    fn accelerations(&self, dydt: &[f64]) -> (f64, f64) {
        let a = &dydt[12..24];
        let p = &self.params;
        (a[0] - a[3] + p.R_p * a[2] - p.R_g * a[5], a[1])
    }
    fn mesh_state(&self, t: f64, y: &[f64]) -> MeshState {
        let p = &self.params;
        let (km1, _, km2, _, [e1, de1, e2, de2]) = self.excitation(t);
        let (cb, rp, rg, b) = (self.cb, p.R_p, p.R_g, p.half_backlash_m);
        let (q, v) = y.split_at(12);
        // Δ − e: the deflection the mesh spring sees (Δ without window tables).
        let d1 = cb * (q[0] - q[3] + rp * q[2] - rg * q[5]) + self.sb_delta * (q[1] - q[4]) - e1;
        let dd1 = cb * (v[0] - v[3] + rp * v[2] - rg * v[5]) + self.sb_delta * (v[1] - v[4]) - de1;
        let d2 = cb * (q[6] - q[9] + rp * q[8] - rg * q[11]) - self.sb_delta * (q[7] - q[10]) - e2;
        let dd2 =
            cb * (v[6] - v[9] + rp * v[8] - rg * v[11]) - self.sb_delta * (v[7] - v[10]) - de2;
        MeshState {
            delta: [d1, d2],
            delta_dot: [dd1, dd2],
            force: [
                p.c_m * dd1 + km1 * dead_zone(d1, b),
                p.c_m * dd2 + km2 * dead_zone(d2, b),
            ],
            stiffness: [km1, km2],
        }
    }
    fn half_backlash(&self) -> f64 {
        self.params.half_backlash_m
    }
    fn nominal_mesh_force(&self) -> f64 {
        // The normal force one half carries under the pinion torque alone.
        self.params.T_p / (self.params.R_p * self.cb)
    }
    fn default_atol(&self, scale: f64) -> Vec<f64> {
        // The bench's choice: `scale` m for displacements, scale/R rad for angles,
        // and those times 2π f_m for the velocities.
        let p = &self.params;
        let w = 2.0 * std::f64::consts::PI / p.mesh_period_s;
        let half = [scale, scale, scale / p.R_p, scale, scale, scale / p.R_g];
        let mut a = Vec::with_capacity(24);
        for _ in 0..2 {
            a.extend_from_slice(&half);
        }
        for i in 0..12 {
            a.push(a[i] * w);
        }
        a
    }
    /// Along the line of action each half of each body on k_py, c_py (pinion) or
    /// k_gy, c_gy (gear), and both halves of the body together; axially the
    /// gear's halves on k_gz, c_gz and the pinion's on k_pz, c_pz (only with a
    /// pinion axial bearing: the floating pinion has none), likewise.
    fn bearing_channels(&self) -> BearingStats {
        use crate::bearing::Direction::{Axial, LineOfAction};
        let p = &self.params;
        let mut ch = Vec::with_capacity(12);
        let mut body = |name: &str, dir, (i1, i2): (usize, usize), k: f64, c: f64| {
            ch.push(BearingChannel::new(
                &format!("{name}_1"),
                dir,
                &[(i1, k, c)],
            ));
            ch.push(BearingChannel::new(
                &format!("{name}_2"),
                dir,
                &[(i2, k, c)],
            ));
            ch.push(BearingChannel::new(name, dir, &[(i1, k, c), (i2, k, c)]));
        };
        body("pinion", LineOfAction, (0, 6), p.k_py, p.c_py);
        body("gear", LineOfAction, (3, 9), p.k_gy, p.c_gy);
        if p.k_pz != 0.0 || p.c_pz != 0.0 {
            body("pinion", Axial, (1, 7), p.k_pz, p.c_pz);
        }
        body("gear", Axial, (4, 10), p.k_gz, p.c_gz);
        BearingStats::new(12, ch)
    }
    fn dof_names(&self) -> &'static [&'static str] {
        &[
            "y_p1", "z_p1", "theta_p1", "y_g1", "z_g1", "theta_g1", "y_p2", "z_p2", "theta_p2",
            "y_g2", "z_g2", "theta_g2",
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle_pulse::CyclePulse;

    /// The window's per-cycle factors multiply exactly the pulse of their own
    /// cycle, for the left half (pulses at integer t/T_m) and the right
    /// (at integer t/T_m + stagger), and nothing else.
    #[test]
    fn window_factors_scale_each_cycles_pulse_only() {
        let text = include_str!("../../../examples/bench_12dof_lumped.toml");
        let s = crate::settings::DynamicsSettings::from_case(text, "bench.toml").unwrap();
        let (mut p, _) =
            crate::params::params12(None, &crate::params::Upstream::default(), &s).unwrap();
        p.impact = MeshInPulse::HalfSine {
            peak_n: 6000.0,
            width_fraction: 0.1,
        };
        p.impact_right = None;
        p.stagger = 0.5;
        let tm = p.mesh_period_s;
        let flat = |v: f64| PhaseTable::new(&[v; 12], "t").unwrap();
        let long = LongExcitation {
            cycles: 3,
            stiffness: [flat(1.5e9), flat(1.4e9)],
            te: [flat(0.0), flat(0.0)],
            rate: [flat(0.0), flat(0.0)],
            inv_window: 1.0 / (3.0 * tm),
            pulse: None,
        };
        let scale = [vec![1.0, 0.5, 2.0], vec![3.0, 0.25, 1.5]];
        let cp = CyclePulse {
            scale: scale.clone(),
            deflection: [vec![0.0; 3], vec![0.0; 3]],
            // The right pulse m (t/T_m + 0.5 ∈ [m, m + 1)) meshes in at cycle m − 1.
            offset: [0, -1],
            peak: [0, 1].map(|h| scale[h].iter().map(|s| 6000.0 * s).collect()),
            width: [vec![0.1; 3], vec![0.1; 3]],
        };
        let plain = Model12::new(p.clone()).unwrap().with_long(long.clone());
        let each = Model12::new(p).unwrap().with_long(long.with_pulse(cp));
        for m in 0..7_i64 {
            for w in [0.02, 0.05, 0.09, 0.3, 0.7] {
                // Left: phase w of cycle m.
                let t = (m as f64 + w) * tm;
                let (a, b) = (plain.excitation(t), each.excitation(t));
                let c = m.rem_euclid(3) as usize;
                assert!(a.1 > 0.0 || w > 0.1);
                // (6000 s) sin vs (6000 sin) s: one rounding apart.
                let near = |x: f64, y: f64| (x - y).abs() <= 4.0 * f64::EPSILON * y.abs();
                assert!(near(b.1, a.1 * scale[0][c]), "left m {m} w {w}");
                assert_eq!((b.0, b.2, b.4), (a.0, a.2, a.4));
                // Right: own phase w of its pulse m, at t/T_m = m − 0.5 + w.
                let t = (m as f64 - 0.5 + w) * tm;
                let (a, b) = (plain.excitation(t), each.excitation(t));
                let c = (m - 1).rem_euclid(3) as usize;
                assert!(a.3 > 0.0 || w > 0.1);
                assert!(near(b.3, a.3 * scale[1][c]), "right m {m} w {w}");
            }
        }
    }
}
