//! The 12-DOF right-hand side and classical RK4 for [`LANES`] trajectories at
//! once, structure-of-arrays: every state component is a `[f64; LANES]`, so each
//! operation of the scalar model ([`crate::twelve::Model12`]'s `rhs_impl`)
//! becomes one 4-wide vector operation (AVX2 `vfmadd…pd`, `vroundpd`,
//! `vblendvpd` in the copy compiled for x86-64-v3; SSE2 pairs in the portable
//! copy). Every lane performs exactly the scalar path's IEEE-754 operations in the
//! scalar path's order — the same fused multiply-adds where the scalar FMA copy
//! has them ([`herringbone_ode::with_native_isa_fma`] picks the same copy for
//! both) — so each lane's trajectory equals the scalar one bit for bit.
//!
//! Equations (paper 000, section 2; see [`crate::twelve`]): for each half
//! h = 1, 2 with β₂ = −β₁,
//! ```text
//! Δ_h = cb (y_ph − y_gh + R_p θ_ph − R_g θ_gh) ± sb (z_ph − z_gh)
//! W_h = c_m Δ̇_h + k_m(φ_h) f(Δ_h),   F_yh = cb W_h,   F_zh = ± sb W_h
//! M q̈ = F(W, F_s, T) − C q̇ − K q ∓ G   (G: the axial shaft couplings)
//! ```
//! RK4 (Hairer, Nørsett & Wanner I, II.1, table 1.2) with t_k = k h, as
//! `herringbone_ode::rk::Rk4`: y_{k+1} = y_k + h/6 (k₁ + 2 (k₂ + k₃) + k₄).
//!
//! The excitations (k_m, F_s) come from [`super::excite`], computed once per
//! distinct time and ahead of the stages (`batch::integrate` does a block of
//! steps at a time): stages 2 and 3 of a step share t + h/2, so a step reads the
//! tables three times, not four (the scalar path reads them at every RHS call;
//! the values are the same, being functions of t alone). The stages are fused
//! into the right-hand side ([`Rk4Lanes`]): each DOF's acceleration goes
//! straight into the next stage's state and the k₂ + k₃ sum; the velocity half
//! of k_j is the velocity half of the stage state y_j it was evaluated at (the
//! scalar RHS copies it: dq/dt = v), so it is read from there instead of copied.

use super::excite::{dead_zone1, Exc, HalfLanes, V};
use super::LANES;
use crate::excitation::{PhaseTable, Pulse};
use crate::twelve::Params12;
use herringbone_ode::mul_add_if;

#[inline(always)]
fn splat(x: f64) -> V {
    [x; LANES]
}

#[inline(always)]
pub(crate) fn add(a: V, b: V) -> V {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = a[l] + b[l];
    }
    o
}

#[inline(always)]
fn sub(a: V, b: V) -> V {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = a[l] - b[l];
    }
    o
}

#[inline(always)]
pub(crate) fn mul(a: V, b: V) -> V {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = a[l] * b[l];
    }
    o
}

#[inline(always)]
fn neg(a: V) -> V {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = -a[l];
    }
    o
}

/// a b + c per lane, fused if `FMA` (as the scalar path's `mul_add_if`).
#[inline(always)]
fn fmadd<const FMA: bool>(a: V, b: V, c: V) -> V {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = mul_add_if(FMA, a[l], b[l], c[l]);
    }
    o
}

/// The scalar `dead_zone` per lane.
#[inline(always)]
fn dead_zone(d: V, b: V) -> V {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = dead_zone1(d[l], b[l]);
    }
    o
}

/// The lanes' parameters, per DOF and per lane, as [`crate::twelve::Model12`]
/// precomputes them.
#[derive(Debug, Clone)]
pub(crate) struct Lanes12 {
    cb: V,
    sb: V,
    neg_sb: V,
    /// ± sin β₁ in Δ (the scalar path's `sign * sb_delta`).
    sbd_pos: V,
    sbd_neg: V,
    rp: V,
    rg: V,
    b: V,
    c_m: V,
    c_pz12: V,
    k_pz12: V,
    c_gz12: V,
    k_gz12: V,
    t_p: V,
    neg_t_g: V,
    neg_c: [V; 12],
    neg_k: [V; 12],
    inv: [V; 12],
    inv_tm: V,
    left: HalfLanes,
    /// The right half's own phase, tables and pulses, if any lane's halves
    /// differ (for a lane whose halves agree they give the left half's values
    /// bit for bit: phase + 0.0 is the phase for t ≥ 0). `None`: the right half
    /// is the left one in every lane.
    right: Option<HalfLanes>,
}

impl Lanes12 {
    /// From exactly [`LANES`] validated parameter sets.
    pub(crate) fn new(ps: &[&Params12]) -> herringbone_core::Result<Self> {
        debug_assert_eq!(ps.len(), LANES);
        let lane = |f: &dyn Fn(&Params12) -> f64| -> V { std::array::from_fn(|l| f(ps[l])) };
        let per_dof = |f: &dyn Fn(&Params12) -> [f64; 6]| -> [V; 12] {
            let h: Vec<[f64; 6]> = ps.iter().map(|p| f(p)).collect();
            std::array::from_fn(|i| std::array::from_fn(|l| h[l][i % 6]))
        };
        let mut table = Vec::with_capacity(LANES);
        let mut table_right = Vec::with_capacity(LANES);
        let mut pulse = Vec::with_capacity(LANES);
        let mut pulse_right = Vec::with_capacity(LANES);
        let mut any_differ = false;
        for p in ps {
            let t = PhaseTable::new(&p.k_table, "lumped.k_table")?;
            table_right.push(if p.k_table_right.is_empty() {
                t.clone()
            } else {
                PhaseTable::new(&p.k_table_right, "lumped.k_table_right")?
            });
            table.push(t);
            pulse.push(Pulse::new(&p.impact));
            pulse_right.push(Pulse::new(p.impact_right.as_ref().unwrap_or(&p.impact)));
            any_differ |=
                p.stagger != 0.0 || !p.k_table_right.is_empty() || p.impact_right.is_some();
        }
        let sb = lane(&|p| p.beta_1_rad.sin());
        let stagger = lane(&|p| p.stagger);
        Ok(Lanes12 {
            cb: lane(&|p| p.beta_1_rad.cos()),
            sb,
            neg_sb: neg(sb),
            // ±1 × sin β₁ is exact: the scalar path's `sign * sb_delta`.
            sbd_pos: lane(&|p| p.beta_1_rad.sin()),
            sbd_neg: lane(&|p| -p.beta_1_rad.sin()),
            rp: lane(&|p| p.R_p),
            rg: lane(&|p| p.R_g),
            b: lane(&|p| p.half_backlash_m),
            c_m: lane(&|p| p.c_m),
            c_pz12: lane(&|p| p.c_pz12),
            k_pz12: lane(&|p| p.k_pz12),
            c_gz12: lane(&|p| p.c_gz12),
            k_gz12: lane(&|p| p.k_gz12),
            t_p: lane(&|p| p.T_p),
            neg_t_g: lane(&|p| -p.T_g),
            neg_c: per_dof(&|p| [-p.c_py, -p.c_pz, -p.c_pt, -p.c_gy, -p.c_gz, -p.c_gt]),
            neg_k: per_dof(&|p| [-p.k_py, -p.k_pz, -p.k_pt, -p.k_gy, -p.k_gz, -p.k_gt]),
            inv: per_dof(&|p| {
                [
                    1.0 / p.m_p,
                    1.0 / p.m_p,
                    1.0 / p.I_p,
                    1.0 / p.m_g,
                    1.0 / p.m_g,
                    1.0 / p.I_g,
                ]
            }),
            inv_tm: lane(&|p| 1.0 / p.mesh_period_s),
            left: HalfLanes::new(&table, pulse, None),
            right: any_differ.then(|| HalfLanes::new(&table_right, pulse_right, Some(stagger))),
        })
    }

    /// Both halves' unfused k_m of every lane at `t` (the record's).
    #[inline(always)]
    pub(crate) fn plain(&self, t: &V) -> [V; 2] {
        let left = self.left.plain(t, &self.inv_tm);
        let right = match &self.right {
            Some(r) => r.plain(t, &self.inv_tm),
            None => left,
        };
        [left, right]
    }

    /// k_m and F_s of both halves of every lane at the lanes' times (the scalar
    /// `excitation_fma`).
    #[inline(always)]
    pub(crate) fn excitation<const FMA: bool>(&self, t: &V) -> Exc {
        let left = self.left.at::<FMA>(t, &self.inv_tm);
        let right = match &self.right {
            Some(r) => r.at::<FMA>(t, &self.inv_tm),
            None => left,
        };
        Exc { left, right }
    }

    /// The accelerations of every lane, `a = q̈(t, q, v)` with `exc` the
    /// excitation at t: the scalar `Model12::rhs_impl::<FMA>` operation for
    /// operation (its other half, dq/dt = v, is `v` itself). Each DOF's
    /// acceleration goes to `put(i, a_i)` as soon as it is formed, so the RK4
    /// stage can use it while it is in a register (see [`Rk4Lanes`]).
    #[inline(always)]
    pub(crate) fn acc<const FMA: bool>(
        &self,
        exc: &Exc,
        q: &[V],
        v: &[V],
        mut put: impl FnMut(usize, V),
    ) {
        let fm = fmadd::<FMA>;
        let (km1, fs1, km2, fs2) = (exc.left.km, exc.left.fs, exc.right.km, exc.right.fs);
        let (cb, rp, rg, b) = (self.cb, self.rp, self.rg, self.b);
        let neg_rg = neg(rg);
        let mesh = |x0: V, x1: V, x2: V, x3: V, x4: V, x5: V, sbd: V| {
            let s = fm(neg_rg, x5, fm(rp, x2, sub(x0, x3)));
            fm(cb, s, mul(sbd, sub(x1, x4)))
        };
        let d1 = mesh(q[0], q[1], q[2], q[3], q[4], q[5], self.sbd_pos);
        let dd1 = mesh(v[0], v[1], v[2], v[3], v[4], v[5], self.sbd_pos);
        let d2 = mesh(q[6], q[7], q[8], q[9], q[10], q[11], self.sbd_neg);
        let dd2 = mesh(v[6], v[7], v[8], v[9], v[10], v[11], self.sbd_neg);
        let w1 = fm(self.c_m, dd1, mul(km1, dead_zone(d1, b)));
        let w2 = fm(self.c_m, dd2, mul(km2, dead_zone(d2, b)));
        let pz = fm(
            self.c_pz12,
            sub(v[1], v[7]),
            mul(self.k_pz12, sub(q[1], q[7])),
        );
        let gz = fm(
            self.c_gz12,
            sub(v[4], v[10]),
            mul(self.k_gz12, sub(q[4], q[10])),
        );
        let (tq_p1, tq_g1) = (fm(neg(fs1), rp, self.t_p), fm(fs1, rg, self.neg_t_g));
        let (tq_p2, tq_g2) = (fm(neg(fs2), rp, self.t_p), fm(fs2, rg, self.neg_t_g));
        let (fy1, fz1) = (mul(cb, w1), mul(self.sb, w1));
        let (fy2, fz2) = (mul(cb, w2), mul(self.neg_sb, w2));
        let f = [
            neg(fy1),
            sub(neg(fz1), pz),
            fm(neg(fy1), rp, tq_p1),
            fy1,
            fz1,
            fm(fy1, rg, tq_g1),
            neg(fy2),
            add(neg(fz2), pz),
            fm(neg(fy2), rp, tq_p2),
            fy2,
            fz2,
            fm(fy2, rg, tq_g2),
        ];
        let s = |i: usize| fm(self.neg_k[i], q[i], fm(self.neg_c[i], v[i], f[i]));
        // Written out rather than a loop with the coupling's two cases inside:
        // with the stage's work in `put` the loop was no longer unrolled, and
        // the branches on i ran at every DOF.
        macro_rules! dof {
            ($i:expr) => {
                put($i, mul(s($i), self.inv[$i]))
            };
            ($i:expr, $g:expr) => {
                put($i, mul($g, self.inv[$i]))
            };
        }
        dof!(0);
        dof!(1);
        dof!(2);
        dof!(3);
        dof!(4, sub(s(4), gz));
        dof!(5);
        dof!(6);
        dof!(7);
        dof!(8);
        dof!(9);
        dof!(10, add(s(10), gz));
        dof!(11);
    }
}

/// The RK4 stage workspace of a batch: the accelerations of k₁, the sum
/// k₂ + k₃ of the accelerations (`a23`), and the stage states y₂ … y₄ (whose
/// velocities are the velocity halves of k₂ … k₄).
///
/// The stages are fused with the right-hand side: as [`Lanes12::acc`] forms
/// DOF i's acceleration of stage j, the stage writes DOF i of y_{j+1} (its
/// velocity y_v + c a_i and its position y_q + c v_i, with v_i stage j's
/// velocity) and adds a_i into `a23`; stage 4 writes the update of DOF i. So no
/// stage's accelerations are stored and re-read as a whole vector, and each
/// value is used while in a register. Every value is still the scalar one: the
/// same operations on the same operands, k₂ + k₃ summed first as in
/// `rk4_combine` (tested in `batch/tests.rs`).
#[derive(Debug, Clone)]
pub(crate) struct Rk4Lanes {
    pub(crate) a1: [V; 12],
    a23: [V; 12],
    y2: [[V; 12]; 2],
    y3: [[V; 12]; 2],
    y4: [[V; 12]; 2],
}

impl Default for Rk4Lanes {
    fn default() -> Self {
        let z = [[0.0; LANES]; 12];
        Rk4Lanes {
            a1: z,
            a23: z,
            y2: [z, z],
            y3: [z, z],
            y4: [z, z],
        }
    }
}

/// The step's constants per lane: h, h/2 and h/6 (the scalar `Rk4::finish_step`'s
/// `0.5 * h` and `h / 6.0`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Steps {
    pub(crate) h: V,
    pub(crate) h2: V,
    h6: V,
}

impl Steps {
    pub(crate) fn new(h: V) -> Self {
        let mut h6 = [0.0; LANES];
        for l in 0..LANES {
            h6[l] = h[l] / 6.0;
        }
        Steps {
            h,
            h2: mul(splat(0.5), h),
            h6,
        }
    }
}

/// The state as its position and velocity halves.
#[inline(always)]
pub(crate) fn halves(y: &[V; 24]) -> (&[V], &[V]) {
    y.split_at(12)
}

impl Rk4Lanes {
    /// Stage 1 at `t` (its excitation `exc`): the accelerations into `a1` and
    /// y₂ = y + h/2 k₁ (the scalar `axpy_into`).
    #[inline(always)]
    pub(crate) fn first_stage<const FMA: bool>(
        &mut self,
        m: &Lanes12,
        exc: &Exc,
        st: &Steps,
        y: &[V; 24],
    ) {
        let (yq, yv) = halves(y);
        let Rk4Lanes { a1, y2, .. } = self;
        m.acc::<FMA>(exc, yq, yv, |i, a| {
            a1[i] = a;
            y2[0][i] = fmadd::<FMA>(st.h2, yv[i], yq[i]);
            y2[1][i] = fmadd::<FMA>(st.h2, a, yv[i]);
        });
    }

    /// Stages 2–4 and the update of `y` (per lane), stage 1 already done by
    /// [`Rk4Lanes::first_stage`], with `e2` the excitation at t + h/2 (stages 2
    /// and 3) and `e4` at t + h: the scalar `Rk4::finish_step` and `rk4_combine`.
    #[inline(always)]
    pub(crate) fn finish_step<const FMA: bool>(
        &mut self,
        m: &Lanes12,
        e2: &Exc,
        e4: &Exc,
        st: &Steps,
        y: &mut [V; 24],
    ) {
        let fm = fmadd::<FMA>;
        let Rk4Lanes {
            a1,
            a23,
            y2,
            y3,
            y4,
        } = self;
        {
            let (yq, yv) = halves(y);
            m.acc::<FMA>(e2, &y2[0], &y2[1], |i, a| {
                a23[i] = a;
                y3[0][i] = fm(st.h2, y2[1][i], yq[i]);
                y3[1][i] = fm(st.h2, a, yv[i]);
            });
            m.acc::<FMA>(e2, &y3[0], &y3[1], |i, a| {
                a23[i] = add(a23[i], a);
                y4[0][i] = fm(st.h, y3[1][i], yq[i]);
                y4[1][i] = fm(st.h, a, yv[i]);
            });
        }
        let (q4, v4) = (&y4[0], &y4[1]);
        m.acc::<FMA>(e4, q4, v4, |i, a| {
            // The position's k₁ … k₄ are the stage velocities (k₁'s is y's own).
            let sq = add(fm(splat(2.0), add(y2[1][i], y3[1][i]), y[12 + i]), v4[i]);
            let sv = add(fm(splat(2.0), a23[i], a1[i]), a);
            y[i] = fm(st.h6, sq, y[i]);
            y[12 + i] = fm(st.h6, sv, y[12 + i]);
        });
    }
}

/// Names every field of [`Params12`] (no `..`): a parameter added to the scalar
/// model does not compile here until the batch reads it too (the equality tests
/// then check that it reads it as the scalar path does).
#[allow(dead_code, non_snake_case)]
fn every_parameter_is_read(p: &Params12) {
    let Params12 {
        m_p: _,
        I_p: _,
        m_g: _,
        I_g: _,
        R_p: _,
        R_g: _,
        beta_1_rad: _,
        half_backlash_m: _,
        T_p: _,
        T_g: _,
        k_py: _,
        c_py: _,
        k_pz12: _,
        c_pz12: _,
        k_pt: _,
        c_pt: _,
        k_gy: _,
        c_gy: _,
        k_gz: _,
        c_gz: _,
        k_gz12: _,
        c_gz12: _,
        k_gt: _,
        c_gt: _,
        c_m: _,
        mesh_period_s: _,
        k_table: _,
        impact: _,
        k_pz: _,
        c_pz: _,
        stagger: _,
        k_table_right: _,
        impact_right: _,
    } = p;
}
