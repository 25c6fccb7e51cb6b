//! The triple-rod pendulum of report section 5.2 (Figure 3) built as a planar
//! tree, against the report's closed forms: the kinetic energy (eq. 146), the
//! generalised gravity forces (eq. 142-144) and the equations of motion
//! (eq. 153-155, as corrected in `docs/report_eq_111_192.md`; the printed ones
//! have lost squares on the rates and carry wrong gravity and moment terms).
//!
//! Report angles `alpha_i` are absolute and measured from the downward
//! vertical; the tree's absolute angles are `alpha_i + pi` and its coordinates
//! relative, `q = (alpha1, alpha2 - alpha1, alpha3 - alpha2)`, so
//! `alpha = T q` with `T` lower-triangular ones and, for any force vector,
//! `F_rel = T^T F_abs`.

use std::f64::consts::PI;

use icub_dynamics::nalgebra::{Matrix3, Vector3};
use icub_dynamics::pendulum::{kinetic_energy_eq146, potential_energy_eq142, triple_rod_pendulum};
use icub_dynamics::planar_tree::PlanarTree;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Rod mass (kg), rod length (m), tip mass (kg), gravity (m/s^2): deliberately not all 1.
const M_ROD: f64 = 0.7;
const L: f64 = 0.45;
const M_TIP: f64 = 0.3;
const G: f64 = 9.81;
const STATES: usize = 200;
const TOL: f64 = 1e-12;

/// `alpha = T q`.
fn t_map() -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0)
}

fn pendulum() -> PlanarTree<3> {
    triple_rod_pendulum(M_ROD, L, M_TIP, G)
}

/// Seeded random (q, qd, qdd): any configuration, rates up to 4 rad/s, accelerations up to 30 rad/s^2.
fn states() -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(1553);
    (0..STATES)
        .map(|_| {
            let q = Vector3::from_fn(|_, _| rng.random_range(-PI..PI));
            let qd = Vector3::from_fn(|_, _| rng.random_range(-4.0..4.0));
            let qdd = Vector3::from_fn(|_, _| rng.random_range(-30.0..30.0));
            (q, qd, qdd)
        })
        .collect()
}

/// `|a - b| / max(|a|, |b|, scale)`.
fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(scale)
}

/// Largest entry of `a - b` relative to the largest entry of `a`, `b` or `scale`.
fn rel_vec(a: &Vector3<f64>, b: &Vector3<f64>, scale: f64) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(scale)
}

/// Report eq. 142-144 with zero moments: generalised gravity forces in the report's angles (N m).
fn gravity_forces_eq142_144(alpha: &Vector3<f64>) -> Vector3<f64> {
    let coef = [2.5 * M_ROD + M_TIP, 1.5 * M_ROD + M_TIP, 0.5 * M_ROD + M_TIP];
    Vector3::from_fn(|i, _| -G * L * coef[i] * alpha[i].sin())
}

/// The equations of motion 153-155 corrected, multiplied by `m l^2` and with the
/// moments moved to the right-hand side: the generalised forces in absolute
/// angles, `Q_abs = (M1 - M2, M2 - M3, M3)`, split into the inertial
/// (`alpha_ddot`), velocity (`alpha_dot^2`) and gravity parts.
///
/// Written out from the sympy result of `tools/derive/report_section5.py --rust`
/// (the corrected transcriptions of eq. 153-155, checked there equal to
/// Lagrange's equations from eq. 146 and 142-144), with `sij = sin(ai - aj)`,
/// `cij = cos(ai - aj)`, `m` the rod mass and `M` the tip mass:
///
/// ```text
/// Q1 = m l^2 (7/3 u1 + 3/2 u2 c12 + 1/2 u3 c13 + 3/2 w2^2 s12 + 1/2 w3^2 s13)
///    + M l^2 (u1 + u2 c12 + u3 c13 + w2^2 s12 + w3^2 s13) + g l (5/2 m + M) sin a1
/// Q2 = m l^2 (3/2 u1 c12 + 4/3 u2 + 1/2 u3 c23 - 3/2 w1^2 s12 + 1/2 w3^2 s23)
///    + M l^2 (u1 c12 + u2 + u3 c23 - w1^2 s12 + w3^2 s23) + g l (3/2 m + M) sin a2
/// Q3 = m l^2 (1/2 u1 c13 + 1/2 u2 c23 + 1/3 u3 - 1/2 w1^2 s13 - 1/2 w2^2 s23)
///    + M l^2 (u1 c13 + u2 c23 + u3 - w1^2 s13 - w2^2 s23) + g l (1/2 m + M) sin a3
/// ```
struct Eq153To155 {
    inertial: Vector3<f64>,
    velocity: Vector3<f64>,
    gravity: Vector3<f64>,
}

fn eq153_155_corrected(alpha: &Vector3<f64>, w: &Vector3<f64>, u: &Vector3<f64>) -> Eq153To155 {
    let (m, tip, l, g) = (M_ROD, M_TIP, L, G);
    let ml2 = m * l * l;
    let tl2 = tip * l * l;
    let s = |i: usize, j: usize| (alpha[i] - alpha[j]).sin();
    let c = |i: usize, j: usize| (alpha[i] - alpha[j]).cos();
    let (s12, s13, s23) = (s(0, 1), s(0, 2), s(1, 2));
    let (c12, c13, c23) = (c(0, 1), c(0, 2), c(1, 2));
    let (w1s, w2s, w3s) = (w[0] * w[0], w[1] * w[1], w[2] * w[2]);
    let inertial = Vector3::new(
        ml2 * (7.0 / 3.0 * u[0] + 1.5 * u[1] * c12 + 0.5 * u[2] * c13) + tl2 * (u[0] + u[1] * c12 + u[2] * c13),
        ml2 * (1.5 * u[0] * c12 + 4.0 / 3.0 * u[1] + 0.5 * u[2] * c23) + tl2 * (u[0] * c12 + u[1] + u[2] * c23),
        ml2 * (0.5 * u[0] * c13 + 0.5 * u[1] * c23 + u[2] / 3.0) + tl2 * (u[0] * c13 + u[1] * c23 + u[2]),
    );
    let velocity = Vector3::new(
        ml2 * (1.5 * w2s * s12 + 0.5 * w3s * s13) + tl2 * (w2s * s12 + w3s * s13),
        ml2 * (-1.5 * w1s * s12 + 0.5 * w3s * s23) + tl2 * (-w1s * s12 + w3s * s23),
        ml2 * (-0.5 * w1s * s13 - 0.5 * w2s * s23) + tl2 * (-w1s * s13 - w2s * s23),
    );
    let gravity = Vector3::new(
        g * l * (2.5 * m + tip) * alpha[0].sin(),
        g * l * (1.5 * m + tip) * alpha[1].sin(),
        g * l * (0.5 * m + tip) * alpha[2].sin(),
    );
    Eq153To155 { inertial, velocity, gravity }
}

#[test]
fn angle_map_is_relative_with_pi_offset() {
    let tree = pendulum();
    let (t, a0) = tree.angle_map();
    assert_eq!(*t, t_map());
    assert_eq!(*a0, Vector3::repeat(PI));
    for (q, _, _) in states().into_iter().take(10) {
        let tr = tree.trig(&q);
        let err = (tr.a - (t_map() * q + Vector3::repeat(PI))).amax();
        assert!(err < 1e-15, "tree angles are not alpha + pi: {err:e}");
    }
}

/// `1/2 qd^T M(q) qd` equals report eq. 146 with `alpha_dot = T qd`.
#[test]
fn kinetic_energy_matches_eq146() {
    let tree = pendulum();
    for (q, qd, _) in states() {
        let tr = tree.trig(&q);
        let k_tree = 0.5 * qd.dot(&(tree.mass_matrix(&tr) * qd));
        let alpha = t_map() * q;
        let k_report = kinetic_energy_eq146(M_ROD, L, M_TIP, &(t_map() * qd), &alpha);
        let err = rel(k_tree, k_report, 0.0);
        assert!(err < TOL, "K: tree {k_tree} vs eq. 146 {k_report} (rel {err:e}) at q = {q}, qd = {qd}");
    }
}

/// The tree's potential equals `potential_energy_eq142`, and that function's
/// gradient is minus eq. 142-144 (checked by central differences).
#[test]
fn potential_matches_eq142_to_144() {
    let tree = pendulum();
    // largest |V|: all masses straight up or down
    let v_scale = G * L * (4.5 * M_ROD + 3.0 * M_TIP);
    for (q, _, _) in states() {
        let tr = tree.trig(&q);
        let alpha = t_map() * q;
        let v_tree = tree.potential_energy(&tr);
        let v_report = potential_energy_eq142(M_ROD, L, M_TIP, G, &alpha);
        let err = rel(v_tree, v_report, v_scale);
        assert!(err < TOL, "V: tree {v_tree} vs eq. 142 potential {v_report} (rel {err:e}) at q = {q}");

        // -dV/dalpha by central differences (step 1e-6: truncation ~1e-12, roundoff ~1e-9 N m)
        let h = 1e-6;
        let grad = Vector3::from_fn(|i, _| {
            let mut ap = alpha;
            let mut am = alpha;
            ap[i] += h;
            am[i] -= h;
            -(potential_energy_eq142(M_ROD, L, M_TIP, G, &ap) - potential_energy_eq142(M_ROD, L, M_TIP, G, &am))
                / (2.0 * h)
        });
        let f = gravity_forces_eq142_144(&alpha);
        let err = rel_vec(&grad, &f, G * L * M_ROD);
        assert!(err < 1e-8, "-grad V {grad} vs eq. 142-144 {f} (rel {err:e})");
    }
}

/// `g(q) = -T^T F_abs` with `F_abs` from eq. 142-144 (our g is on the left-hand side).
#[test]
fn gravity_forces_match_eq142_to_144() {
    let tree = pendulum();
    let scale = G * L * (2.5 * M_ROD + M_TIP);
    for (q, _, _) in states() {
        let tr = tree.trig(&q);
        let alpha = t_map() * q;
        let f_rel = t_map().transpose() * gravity_forces_eq142_144(&alpha);
        let g_tree = tree.gravity(&tr);
        let err = rel_vec(&g_tree, &(-f_rel), scale);
        assert!(err < TOL, "g(q) {g_tree} vs -T^T F(142-144) {} (rel {err:e}) at q = {q}", -f_rel);
    }
}

/// Mass matrix, Coriolis forces, gravity and the full equations of motion
/// against the corrected eq. 153-155.
#[test]
fn equations_of_motion_match_corrected_eq153_to_155() {
    let tree = pendulum();
    let t = t_map();
    let zero = Vector3::zeros();
    for (q, qd, qdd) in states() {
        let tr = tree.trig(&q);
        let alpha = t * q;
        let (w, u) = (t * qd, t * qdd);

        // M(q) = T^T M_abs T, M_abs column j = inertial part at alpha_ddot = e_j
        let m_abs = Matrix3::from_fn(|i, j| {
            eq153_155_corrected(&alpha, &zero, &Vector3::from_fn(|k, _| f64::from(k == j))).inertial[i]
        });
        let m_tree = tree.mass_matrix(&tr);
        let m_rel = t.transpose() * m_abs * t;
        let err = (m_tree - m_rel).amax() / m_tree.amax();
        assert!(err < TOL, "M(q) vs eq. 153-155 (rel {err:e}) at q = {q}");

        let e = eq153_155_corrected(&alpha, &w, &u);
        let b_tree = tree.coriolis_forces(&tr, &qd);
        let b_report = t.transpose() * e.velocity;
        let v_scale = (M_ROD + M_TIP) * L * L * w.amax().powi(2);
        let err = rel_vec(&b_tree, &b_report, v_scale);
        assert!(err < TOL, "B qd {b_tree} vs eq. 153-155 {b_report} (rel {err:e}) at q = {q}, qd = {qd}");

        let g_tree = tree.gravity(&tr);
        let g_report = t.transpose() * e.gravity;
        let err = rel_vec(&g_tree, &g_report, G * L * M_ROD);
        assert!(err < TOL, "g vs eq. 153-155 (rel {err:e}) at q = {q}");

        // Full equations: the joint torques are the moments, tau = (M1, M2, M3);
        // eq. 153-155 (times m l^2) say Q_abs = (M1 - M2, M2 - M3, M3).
        let m_qdd = m_tree * qdd;
        let tau = m_qdd + b_tree + g_tree;
        let moments_abs = Vector3::new(tau[0] - tau[1], tau[1] - tau[2], tau[2]);
        let q_abs = e.inertial + e.velocity + e.gravity;
        let scale = m_qdd.amax().max(b_tree.amax()).max(g_tree.amax());
        let err = rel_vec(&q_abs, &moments_abs, scale);
        assert!(err < TOL, "eq. 153-155 residual (rel {err:e}) at q = {q}, qd = {qd}, qdd = {qdd}");
    }
}
