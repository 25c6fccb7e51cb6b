//! The triple-rod pendulum of report section 5.2 (Figure 3): three identical
//! uniform rods of mass `m` and length `l` hanging from a pin, joined by
//! frictionless pins, with a point mass `M` at the free end. A reference case
//! with an analytic kinetic energy (report eq. 146) for the planar-tree machinery.
//!
//! The report measures the absolute angles `α_i` from the downward vertical;
//! in this crate's convention (angle 0 = up) the rods point along `α_i + π`.
//! Coordinates here are relative, `q = (α1, α2 − α1, α3 − α2)`.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::planar_tree::{Attach, Link, PlanarTree};

/// Builds the pendulum as a planar tree with the tip mass lumped into rod 3.
pub fn triple_rod_pendulum(m_kg: f64, l_m: f64, tip_mass_kg: f64, gravity_m_s2: f64) -> PlanarTree<3> {
    let rod = |parent: Option<usize>| Link {
        parent,
        attach: Attach::DistalEnd,
        angle_parent: parent,
        sign: 1.0,
        offset_rad: if parent.is_none() { PI } else { 0.0 },
        mass_kg: m_kg,
        length_m: l_m,
        com_along_m: l_m / 2.0,
        com_perp_m: 0.0,
        inertia_kgm2: m_kg * l_m * l_m / 12.0,
    };
    PlanarTree::new([rod(None), rod(Some(0)), rod(Some(1)).with_tip_mass(tip_mass_kg)], gravity_m_s2)
}

/// Report eq. 146, kinetic energy (J) in the report's absolute angles and rates.
pub fn kinetic_energy_eq146(m: f64, l: f64, tip: f64, alpha_dot: &Vector3<f64>, alpha: &Vector3<f64>) -> f64 {
    let (w1, w2, w3) = (alpha_dot[0], alpha_dot[1], alpha_dot[2]);
    let c12 = (alpha[1] - alpha[0]).cos();
    let c23 = (alpha[2] - alpha[1]).cos();
    let c13 = (alpha[2] - alpha[0]).cos();
    0.5 * m
        * l
        * l
        * (7.0 / 3.0 * w1 * w1
            + 4.0 / 3.0 * w2 * w2
            + 1.0 / 3.0 * w3 * w3
            + 3.0 * w1 * w2 * c12
            + w2 * w3 * c23
            + w1 * w3 * c13)
        + 0.5
            * tip
            * l
            * l
            * (w1 * w1 + w2 * w2 + w3 * w3 + 2.0 * w1 * w2 * c12 + 2.0 * w2 * w3 * c23 + 2.0 * w1 * w3 * c13)
}

/// Potential energy (J) whose negative gradient is report eq. 142-144 (zero moments),
/// measured from the pin: `V = −g l [m (5/2 cos α1 + 3/2 cos α2 + 1/2 cos α3) + M (cos α1 + cos α2 + cos α3)]`.
pub fn potential_energy_eq142(m: f64, l: f64, tip: f64, g: f64, alpha: &Vector3<f64>) -> f64 {
    let (c1, c2, c3) = (alpha[0].cos(), alpha[1].cos(), alpha[2].cos());
    -g * l * (m * (2.5 * c1 + 1.5 * c2 + 0.5 * c3) + tip * (c1 + c2 + c3))
}
