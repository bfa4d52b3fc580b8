//! Case-file sections `[[shaft]]`, `[housing]`, `[response]` and their
//! validation into model types ([`StructureCase`]). Lengths in mm in the file,
//! SI inside; paths are resolved against the case file's directory.
//!
//! Validation reads no mesh and runs no gmsh: the mesh is loaded (or meshed) by
//! the analysis ([`crate::study`]).

use crate::beam::{Bearing, Disk, Segment, Shaft};
use crate::housing::Coupling;
use crate::response::Damping;
use crate::tet::Material;
use herringbone_core::{check, Collect, Doc, Error, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawSegment {
    pub length_mm: f64,
    pub outer_diameter_mm: f64,
    pub inner_diameter_mm: Option<f64>,
    pub elements: Option<i64>,
    pub youngs_modulus_gpa: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub density_kg_m3: Option<f64>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawDisk {
    pub name: String,
    pub position_mm: f64,
    pub mass_kg: f64,
    pub polar_inertia_kg_m2: f64,
    pub diametral_inertia_kg_m2: f64,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawBearing {
    pub name: String,
    pub position_mm: f64,
    pub radial_stiffness_n_per_m: f64,
    pub axial_stiffness_n_per_m: Option<f64>,
    pub tilt_stiffness_nm_per_rad: Option<f64>,
    pub torsional_stiffness_nm_per_rad: Option<f64>,
    pub radial_damping_n_s_per_m: Option<f64>,
    pub axial_damping_n_s_per_m: Option<f64>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawShaft {
    pub name: String,
    pub youngs_modulus_gpa: f64,
    pub poisson_ratio: f64,
    pub density_kg_m3: f64,
    pub modes: Option<i64>,
    pub elements_per_segment: Option<i64>,
    pub segments: Vec<RawSegment>,
    #[serde(default)]
    pub disks: Vec<RawDisk>,
    #[serde(default)]
    pub bearings: Vec<RawBearing>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawHousing {
    pub mesh: Option<String>,
    pub geo: Option<String>,
    pub mesh_size_mm: Option<f64>,
    pub element_order: Option<i64>,
    pub length_unit: Option<String>,
    pub youngs_modulus_gpa: f64,
    pub poisson_ratio: f64,
    pub density_kg_m3: f64,
    #[serde(default)]
    pub clamped: Vec<String>,
    pub bearings: Option<Vec<String>>,
    pub coupling: Option<String>,
    pub modes: Option<i64>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawPoint {
    pub name: String,
    pub x_mm: Option<f64>,
    pub y_mm: Option<f64>,
    pub z_mm: Option<f64>,
    pub group: Option<String>,
}

#[derive(Deserialize, Debug, Clone, Default)]
#[serde(deny_unknown_fields)]
pub struct RawResponse {
    pub forces_csv: Option<String>,
    pub damping_ratio: Option<f64>,
    pub damping_ratios: Option<Vec<f64>>,
    pub rayleigh_alpha: Option<f64>,
    pub rayleigh_beta: Option<f64>,
    pub t_start_s: Option<f64>,
    pub t_end_s: Option<f64>,
    #[serde(default)]
    pub points: Vec<RawPoint>,
    #[serde(default)]
    pub stress_times_s: Vec<f64>,
    pub mesh_frequency_hz: Option<f64>,
    pub harmonics: Option<i64>,
    pub hot_spots: Option<i64>,
    pub residual_flexibility: Option<bool>,
    // Shaft forced response (cases with [[shaft]] and no [housing]).
    pub shaft: Option<String>,
    pub force_at: Option<String>,
    pub force_direction: Option<Vec<f64>>,
    pub force_columns: Option<Vec<String>>,
    pub harmonic_force_n: Option<f64>,
}

/// This stage's view of a case file.
#[derive(Deserialize, Debug, Clone, Default)]
pub struct View {
    pub shaft: Option<Vec<RawShaft>>,
    pub housing: Option<RawHousing>,
    pub response: Option<RawResponse>,
}

/// The structure sections of a case, validated (SI units, resolved paths).
#[derive(Debug, Clone)]
pub struct StructureCase {
    /// `[[shaft]]`, in file order.
    pub shafts: Vec<ShaftCase>,
    /// `[housing]`.
    pub housing: Option<HousingCase>,
    /// `[response]` (its defaults when the section is absent).
    pub response: ResponseCase,
}

impl StructureCase {
    /// Validate `[[shaft]]`, `[housing]` and `[response]` of a parsed case. The
    /// three sections are checked independently and their errors reported
    /// together; relative paths are resolved against `doc.file()`'s directory.
    ///
    /// ```
    /// use herringbone_core::Doc;
    /// use herringbone_structure::config::StructureCase;
    /// let text = "[[shaft]]\nname = \"s\"\nyoungs_modulus_gpa = 210.0\npoisson_ratio = 0.3\n\
    ///             density_kg_m3 = 7850.0\nsegments = [{ length_mm = 500.0, outer_diameter_mm = 40.0 }]\n";
    /// let case = StructureCase::from_doc(&Doc::parse(text, "case.toml").unwrap()).unwrap();
    /// assert_eq!(case.shafts.len(), 1);
    /// assert!((case.shafts[0].shaft.length() - 0.5).abs() < 1e-12);
    /// assert!(case.has_structure() && case.housing.is_none());
    /// ```
    pub fn from_doc(doc: &Doc) -> Result<StructureCase> {
        let view: View = doc.view()?;
        let mut c = Collect::new();
        let shafts = c.take(shafts(view.shaft.as_deref().unwrap_or(&[])));
        let housing = match &view.housing {
            Some(h) => c.take(housing(h, doc.file())).map(Some),
            None => Some(None),
        };
        let response = c.take(response(
            &view.response.clone().unwrap_or_default(),
            doc.file(),
        ));
        match (shafts, housing, response) {
            (Some(shafts), Some(housing), Some(response)) => c.finish(StructureCase {
                shafts,
                housing,
                response,
            }),
            _ => c.finish(()).and_then(|()| {
                Err(Error::input(
                    "<case>",
                    "<invalid>",
                    "the structure sections did not validate (internal: no error was recorded)",
                ))
            }),
        }
    }

    /// True if the case has `[[shaft]]` or `[housing]` (a structure `modal`).
    pub fn has_structure(&self) -> bool {
        !self.shafts.is_empty() || self.housing.is_some()
    }
}

/// A validated shaft with its mode count.
#[derive(Debug, Clone)]
pub struct ShaftCase {
    pub shaft: Shaft,
    pub modes: usize,
}

/// Limits on the shaft values (docs/config.md, "Limits on input size and
/// scale"): within them the beam model's stiffness and mass terms stay far
/// from overflow and underflow, so K − σM factors with the default shift. At
/// 1e-300 or 1e20 (the census of docs/reliability.md) the element matrices
/// under- or overflowed and the factor failed ("not positive definite").
/// Young's modulus and density as `[material]` (polymer to beyond carbide;
/// foam to osmium ×5).
const E_GPA: (f64, f64) = (1.0, 1e4);
const RHO: (f64, f64) = (100.0, 1e5);
/// Segment lengths and diameters (mm): 0.1 mm to 100 m.
const SIZE_MM: (f64, f64) = (0.1, 1e5);
/// Disk mass (kg) and inertias (kg m²): 1000 t, 1e6 kg m².
const MASS_KG: f64 = 1e6;
const INERTIA_KG_M2: f64 = 1e6;
/// Bearing stiffnesses (N/m, N m/rad): a rigid support is 1e12 in the
/// examples; 1e15 leaves three orders above it.
const SPRING: f64 = 1e15;
/// Bearing damping (N s/m).
const DAMPER: f64 = 1e12;

pub fn shafts(raw: &[RawShaft]) -> Result<Vec<ShaftCase>> {
    let mut out = Vec::new();
    for (si, s) in raw.iter().enumerate() {
        let k = |key: &str| format!("shaft[{si}].{key}");
        let e = check(&k("youngs_modulus_gpa"), s.youngs_modulus_gpa)
            .in_closed(E_GPA.0, E_GPA.1)?
            * 1e9;
        let nu = check(&k("poisson_ratio"), s.poisson_ratio).in_open(-1.0, 0.5)?;
        let rho = check(&k("density_kg_m3"), s.density_kg_m3).in_closed(RHO.0, RHO.1)?;
        let modes = check(&k("modes"), s.modes.unwrap_or(10) as f64).integer_in(1, 200)? as usize;
        let nel = check(
            &k("elements_per_segment"),
            s.elements_per_segment.unwrap_or(4) as f64,
        )
        .integer_in(1, 1000)? as usize;
        if s.segments.is_empty() {
            return Err(Error::input(k("segments"), "[]", "at least one segment"));
        }
        let mut segments = Vec::new();
        for (j, g) in s.segments.iter().enumerate() {
            let kk = |key: &str| format!("shaft[{si}].segments[{j}].{key}");
            let l = check(&kk("length_mm"), g.length_mm).in_closed(SIZE_MM.0, SIZE_MM.1)? * 1e-3;
            let d = check(&kk("outer_diameter_mm"), g.outer_diameter_mm)
                .in_closed(SIZE_MM.0, SIZE_MM.1)?
                * 1e-3;
            let di = check(&kk("inner_diameter_mm"), g.inner_diameter_mm.unwrap_or(0.0))
                .in_closed_open(0.0, d * 1e3)?
                * 1e-3;
            segments.push(Segment {
                length: l,
                outer_diameter: d,
                inner_diameter: di,
                youngs_modulus: g
                    .youngs_modulus_gpa
                    .map(|v| check(&kk("youngs_modulus_gpa"), v).in_closed(E_GPA.0, E_GPA.1))
                    .transpose()?
                    .map(|v| v * 1e9)
                    .unwrap_or(e),
                poisson_ratio: g
                    .poisson_ratio
                    .map(|v| check(&kk("poisson_ratio"), v).in_open(-1.0, 0.5))
                    .transpose()?
                    .unwrap_or(nu),
                density: g
                    .density_kg_m3
                    .map(|v| check(&kk("density_kg_m3"), v).in_closed(RHO.0, RHO.1))
                    .transpose()?
                    .unwrap_or(rho),
                elements: match g.elements {
                    Some(n) => check(&kk("elements"), n as f64).integer_in(1, 1000)? as usize,
                    None => nel,
                },
            });
        }
        let length: f64 = segments.iter().map(|s| s.length).sum();
        let mut disks = Vec::new();
        for (j, d) in s.disks.iter().enumerate() {
            let kk = |key: &str| format!("shaft[{si}].disks[{j}].{key}");
            disks.push(Disk {
                name: d.name.clone(),
                position: check(&kk("position_mm"), d.position_mm).in_closed(0.0, length * 1e3)?
                    * 1e-3,
                mass: check(&kk("mass_kg"), d.mass_kg).in_closed(0.0, MASS_KG)?,
                polar_inertia: check(&kk("polar_inertia_kg_m2"), d.polar_inertia_kg_m2)
                    .in_closed(0.0, INERTIA_KG_M2)?,
                diametral_inertia: check(&kk("diametral_inertia_kg_m2"), d.diametral_inertia_kg_m2)
                    .in_closed(0.0, INERTIA_KG_M2)?,
            });
        }
        let mut bearings = Vec::new();
        for (j, b) in s.bearings.iter().enumerate() {
            let kk = |key: &str| format!("shaft[{si}].bearings[{j}].{key}");
            let kr = check(&kk("radial_stiffness_n_per_m"), b.radial_stiffness_n_per_m)
                .in_closed(0.0, SPRING)?;
            let ka = check(
                &kk("axial_stiffness_n_per_m"),
                b.axial_stiffness_n_per_m.unwrap_or(0.0),
            )
            .in_closed(0.0, SPRING)?;
            let cr = check(
                &kk("radial_damping_n_s_per_m"),
                b.radial_damping_n_s_per_m.unwrap_or(0.0),
            )
            .in_closed(0.0, DAMPER)?;
            let ca = check(
                &kk("axial_damping_n_s_per_m"),
                b.axial_damping_n_s_per_m.unwrap_or(0.0),
            )
            .in_closed(0.0, DAMPER)?;
            bearings.push(Bearing {
                name: b.name.clone(),
                position: check(&kk("position_mm"), b.position_mm).in_closed(0.0, length * 1e3)?
                    * 1e-3,
                stiffness: [kr, kr, ka],
                tilt_stiffness: check(
                    &kk("tilt_stiffness_nm_per_rad"),
                    b.tilt_stiffness_nm_per_rad.unwrap_or(0.0),
                )
                .in_closed(0.0, SPRING)?,
                torsional_stiffness: check(
                    &kk("torsional_stiffness_nm_per_rad"),
                    b.torsional_stiffness_nm_per_rad.unwrap_or(0.0),
                )
                .in_closed(0.0, SPRING)?,
                damping: [cr, cr, ca],
            });
        }
        out.push(ShaftCase {
            shaft: Shaft {
                name: s.name.clone(),
                segments,
                disks,
                bearings,
            },
            modes,
        });
    }
    Ok(out)
}

/// Where the housing mesh comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshSource {
    Msh(PathBuf),
    Geo {
        path: PathBuf,
        size_mm: Option<f64>,
        order: i64,
    },
}

/// The validated `[housing]`.
#[derive(Debug, Clone)]
pub struct HousingCase {
    pub source: MeshSource,
    pub unit_scale: f64,
    pub material: Material,
    pub clamped: Vec<String>,
    pub bearings: Vec<(String, Coupling)>,
    pub modes: usize,
}

fn resolve(case_file: &str, p: &str) -> PathBuf {
    let pp = Path::new(p);
    if pp.is_absolute() {
        return pp.to_path_buf();
    }
    match Path::new(case_file).parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(pp),
        _ => pp.to_path_buf(),
    }
}

pub fn housing(raw: &RawHousing, case_file: &str) -> Result<HousingCase> {
    let source = match (&raw.mesh, &raw.geo) {
        (Some(m), None) => MeshSource::Msh(resolve(case_file, m)),
        (None, Some(g)) => MeshSource::Geo {
            path: resolve(case_file, g),
            size_mm: raw
                .mesh_size_mm
                .map(|v| check("housing.mesh_size_mm", v).positive())
                .transpose()?,
            order: check(
                "housing.element_order",
                raw.element_order.unwrap_or(2) as f64,
            )
            .integer_in(1, 2)?,
        },
        (Some(_), Some(_)) => {
            return Err(Error::input(
                "housing.geo",
                "given with housing.mesh",
                "exactly one of housing.mesh and housing.geo",
            ))
        }
        (None, None) => {
            return Err(Error::input(
                "housing.mesh",
                "<missing>",
                "a Gmsh .msh file (or housing.geo, meshed with gmsh)",
            ))
        }
    };
    let unit_scale = match raw.length_unit.as_deref().unwrap_or("mm") {
        "mm" => 1e-3,
        "m" => 1.0,
        other => {
            return Err(Error::input(
                "housing.length_unit",
                format!("\"{other}\""),
                "\"mm\" or \"m\"",
            ))
        }
    };
    let coupling = match raw.coupling.as_deref().unwrap_or("distributing") {
        "distributing" => Coupling::Distributing,
        "rigid" => Coupling::Rigid,
        other => {
            return Err(Error::input(
                "housing.coupling",
                format!("\"{other}\""),
                "\"distributing\" (RBE3-like) or \"rigid\" (RBE2-like)",
            ))
        }
    };
    let names = raw.bearings.clone().unwrap_or_else(|| {
        ["pinion_a", "pinion_b", "gear_a", "gear_b"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    });
    Ok(HousingCase {
        source,
        unit_scale,
        material: Material {
            youngs_modulus: check("housing.youngs_modulus_gpa", raw.youngs_modulus_gpa)
                .positive()?
                * 1e9,
            poisson_ratio: check("housing.poisson_ratio", raw.poisson_ratio).in_open(-1.0, 0.5)?,
            density: check("housing.density_kg_m3", raw.density_kg_m3).positive()?,
        },
        clamped: raw.clamped.clone(),
        bearings: names.into_iter().map(|n| (n, coupling)).collect(),
        modes: check("housing.modes", raw.modes.unwrap_or(20) as f64).integer_in(1, 500)? as usize,
    })
}

/// Mesh a .geo with gmsh into `out` (MSH 4.1 binary).
pub fn run_gmsh(geo: &Path, size_mm: Option<f64>, order: i64, out: &Path) -> Result<()> {
    let mut cmd = std::process::Command::new("gmsh");
    cmd.arg(geo)
        .arg("-3")
        .arg("-order")
        .arg(order.to_string())
        .arg("-format")
        .arg("msh41")
        .arg("-bin");
    if let Some(s) = size_mm {
        // examples/housing/housing.geo sets Mesh.CharacteristicLengthMax from
        // its parameter `lc`, which overrides -clmax: set both, so the size
        // applies to that .geo and to one without `lc`.
        cmd.arg("-setnumber")
            .arg("lc")
            .arg(format!("{s}"))
            .arg("-clmax")
            .arg(format!("{s}"));
    }
    cmd.arg("-o").arg(out);
    let output = gmsh_with_progress(cmd, order).map_err(|e| {
        Error::input("housing.geo", geo.display(), format!("gmsh could not be run ({e}); install gmsh (apt-get install gmsh) or give housing.mesh"))
    })?;
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        let last = err
            .lines()
            .rfind(|l| l.contains("Error"))
            .unwrap_or("")
            .to_string();
        return Err(Error::input(
            "housing.geo",
            geo.display(),
            format!("gmsh failed: {last}"),
        ));
    }
    Ok(())
}

/// Run Gmsh, ticking [`herringbone_core::progress::HOUSING_MESHING`] with the
/// steps its log reports done (`Done meshing 1D`, `2D`, `3D`, `Done optimizing`,
/// `Done meshing order 2`: 4 steps, 5 with second order), read from its stdout as
/// it runs; its stderr is collected beside.
fn gmsh_with_progress(
    mut cmd: std::process::Command,
    order: i64,
) -> std::io::Result<std::process::Output> {
    use std::io::{BufRead, Read};
    use std::process::Stdio;
    let stage = herringbone_core::progress::HOUSING_MESHING;
    let steps: u64 = if order >= 2 { 5 } else { 4 };
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()?;
    herringbone_core::progress::tick(stage, 0, steps);
    let mut err = child.stderr.take();
    let errors = std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(e) = err.as_mut() {
            let _ = e.read_to_end(&mut buf);
        }
        buf
    });
    let mut stdout = Vec::new();
    let mut done = 0;
    if let Some(out) = child.stdout.take() {
        for line in std::io::BufReader::new(out)
            .split(b'\n')
            .map_while(|l| l.ok())
        {
            let l = String::from_utf8_lossy(&line);
            if l.contains("Done meshing") || l.contains("Done optimizing") {
                done = (done + 1).min(steps);
                herringbone_core::progress::tick(stage, done, steps);
            }
            stdout.extend_from_slice(&line);
            stdout.push(b'\n');
        }
    }
    let status = child.wait()?;
    let stderr = errors.join().unwrap_or_default();
    herringbone_core::progress::tick(stage, steps, steps);
    Ok(std::process::Output {
        status,
        stdout,
        stderr,
    })
}

/// An output point of the housing response.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponsePoint {
    pub name: String,
    pub at: PointAt,
}

/// Where a response point is.
#[derive(Debug, Clone, PartialEq)]
pub enum PointAt {
    /// The mesh node nearest to this position (m).
    Nearest([f64; 3]),
    /// The reference point of this bearing group.
    Group(String),
}

/// The validated `[response]`.
#[derive(Debug, Clone)]
pub struct ResponseCase {
    pub forces_csv: Option<PathBuf>,
    pub damping: Damping,
    pub t_start: Option<f64>,
    pub t_end: Option<f64>,
    pub points: Vec<ResponsePoint>,
    pub stress_times: Vec<f64>,
    pub mesh_frequency_hz: Option<f64>,
    pub harmonics: usize,
    pub hot_spots: usize,
    pub residual_flexibility: bool,
    pub shaft: Option<ShaftLoad>,
}

/// Where and how a shaft is loaded: a force F(t)·e at a disk (or bearing) node.
#[derive(Debug, Clone)]
pub struct ShaftLoad {
    /// The [[shaft]] name (None: the only shaft).
    pub shaft: Option<String>,
    /// Disk or bearing name where the force acts.
    pub at: String,
    /// Force vector per unit of the series (x, y, z): F(t)·direction.
    pub direction: [f64; 3],
    /// CSV columns summed into F(t) (with forces_csv).
    pub columns: Vec<String>,
    /// Amplitude (N) of a harmonic force at mesh_frequency_hz (no CSV).
    pub harmonic_force: Option<f64>,
}

pub fn response(raw: &RawResponse, case_file: &str) -> Result<ResponseCase> {
    let damping = match (
        raw.damping_ratio,
        &raw.damping_ratios,
        raw.rayleigh_alpha,
        raw.rayleigh_beta,
    ) {
        (Some(z), None, None, None) => {
            Damping::Ratio(check("response.damping_ratio", z).in_closed_open(0.0, 1.0)?)
        }
        (None, Some(v), None, None) => {
            if v.is_empty() {
                return Err(Error::input(
                    "response.damping_ratios",
                    "[]",
                    "one ratio per mode, each in [0, 1)",
                ));
            }
            for (i, z) in v.iter().enumerate() {
                check(&format!("response.damping_ratios[{i}]"), *z).in_closed_open(0.0, 1.0)?;
            }
            Damping::PerMode(v.clone())
        }
        (None, None, a, b) if a.is_some() || b.is_some() => Damping::Rayleigh {
            alpha: check("response.rayleigh_alpha", a.unwrap_or(0.0)).non_negative()?,
            beta: check("response.rayleigh_beta", b.unwrap_or(0.0)).non_negative()?,
        },
        (None, None, None, None) => Damping::Ratio(0.02),
        _ => {
            return Err(Error::input(
                "response.damping_ratio",
                "given with another damping key",
                "one of damping_ratio, damping_ratios, or rayleigh_alpha/rayleigh_beta",
            ))
        }
    };
    let mut points = Vec::with_capacity(raw.points.len());
    for (i, p) in raw.points.iter().enumerate() {
        let at =
            match (p.x_mm, p.y_mm, p.z_mm, &p.group) {
                (Some(x), Some(y), Some(z), None) => PointAt::Nearest([x, y, z].map(|v| v * 1e-3)),
                (_, _, _, Some(g)) if p.x_mm.is_none() || p.y_mm.is_none() || p.z_mm.is_none() => {
                    PointAt::Group(g.clone())
                }
                _ => return Err(Error::input(
                    format!("response.points[{i}]"),
                    &p.name,
                    "either x_mm, y_mm, z_mm (nearest node) or group (a bearing reference point)",
                )),
            };
        points.push(ResponsePoint {
            name: p.name.clone(),
            at,
        });
    }
    if let (Some(a), Some(b)) = (raw.t_start_s, raw.t_end_s) {
        if b <= a {
            return Err(Error::input(
                "response.t_end_s",
                b,
                format!("must be greater than response.t_start_s = {a}"),
            ));
        }
    }
    let shaft_keys = raw.shaft.is_some()
        || raw.force_at.is_some()
        || raw.force_direction.is_some()
        || raw.force_columns.is_some()
        || raw.harmonic_force_n.is_some();
    let shaft = if shaft_keys {
        let at = raw.force_at.clone().ok_or_else(|| {
            Error::input(
                "response.force_at",
                "<missing>",
                "the name of the disk (or bearing) where the shaft force acts",
            )
        })?;
        let d = raw.force_direction.clone().unwrap_or(vec![0.0, 1.0, 0.0]);
        if d.len() != 3 || d.iter().any(|v| !v.is_finite()) {
            return Err(Error::input(
                "response.force_direction",
                format!("{d:?}"),
                "three finite components [x, y, z]",
            ));
        }
        let nrm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if !(nrm > 0.0) {
            return Err(Error::input(
                "response.force_direction",
                format!("{d:?}"),
                "a non-zero vector",
            ));
        }
        let columns = raw
            .force_columns
            .clone()
            .unwrap_or_else(|| vec!["mesh_force_1_n".into(), "mesh_force_2_n".into()]);
        if columns.is_empty() {
            return Err(Error::input(
                "response.force_columns",
                "[]",
                "at least one CSV column name",
            ));
        }
        let harmonic_force = raw
            .harmonic_force_n
            .map(|v| check("response.harmonic_force_n", v).positive())
            .transpose()?;
        if harmonic_force.is_some() && raw.mesh_frequency_hz.is_none() {
            return Err(Error::input(
                "response.mesh_frequency_hz",
                "<missing>",
                "the frequency (Hz) of response.harmonic_force_n",
            ));
        }
        if harmonic_force.is_some() && raw.forces_csv.is_some() {
            return Err(Error::input(
                "response.harmonic_force_n",
                "given with response.forces_csv",
                "one force input: a CSV time series or a harmonic amplitude",
            ));
        }
        Some(ShaftLoad {
            shaft: raw.shaft.clone(),
            at,
            direction: [d[0], d[1], d[2]],
            columns,
            harmonic_force,
        })
    } else {
        None
    };
    Ok(ResponseCase {
        residual_flexibility: raw.residual_flexibility.unwrap_or(false),
        shaft,
        forces_csv: raw.forces_csv.as_ref().map(|p| resolve(case_file, p)),
        damping,
        t_start: raw.t_start_s,
        t_end: raw.t_end_s,
        points,
        stress_times: raw.stress_times_s.clone(),
        mesh_frequency_hz: raw
            .mesh_frequency_hz
            .map(|v| check("response.mesh_frequency_hz", v).positive())
            .transpose()?,
        harmonics: check("response.harmonics", raw.harmonics.unwrap_or(3) as f64)
            .integer_in(1, 20)? as usize,
        hot_spots: check("response.hot_spots", raw.hot_spots.unwrap_or(5) as f64)
            .integer_in(1, 100)? as usize,
    })
}

/// Bearing force time series: `time_s`, then `<name>_fx_n, _fy_n, _fz_n`.
#[derive(Debug, Clone, PartialEq)]
pub struct Forces {
    pub time: Vec<f64>,
    /// per bearing: [fx, fy, fz] series
    pub series: Vec<[Vec<f64>; 3]>,
}

pub fn read_forces(path: &Path, bearings: &[String]) -> Result<Forces> {
    let names: Vec<String> = bearings
        .iter()
        .flat_map(|b| ["fx", "fy", "fz"].map(|ax| format!("{b}_{ax}_n")))
        .collect();
    let (time, cols) = read_columns(path, &names, "response.forces_csv")?;
    let mut it = cols.into_iter();
    let mut series = Vec::with_capacity(bearings.len());
    for _ in bearings {
        let (Some(x), Some(y), Some(z)) = (it.next(), it.next(), it.next()) else {
            unreachable!("three columns per bearing were read");
        };
        series.push([x, y, z]);
    }
    Ok(Forces { time, series })
}

/// The shaft force F(t): the sum of the named columns of a CSV with a
/// `time_s` column (a `herringbone simulate` time_series.csv by default).
pub fn read_shaft_force(path: &Path, columns: &[String]) -> Result<(Vec<f64>, Vec<f64>)> {
    let (time, cols) = read_columns(path, columns, "response.force_columns")?;
    let mut f = vec![0.0; time.len()];
    for c in &cols {
        f.iter_mut().zip(c).for_each(|(a, b)| *a += b);
    }
    Ok((time, f))
}

/// Read `time_s` and the named columns (in that order) of a CSV; `key` is the
/// case key named in a missing-column error.
fn read_columns(path: &Path, names: &[String], key: &str) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let text = herringbone_core::input::read_text(path, "response.forces_csv")?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| {
            Error::input(
                "response.forces_csv",
                path.display(),
                "an empty file; allowed: a CSV with a header time_s,...",
            )
        })?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    if header.first().map(|s| s.as_str()) != Some("time_s") {
        return Err(Error::input(
            "response.forces_csv",
            path.display(),
            "the first column must be time_s",
        ));
    }
    let mut idx = Vec::with_capacity(names.len());
    for name in names {
        idx.push(header.iter().position(|h| h == name).ok_or_else(|| {
            Error::input(
                key,
                format!("{} in {}", name, path.display()),
                format!("a column of the CSV: {}", header.join(",")),
            )
        })?);
    }
    let mut time = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (ln, l) in lines.enumerate() {
        let v: Vec<f64> = l
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::input(
                    "response.forces_csv",
                    format!("{} line {}", path.display(), ln + 2),
                    "numbers only",
                )
            })?;
        if v.len() != header.len() || v.iter().any(|x| !x.is_finite()) {
            return Err(Error::input(
                "response.forces_csv",
                format!("{} line {}", path.display(), ln + 2),
                format!("{} finite numbers", header.len()),
            ));
        }
        if let Some(&last) = time.last() {
            if v[0] <= last {
                return Err(Error::input(
                    "response.forces_csv",
                    format!("{} line {}", path.display(), ln + 2),
                    "strictly increasing time_s",
                ));
            }
        }
        time.push(v[0]);
        for (c, &i) in idx.iter().enumerate() {
            cols[c].push(v[i]);
        }
    }
    if time.len() < 4 {
        return Err(Error::input(
            "response.forces_csv",
            path.display(),
            "at least 4 samples",
        ));
    }
    Ok((time, cols))
}
