//! `compare-export`: writes the planar model and the DARE plant for the peer
//! comparison of `benches/compare/run.sh`, all from one parameter file.
//!
//! ```text
//! cargo run --release -p icub-benches --bin compare-export -- OUT_DIR [PARAMS.{json,toml}]
//! ```
//!
//! Files written into `OUT_DIR`:
//! - `model.txt`: gravity, then one line per lumped link (report Figure 1):
//!   `mass_kg length_m com_along_m com_perp_m inertia_kgm2 armature_kgm2`. The
//!   topology is the fixed one of `py/tests/test_pinocchio.py` (checked here).
//! - `model.xml`: the same tree as MJCF for MuJoCo (hinges about ±y, pinned
//!   stance ankle, gravity, no contacts, no limits, 1 ms step).
//! - `check.txt`: one seeded random state `q qd tau`, our `M(q)` (row-major,
//!   armature included) and `q̈ = FD(q, qd, tau)` without friction, for the
//!   peers' sanity check.
//! - `states.txt`: 256 seeded random states `q qd tau` (the benches' draw), so
//!   every library is timed on the same inputs.
//! - `dare.json`: the 18-state, 6-input integral-action plant of `dare_18x6`
//!   (`A`, `B`, `Q`, `R`, row-major) and our solution `S`.

use std::fmt::Write as _;
use std::path::PathBuf;

use icub_benches::{bench_states, dare_plant};
use icub_dynamics::{Model, Params, nalgebra::DMatrix};

fn main() {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().expect("usage: compare-export OUT_DIR [PARAMS]"));
    let params = match args.next() {
        Some(p) => Params::from_file(&p).unwrap_or_else(|e| panic!("{p}: {e}")),
        None => Params::icub(),
    };
    std::fs::create_dir_all(&out).expect("create the output folder");
    let model = Model::new(params).expect("valid parameters");
    let links = model.links();
    // The topology hard-coded in the Pinocchio and MuJoCo models: (parent, angle_parent, sign).
    let expected = [(None, None, 1.0), (Some(0), Some(0), 1.0), (Some(1), Some(1), 1.0)];
    let expected = [
        expected[0],
        expected[1],
        expected[2],
        (Some(2), Some(2), 1.0),
        (Some(1), Some(2), -1.0),
        (Some(4), Some(4), -1.0),
    ];
    for (l, e) in links.iter().zip(expected) {
        assert_eq!((l.parent, l.angle_parent, l.sign), e, "unexpected tree topology");
    }
    let p = model.params();
    let arm = p.joints.armature_kgm2;

    let mut txt = format!("{:.17e}\n", p.gravity_m_s2);
    for (l, a) in links.iter().zip(arm) {
        writeln!(
            txt,
            "{:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
            l.mass_kg, l.length_m, l.com_along_m, l.com_perp_m, l.inertia_kgm2, a
        )
        .unwrap();
    }
    std::fs::write(out.join("model.txt"), txt).unwrap();
    std::fs::write(out.join("model.xml"), mjcf(&model)).unwrap();

    let states = bench_states(&model);
    let row = |v: &[f64]| v.iter().map(|x| format!("{x:.17e}")).collect::<Vec<_>>().join(" ");
    let mut st = String::new();
    for (q, qd, u) in &states {
        writeln!(st, "{} {} {}", row(q.as_slice()), row(qd.as_slice()), row(u.as_slice())).unwrap();
    }
    std::fs::write(out.join("states.txt"), st).unwrap();

    // Check state: friction left out of q̈ (the peers model none).
    let (q, qd, tau) = states[17];
    let qdd = model.forward_dynamics(&q, &qd, &(tau + model.friction(&qd))).unwrap();
    let m = model.mass_matrix(&q);
    let mut ck = String::new();
    for v in [q.as_slice(), qd.as_slice(), tau.as_slice()] {
        writeln!(ck, "{}", row(v)).unwrap();
    }
    writeln!(ck, "{}", row(m.transpose().as_slice())).unwrap(); // row-major
    writeln!(ck, "{}", row(qdd.as_slice())).unwrap();
    std::fs::write(out.join("check.txt"), ck).unwrap();

    let (a, b, q, r) = dare_plant();
    let s = icub_control::dare(&a, &b, &q, &r).expect("DARE of the bench plant").s;
    let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
    };
    let json = format!(
        "{{\"A\": {:?}, \"B\": {:?}, \"Q\": {:?}, \"R\": {:?}, \"S\": {:?}}}\n",
        rows(&a),
        rows(&b),
        rows(&q),
        rows(&r),
        rows(&s)
    );
    std::fs::write(out.join("dare.json"), json).unwrap();
    eprintln!("compare-export: wrote model.txt, model.xml, check.txt, states.txt, dare.json to {}", out.display());
}

/// The tree as MJCF: body frames are joint frames (+z along the link, +x its
/// `e_perp`), as in `py/tests/test_pinocchio.py`. MuJoCo needs a full inertia
/// that satisfies the triangle inequality: the out-of-plane moments are set
/// equal to the in-plane one (they do not enter planar motion).
fn mjcf(model: &Model) -> String {
    let l = model.links();
    let arm = model.params().joints.armature_kgm2;
    let g = model.params().gravity_m_s2;
    let body = |i: usize, name: &str, pos: f64, extra: &str, axis: &str| {
        let k = &l[i];
        let iy = k.inertia_kgm2;
        format!(
            "<body name=\"{name}\" pos=\"0 0 {pos:.17e}\"{extra}>\n\
             <joint name=\"{name}_j\" type=\"hinge\" axis=\"{axis}\" armature=\"{:.17e}\" damping=\"0\"/>\n\
             <inertial pos=\"{:.17e} 0 {:.17e}\" mass=\"{:.17e}\" diaginertia=\"{iy:.17e} {iy:.17e} {iy:.17e}\"/>\n",
            arm[i], k.com_perp_m, k.com_along_m, k.mass_kg
        )
    };
    let mut x = String::new();
    x += "<mujoco model=\"icub_sagittal\">\n";
    x += "<compiler angle=\"radian\" autolimits=\"true\"/>\n";
    writeln!(x, "<option timestep=\"0.001\" gravity=\"0 0 {:.17e}\" integrator=\"RK4\">", -g).unwrap();
    x += "<flag contact=\"disable\" constraint=\"disable\" frictionloss=\"disable\" limit=\"disable\"/>\n</option>\n";
    x += "<worldbody>\n";
    x += &body(0, "stance_shank", 0.0, "", "0 1 0");
    x += &body(1, "stance_thigh", l[0].length_m, "", "0 1 0");
    x += &body(2, "pelvis", l[1].length_m, "", "0 1 0");
    x += &body(3, "trunk", l[2].length_m, "", "0 1 0");
    x += "</body>\n";
    // Swing hip: at the pelvis origin (the hip), rotated by pi about y, axis -y.
    x += &body(4, "swing_thigh", 0.0, " quat=\"0 0 1 0\"", "0 -1 0");
    x += &body(5, "swing_shank", l[4].length_m, "", "0 -1 0");
    x += "</body>\n</body>\n</body>\n</body>\n</body>\n";
    x += "</worldbody>\n</mujoco>\n";
    x
}
