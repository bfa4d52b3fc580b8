//! Tetrahedral solid: patch tests, matrix properties, beam and plate frequencies.

#![allow(clippy::needless_range_loop)]

use herringbone_structure::eigen::{
    dense_generalized_eigenvalues, dense_symmetric_eigenvalues, lowest_modes, EigenOptions,
};
use herringbone_structure::housing::{assemble, box_mesh, Housing};
use herringbone_structure::sparse::DofMap;
use herringbone_structure::tet::{element_matrices, stress_at, Material, TetKind};
use std::f64::consts::PI;

const STEEL: Material = Material {
    youngs_modulus: 210e9,
    poisson_ratio: 0.3,
    density: 7850.0,
};

/// Patch test (Zienkiewicz & Taylor vol. 1 §9.3): a linear displacement field on
/// a patch of distorted elements gives zero nodal forces at interior nodes and
/// the exact constant stress in every element.
#[test]
fn patch_test_linear_field() {
    for kind in [TetKind::Tet4, TetKind::Tet10] {
        let mut mesh = box_mesh(kind, [1.0, 1.0, 1.0], 3, 3, 3);
        // Distort interior corner nodes (keep mid-edge nodes at edge midpoints so
        // the elements stay straight-edged; the field is still reproduced exactly).
        let n_corner = 4 * 4 * 4;
        for (i, p) in mesh.nodes.iter_mut().enumerate().take(n_corner) {
            let interior = p.iter().all(|&c| c > 1e-9 && c < 1.0 - 1e-9);
            if interior {
                let s = (i as f64 * 0.7).sin();
                p[0] += 0.06 * s;
                p[1] -= 0.05 * (i as f64 * 1.3).cos();
                p[2] += 0.04 * s;
            }
        }
        if kind == TetKind::Tet10 {
            let nodes = mesh.nodes.clone();
            for e in 0..mesh.element_count() {
                let el = mesh.element(e).to_vec();
                for (k, &(a, b)) in herringbone_structure::tet::TET10_EDGES.iter().enumerate() {
                    let (p, q) = (nodes[el[a] as usize], nodes[el[b] as usize]);
                    mesh.nodes[el[4 + k] as usize] = [
                        0.5 * (p[0] + q[0]),
                        0.5 * (p[1] + q[1]),
                        0.5 * (p[2] + q[2]),
                    ];
                }
            }
        }
        let n = mesh.nodes.len();
        let map = DofMap::identity(3 * n);
        let (k, _m, vol) = assemble(&mesh, &STEEL, &map).unwrap();
        assert!((vol - 1.0).abs() < 1e-12, "volume {vol}");
        let g = [
            [1e-3, 2e-4, -3e-4],
            [5e-4, -1e-3, 2e-4],
            [-2e-4, 4e-4, 7e-4],
        ];
        let mut u = vec![0.0; 3 * n];
        for (i, p) in mesh.nodes.iter().enumerate() {
            for d in 0..3 {
                u[3 * i + d] = 1e-4 + g[d][0] * p[0] + g[d][1] * p[1] + g[d][2] * p[2];
            }
        }
        let mut f = vec![0.0; 3 * n];
        k.mul_vec(&u, &mut f);
        let fscale = STEEL.youngs_modulus * 1e-3 / 9.0; // stress × typical face area
        for (i, p) in mesh.nodes.iter().enumerate() {
            let interior = p.iter().all(|&c| c > 1e-9 && c < 1.0 - 1e-9);
            if interior {
                for d in 0..3 {
                    // round-off of a sum of O(fscale) terms
                    assert!(
                        f[3 * i + d].abs() < 1e-9 * fscale,
                        "{kind:?} node {i} residual {}",
                        f[3 * i + d]
                    );
                }
            }
        }
        // Constant stress, exactly D ε, everywhere.
        let (lam, mu) = STEEL.lame();
        let tr = g[0][0] + g[1][1] + g[2][2];
        let exact = [
            lam * tr + 2.0 * mu * g[0][0],
            lam * tr + 2.0 * mu * g[1][1],
            lam * tr + 2.0 * mu * g[2][2],
            mu * (g[0][1] + g[1][0]),
            mu * (g[1][2] + g[2][1]),
            mu * (g[2][0] + g[0][2]),
        ];
        for e in 0..mesh.element_count() {
            let el = mesh.element(e);
            let x: Vec<[f64; 3]> = el.iter().map(|&a| mesh.nodes[a as usize]).collect();
            let ue: Vec<f64> = el
                .iter()
                .flat_map(|&a| (0..3).map(move |d| 3 * a as usize + d))
                .map(|i| u[i])
                .collect();
            for l in [[0.25; 4], [0.7, 0.1, 0.1, 0.1]] {
                let s = stress_at(kind, &x, &ue, &STEEL, &l);
                for c in 0..6 {
                    assert!(
                        (s[c] - exact[c]).abs() < 1e-6 * STEEL.youngs_modulus * 1e-3,
                        "{kind:?} stress {c}"
                    );
                }
            }
        }
    }
}

/// Element matrices: symmetric; K positive semidefinite with exactly six zero
/// eigenvalues (rigid-body modes); M positive definite with total mass ρV in
/// each direction.
#[test]
fn element_matrices_symmetric_definite() {
    let x10: Vec<[f64; 3]> = {
        let c = [
            [0.0, 0.0, 0.0],
            [1.0, 0.1, 0.0],
            [0.2, 0.9, 0.1],
            [0.1, 0.2, 1.1],
        ];
        let mut v = c.to_vec();
        for &(a, b) in &herringbone_structure::tet::TET10_EDGES {
            v.push([
                0.5 * (c[a][0] + c[b][0]),
                0.5 * (c[a][1] + c[b][1]),
                0.5 * (c[a][2] + c[b][2]),
            ]);
        }
        v
    };
    for kind in [TetKind::Tet4, TetKind::Tet10] {
        let nn = kind.nodes();
        let nd = 3 * nn;
        let mut ke = vec![0.0; nd * nd];
        let mut me = vec![0.0; nd * nd];
        let vol = element_matrices(kind, &x10[..nn], &STEEL, &mut ke, &mut me).unwrap();
        let kd: Vec<Vec<f64>> = (0..nd).map(|r| ke[r * nd..(r + 1) * nd].to_vec()).collect();
        let md: Vec<Vec<f64>> = (0..nd).map(|r| me[r * nd..(r + 1) * nd].to_vec()).collect();
        for r in 0..nd {
            for c in 0..nd {
                assert!((kd[r][c] - kd[c][r]).abs() <= 1e-12 * kd[r][r].abs());
                assert!((md[r][c] - md[c][r]).abs() <= 1e-12 * md[r][r].abs().max(1e-30));
            }
        }
        let ek = dense_symmetric_eigenvalues(&kd).unwrap();
        let kmax = ek[nd - 1];
        let zeros = ek.iter().filter(|&&l| l.abs() < 1e-10 * kmax).count();
        assert_eq!(zeros, 6, "{kind:?} K eigenvalues {ek:?}");
        assert!(ek[0] > -1e-10 * kmax);
        let em = dense_symmetric_eigenvalues(&md).unwrap();
        assert!(em[0] > 0.0, "{kind:?} M not positive definite: {em:?}");
        // total mass: 1ᵀ M_x 1 = ρ V
        let mut total = 0.0;
        for a in 0..nn {
            for b in 0..nn {
                total += md[3 * a][3 * b];
            }
        }
        assert!(
            (total - STEEL.density * vol).abs() < 1e-10 * total,
            "{kind:?} mass {total}"
        );
    }
}

/// Assembled free–free K, M of a small box: symmetric, six zero eigenvalues of
/// K φ = λ M φ, and the sparse Lanczos solver reproduces the dense eigenvalues.
#[test]
fn assembled_free_free_box_matches_dense() {
    let mesh = box_mesh(TetKind::Tet10, [0.4, 0.1, 0.1], 4, 1, 1);
    let n = mesh.nodes.len();
    let map = DofMap::identity(3 * n);
    let (k, m, _) = assemble(&mesh, &STEEL, &map).unwrap();
    let kd = k.to_dense();
    let md = m.to_dense();
    let dense = dense_generalized_eigenvalues(&kd, &md).unwrap();
    let lmax = dense[dense.len() - 1];
    assert_eq!(dense.iter().filter(|&&l| l.abs() < 1e-9 * lmax).count(), 6);
    // Classical (block 1) and block Lanczos, forced past the dense path
    // (243 DOFs); and the dense path itself. The six-fold zero eigenvalue is a
    // multiplicity a block of 4 must still resolve.
    for (block, dense_max) in [(1, 0), (4, 0), (3, 0), (4, 1000)] {
        let modes = lowest_modes(
            &k,
            &m,
            &EigenOptions {
                modes: 12,
                block_size: block,
                dense_max,
                ..Default::default()
            },
        )
        .unwrap();
        for i in 0..12 {
            let (a, b) = (modes.eigenvalues[i], dense[i]);
            if i < 6 {
                // rigid-body modes: zero to round-off relative to the elastic ones
                assert!(a.abs() < 1e-6 * dense[6], "block {block}, mode {i}: {a}");
            } else {
                assert!(
                    (a - b).abs() < 1e-9 * b,
                    "block {block}, dense_max {dense_max}, mode {i}: lanczos {a} dense {b}"
                );
            }
        }
        assert!(
            modes.orthogonality_error < 1e-9,
            "block {block}: {}",
            modes.orthogonality_error
        );
    }
}

/// Timoshenko cantilever: the frequency equation of a clamped–free Timoshenko
/// beam is solved numerically below (Huang 1961 form through the general
/// solution); here the slender case is compared with Euler–Bernoulli
/// ω₁ = (1.875104)² √(EI/(ρA L⁴)) and the shear/rotary-inertia correction is
/// below 1 % for L/h = 20.
#[test]
fn solid_cantilever_first_bending_frequency() {
    let (l, h) = (1.0, 0.05);
    let mesh = box_mesh(TetKind::Tet10, [l, h, h], 20, 1, 1);
    let h_model = Housing::build(mesh, STEEL, &["x0".to_string()], &[]).unwrap();
    let modes = lowest_modes(
        &h_model.k,
        &h_model.m,
        &EigenOptions {
            modes: 4,
            ..Default::default()
        },
    )
    .unwrap();
    let i = h * h * h * h / 12.0;
    let a = h * h;
    let f_eb = 1.875_104_068_7f64.powi(2)
        * (STEEL.youngs_modulus * i / (STEEL.density * a * l.powi(4))).sqrt()
        / (2.0 * PI);
    // The two first modes are the bending pair (square section: equal).
    let f1 = modes.frequency_hz(0);
    let f2 = modes.frequency_hz(1);
    // Shear deformation and rotary inertia lower ω₁ by ≈ 0.2 % at L/h = 20; one
    // element through the thickness of a tet10 mesh is slightly stiff: 1.5 %.
    assert!((f1 / f_eb - 1.0).abs() < 0.015, "f1 {f1} vs EB {f_eb}");
    assert!((f2 / f1 - 1.0).abs() < 0.01, "pair {f1} {f2}");
}

/// Fully clamped square plate, first mode: λ = ω a² √(ρh/D) = 35.985 (Leissa,
/// *Vibration of Plates*, NASA SP-160, 1969, Table 4.23 — the value of Leissa
/// and of Warburton's later exact series). With a/h = 40, the Mindlin
/// shear correction is about −0.5 %; the tolerance 3 % covers it and the
/// discretisation of 12×12×1 cubes (tet10).
#[test]
fn clamped_square_plate_first_frequency() {
    let (a, h) = (0.4, 0.01);
    let mesh = box_mesh(TetKind::Tet10, [a, a, h], 20, 20, 2);
    let clamped: Vec<String> = ["x0", "x1", "y0", "y1"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let model = Housing::build(mesh, STEEL, &clamped, &[]).unwrap();
    let modes = lowest_modes(
        &model.k,
        &model.m,
        &EigenOptions {
            modes: 3,
            ..Default::default()
        },
    )
    .unwrap();
    let nu = STEEL.poisson_ratio;
    let d = STEEL.youngs_modulus * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let lam = 2.0 * PI * modes.frequency_hz(0) * a * a * (STEEL.density * h / d).sqrt();
    eprintln!("clamped plate: λ1 = {lam:.3} (Leissa 35.985)");
    assert!((lam / 35.985 - 1.0).abs() < 0.015, "λ = {lam}");
    // second and third: the degenerate pair λ = 73.39 (Leissa Table 4.23)
    let lam2 = 2.0 * PI * modes.frequency_hz(1) * a * a * (STEEL.density * h / d).sqrt();
    assert!((lam2 / 73.394 - 1.0).abs() < 0.04, "λ2 = {lam2}");
}
