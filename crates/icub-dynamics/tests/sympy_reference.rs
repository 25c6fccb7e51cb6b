//! The closed form against golden values from an independent symbolic
//! derivation (`tools/derive/sagittal_sympy.py`: sympy, Lagrange's equations
//! from the kinetic and potential energy in the relative angles, Christoffel
//! Coriolis matrix), stored in `tests/data/sympy_reference.json` at the
//! repository root. Regenerate that file with
//! `python3 tools/derive/sagittal_sympy.py` after a change to the default
//! parameters, and check it with `--check`.

use icub_dynamics::nalgebra::{Matrix6, Vector6};
use icub_dynamics::{Model, Params};
use serde_json::Value;

const REFERENCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/sympy_reference.json");

/// Relative to the largest entry of each quantity at each state: the sympy
/// values are exact to 40 digits, so this is the closed form's roundoff.
const RTOL: f64 = 1e-12;

fn load() -> Value {
    let text = std::fs::read_to_string(REFERENCE).unwrap_or_else(|e| panic!("cannot read {REFERENCE}: {e}"));
    serde_json::from_str(&text).expect("sympy_reference.json is valid JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn vec6(v: &Value) -> Vector6<f64> {
    let a = v.as_array().expect("an array of 6 numbers");
    assert_eq!(a.len(), 6);
    Vector6::from_fn(|i, _| num(&a[i]))
}

fn mat6(v: &Value) -> Matrix6<f64> {
    let rows = v.as_array().expect("a 6 x 6 array (row-major)");
    assert_eq!(rows.len(), 6);
    Matrix6::from_fn(|i, j| num(&rows[i].as_array().expect("a row")[j]))
}

/// `max |a - b| / max |b|`.
fn rel_err<const R: usize, const C: usize>(
    a: &icub_dynamics::nalgebra::SMatrix<f64, R, C>,
    b: &icub_dynamics::nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    let scale = b.amax();
    if scale == 0.0 {
        return (a - b).amax();
    }
    (a - b).amax() / scale
}

/// The golden file was made from the default parameters; a stale file is a
/// test-setup error, not a dynamics error, so say how to regenerate it.
fn check_parameters(reference: &Value, params: &Params) {
    let seg = &reference["segments"];
    let stale = "tests/data/sympy_reference.json is stale: regenerate it with \
                 `python3 tools/derive/sagittal_sympy.py`";
    let pairs = [
        ("shank", "mass_kg", params.shank.mass_kg),
        ("shank", "length_m", params.shank.length_m),
        ("shank", "com_from_upper_joint_m", params.shank.com_from_upper_joint_m),
        ("shank", "com_forward_m", params.shank.com_forward_m),
        ("shank", "inertia_kgm2", params.shank.inertia_kgm2),
        ("thigh", "mass_kg", params.thigh.mass_kg),
        ("thigh", "length_m", params.thigh.length_m),
        ("thigh", "com_from_upper_joint_m", params.thigh.com_from_upper_joint_m),
        ("thigh", "com_forward_m", params.thigh.com_forward_m),
        ("thigh", "inertia_kgm2", params.thigh.inertia_kgm2),
        ("foot", "mass_kg", params.foot.mass_kg),
        ("pelvis", "mass_kg", params.pelvis.mass_kg),
        ("pelvis", "length_m", params.pelvis.length_m),
        ("pelvis", "com_from_hip_m", params.pelvis.com_from_hip_m),
        ("pelvis", "com_forward_m", params.pelvis.com_forward_m),
        ("pelvis", "inertia_kgm2", params.pelvis.inertia_kgm2),
        ("trunk", "mass_kg", params.trunk.mass_kg),
        ("trunk", "com_from_waist_m", params.trunk.com_from_waist_m),
        ("trunk", "com_forward_m", params.trunk.com_forward_m),
        ("trunk", "inertia_kgm2", params.trunk.inertia_kgm2),
    ];
    for (s, f, ours) in pairs {
        assert_eq!(num(&seg[s][f]), ours, "{s}.{f}: {stale}");
    }
    assert_eq!(num(&reference["gravity_m_s2"]), params.gravity_m_s2, "{stale}");
}

#[test]
fn closed_form_matches_sympy_reference() {
    let reference = load();
    let cases = reference["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 2, "one case per use_com_offsets value");
    for case in cases {
        let use_offsets = case["use_com_offsets"].as_bool().expect("use_com_offsets");
        let mut params = Params::icub();
        check_parameters(&reference, &params);
        params.use_com_offsets = use_offsets;
        let model = Model::new(params).expect("default parameters are valid");

        // The lumped links first: a mismatch there explains any mismatch below.
        let golden_links = case["links"].as_array().expect("links");
        for (link, g) in model.links().iter().zip(golden_links) {
            let k = g["index"].as_u64().unwrap();
            for (name, ours, theirs) in [
                ("mass_kg", link.mass_kg, num(&g["mass_kg"])),
                ("length_m", link.length_m, num(&g["length_m"])),
                ("com_along_m", link.com_along_m, num(&g["com_along_m"])),
                ("com_perp_m", link.com_perp_m, num(&g["com_perp_m"])),
                ("inertia_kgm2", link.inertia_kgm2, num(&g["inertia_kgm2"])),
            ] {
                assert!(
                    (ours - theirs).abs() <= 1e-13 * theirs.abs().max(1e-3),
                    "use_com_offsets = {use_offsets}: link {k} {name} = {ours:e}, sympy lumping {theirs:e}"
                );
            }
        }

        let states = case["states"].as_array().expect("states");
        assert_eq!(states.len() as u64, reference["n_states"].as_u64().unwrap());
        let mut worst = [0.0f64; 4];
        for (s, st) in states.iter().enumerate() {
            let q = vec6(&st["q"]);
            let qd = vec6(&st["qd"]);
            let errs = [
                rel_err(&model.mass_matrix(&q), &mat6(&st["mass_matrix"])),
                rel_err(&model.coriolis_matrix(&q, &qd), &mat6(&st["coriolis_matrix"])),
                rel_err(&model.coriolis_forces(&q, &qd), &vec6(&st["coriolis_forces"])),
                rel_err(&model.gravity(&q), &vec6(&st["gravity"])),
            ];
            for (w, e) in worst.iter_mut().zip(errs) {
                *w = w.max(e);
            }
            for (name, e) in ["mass_matrix", "coriolis_matrix", "coriolis_forces", "gravity"].iter().zip(errs) {
                assert!(
                    e < RTOL,
                    "use_com_offsets = {use_offsets}, state {s}: {name} differs from sympy by {e:e} \
                     (relative to its largest entry) at q = {:?}, qd = {:?}",
                    q.as_slice(),
                    qd.as_slice()
                );
            }
        }
        println!(
            "use_com_offsets = {use_offsets}: max relative error over {} states: M {:.2e}, B {:.2e}, B qd {:.2e}, g {:.2e}",
            states.len(),
            worst[0],
            worst[1],
            worst[2],
            worst[3]
        );
    }
}
