//! Rescaling the modified divided differences D for a step-size change:
//! D ← (R(ρ) U)ᵀ D (Shampine & Reichelt 1997; SciPy's `change_D`).

#![allow(clippy::needless_range_loop)]

use super::Bdf;

impl Bdf {
    /// The matrix R(factor) of Shampine–Reichelt (order+1 square), into `out`.
    pub(super) fn compute_r(order: usize, factor: f64, out: &mut [f64; 36]) {
        let m = order + 1;
        // M[0][j] = 1, M[i][j] = (i − 1 − factor j) / i for i, j ≥ 1; R = cumprod over rows.
        for j in 0..m {
            out[j] = 1.0;
        }
        for i in 1..m {
            for j in 0..m {
                let mij = if j == 0 {
                    // Column 0 of M (j index 0 ↔ J = 0 not used: SciPy's M has shape (order+1)²
                    // with I = 1..order, J = 1..order placed in M[1:, 1:]; M[1:, 0] = 0.
                    0.0
                } else {
                    (i as f64 - 1.0 - factor * j as f64) / i as f64
                };
                out[i * m + j] = out[(i - 1) * m + j] * mij;
            }
        }
    }

    /// Rescale D for a step-size change by `factor` at the current order.
    pub(super) fn change_d(&mut self, factor: f64) {
        let order = self.order;
        let m = order + 1;
        let n = self.n;
        let mut r = [0.0; 36];
        let mut u = [0.0; 36];
        Self::compute_r(order, factor, &mut r);
        Self::compute_r(order, 1.0, &mut u);
        // RU = R U; D[:m] ← RUᵀ D[:m].
        let mut ru = [0.0; 36];
        for i in 0..m {
            for j in 0..m {
                let mut s = 0.0;
                for k in 0..m {
                    s += r[i * m + k] * u[k * m + j];
                }
                ru[i * m + j] = s;
            }
        }
        for i in 0..m {
            for c in 0..n {
                let mut s = 0.0;
                for k in 0..m {
                    s += ru[k * m + i] * self.d[k * n + c];
                }
                self.d_tmp[i * n + c] = s;
            }
        }
        self.d[..m * n].copy_from_slice(&self.d_tmp[..m * n]);
    }
}
