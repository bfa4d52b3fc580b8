//! Potential-energy compliances of one tooth slice (per unit face width) and the
//! Hertzian contact compliance.
//!
//! For a normal force F at the contact point (x_F, h_F) of a slice of width L, with
//! load angle α_F between the force and the perpendicular to the tooth centreline,
//! the beam is integrated from the root circle (x₀) to x_F (Yang & Lin 1987; Tian
//! 2004; Chen & Shao 2011):
//!
//! * bending   1/k_b = ∫ [cos α_F (x_F − x) − sin α_F h_F]² / (E′ I_x) dx,  I_x = (2h)³ L / 12
//! * shear     1/k_s = ∫ 1.2 cos² α_F / (G A_x) dx,                           A_x = 2 h L
//! * axial     1/k_a = ∫ sin² α_F / (E′ A_x) dx
//! * fillet foundation (Sainsot, Velex & Duverger 2004, J. Mech. Des. 126:748):
//!   1/k_f = cos² α_F / (E L) · [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan² α_F)],
//!   X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F, h_f = r_f / r_int,
//!   u_f the distance from the root circle to where the load line cuts the
//!   centreline, S_f = 2 r_f θ_f the tooth thickness at the root circle.
//!
//! The integrals are evaluated on the sampled section (`profile`) by the trapezoid
//! rule on running sums of ∫h⁻³, ∫x h⁻³, ∫x² h⁻³ and ∫h⁻¹, so that the compliance for
//! any load point costs O(log n). E′ = E/(1 − ν²) (plane strain, wide-faced teeth,
//! as Cornell 1981 and Chen & Shao 2011 use for b/m ≫ 1); the plane-stress variant
//! (E′ = E) is what Tian's closed form uses and is selectable for that comparison.
//!
//! Hertzian contact: either the load-independent line-contact stiffness of Yang &
//! Lin (1987), 1/k_h = 2/(π E* L) (= 4(1 − ν²)/(π E L) for equal materials), or
//! Weber & Banaschek's (1953) load-dependent approach of each surface to its tooth
//! centreline, w_i = 2 q (1 − ν_i²)/(π E_i) [ln(2 h_i / a) − ν_i / (2 (1 − ν_i))],
//! q the load per unit length of contact line, a = √(4 q R / (π E*)) the Hertzian
//! half-width, R the relative radius of curvature in the normal plane.

use crate::profile::ToothSection;

/// Sainsot, Velex & Duverger (2004), Table 2: rows L*, M*, P*, Q*; columns A..F.
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Largest h_f = r_f / r_int used in Sainsot's polynomial: a solid blank (no bore)
/// is treated as a very deep body; beyond this the fitted polynomial is not used.
pub const MAX_SAINSOT_HF: f64 = 7.0;

/// Sainsot's coefficients (L*, M*, P*, Q*) for θ_f (rad) and h_f.
pub fn sainsot_coefficients(theta_f: f64, h_f: f64) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (o, c) in out.iter_mut().zip(SAINSOT.iter()) {
        *o = c[0] / (theta_f * theta_f)
            + c[1] * h_f * h_f
            + c[2] * h_f / theta_f
            + c[3] / theta_f
            + c[4] * h_f
            + c[5];
    }
    out
}

/// Running integrals over a sampled tooth section.
#[derive(Debug, Clone)]
pub struct SectionIntegrals {
    x0: f64,
    x: Vec<f64>,
    h: Vec<f64>,
    i0: Vec<f64>,
    i1: Vec<f64>,
    i2: Vec<f64>,
    j0: Vec<f64>,
}

/// The compliance parts of one slice, per unit face width (m²/N · m = m/N times m).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SliceCompliance {
    pub bending: f64,
    pub shear: f64,
    pub axial: f64,
    pub foundation: f64,
}

impl SliceCompliance {
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// Elastic constants used for one gear's tooth.
#[derive(Debug, Clone, Copy)]
pub struct ToothElastic {
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    /// Plane strain (E′ = E/(1 − ν²)) for the beam terms; plane stress otherwise.
    pub plane_strain: bool,
    /// Inner radius of the elastic body under the teeth r_int (m) for Sainsot's
    /// term; `None` leaves the fillet-foundation term out.
    pub body_inner_radius: Option<f64>,
}

impl SectionIntegrals {
    pub fn new(sec: &ToothSection) -> Self {
        let n = sec.x.len();
        let x0 = sec.x[0];
        let mut i0 = vec![0.0; n];
        let mut i1 = vec![0.0; n];
        let mut i2 = vec![0.0; n];
        let mut j0 = vec![0.0; n];
        for k in 1..n {
            let (xa, xb) = (sec.x[k - 1] - x0, sec.x[k] - x0);
            let (ha, hb) = (sec.h[k - 1], sec.h[k]);
            let dx = xb - xa;
            let (fa, fb) = (ha.powi(-3), hb.powi(-3));
            i0[k] = i0[k - 1] + 0.5 * dx * (fa + fb);
            i1[k] = i1[k - 1] + 0.5 * dx * (fa * xa + fb * xb);
            i2[k] = i2[k - 1] + 0.5 * dx * (fa * xa * xa + fb * xb * xb);
            j0[k] = j0[k - 1] + 0.5 * dx * (1.0 / ha + 1.0 / hb);
        }
        SectionIntegrals {
            x0,
            x: sec.x.clone(),
            h: sec.h.clone(),
            i0,
            i1,
            i2,
            j0,
        }
    }

    /// (I0, I1, I2, J0) from the root to centreline position x (absolute).
    fn running(&self, x: f64) -> [f64; 4] {
        let n = self.x.len();
        if x <= self.x[0] {
            return [0.0; 4];
        }
        let k = match self.x.binary_search_by(|v| v.total_cmp(&x)) {
            Ok(k) => return [self.i0[k], self.i1[k], self.i2[k], self.j0[k]],
            Err(k) => k.min(n - 1),
        };
        let (xa, xb) = (self.x[k - 1], self.x[k]);
        let t = ((x - xa) / (xb - xa)).clamp(0.0, 1.0);
        let hx = self.h[k - 1] + t * (self.h[k] - self.h[k - 1]);
        let (xa0, xx0) = (xa - self.x0, x - self.x0);
        let dx = x - xa;
        let (fa, fb) = (self.h[k - 1].powi(-3), hx.powi(-3));
        [
            self.i0[k - 1] + 0.5 * dx * (fa + fb),
            self.i1[k - 1] + 0.5 * dx * (fa * xa0 + fb * xx0),
            self.i2[k - 1] + 0.5 * dx * (fa * xa0 * xa0 + fb * xx0 * xx0),
            self.j0[k - 1] + 0.5 * dx * (1.0 / self.h[k - 1] + 1.0 / hx),
        ]
    }

    /// Compliance per unit width of a slice loaded at (x_F, h_F) with load angle α_F.
    pub fn compliance_at(
        &self,
        sec: &ToothSection,
        el: &ToothElastic,
        x_f: f64,
        h_f: f64,
        alpha_f: f64,
    ) -> SliceCompliance {
        let e = el.youngs_modulus;
        let nu = el.poisson_ratio;
        let e_beam = if el.plane_strain {
            e / (1.0 - nu * nu)
        } else {
            e
        };
        let g = e / (2.0 * (1.0 + nu));
        let [i0, i1, i2, j0] = self.running(x_f);
        let xf = x_f - self.x0;
        let (sa, ca) = alpha_f.sin_cos();
        // I_x = (2h)³/12 per unit width → 12/(8 h³) = 1.5/h³.
        let bending = 1.5 / e_beam
            * (ca * ca * (xf * xf * i0 - 2.0 * xf * i1 + i2)
                - 2.0 * sa * ca * h_f * (xf * i0 - i1)
                + sa * sa * h_f * h_f * i0);
        let shear = 1.2 * ca * ca / (2.0 * g) * j0;
        let axial = sa * sa / (2.0 * e_beam) * j0;
        let foundation = match el.body_inner_radius {
            Some(r_int) => {
                let rf = sec.root_radius;
                let hf = if r_int > 0.0 {
                    (rf / r_int).min(MAX_SAINSOT_HF)
                } else {
                    MAX_SAINSOT_HF
                };
                let th = sec.root_half_angle;
                let [l, m, p, q] = sainsot_coefficients(th, hf);
                let uf = x_f - h_f * alpha_f.tan() - rf;
                let sf = 2.0 * rf * th;
                let ratio = uf / sf;
                ca * ca / e
                    * (l * ratio * ratio + m * ratio + p * (1.0 + q * alpha_f.tan().powi(2)))
            }
            None => 0.0,
        };
        SliceCompliance {
            bending,
            shear,
            axial,
            foundation,
        }
    }

    /// Compliance per unit width for a load on the involute at radius r.
    pub fn compliance_at_radius(
        &self,
        sec: &ToothSection,
        el: &ToothElastic,
        r: f64,
    ) -> SliceCompliance {
        let psi = sec.involute_half_angle(r);
        let alpha_r = (sec.base_radius / r).min(1.0).acos();
        self.compliance_at(sec, el, r * psi.cos(), r * psi.sin(), alpha_r - psi)
    }
}

/// One gear's slice compliance and half-thickness tabulated against the roll length
/// t = √(r² − r_b²) of the contact point, for fast lookup in the position loop.
#[derive(Debug, Clone)]
pub struct ComplianceTable {
    t0: f64,
    dt: f64,
    /// Tooth compliance per unit width (m²/N), transverse direction.
    c: Vec<f64>,
    /// Half-thickness at the contact point (m), Weber's h.
    h: Vec<f64>,
    /// The parts at the pitch-ish middle of the table, for reports.
    pub parts_mid: SliceCompliance,
}

impl ComplianceTable {
    /// Tabulate over the involute from `r_lo` to the tip.
    pub fn new(sec: &ToothSection, el: &ToothElastic, r_lo: f64, n: usize) -> Self {
        let integ = SectionIntegrals::new(sec);
        let rb = sec.base_radius;
        let r_lo = r_lo.max(sec.involute_start_radius).min(sec.tip_radius);
        let t0 = (r_lo * r_lo - rb * rb).max(0.0).sqrt();
        let t1 = (sec.tip_radius * sec.tip_radius - rb * rb).sqrt();
        let dt = (t1 - t0) / (n - 1) as f64;
        let mut c = Vec::with_capacity(n);
        let mut h = Vec::with_capacity(n);
        let mut parts_mid = SliceCompliance::default();
        for k in 0..n {
            let t = t0 + dt * k as f64;
            let r = (rb * rb + t * t).sqrt();
            let parts = integ.compliance_at_radius(sec, el, r);
            if k == n / 2 {
                parts_mid = parts;
            }
            c.push(parts.total());
            h.push(r * sec.involute_half_angle(r).sin());
        }
        ComplianceTable {
            t0,
            dt,
            c,
            h,
            parts_mid,
        }
    }

    #[inline]
    fn lookup(&self, v: &[f64], t: f64) -> f64 {
        let n = v.len();
        if self.dt <= 0.0 {
            return v[0];
        }
        let u = ((t - self.t0) / self.dt).clamp(0.0, (n - 1) as f64);
        let k = (u as usize).min(n - 2);
        let f = u - k as f64;
        v[k] + f * (v[k + 1] - v[k])
    }

    /// Compliance per unit width (m²/N) at roll length t (clamped to the flank).
    #[inline]
    pub fn compliance(&self, t: f64) -> f64 {
        self.lookup(&self.c, t)
    }

    /// Half-thickness (m) at roll length t.
    #[inline]
    pub fn half_thickness(&self, t: f64) -> f64 {
        self.lookup(&self.h, t)
    }
}

/// The contact law between the flanks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactLaw {
    /// Weber & Banaschek, load dependent.
    Weber,
    /// Yang & Lin's constant line-contact stiffness (linear in E).
    Linear,
}

/// Elastic data of the contact of two flanks.
#[derive(Debug, Clone, Copy)]
pub struct ContactElastic {
    pub e1: f64,
    pub nu1: f64,
    pub e2: f64,
    pub nu2: f64,
}

impl ContactElastic {
    /// E* with 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂.
    pub fn e_star(&self) -> f64 {
        1.0 / ((1.0 - self.nu1 * self.nu1) / self.e1 + (1.0 - self.nu2 * self.nu2) / self.e2)
    }

    /// Normal approach (m) of a line contact carrying `q` N per metre of contact line,
    /// relative radius of curvature `r_rel`, half-thicknesses h1, h2 (Weber), or the
    /// linear law.
    #[inline]
    pub fn approach(&self, law: ContactLaw, q: f64, r_rel: f64, h1: f64, h2: f64) -> f64 {
        match law {
            ContactLaw::Linear => 2.0 * q / (std::f64::consts::PI * self.e_star()),
            ContactLaw::Weber => {
                if q <= 0.0 {
                    return 0.0;
                }
                let a = (4.0 * q * r_rel / (std::f64::consts::PI * self.e_star())).sqrt();
                let part = |e: f64, nu: f64, h: f64| {
                    // Beyond a = 2h e^{-…} the log would turn negative: the contact
                    // zone is then as wide as the tooth and Weber's formula no longer
                    // applies; keep a small positive bracket instead.
                    let br = ((2.0 * h / a).ln() - nu / (2.0 * (1.0 - nu))).max(0.05);
                    2.0 * q * (1.0 - nu * nu) / (std::f64::consts::PI * e) * br
                };
                part(self.e1, self.nu1, h1) + part(self.e2, self.nu2, h2)
            }
        }
    }

    /// dδ/dq of [`Self::approach`] (m² / N): the tangent for Newton's method.
    #[inline]
    pub fn approach_slope(&self, law: ContactLaw, q: f64, r_rel: f64, h1: f64, h2: f64) -> f64 {
        match law {
            ContactLaw::Linear => 2.0 / (std::f64::consts::PI * self.e_star()),
            ContactLaw::Weber => {
                let a =
                    (4.0 * q.max(1e-300) * r_rel / (std::f64::consts::PI * self.e_star())).sqrt();
                let part = |e: f64, nu: f64, h: f64| {
                    let br = (2.0 * h / a).ln() - nu / (2.0 * (1.0 - nu));
                    // d/dq [q ln(1/a)] = ln(1/a) − 1/2; on the clamped branch the law is linear.
                    let d = if br > 0.05 {
                        (br - 0.5).max(0.05)
                    } else {
                        0.05
                    };
                    2.0 * (1.0 - nu * nu) / (std::f64::consts::PI * e) * d
                };
                part(self.e1, self.nu1, h1) + part(self.e2, self.nu2, h2)
            }
        }
    }

    /// Maximum Hertzian pressure p₀ = √(q E* / (π R)) (Pa).
    #[inline]
    pub fn max_pressure(&self, q: f64, r_rel: f64) -> f64 {
        if q <= 0.0 {
            0.0
        } else {
            (q * self.e_star() / (std::f64::consts::PI * r_rel)).sqrt()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss–Legendre on [a, b] with `m` panels of 5 points.
    fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, m: usize) -> f64 {
        let xs = [
            0.0,
            -0.538_469_310_105_683_1,
            0.538_469_310_105_683_1,
            -0.906_179_845_938_664,
            0.906_179_845_938_664,
        ];
        let ws = [
            0.568_888_888_888_888_9,
            0.478_628_670_499_366_5,
            0.478_628_670_499_366_5,
            0.236_926_885_056_189_1,
            0.236_926_885_056_189_1,
        ];
        let h = (b - a) / m as f64;
        let mut s = 0.0;
        for k in 0..m {
            let c = a + h * (k as f64 + 0.5);
            for (x, w) in xs.iter().zip(ws.iter()) {
                s += w * f(c + 0.5 * h * x) * 0.5 * h;
            }
        }
        s
    }

    /// The spur involute tooth rooted at the base circle against the closed-form
    /// potential-energy integrals of Tian (2004) (also Wu, Zuo & Parey 2008, Eqs. 5–7),
    /// written in the angle parameter α ∈ [−α₁, α₂].
    #[test]
    fn involute_tooth_matches_tian_closed_form() {
        let (z, m, a0) = (19.0, 3.2e-3, 20f64.to_radians());
        let rb = 0.5 * z * m * a0.cos();
        let ra = 0.5 * z * m + m;
        let alpha2 = std::f64::consts::PI / (2.0 * z) + inv(a0);
        let sec = ToothSection::involute_from_base(rb, ra, alpha2);
        let integ = SectionIntegrals::new(&sec);
        let (e, nu) = (2.068e11, 0.3);
        let el = ToothElastic {
            youngs_modulus: e,
            poisson_ratio: nu,
            plane_strain: false,
            body_inner_radius: None,
        };
        for &rr in &[0.5 * z * m, 0.5 * z * m + 0.6 * m, ra - 0.05 * m, rb * 1.04] {
            let c = integ.compliance_at_radius(&sec, &el, rr);
            let alpha_r = (rb / rr).acos();
            let alpha1 = alpha_r.tan() - alpha2;
            let den = |a: f64| a.sin() + (alpha2 - a) * a.cos();
            let kb = gauss(
                |a| {
                    3.0 * (1.0 + alpha1.cos() * ((alpha2 - a) * a.sin() - a.cos())).powi(2)
                        * (alpha2 - a)
                        * a.cos()
                        / (2.0 * e * den(a).powi(3))
                },
                -alpha1,
                alpha2,
                400,
            );
            let ks = gauss(
                |a| 1.2 * (1.0 + nu) * (alpha2 - a) * a.cos() * alpha1.cos().powi(2) / (e * den(a)),
                -alpha1,
                alpha2,
                400,
            );
            let ka = gauss(
                |a| (alpha2 - a) * a.cos() * alpha1.sin().powi(2) / (2.0 * e * den(a)),
                -alpha1,
                alpha2,
                400,
            );
            // 2e-4: trapezoid rule on 1200 involute samples (O(Δ²)); Tian's integrals by
            // 2000-point Gauss–Legendre are exact to rounding.
            assert!(
                (c.bending / kb - 1.0).abs() < 2e-4,
                "r={rr}: bending {} vs {}",
                c.bending,
                kb
            );
            assert!(
                (c.shear / ks - 1.0).abs() < 2e-4,
                "r={rr}: shear {} vs {}",
                c.shear,
                ks
            );
            assert!(
                (c.axial / ka - 1.0).abs() < 2e-4,
                "r={rr}: axial {} vs {}",
                c.axial,
                ka
            );
        }
    }

    use herringbone_core::involute::inv;

    #[test]
    fn weber_approach_grows_slower_than_load_and_linear_law_is_linear() {
        let ce = ContactElastic {
            e1: 2.1e11,
            nu1: 0.3,
            e2: 2.1e11,
            nu2: 0.3,
        };
        let w1 = ce.approach(ContactLaw::Weber, 1e5, 0.01, 0.004, 0.004);
        let w2 = ce.approach(ContactLaw::Weber, 2e5, 0.01, 0.004, 0.004);
        assert!(w2 < 2.0 * w1 && w2 > 1.5 * w1, "{w1} {w2}");
        let l1 = ce.approach(ContactLaw::Linear, 1e5, 0.01, 0.004, 0.004);
        let l2 = ce.approach(ContactLaw::Linear, 2e5, 0.01, 0.004, 0.004);
        assert!((l2 / l1 - 2.0).abs() < 1e-12);
        // Yang & Lin for equal materials: 4(1 − ν²)/(π E) per unit length.
        assert!((l1 / 1e5 - 4.0 * (1.0 - 0.09) / (std::f64::consts::PI * 2.1e11)).abs() < 1e-25);
    }
}
