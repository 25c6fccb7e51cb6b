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

/// Solves `M x = b` for symmetric positive-definite `M` with tree sparsity:
/// `M_ij = 0` unless `i = j` or one is an ancestor of the other, with
/// `chains[k]` listing the ancestors of `k` from its parent to the root (each
/// smaller than `k`). Featherstone's `LTDL` factorisation `M = Lᵀ D L`
/// (*Rigid Body Algorithms*, section 6.5) eliminates leaves first, so it has no
/// fill-in and independent branches factorise side by side: fewer operations
/// and a shorter chain of dependent pivots than [`solve_spd`]. Only the lower
/// triangle is read. `None` if a pivot is not positive (or not finite).
///
/// Pass `chains` as a constant: the loops then unroll with constant indices.
#[inline(always)]
pub fn solve_spd_tree<const N: usize>(
    m: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    chains: &[&[usize]; N],
) -> Option<SVector<f64, N>> {
    let mut h = [[0.0f64; N]; N];
    for (k, chain) in chains.iter().enumerate() {
        h[k][k] = m[(k, k)];
        for &i in chain.iter() {
            h[k][i] = m[(k, i)];
        }
    }
    let mut d_inv = [0.0f64; N];
    for kk in 0..N {
        let k = N - 1 - kk;
        let hkk = h[k][k];
        if !(hkk > 0.0 && hkk < f64::INFINITY) {
            return None;
        }
        let inv = 1.0 / hkk;
        d_inv[k] = inv;
        let chain = chains[k];
        for (n, &i) in chain.iter().enumerate() {
            let a = h[k][i] * inv;
            // j runs over i and i's ancestors: the rest of k's chain.
            for &j in &chain[n..] {
                h[i][j] -= a * h[k][j];
            }
            h[k][i] = a;
        }
    }
    // Lᵀ y = b (leaves first), y ← D⁻¹ y, L x = y (root first).
    let mut x = [0.0f64; N];
    for i in 0..N {
        x[i] = b[i];
    }
    for ii in 0..N {
        let i = N - 1 - ii;
        for &j in chains[i].iter() {
            x[j] -= h[i][j] * x[i];
        }
    }
    for i in 0..N {
        x[i] *= d_inv[i];
    }
    for i in 0..N {
        for &j in chains[i].iter() {
            x[i] -= h[i][j] * x[j];
        }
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

    /// The tree solve equals the dense one on random SPD matrices with the iCub's
    /// branch sparsity (links 2, 3 and 4, 5 on different branches off link 1).
    #[test]
    fn tree_solve_matches_dense_on_tree_sparse_systems() {
        const CHAINS: [&[usize]; 6] = [&[], &[0], &[1, 0], &[2, 1, 0], &[1, 0], &[4, 1, 0]];
        let related = |i: usize, j: usize| i == j || CHAINS[i].contains(&j) || CHAINS[j].contains(&i);
        let mut seed = 3u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..1000 {
            // L^T D L with L following the tree is SPD with exactly that sparsity.
            let mut l = Matrix6::identity();
            for k in 0..6 {
                for &i in CHAINS[k] {
                    l[(k, i)] = rnd();
                }
            }
            let d = Matrix6::from_diagonal(&Vector6::from_fn(|_, _| 0.1 + rnd().abs()));
            let m = l.transpose() * d * l;
            for i in 0..6 {
                for j in 0..6 {
                    if !related(i, j) {
                        assert!(m[(i, j)].abs() < 1e-15);
                    }
                }
            }
            let b = Vector6::from_fn(|_, _| rnd());
            let x = solve_spd_tree(&m, &b, &CHAINS).unwrap();
            let reference = solve_spd(&m, &b).unwrap();
            assert!((x - reference).amax() < 1e-9 * (1.0 + reference.amax()), "{x} vs {reference}");
        }
        let mut m = Matrix6::identity();
        m[(2, 2)] = -1.0;
        assert!(solve_spd_tree(&m, &Vector6::repeat(1.0), &CHAINS).is_none());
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
