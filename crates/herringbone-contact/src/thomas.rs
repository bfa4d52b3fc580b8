//! The symmetric tridiagonal solver of the LTCA's face coupling (Thomas algorithm).
//!
//! K = diag(d) − κ (off-diagonals) is the finite-difference Winkler–Pasternak
//! stiffness of one tooth along the face ([`crate::ltca`]); it is diagonally dominant
//! (d_i ≥ 2κ at interior slices, d_i ≥ κ at the free ends, plus the positive Winkler
//! term), so the elimination needs no pivoting and is stable.

/// Solve K x = rhs for the symmetric tridiagonal K = diag(d) − κ (off-diagonals),
/// with the Thomas algorithm (K is diagonally dominant: no pivoting needed).
pub fn thomas_factor(d: &[f64], kappa: f64, cp: &mut [f64], den: &mut [f64]) {
    let n = d.len();
    den[0] = d[0];
    cp[0] = -kappa / d[0];
    for i in 1..n {
        den[i] = d[i] + kappa * cp[i - 1];
        cp[i] = -kappa / den[i];
    }
}

/// Solve K x = rhs in place with the factors of [`thomas_factor`]; the right-hand
/// side is the unit vector at `start`, so the forward sweep starts there.
pub fn thomas_unit(kappa: f64, cp: &[f64], den: &[f64], start: usize, x: &mut [f64]) {
    let n = cp.len();
    x.iter_mut().for_each(|v| *v = 0.0);
    x[start] = 1.0 / den[start];
    for i in start + 1..n {
        x[i] = kappa * x[i - 1] / den[i];
    }
    for i in (0..n - 1).rev() {
        x[i] -= cp[i] * x[i + 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_columns_solve_the_tridiagonal_system() {
        let d = [3.0, 4.5, 5.0, 4.0, 2.5];
        let kappa = 1.2;
        let n = d.len();
        let (mut cp, mut den, mut x) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        thomas_factor(&d, kappa, &mut cp, &mut den);
        for start in 0..n {
            thomas_unit(kappa, &cp, &den, start, &mut x);
            for i in 0..n {
                let mut r = d[i] * x[i];
                if i > 0 {
                    r -= kappa * x[i - 1];
                }
                if i + 1 < n {
                    r -= kappa * x[i + 1];
                }
                let want = if i == start { 1.0 } else { 0.0 };
                // Rounding of a 5×5 diagonally dominant solve only.
                assert!((r - want).abs() < 1e-14, "start {start}, row {i}: {r}");
            }
        }
    }
}
