//! Second-order design of a PD compensator (report section 8.2, stage 1, eq. 241-247).
//!
//! # Plant
//!
//! A linear second-order plant `A0 q̈ + A1 q̇ + A2 q = u` (n joints, `A0`
//! invertible) has the inverse transfer matrix (eq. 241)
//!
//! $$G^{-1}(s) = A_0 s^2 + A_1 s + A_2 .$$
//!
//! From a linearisation `q̈ = A21 q + A22 q̇ + B2 u` (the `A = [[0, I], [A21, A22]]`,
//! `B = [[0], [B2]]` form) this is `A0 = B2⁻¹`, `A1 = −B2⁻¹ A22`,
//! `A2 = −B2⁻¹ A21` ([`SecondOrderPlant::from_state_space`]).
//!
//! # Design (eq. 244)
//!
//! With `Den(s) = A0 s² + (A1 + Kd) s + (A2 + Kp)` the gains
//!
//! $$K_p = \omega_n^2 A_0 - A_2,\qquad K_d = 2\zeta\omega_n A_0 - A_1$$
//!
//! make `Den(s) = A0 (s² + 2ζωn s + ωn²)`: every loop is the standard
//! second-order system, whatever the coupling in `A0`, `A1`, `A2`.
//!
//! # The three structures of Figure 9 (eq. 245-247, derived here)
//!
//! - (a) PD in the forward path, `u = (Kp + Kd s)(r − q)`:
//!   `A0 s² q + A1 s q + A2 q = (Kp + Kd s)(r − q)`, so
//!   `H_a(s) = Den(s)⁻¹ (Kp + Kd s)`.
//! - (b) PD in the feedback path, `u = r' − (Kp + Kd s) q` with `r'` a torque:
//!   `H_b(s) = Den(s)⁻¹`.
//! - (c) P forward, D in an inner loop, `u = Kp (r − q) − Kd s q`:
//!   `H_c(s) = Den(s)⁻¹ Kp`.
//!
//! Written as in the report, `Den(s)⁻¹ = (s² I + s A0⁻¹(A1 + Kd) + A0⁻¹(A2 + Kp))⁻¹ A0⁻¹`.
//! With the design, `H_a = A0⁻¹(Kp + Kd s) / (s² + 2ζωn s + ωn²)`,
//! `H_b = A0⁻¹ / (s² + 2ζωn s + ωn²)` and `H_c = A0⁻¹ Kp / (s² + 2ζωn s + ωn²)`.
//! All three share the closed-loop state matrix (state `(q, q̇)`)
//!
//! $$A_{cl} = \begin{bmatrix} 0 & I \\ -A_0^{-1}(A_2 + K_p) & -A_0^{-1}(A_1 + K_d) \end{bmatrix}
//!          = \begin{bmatrix} 0 & I \\ -\omega_n^2 I & -2\zeta\omega_n I \end{bmatrix},$$
//!
//! so all 2n poles sit at `−ζωn ± jωn√(1 − ζ²)` (n each); they differ only in
//! their zeros and static gains. (a) has the zeros of `Kp + Kd s` (the
//! reference's derivative enters: overshoot, torque spikes on a
//! non-smooth reference); (b) and (c) have none. The DC gains are
//! `H_a(0) = H_c(0) = (ωn² A0)⁻¹ Kp = I − ωn⁻² A0⁻¹ A2` (a steady-state error
//! and coupling that vanish as `ωn² ≫ A0⁻¹ A2`) and `H_b(0) = (ωn² A0)⁻¹`.
//!
//! # Decoupling pre-compensator
//!
//! `P = Kp⁻¹ A0 ωn²` before (c) gives `H_c(s) P = ωn² / (s² + 2ζωn s + ωn²) I`:
//! decoupled, unit DC gain ([`SecondOrderDesign::precompensator`]). The same
//! `P` gives (a) a unit DC gain but not a diagonal `H_a`; (b) is decoupled by
//! the torque pre-gain `ωn² A0 = Kp P`.

use nalgebra::{Complex, DMatrix};

use crate::check;
use crate::error::{ControlError, Result};

/// Largest accepted 2-norm condition number of a matrix that is inverted (`A0`, `Kp`).
pub const MAX_SECOND_ORDER_CONDITION: f64 = 1e12;

/// Where the PD compensator sits (report Figure 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PdStructure {
    /// (a) PD in the forward path: `u = Kp (r − q) + Kd (ṙ − q̇)`.
    Forward,
    /// (b) PD in the feedback path: `u = r' − Kp q − Kd q̇` (`r'` enters as a torque).
    Feedback,
    /// (c) P in the forward path, D in an inner loop: `u = Kp (r − q) − Kd q̇`.
    InnerLoop,
}

impl PdStructure {
    /// All three, in the order of Figure 9.
    pub const ALL: [PdStructure; 3] = [PdStructure::Forward, PdStructure::Feedback, PdStructure::InnerLoop];

    /// The figure's label: `a`, `b`, `c`.
    pub fn label(self) -> char {
        match self {
            PdStructure::Forward => 'a',
            PdStructure::Feedback => 'b',
            PdStructure::InnerLoop => 'c',
        }
    }
}

/// `A0 q̈ + A1 q̇ + A2 q = u`: the coefficients of `G⁻¹(s) = A0 s² + A1 s + A2` (eq. 241), each n × n.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrderPlant {
    pub a0: DMatrix<f64>,
    pub a1: DMatrix<f64>,
    pub a2: DMatrix<f64>,
    /// `A0⁻¹`.
    a0_inv: DMatrix<f64>,
}

fn condition(m: &DMatrix<f64>) -> f64 {
    let sv = m.singular_values();
    let max = sv.iter().cloned().fold(0.0_f64, f64::max);
    let min = sv.iter().cloned().fold(f64::INFINITY, f64::min);
    if min > 0.0 { max / min } else { f64::INFINITY }
}

fn checked_inverse(what: &'static str, m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let c = condition(m);
    if c.is_nan() || c > MAX_SECOND_ORDER_CONDITION {
        return Err(ControlError::IllConditioned { what, condition: c, limit: MAX_SECOND_ORDER_CONDITION });
    }
    m.clone().try_inverse().ok_or(ControlError::IllConditioned {
        what,
        condition: f64::INFINITY,
        limit: MAX_SECOND_ORDER_CONDITION,
    })
}

impl SecondOrderPlant {
    /// From the three coefficient matrices (square, same size, finite; `A0` invertible).
    pub fn new(a0: DMatrix<f64>, a1: DMatrix<f64>, a2: DMatrix<f64>) -> Result<Self> {
        let n = check::square("a0", &a0)?;
        check::finite("a0", &a0)?;
        check::matrix("a1", &a1, n, n)?;
        check::matrix("a2", &a2, n, n)?;
        let a0_inv = checked_inverse("a0", &a0)?;
        Ok(SecondOrderPlant { a0, a1, a2, a0_inv })
    }

    /// From `q̈ = A21 q + A22 q̇ + B2 u`: `A0 = B2⁻¹`, `A1 = −A0 A22`, `A2 = −A0 A21`.
    pub fn from_state_space(a21: &DMatrix<f64>, a22: &DMatrix<f64>, b2: &DMatrix<f64>) -> Result<Self> {
        let n = check::square("b2", b2)?;
        check::finite("b2", b2)?;
        check::matrix("a21", a21, n, n)?;
        check::matrix("a22", a22, n, n)?;
        let a0 = checked_inverse("b2", b2)?;
        let a1 = -(&a0 * a22);
        let a2 = -(&a0 * a21);
        SecondOrderPlant::new(a0, a1, a2)
    }

    /// Number of joints n.
    pub fn n(&self) -> usize {
        self.a0.nrows()
    }

    /// `A0⁻¹` (n × n).
    pub fn a0_inv(&self) -> &DMatrix<f64> {
        &self.a0_inv
    }

    /// `G⁻¹(s) = A0 s² + A1 s + A2` at complex `s`.
    pub fn inverse_tf(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        cplx(&self.a0) * (s * s) + cplx(&self.a1) * s + cplx(&self.a2)
    }
}

fn cplx(m: &DMatrix<f64>) -> DMatrix<Complex<f64>> {
    m.map(|v| Complex::new(v, 0.0))
}

/// A stage-1 design: the plant, `ωn`, `ζ` and the gains of eq. 244.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrderDesign {
    pub plant: SecondOrderPlant,
    /// Natural frequency (rad/s) and damping ratio of the closed loop.
    pub wn_rad_s: f64,
    pub zeta: f64,
    /// `Kp = ωn² A0 − A2` (n × n).
    pub kp: DMatrix<f64>,
    /// `Kd = 2 ζ ωn A0 − A1` (n × n).
    pub kd: DMatrix<f64>,
}

/// The gains of eq. 244 for `plant` with natural frequency `wn_rad_s` (> 0) and damping `zeta` (> 0).
pub fn second_order_pd(plant: &SecondOrderPlant, wn_rad_s: f64, zeta: f64) -> Result<SecondOrderDesign> {
    check::positive_scalar("wn_rad_s", wn_rad_s)?;
    check::positive_scalar("zeta", zeta)?;
    let kp = &plant.a0 * (wn_rad_s * wn_rad_s) - &plant.a2;
    let kd = &plant.a0 * (2.0 * zeta * wn_rad_s) - &plant.a1;
    Ok(SecondOrderDesign { plant: plant.clone(), wn_rad_s, zeta, kp, kd })
}

impl SecondOrderDesign {
    /// The designed pole pair `−ζωn ± jωn√(1 − ζ²)` (real pair for ζ > 1), upper one first.
    pub fn designed_poles(&self) -> [Complex<f64>; 2] {
        let (w, z) = (self.wn_rad_s, self.zeta);
        let d = z * z - 1.0;
        if d < 0.0 {
            let im = w * (-d).sqrt();
            [Complex::new(-z * w, im), Complex::new(-z * w, -im)]
        } else {
            let r = w * d.sqrt();
            [Complex::new(-z * w + r, 0.0), Complex::new(-z * w - r, 0.0)]
        }
    }

    /// The decoupling pre-compensator `P = Kp⁻¹ A0 ωn²` (n × n); fails if `Kp` is ill-conditioned.
    pub fn precompensator(&self) -> Result<DMatrix<f64>> {
        let kp_inv = checked_inverse("kp", &self.kp)?;
        Ok(kp_inv * &self.plant.a0 * (self.wn_rad_s * self.wn_rad_s))
    }

    /// `Den(s) = A0 s² + (A1 + Kd) s + (A2 + Kp)`.
    fn den(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        let p = &self.plant;
        cplx(&p.a0) * (s * s) + cplx(&(&p.a1 + &self.kd)) * s + cplx(&(&p.a2 + &self.kp))
    }

    /// The numerator `N(s)` of `H(s) = Den(s)⁻¹ N(s)`: `Kp + Kd s`, `I`, `Kp`.
    fn num(&self, structure: PdStructure, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        match structure {
            PdStructure::Forward => cplx(&self.kp) + cplx(&self.kd) * s,
            PdStructure::Feedback => DMatrix::identity(self.plant.n(), self.plant.n()),
            PdStructure::InnerLoop => cplx(&self.kp),
        }
    }

    /// The closed-loop transfer matrix `q(s) = H(s) r(s)` of a structure at complex `s`
    /// (eq. 245-247; module docs). Fails at a closed-loop pole.
    pub fn closed_loop_tf(&self, structure: PdStructure, s: Complex<f64>) -> Result<DMatrix<Complex<f64>>> {
        self.den(s)
            .lu()
            .solve(&self.num(structure, s))
            .ok_or(ControlError::Numerical { what: "closed-loop transfer matrix (s at a pole)" })
    }

    /// The frequency response `H(jω)` at `omega_rad_s`.
    pub fn frequency_response(&self, structure: PdStructure, omega_rad_s: f64) -> Result<DMatrix<Complex<f64>>> {
        self.closed_loop_tf(structure, Complex::new(0.0, omega_rad_s))
    }

    /// The DC gain `H(0) = (A2 + Kp)⁻¹ N(0)` (real, n × n).
    pub fn dc_gain(&self, structure: PdStructure) -> Result<DMatrix<f64>> {
        Ok(self.closed_loop_tf(structure, Complex::new(0.0, 0.0))?.map(|c| c.re))
    }

    /// A state-space realisation `ẋ = A_cl x + B0 r + B1 ṙ`, `q = [I 0] x`, with
    /// `x = (q, q̇)`: returns `(A_cl, B0, B1)` (2n × 2n, 2n × n, 2n × n). `B1` is
    /// zero except for (a), where the reference's derivative enters through `Kd`.
    /// `H(s) = [I 0] (sI − A_cl)⁻¹ (B0 + s B1)`.
    pub fn closed_loop_state_space(&self, structure: PdStructure) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.plant.n();
        let ai = self.plant.a0_inv();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-(ai * (&self.plant.a2 + &self.kp))));
        a.view_mut((n, n), (n, n)).copy_from(&(-(ai * (&self.plant.a1 + &self.kd))));
        let mut b0 = DMatrix::zeros(2 * n, n);
        let mut b1 = DMatrix::zeros(2 * n, n);
        match structure {
            PdStructure::Forward => {
                b0.view_mut((n, 0), (n, n)).copy_from(&(ai * &self.kp));
                b1.view_mut((n, 0), (n, n)).copy_from(&(ai * &self.kd));
            }
            PdStructure::Feedback => b0.view_mut((n, 0), (n, n)).copy_from(ai),
            PdStructure::InnerLoop => b0.view_mut((n, 0), (n, n)).copy_from(&(ai * &self.kp)),
        }
        (a, b0, b1)
    }

    /// The closed-loop poles: the eigenvalues of `A_cl` (2n; the same for all three structures).
    pub fn closed_loop_poles(&self) -> Result<Vec<Complex<f64>>> {
        let (a, _, _) = self.closed_loop_state_space(PdStructure::InnerLoop);
        let f = faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)]);
        let ev = f.eigenvalues().map_err(|_| ControlError::Numerical { what: "eigenvalues of A_cl" })?;
        Ok(ev.iter().map(|c| Complex::new(c.re, c.im)).collect())
    }

    /// `H(s)` from the state-space realisation (a cross-check of [`Self::closed_loop_tf`]).
    pub fn closed_loop_tf_state_space(&self, structure: PdStructure, s: Complex<f64>) -> Result<DMatrix<Complex<f64>>> {
        let n = self.plant.n();
        let (a, b0, b1) = self.closed_loop_state_space(structure);
        let si_a = DMatrix::<Complex<f64>>::identity(2 * n, 2 * n) * s - cplx(&a);
        let rhs = cplx(&b0) + cplx(&b1) * s;
        let x = si_a.lu().solve(&rhs).ok_or(ControlError::Numerical { what: "(sI - A_cl) at a pole" })?;
        Ok(x.rows(0, n).into_owned())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A coupled 3-joint plant: SPD inertia, damping, a non-symmetric unstable stiffness.
    fn toy_plant(seed: u64) -> SecondOrderPlant {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = 3;
        let l = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let a0 = &l * l.transpose() + DMatrix::identity(n, n) * 0.5;
        let a1 = DMatrix::from_fn(n, n, |i, j| if i == j { 0.2 } else { 0.05 * (i as f64 - j as f64) });
        let a2 = DMatrix::from_fn(n, n, |_, _| rng.random_range(-10.0..10.0));
        SecondOrderPlant::new(a0, a1, a2).unwrap()
    }

    fn max_abs(m: &DMatrix<Complex<f64>>) -> f64 {
        m.iter().map(|c| c.norm()).fold(0.0, f64::max)
    }

    #[test]
    fn from_state_space_inverts_the_linearisation() {
        let p = toy_plant(1);
        let b2 = p.a0_inv().clone();
        let a21 = -(&b2 * &p.a2);
        let a22 = -(&b2 * &p.a1);
        let q = SecondOrderPlant::from_state_space(&a21, &a22, &b2).unwrap();
        assert!((&q.a0 - &p.a0).amax() < 1e-12 && (&q.a1 - &p.a1).amax() < 1e-12);
        assert!((&q.a2 - &p.a2).amax() < 1e-12);
    }

    #[test]
    fn poles_are_at_the_designed_wn_and_zeta() {
        for seed in 0..5 {
            let d = second_order_pd(&toy_plant(seed), 50.0, 0.9).unwrap();
            let [p_up, p_down] = d.designed_poles();
            assert!((p_up.re + 45.0).abs() < 1e-12 && (p_up.im - 50.0 * (1.0 - 0.81f64).sqrt()).abs() < 1e-12);
            let poles = d.closed_loop_poles().unwrap();
            assert_eq!(poles.len(), 6);
            let (mut up, mut down) = (0, 0);
            for p in &poles {
                assert!((p - p_up).norm().min((p - p_down).norm()) < 1e-6 * 50.0, "{p}");
                assert!((p.norm() - 50.0).abs() < 1e-6 && (-p.re / p.norm() - 0.9).abs() < 1e-8);
                if p.im > 0.0 { up += 1 } else { down += 1 }
            }
            assert_eq!((up, down), (3, 3));
        }
    }

    #[test]
    fn transfer_matrices_are_the_standard_second_order_system() {
        let d = second_order_pd(&toy_plant(7), 50.0, 0.9).unwrap();
        let p = d.precompensator().unwrap();
        for &w in &[0.0, 1.0, 10.0, 50.0, 300.0] {
            let s = Complex::new(0.0, w);
            let chi = Complex::new(1.0, 0.0) / (s * s + s * (2.0 * 0.9 * 50.0) + 2500.0);
            let ai = cplx(d.plant.a0_inv());
            let ha = (&ai * (cplx(&d.kp) + cplx(&d.kd) * s)) * chi;
            let hb = &ai * chi;
            let hc = (&ai * cplx(&d.kp)) * chi;
            for (st, expected) in
                [(PdStructure::Forward, ha), (PdStructure::Feedback, hb), (PdStructure::InnerLoop, hc)]
            {
                let h = d.closed_loop_tf(st, s).unwrap();
                let h_ss = d.closed_loop_tf_state_space(st, s).unwrap();
                let scale = max_abs(&expected);
                assert!(max_abs(&(&h - &expected)) < 1e-9 * scale, "{st:?} at {w}");
                assert!(max_abs(&(&h - &h_ss)) < 1e-9 * scale, "{st:?} state space at {w}");
            }
            // Structure (c) with the pre-compensator: wn^2 / (s^2 + 2 zeta wn s + wn^2) I, decoupled.
            let hcp = d.frequency_response(PdStructure::InnerLoop, w).unwrap() * cplx(&p);
            let expected = DMatrix::<Complex<f64>>::identity(3, 3) * (chi * 2500.0);
            assert!(max_abs(&(&hcp - &expected)) < 1e-9, "H_c P at {w}");
        }
    }

    #[test]
    fn frequency_response_peaks_at_the_state_space_poles() {
        // Lightly damped, so |H(jω)| has a resonance at the damped frequency of the poles.
        let d = second_order_pd(&toy_plant(3), 20.0, 0.05).unwrap();
        let poles = d.closed_loop_poles().unwrap();
        let wd = poles.iter().map(|p| p.im.abs()).fold(0.0, f64::max);
        let gain = |w: f64| max_abs(&d.frequency_response(PdStructure::Feedback, w).unwrap());
        let best = (1..4000).map(|k| k as f64 * 0.01).max_by(|a, b| gain(*a).total_cmp(&gain(*b))).unwrap();
        assert!((best - wd).abs() < 0.05, "peak at {best}, poles at {wd}");
        // Den(s) is singular at each pole.
        for p in poles {
            assert!(d.closed_loop_tf(PdStructure::InnerLoop, p).map_or(true, |h| max_abs(&h) > 1e6));
        }
    }

    #[test]
    fn dc_gains() {
        let d = second_order_pd(&toy_plant(11), 50.0, 0.9).unwrap();
        let n = 3;
        let ai = d.plant.a0_inv();
        // (a) and (c): I - wn^-2 A0^-1 A2; (b): (wn^2 A0)^-1.
        let expected = DMatrix::identity(n, n) - ai * &d.plant.a2 / 2500.0;
        for st in [PdStructure::Forward, PdStructure::InnerLoop] {
            assert!((d.dc_gain(st).unwrap() - &expected).amax() < 1e-12, "{st:?}");
        }
        assert!((d.dc_gain(PdStructure::Feedback).unwrap() - ai / 2500.0).amax() < 1e-12);
        // The pre-compensator gives unit DC gain to (a) and (c).
        let p = d.precompensator().unwrap();
        for st in [PdStructure::Forward, PdStructure::InnerLoop] {
            assert!((d.dc_gain(st).unwrap() * &p - DMatrix::identity(n, n)).amax() < 1e-12, "{st:?}");
        }
        // And (b) with the torque pre-gain wn^2 A0 = Kp P.
        let pre_b = &d.kp * &p;
        assert!((&pre_b - &d.plant.a0 * 2500.0).amax() < 1e-9);
        assert!((d.dc_gain(PdStructure::Feedback).unwrap() * pre_b - DMatrix::identity(n, n)).amax() < 1e-12);
    }

    #[test]
    fn invalid_arguments_are_named() {
        let p = toy_plant(0);
        let e = second_order_pd(&p, -1.0, 0.9).unwrap_err();
        assert!(e.to_string().contains("wn_rad_s"), "{e}");
        let e = SecondOrderPlant::new(DMatrix::zeros(2, 2), DMatrix::zeros(2, 2), DMatrix::zeros(2, 2)).unwrap_err();
        assert!(e.to_string().contains("a0"), "{e}");
        let e = SecondOrderPlant::new(DMatrix::identity(2, 2), DMatrix::zeros(3, 3), DMatrix::zeros(2, 2)).unwrap_err();
        assert!(e.to_string().contains("a1"), "{e}");
    }
}
