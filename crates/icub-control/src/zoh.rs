//! Zero-order-hold discretisation (report section 7.2, eq. 234) through the
//! matrix exponential of the Van Loan block matrix:
//!
//! $$\exp\left(\begin{bmatrix} A & B \\ 0 & 0 \end{bmatrix} T_s\right)
//!   = \begin{bmatrix} \Phi & \Gamma \\ 0 & I \end{bmatrix},\qquad
//!   \Phi = e^{A T_s},\quad \Gamma = \int_0^{T_s} e^{A\tau}\,d\tau\, B .$$
//!
//! The exponential is computed by scaling and squaring with a diagonal Padé
//! approximant of degree 3, 5, 7, 9 or 13 chosen from the 1-norm (Higham,
//! "The scaling and squaring method for the matrix exponential revisited",
//! SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3 and Table 2.3).

use nalgebra::DMatrix;

use crate::check;
use crate::error::{ControlError, Result};

/// 1-norm bounds θ_m below which the degree-m Padé approximant has a backward
/// error under the unit roundoff (Higham 2005, Table 2.3).
#[allow(clippy::excessive_precision)] // the published 16-digit values
const THETA: [(usize, f64); 5] = [
    (3, 1.495585217958292e-2),
    (5, 2.539398330063230e-1),
    (7, 9.504178996162932e-1),
    (9, 2.097847961257068e0),
    (13, 5.371920351148152e0),
];

/// Coefficients c_0..c_m of the numerator of the diagonal [m/m] Padé
/// approximant of e^x, normalised to c_0 = 1:
/// c_j = (2m - j)! m! / ((2m)! j! (m - j)!), by the recurrence
/// c_j = c_{j-1} (m - j + 1) / (j (2m - j + 1)).
fn pade_coefficients(m: usize) -> Vec<f64> {
    let mut c = vec![1.0; m + 1];
    for j in 1..=m {
        c[j] = c[j - 1] * (m - j + 1) as f64 / ((j * (2 * m - j + 1)) as f64);
    }
    c
}

fn norm1(a: &DMatrix<f64>) -> f64 {
    a.column_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Matrix exponential `e^A` of a square matrix (n × n).
///
/// Scaling and squaring with a Padé approximant (Higham 2005): relative
/// accuracy near the unit roundoff for matrices that are not badly
/// non-normal. Errors: `a` not square or not finite ([`ControlError::NotSquare`],
/// [`ControlError::NonFinite`]), or a singular Padé denominator (not expected
/// for finite input; [`ControlError::Numerical`]).
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = check::square("a", a)?;
    check::finite("a", a)?;
    expm_unchecked(a, n)
}

fn expm_unchecked(a: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>> {
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let norm = norm1(a);
    if norm == 0.0 {
        return Ok(eye);
    }
    if !norm.is_finite() {
        // The 1-norm of finite entries can overflow; the squaring count below needs it finite.
        return Err(ControlError::Numerical { what: "matrix exponential: the 1-norm of the argument overflows" });
    }
    let (m, squarings) = match THETA.iter().find(|(_, th)| norm <= *th) {
        Some(&(m, _)) => (m, 0u32),
        None => {
            let s = (norm / THETA[4].1).log2().ceil().max(0.0);
            // ||A|| is finite, so s stays far below 2^31 (at most ~1030 for f64::MAX).
            (13, s as u32)
        }
    };
    let a = if squarings > 0 { a * 0.5f64.powi(squarings as i32) } else { a.clone() };
    let c = pade_coefficients(m);
    let a2 = &a * &a;
    // U = A * (odd part / A), V = even part, both as polynomials in A2.
    let (u, v) = if m < 13 {
        let mut powers = vec![eye.clone(), a2.clone()]; // A^0, A^2, A^4, ...
        for k in 2..=(m / 2) {
            let next = &powers[k - 1] * &a2;
            powers.push(next);
        }
        let mut odd = DMatrix::<f64>::zeros(n, n);
        let mut even = DMatrix::<f64>::zeros(n, n);
        for (k, p) in powers.iter().enumerate() {
            even += p * c[2 * k];
            if 2 * k < m {
                odd += p * c[2 * k + 1];
            }
        }
        (&a * odd, even)
    } else {
        let a4 = &a2 * &a2;
        let a6 = &a4 * &a2;
        let inner_u = &a6 * (&a6 * c[13] + &a4 * c[11] + &a2 * c[9]);
        let u_poly = inner_u + &a6 * c[7] + &a4 * c[5] + &a2 * c[3] + &eye * c[1];
        let u = &a * u_poly;
        let inner_v = &a6 * (&a6 * c[12] + &a4 * c[10] + &a2 * c[8]);
        let v = inner_v + &a6 * c[6] + &a4 * c[4] + &a2 * c[2] + &eye * c[0];
        (u, v)
    };
    let den = &v - &u;
    let num = &v + &u;
    let mut r = den.lu().solve(&num).ok_or(ControlError::Numerical { what: "expm (singular Padé denominator)" })?;
    for _ in 0..squarings {
        r = &r * &r;
    }
    Ok(r)
}

/// Zero-order-hold discretisation of `x' = A x + B u` at the sampling time `dt_s`
/// (report eq. 234): returns `(Φ, Γ)` with `x(k+1) = Φ x(k) + Γ u(k)`.
///
/// `Φ = e^{A T_s}`, `Γ = ∫_0^{T_s} e^{Aτ} dτ B`, both read from the exponential of
/// the Van Loan block matrix `[[A, B], [0, 0]] T_s` ((n + m) × (n + m)).
///
/// - `a`: (n × n), units 1/s (for `x = (q, q̇)`: `[[0, I], [A21, A22]]`).
/// - `b`: (n × m), state units per input unit per second.
/// - `dt_s`: sampling time, s, finite and > 0 (the report's 1 ms is `1e-3`).
///
/// Returns `Φ` (n × n, dimensionless) and `Γ` (n × m, state per input unit).
/// Any sizes (n ≥ 0, m ≥ 0). Errors name the argument: non-finite entries,
/// `a` not square, `b` with a row count other than n, `dt_s <= 0` or not finite.
pub fn c2d(a: &DMatrix<f64>, b: &DMatrix<f64>, dt_s: f64) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = check::square("a", a)?;
    check::shape("b", b, n, b.ncols())?;
    check::finite("a", a)?;
    check::finite("b", b)?;
    check::positive_scalar("dt_s", dt_s)?;
    let m = b.ncols();
    let mut big = DMatrix::<f64>::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * dt_s));
    big.view_mut((0, n), (n, m)).copy_from(&(b * dt_s));
    // Finite A and dt can still overflow in A dt (e.g. 1e300 each).
    check::finite("a * dt_s and b * dt_s", &big)?;
    let e = expm_unchecked(&big, n + m)?;
    if e.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::Numerical {
            what: "zero-order hold: exp([A B; 0 0] dt) overflows (||A dt|| too large)",
        });
    }
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, m)).into_owned();
    Ok((phi, gamma))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overflowing_products_are_errors_not_hangs() {
        let a = DMatrix::identity(2, 2) * 1e300;
        let b = DMatrix::from_element(2, 1, 1.0);
        let e = c2d(&a, &b, 1e300).unwrap_err();
        assert!(e.to_string().contains("a * dt_s"), "{e}");
        // Finite A dt whose exponential overflows.
        let e = c2d(&(DMatrix::identity(2, 2) * 1e3), &b, 1.0).unwrap_err();
        assert!(matches!(e, ControlError::Numerical { .. }), "{e}");
        // A large but stable A is fine: exp(-1e6 I) = 0.
        let (phi, _) = c2d(&(DMatrix::identity(2, 2) * -1e6), &b, 1.0).unwrap();
        assert!(phi.amax() < 1e-300);
    }

    #[test]
    fn pade_coefficients_match_higham_b13() {
        // Higham 2005 eq. (2.?)'s b_j for m = 13 are c_j * b_0 with b_0 = 64764752532480000.
        let c = pade_coefficients(13);
        let b0 = 64764752532480000.0;
        let expected = [64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0];
        for (j, e) in expected.iter().enumerate() {
            assert!((c[j] * b0 - e).abs() <= 1e-15 * e, "j = {j}");
        }
        assert!((c[13] * b0 - 1.0).abs() < 1e-6);
    }
}
