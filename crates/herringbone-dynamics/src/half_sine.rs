//! sin x on the half wave 0 ≤ x ≤ π, for the mesh-in pulse
//! F_s = F̂ sin(π φ / w_s) (paper 000's pulse as the bench models it), written without branches or
//! calls so that the SIMD batch computes it across its lanes with the very
//! operations the scalar path performs (libm's `sin` is a call, per lane, which
//! took most of a high-speed sweep's time: there the pulse covers most of the
//! mesh period).
//!
//! Reduction by the nearest multiple of π/2 (Cody & Waite, π/2 in two parts:
//! k π/2_hi is exact for k ≤ 2 and x − k π/2_hi is exact by Sterbenz's lemma
//! over each k's interval), then the Taylor series on |r| ≤ π/4:
//! ```text
//! k = round(2x/π) ∈ {0, 1, 2},   r = (x − k π/2_hi) − k π/2_lo
//! sin x = S(r) (k = 0),  C(r) (k = 1),  −S(r) (k = 2)
//! S(r) = r − r³/3! + … − r¹⁵/15!   (next term ≤ (π/4)¹⁷/17! = 4.6e−17)
//! C(r) = 1 − r²/2! + … + r¹⁶/16!   (next term ≤ (π/4)¹⁸/18! = 2.0e−18)
//! ```
//! in Horner's form in z = r², with plain products and sums (no fused
//! multiply-adds: one result on every target). Within 2 ulp of libm's `sin`
//! over the half wave (`tests`); outside it the value is not sin x (the pulse
//! never asks there, and the batch discards such lanes).

/// π/2 to double precision, and the rest π/2 − π/2_hi.
const FRAC_PI_2_HI: f64 = std::f64::consts::FRAC_PI_2;
const FRAC_PI_2_LO: f64 = 6.123_233_995_736_766e-17;

/// (−1)ⁿ/(2n + 1)! for n = 1 … 7.
const S: [f64; 7] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];

/// (−1)ⁿ/(2n)! for n = 2 … 8.
const C: [f64; 7] = [
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// sin x for 0 ≤ x ≤ π (see the module docs).
#[inline(always)]
pub(crate) fn half_wave_sin(x: f64) -> f64 {
    let k = (x * std::f64::consts::FRAC_2_PI).round();
    let r = (x - k * FRAC_PI_2_HI) - k * FRAC_PI_2_LO;
    let z = r * r;
    let mut ps = S[6];
    let mut pc = C[6];
    for i in (0..6).rev() {
        ps = ps * z + S[i];
        pc = pc * z + C[i];
    }
    let s = r + r * (z * ps);
    let c = 1.0 - 0.5 * z + z * (z * pc);
    let v = if k == 1.0 { c } else { s };
    if k == 2.0 {
        -v
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::half_wave_sin;

    /// Distance in units in the last place between two finite doubles of one sign.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn within_two_ulp_of_libm_over_the_half_wave() {
        // A dense grid (2·10⁶ points), the reduction's boundaries π/4 and 3π/4
        // and their neighbours, and both ends. 2 ulp: the Taylor truncation is
        // < 0.5 ulp (4.6e-17 at |r| = π/4), and Horner's sums and the reduction
        // round a few times.
        let pi = std::f64::consts::PI;
        let mut xs: Vec<f64> = (0..=2_000_000).map(|i| pi * i as f64 / 2e6).collect();
        for b in [0.25 * pi, 0.75 * pi, 0.5 * pi, pi, 1e-300, 1e-8] {
            let mut x = b;
            for _ in 0..4 {
                xs.push(x);
                x = f64::from_bits(x.to_bits() + 1);
            }
            xs.push(f64::from_bits(b.to_bits() - 1));
        }
        let mut worst = (0, 0.0);
        for &x in xs.iter().filter(|&&x| x <= pi) {
            let (got, want) = (half_wave_sin(x), x.sin());
            assert!(got >= 0.0, "sin({x}) = {got}");
            let d = ulps(got, want);
            if d > worst.0 {
                worst = (d, x);
            }
        }
        assert!(worst.0 <= 2, "{} ulp at x = {}", worst.0, worst.1);
        assert_eq!(half_wave_sin(0.0), 0.0);
        assert_eq!(half_wave_sin(0.5 * pi), 1.0);
    }
}
