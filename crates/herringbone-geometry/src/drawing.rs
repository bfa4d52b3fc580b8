//! The tooth-pair drawing: the meshing pair at the working centre distance in the
//! transverse section, a few rack-generated teeth each, with the line of action
//! T₁T₂, the base circles and the limit points A, C, E of the path of contact.
//!
//! Pinion centre at the origin, gear centre at (a_w, 0); every polyline in mm.
//! The middle pinion tooth's flank passes through the pitch point C = (r_w1, 0)
//! from above and the gear tooth meets it from below. The line of action starts at
//! T₁ = r_b1 (cos α_wt, sin α_wt) with direction (sin α_wt, −cos α_wt).
//! `herringbone-report` plots it.

use crate::pair::{Gear, GearPair};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A polyline (mm).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Polyline {
    /// x (mm).
    pub x: Vec<f64>,
    /// y (mm).
    pub y: Vec<f64>,
}

/// A named point of the path of contact drawn as a small cross.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Legend entry, e.g. "C: pitch point".
    pub name: String,
    /// The cross (two strokes joined through the point), mm.
    pub cross: Polyline,
}

/// Everything the tooth-pair drawing shows, in the order it is drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshDrawing {
    /// Three pinion teeth joined by root arcs.
    pub pinion_teeth: Polyline,
    /// Five gear teeth joined by root arcs.
    pub gear_teeth: Polyline,
    /// T₁ → T₂.
    pub line_of_action: Polyline,
    /// A (start of contact), C (pitch point), E (end of contact).
    pub limit_points: Vec<Marker>,
    /// Arc of the pinion's base circle (±2 pitches about the centre line).
    pub pinion_base_circle: Polyline,
    /// Arc of the gear's base circle.
    pub gear_base_circle: Polyline,
}

/// Polyline of `count` consecutive teeth of gear `g` about centre `cx`, the middle
/// tooth's centreline at angle `theta0`, joined by root-circle arcs.
fn teeth(g: &Gear, cx: f64, theta0: f64, count: i32) -> Polyline {
    let tp = g.tooth_profile();
    let n = 60;
    let pitch = 2.0 * PI / g.teeth as f64;
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let mut push = |r: f64, a: f64| {
        xs.push((cx + r * a.cos()) * 1e3);
        ys.push(r * a.sin() * 1e3);
    };
    let radii: Vec<f64> = (0..=n)
        .map(|i| g.root_radius + (g.tip_radius - g.root_radius) * i as f64 / n as f64)
        .collect();
    let half = count / 2;
    for k in -half..=half {
        let th = theta0 + k as f64 * pitch;
        for &r in &radii {
            push(r, th - tp.half_angle(r));
        }
        let psi_a = tp.half_angle(g.tip_radius);
        for i in 1..10 {
            push(g.tip_radius, th - psi_a + 2.0 * psi_a * i as f64 / 10.0);
        }
        for &r in radii.iter().rev() {
            push(r, th + tp.half_angle(r));
        }
        if k < half {
            let a0 = th + tp.half_angle(g.root_radius);
            let a1 = th + pitch - tp.half_angle(g.root_radius);
            for i in 1..10 {
                push(g.root_radius, a0 + (a1 - a0) * i as f64 / 10.0);
            }
        }
    }
    Polyline { x: xs, y: ys }
}

fn arc(r: f64, cx: f64, a0: f64, a1: f64) -> Polyline {
    let (x, y) = (0..=100)
        .map(|i| {
            let t = a0 + (a1 - a0) * i as f64 / 100.0;
            ((cx + r * t.cos()) * 1e3, r * t.sin() * 1e3)
        })
        .unzip();
    Polyline { x, y }
}

impl MeshDrawing {
    /// The drawing of `p` (module docs).
    pub fn new(p: &GearPair) -> MeshDrawing {
        let a = p.center_distance;
        let awt = p.working_transverse_pressure_angle;
        let th1 = p
            .pinion
            .tooth_profile()
            .half_angle(p.pinion.working_pitch_radius);
        let th2 = PI
            + p.gear
                .tooth_profile()
                .half_angle(p.gear.working_pitch_radius);
        let pinion_teeth = teeth(&p.pinion, 0.0, th1, 3);
        let gear_teeth = teeth(&p.gear, a, th2, 5);
        let rb1 = p.pinion.base_radius;
        let t1 = (rb1 * awt.cos(), rb1 * awt.sin());
        let pt = |d: f64| ((t1.0 + d * awt.sin()) * 1e3, (t1.1 - d * awt.cos()) * 1e3);
        let poc = p.path_of_contact();
        let (t1m, t2m) = (pt(0.0), pt(poc.line_of_action_length));
        let line_of_action = Polyline {
            x: vec![t1m.0, t2m.0],
            y: vec![t1m.1, t2m.1],
        };
        // Crosses visible at any scale: 2 % of T₁T₂.
        let size = 0.02 * poc.line_of_action_length * 1e3;
        let limit_points = [
            ("A: start of contact", poc.start),
            ("C: pitch point", poc.pitch_point),
            ("E: end of contact", poc.end),
        ]
        .into_iter()
        .map(|(name, d)| {
            let (x, y) = pt(d);
            Marker {
                name: name.to_string(),
                cross: Polyline {
                    x: vec![x - size, x + size, x, x, x],
                    y: vec![y, y, y, y - size, y + size],
                },
            }
        })
        .collect();
        let span1 = 2.0 * 2.0 * PI / p.pinion.teeth as f64;
        let span2 = 2.0 * 2.0 * PI / p.gear.teeth as f64;
        MeshDrawing {
            pinion_teeth,
            gear_teeth,
            line_of_action,
            limit_points,
            pinion_base_circle: arc(p.pinion.base_radius, 0.0, -span1, span1),
            gear_base_circle: arc(p.gear.base_radius, a, PI - span2, PI + span2),
        }
    }
}
