//! `LDLᵀ` solve of a small symmetric positive-definite system, fully unrolled
//! by the compiler for fixed `N` and free of square roots: the forward
//! dynamics' one linear solve, where nalgebra's generic Cholesky cost more
//! than building the matrix.

use nalgebra::{SMatrix, SVector};

/// Solves `M x = b` for symmetric positive-definite `M` (only its lower
/// triangle is read). `None` if a pivot is not positive (or not finite):
/// `M` is then numerically not positive definite.
#[inline(always)]
pub fn solve_spd<const N: usize>(m: &SMatrix<f64, N, N>, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
    // M = L D Lᵀ with unit lower-triangular L, stored in place of the lower triangle.
    // Every loop runs over 0..N with the triangular bound as a condition: the trip
    // counts are then constants, the nest unrolls completely and the conditions fold
    // away (with `0..j` bounds LLVM kept the loops). Same operations in the same order.
    let mut l = [[0.0f64; N]; N];
    let mut d = [0.0f64; N];
    let mut d_inv = [0.0f64; N];
    for j in 0..N {
        let mut dj = m[(j, j)];
        for k in 0..N {
            if k < j {
                dj -= l[j][k] * l[j][k] * d[k];
            }
        }
        // Rejects NaN too (the comparison is false).
        if !(dj > 0.0 && dj < f64::INFINITY) {
            return None;
        }
        d[j] = dj;
        let inv = 1.0 / dj;
        d_inv[j] = inv;
        for i in 0..N {
            if i > j {
                let mut v = m[(i, j)];
                for k in 0..N {
                    if k < j {
                        v -= l[i][k] * l[j][k] * d[k];
                    }
                }
                l[i][j] = v * inv;
            }
        }
    }
    // L y = b, D z = y, Lᵀ x = z.
    let mut x = [0.0f64; N];
    for i in 0..N {
        let mut v = b[i];
        for k in 0..N {
            if k < i {
                v -= l[i][k] * x[k];
            }
        }
        x[i] = v;
    }
    // Multiplying by the reciprocals of the factorisation keeps six divisions off the critical path.
    for i in 0..N {
        x[i] *= d_inv[i];
    }
    for ii in 0..N {
        let i = N - 1 - ii;
        let mut v = x[i];
        for k in 0..N {
            if k > i {
                v -= l[k][i] * x[k];
            }
        }
        x[i] = v;
    }
    Some(SVector::<f64, N>::from(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Vector6};

    #[test]
    fn solves_random_spd_systems() {
        let mut seed = 1u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..1000 {
            let a = Matrix6::from_fn(|_, _| rnd());
            let m = a * a.transpose() + Matrix6::identity() * 0.1;
            let b = Vector6::from_fn(|_, _| rnd());
            let x = solve_spd(&m, &b).unwrap();
            let reference = m.cholesky().unwrap().solve(&b);
            assert!((x - reference).amax() < 1e-10 * (1.0 + reference.amax()));
            assert!((m * x - b).amax() < 1e-10);
        }
    }

    #[test]
    fn rejects_indefinite_and_non_finite() {
        let mut m = Matrix6::identity();
        m[(3, 3)] = -1.0;
        assert!(solve_spd(&m, &Vector6::repeat(1.0)).is_none());
        m[(3, 3)] = f64::NAN;
        assert!(solve_spd(&m, &Vector6::repeat(1.0)).is_none());
    }
}
