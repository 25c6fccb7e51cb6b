//! Linearisation of the single-support dynamics about a pose held at rest (report eq. 189).
//!
//! $$ \dot x = A x + B u,\qquad
//! A = \begin{bmatrix} 0 & I \\ A_{21} & A_{22} \end{bmatrix},\quad
//! B = \begin{bmatrix} 0 \\ B_2 \end{bmatrix},\qquad
//! x = (q - q_0,\ \dot q),\quad u = \tau - \tau_0 $$
//!
//! about the pose `q0` at rest with its static, gravity-holding torque
//! `τ0 = g(q0)`. From `M(q) q̈ = τ − B(q, q̇) q̇ − F(q̇) − g(q)`:
//!
//! - at `q̇ = 0` the Coriolis term is quadratic in `q̇`, so neither it nor its
//!   derivatives survive;
//! - at `τ = g(q0)` the bracket `τ − B q̇ − F − g` vanishes, so the derivative
//!   of `M(q)⁻¹` multiplies zero and drops out too;
//!
//! leaving
//!
//! $$ A_{21} = -M(q_0)^{-1}\,\frac{\partial g}{\partial q}(q_0),\qquad
//!    A_{22} = -M(q_0)^{-1}\,\frac{\partial F}{\partial \dot q}(0),\qquad
//!    B_2 = M(q_0)^{-1} $$
//!
//! with the armature inside `M`. `∂g/∂q = Tᵀ diag(∂g_a/∂a) T` is exact
//! ([`PlanarTree::gravity_jacobian`](crate::planar_tree::PlanarTree::gravity_jacobian)):
//! in absolute angles each gravity torque depends on its own link angle only.
//!
//! **Friction.** Viscous friction `b q̇` gives `∂F/∂q̇ = diag(b)`. Smoothed
//! Coulomb friction `f_c tanh(q̇ / v)` has slope `f_c / v` at rest and enters
//! `A22` as that extra damping. Unsmoothed Coulomb friction `f_c sign(q̇)`
//! (`coulomb_smoothing_rad_s = 0`) has no derivative at rest: it is left out of
//! `A22` (its slope is zero on either side), so the linear model treats it as
//! an unmodelled disturbance (the report adds integral action against
//! stiction, section 7.1); [`Linearization::coulomb_omitted`] says when.

use nalgebra::{Matrix6, SMatrix, Vector6};

use crate::error::{DynamicsError, Result};
use crate::model::{Model, check_finite};
use crate::params::NJ;

/// 12 × 12 state matrix.
pub type Matrix12 = SMatrix<f64, 12, 12>;
/// 12 × 6 input matrix.
pub type Matrix12x6 = SMatrix<f64, 12, 6>;
/// 6 × 12 output matrix.
pub type Matrix6x12 = SMatrix<f64, 6, 12>;

/// The continuous-time linear model of report eq. 189 about a pose at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization {
    /// The linearisation pose (rad, 6 × 1).
    pub q0: Vector6<f64>,
    /// The torque that holds `q0` at rest, `g(q0)` (N m, 6 × 1).
    pub tau0: Vector6<f64>,
    /// `A = [[0, I], [A21, A22]]` (12 × 12; blocks in 1/s^2 and 1/s) for `x = (q − q0, q̇)`.
    pub a: Matrix12,
    /// `B = [[0], [B2]]` (12 × 6, rad/(s^2 N m)) for `u = τ − τ0`.
    pub b: Matrix12x6,
    /// Unsmoothed Coulomb friction is on (some `coulomb_nm > 0` with
    /// `coulomb_smoothing_rad_s = 0`) and was left out of `A22` (module docs).
    pub coulomb_omitted: bool,
}

impl Linearization {
    /// `A21 = −M⁻¹ ∂g/∂q` (1/s^2, 6 × 6).
    pub fn a21(&self) -> Matrix6<f64> {
        self.a.fixed_view::<6, 6>(6, 0).into_owned()
    }
    /// `A22 = −M⁻¹ ∂F/∂q̇` (1/s, 6 × 6); zero without friction.
    pub fn a22(&self) -> Matrix6<f64> {
        self.a.fixed_view::<6, 6>(6, 6).into_owned()
    }
    /// `B2 = M⁻¹` (rad/(s^2 N m), 6 × 6).
    pub fn b2(&self) -> Matrix6<f64> {
        self.b.fixed_view::<6, 6>(6, 0).into_owned()
    }
    /// The measured output of eq. 189, the joint angles: `C = [I 0]` (6 × 12).
    pub fn c(&self) -> Matrix6x12 {
        let mut c = Matrix6x12::zeros();
        c.fixed_view_mut::<6, 6>(0, 0).fill_with_identity();
        c
    }
}

impl Model {
    /// Gravity Jacobian `∂g/∂q` (N m/rad, 6 × 6, symmetric): the Hessian of the potential energy.
    pub fn gravity_jacobian(&self, q: &Vector6<f64>) -> Matrix6<f64> {
        let tree = self.tree();
        tree.gravity_jacobian(&tree.trig(q))
    }

    /// Friction Jacobian `∂F/∂q̇` (N m s/rad, 6 × 6, diagonal):
    /// `b + f_c sech²(q̇ / v) / v` with smoothing velocity `v > 0`; `b` alone
    /// without smoothing (the slope of `sign` away from zero; undefined at zero).
    pub fn friction_jacobian(&self, qd: &Vector6<f64>) -> Matrix6<f64> {
        let j = &self.params().joints;
        let v = j.coulomb_smoothing_rad_s;
        Matrix6::from_diagonal(&Vector6::from_fn(|i, _| {
            let mut d = j.viscous_nms_per_rad[i];
            if v > 0.0 && j.coulomb_nm[i] != 0.0 {
                let c = (qd[i] / v).cosh();
                d += j.coulomb_nm[i] / (v * c * c);
            }
            d
        }))
    }

    /// Linearisation about the pose `q0` (rad, 6 × 1) at rest, held by `τ0 = g(q0)` (report eq. 189).
    ///
    /// `A21 = −M⁻¹ ∂g/∂q`, `A22 = −M⁻¹ ∂F/∂q̇(0)`, `B2 = M⁻¹`, armature included
    /// (module docs for the derivation and for Coulomb friction). Exact, not
    /// finite differences. Fails on a non-finite `q0` or if `M(q0)` is
    /// numerically not positive definite.
    pub fn linearize(&self, q0: &Vector6<f64>) -> Result<Linearization> {
        check_finite("q0", q0)?;
        let m = self.mass_matrix(q0);
        let chol = m.cholesky().ok_or(DynamicsError::MassMatrixNotSpd { input: "q0" })?;
        let m_inv = chol.inverse();
        let a21 = -chol.solve(&self.gravity_jacobian(q0));
        let a22 = -chol.solve(&self.friction_jacobian(&Vector6::zeros()));
        let mut a = Matrix12::zeros();
        a.fixed_view_mut::<6, 6>(0, 6).fill_with_identity();
        a.fixed_view_mut::<6, 6>(6, 0).copy_from(&a21);
        a.fixed_view_mut::<6, 6>(6, 6).copy_from(&a22);
        let mut b = Matrix12x6::zeros();
        b.fixed_view_mut::<6, 6>(6, 0).copy_from(&m_inv);
        let j = &self.params().joints;
        let coulomb_omitted = j.coulomb_smoothing_rad_s == 0.0 && (0..NJ).any(|i| j.coulomb_nm[i] != 0.0);
        Ok(Linearization { q0: *q0, tau0: self.gravity(q0), a, b, coulomb_omitted })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use nalgebra::SVector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    type Vector12 = SVector<f64, 12>;

    /// Central differences of `f(x, u)` about `(0, 0)`: `(∂f/∂x, ∂f/∂u)`, step `h`.
    fn fd_jacobians(f: impl Fn(&Vector12, &Vector6<f64>) -> Vector12, h: f64) -> (Matrix12, Matrix12x6) {
        let mut a = Matrix12::zeros();
        let mut b = Matrix12x6::zeros();
        for j in 0..12 {
            let mut e = Vector12::zeros();
            e[j] = h;
            a.set_column(j, &((f(&e, &Vector6::zeros()) - f(&-e, &Vector6::zeros())) / (2.0 * h)));
        }
        for j in 0..6 {
            let mut e = Vector6::zeros();
            e[j] = h;
            b.set_column(j, &((f(&Vector12::zeros(), &e) - f(&Vector12::zeros(), &-e)) / (2.0 * h)));
        }
        (a, b)
    }

    /// The nonlinear dynamics in the linearisation's coordinates: `x = (q − q0, q̇)`, `u = τ − τ0`.
    fn nonlinear(model: &Model, lin: &Linearization) -> impl Fn(&Vector12, &Vector6<f64>) -> Vector12 {
        let (q0, tau0) = (lin.q0, lin.tau0);
        move |x, u| {
            let q = q0 + x.fixed_rows::<6>(0);
            let qd: Vector6<f64> = x.fixed_rows::<6>(6).into_owned();
            let qdd = model.forward_dynamics(&q, &qd, &(tau0 + u)).unwrap();
            let mut dx = Vector12::zeros();
            dx.fixed_rows_mut::<6>(0).copy_from(&qd);
            dx.fixed_rows_mut::<6>(6).copy_from(&qdd);
            dx
        }
    }

    /// `‖fd − an‖_max ≤ tol ‖an‖_max`, block by block, so that every block (not
    /// just the largest) meets the relative tolerance.
    fn assert_block_close(what: &str, an: &Matrix6<f64>, fd: &Matrix6<f64>, tol: f64) {
        let scale = an.amax().max(fd.amax());
        let err = (an - fd).amax();
        assert!(err <= tol * scale || scale == 0.0 && err < 1e-12, "{what}: error {err:.3e} vs scale {scale:.3e}");
    }

    fn check_against_fd(model: &Model, q0: &Vector6<f64>) {
        let lin = model.linearize(q0).unwrap();
        // h = 1e-5: truncation ~h² |f'''| / 6 ~ 1e-10 relative, roundoff ~ eps |q̈| / h ~ 1e-10.
        let (a_fd, b_fd) = fd_jacobians(nonlinear(model, &lin), 1e-5);
        let block = |m: &Matrix12, r: usize, c: usize| m.fixed_view::<6, 6>(r, c).into_owned();
        assert_block_close("A11", &block(&lin.a, 0, 0), &block(&a_fd, 0, 0), 1e-12);
        assert_block_close("A12", &block(&lin.a, 0, 6), &block(&a_fd, 0, 6), 1e-12);
        assert_block_close("A21", &lin.a21(), &block(&a_fd, 6, 0), 1e-6);
        assert_block_close("A22", &lin.a22(), &block(&a_fd, 6, 6), 1e-6);
        assert_block_close(
            "B1",
            &lin.b.fixed_view::<6, 6>(0, 0).into_owned(),
            &b_fd.fixed_view::<6, 6>(0, 0).into(),
            1e-12,
        );
        assert_block_close("B2", &lin.b2(), &b_fd.fixed_view::<6, 6>(6, 0).into(), 1e-6);
    }

    fn random_pose(model: &Model, rng: &mut impl Rng) -> Vector6<f64> {
        let j = &model.params().joints;
        Vector6::from_fn(|i, _| rng.random_range(j.position_min_rad[i]..j.position_max_rad[i]))
    }

    /// The finite-difference code itself, on a known linear system (MuJoCo's `LinearSystem` check).
    #[test]
    fn finite_differences_recover_a_linear_system() {
        let mut rng = ChaCha8Rng::seed_from_u64(189);
        let a = Matrix12::from_fn(|_, _| rng.random_range(-5.0..5.0));
        let b = Matrix12x6::from_fn(|_, _| rng.random_range(-5.0..5.0));
        let (a_fd, b_fd) = fd_jacobians(|x, u| a * x + b * u, 1e-5);
        assert!((a_fd - a).amax() < 1e-9 && (b_fd - b).amax() < 1e-9);
    }

    #[test]
    fn matches_finite_differences_at_random_poses() {
        let mut rng = ChaCha8Rng::seed_from_u64(1890);
        let model = Model::icub();
        for _ in 0..50 {
            check_against_fd(&model, &random_pose(&model, &mut rng));
        }
        check_against_fd(&model, &Vector6::zeros());
    }

    #[test]
    fn matches_finite_differences_with_friction_and_armature() {
        let mut rng = ChaCha8Rng::seed_from_u64(1891);
        let mut p = Params::icub_with_armature();
        p.joints.viscous_nms_per_rad = [0.8, 1.2, 0.5, 2.0, 0.7, 0.3];
        let model = Model::new(p.clone()).unwrap();
        for _ in 0..30 {
            check_against_fd(&model, &random_pose(&model, &mut rng));
        }
        // Smoothed Coulomb friction: slope f_c / v at rest, inside the FD step's linear range.
        p.joints.coulomb_nm = [0.4, 0.3, 0.6, 0.2, 0.5, 0.1];
        p.joints.coulomb_smoothing_rad_s = 0.05;
        let model = Model::new(p.clone()).unwrap();
        for _ in 0..30 {
            check_against_fd(&model, &random_pose(&model, &mut rng));
        }
        let lin = model.linearize(&Vector6::zeros()).unwrap();
        assert!(!lin.coulomb_omitted);
        let damping = model.friction_jacobian(&Vector6::zeros());
        assert!((damping[(0, 0)] - (0.8 + 0.4 / 0.05)).abs() < 1e-12);
        // Unsmoothed: left out of A22, and the linearisation says so.
        p.joints.coulomb_smoothing_rad_s = 0.0;
        let model = Model::new(p).unwrap();
        let lin = model.linearize(&Vector6::zeros()).unwrap();
        assert!(lin.coulomb_omitted);
        let viscous = Matrix6::from_diagonal(&Vector6::from([0.8, 1.2, 0.5, 2.0, 0.7, 0.3]));
        let mass = model.mass_matrix(&Vector6::zeros());
        assert!((lin.a22() + mass.cholesky().unwrap().solve(&viscous)).amax() < 1e-12);
    }

    #[test]
    fn friction_jacobian_matches_finite_differences() {
        let mut p = Params::icub();
        p.joints.viscous_nms_per_rad = [0.8, 1.2, 0.5, 2.0, 0.7, 0.3];
        p.joints.coulomb_nm = [0.4, 0.3, 0.6, 0.2, 0.5, 0.1];
        p.joints.coulomb_smoothing_rad_s = 0.05;
        let model = Model::new(p).unwrap();
        let qd = Vector6::new(0.01, -0.03, 0.2, 0.0, -0.07, 0.04);
        let h = 1e-7;
        for j in 0..6 {
            let mut e = Vector6::zeros();
            e[j] = h;
            let col = (model.friction(&(qd + e)) - model.friction(&(qd - e))) / (2.0 * h);
            let an = model.friction_jacobian(&qd).column(j).into_owned();
            assert!((col - an).amax() < 1e-6 * an.amax(), "column {j}: {col} vs {an}");
        }
    }

    #[test]
    fn structure_of_a_and_b() {
        let model = Model::new(Params::icub_with_armature()).unwrap();
        let q0 = Vector6::new(0.05, -0.2, 0.15, 0.0, 0.1, -0.3);
        let lin = model.linearize(&q0).unwrap();
        assert_eq!(lin.a.fixed_view::<6, 6>(0, 0).amax(), 0.0);
        assert_eq!(lin.a.fixed_view::<6, 6>(0, 6).into_owned(), Matrix6::identity());
        assert_eq!(lin.a22(), Matrix6::zeros(), "no friction: A22 = 0 at rest");
        assert_eq!(lin.b.fixed_view::<6, 6>(0, 0).amax(), 0.0);
        assert_eq!(lin.c() * lin.a.fixed_view::<12, 6>(0, 6), Matrix6::identity());
        // B2 = M⁻¹ (armature included) is symmetric positive definite; M B2 = I.
        let b2 = lin.b2();
        assert!((b2 - b2.transpose()).amax() < 1e-12 * b2.amax());
        assert!((model.mass_matrix(&q0) * b2 - Matrix6::identity()).amax() < 1e-12);
        // ∂g/∂q is the symmetric Hessian of V; A21 = −B2 ∂g/∂q.
        let k = model.gravity_jacobian(&q0);
        assert_eq!(k, k.transpose());
        assert!((lin.a21() + b2 * k).amax() < 1e-10 * lin.a21().amax());
        assert_eq!(lin.tau0, model.gravity(&q0));
        assert!(model.forward_dynamics(&q0, &Vector6::zeros(), &lin.tau0).unwrap().amax() < 1e-9, "a rest point");
        assert!(matches!(
            model.linearize(&Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0)),
            Err(DynamicsError::NonFiniteInput { what: "q0", index: 1, .. })
        ));
    }

    /// Upright (q = 0): the stance leg, pelvis and trunk are inverted pendulums
    /// and the swing leg hangs. `∂g/∂q = Tᵀ D T` has the inertia of `D`: four
    /// negative entries (links pointing up) and two positive (hanging), so
    /// `A21 = −M⁻¹ ∂g/∂q` has four positive and two negative real eigenvalues, and
    /// `A` has four real pairs `±λ` (unstable) and two imaginary pairs `±iω`.
    #[test]
    fn upright_eigenvalues() {
        let model = Model::icub();
        let lin = model.linearize(&Vector6::zeros()).unwrap();
        let d = model.tree().gravity_stiffness_abs(&model.tree().trig(&Vector6::zeros()));
        assert!(d.iter().take(4).all(|&k| k < 0.0) && d.iter().skip(4).all(|&k| k > 0.0), "{d}");
        // Eigenvalues of −M⁻¹K from the symmetric form −L⁻¹ K L⁻ᵀ (M = L Lᵀ).
        let l = model.mass_matrix(&Vector6::zeros()).cholesky().unwrap().unpack();
        let l_inv = l.try_inverse().unwrap();
        let sym = -l_inv * model.gravity_jacobian(&Vector6::zeros()) * l_inv.transpose();
        let mut mu: Vec<f64> = sym.symmetric_eigenvalues().iter().copied().collect();
        mu.sort_by(f64::total_cmp);
        assert!(mu[..2].iter().all(|&m| m < 0.0) && mu[2..].iter().all(|&m| m > 0.0), "{mu:?}");
        let ev = lin.a.complex_eigenvalues();
        let mut real: Vec<f64> = ev.iter().filter(|z| z.im.abs() < 1e-9).map(|z| z.re).collect();
        let mut imag: Vec<f64> = ev.iter().filter(|z| z.im.abs() >= 1e-9).map(|z| z.im).collect();
        real.sort_by(f64::total_cmp);
        imag.sort_by(f64::total_cmp);
        assert_eq!((real.len(), imag.len()), (8, 4), "{ev}");
        let mut want_real: Vec<f64> = mu[2..].iter().flat_map(|m| [m.sqrt(), -m.sqrt()]).collect();
        let mut want_imag: Vec<f64> = mu[..2].iter().flat_map(|m| [(-m).sqrt(), -(-m).sqrt()]).collect();
        want_real.sort_by(f64::total_cmp);
        want_imag.sort_by(f64::total_cmp);
        for (got, want) in real.iter().zip(&want_real).chain(imag.iter().zip(&want_imag)) {
            assert!((got - want).abs() < 1e-7 * want.abs().max(1.0), "{got} vs {want}");
        }
        assert!(real[7] > 1.0, "unstable upright: largest real eigenvalue {}", real[7]);
        // The values quoted in docs/model.md section 6.
        assert!((real[7] - 44.3877).abs() < 1e-3 && (imag[3] - 15.1268).abs() < 1e-3);
        assert!((lin.a21()[(1, 1)] - 1724.276).abs() < 1e-2 && (lin.b2()[(0, 0)] - 15.275).abs() < 1e-3);
    }
}
