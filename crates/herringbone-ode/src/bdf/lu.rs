//! The dense LU of the Newton matrix I − cJ: partial pivoting, on the
//! workspace (a few to a few tens of states, where a hand-written LU beats any
//! general library).

#![allow(clippy::needless_range_loop)]

use super::Bdf;

impl Bdf {
    /// LU of I − cJ with partial pivoting, in place.
    pub(super) fn factor(&mut self, c: f64) -> bool {
        let n = self.n;
        self.stats.lu_decompositions += 1;
        let a = &mut self.lu;
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = -c * self.jac[i * n + j];
            }
            a[i * n + i] += 1.0;
        }
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let l = a[i * n + k] * inv;
                a[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= l * a[k * n + j];
                    }
                }
            }
        }
        true
    }

    /// Solve (LU) x = b in place.
    ///
    /// [`Bdf::factor`] swaps whole rows (the multipliers of earlier columns too, as
    /// LAPACK's `getrf`), so the stored L belongs to the fully permuted matrix: all
    /// interchanges are applied to b first (`laswp`), then L and U are solved. (Applying
    /// each interchange just before its column's elimination is the LINPACK convention,
    /// where earlier multipliers are not swapped; mixing the two gives a wrong solution
    /// as soon as a later pivot moves a row with stored multipliers — which a system of
    /// a few states never does, and the 14-state bushing model does at every contact.)
    pub(super) fn solve_lu(lu: &[f64], piv: &[usize], n: usize, b: &mut [f64]) {
        for k in 0..n {
            let p = piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for k in 0..n {
            let bk = b[k];
            if bk != 0.0 {
                for i in k + 1..n {
                    b[i] -= lu[i * n + k] * bk;
                }
            }
        }
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..n {
                s -= lu[k * n + j] * b[j];
            }
            b[k] = s / lu[k * n + k];
        }
    }
}
