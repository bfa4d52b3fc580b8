//! The contact's closed forms against geometry and virtual work; shared fixtures
//! (paper 002's pair) for the other modules' tests.

use super::*;
use herringbone_core::involute::inv;
use std::f64::consts::PI;

/// Paper 002's pair with m_n = 1 mm (see the validation notes), face width 20 mm per half.
pub(crate) fn paper002_geometry(center_distance: f64) -> ContactGeometry {
    let (z1, z2) = (48.0, 80.0);
    let mn = 1e-3;
    let beta = 18f64.to_radians();
    let an = 20f64.to_radians();
    let at = (an.tan() / beta.cos()).atan();
    let mt = mn / beta.cos();
    let (r1, r2) = (z1 * mt / 2.0, z2 * mt / 2.0);
    let (rb1, rb2) = (r1 * at.cos(), r2 * at.cos());
    // s_bt / (2 r_b) = π/(2z) + inv α_t for x = 0.
    ContactGeometry {
        pinion_teeth: 48,
        gear_teeth: 80,
        pinion_base_radius: rb1,
        gear_base_radius: rb2,
        pinion_tip_radius: r1 + mn,
        gear_tip_radius: r2 + mn,
        pinion_form_radius: rb1,
        gear_form_radius: rb2,
        pinion_base_half_angle: PI / (2.0 * z1) + inv(at),
        gear_base_half_angle: PI / (2.0 * z2) + inv(at),
        base_helix_angle: (beta.sin() * an.cos()).asin(),
        face_width: 20e-3,
        groove_width: 0.0,
        center_distance,
    }
}

pub(crate) fn contact(a: f64, slices: usize) -> ToothContact {
    let g = paper002_geometry(a);
    let im = Impact {
        stiffness: 2.9e6 * 1e3f64.powf(1.5),
        exponent: 1.5,
        max_damping: 3e4,
        penetration_depth: 1e-4,
    };
    let fr = Friction {
        static_coefficient: 0.0,
        dynamic_coefficient: 0.0,
        stiction_velocity: 0.1,
        friction_velocity: 1.0,
    };
    let jbt = g.transverse_backlash_at(a);
    ToothContact::new(g, im, fr, slices, 0.5 * jbt, 0.0)
}

#[test]
fn standard_centre_distance_has_zero_backlash() {
    let g = paper002_geometry(0.0);
    let a0 = (g.pinion_base_radius + g.gear_base_radius)
        / (20f64.to_radians().tan() / 18f64.to_radians().cos())
            .atan()
            .cos();
    // Paper 002 Table 2: 67.2942 mm for 0 backlash (with m_n = 1 mm); the exact
    // (z1 + z2) m_n / (2 cos β) is 67.29358 mm: the paper's value is 0.6 µm off
    // (its 0.1 / 0.2 mm rows differ from it by the exact 0.1451 / 0.2882 mm).
    assert!((a0 * 1e3 - 67.2942).abs() < 1e-3, "{}", a0 * 1e3);
    assert!(g.transverse_backlash_at(a0).abs() < 1e-15);
}

/// The gap of the closed form equals the distance between the two flank curves
/// measured along the line of action, found by bisection on the polar-form involutes.
#[test]
fn closed_form_gap_matches_polar_involute_curves() {
    let a = 67.4393e-3;
    let c = contact(a, 1);
    let g = &c.geom;
    let (rb1, rb2) = (g.pinion_base_radius, g.gear_base_radius);
    let alpha_w = ((rb1 + rb2) / a).acos();
    let n = [alpha_w.sin(), alpha_w.cos()];
    let t1 = [rb1 * alpha_w.cos(), -rb1 * alpha_w.sin()];
    for step in 0..7 {
        let theta1 = step as f64 * 0.013;
        let theta2 = step as f64 * 0.0071;
        let s = BodyState {
            angle: [theta1, theta2],
            ..Default::default()
        };
        let mut det = [HalfForces::default(); 2];
        // Use the left half's single slice at z = −b/2 (twist of that slice included).
        c.forces(&s, Some(&mut det));
        let gap_model = det[0].min_drive_gap;
        // Pinion leading flank of tooth k: polar angle θ1 + τ1 + 2πk/z1 + ψ_b1 − inv α(r).
        let z = g.half_center(0);
        let tau1 = z * c.tan_bb / rb1;
        let tau2 = -z * c.tan_bb / rb2;
        // Point on the line of action at distance ξ from T1.
        let on_line = |xi: f64| [t1[0] + xi * n[0], t1[1] + xi * n[1]];
        // Signed angular distance of a point from the pinion flank family (mod pitch).
        let p1 = 2.0 * PI / 48.0;
        let p2 = 2.0 * PI / 80.0;
        let f1 = |xi: f64| {
            let q = on_line(xi);
            let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
            let ang = q[1].atan2(q[0]);
            let flank = theta1 + tau1 + g.pinion_base_half_angle - (inv((rb1 / r).acos()));
            let d = ang - flank;
            d - p1 * (d / p1).round()
        };
        let f2 = |xi: f64| {
            let q = on_line(xi);
            let (x, y) = (q[0] - a, q[1]);
            let r = (x * x + y * y).sqrt();
            let ang = y.atan2(x);
            let flank =
                PI - theta2 + tau2 + c.phi02 + g.gear_base_half_angle - inv((rb2 / r).acos());
            let d = ang - flank;
            d - p2 * (d / p2).round()
        };
        let root = |f: &dyn Fn(f64) -> f64, lo: f64, hi: f64| {
            let (mut lo, mut hi) = (lo, hi);
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if (f(lo) > 0.0) == (f(m) > 0.0) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            0.5 * (lo + hi)
        };
        // Crossings near the pitch point: bracket within ±p_bt/2 of it.
        let xp = rb1 * alpha_w.tan();
        let pb = g.base_pitch();
        // Find a pinion crossing in [xp − pb/2, xp + pb/2] by scanning for a sign change.
        let find = |f: &dyn Fn(f64) -> f64, from: f64, jump: f64| {
            let mut x = from;
            let dx = pb / 200.0;
            while f(x).signum() == f(x + dx).signum() || (f(x) - f(x + dx)).abs() > jump {
                x += dx;
            }
            root(f, x, x + dx)
        };
        let x1 = find(&f1, xp - pb, p1 / 4.0);
        // The gear flank nearest the pinion flank (the wrap below picks the window).
        let x2 = find(&f2, x1 - 0.4 * pb, p2 / 4.0);
        let mut gap_geo = x2 - x1;
        gap_geo -= pb * ((gap_geo - (c.wrap_center - 0.5 * pb)) / pb).floor();
        // 1e-10 m: bisection to 1e-15 and acos near the base circle; the gap is ~1e-4 m.
        assert!(
            (gap_geo - gap_model).abs() < 1e-10,
            "step {step}: geo {gap_geo} model {gap_model}"
        );
    }
}

#[test]
fn drive_plus_back_gap_is_the_backlash_of_the_centre_distance() {
    for a in [67.2942e-3, 67.4393e-3, 67.5824e-3] {
        let c = contact(a, 5);
        for i in 0..20 {
            let s = BodyState {
                angle: [i as f64 * 0.37, i as f64 * 0.11],
                ..Default::default()
            };
            let mut det = [HalfForces::default(); 2];
            c.forces(&s, Some(&mut det));
            for h in 0..2 {
                let sum = det[h].min_drive_gap + det[h].min_back_gap;
                let jbt = c.transverse_backlash();
                // With several slices min() picks the same slice on both sides only when
                // the gap is uniform across the width, which it is (no axial offset).
                assert!(
                    (sum - jbt).abs() < 1e-12 || (sum - jbt - c.pitch).abs() < 1e-12,
                    "a={a} sum={sum} jbt={jbt}"
                );
            }
        }
        // Paper 002 Table 2: 0.1 mm and 0.2 mm normal backlash at 67.4393 / 67.5824 mm.
        let jbn = c.transverse_backlash() * c.cos_bb;
        let want = if a > 67.5e-3 {
            0.2e-3
        } else if a > 67.4e-3 {
            0.1e-3
        } else {
            0.0
        };
        assert!((jbn - want).abs() < 1e-6, "a={a} jbn={jbn}");
    }
}

#[test]
fn half_phase_error_moves_the_right_half_flanks_only() {
    // The gear's right half turned by ε along the line of action: its drive gap is
    // ε smaller, its back gap ε larger (their sum stays the backlash j_bt), and the
    // left half is untouched.
    let a = 67.4393e-3;
    let c0 = contact(a, 1);
    let mut c1 = contact(a, 1);
    let eps = 2e-6;
    c1.half_phase_error = eps;
    for i in 0..10 {
        let s = BodyState {
            angle: [i as f64 * 0.029, i as f64 * 0.017],
            ..Default::default()
        };
        let (mut d0, mut d1) = ([HalfForces::default(); 2], [HalfForces::default(); 2]);
        c0.forces(&s, Some(&mut d0));
        c1.forces(&s, Some(&mut d1));
        assert_eq!(d0[0].min_drive_gap, d1[0].min_drive_gap);
        assert_eq!(d0[0].min_back_gap, d1[0].min_back_gap);
        // 1e-12 m: round-off of gaps of ~1e-4 m (away from the wrap at ± p_bt / 2).
        assert!((d0[1].min_drive_gap - eps - d1[1].min_drive_gap).abs() < 1e-12);
        assert!((d0[1].min_back_gap + eps - d1[1].min_back_gap).abs() < 1e-12);
    }
}

#[test]
fn half_lead_error_tilts_the_right_half_flank_across_the_width() {
    // f_Hβ over the right half: the slice gaps shift by −f (z − z_c)/b, so the drive
    // gaps of the outermost slices differ by f (n − 1)/n and their mean is unchanged.
    let a = 67.4393e-3;
    let n = 5;
    let c0 = contact(a, n);
    let mut c1 = contact(a, n);
    let f = 3e-6;
    c1.half_lead_error = f;
    let s = BodyState::default();
    let (mut d0, mut d1) = ([HalfForces::default(); 2], [HalfForces::default(); 2]);
    c0.forces(&s, Some(&mut d0));
    c1.forces(&s, Some(&mut d1));
    assert_eq!(d0[0].min_drive_gap, d1[0].min_drive_gap);
    // min over the slices: the slice at the + edge (z − z_c = 2b/5) closes by 0.4 f.
    let shift = 0.4 * f;
    assert!(
        (d0[1].min_drive_gap - shift - d1[1].min_drive_gap).abs() < 1e-12,
        "{} {}",
        d0[1].min_drive_gap,
        d1[1].min_drive_gap
    );
    assert!((d0[1].min_back_gap - shift - d1[1].min_back_gap).abs() < 1e-12);
}

#[test]
fn static_mesh_torque_matches_virtual_work() {
    // Q_θ2 = −∂V/∂θ2: finite-difference the force field against its potential by
    // comparing the torque with F_t r_b2 for a uniformly penetrated mesh.
    let a = 67.2942e-3;
    let c = contact(a, 10);
    // Rotate the gear into the pinion by 1 µm of base arc beyond contact.
    let rb2 = c.geom.gear_base_radius;
    let s0 = BodyState::default();
    let mut det = [HalfForces::default(); 2];
    c.forces(&s0, Some(&mut det));
    let g0 = det[0].min_drive_gap;
    let s = BodyState {
        angle: [0.0, -(g0 + 1e-6) / rb2],
        ..Default::default()
    };
    let f = c.forces(&s, Some(&mut det));
    // Torque on the gear = r_b2 × Σ transverse normal force; the y-force = cos α_w of it.
    let n_total = det[0].normal + det[1].normal;
    let ft = n_total * c.cos_bb;
    assert!(n_total > 0.0);
    assert!(
        (f.torque[1] - ft * rb2).abs() < 1e-9 * ft * rb2,
        "{} vs {}",
        f.torque[1],
        ft * rb2
    );
    // Axial forces of the two halves cancel exactly for the symmetric mesh.
    assert!(
        (det[0].force_on_gear[2] + det[1].force_on_gear[2]).abs()
            < 1e-9 * det[0].force_on_gear[2].abs()
    );
    assert!(det[0].force_on_gear[2].abs() > 0.0);
    // Action = reaction.
    for k in 0..3 {
        assert!((f.force[0][k] + f.force[1][k]).abs() < 1e-12);
    }
}
