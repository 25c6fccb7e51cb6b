//! A gait CSV of one's own through the human-gait pipeline (docs/gait-data.md):
//! the example file (120 Hz, milliseconds, degrees, knee extension and ankle
//! plantarflexion positive, its conventions in `#!` lines) gives the same
//! reference as the same numbers converted by hand to Winter's conventions;
//! its scenario runs; the scenario's `[gait.columns]` override the file; bad
//! files are refused with the line, row and column.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use icub_sim::gait::human::{FlexionSign, GaitColumns, GaitRecord, HumanGait, HumanGaitError, HumanGaitOptions};
use icub_sim::io::scenario::Scenario;
use icub_sim::record::{NullRecorder, Outcome};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/gait")
}

fn example_text() -> String {
    std::fs::read_to_string(examples().join("synthetic_gait.csv")).unwrap()
}

/// The example's numbers rewritten by hand (not by the parser under test) in
/// Winter's conventions: seconds, radians, flexion and dorsiflexion positive.
fn in_winters_conventions(text: &str) -> String {
    let mut rows = text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    assert_eq!(rows.next().unwrap(), "frame,t_ms,RHipAngles_X,RKneeAngles_X,RAnkleAngles_X");
    let mut out = String::from("time_s,hip_rad,knee_rad,ankle_rad\n");
    for r in rows {
        let v: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
        let rad = |deg: f64| deg * PI / 180.0;
        out += &format!("{:e},{:e},{:e},{:e}\n", v[1] / 1000.0, rad(v[2]), rad(-v[3]), rad(-v[4]));
    }
    out
}

#[test]
fn the_example_file_is_read_in_its_own_conventions() {
    let text = example_text();
    let own = GaitRecord::from_csv_str(&text).unwrap();
    let winter_like = GaitRecord::from_csv_str(&in_winters_conventions(&text)).unwrap();
    assert_eq!(own.len(), 184);
    assert_eq!(own.stride_rows, Some((12, 144)), "the stride rows from the file's header");
    assert!((own.frame_interval_s - 1.0 / 120.0).abs() < 1e-9, "{}", own.frame_interval_s);
    // First data row: 250 ms, hip 31.744 deg flexed, knee -16.034 (extension
    // positive: 16.034 deg flexed), ankle -0.984 (plantarflexion positive: dorsiflexed).
    assert!((own.time_s[0] - 0.25).abs() < 1e-15);
    assert!((own.hip_rad[0] - 31.744f64.to_radians()).abs() < 1e-15);
    assert!((own.knee_rad[0] - 16.034f64.to_radians()).abs() < 1e-15);
    assert!((own.ankle_rad[0] - 0.984f64.to_radians()).abs() < 1e-15);
    for (a, b) in [(&own.hip_rad, &winter_like.hip_rad), (&own.knee_rad, &winter_like.knee_rad)] {
        let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-15, "{worst}");
    }
    // The same gait: references equal at any time.
    let rows = HumanGaitOptions { stride_first_row: Some(12), stride_last_row: Some(144), ..Default::default() };
    let a = HumanGait::from_record(&own, HumanGaitOptions::default()).unwrap();
    let b = HumanGait::from_record(&winter_like, rows).unwrap();
    assert_eq!(a.period_samples(), 1100, "1.10 s at 1 kHz");
    let mut worst = 0.0f64;
    for i in 0..=400 {
        let t = i as f64 * 0.0061;
        let (ra, rb) = (a.at(t), b.at(t));
        worst = worst.max((ra.q - rb.q).amax()).max((ra.qd - rb.qd).amax() * 1e-2).max((ra.qdd - rb.qdd).amax() * 1e-4);
    }
    println!("own conventions vs converted by hand: largest difference {worst:.2e} (q rad; qd, qdd scaled)");
    assert!(worst < 1e-9, "{worst}");
    // And not trivially: the knee's sign matters (θ2 = −knee: the stance knee bends negative).
    assert!(a.at(0.8).q[1] < -0.5, "{:?}", a.at(0.8).q);
}

#[test]
fn the_example_scenario_runs_its_own_gait() {
    let path = examples().join("own_gait_pd.toml");
    let (sc, file) = Scenario::load(path.to_str().unwrap()).unwrap();
    let report = sc.run_report(file.as_deref().and_then(Path::parent), &mut NullRecorder).unwrap();
    let s = &report.summary;
    assert_eq!(s.outcome, Outcome::Completed);
    assert_eq!(report.tracking.period_s, Some(1.1));
    let rms = (report.tracking.periods.last().unwrap().rms_error_rad.norm_squared() / 6.0).sqrt();
    println!(
        "own_gait_pd: {} periods, last period RMS {rms:.4} rad, peak torques {:?}",
        report.tracking.periods.len(),
        s.joints.peak_torque_nm.as_slice()
    );
    assert!(rms > 1e-3 && rms < 0.1, "{rms}");
}

#[test]
fn the_scenario_overrides_the_files_conventions() {
    let toml = r#"
        name = "own"
        [sim]
        duration_s = 0.1
        ground = false
        [gait]
        kind = "human"
        data = "synthetic_gait.csv"
        [gait.columns]
        knee_positive = "flexion"
        [controller]
        kind = "second_order_pd"
        structure = "a"
        wn_rad_s = 50.0
        zeta = 0.9
    "#;
    let sc = Scenario::from_toml_str(toml, "own.toml").unwrap();
    let icub_sim::gait::GaitSpec::Human(o) = &sc.gait else { panic!("human gait") };
    assert_eq!(o.columns.knee_positive, Some(FlexionSign::Flexion));
    let flipped = o.record(Some(&examples())).unwrap();
    assert!((flipped.knee_rad[0] + 16.034f64.to_radians()).abs() < 1e-15, "{}", flipped.knee_rad[0]);
    // It builds and runs (the file's other directives still hold).
    sc.run(Some(&examples()), &mut NullRecorder).unwrap();
}

/// Replaces the `n`th data row's value in column `col` of the example.
fn with_value(row: usize, col: usize, value: &str) -> String {
    let text = example_text();
    let header = text.lines().position(|l| l.starts_with("frame,")).unwrap();
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == header + 1 + row {
                let mut f: Vec<&str> = l.split(',').collect();
                f[col] = value;
                f.join(",")
            } else {
                l.to_string()
            }
        })
        .collect();
    lines.join("\n")
}

#[test]
fn bad_files_name_the_line_row_and_column() {
    let text = example_text();
    let cases: Vec<(String, &str)> = vec![
        (text.replace("RKneeAngles_X,RAnkle", "RKnee,RAnkle"), "line 17: the header has no `RKneeAngles_X` column"),
        (with_value(40, 3, "NaN"), "line 58 (data row 40), column `RKneeAngles_X`: NaN is not finite"),
        (with_value(40, 2, "abc"), "line 58 (data row 40), column `RHipAngles_X`: `abc` is not a number"),
        (with_value(7, 1, "250.0"), "line 25 (data row 7), column `t_ms`: 0.25 s does not come after"),
        (with_value(7, 1, "310.0"), "line 25 (data row 7), column `t_ms`: 0.31 s is off the uniform grid"),
        (with_value(3, 4, "400"), "line 21 (data row 3), column `RAnkleAngles_X`"),
        (text.replace("#! angle_unit = deg\n", ""), "column `RHipAngles_X` has no unit"),
        (text.replace("#! angle_unit = deg", "#! angle_units = deg"), "line 11: directive: unknown key `angle_units`"),
        (
            text.replace("#! knee_positive = extension", "#! knee_positive = up"),
            "line 13: directive: `knee_positive` = up",
        ),
        (text.replace("#! stride_last_row = 144\n", ""), "state both"),
        (text.replace("#! stride_first_row = 12", "#! stride_first_row = -1"), "not a row number"),
    ];
    for (bad, want) in &cases {
        let e = GaitRecord::from_csv_str(bad).unwrap_err().to_string();
        assert!(e.contains(want), "expected `{want}` in: {e}");
    }
    // A unit stated against a column's suffix.
    let rows = "time_s,hip_deg,knee_deg,ankle_deg\n0,1,2,3\n0.1,1,2,3\n0.2,1,2,3\n0.3,1,2,3\n0.4,1,2,3\n";
    let e = GaitRecord::from_csv_str(&format!("#! angle_unit = rad\n{rows}")).unwrap_err().to_string();
    assert!(e.contains("line 2: column `hip_deg`'s suffix contradicts angle_unit = rad"), "{e}");
    // Stride rows outside the data: the fields and the rows there are.
    let late = text.replace("#! stride_last_row = 144", "#! stride_last_row = 500");
    let e = HumanGait::from_record(&GaitRecord::from_csv_str(&late).unwrap(), HumanGaitOptions::default()).unwrap_err();
    assert_eq!(e, HumanGaitError::StrideRows { first: 12, last: 500, rows: 184 });
    assert!(e.to_string().contains("stride_last_row = 500 do not fit the data (184 data rows, 0..=183"), "{e}");
    // Through a scenario the error names the file too; a missing file names its path.
    let dir = std::env::temp_dir().join(format!("icub_gait_data_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.csv"), with_value(40, 3, "NaN")).unwrap();
    for (data, want) in [
        ("bad.csv", "bad.csv`: gait CSV line 58 (data row 40), column `RKneeAngles_X`: NaN is not finite"),
        ("absent.csv", "absent.csv`: cannot read it"),
    ] {
        let o = HumanGaitOptions { data: Some(data.into()), ..Default::default() };
        let e = o.build(Some(&dir)).err().unwrap().to_string();
        assert!(e.contains(want), "expected `{want}` in: {e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    // Columns without a file are refused, not applied to Winter's table.
    let o = HumanGaitOptions {
        columns: GaitColumns { knee_positive: Some(FlexionSign::Extension), ..Default::default() },
        ..Default::default()
    };
    assert_eq!(o.record(None).unwrap_err(), HumanGaitError::ColumnsWithoutData);
}
