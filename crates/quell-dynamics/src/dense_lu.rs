//! A small dense LU with partial pivoting for the k × k systems of the low-rank and
//! Schur-complement corrections (k = the damping rank or the constraint count, tens at most).

/// LU with partial pivoting of the row-major k × k `a` in place; returns the pivot rows.
pub(crate) fn lu_in_place(a: &mut [f64], k: usize) -> Vec<usize> {
    let mut pivots = vec![0; k];
    for c in 0..k {
        let p = (c..k)
            .max_by(|&i, &j| a[i * k + c].abs().total_cmp(&a[j * k + c].abs()))
            .unwrap_or(c);
        pivots[c] = p;
        if p != c {
            for j in 0..k {
                a.swap(p * k + j, c * k + j);
            }
        }
        let d = a[c * k + c];
        for i in c + 1..k {
            let f = a[i * k + c] / d;
            a[i * k + c] = f;
            for j in c + 1..k {
                a[i * k + j] -= f * a[c * k + j];
            }
        }
    }
    pivots
}

/// Solves LU x = P b in place.
pub(crate) fn lu_solve(lu: &[f64], pivots: &[usize], k: usize, b: &mut [f64]) {
    for (c, &p) in pivots.iter().enumerate() {
        b.swap(c, p);
    }
    for i in 0..k {
        let s: f64 = (0..i).map(|j| lu[i * k + j] * b[j]).sum();
        b[i] -= s;
    }
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|j| lu[i * k + j] * b[j]).sum();
        b[i] = (b[i] - s) / lu[i * k + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LU of a 3 × 3 matrix needing a pivot: the solution checked by multiplying back.
    #[test]
    fn lu_solves_a_pivoted_system() {
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0];
        let mut lu = a;
        let p = lu_in_place(&mut lu, 3);
        let b = [1.0, 2.0, 3.0];
        let mut x = b;
        lu_solve(&lu, &p, 3, &mut x);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-14, "row {i}: {r} vs {}", b[i]);
        }
    }
}
