//! Modal analysis of the linearised lumped models at the mean mesh stiffness
//! (teeth in contact, f′(Δ) = 1, damping ignored): K φ = ω² M φ.
//!
//! M is diagonal, so the problem is reduced to the symmetric standard problem
//! `M^{-1/2} K M^{-1/2} u = ω² u` (faer's self-adjoint eigensolver) and
//! `φ = M^{-1/2} u`. Each mode is classed torsional, lateral or axial by where
//! its kinetic energy (Σ m_i φ_i² over the DOFs of that kind) is largest.
//!
//! Damped modes ([`damped_modes`]): the eigenvalues λ of the first-order state
//! matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] with the element dampers of the model
//! ([`damping12`]); each complex pair gives the natural frequency |λ|/2π, the damped
//! frequency Im λ/2π and the damping ratio −Re λ/|λ|. With non-proportional damping
//! (ζ = 0.1 on every element, as the bench) |λ| differs from the undamped ω where
//! two modes are close: the bench case's 7th and 8th (axial) modes are 1078.2 and
//! 1261.7 Hz undamped, 1084.3 and 1254.0 Hz as |λ|, the values of
//! ../shared/bench/README.md note 6.
//!
//! 12-DOF stiffness: supports on the diagonal, the shaft couplings k_pz12, k_gz12
//! between the halves' z, and per half `k̄_m g_h g_hᵀ` with g_h the gradient of Δ_h
//! (paper 000's Δ; see [`crate::twelve`]).

use crate::twelve::Params12;
use herringbone_core::{Error, Result};

/// What a DOF describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    Lateral,
    Axial,
    Torsional,
}

impl DofKind {
    pub fn name(self) -> &'static str {
        match self {
            DofKind::Lateral => "lateral",
            DofKind::Axial => "axial",
            DofKind::Torsional => "torsional",
        }
    }
}

/// A linear undamped system M q̈ + K q = 0 with diagonal M.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    pub names: Vec<&'static str>,
    pub kinds: Vec<DofKind>,
    pub mass: Vec<f64>,
    /// Row-major n × n, symmetric.
    pub stiffness: Vec<f64>,
}

/// One mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub frequency_hz: f64,
    pub kind: DofKind,
    /// Mass-normalised shape, largest component scaled to +1.
    pub shape: Vec<f64>,
    /// Kinetic-energy fractions (lateral, axial, torsional).
    pub energy_fractions: [f64; 3],
}

/// Natural frequencies and shapes, ascending.
pub fn modes(sys: &LinearSystem) -> Result<Vec<Mode>> {
    let n = sys.mass.len();
    if n == 0 || sys.stiffness.len() != n * n {
        return Err(Error::input("modal", n, "needs a non-empty square system"));
    }
    if let Some(i) = sys.mass.iter().position(|m| !(m.is_finite() && *m > 0.0)) {
        return Err(Error::input(
            format!("modal.mass[{}]", sys.names[i]),
            sys.mass[i],
            "must be > 0",
        ));
    }
    let s: Vec<f64> = sys.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        // Symmetrise against rounding in the assembly.
        0.5 * (sys.stiffness[i * n + j] + sys.stiffness[j * n + i]) * s[i] * s[j]
    });
    let evd = a
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| Error::solver(0.0, &[], format!("eigen decomposition failed: {e:?}")))?;
    let u = evd.U();
    let w2 = evd.S().column_vector();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let lam: f64 = w2[k];
        // Rigid-body modes come out at ±rounding; report them as 0 Hz.
        let f = if lam > 0.0 {
            lam.sqrt() / (2.0 * std::f64::consts::PI)
        } else {
            0.0
        };
        let mut phi: Vec<f64> = (0..n).map(|i| u[(i, k)] * s[i]).collect();
        let mut e = [0.0f64; 3];
        for i in 0..n {
            let ke = sys.mass[i] * phi[i] * phi[i];
            e[match sys.kinds[i] {
                DofKind::Lateral => 0,
                DofKind::Axial => 1,
                DofKind::Torsional => 2,
            }] += ke;
        }
        let tot: f64 = e.iter().sum();
        if tot > 0.0 {
            for v in &mut e {
                *v /= tot;
            }
        }
        let kind = if e[2] >= e[0] && e[2] >= e[1] {
            DofKind::Torsional
        } else if e[1] >= e[0] {
            DofKind::Axial
        } else {
            DofKind::Lateral
        };
        let imax = (0..n)
            .max_by(|&a, &b| phi[a].abs().total_cmp(&phi[b].abs()))
            .unwrap_or(0);
        let sc = phi[imax];
        if sc != 0.0 {
            for v in &mut phi {
                *v /= sc;
            }
        }
        out.push(Mode {
            frequency_hz: f,
            kind,
            shape: phi,
            energy_fractions: e,
        });
    }
    Ok(out)
}

/// The 12-DOF model linearised at the mean stiffness of its table.
pub fn linearize12(p: &Params12) -> LinearSystem {
    let n = 12;
    let (cb, sb) = (p.beta_1_rad.cos(), p.beta_1_rad.sin());
    let k0 = p.k_mean();
    let mut k = vec![0.0; n * n];
    let diag = [p.k_py, p.k_pz, p.k_pt, p.k_gy, p.k_gz, p.k_gt];
    for h in 0..2 {
        for (i, d) in diag.iter().enumerate() {
            k[(6 * h + i) * n + 6 * h + i] += d;
        }
    }
    for (a, b, kc) in [(1usize, 7usize, p.k_pz12), (4, 10, p.k_gz12)] {
        k[a * n + a] += kc;
        k[b * n + b] += kc;
        k[a * n + b] -= kc;
        k[b * n + a] -= kc;
    }
    let g1 = [cb, sb, cb * p.R_p, -cb, -sb, -cb * p.R_g];
    let g2 = [cb, -sb, cb * p.R_p, -cb, sb, -cb * p.R_g];
    for (off, g) in [(0usize, g1), (6, g2)] {
        for i in 0..6 {
            for j in 0..6 {
                k[(off + i) * n + off + j] += k0 * g[i] * g[j];
            }
        }
    }
    let mass = vec![
        p.m_p, p.m_p, p.I_p, p.m_g, p.m_g, p.I_g, p.m_p, p.m_p, p.I_p, p.m_g, p.m_g, p.I_g,
    ];
    use DofKind::*;
    LinearSystem {
        names: vec![
            "y_p1", "z_p1", "theta_p1", "y_g1", "z_g1", "theta_g1", "y_p2", "z_p2", "theta_p2",
            "y_g2", "z_g2", "theta_g2",
        ],
        kinds: vec![
            Lateral, Axial, Torsional, Lateral, Axial, Torsional, Lateral, Axial, Torsional,
            Lateral, Axial, Torsional,
        ],
        mass,
        stiffness: k,
    }
}

/// The 12-DOF model's damping matrix (row-major 12 × 12), assembled as the
/// stiffness of [`linearize12`] with the dampers: c_py, c_pz, c_pt, c_gy, c_gz, c_gt
/// on the diagonal, c_pz12, c_gz12 between the halves, c_m g_h g_hᵀ per half.
pub fn damping12(p: &Params12) -> Vec<f64> {
    let n = 12;
    let (cb, sb) = (p.beta_1_rad.cos(), p.beta_1_rad.sin());
    let mut c = vec![0.0; n * n];
    let diag = [p.c_py, p.c_pz, p.c_pt, p.c_gy, p.c_gz, p.c_gt];
    for h in 0..2 {
        for (i, d) in diag.iter().enumerate() {
            c[(6 * h + i) * n + 6 * h + i] += d;
        }
    }
    for (a, b, cc) in [(1usize, 7usize, p.c_pz12), (4, 10, p.c_gz12)] {
        c[a * n + a] += cc;
        c[b * n + b] += cc;
        c[a * n + b] -= cc;
        c[b * n + a] -= cc;
    }
    let g1 = [cb, sb, cb * p.R_p, -cb, -sb, -cb * p.R_g];
    let g2 = [cb, -sb, cb * p.R_p, -cb, sb, -cb * p.R_g];
    for (off, g) in [(0usize, g1), (6, g2)] {
        for i in 0..6 {
            for j in 0..6 {
                c[(off + i) * n + off + j] += p.c_m * g[i] * g[j];
            }
        }
    }
    c
}

/// One mode of the damped linear system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    /// |λ| / 2π (Hz).
    pub frequency_hz: f64,
    /// Im λ / 2π (Hz); 0 for an overdamped (real) root.
    pub damped_frequency_hz: f64,
    /// −Re λ / |λ|.
    pub damping_ratio: f64,
}

/// The modes of M q̈ + C q̇ + K q = 0 (`c` row-major n × n) from the state
/// matrix's eigenvalues, ascending in |λ|: one entry per complex-conjugate pair
/// and per real root.
pub fn damped_modes(sys: &LinearSystem, c: &[f64]) -> Result<Vec<DampedMode>> {
    let n = sys.mass.len();
    if n == 0 || sys.stiffness.len() != n * n || c.len() != n * n {
        return Err(Error::input(
            "modal",
            n,
            "needs square stiffness and damping matrices of the system's size",
        ));
    }
    if let Some(i) = sys.mass.iter().position(|m| !(m.is_finite() && *m > 0.0)) {
        return Err(Error::input(
            format!("modal.mass[{}]", sys.names[i]),
            sys.mass[i],
            "must be > 0",
        ));
    }
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            if j == n + i {
                1.0
            } else {
                0.0
            }
        } else {
            let r = i - n;
            if j < n {
                -sys.stiffness[r * n + j] / sys.mass[r]
            } else {
                -c[r * n + j - n] / sys.mass[r]
            }
        }
    });
    let lam = a
        .eigenvalues()
        .map_err(|e| Error::solver(0.0, &[], format!("eigenvalues failed: {e:?}")))?;
    let mut out: Vec<DampedMode> = lam
        .iter()
        // One of each conjugate pair; real roots once.
        .filter(|l| l.im >= 0.0)
        .map(|l| {
            let abs = (l.re * l.re + l.im * l.im).sqrt();
            DampedMode {
                frequency_hz: abs / (2.0 * std::f64::consts::PI),
                damped_frequency_hz: l.im / (2.0 * std::f64::consts::PI),
                damping_ratio: if abs > 0.0 { -l.re / abs } else { 0.0 },
            }
        })
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(out)
}

/// Paper 001's 6-DOF model (whole pair from one half's parameters) linearised.
pub fn linearize6(p: &Params12) -> LinearSystem {
    let n = 6;
    let cb = p.beta_1_rad.cos();
    let km = 2.0 * p.k_mean() * cb * cb;
    let mut k = vec![0.0; n * n];
    let diag = [
        2.0 * p.k_py,
        2.0 * p.k_py,
        2.0 * p.k_pt,
        2.0 * p.k_gy,
        2.0 * p.k_gy,
        2.0 * p.k_gt,
    ];
    let g = [0.0, 1.0, p.R_p, 0.0, -1.0, -p.R_g];
    for i in 0..n {
        k[i * n + i] += diag[i];
        for j in 0..n {
            k[i * n + j] += km * g[i] * g[j];
        }
    }
    use DofKind::*;
    LinearSystem {
        names: vec!["x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g"],
        kinds: vec![Lateral, Lateral, Torsional, Lateral, Lateral, Torsional],
        mass: vec![
            2.0 * p.m_p,
            2.0 * p.m_p,
            2.0 * p.I_p,
            2.0 * p.m_g,
            2.0 * p.m_g,
            2.0 * p.I_g,
        ],
        stiffness: k,
    }
}

/// The 2-DOF torsional model (θ_p, θ_g of one half, rigid bearings, with the
/// torsional supports).
pub fn linearize_torsional(p: &Params12) -> LinearSystem {
    let cb = p.beta_1_rad.cos();
    let k0 = p.k_mean() * cb * cb;
    let (rp, rg) = (p.R_p, p.R_g);
    LinearSystem {
        names: vec!["theta_p", "theta_g"],
        kinds: vec![DofKind::Torsional, DofKind::Torsional],
        mass: vec![p.I_p, p.I_g],
        stiffness: vec![
            k0 * rp * rp + p.k_pt,
            -k0 * rp * rg,
            -k0 * rp * rg,
            k0 * rg * rg + p.k_gt,
        ],
    }
}

/// A Campbell-table row: mesh harmonic `harmonic` at the frequency of `mode`.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    pub mode: usize,
    pub harmonic: u32,
    pub frequency_hz: f64,
    /// Multiple of the case's speed at which h f_m = f_mode.
    pub speed_ratio: f64,
}

/// Crossings of the first `harmonics` mesh harmonics with every non-rigid mode,
/// for the case's mesh frequency `f_mesh`.
pub fn campbell(modes: &[Mode], f_mesh: f64, harmonics: u32) -> Vec<Crossing> {
    let mut out = Vec::new();
    for (i, m) in modes.iter().enumerate() {
        if m.frequency_hz <= 0.0 {
            continue;
        }
        for h in 1..=harmonics {
            out.push(Crossing {
                mode: i,
                harmonic: h,
                frequency_hz: m.frequency_hz,
                speed_ratio: m.frequency_hz / (h as f64 * f_mesh),
            });
        }
    }
    out
}
