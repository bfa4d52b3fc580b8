//! The stage's studies, as the CLI runs them: housing and shaft modal analysis,
//! and the housing's forced response to bearing forces (paper 001 §4–5).

use crate::beam::{classify, ShaftModel};
use crate::config::{HousingCase, MeshSource, ResponseCase, ShaftCase};
use crate::eigen::{lowest_modes, EigenOptions, Modes};
use crate::housing::Housing;
use crate::msh;
use crate::response::{amplitude_spectrum, fourier_amplitude, peak, ModalBasis};
use crate::sparse::Term;
use crate::tet::{stress_at, von_mises};
use herringbone_core::{Error, Result};
use rayon::prelude::*;
use std::time::Instant;

/// Housing modes with effective masses.
pub struct HousingModal {
    pub housing: Housing,
    pub modes: Modes,
    /// Effective modal mass per mode and direction (kg).
    pub effective_mass: Vec<[f64; 3]>,
    /// Mass of the free part per direction (kg).
    pub total_mass: [f64; 3],
    pub assembly_s: f64,
    pub eigen_s: f64,
    pub mesh_s: f64,
}

/// Load the mesh (meshing a .geo with gmsh if asked).
pub fn load_mesh(hc: &HousingCase) -> Result<msh::Mesh> {
    let mut mesh = match &hc.source {
        MeshSource::Msh(p) => msh::read(p)?,
        MeshSource::Geo {
            path,
            size_mm,
            order,
        } => {
            let out = std::env::temp_dir().join(format!(
                "herringbone-housing-{}-{}.msh",
                std::process::id(),
                Instant::now().elapsed().as_nanos()
            ));
            crate::config::run_gmsh(path, *size_mm, *order, &out)?;
            let m = msh::read(&out);
            let _ = std::fs::remove_file(&out);
            m?
        }
    };
    mesh.scale(hc.unit_scale);
    Ok(mesh)
}

pub fn housing_modal(hc: &HousingCase) -> Result<HousingModal> {
    let t0 = Instant::now();
    let mesh = load_mesh(hc)?;
    let t1 = Instant::now();
    let housing = Housing::build(mesh, hc.material, &hc.clamped, &hc.bearings)?;
    let t2 = Instant::now();
    let modes = lowest_modes(
        &housing.k,
        &housing.m,
        &EigenOptions {
            modes: hc.modes,
            ..Default::default()
        },
    )?;
    let t3 = Instant::now();
    let r = housing.rigid_vectors();
    let mut mr = [
        vec![0.0; housing.map.n],
        vec![0.0; housing.map.n],
        vec![0.0; housing.map.n],
    ];
    let mut total = [0.0; 3];
    for d in 0..3 {
        housing.m.mul_vec(&r[d], &mut mr[d]);
        total[d] = r[d].iter().zip(&mr[d]).map(|(a, b)| a * b).sum();
    }
    let effective_mass = (0..modes.count())
        .map(|k| {
            let phi = modes.vector(k);
            [0, 1, 2].map(|d| {
                let g: f64 = phi.iter().zip(&mr[d]).map(|(a, b)| a * b).sum();
                g * g
            })
        })
        .collect();
    Ok(HousingModal {
        housing,
        modes,
        effective_mass,
        total_mass: total,
        mesh_s: (t1 - t0).as_secs_f64(),
        assembly_s: (t2 - t1).as_secs_f64(),
        eigen_s: (t3 - t2).as_secs_f64(),
    })
}

/// Mode kind of a housing mode from its effective masses: the direction whose
/// effective mass exceeds 1 % of the free mass, else "local".
pub fn housing_kind(eff: &[f64; 3], total: &[f64; 3]) -> String {
    let names = ["x", "y", "z"];
    let mut best = (0, 0.0);
    for d in 0..3 {
        let f = if total[d] > 0.0 {
            eff[d] / total[d]
        } else {
            0.0
        };
        if f > best.1 {
            best = (d, f);
        }
    }
    if best.1 > 0.01 {
        format!("global_{}", names[best.0])
    } else {
        "local".to_string()
    }
}

/// Evaluate observation rows on a global vector.
pub fn observe(rows: &[Vec<Term>; 3], u: &[f64]) -> [f64; 3] {
    [0, 1, 2].map(|d| rows[d].iter().map(|t| t.coef * u[t.dof as usize]).sum())
}

pub struct ShaftModal {
    pub name: String,
    pub model: ShaftModel,
    pub modes: Modes,
    pub kinds: Vec<&'static str>,
}

pub fn shaft_modal(sc: &ShaftCase) -> Result<ShaftModal> {
    let model = sc.shaft.assemble();
    let modes = lowest_modes(
        &model.k,
        &model.m,
        &EigenOptions {
            modes: sc.modes.min(model.k.n),
            ..Default::default()
        },
    )?;
    let lmax = modes.eigenvalues.iter().fold(0.0f64, |a, &b| a.max(b));
    let kinds = (0..modes.count())
        .map(|k| classify(&model.m, modes.vector(k), modes.eigenvalues[k], lmax).0)
        .collect();
    Ok(ShaftModal {
        name: sc.shaft.name.clone(),
        model,
        modes,
        kinds,
    })
}

/// Nodal displacement vectors of a global vector (node DOFs through the map).
pub fn nodal_displacements(h: &Housing, u: &[f64]) -> Vec<[f64; 3]> {
    let mut nd = vec![0.0; 3 * h.mesh.nodes.len()];
    h.map.expand(u, &mut nd);
    nd.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// Element-centroid stress of a global displacement vector.
pub fn centroid_stress(h: &Housing, u: &[f64]) -> Vec<[f64; 6]> {
    let mut nd = vec![0.0; 3 * h.mesh.nodes.len()];
    h.map.expand(u, &mut nd);
    let kind = h.mesh.kind;
    (0..h.mesh.element_count())
        .into_par_iter()
        .map(|e| {
            let el = h.mesh.element(e);
            let mut x = [[0.0; 3]; 10];
            let mut ue = [0.0; 30];
            for (a, &n) in el.iter().enumerate() {
                x[a] = h.mesh.nodes[n as usize];
                for d in 0..3 {
                    ue[3 * a + d] = nd[3 * n as usize + d];
                }
            }
            stress_at(
                kind,
                &x[..el.len()],
                &ue[..3 * el.len()],
                &h.material,
                &[0.25; 4],
            )
        })
        .collect()
}

pub fn centroid(h: &Housing, e: usize) -> [f64; 3] {
    let el = &h.mesh.element(e)[..4];
    let mut c = [0.0; 3];
    for &n in el {
        for d in 0..3 {
            c[d] += 0.25 * h.mesh.nodes[n as usize][d];
        }
    }
    c
}

/// VTK XML unstructured grid (ASCII) with point vectors and cell scalars.
pub fn vtu(
    h: &Housing,
    point_vectors: &[(String, Vec<[f64; 3]>)],
    cell_scalars: &[(String, Vec<f64>)],
) -> String {
    use std::fmt::Write;
    let m = &h.mesh;
    let ne = m.element_count();
    let nn = m.kind.nodes();
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>");
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
        m.nodes.len(),
        ne
    );
    s.push_str("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for p in &m.nodes {
        let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
    }
    s.push_str("</DataArray></Points>\n<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    // VTK_QUADRATIC_TETRA mid-edge order: (0,1),(1,2),(2,0),(0,3),(1,3),(2,3) = ours.
    for e in 0..ne {
        let el = m.element(e);
        let line: Vec<String> = el.iter().map(|n| n.to_string()).collect();
        let _ = writeln!(s, "{}", line.join(" "));
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for e in 0..ne {
        let _ = write!(s, "{} ", (e + 1) * nn);
    }
    s.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    let t = if nn == 10 { 24 } else { 10 };
    for _ in 0..ne {
        let _ = write!(s, "{t} ");
    }
    s.push_str("\n</DataArray></Cells>\n<PointData>\n");
    for (name, v) in point_vectors {
        let _ = writeln!(s, "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">");
        for p in v {
            let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
        }
        s.push_str("</DataArray>\n");
    }
    s.push_str("</PointData>\n<CellData>\n");
    for (name, v) in cell_scalars {
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
        );
        for x in v {
            let _ = write!(s, "{x:e} ");
        }
        s.push_str("\n</DataArray>\n");
    }
    s.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}

/// One response channel (a point and direction).
pub struct Channel {
    pub point: String,
    pub direction: char,
    pub displacement: Vec<f64>,
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    pub spectrum_hz: Vec<f64>,
    pub spectrum_m: Vec<f64>,
    /// steady-state amplitude at h·f_mesh, h = 1..H (m)
    pub harmonic_amplitude_m: Vec<f64>,
    /// amplitude read from the time-response spectrum at the mesh frequency
    pub spectrum_at_mesh_m: f64,
    pub dominant_frequency_hz: f64,
}

pub struct HotSpot {
    pub element: usize,
    pub centroid: [f64; 3],
    pub max_von_mises_pa: f64,
    pub time_s: f64,
    pub nearest_group: String,
}

pub struct ResponseResult {
    pub time: Vec<f64>,
    pub dt: f64,
    pub channels: Vec<Channel>,
    pub hot_spots: Vec<HotSpot>,
    pub max_von_mises: Vec<f64>,
    pub stress_snapshots: Vec<(f64, Vec<f64>)>,
    pub mesh_frequency_hz: Option<f64>,
    pub point_nodes: Vec<(String, [f64; 3], f64)>,
}

/// Forced response of the housing to the bearing forces.
pub fn housing_response(
    hm: &HousingModal,
    rc: &ResponseCase,
    forces: &crate::config::Forces,
) -> Result<ResponseResult> {
    let h = &hm.housing;
    let modes = &hm.modes;
    let nm = modes.count();
    // Uniform resampling of the window.
    let t_first = forces.time[0];
    let t_last = *forces.time.last().unwrap_or(&t_first);
    let t0 = rc.t_start.unwrap_or(t_first).max(t_first);
    let t1 = rc.t_end.unwrap_or(t_last).min(t_last);
    if !(t1 > t0) {
        return Err(Error::input(
            "response.t_start_s",
            t0,
            format!("the window must lie inside the CSV's time range [{t_first}, {t_last}]"),
        ));
    }
    let nsrc = forces.time.len();
    let dt_src = (t_last - t_first) / (nsrc - 1) as f64;
    let nt = (((t1 - t0) / dt_src).round() as usize + 1).max(4);
    let dt = (t1 - t0) / (nt - 1) as f64;
    let time: Vec<f64> = (0..nt).map(|j| t0 + dt * j as f64).collect();
    // The modal coordinates start from rest at the CSV's first sample, not at
    // the window start: a window that opens on a loaded housing would otherwise
    // see the whole mean bearing load applied as a step at t0 and ring at the
    // housing's natural frequencies. The lead-in runs at the window's dt.
    let nlead = ((t0 - t_first) / dt).floor().max(0.0) as usize;
    let interp = |series: &[f64], t: f64| -> f64 {
        let i = forces.time.partition_point(|&x| x <= t).clamp(1, nsrc - 1);
        let (ta, tb) = (forces.time[i - 1], forces.time[i]);
        let s = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        series[i - 1] + s * (series[i] - series[i - 1])
    };
    let mut inputs = Vec::new();
    let mut fser = Vec::new();
    let mut fhat_src = Vec::new();
    for (b, br) in h.bearings.iter().enumerate() {
        for d in 0..3 {
            inputs.push(
                (0..nm)
                    .map(|k| {
                        br.rows[d]
                            .iter()
                            .map(|t| t.coef * modes.vector(k)[t.dof as usize])
                            .sum()
                    })
                    .collect::<Vec<f64>>(),
            );
            let s: Vec<f64> = (0..nlead + nt)
                .map(|j| interp(&forces.series[b][d], t0 + dt * (j as f64 - nlead as f64)))
                .collect();
            fhat_src.push(s[nlead..].to_vec());
            fser.push(s);
        }
    }
    // Output points.
    let mut point_rows: Vec<(String, [Vec<Term>; 3])> = Vec::new();
    let mut point_nodes = Vec::new();
    for (i, p) in rc.points.iter().enumerate() {
        if let Some(g) = &p.group {
            let br = h.bearings.iter().find(|b| &b.name == g).ok_or_else(|| {
                Error::input(
                    format!("response.points[{i}].group"),
                    format!("\"{g}\""),
                    format!(
                        "a bearing group: {}",
                        h.bearings
                            .iter()
                            .map(|b| b.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
            point_nodes.push((p.name.clone(), br.point, 0.0));
            point_rows.push((p.name.clone(), br.rows.clone()));
        } else {
            let x = [
                p.x_mm.unwrap_or(0.0),
                p.y_mm.unwrap_or(0.0),
                p.z_mm.unwrap_or(0.0),
            ]
            .map(|v| v * 1e-3);
            let (node, dist) = h.nearest_node(x);
            point_nodes.push((p.name.clone(), h.mesh.nodes[node], dist));
            point_rows.push((p.name.clone(), h.node_rows(node)));
        }
    }
    let mut outputs = Vec::new();
    for (_, rows) in &point_rows {
        for d in 0..3 {
            outputs.push(
                (0..nm)
                    .map(|k| {
                        rows[d]
                            .iter()
                            .map(|t| t.coef * modes.vector(k)[t.dof as usize])
                            .sum()
                    })
                    .collect::<Vec<f64>>(),
            );
        }
    }
    let (omega, zeta) = modal_omega_zeta(modes, rc);
    // Residual flexibility: load vectors of the force channels, their static
    // correction vectors, and the matrix R (outputs × channels).
    let residual_vectors: Vec<Vec<f64>> = if rc.residual_flexibility {
        let loads: Vec<Vec<f64>> = h
            .bearings
            .iter()
            .flat_map(|br| br.rows.iter())
            .map(|row| {
                let mut f = vec![0.0; h.map.n];
                for t in row {
                    f[t.dof as usize] += t.coef;
                }
                f
            })
            .collect();
        crate::eigen::residual_flexibility(&h.k, &h.m, modes, &loads)?
    } else {
        Vec::new()
    };
    let residual: Vec<Vec<f64>> = if residual_vectors.is_empty() {
        Vec::new()
    } else {
        point_rows
            .iter()
            .flat_map(|(_, rows)| rows.iter())
            .map(|row| {
                residual_vectors
                    .iter()
                    .map(|r| row.iter().map(|t| t.coef * r[t.dof as usize]).sum())
                    .collect()
            })
            .collect()
    };
    let basis = ModalBasis {
        omega,
        zeta,
        inputs,
        outputs,
        residual,
    };
    let mut tr = basis.time_response(&fser, dt);
    for v in [
        &mut tr.q,
        &mut tr.qd,
        &mut tr.qdd,
        &mut tr.u,
        &mut tr.v,
        &mut tr.a,
    ] {
        for series in v.iter_mut() {
            series.drain(..nlead);
        }
    }
    let fm = rc.mesh_frequency_hz;
    let mut harmonic = vec![Vec::new(); basis.outputs.len()];
    if let Some(f) = fm {
        for hh in 1..=rc.harmonics {
            let om = 2.0 * std::f64::consts::PI * f * hh as f64;
            let fh: Vec<(f64, f64)> = fhat_src
                .iter()
                .map(|s| fourier_amplitude(s, dt, om))
                .collect();
            let u = basis.harmonic(&fh, om);
            for (o, c) in u.iter().enumerate() {
                harmonic[o].push((c.0 * c.0 + c.1 * c.1).sqrt());
            }
        }
    }
    let mut channels = Vec::new();
    for (pi, (name, _)) in point_rows.iter().enumerate() {
        for (d, dc) in ['x', 'y', 'z'].iter().enumerate() {
            let o = 3 * pi + d;
            let (fr, am) = amplitude_spectrum(&tr.u[o], dt);
            let mut dom = 0.0;
            let mut best = -1.0;
            for k in 1..am.len() {
                if am[k] > best {
                    best = am[k];
                    dom = fr[k];
                }
            }
            let at_mesh = match fm {
                Some(f) if fr.len() > 1 => {
                    let df = fr[1];
                    let k = (f / df).round() as usize;
                    // the largest bin within ±2 bins (Hann main lobe)
                    (k.saturating_sub(2)..=(k + 2).min(am.len() - 1))
                        .map(|i| am[i])
                        .fold(0.0, f64::max)
                }
                _ => 0.0,
            };
            channels.push(Channel {
                point: name.clone(),
                direction: *dc,
                displacement: tr.u[o].clone(),
                velocity: tr.v[o].clone(),
                acceleration: tr.a[o].clone(),
                spectrum_hz: fr,
                spectrum_m: am,
                harmonic_amplitude_m: harmonic[o].clone(),
                spectrum_at_mesh_m: at_mesh,
                dominant_frequency_hz: dom,
            });
        }
    }
    // Stress: modal centroid stresses, then σ(t) = Σ q_k(t) S_k per element;
    // with residual flexibility the static-correction shapes r_c join the
    // modes with the window's forces F_c(t) as their coordinates.
    let ne = h.mesh.element_count();
    let modal_stress: Vec<Vec<[f64; 6]>> = (0..nm)
        .map(|k| centroid_stress(h, modes.vector(k)))
        .chain(residual_vectors.iter().map(|r| centroid_stress(h, r)))
        .collect();
    let mut q: Vec<&[f64]> = tr.q.iter().map(|v| v.as_slice()).collect();
    if !residual_vectors.is_empty() {
        q.extend(fhat_src.iter().map(|v| v.as_slice()));
    }
    let nm = q.len();
    let per_el: Vec<(f64, usize)> = (0..ne)
        .into_par_iter()
        .map(|e| {
            let mut best = (0.0, 0usize);
            for j in 0..nt {
                let mut s = [0.0; 6];
                for k in 0..nm {
                    let qk = q[k][j];
                    let sk = &modal_stress[k][e];
                    for c in 0..6 {
                        s[c] += qk * sk[c];
                    }
                }
                let vm = von_mises(&s);
                if vm > best.0 {
                    best = (vm, j);
                }
            }
            best
        })
        .collect();
    let max_von_mises: Vec<f64> = per_el.iter().map(|x| x.0).collect();
    let mut order: Vec<usize> = (0..ne).collect();
    order.sort_by(|&a, &b| max_von_mises[b].total_cmp(&max_von_mises[a]));
    let mut hot_spots = Vec::new();
    for &e in order.iter() {
        if hot_spots.len() >= rc.hot_spots {
            break;
        }
        let c = centroid(h, e);
        // Skip elements next to an already reported spot (one per region).
        let min_sep = 0.05;
        if hot_spots.iter().any(|hs: &HotSpot| {
            ((hs.centroid[0] - c[0]).powi(2)
                + (hs.centroid[1] - c[1]).powi(2)
                + (hs.centroid[2] - c[2]).powi(2))
            .sqrt()
                < min_sep
        }) {
            continue;
        }
        let mut ng = (String::from("-"), f64::INFINITY);
        for g in &h.mesh.groups {
            if g.dim != 2 {
                continue;
            }
            for &n in &g.nodes {
                let x = h.mesh.nodes[n as usize];
                let d =
                    ((x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2) + (x[2] - c[2]).powi(2)).sqrt();
                if d < ng.1 {
                    ng = (g.name.clone(), d);
                }
            }
        }
        hot_spots.push(HotSpot {
            element: e,
            centroid: c,
            max_von_mises_pa: max_von_mises[e],
            time_s: time[per_el[e].1],
            nearest_group: format!("{} ({:.0} mm)", ng.0, ng.1 * 1e3),
        });
    }
    let mut stress_snapshots = Vec::new();
    for (i, &ts) in rc.stress_times.iter().enumerate() {
        if ts < t0 || ts > t1 {
            return Err(Error::input(
                format!("response.stress_times_s[{i}]"),
                ts,
                format!("a time inside the response window [{t0}, {t1}]"),
            ));
        }
        let j = (((ts - t0) / dt).round() as usize).min(nt - 1);
        let vm: Vec<f64> = (0..ne)
            .map(|e| {
                let mut s = [0.0; 6];
                for k in 0..nm {
                    for c in 0..6 {
                        s[c] += q[k][j] * modal_stress[k][e][c];
                    }
                }
                von_mises(&s)
            })
            .collect();
        stress_snapshots.push((time[j], vm));
    }
    let _ = peak;
    Ok(ResponseResult {
        time,
        dt,
        channels,
        hot_spots,
        max_von_mises,
        stress_snapshots,
        mesh_frequency_hz: fm,
        point_nodes,
    })
}

/// One shaft output channel: a disk or bearing node, one direction.
pub struct ShaftChannel {
    pub name: String,
    pub direction: char,
    /// Displacement history (m; empty for a harmonic-only run).
    pub displacement: Vec<f64>,
    /// Bearing force on the housing k u + c u̇ (N; bearings only).
    pub reaction: Vec<f64>,
    /// Steady-state displacement amplitude at h·f_m, h = 1..H (m).
    pub harmonic_displacement_m: Vec<f64>,
    /// Steady-state bearing force amplitude at h·f_m (N; bearings only).
    pub harmonic_reaction_n: Vec<f64>,
    pub is_bearing: bool,
}

pub struct ShaftResponse {
    pub shaft: String,
    pub load_node_position: f64,
    pub time: Vec<f64>,
    pub dt: f64,
    pub force: Vec<f64>,
    pub channels: Vec<ShaftChannel>,
    pub mesh_frequency_hz: Option<f64>,
}

/// Forced response of a shaft to a force F(t)·e at a disk or bearing node, by
/// modal superposition (same integrator, damping and optional residual
/// flexibility as the housing). Bearing forces on the housing are
/// k_d u_d + c_d u̇_d per direction at the bearing node (the bearing dampers
/// act there; in the modal equations damping is the modal ratio only).
/// `force`: (time, F) from a CSV, or None for a harmonic-only run
/// (`load.harmonic_force`).
pub fn shaft_response(
    sm: &ShaftModal,
    sc: &ShaftCase,
    rc: &ResponseCase,
    load: &crate::config::ShaftLoad,
    force: Option<(&[f64], &[f64])>,
) -> Result<ShaftResponse> {
    use crate::beam::Shaft;
    let model = &sm.model;
    let modes = &sm.modes;
    let n = model.k.n;
    let nm = modes.count();
    let shaft = &sc.shaft;
    let node_of = |name: &str| -> Option<usize> {
        shaft
            .disks
            .iter()
            .find(|d| d.name == name)
            .map(|d| d.position)
            .or_else(|| {
                shaft
                    .bearings
                    .iter()
                    .find(|b| b.name == name)
                    .map(|b| b.position)
            })
            .map(|p| Shaft::node_at(&model.z, p))
    };
    let at = node_of(&load.at).ok_or_else(|| {
        let names: Vec<&str> = shaft
            .disks
            .iter()
            .map(|d| d.name.as_str())
            .chain(shaft.bearings.iter().map(|b| b.name.as_str()))
            .collect();
        Error::input(
            "response.force_at",
            format!("\"{}\"", load.at),
            format!(
                "a disk or bearing of shaft \"{}\": {}",
                shaft.name,
                names.join(", ")
            ),
        )
    })?;
    let mut fvec = vec![0.0; n];
    for d in 0..3 {
        fvec[6 * at + d] = load.direction[d];
    }
    let inputs = vec![(0..nm)
        .map(|k| dot3(modes.vector(k), &fvec))
        .collect::<Vec<f64>>()];
    // Output DOFs: every disk, then every bearing, x, y, z.
    let mut outs: Vec<(String, usize, bool, usize)> = Vec::new(); // (name, node, bearing?, index)
    for d in &shaft.disks {
        outs.push((
            d.name.clone(),
            Shaft::node_at(&model.z, d.position),
            false,
            0,
        ));
    }
    for (bi, b) in shaft.bearings.iter().enumerate() {
        outs.push((
            b.name.clone(),
            Shaft::node_at(&model.z, b.position),
            true,
            bi,
        ));
    }
    let out_dofs: Vec<usize> = outs
        .iter()
        .flat_map(|o| (0..3).map(move |d| 6 * o.1 + d))
        .collect();
    let outputs: Vec<Vec<f64>> = out_dofs
        .iter()
        .map(|&i| (0..nm).map(|k| modes.vector(k)[i]).collect())
        .collect();
    let residual = if rc.residual_flexibility {
        let r = crate::eigen::residual_flexibility(&model.k, &model.m, modes, &[fvec.clone()])?;
        out_dofs.iter().map(|&i| vec![r[0][i]]).collect()
    } else {
        Vec::new()
    };
    let (omega, zeta) = modal_omega_zeta(modes, rc);
    let basis = ModalBasis {
        omega,
        zeta,
        inputs,
        outputs,
        residual,
    };
    // Time response (CSV force): uniform resampling, from rest at the CSV's
    // first sample, then the window [t_start, t_end].
    let (mut time, mut dt, mut fwin) = (Vec::new(), 0.0, Vec::new());
    let mut tr_u: Vec<Vec<f64>> = vec![Vec::new(); out_dofs.len()];
    let mut tr_v: Vec<Vec<f64>> = vec![Vec::new(); out_dofs.len()];
    if let Some((t, f)) = force {
        let nsrc = t.len();
        let (t_first, t_last) = (t[0], t[nsrc - 1]);
        let t0 = rc.t_start.unwrap_or(t_first).max(t_first);
        let t1 = rc.t_end.unwrap_or(t_last).min(t_last);
        if !(t1 > t0) {
            return Err(Error::input(
                "response.t_start_s",
                t0,
                format!("the window must lie inside the CSV's time range [{t_first}, {t_last}]"),
            ));
        }
        let dt_src = (t_last - t_first) / (nsrc - 1) as f64;
        let nt = (((t1 - t0) / dt_src).round() as usize + 1).max(4);
        dt = (t1 - t0) / (nt - 1) as f64;
        let nlead = ((t0 - t_first) / dt).floor().max(0.0) as usize;
        let interp = |x: f64| -> f64 {
            let i = t.partition_point(|&s| s <= x).clamp(1, nsrc - 1);
            let s = ((x - t[i - 1]) / (t[i] - t[i - 1])).clamp(0.0, 1.0);
            f[i - 1] + s * (f[i] - f[i - 1])
        };
        let series: Vec<f64> = (0..nlead + nt)
            .map(|j| interp(t0 + dt * (j as f64 - nlead as f64)))
            .collect();
        let mut tr = basis.time_response(std::slice::from_ref(&series), dt);
        for v in [&mut tr.u, &mut tr.v] {
            for s in v.iter_mut() {
                s.drain(..nlead);
            }
        }
        tr_u = tr.u;
        tr_v = tr.v;
        fwin = series[nlead..].to_vec();
        time = (0..nt).map(|j| t0 + dt * j as f64).collect();
    }
    // Steady-state harmonics.
    let fm = rc.mesh_frequency_hz;
    let nh = if load.harmonic_force.is_some() {
        1
    } else if fm.is_some() && force.is_some() {
        rc.harmonics
    } else {
        0
    };
    let mut harm: Vec<Vec<(f64, f64)>> = Vec::new(); // [h][o]
    let mut omegas = Vec::new();
    if let Some(f) = fm {
        for hh in 1..=nh {
            let om = 2.0 * std::f64::consts::PI * f * hh as f64;
            let fh = match load.harmonic_force {
                Some(a) => (a, 0.0),
                None => fourier_amplitude(&fwin, dt, om),
            };
            harm.push(basis.harmonic(&[fh], om));
            omegas.push(om);
        }
    }
    let mut channels = Vec::new();
    for (oi, (name, _node, is_bearing, bi)) in outs.iter().enumerate() {
        for (d, dc) in ['x', 'y', 'z'].iter().enumerate() {
            let o = 3 * oi + d;
            let (kd, cd) = if *is_bearing {
                let b = &shaft.bearings[*bi];
                (b.stiffness[d], b.damping[d])
            } else {
                (0.0, 0.0)
            };
            let reaction: Vec<f64> = if *is_bearing {
                tr_u[o]
                    .iter()
                    .zip(&tr_v[o])
                    .map(|(u, v)| kd * u + cd * v)
                    .collect()
            } else {
                Vec::new()
            };
            let hd: Vec<f64> = harm.iter().map(|h| h[o].0.hypot(h[o].1)).collect();
            let hr: Vec<f64> = if *is_bearing {
                harm.iter()
                    .zip(&omegas)
                    .map(|(h, om)| {
                        // (k + iΩc)(ur + i ui)
                        let (ur, ui) = h[o];
                        (kd * ur - om * cd * ui).hypot(kd * ui + om * cd * ur)
                    })
                    .collect()
            } else {
                Vec::new()
            };
            channels.push(ShaftChannel {
                name: name.clone(),
                direction: *dc,
                displacement: tr_u[o].clone(),
                reaction,
                harmonic_displacement_m: hd,
                harmonic_reaction_n: hr,
                is_bearing: *is_bearing,
            });
        }
    }
    Ok(ShaftResponse {
        shaft: shaft.name.clone(),
        load_node_position: model.z[at],
        time,
        dt,
        force: fwin,
        channels,
        mesh_frequency_hz: fm,
    })
}

fn dot3(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Natural circular frequencies ω_k = √max(λ_k, 0) (rigid-body modes at 0) and the
/// modal damping ratios of the response case for them.
fn modal_omega_zeta(modes: &Modes, rc: &ResponseCase) -> (Vec<f64>, Vec<f64>) {
    let omega: Vec<f64> = modes
        .eigenvalues
        .iter()
        .map(|l| l.max(0.0).sqrt())
        .collect();
    let zeta = omega
        .iter()
        .enumerate()
        .map(|(k, &w)| rc.damping.ratio(k, w))
        .collect();
    (omega, zeta)
}
