//! The dynamics stage's case sections: `[model]`, `[run]`, `[lumped]`,
//! `[bearings]`, `[damping]`, `[mesh]`.
//!
//! Two ways to give the model:
//! * `[lumped]`: every lumped parameter in the paper's notation, SI, exactly the
//!   keys of the `model` object of ../shared/bench/params.json;
//! * from the geometry (`[pair]`, `[pinion]`, `[gear]`, …) with `[bearings]`,
//!   `[damping]` and `[mesh]`, derived as ../shared/bench/make_params.py derives
//!   the bench case (base radii, per-half masses and inertias, torques per half,
//!   damping ratio → coefficients, stiffness shape from the contact ratios).

use crate::excitation::{self, ImpactPulse};
use crate::sim::{Atol, Method, RunSettings};
use crate::twelve::Params12;
use herringbone_core::{check, Doc, Error, Result};
use serde::Deserialize;

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ModelRaw {
    /// "12dof" (default), "6dof", "torsional"; "multibody" belongs to another stage.
    pub kind: Option<String>,
    /// Pinion without an axial bearing (default true, as paper 000).
    pub floating_pinion: Option<bool>,
    /// Phase offset of the right half's mesh excitation, in mesh periods.
    pub stagger_fraction: Option<f64>,
    /// Friction coefficient f of paper 001's F_f = λ f F_n (6-DOF only; default 0).
    pub friction_coefficient: Option<f64>,
    /// Transmission-error excitation amplitude e (µm, normal direction, 6-DOF and
    /// torsional; harmonic at the mesh frequency; default 0).
    pub te_amplitude_um: Option<f64>,
    /// Integrate in nondimensional time τ = ω_n t and displacements / L
    /// ([`crate::nondim`]); results in SI (default false).
    pub nondimensional: Option<bool>,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RunRaw {
    pub method: Option<String>,
    pub steps_per_period: Option<f64>,
    pub rtol: Option<f64>,
    pub atol_m: Option<f64>,
    pub atol: Option<Vec<f64>>,
    pub discard_cycles: Option<f64>,
    pub keep_cycles: Option<f64>,
    pub samples_per_period: Option<f64>,
    /// Relative tolerance for the cycle-to-cycle repeat of the Poincaré points.
    pub steady_state_tolerance: Option<f64>,
    /// Land integration steps on the backlash and impact-pulse switching instants.
    pub locate_switching: Option<bool>,
}

/// `[lumped]`: the params.json `model` object.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct LumpedRaw {
    pub m_p: f64,
    pub I_p: f64,
    pub m_g: f64,
    pub I_g: f64,
    pub R_p: f64,
    pub R_g: f64,
    pub beta_1_rad: f64,
    pub half_backlash_m: f64,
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
    pub k_table_mean: Option<f64>,
    pub Fs_peak_N: f64,
    pub Fs_width_s: f64,
    pub k_table_n: Option<f64>,
    pub k_table: Vec<f64>,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BearingsRaw {
    pub pinion_radial_n_per_m: Option<f64>,
    pub gear_radial_n_per_m: Option<f64>,
    pub gear_axial_n_per_m: Option<f64>,
    /// Used when `model.floating_pinion = false`.
    pub pinion_axial_n_per_m: Option<f64>,
    pub pinion_axial_coupling_n_per_m: Option<f64>,
    pub gear_axial_coupling_n_per_m: Option<f64>,
    /// k_t = fraction × k_mean R_b² (default 0.01, the bench's choice).
    pub torsional_support_fraction: Option<f64>,
    pub pinion_torsional_n_m_per_rad: Option<f64>,
    pub gear_torsional_n_m_per_rad: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DampingRaw {
    /// ζ of every support spring, c = 2ζ√(k m) (default 0.1, paper 000).
    pub ratio: Option<f64>,
    /// ζ of the mesh, c_m = 2ζ√(k_mean m_e) (default: `ratio`).
    pub mesh_ratio: Option<f64>,
    /// Rayleigh C = αM + βK (6-DOF, paper 001): α (1/s) and β (s). When given they
    /// replace the ratios.
    pub rayleigh_alpha_per_s: Option<f64>,
    pub rayleigh_beta_s: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MeshRaw {
    /// "contact_ratio" (default), "table", "csv", "fourier", "constant", "ltca".
    pub stiffness: Option<String>,
    /// Mean mesh stiffness of one helical half (N/m) (default 1.5e9).
    pub mean_stiffness_n_per_m: Option<f64>,
    /// ± fluctuation / mean for the contact-ratio shape (default 0.1).
    pub fluctuation: Option<f64>,
    /// Samples per mesh period of the stiffness table (default 256).
    pub table_samples: Option<f64>,
    /// Inline table: phases in [0, 1) and stiffness values.
    pub table_phase: Option<Vec<f64>>,
    pub table_stiffness_n_per_m: Option<Vec<f64>>,
    /// CSV file with a header and two columns: phase (0..1) or angle_deg (pinion
    /// rotation, one mesh period = 360/z_p deg), and stiffness_n_per_m.
    pub table_csv: Option<String>,
    /// Fourier coefficients relative to the mean: k = k̄ [1 + Σ a_h cos 2πhφ + b_h sin 2πhφ].
    pub fourier_cos: Option<Vec<f64>>,
    pub fourier_sin: Option<Vec<f64>>,
    /// The right half's own table, in the right half's phase (0 at its own mesh-in;
    /// `model.stagger_fraction` is applied on top): a CSV file (`stiffness = "csv"`)
    /// or Fourier coefficients (`stiffness = "fourier"`, same mean). Absent: the
    /// right half uses the left half's table.
    pub table_csv_right: Option<String>,
    pub fourier_cos_right: Option<Vec<f64>>,
    pub fourier_sin_right: Option<Vec<f64>>,
    /// "half_sine" (default), "none", or "impact" (the impact stage's force).
    pub impact: Option<String>,
    pub impact_peak_n: Option<f64>,
    pub impact_width_fraction: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
struct View {
    model: Option<ModelRaw>,
    run: Option<RunRaw>,
    lumped: Option<LumpedRaw>,
    bearings: Option<BearingsRaw>,
    damping: Option<DampingRaw>,
    mesh: Option<MeshRaw>,
}

/// The model kinds of this stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Torsional,
    SixDof,
    TwelveDof,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Torsional => "torsional",
            Kind::SixDof => "6dof",
            Kind::TwelveDof => "12dof",
        }
    }
}

/// Where the mesh stiffness comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum StiffnessSource {
    /// `[lumped] k_table`.
    Lumped,
    ContactRatio,
    Constant,
    Table(Vec<f64>, Vec<f64>),
    Csv(String),
    Fourier(Vec<f64>, Vec<f64>),
    /// The LTCA stage (wired by the CLI; passed in as [`External::stiffness`]).
    Ltca,
}

/// Data from other stages, passed in as plain numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct External {
    /// Mesh stiffness of the left half over one mesh period, phase j/n, phase 0 at
    /// its mesh-in (N/m).
    pub stiffness: Option<Vec<f64>>,
    /// The mesh-in impact pulse of the left half.
    pub impact: Option<ImpactPulse>,
    /// The right half's stiffness in the right half's own phase (0 at its own
    /// mesh-in, j/n); `None`: the left half's table.
    pub stiffness_right: Option<Vec<f64>>,
    /// The right half's impact pulse (phase 0 at its own mesh-in); `None`: the left's.
    pub impact_right: Option<ImpactPulse>,
    /// Phase of the right half's mesh-in relative to the left's, in mesh periods
    /// in [0, 1) (the LTCA's `stiffness.stagger`), when the other stages' right-half
    /// data are used; it becomes the model's stagger.
    pub stagger: Option<f64>,
}

/// The dynamics sections of a case, read and checked key by key.
#[derive(Debug, Clone)]
pub struct DynamicsCase {
    pub kind: Kind,
    pub model: ModelRaw,
    pub run: RunSettings,
    pub steady_state_tolerance: f64,
    pub lumped: Option<LumpedRaw>,
    pub bearings: BearingsRaw,
    pub damping: DampingRaw,
    pub mesh: MeshRaw,
    pub stiffness: StiffnessSource,
    /// True if `[mesh] impact = "impact"`.
    pub impact_from_stage: bool,
    /// Directory of the case file, for relative CSV paths.
    pub base_dir: std::path::PathBuf,
}

fn count(key: &str, v: Option<f64>, default: u32, lo: i64, hi: i64) -> Result<u32> {
    match v {
        None => Ok(default),
        Some(x) => Ok(check(key, x).integer_in(lo, hi)? as u32),
    }
}

/// Read the dynamics sections of a case. `file` names the source (a path: CSV
/// files are read relative to it).
pub fn read(text: &str, file: &str) -> Result<DynamicsCase> {
    read_doc(&Doc::parse(text, file)?)
}

/// [`read`] of a parsed case (`doc.file()` locates relative CSV paths).
pub fn read_doc(doc: &Doc) -> Result<DynamicsCase> {
    let file = doc.file();
    let v: View = doc.view()?;
    let model = v.model.unwrap_or_default();
    let kind = match model.kind.as_deref() {
        None | Some("12dof") => Kind::TwelveDof,
        Some("6dof") => Kind::SixDof,
        Some("torsional") => Kind::Torsional,
        Some(other) => {
            return Err(Error::input(
                "model.kind",
                format!("\"{other}\""),
                "must be one of \"12dof\", \"6dof\", \"torsional\", \"multibody\"",
            ))
        }
    };
    if let Some(s) = model.stagger_fraction {
        check("model.stagger_fraction", s).in_closed_open(0.0, 1.0)?;
    }
    if let Some(f) = model.friction_coefficient {
        check("model.friction_coefficient", f).in_closed(0.0, 1.0)?;
    }
    if let Some(e) = model.te_amplitude_um {
        check("model.te_amplitude_um", e).in_closed(0.0, 1000.0)?;
    }
    let r = v.run.unwrap_or_default();
    let samples_per_period = count(
        "run.samples_per_period",
        r.samples_per_period,
        100,
        1,
        100_000,
    )?;
    let method = match r.method.as_deref() {
        None | Some("dp54") | Some("bdf") => {
            let rtol = check("run.rtol", r.rtol.unwrap_or(1e-6)).in_open(0.0, 1.0)?;
            let atol = match (&r.atol, r.atol_m) {
                (Some(_), Some(_)) => {
                    return Err(Error::input(
                        "run.atol",
                        "<both>",
                        "give run.atol (per state) or run.atol_m, not both",
                    ))
                }
                (Some(a), None) => {
                    for (i, x) in a.iter().enumerate() {
                        check(&format!("run.atol[{i}]"), *x).positive()?;
                    }
                    Atol::PerState(a.clone())
                }
                (None, Some(s)) => Atol::Scale(check("run.atol_m", s).positive()?),
                (None, None) => Atol::Scale(1e-12),
            };
            if r.method.as_deref() == Some("bdf") {
                Method::Bdf { rtol, atol }
            } else {
                Method::Dp54 { rtol, atol }
            }
        }
        Some("rk4") => Method::Rk4 {
            steps_per_period: count(
                "run.steps_per_period",
                r.steps_per_period,
                200,
                1,
                10_000_000,
            )?,
        },
        Some(other) => {
            return Err(Error::input(
                "run.method",
                format!("\"{other}\""),
                "must be \"rk4\", \"dp54\" or \"bdf\"",
            ))
        }
    };
    let run = RunSettings {
        discard_cycles: count("run.discard_cycles", r.discard_cycles, 100, 0, 10_000_000)?,
        keep_cycles: count("run.keep_cycles", r.keep_cycles, 200, 1, 10_000_000)?,
        samples_per_period,
        method,
        locate_switching: r.locate_switching.unwrap_or(false),
    };
    run.validate()?;
    let steady_state_tolerance = check(
        "run.steady_state_tolerance",
        r.steady_state_tolerance.unwrap_or(1e-3),
    )
    .positive()?;
    let mesh = v.mesh.unwrap_or_default();
    let stiffness = if v.lumped.is_some() {
        if mesh.stiffness.is_some() {
            return Err(Error::input(
                "mesh.stiffness",
                format!("\"{}\"", mesh.stiffness.clone().unwrap_or_default()),
                "cannot be combined with [lumped], whose k_table is the stiffness",
            ));
        }
        StiffnessSource::Lumped
    } else {
        match mesh.stiffness.as_deref() {
            None | Some("contact_ratio") => StiffnessSource::ContactRatio,
            Some("constant") => StiffnessSource::Constant,
            Some("ltca") => StiffnessSource::Ltca,
            Some("table") => {
                let p = mesh.table_phase.clone().ok_or_else(|| {
                    Error::input("mesh.table_phase", "<missing>", "mesh.stiffness = \"table\" needs table_phase and table_stiffness_n_per_m")
                })?;
                let k = mesh.table_stiffness_n_per_m.clone().ok_or_else(|| {
                    Error::input("mesh.table_stiffness_n_per_m", "<missing>", "mesh.stiffness = \"table\" needs table_phase and table_stiffness_n_per_m")
                })?;
                StiffnessSource::Table(p, k)
            }
            Some("csv") => StiffnessSource::Csv(mesh.table_csv.clone().ok_or_else(|| {
                Error::input("mesh.table_csv", "<missing>", "mesh.stiffness = \"csv\" needs table_csv = \"file.csv\"")
            })?),
            Some("fourier") => StiffnessSource::Fourier(
                mesh.fourier_cos.clone().unwrap_or_default(),
                mesh.fourier_sin.clone().unwrap_or_default(),
            ),
            Some(other) => {
                return Err(Error::input(
                    "mesh.stiffness",
                    format!("\"{other}\""),
                    "must be one of \"contact_ratio\", \"constant\", \"table\", \"csv\", \"fourier\", \"ltca\"",
                ))
            }
        }
    };
    let impact_from_stage = match mesh.impact.as_deref() {
        None | Some("half_sine") | Some("none") => false,
        Some("impact") => true,
        Some(other) => {
            return Err(Error::input(
                "mesh.impact",
                format!("\"{other}\""),
                "must be \"half_sine\", \"none\" or \"impact\"",
            ))
        }
    };
    if v.lumped.is_some() && mesh.impact.is_some() {
        return Err(Error::input(
            "mesh.impact",
            "<given>",
            "cannot be combined with [lumped], whose Fs_peak_N and Fs_width_s give the impact",
        ));
    }
    let base_dir = std::path::Path::new(file)
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_default();
    Ok(DynamicsCase {
        kind,
        model,
        run,
        steady_state_tolerance,
        lumped: v.lumped,
        bearings: v.bearings.unwrap_or_default(),
        damping: v.damping.unwrap_or_default(),
        mesh,
        stiffness,
        impact_from_stage,
        base_dir,
    })
}

impl DynamicsCase {
    /// The 12-DOF parameters: from `[lumped]`, or from the geometry `pair` with
    /// `[bearings]`, `[damping]`, `[mesh]` and the other stages' data `ext`.
    pub fn params12(
        &self,
        pair: Option<&herringbone_geometry::GearPair>,
        ext: &External,
    ) -> Result<Params12> {
        let mut p = match &self.lumped {
            Some(l) => lumped_params(l)?,
            None => {
                let pair = pair.ok_or_else(|| {
                    Error::input("lumped", "<missing>", "the case needs either [lumped] or the gear geometry ([pair], [pinion], [gear], [operating])")
                })?;
                self.geometry_params(pair, ext)?
            }
        };
        let floating = self.model.floating_pinion.unwrap_or(true);
        if !floating {
            p.k_pz = check(
                "bearings.pinion_axial_n_per_m",
                self.bearings.pinion_axial_n_per_m.unwrap_or(1e9),
            )
            .positive()?;
            let zeta = self.damping.ratio.unwrap_or(0.1);
            p.c_pz = 2.0 * zeta * (p.k_pz * p.m_p).sqrt();
        } else if self.bearings.pinion_axial_n_per_m.is_some() {
            return Err(Error::input(
                "bearings.pinion_axial_n_per_m",
                herringbone_core::input::fmt_num(self.bearings.pinion_axial_n_per_m.unwrap_or(0.0)),
                "applies only with model.floating_pinion = false",
            ));
        }
        p.stagger = match (self.model.stagger_fraction, ext.stagger) {
            (Some(s), Some(e)) if (s - e).abs() > 1e-12 => {
                return Err(Error::input(
                    "model.stagger_fraction",
                    herringbone_core::input::fmt_num(s),
                    format!(
                        "differs from the stagger {} (mesh periods) of the LTCA/impact stages' right half (stiffness.stagger); give the stagger once, in [stiffness]",
                        herringbone_core::input::fmt_num(e)
                    ),
                ))
            }
            (Some(s), _) => s,
            (None, Some(e)) => e,
            (None, None) => 0.0,
        };
        p.validate("lumped")?;
        Ok(p)
    }

    fn geometry_params(
        &self,
        g: &herringbone_geometry::GearPair,
        ext: &External,
    ) -> Result<Params12> {
        let b = &self.bearings;
        let d = &self.damping;
        let m = &self.mesh;
        let zeta = check("damping.ratio", d.ratio.unwrap_or(0.1)).in_closed(0.0, 10.0)?;
        let zeta_m =
            check("damping.mesh_ratio", d.mesh_ratio.unwrap_or(zeta)).in_closed(0.0, 10.0)?;
        if d.rayleigh_alpha_per_s.is_some() || d.rayleigh_beta_s.is_some() {
            if self.kind == Kind::TwelveDof {
                return Err(Error::input(
                    "damping.rayleigh_alpha_per_s",
                    "<given>",
                    "Rayleigh damping applies to model.kind = \"6dof\" (paper 001); the 12-DOF model takes damping.ratio",
                ));
            }
        }
        let k_mean = check(
            "mesh.mean_stiffness_n_per_m",
            m.mean_stiffness_n_per_m.unwrap_or(1.5e9),
        )
        .positive()?;
        let fluct =
            check("mesh.fluctuation", m.fluctuation.unwrap_or(0.1)).in_closed_open(0.0, 1.0)?;
        let n_tab = count("mesh.table_samples", m.table_samples, 256, 8, 65536)? as usize;
        let beta = g.helix_angle;
        let rbp = g.pinion.base_radius;
        let rbg = g.gear.base_radius;
        // Per half: half of each gear's mass and inertia (the halves are alike).
        let m_p = 0.5 * g.pinion.mass;
        let m_g = 0.5 * g.gear.mass;
        let i_p = 0.5 * g.pinion.polar_inertia;
        let i_g = 0.5 * g.gear.polar_inertia;
        let t_g = 0.5 * g.operating.load_torque;
        let t_p = t_g * rbp / rbg;
        let f_m = g.mesh_frequency_hz();
        let k_table = match &self.stiffness {
            StiffnessSource::Lumped => unreachable!("lumped handled by params12"),
            StiffnessSource::ContactRatio => excitation::stiffness_from_contact_ratios(
                g.transverse_contact_ratio(),
                g.overlap_ratio(),
                k_mean,
                fluct,
                n_tab,
            ),
            StiffnessSource::Constant => vec![k_mean; n_tab],
            StiffnessSource::Fourier(c, s) => {
                excitation::stiffness_from_fourier(k_mean, c, s, n_tab)
            }
            StiffnessSource::Table(ph, k) => {
                excitation::resample_periodic(ph, k, n_tab, "mesh.table")?
            }
            StiffnessSource::Csv(path) => {
                let (ph, k) = read_stiffness_csv(
                    &self.base_dir.join(path),
                    g.pinion.teeth,
                    "mesh.table_csv",
                )?;
                excitation::resample_periodic(&ph, &k, n_tab, "mesh.table_csv")?
            }
            StiffnessSource::Ltca => ext.stiffness.clone().ok_or_else(|| {
                Error::input(
                    "mesh.stiffness",
                    "\"ltca\"",
                    "the LTCA stiffness table was not supplied (run through the CLI)",
                )
            })?,
        };
        let k_table_right = self.right_table(g, ext, k_mean, n_tab)?;
        let k0 = k_table.iter().sum::<f64>() / k_table.len() as f64;
        let kbr =
            |key: &str, v: Option<f64>, dflt: f64| check(key, v.unwrap_or(dflt)).non_negative();
        let k_py = kbr(
            "bearings.pinion_radial_n_per_m",
            b.pinion_radial_n_per_m,
            1e9,
        )?;
        let k_gy = kbr("bearings.gear_radial_n_per_m", b.gear_radial_n_per_m, 1e9)?;
        let k_gz = kbr("bearings.gear_axial_n_per_m", b.gear_axial_n_per_m, 1e9)?;
        let k_pz12 = kbr(
            "bearings.pinion_axial_coupling_n_per_m",
            b.pinion_axial_coupling_n_per_m,
            5e8,
        )?;
        let k_gz12 = kbr(
            "bearings.gear_axial_coupling_n_per_m",
            b.gear_axial_coupling_n_per_m,
            5e8,
        )?;
        let frac = check(
            "bearings.torsional_support_fraction",
            b.torsional_support_fraction.unwrap_or(0.01),
        )
        .non_negative()?;
        let k_pt = match b.pinion_torsional_n_m_per_rad {
            Some(v) => check("bearings.pinion_torsional_n_m_per_rad", v).non_negative()?,
            None => frac * k0 * rbp * rbp,
        };
        let k_gt = match b.gear_torsional_n_m_per_rad {
            Some(v) => check("bearings.gear_torsional_n_m_per_rad", v).non_negative()?,
            None => frac * k0 * rbg * rbg,
        };
        let c = |k: f64, mass: f64| 2.0 * zeta * (k * mass).sqrt();
        let m_e = i_p * i_g / (i_p * rbg * rbg + i_g * rbp * rbp);
        let impact = if self.impact_from_stage {
            ext.impact.clone().ok_or_else(|| {
                Error::input(
                    "mesh.impact",
                    "\"impact\"",
                    "the impact stage's pulse was not supplied (run through the CLI)",
                )
            })?
        } else if m.impact.as_deref() == Some("none") {
            ImpactPulse::None
        } else {
            ImpactPulse::HalfSine {
                peak_n: check("mesh.impact_peak_n", m.impact_peak_n.unwrap_or(6000.0))
                    .non_negative()?,
                width_fraction: check(
                    "mesh.impact_width_fraction",
                    m.impact_width_fraction.unwrap_or(0.1),
                )
                .in_open(0.0, 1.0)?,
            }
        };
        Ok(Params12 {
            m_p,
            I_p: i_p,
            m_g,
            I_g: i_g,
            R_p: rbp,
            R_g: rbg,
            beta_1_rad: beta,
            half_backlash_m: 0.5 * g.normal_backlash,
            T_p: t_p,
            T_g: t_g,
            k_py,
            c_py: c(k_py, m_p),
            k_pz12,
            c_pz12: c(k_pz12, 0.5 * m_p),
            k_pt,
            c_pt: c(k_pt, i_p),
            k_gy,
            c_gy: c(k_gy, m_g),
            k_gz,
            c_gz: c(k_gz, m_g),
            k_gz12,
            c_gz12: c(k_gz12, 0.5 * m_g),
            k_gt,
            c_gt: c(k_gt, i_g),
            c_m: 2.0 * zeta_m * (k0 * m_e).sqrt(),
            mesh_period_s: 1.0 / f_m,
            k_table,
            impact,
            k_pz: 0.0,
            c_pz: 0.0,
            stagger: 0.0,
            k_table_right,
            impact_right: if self.impact_from_stage {
                ext.impact_right.clone()
            } else {
                None
            },
        })
    }

    /// The right half's own stiffness table (empty: the left's), from the
    /// `[mesh]` `*_right` keys or the LTCA's right half.
    fn right_table(
        &self,
        g: &herringbone_geometry::GearPair,
        ext: &External,
        k_mean: f64,
        n_tab: usize,
    ) -> Result<Vec<f64>> {
        let m = &self.mesh;
        let fourier_right = m.fourier_cos_right.is_some() || m.fourier_sin_right.is_some();
        let wrong = |key: &str, needs: &str| {
            Err(Error::input(
                format!("mesh.{key}"),
                "<given>",
                format!("applies only with mesh.stiffness = \"{needs}\""),
            ))
        };
        match &self.stiffness {
            StiffnessSource::Csv(_) if fourier_right => wrong("fourier_cos_right", "fourier"),
            StiffnessSource::Csv(_) => match &m.table_csv_right {
                Some(path) => {
                    let (ph, k) = read_stiffness_csv(
                        &self.base_dir.join(path),
                        g.pinion.teeth,
                        "mesh.table_csv_right",
                    )?;
                    excitation::resample_periodic(&ph, &k, n_tab, "mesh.table_csv_right")
                }
                None => Ok(Vec::new()),
            },
            StiffnessSource::Fourier(..) if m.table_csv_right.is_some() => {
                wrong("table_csv_right", "csv")
            }
            StiffnessSource::Fourier(..) if fourier_right => {
                Ok(excitation::stiffness_from_fourier(
                    k_mean,
                    m.fourier_cos_right.as_deref().unwrap_or(&[]),
                    m.fourier_sin_right.as_deref().unwrap_or(&[]),
                    n_tab,
                ))
            }
            _ if m.table_csv_right.is_some() => wrong("table_csv_right", "csv"),
            _ if fourier_right => wrong("fourier_cos_right", "fourier"),
            StiffnessSource::Ltca => Ok(ext.stiffness_right.clone().unwrap_or_default()),
            _ => Ok(Vec::new()),
        }
    }
}

/// `[lumped]` → parameters, with the consistency checks of the redundant keys.
pub fn lumped_params(l: &LumpedRaw) -> Result<Params12> {
    if let Some(n) = l.k_table_n {
        let n = check("lumped.k_table_n", n).integer_in(2, 1 << 20)?;
        if n as usize != l.k_table.len() {
            return Err(Error::input(
                "lumped.k_table_n",
                n,
                format!(
                    "must equal the length of lumped.k_table ({})",
                    l.k_table.len()
                ),
            ));
        }
    }
    let mean = l.k_table.iter().sum::<f64>() / l.k_table.len().max(1) as f64;
    if let Some(km) = l.k_table_mean {
        if (km - mean).abs() > 1e-9 * mean.abs() {
            return Err(Error::input(
                "lumped.k_table_mean",
                herringbone_core::input::fmt_num(km),
                format!("must equal the mean of lumped.k_table ({mean:.10e})"),
            ));
        }
    }
    let tm = check("lumped.mesh_period_s", l.mesh_period_s).positive()?;
    let wfrac = check("lumped.Fs_width_s", l.Fs_width_s).positive()? / tm;
    if wfrac >= 1.0 {
        return Err(Error::input(
            "lumped.Fs_width_s",
            l.Fs_width_s,
            format!("must be shorter than the mesh period {tm} s"),
        ));
    }
    let peak = check("lumped.Fs_peak_N", l.Fs_peak_N).non_negative()?;
    Ok(Params12 {
        m_p: l.m_p,
        I_p: l.I_p,
        m_g: l.m_g,
        I_g: l.I_g,
        R_p: l.R_p,
        R_g: l.R_g,
        beta_1_rad: l.beta_1_rad,
        half_backlash_m: l.half_backlash_m,
        T_p: l.T_p,
        T_g: l.T_g,
        k_py: l.k_py,
        c_py: l.c_py,
        k_pz12: l.k_pz12,
        c_pz12: l.c_pz12,
        k_pt: l.k_pt,
        c_pt: l.c_pt,
        k_gy: l.k_gy,
        c_gy: l.c_gy,
        k_gz: l.k_gz,
        c_gz: l.c_gz,
        k_gz12: l.k_gz12,
        c_gz12: l.c_gz12,
        k_gt: l.k_gt,
        c_gt: l.c_gt,
        c_m: l.c_m,
        mesh_period_s: tm,
        k_table: l.k_table.clone(),
        impact: if peak == 0.0 {
            ImpactPulse::None
        } else {
            ImpactPulse::HalfSine {
                peak_n: peak,
                width_fraction: wfrac,
            }
        },
        k_pz: 0.0,
        c_pz: 0.0,
        stagger: 0.0,
        k_table_right: Vec::new(),
        impact_right: None,
    })
}

/// Read a stiffness CSV: header row, columns `phase` (0..1) or `angle_deg`
/// (pinion rotation; one mesh period is 360/z_p deg) and `stiffness_n_per_m`.
/// `key` names the case key in errors.
pub fn read_stiffness_csv(
    path: &std::path::Path,
    z_p: u32,
    key: &str,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let header = lines
        .next()
        .ok_or_else(|| Error::input(key, path.display(), "is empty"))?;
    let cols: Vec<String> = header.split(',').map(|c| c.trim().to_lowercase()).collect();
    let ix = cols
        .iter()
        .position(|c| c == "phase" || c == "angle_deg")
        .ok_or_else(|| {
            Error::input(
                key,
                path.display(),
                format!(
                    "needs a column `phase` or `angle_deg`; found {}",
                    cols.join(", ")
                ),
            )
        })?;
    let angle = cols[ix] == "angle_deg";
    let ik = cols
        .iter()
        .position(|c| c == "stiffness_n_per_m")
        .ok_or_else(|| {
            Error::input(
                key,
                path.display(),
                format!(
                    "needs a column `stiffness_n_per_m`; found {}",
                    cols.join(", ")
                ),
            )
        })?;
    let period_deg = 360.0 / z_p as f64;
    let (mut ph, mut k) = (Vec::new(), Vec::new());
    for (lineno, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').map(|s| s.trim()).collect();
        let get = |i: usize| -> Result<f64> {
            f.get(i)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Error::input(
                        format!("{key}:{}", lineno + 2),
                        l,
                        "every row needs finite numbers in the phase/angle and stiffness columns",
                    )
                })
        };
        let x = get(ix)?;
        let x = if angle {
            (x / period_deg).rem_euclid(1.0)
        } else {
            x
        };
        ph.push(x);
        k.push(get(ik)?);
    }
    // Angles wrapped into one period may come out of order: sort by phase.
    let mut idx: Vec<usize> = (0..ph.len()).collect();
    idx.sort_by(|&a, &b| ph[a].total_cmp(&ph[b]));
    Ok((
        idx.iter().map(|&i| ph[i]).collect(),
        idx.iter().map(|&i| k[i]).collect(),
    ))
}
