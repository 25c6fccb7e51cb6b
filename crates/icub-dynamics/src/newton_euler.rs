//! Recursive Newton-Euler inverse dynamics of a planar tree: a second,
//! independent derivation used to verify the closed form.
//!
//! The closed form ([`crate::planar_tree`]) comes from Lagrange's equations in
//! absolute angles. This module never forms an energy: it propagates link
//! kinematics outward from the pinned root, then balances forces and moments
//! on each link inward from the leaves (Featherstone, *Rigid Body Dynamics
//! Algorithms*, 2008, ch. 5, specialised to the plane; the report derives its
//! model twice the same way, with Kane's and Lagrange's equations). The mass
//! matrix follows column by column, `M e_i = τ(q, 0, e_i) − τ(q, 0, 0)`, as in
//! Pinocchio's CRBA-versus-RNEA test.
//!
//! Planar moments are scalars in the sense of increasing absolute angle (a
//! rotation from +z toward +x): a force `f` at lever `r` has moment
//! `r_z f_x − r_x f_z`. Rotating a body vector: `ṙ = ȧ perp(r)` with
//! `perp(r) = (r_z, −r_x)`.

use nalgebra::{SMatrix, SVector, Vector2};

use crate::planar_tree::{Attach, Link};

#[inline]
fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(r.y, -r.x)
}

#[inline]
fn moment(r: Vector2<f64>, f: Vector2<f64>) -> f64 {
    r.y * f.x - r.x * f.y
}

/// Joint torques `τ = M q̈ + B q̇ + g` (N m) by recursive Newton-Euler.
/// Friction and armature are not part of the rigid-body tree.
pub fn inverse_dynamics<const N: usize>(
    links: &[Link; N],
    gravity_m_s2: f64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> SVector<f64, N> {
    // Outward pass: absolute angle, rate, acceleration; proximal joint position
    // and acceleration; CoM position and acceleration.
    let mut a = [0.0; N];
    let mut w = [0.0; N];
    let mut wd = [0.0; N];
    let mut p0 = [Vector2::zeros(); N];
    let mut acc0 = [Vector2::zeros(); N];
    let mut pc = [Vector2::zeros(); N];
    let mut accc = [Vector2::zeros(); N];
    for k in 0..N {
        let l = &links[k];
        let (ar, wr, wdr) = match l.angle_parent {
            Some(r) => (a[r], w[r], wd[r]),
            None => (0.0, 0.0, 0.0),
        };
        a[k] = ar + l.sign * q[k] + l.offset_rad;
        w[k] = wr + l.sign * qd[k];
        wd[k] = wdr + l.sign * qdd[k];
        if let Some(p) = l.parent {
            let (along, across) = match l.attach {
                Attach::DistalEnd => (links[p].length_m, 0.0),
                Attach::At { along_m, perp_m } => (along_m, perp_m),
            };
            let r = along * Vector2::new(a[p].sin(), a[p].cos()) + across * Vector2::new(a[p].cos(), -a[p].sin());
            p0[k] = p0[p] + r;
            acc0[k] = acc0[p] + wd[p] * perp(r) - w[p] * w[p] * r;
        }
        let rc =
            l.com_along_m * Vector2::new(a[k].sin(), a[k].cos()) + l.com_perp_m * Vector2::new(a[k].cos(), -a[k].sin());
        pc[k] = p0[k] + rc;
        accc[k] = acc0[k] + wd[k] * perp(rc) - w[k] * w[k] * rc;
    }

    // Inward pass: f[k] is the force and n[k] the moment the proximal joint
    // exerts on link k (everything distal of it included).
    let g = Vector2::new(0.0, -gravity_m_s2);
    let mut f = [Vector2::zeros(); N];
    let mut n = [0.0; N];
    for k in (0..N).rev() {
        let l = &links[k];
        let mut fk = l.mass_kg * (accc[k] - g);
        // Moments about the (moving) proximal joint O_k equal I ω̇ + r_c × m a_c:
        // n_k + r_c × m g − Σ_{parent(c)=k} (O_c − O_k) × f_c − Σ_{angle_parent(c)=k} n_c.
        // A link hanging from k's distal point (parent) pushes with its force; a link
        // whose joint angle is measured from k (angle parent) reacts with its joint moment.
        let rc = pc[k] - p0[k];
        let mut nk = l.inertia_kgm2 * wd[k] + moment(rc, l.mass_kg * (accc[k] - g));
        for c in (k + 1)..N {
            if links[c].parent == Some(k) {
                fk += f[c];
                nk += moment(p0[c] - p0[k], f[c]);
            }
            // A child's joint moment acts between the child and its angle parent.
            if links[c].angle_parent == Some(k) {
                nk += n[c];
            }
        }
        f[k] = fk;
        n[k] = nk;
    }

    // A joint moment n_k acts between link k and its angle parent, so its
    // generalised force is sign_k n_k.
    let mut tau = SVector::<f64, N>::zeros();
    for k in 0..N {
        tau[k] = links[k].sign * n[k];
    }
    tau
}

/// Mass matrix by Newton-Euler columns: `M e_i = τ(q, 0, e_i) − τ(q, 0, 0)` (kg m^2).
pub fn mass_matrix<const N: usize>(links: &[Link; N], gravity_m_s2: f64, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
    let zero = SVector::<f64, N>::zeros();
    let g = inverse_dynamics(links, gravity_m_s2, q, &zero, &zero);
    let mut m = SMatrix::<f64, N, N>::zeros();
    for i in 0..N {
        let mut e = zero;
        e[i] = 1.0;
        m.set_column(i, &(inverse_dynamics(links, gravity_m_s2, q, &zero, &e) - g));
    }
    m
}
