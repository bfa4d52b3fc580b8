//! The tolerance study's statistics: percentile estimates converge as 1/√K, the
//! distribution-free intervals cover at their level and narrow as 1/√K, Spearman's ρ
//! on closed-form cases, and `summarize` on synthetic outcomes.

use herringbone::geometry::deviation::iso1328::{self, SplitMix64};
use herringbone::geometry::deviation::GearSize;
use herringbone::tolerance::{
    binomial_cdf, convergence_ks, order_statistic_interval, quantile, quantile_with_ci, ranks,
    spearman, summarize,
};
use serde_json::json;

/// Standard normal 95th percentile and its density there.
const Z95: f64 = 1.644_853_626_951_472_2;
fn phi(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

fn normal_sample(rng: &mut SplitMix64, k: usize) -> Vec<f64> {
    let mut v: Vec<f64> = (0..k).map(|_| rng.normal()).collect();
    v.sort_by(f64::total_cmp);
    v
}

#[test]
fn percentile_error_falls_as_one_over_sqrt_k() {
    // Asymptotically Q̂(p) − ξ_p ~ N(0, p(1−p) / (K f(ξ_p)²)) (the quantile's
    // central limit theorem): for the normal's P95, √K · RMSE → √(0.0475)/φ(1.645)
    // = 2.113. 300 replications: the RMSE's relative standard error is ≈ 4 %. From
    // K = 400 on (at K = 100 the interval's upper end is x_(100), far in the tail,
    // and the asymptotic width does not hold yet).
    let mut rng = SplitMix64::new(2024);
    let reps = 300;
    let asym = (0.95f64 * 0.05).sqrt() / phi(Z95);
    let mut prev: Option<(f64, f64)> = None;
    for k in [400usize, 1600, 6400] {
        let mut se = 0.0;
        let mut width = 0.0;
        let mut covered = 0;
        for _ in 0..reps {
            let v = normal_sample(&mut rng, k);
            let q = quantile_with_ci(&v, 0.95, 0.95);
            se += (q.estimate - Z95).powi(2);
            width += q.ci_high - q.ci_low;
            if q.ci_low <= Z95 && Z95 <= q.ci_high {
                covered += 1;
            }
        }
        let rmse = (se / reps as f64).sqrt();
        let width = width / reps as f64;
        // Within 15 % of the closed form.
        assert!(
            ((rmse * (k as f64).sqrt()) / asym - 1.0).abs() < 0.15,
            "K {k}: √K·RMSE {} vs {asym}",
            rmse * (k as f64).sqrt()
        );
        // Interval width ≈ 2·1.96·√(p(1−p)/K)/f(ξ_p).
        let w_asym = 2.0 * 1.96 * asym / (k as f64).sqrt();
        assert!(
            (width / w_asym - 1.0).abs() < 0.15,
            "K {k}: width {width} vs {w_asym}"
        );
        // Coverage ≥ 95 % by construction; the binomial's 300-trial sd is 1.3 %.
        assert!(
            covered as f64 / reps as f64 > 0.92,
            "K {k}: coverage {covered}/{reps}"
        );
        if let Some((r0, w0)) = prev {
            // Four times the samples: half the error and half the width.
            assert!((r0 / rmse - 2.0).abs() < 0.3, "K {k}: ratio {}", r0 / rmse);
            assert!(
                (w0 / width - 2.0).abs() < 0.2,
                "K {k}: width ratio {}",
                w0 / width
            );
        }
        prev = Some((rmse, width));
    }
}

#[test]
fn order_statistic_interval_closed_forms() {
    // Median of n = 10: l = 2, u = 9 with coverage 1 − 2·(1 + 10)/1024 = 0.978516.
    let (l, u, c) = order_statistic_interval(10, 0.5, 0.95);
    assert_eq!((l, u), (2, 9));
    assert!((c - (1.0 - 22.0 / 1024.0)).abs() < 1e-12);
    // Too few samples for the P95: l = 4 (P(B ≤ 3) = 0.0226 ≤ 2.5 %), u would be 6 and
    // is clipped to 5, so the coverage is only P(B = 4) = 5 · 0.95⁴ · 0.05 = 0.2036.
    let (l, u, c) = order_statistic_interval(5, 0.95, 0.95);
    assert_eq!((l, u), (4, 5));
    assert!((c - 5.0 * 0.95f64.powi(4) * 0.05).abs() < 1e-12);
    // Large n stays finite (no underflow of (1 − p)^n).
    let cdf = binomial_cdf(100_000, 0.5);
    assert!((cdf[100_000] - 1.0).abs() < 1e-9);
    assert!((cdf[50_000] - 0.5).abs() < 0.01);
    let (l, u, c) = order_statistic_interval(100_000, 0.95, 0.95);
    assert!(l < 95_000 && u > 95_000 && (0.95..0.96).contains(&c));
}

#[test]
fn type7_quantile() {
    let v = [1.0, 2.0, 3.0, 4.0];
    assert_eq!(quantile(&v, 0.0), 1.0);
    assert_eq!(quantile(&v, 1.0), 4.0);
    assert_eq!(quantile(&v, 0.5), 2.5);
    assert!((quantile(&v, 0.95) - 3.85).abs() < 1e-12);
}

#[test]
fn spearman_closed_forms() {
    let x: Vec<f64> = (0..20).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|v| v.powi(3) + 1.0).collect();
    assert_eq!(spearman(&x, &y), Some(1.0));
    let z: Vec<f64> = x.iter().map(|v| -v.exp()).collect();
    assert_eq!(spearman(&x, &z), Some(-1.0));
    assert_eq!(spearman(&x, &[1.0; 20]), None);
    // Ties: mean ranks.
    assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
    // 1 − 6Σd²/(n(n²−1)) for distinct ranks: swapping two neighbours of 5 gives
    // Σd² = 2, ρ = 1 − 12/120 = 0.9.
    let r = spearman(&[1.0, 2.0, 3.0, 4.0, 5.0], &[1.0, 3.0, 2.0, 4.0, 5.0]).unwrap_or(0.0);
    assert!((r - 0.9).abs() < 1e-12);
}

#[test]
fn convergence_prefixes() {
    assert_eq!(convergence_ks(1000), vec![10, 20, 50, 100, 200, 500, 1000]);
    assert_eq!(convergence_ks(7), vec![7]);
    assert_eq!(convergence_ks(120), vec![10, 20, 50, 100, 120]);
}

fn sizes() -> [GearSize; 2] {
    let g = |z: u32| GearSize {
        teeth: z,
        reference_diameter: z as f64 * 0.006 / 24.43f64.to_radians().cos(),
        normal_module: 0.006,
        half_face_width: 0.075,
    };
    [g(17), g(44)]
}

#[test]
fn summarize_finds_the_driving_deviation() {
    // A synthetic analysis whose "RMS" is the pinion's runout plus noise: the rank
    // correlation must single out pinion_Fr, and percentiles must bracket.
    let (grade, seed) = (6u8, 3u64);
    let mut rng = SplitMix64::new(9);
    let pts: Vec<_> = (0..400u64)
        .map(|s| {
            let d = iso1328::draw(sizes(), grade, seed, s);
            let fr = 2.0 * d.pinion.runout.eccentricity * 1e6;
            let v = json!({
                "rms_mesh_acceleration_m_s2": 50.0 + fr + 0.5 * rng.normal(),
                "dynamic_factor": 1.1,
            });
            (s, Ok(v))
        })
        .chain(std::iter::once((400u64, Err("solver failed".to_string()))))
        .collect();
    let s = summarize("synthetic", grade, seed, sizes(), &pts);
    assert_eq!(s.failed.len(), 1);
    assert_eq!(s.rows.len(), 400);
    let rms = &s.outputs[0];
    assert_eq!(rms.key, "rms_mesh_acceleration_m_s2");
    let q = &rms.quantiles;
    assert!(q[0].estimate < q[1].estimate && q[1].estimate < q[2].estimate);
    assert!(q
        .iter()
        .all(|q| q.ci_low <= q.estimate && q.estimate <= q.ci_high));
    let best = s
        .correlations
        .iter()
        .filter(|c| c.output == rms.key)
        .max_by(|a, b| {
            a.spearman
                .unwrap_or(0.0)
                .abs()
                .total_cmp(&b.spearman.unwrap_or(0.0).abs())
        })
        .map(|c| (c.feature.clone(), c.spearman.unwrap_or(0.0)));
    let (f, r) = best.unwrap_or_default();
    assert_eq!(f, "pinion_Fr");
    assert!(r > 0.9, "ρ {r}");
    // Independent features stay inside the 5 % band (allow 3× for 12 tries).
    for c in s
        .correlations
        .iter()
        .filter(|c| c.output == rms.key && c.feature != "pinion_Fr")
    {
        assert!(
            c.spearman.unwrap_or(0.0).abs() < 3.0 * s.significance_5pct,
            "{c:?}"
        );
    }
    // A constant output has no correlation.
    assert!(s
        .correlations
        .iter()
        .filter(|c| c.output == "dynamic_factor")
        .all(|c| c.spearman.is_none()));
    // The rendering holds every part and is finite.
    let text = herringbone::tolerance::report::text(&s);
    assert!(text.contains("pinion_Fr") && text.contains("P95"));
    assert!(herringbone::tolerance::report::json(&s).is_ok());
    let svg = herringbone::tolerance::report::convergence_svg(&s).unwrap_or_default();
    assert!(svg.contains("<svg"));
    // One shared legend in its own data-free panel: a legend inside a panel covers
    // data wherever it goes (report::tolerance::convergence_svg).
    assert_eq!(svg.matches("P95: 95 % CI (outline)").count(), 1);
    assert!(svg.contains("line styles of every panel"));
}
