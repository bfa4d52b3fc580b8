//! The LTCA's sampled tooth section (`ToothSection::from_gear`, from
//! herringbone-geometry's rack-generated profile) against an independent
//! generation of a spur tooth written here: the rack tip circle rolled on the
//! reference circle, F = C + ρ (C − I)/|C − I| with I the instantaneous centre
//! (Litvin & Fuentes 2004, ch. 6), and the involute ψ(r) = ψ_b − inv α_r. For a
//! spur gear the rack tip is a circle in the transverse plane, so both must give
//! the same curve.

use herringbone_contact::profile::ToothSection;
use herringbone_core::involute::inv;
use herringbone_geometry::Gear;
use std::f64::consts::PI;

const PAPER001: &str = include_str!("../../../examples/paper001_stiffness_hub.toml");

fn pair(helix_deg: &str) -> herringbone_geometry::GearPair {
    let t = PAPER001.replace(
        "helix_angle_deg = 28.2024",
        &format!("helix_angle_deg = {helix_deg}"),
    );
    herringbone_geometry::from_case(&t, "t.toml").unwrap()
}

/// Reference half-thickness h at centreline height x, from a rack with a
/// circular tip of radius ρ_fP in the transverse plane (module m_t, angle α_t)
/// rolled on the reference circle (dense polyline of the fillet, then the
/// involute). Exact for a spur gear.
fn reference_circular_tip(g: &Gear) -> (Vec<f64>, Vec<f64>, f64) {
    let z = g.teeth as f64;
    let mn = g.normal_module;
    let m = mn / g.helix_angle.cos();
    let r = z * m / 2.0;
    let a = g.transverse_pressure_angle;
    let rb = r * a.cos();
    let xm = g.profile_shift * mn;
    let rho = g.root_radius_coefficient * mn;
    let psi_b = PI / (2.0 * z) + 2.0 * g.profile_shift * g.normal_pressure_angle.tan() / z + inv(a);
    // Tip rounding centre in the rack frame (X along the datum from the tooth
    // centreline of the gear, Y depth below the datum line).
    let yc = g.dedendum_coefficient * mn - rho;
    let xc = PI * m / 4.0 + yc * a.tan() + rho / a.cos();
    let point = |phi: f64| {
        let (s, c) = phi.sin_cos();
        let rot = |px: f64, py: f64| (c * px - s * py, s * px + c * py);
        let cc = rot(xc + r * phi, r + xm - yc);
        let ii = rot(0.0, r);
        let (dx, dy) = (cc.0 - ii.0, cc.1 - ii.1);
        let d = dx.hypot(dy);
        (cc.0 + rho * dx / d, cc.1 + rho * dy / d)
    };
    let (phi0, phi1) = (-xc / r, (-xc - (yc - xm) / a.tan()) / r);
    let (mut xs, mut hs) = (Vec::new(), Vec::new());
    for k in 0..=20000 {
        let (fx, fy) = point(phi0 + (phi1 - phi0) * k as f64 / 20000.0);
        let (rr, ang) = (fx.hypot(fy), fx.atan2(fy).min(PI / z));
        if xs.last().is_none_or(|&l| rr * ang.cos() > l) {
            xs.push(rr * ang.cos());
            hs.push(rr * ang.sin());
        }
    }
    let (fx, fy) = point(phi1);
    let r_form = fx.hypot(fy).max(rb);
    for k in 0..=20000 {
        let rr = r_form + (g.tip_radius - r_form) * k as f64 / 20000.0;
        let psi = psi_b - inv((rb / rr).min(1.0).acos());
        if xs.last().is_none_or(|&l| rr * psi.cos() > l) {
            xs.push(rr * psi.cos());
            hs.push(rr * psi.sin());
        }
    }
    (xs, hs, r_form)
}

fn interp(x: &[f64], y: &[f64], at: f64) -> f64 {
    let k = x.partition_point(|v| *v < at).clamp(1, x.len() - 1);
    let t = (at - x[k - 1]) / (x[k] - x[k - 1]);
    y[k - 1] + t * (y[k] - y[k - 1])
}

#[test]
fn spur_section_matches_an_independent_rack_generation() {
    let p = pair("0.0");
    for (g, name) in [(&p.pinion, "pinion"), (&p.gear, "gear")] {
        let sec = ToothSection::from_gear(g, name).unwrap();
        let (xr, hr, r_form) = reference_circular_tip(g);
        // Same form circle: both are where the rack flank's lowest point generates.
        assert!(
            (sec.involute_start_radius - r_form).abs() < 1e-9,
            "{name}: form radius {} vs {r_form}",
            sec.involute_start_radius
        );
        let mut worst = 0.0f64;
        for (x, h) in sec.x.iter().zip(&sec.h) {
            if *x < xr[0] || *x > xr[xr.len() - 1] {
                continue;
            }
            worst = worst.max((interp(&xr, &hr, *x) - h).abs());
        }
        // Linear interpolation of the 20 000-point reference polyline: its chord
        // error is below 1e-9 m for a 4.5 mm module; 1e-8 m (0.2 % of a micron per
        // mm of module) leaves room for the root, where the fillet turns fastest.
        assert!(worst < 1e-8, "{name}: worst |Δh| = {worst:e} m");
    }
}

#[test]
fn helical_section_fillet_is_wider_than_the_circular_rack_tip_gives() {
    // In the transverse plane the normal rack's tip circle is an ellipse stretched
    // by 1/cos β along the pitch line: the fillet is wider at the root than the
    // circle of the same ρ gives (the simplification the LTCA used before).
    let p = pair("28.2024");
    let g = &p.pinion;
    let sec = ToothSection::from_gear(g, "pinion").unwrap();
    assert!(sec.root_half_angle > 0.0 && sec.root_half_angle <= PI / g.teeth as f64);
    let (xr, hr, _) = reference_circular_tip(g);
    // Low in the fillet (a fifth of the way from the root to the form circle) the
    // elliptical tip leaves more material; measured 0.11 mm for this pinion, so
    // 20 µm is a margin that still fails if the ellipse were lost.
    let x_low = sec.x[0] + 0.2 * (sec.involute_start_radius - sec.root_radius);
    let k = sec.x.partition_point(|v| *v < x_low);
    let wider = sec.h[k] - interp(&xr, &hr, sec.x[k]);
    assert!(wider > 20e-6, "fillet only {wider:e} m wider");
    // Involute part: ψ(r) = ψ_b − inv α_r exactly.
    let k = sec.x.len() - 10;
    let r = sec.x[k].hypot(sec.h[k]);
    let psi = sec.h[k].atan2(sec.x[k]);
    assert!((psi - sec.involute_half_angle(r)).abs() < 1e-12);
}
