//! Property tests over random parameter sets, valid and invalid (docs/reliability.md):
//! construction either succeeds with a physically valid model (M(q) finite,
//! symmetric and positive definite, finite dynamics) or fails with an error
//! naming a field that was changed.

use icub_dynamics::nalgebra::Vector6;
use icub_dynamics::{Model, ParamError, Params};
use proptest::prelude::*;

/// Every numeric field by the name errors use, with a setter.
type Setter = fn(&mut Params, f64);

fn fields() -> Vec<(String, Setter)> {
    let mut v: Vec<(String, Setter)> = vec![
        ("gravity_m_s2".into(), |p, x| p.gravity_m_s2 = x),
        ("shank.mass_kg".into(), |p, x| p.shank.mass_kg = x),
        ("shank.length_m".into(), |p, x| p.shank.length_m = x),
        ("shank.com_from_upper_joint_m".into(), |p, x| p.shank.com_from_upper_joint_m = x),
        ("shank.com_forward_m".into(), |p, x| p.shank.com_forward_m = x),
        ("shank.inertia_kgm2".into(), |p, x| p.shank.inertia_kgm2 = x),
        ("thigh.mass_kg".into(), |p, x| p.thigh.mass_kg = x),
        ("thigh.length_m".into(), |p, x| p.thigh.length_m = x),
        ("thigh.com_from_upper_joint_m".into(), |p, x| p.thigh.com_from_upper_joint_m = x),
        ("thigh.com_forward_m".into(), |p, x| p.thigh.com_forward_m = x),
        ("thigh.inertia_kgm2".into(), |p, x| p.thigh.inertia_kgm2 = x),
        ("foot.mass_kg".into(), |p, x| p.foot.mass_kg = x),
        ("foot.com_forward_m".into(), |p, x| p.foot.com_forward_m = x),
        ("foot.com_up_m".into(), |p, x| p.foot.com_up_m = x),
        ("foot.inertia_kgm2".into(), |p, x| p.foot.inertia_kgm2 = x),
        ("foot.ankle_height_m".into(), |p, x| p.foot.ankle_height_m = x),
        ("foot.sole_front_m".into(), |p, x| p.foot.sole_front_m = x),
        ("foot.sole_back_m".into(), |p, x| p.foot.sole_back_m = x),
        ("pelvis.mass_kg".into(), |p, x| p.pelvis.mass_kg = x),
        ("pelvis.length_m".into(), |p, x| p.pelvis.length_m = x),
        ("pelvis.com_from_hip_m".into(), |p, x| p.pelvis.com_from_hip_m = x),
        ("pelvis.com_forward_m".into(), |p, x| p.pelvis.com_forward_m = x),
        ("pelvis.inertia_kgm2".into(), |p, x| p.pelvis.inertia_kgm2 = x),
        ("trunk.mass_kg".into(), |p, x| p.trunk.mass_kg = x),
        ("trunk.com_from_waist_m".into(), |p, x| p.trunk.com_from_waist_m = x),
        ("trunk.com_forward_m".into(), |p, x| p.trunk.com_forward_m = x),
        ("trunk.inertia_kgm2".into(), |p, x| p.trunk.inertia_kgm2 = x),
        ("joints.coulomb_smoothing_rad_s".into(), |p, x| p.joints.coulomb_smoothing_rad_s = x),
    ];
    // Per-joint arrays: one setter per index (fn pointers cannot capture it).
    macro_rules! per_joint {
        ($name:literal, $($field:ident).+) => {{
            let s: [Setter; 6] = [
                |p, x| p.$($field).+[0] = x, |p, x| p.$($field).+[1] = x, |p, x| p.$($field).+[2] = x,
                |p, x| p.$($field).+[3] = x, |p, x| p.$($field).+[4] = x, |p, x| p.$($field).+[5] = x,
            ];
            for (i, f) in s.into_iter().enumerate() {
                v.push((format!("{}[{i}]", $name), f));
            }
        }};
    }
    per_joint!("joints.armature_kgm2", joints.armature_kgm2);
    per_joint!("joints.viscous_nms_per_rad", joints.viscous_nms_per_rad);
    per_joint!("joints.coulomb_nm", joints.coulomb_nm);
    per_joint!("joints.position_min_rad", joints.position_min_rad);
    per_joint!("joints.position_max_rad", joints.position_max_rad);
    v
}

/// Any f64 a file might hold: special values, signed zeros and subnormals,
/// and magnitudes from 1e-300 to 1e300 of either sign, log-uniformly.
fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => prop::sample::select(vec![
            0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MIN_POSITIVE, 5e-324, f64::MAX, -f64::MAX,
        ]),
        6 => (any::<bool>(), -300.0f64..300.0).prop_map(|(neg, e)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) }),
        3 => (any::<bool>(), -4.0f64..2.0).prop_map(|(neg, e)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) }),
    ]
}

fn states() -> impl Strategy<Value = (Vector6<f64>, Vector6<f64>, Vector6<f64>)> {
    let v = |r: f64| prop::array::uniform6(-r..r).prop_map(Vector6::from);
    (v(std::f64::consts::PI), v(5.0), v(50.0))
}

/// The model is physically valid at these states: M finite, symmetric, SPD;
/// gravity, forward dynamics and energy finite.
fn check_model(model: &Model, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Result<(), TestCaseError> {
    for q in [Vector6::zeros(), *q] {
        let m = model.mass_matrix(&q);
        prop_assert!(m.iter().all(|v| v.is_finite()), "M not finite at {q}: {m}");
        prop_assert!(m == m.transpose(), "M not symmetric at {q}");
        prop_assert!(m.cholesky().is_some(), "M not positive definite at {q}: {m}");
        prop_assert!(model.gravity(&q).iter().all(|v| v.is_finite()));
        let qdd = model.forward_dynamics(&q, qd, tau);
        prop_assert!(qdd.as_ref().is_ok_and(|a| a.iter().all(|v| v.is_finite())), "q̈ {qdd:?} at {q}");
        let e = model.energy(&q, qd);
        prop_assert!(e.kinetic_j.is_finite() && e.kinetic_j >= 0.0 && e.potential_j.is_finite(), "{e:?}");
    }
    Ok(())
}

/// The error names one of the changed fields (a position limit by its joint,
/// an inertia about a joint by its segment).
fn names_a_changed_field(e: &ParamError, changed: &[&str]) -> bool {
    let msg = e.to_string();
    changed.iter().any(|f| {
        let segment = f.split('.').next().unwrap_or(f);
        match e {
            ParamError::LimitsOrder { joint, .. } => {
                f.starts_with("joints.position_") && f.ends_with(&format!("[{}]", joint_index(joint)))
            }
            ParamError::Degenerate { field, .. } => *field == segment,
            _ => msg.contains(&format!("`{f}`")),
        }
    })
}

fn joint_index(name: &str) -> usize {
    icub_dynamics::JOINT_NAMES.iter().position(|n| *n == name).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, .. ProptestConfig::default() })]

    /// One to three fields of the iCub set to arbitrary values (with or
    /// without the CoM offsets): a valid model, or an error naming one of them.
    #[test]
    fn arbitrary_values_give_a_valid_model_or_name_the_field(
        picks in prop::collection::vec((any::<prop::sample::Index>(), any_value()), 1..4),
        offsets in any::<bool>(),
        (q, qd, tau) in states(),
    ) {
        let all = fields();
        let mut p = Params::icub_with_armature();
        p.use_com_offsets = offsets;
        let mut changed = Vec::new();
        for (ix, value) in &picks {
            let (name, set) = &all[ix.index(all.len())];
            set(&mut p, *value);
            changed.push(name.as_str());
        }
        match Model::new(p.clone()) {
            Ok(model) => check_model(&model, &q, &qd, &tau)?,
            Err(e) => prop_assert!(names_a_changed_field(&e, &changed), "{e} does not name one of {changed:?}"),
        }
        // Accepted parameters round-trip through both file formats exactly.
        if p.validate().is_ok() {
            prop_assert_eq!(Params::from_json_str(&p.to_json_string()), Ok(p.clone()));
            prop_assert_eq!(Params::from_toml_str(&p.to_toml_string()), Ok(p));
        }
    }

    /// Every field drawn inside its documented range at once: accepted (unless
    /// a leaf link has no inertia about its joint, which is named), and physically valid.
    #[test]
    fn parameters_inside_the_documented_ranges_are_accepted_and_valid(
        masses in prop::array::uniform5(-3.0f64..3.0),
        lengths in prop::array::uniform3(-3.0f64..1.0),
        coms in prop::array::uniform8(-10.0f64..10.0),
        inertias in prop::array::uniform4(0.0f64..1e3),
        tiny_inertias in prop::array::uniform4(any::<bool>()),
        armature in prop::array::uniform6(0.0f64..1e3),
        gravity in 1e-3f64..100.0,
        offsets in any::<bool>(),
        (q, qd, tau) in states(),
    ) {
        let mut p = Params::icub();
        let m = masses.map(|e| 10f64.powf(e));
        let l = lengths.map(|e| 10f64.powf(e));
        let i: Vec<f64> = inertias.iter().zip(tiny_inertias).map(|(v, t)| if t { v * 1e-9 } else { *v }).collect();
        p.gravity_m_s2 = gravity;
        p.use_com_offsets = offsets;
        (p.shank.mass_kg, p.thigh.mass_kg, p.foot.mass_kg, p.pelvis.mass_kg, p.trunk.mass_kg) =
            (m[0], m[1], m[2], m[3], m[4]);
        (p.shank.length_m, p.thigh.length_m, p.pelvis.length_m) = (l[0], l[1], l[2]);
        (p.shank.com_from_upper_joint_m, p.shank.com_forward_m) = (coms[0], coms[1]);
        (p.thigh.com_from_upper_joint_m, p.thigh.com_forward_m) = (coms[2], coms[3]);
        (p.pelvis.com_from_hip_m, p.pelvis.com_forward_m) = (coms[4], coms[5]);
        (p.trunk.com_from_waist_m, p.trunk.com_forward_m) = (coms[6], coms[7]);
        (p.shank.inertia_kgm2, p.thigh.inertia_kgm2, p.pelvis.inertia_kgm2, p.trunk.inertia_kgm2) =
            (i[0], i[1], i[2], i[3]);
        p.joints.armature_kgm2 = armature;
        match Model::new(p) {
            Ok(model) => check_model(&model, &q, &qd, &tau)?,
            Err(e) => prop_assert!(matches!(e, ParamError::Degenerate { .. }), "in-range parameters refused: {e}"),
        }
    }
}
