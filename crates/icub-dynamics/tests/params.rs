//! Parameter files: the embedded iCub defaults against the sourced data file,
//! round trips through JSON and TOML, and rejection of bad input with the field named.

use icub_dynamics::{Model, ParamError, Params};

fn data_file() -> serde_json::Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/icub_sagittal.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The six links lumped by `Model::new` from the per-segment parameters equal the
/// `links` table of data/icub_sagittal.json (lumped there independently from the URDF),
/// to its 6 digits; the on-axis swing-shank inertia differs by 9e-7 kg m^2 (see `lumped_links`).
#[test]
fn lumped_links_match_the_data_file() {
    let data = data_file();
    let mut with_offsets = Params::icub();
    with_offsets.use_com_offsets = true;
    let on_axis = Model::icub();
    let offsets = Model::new(with_offsets).unwrap();
    for (k, row) in data["links"].as_array().unwrap().iter().enumerate() {
        let f = |key: &str| row[key].as_f64();
        let (a, b) = (&on_axis.links()[k], &offsets.links()[k]);
        // The data file rounds to 6 significant digits.
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * (1.0 + y.abs()) + 1e-6;
        assert!(close(a.mass_kg, f("mass_kg").unwrap()), "link {k} mass");
        assert!(close(a.length_m, f("length_m").unwrap_or(0.0)), "link {k} length");
        assert!(close(a.com_along_m, f("com_m").unwrap()), "link {k} com {} vs {}", a.com_along_m, row["com_m"]);
        assert!(close(a.inertia_kgm2, f("inertia_kgm2").unwrap()), "link {k} inertia {}", a.inertia_kgm2);
        assert!(close(b.com_perp_m, f("com_perp_m").unwrap()), "link {k} com_perp {}", b.com_perp_m);
        assert_eq!(a.com_perp_m, 0.0, "on-axis model");
        assert_eq!(a.mass_kg, b.mass_kg, "offsets move CoMs only");
        // Re-lumping the swing shank and foot with or without the perpendicular
        // offsets changes its inertia by their spread, under 1e-6 kg m^2.
        assert!((a.inertia_kgm2 - b.inertia_kgm2).abs() < 1e-6, "link {k}");
    }
    let total = data["total_mass_kg"].as_f64().unwrap();
    assert!((on_axis.total_mass_kg() - total).abs() < 1e-4);
}

/// The linearised COG row at q = 0 equals the data file's (computed there from the URDF lumps).
#[test]
fn cog_row_matches_the_data_file() {
    let data = data_file();
    let cog = &data["cog_linearisation"];
    let model = Model::icub();
    for (key, include_foot) in [("this_model", false), ("this_model_including_stance_foot_mass", true)] {
        let want: Vec<f64> = cog[key].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let got = model.cog_row(include_foot);
        for i in 0..6 {
            assert!((got[i] - want[i]).abs() < 2e-6, "{key}[{i}]: {} vs {}", got[i], want[i]);
        }
    }
}

#[test]
fn json_and_toml_round_trip() {
    let p = Params::icub_with_armature();
    assert_eq!(Params::from_json_str(&p.to_json_string()).unwrap(), p);
    assert_eq!(Params::from_toml_str(&p.to_toml_string()).unwrap(), p);
    let dir = std::env::temp_dir().join(format!("icub-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in [("p.json", p.to_json_string()), ("p.toml", p.to_toml_string())] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        assert_eq!(Params::from_file(&path).unwrap(), p);
    }
    let bad = dir.join("p.yaml");
    std::fs::write(&bad, "x").unwrap();
    assert!(matches!(Params::from_file(&bad), Err(ParamError::UnknownFormat { .. })));
    assert!(matches!(Params::from_file(dir.join("missing.json")), Err(ParamError::Io { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn icub_toml_with(edit: impl Fn(&mut toml::Table)) -> String {
    let mut t: toml::Table = toml::from_str(&Params::icub().to_toml_string()).unwrap();
    edit(&mut t);
    toml::to_string(&t).unwrap()
}

fn err_of(edit: impl Fn(&mut toml::Table)) -> String {
    match Params::from_toml_str(&icub_toml_with(edit)) {
        Ok(_) => panic!("accepted invalid parameters"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn invalid_values_name_the_field() {
    let set = |seg: &'static str, key: &'static str, v: f64| {
        move |t: &mut toml::Table| {
            t[seg].as_table_mut().unwrap().insert(key.into(), toml::Value::Float(v));
        }
    };
    let cases = [
        (err_of(set("shank", "mass_kg", -1.0)), "shank.mass_kg"),
        (err_of(set("thigh", "length_m", 0.0)), "thigh.length_m"),
        (err_of(set("trunk", "inertia_kgm2", -0.1)), "trunk.inertia_kgm2"),
        (err_of(set("pelvis", "com_from_hip_m", f64::NAN)), "pelvis.com_from_hip_m"),
        (err_of(set("foot", "mass_kg", f64::INFINITY)), "foot.mass_kg"),
        (
            err_of(|t| {
                t.insert("gravity_m_s2".into(), toml::Value::Float(0.0));
            }),
            "gravity_m_s2",
        ),
    ];
    for (msg, field) in cases {
        assert!(msg.contains(field), "message {msg:?} does not name {field}");
    }
    let msg = err_of(|t| {
        t["joints"].as_table_mut().unwrap()["armature_kgm2"].as_array_mut().unwrap()[2] = toml::Value::Float(-1.0)
    });
    assert!(msg.contains("joints.armature_kgm2[2]"), "{msg}");
    let msg = err_of(|t| {
        let j = t["joints"].as_table_mut().unwrap();
        j["position_min_rad"].as_array_mut().unwrap()[1] = toml::Value::Float(1.0);
    });
    assert!(msg.contains("stance_knee"), "{msg}");
    let msg = err_of(|t| {
        let tr = t["trunk"].as_table_mut().unwrap();
        tr.insert("inertia_kgm2".into(), toml::Value::Float(0.0));
        tr.insert("com_from_waist_m".into(), toml::Value::Float(0.0));
    });
    assert!(msg.contains("trunk") && msg.contains("singular"), "{msg}");
}

#[test]
fn unknown_and_missing_keys_are_errors() {
    let msg = err_of(|t| {
        t["shank"].as_table_mut().unwrap().insert("mass_lb".into(), toml::Value::Float(3.0));
    });
    assert!(msg.contains("mass_lb"), "{msg}");
    let msg = err_of(|t| {
        t["thigh"].as_table_mut().unwrap().remove("inertia_kgm2");
    });
    assert!(msg.contains("inertia_kgm2"), "{msg}");
    let json = Params::icub().to_json_string().replace("\"trunk\"", "\"torso\"");
    let msg = Params::from_json_str(&json).unwrap_err().to_string();
    assert!(msg.contains("torso"), "{msg}");
}

#[test]
fn parse_errors_name_the_key_path_and_the_file() {
    let text = Params::icub().to_toml_string().replace("[shank]", "[shank]\ncolour = 3");
    let msg = Params::from_toml_str(&text).unwrap_err().to_string();
    assert!(msg.contains("shank") && msg.contains("colour"), "{msg}");
    let dir = std::env::temp_dir().join(format!("icub-parse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, &text).unwrap();
    let msg = Params::from_file(&path).unwrap_err().to_string();
    assert!(msg.contains("bad.toml") && msg.contains("colour"), "{msg}");
    // The extension is checked before the file is read.
    assert!(matches!(Params::from_file(dir.join("missing.yaml")), Err(ParamError::UnknownFormat { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}
