//! The human gait (report section 8.5): parsing and its errors, the mapping of
//! Winter's angles to the six joints, resampling, the zero-phase filter, the
//! spectrum, the period-boundary smoothing, and the reference's derivatives.
//!
//! Run with `--nocapture` to see the numbers quoted in the module docs of
//! `icub_sim::gait::human` (swing-ankle heights, bandwidths, jumps).

use std::f64::consts::PI;

use icub_dynamics::{Model, relabel};
use icub_sim::gait::human::{
    AnkleMapping, BoundarySmoothing, FilterStage, GaitRecord, HumanGait, HumanGaitError, HumanGaitOptions, LowPass,
};
use icub_sim::gait::reference::Reference;
use icub_sim::{JointPd, NullRecorder, Outcome, SimOptions, simulate};

const DT: f64 = 0.0143;

/// The reference with neither filter nor boundary smoothing: it passes through the data.
fn raw_options() -> HumanGaitOptions {
    HumanGaitOptions { filter: LowPass::Off, boundary: BoundarySmoothing::Off, ..HumanGaitOptions::default() }
}

/// Reference time of data row `row` (Winter's 0.9867 s stride is played in 0.987 s).
fn tau_of_row(g: &HumanGait, row: usize) -> f64 {
    (row as f64 - 27.0) * DT * g.period_s() / (69.0 * DT)
}

fn csv(rows: &[(f64, f64, f64, f64)]) -> String {
    let mut s = String::from("# synthetic\ntime_s,hip_rad,knee_rad,ankle_rad\n");
    for (t, h, k, a) in rows {
        s += &format!("{t},{h},{k},{a}\n");
    }
    s
}

#[test]
fn embedded_record_is_winters_table() {
    let r = GaitRecord::winter();
    assert_eq!(r.len(), 106);
    assert!((r.frame_interval_s - DT).abs() < 1e-12, "{}", r.frame_interval_s);
    // Frame 1 (toe-off) and frame 77 (peak swing knee flexion), in degrees.
    let deg = |x: f64| x * 180.0 / PI;
    assert!((deg(r.ankle_rad[0]) + 15.2).abs() < 1e-3 && (deg(r.knee_rad[0]) - 46.7).abs() < 1e-3);
    assert!((deg(r.hip_rad[76]) - 15.3).abs() < 1e-3 && (deg(r.knee_rad[76]) - 66.6).abs() < 1e-3);
}

#[test]
fn parse_errors_name_the_line_row_and_column() {
    let good = "# c\ntime_s,hip_rad,knee_rad,ankle_rad\n0,0.1,0.2,0.0\n0.01,0.1,0.2,0.0\n0.02,0.1,0.2,0.0\n0.03,0.1,0.2,0.0\n0.04,0.1,0.2,0.0\n";
    assert!(GaitRecord::from_csv_str(good).is_ok());
    let cases: Vec<(String, &str)> = vec![
        ("# only comments\n\n".into(), "no header"),
        (good.replace("knee_rad", "knee"), "no `knee_rad` column"),
        (good.replace("ankle_rad", "hip_rad"), "line 2: column `hip_rad` is given twice"),
        (good.replace("0.02,0.1,0.2,0.0", "0.02,0.1,abc,0.0"), "line 5 (data row 2), column `knee_rad`: `abc`"),
        (good.replace("0.03,0.1,0.2,0.0", "0.03,0.1,0.2"), "line 6 (data row 3): 3 fields"),
        (good.replace("0.01,0.1,0.2,0.0", "0.01,NaN,0.2,0.0"), "line 4 (data row 1), column `hip_rad`: NaN"),
        (good.replace("0.01,0.1,0.2,0.0", "0.01,0.1,46.7,0.0"), "column `knee_rad`: 46.7 rad is outside"),
        (good.replace("0.02,0.1", "0.01,0.1"), "line 5 (data row 2), column `time_s`: 0.01 s does not come after"),
        (
            good.replace("0.02,0.1", "0.028,0.1"),
            "line 5 (data row 2), column `time_s`: 0.028 s is off the uniform grid",
        ),
        ("time_s,hip_rad,knee_rad,ankle_rad\n0,0,0,0\n1,0,0,0\n".into(), "2 data rows; at least 5"),
        (good.replace("hip_rad,", "hip_rad,hip_deg,").replace(",0.1,", ",0.1,5.7,"), "hip_rad and hip_deg"),
    ];
    for (text, want) in &cases {
        let e = GaitRecord::from_csv_str(text).unwrap_err().to_string();
        assert!(e.contains(want), "expected `{want}` in: {e}");
    }
    // The error variants carry the numbers.
    let e = GaitRecord::from_csv_str(&cases[3].0).unwrap_err();
    assert_eq!(e, HumanGaitError::BadNumber { line: 5, row: 2, column: "knee_rad".into(), text: "abc".into() }, "{e}");
    // Degrees columns are accepted and converted; extra columns are ignored.
    let deg = "time_s,knee_deg,extra,hip_deg,ankle_deg\n0,10,x,5,-2\n0.1,11,x,5,-2\n0.2,12,x,5,-2\n0.3,13,x,5,-2\n0.4,14,x,5,-2\n";
    let r = GaitRecord::from_csv_str(deg).unwrap();
    assert!(
        (r.knee_rad[2] - 12.0f64.to_radians()).abs() < 1e-15 && (r.ankle_rad[0] + 2.0f64.to_radians()).abs() < 1e-15
    );
    // A file of one's own must say where its stride is; Winter's rows are not assumed.
    let e = HumanGait::from_csv_str(good, HumanGaitOptions::default()).unwrap_err();
    assert_eq!(e, HumanGaitError::NoStrideRows, "{e}");
    // Stride rows outside the data.
    let winters = HumanGaitOptions { stride_first_row: Some(27), stride_last_row: Some(96), ..Default::default() };
    let e = HumanGait::from_csv_str(good, winters).unwrap_err();
    assert!(matches!(e, HumanGaitError::StrideRows { first: 27, last: 96, rows: 5 }), "{e}");
    let opts = HumanGaitOptions { stride_first_row: Some(0), stride_last_row: Some(4), ..raw_options() };
    assert!(HumanGait::from_csv_str(good, opts.clone()).is_ok());
    // A record built by hand is checked too.
    let mut rec = GaitRecord::from_csv_str(good).unwrap();
    rec.knee_rad.pop();
    let e = HumanGait::from_record(&rec, opts).unwrap_err().to_string();
    assert!(e.contains("knee_rad has 4 samples"), "{e}");
}

#[test]
fn invalid_options_are_named() {
    let cases = [
        (
            HumanGaitOptions { filter: LowPass::Butterworth { cutoff_hz: 600.0, order: 2 }, ..Default::default() },
            "filter.cutoff_hz",
        ),
        (
            HumanGaitOptions { filter: LowPass::Butterworth { cutoff_hz: 6.0, order: 0 }, ..Default::default() },
            "filter.order",
        ),
        (
            HumanGaitOptions { boundary: BoundarySmoothing::Periodic { window_s: 0.6 }, ..Default::default() },
            "boundary.window_s",
        ),
        (
            HumanGaitOptions { boundary: BoundarySmoothing::AnkleEnd { window_s: -1.0 }, ..Default::default() },
            "boundary.window_s",
        ),
        (HumanGaitOptions { period_s: Some(0.0), ..Default::default() }, "period_s"),
        (HumanGaitOptions { sample_rate_hz: f64::NAN, ..Default::default() }, "sample_rate_hz"),
        (HumanGaitOptions { amplitude_scale: 0.0, ..Default::default() }, "amplitude_scale"),
    ];
    for (o, field) in cases {
        let e = HumanGait::winter(o).unwrap_err().to_string();
        assert!(e.contains(field), "expected `{field}` in: {e}");
    }
    // The options read from TOML, with the same defaults.
    let o: HumanGaitOptions = toml::from_str(
        "ankle = \"foot_flat\"\nfilter = { kind = \"butterworth\", cutoff_hz = 8.0, order = 3 }\nboundary = { kind = \"ankle_end\", window_s = 0.12 }\n",
    )
    .unwrap();
    assert_eq!(o.ankle, AnkleMapping::FootFlat);
    assert_eq!(o.boundary, BoundarySmoothing::AnkleEnd { window_s: 0.12 });
    assert_eq!(o.stride_last_row, None, "the stride rows come from the data");
    let back: HumanGaitOptions = toml::from_str(&toml::to_string(&o).unwrap()).unwrap();
    assert_eq!(back, o);
    assert!(toml::from_str::<HumanGaitOptions>("cutoff = 3.0").is_err(), "unknown keys are refused");
}

#[test]
fn resampling_passes_through_the_samples() {
    let rec = GaitRecord::winter();
    for ankle in [AnkleMapping::UprightTrunk, AnkleMapping::FootFlat] {
        let g = HumanGait::winter(HumanGaitOptions { ankle, ..raw_options() }).unwrap();
        assert_eq!(g.period_samples(), 987);
        assert!((g.period_s() - 0.987).abs() < 1e-12);
        let mut worst = 0.0f64;
        for row in 27..96 {
            let q = g.at(tau_of_row(&g, row)).q;
            let (h, k, a) = (rec.hip_rad[row], rec.knee_rad[row], rec.ankle_rad[row]);
            let th1 = match ankle {
                AnkleMapping::UprightTrunk => k - h,
                AnkleMapping::FootFlat => a,
            };
            for (got, want) in [(q[0], th1), (q[1], -k), (q[2], h), (q[3], 0.0)] {
                worst = worst.max((got - want).abs());
            }
        }
        // Interpolating the 1 kHz samples of the record spline: O(h^3) between knots.
        assert!(worst < 1e-6, "{ankle:?}: worst deviation from the data {worst} rad");
    }
}

#[test]
fn mapping_signs_and_legs() {
    let rec = GaitRecord::winter();
    let g = HumanGait::winter(raw_options()).unwrap();
    let t = g.period_s();
    // Frame 77 (row 76): the right leg's peak swing knee flexion, 66.6°.
    let q = g.at(tau_of_row(&g, 76)).q;
    assert!((q[1] + 66.6f64.to_radians()).abs() < 1e-6, "stance knee flexion is negative: {}", q[1]);
    assert!((q[2] - 15.3f64.to_radians()).abs() < 1e-6, "stance hip flexion is positive: {}", q[2]);
    // The swing leg is the same data half a stride later (34.5 frames).
    let mut max_swing_flexion = 0.0f64;
    for i in 0..1000 {
        let tau = i as f64 * t / 1000.0;
        let (a, b) = (g.at(tau).q, g.at(tau + 0.5 * t).q);
        assert!((a[4] - b[2]).abs() < 1e-12 && (a[5] - b[1]).abs() < 1e-12);
        assert!(a[3] == 0.0, "trunk held at zero");
        // Upright trunk: α3 = θ1 + θ2 + θ3 = 0.
        assert!((a[0] + a[1] + a[2]).abs() < 1e-12);
        max_swing_flexion = max_swing_flexion.max(-a[5]);
    }
    assert!((max_swing_flexion - 66.6f64.to_radians()).abs() < 0.01, "{max_swing_flexion}");
    // Winter's knee is flexed (positive) through almost all the stride: the model's knees are negative.
    let knee_neg = (27..96).filter(|&r| rec.knee_rad[r] > 0.0).all(|r| g.at(tau_of_row(&g, r)).q[1] < 0.0);
    assert!(knee_neg);
    let model = Model::icub();
    let a = model.absolute_angles(&g.at(tau_of_row(&g, 76)).q);
    assert!(a[2].abs() < 1e-12 && a[3].abs() < 1e-12, "pelvis and trunk upright: {a}");
}

#[test]
fn upright_trunk_is_consistent_with_the_relabelling_and_foot_flat_is_not() {
    for ankle in [AnkleMapping::UprightTrunk, AnkleMapping::FootFlat] {
        let g = HumanGait::winter(HumanGaitOptions { ankle, ..HumanGaitOptions::default() }).unwrap();
        let (end, start) = (g.at(g.step_duration_s()), g.at(0.0));
        let dq = relabel(&end.q) - start.q;
        let dqd = relabel(&end.qd) - start.qd;
        println!("{ankle:?}: relabel(q(T/2)) - q(0) = {:.4?} rad, rates {:.3?} rad/s", dq.as_slice(), dqd.as_slice());
        match ankle {
            AnkleMapping::UprightTrunk => assert!(dq.amax() < 1e-12 && dqd.amax() < 1e-10),
            AnkleMapping::FootFlat => assert!(dq.amax() > 0.1, "the relabelled stance ankle differs"),
        }
    }
}

#[test]
fn both_feet_near_the_ground_at_heel_strike() {
    let model = Model::icub();
    for ankle in [AnkleMapping::UprightTrunk, AnkleMapping::FootFlat] {
        let g = HumanGait::winter(HumanGaitOptions { ankle, ..HumanGaitOptions::default() }).unwrap();
        let t = g.period_s();
        println!(
            "{ankle:?}: swing ankle (x, z) in mm over the stride (iCub lengths), stance foot pitch, pelvis pitch:"
        );
        let mut z_min = (f64::INFINITY, 0.0);
        let mut z_max_first_half = (f64::NEG_INFINITY, 0.0);
        for pct in (0..=100).step_by(5) {
            let tau = pct as f64 / 100.0 * t;
            let q = g.at(tau).q;
            let p = model.swing_ankle(&q);
            let pelvis = model.absolute_angles(&q)[2];
            println!(
                "  {pct:3}% {:7.1} {:7.1}   foot {:6.1}°  pelvis {:6.1}°",
                1e3 * p.x,
                1e3 * p.y,
                g.stance_foot_pitch_rad(tau).to_degrees(),
                pelvis.to_degrees()
            );
        }
        for i in 0..=1000 {
            let tau = i as f64 / 1000.0 * t;
            let z = model.swing_ankle(&g.at(tau).q).y;
            if z < z_min.0 {
                z_min = (z, tau / t);
            }
            if i <= 500 && z > z_max_first_half.0 {
                z_max_first_half = (z, tau / t);
            }
        }
        let (hs0, hs1) = (model.swing_ankle(&g.at(0.0).q), model.swing_ankle(&g.at(0.5 * t).q));
        println!(
            "  heel strikes: z(0) = {:.1} mm (x {:.1}), z(T/2) = {:.1} mm (x {:.1}); max z in the first half {:.1} mm at {:.0}%, min z {:.1} mm at {:.0}%",
            1e3 * hs0.y,
            1e3 * hs0.x,
            1e3 * hs1.y,
            1e3 * hs1.x,
            1e3 * z_max_first_half.0,
            100.0 * z_max_first_half.1,
            1e3 * z_min.0,
            100.0 * z_min.1
        );
        if ankle == AnkleMapping::UprightTrunk {
            // Both feet within a centimetre of the ground at both heel strikes,
            // the trailing foot behind at the first and the leading one ahead at the second.
            assert!(hs0.y.abs() < 0.01 && hs1.y.abs() < 0.01, "{hs0} {hs1}");
            assert!(hs0.x < -0.1 && hs1.x > 0.1);
            // The swing foot clears the ground in the first half (its swing).
            assert!(z_max_first_half.0 > 0.01);
            // While the human foot is flat (5-45 % of the stride) the upright
            // trunk implies a nearly flat stance foot.
            let worst = (5..=45).map(|pct| g.stance_foot_pitch_rad(pct as f64 / 100.0 * t).abs()).fold(0.0, f64::max);
            println!("  largest implied foot pitch over 5-45 %: {:.1}°", worst.to_degrees());
            assert!(worst < 9f64.to_radians());
        }
    }
}

#[test]
fn reference_is_periodic_and_its_derivatives_are_exact() {
    for o in [HumanGaitOptions::default(), raw_options()] {
        let g = HumanGait::winter(o.clone()).unwrap();
        let t = g.period_s();
        let d = 1e-6;
        let mut worst = [0.0f64; 2];
        for i in 0..400 {
            let tau = 0.0123 + i as f64 * t / 400.0;
            let (r, p, m) = (g.at(tau), g.at(tau + d), g.at(tau - d));
            // Periodic, including the derivatives.
            for k in [-2.0, 1.0, 3.0] {
                let s = g.at(tau + k * t);
                assert!((s.q - r.q).amax() < 1e-12 && (s.qd - r.qd).amax() < 1e-9 && (s.qdd - r.qdd).amax() < 1e-6);
            }
            let fd_qd = (p.q - m.q) / (2.0 * d);
            let fd_qdd = (p.qd - m.qd) / (2.0 * d);
            worst[0] = worst[0].max((fd_qd - r.qd).amax() / (1.0 + r.qd.amax()));
            worst[1] = worst[1].max((fd_qdd - r.qdd).amax() / (1.0 + r.qdd.amax()));
        }
        // Central differences: truncation O(d²), rounding O(ε/d) ~ 1e-10 relative; q̈ is C0
        // (piecewise linear between the 1 ms knots), so its difference is exact off the knots.
        // Unfiltered and unsmoothed, the cut stride's 1 ms jump makes q''' ~ 1e8 rad/s^3 there,
        // so the O(d² q''') truncation reaches ~1e-6 relative.
        assert!(worst[0] < 1e-5 && worst[1] < 1e-5, "{:?}: {worst:?}", o.boundary);
        // C2 across the period boundary.
        let (l, r) = (g.at(t - 1e-9), g.at(t + 1e-9));
        assert!((l.q - r.q).amax() < 1e-6 && (l.qd - r.qd).amax() < 1e-4);
    }
}

#[test]
fn filter_passes_slow_sines_and_attenuates_fast_ones() {
    // One second of hip = 0.3 sin(2π 1 Hz t) + 0.05 sin(2π 20 Hz t) at 200 Hz, one stride.
    let rows: Vec<_> = (0..=200)
        .map(|i| {
            let t = i as f64 / 200.0;
            (t, 0.3 * (2.0 * PI * t).sin() + 0.05 * (2.0 * PI * 20.0 * t).sin(), 0.0, 0.0)
        })
        .collect();
    let text = csv(&rows);
    let base = HumanGaitOptions {
        stride_first_row: Some(0),
        stride_last_row: Some(200),
        boundary: BoundarySmoothing::Off,
        ..HumanGaitOptions::default()
    };
    let g = HumanGait::from_csv_str(&text, base.clone()).unwrap();
    assert_eq!(g.period_samples(), 1000);
    let s = g.spectrum();
    let (a1, a20) = (s.amplitudes_rad[2][1], s.amplitudes_rad[2][20]);
    println!("6 Hz order-2 zero-phase: 1 Hz amplitude {a1:.6} (of 0.3), 20 Hz {a20:.3e} (of 0.05)");
    assert!((a1 / 0.3 - 1.0).abs() < 0.01, "below the cutoff within 1 %: {a1}");
    assert!(a20 < 0.05 * 0.01, "above the cutoff attenuated: {a20}");
    // Unfiltered, both pass (the 20 Hz one through the 200 Hz spline, within 1 %).
    let g = HumanGait::from_csv_str(&text, HumanGaitOptions { filter: LowPass::Off, ..base }).unwrap();
    let s = g.spectrum();
    assert!((s.amplitudes_rad[2][1] / 0.3 - 1.0).abs() < 1e-4 && (s.amplitudes_rad[2][20] / 0.05 - 1.0).abs() < 0.01);
}

#[test]
fn spectrum_of_a_known_signal() {
    // Hip 0.2 sin(2π t/T) + 0.05 cos(2π 3t/T) + 0.1, knee 0.4 sin(2π 2t/T), T = 1.2 s at 100 Hz.
    let period = 1.2;
    let rows: Vec<_> = (0..=120)
        .map(|i| {
            let t = i as f64 / 100.0;
            let w = 2.0 * PI * t / period;
            (t, 0.1 + 0.2 * w.sin() + 0.05 * (3.0 * w).cos(), 0.4 * (2.0 * w).sin(), 0.0)
        })
        .collect();
    let o = HumanGaitOptions { stride_first_row: Some(0), stride_last_row: Some(120), ..raw_options() };
    let g = HumanGait::from_csv_str(&csv(&rows), o).unwrap();
    let s = g.spectrum();
    assert_eq!(s.n_samples, 1200);
    assert!((s.frequencies_hz[1] - 1.0 / 1.2).abs() < 1e-12);
    let tol = 1e-5;
    for j in [2, 4] {
        // Stance and swing hip: the same amplitudes (a half-period shift).
        let a = &s.amplitudes_rad[j];
        assert!(
            (a[0] - 0.1).abs() < tol && (a[1] - 0.2).abs() < tol && (a[3] - 0.05).abs() < tol,
            "{j}: {:?}",
            &a[..4]
        );
        assert!(a[2] < tol && a[4] < tol);
        // 0.02 of 0.02125 lies at the fundamental: 94 %.
        assert!((s.energy_bandwidth_hz(j, 0.9) - 1.0 / 1.2).abs() < 1e-12);
        assert!((s.energy_bandwidth_hz(j, 0.99) - 3.0 / 1.2).abs() < 1e-12);
    }
    for j in [1, 5] {
        assert!((s.amplitudes_rad[j][2] - 0.4).abs() < tol);
        assert!((s.energy_bandwidth_hz(j, 0.99) - 2.0 / 1.2).abs() < 1e-12);
    }
    assert_eq!(s.energy_bandwidth_hz(3, 0.99), 0.0, "trunk held at zero");
}

#[test]
fn winter_spectrum_lies_well_below_wn() {
    let wn_hz = 50.0 / (2.0 * PI);
    let foot_flat = HumanGaitOptions { ankle: AnkleMapping::FootFlat, ..HumanGaitOptions::default() };
    for (name, o) in [
        ("upright trunk, filtered 6 Hz, smoothed", HumanGaitOptions::default()),
        ("upright trunk, unfiltered, unsmoothed", raw_options()),
        ("foot flat (theta1 = Winter's ankle), filtered 6 Hz, smoothed", foot_flat),
    ] {
        let g = HumanGait::winter(o).unwrap();
        let s = g.spectrum();
        let bw: Vec<f64> = (0..6).map(|j| s.energy_bandwidth_hz(j, 0.99)).collect();
        let bw999: Vec<f64> = (0..6).map(|j| s.energy_bandwidth_hz(j, 0.999)).collect();
        println!("{name}: harmonic spacing {:.4} Hz", s.frequencies_hz[1]);
        println!("  99 % of the power below (Hz), joints 1-6:   {bw:.2?}");
        println!("  99.9 % of the power below (Hz), joints 1-6: {bw999:.2?}");
        let top: Vec<String> = (0..6)
            .map(|j| {
                let a = &s.amplitudes_rad[j];
                format!("{:.3}", a[1..].iter().cloned().fold(0.0, f64::max))
            })
            .collect();
        println!("  largest harmonic amplitude (rad): {top:?}");
        for (j, b) in bw.iter().enumerate() {
            assert!(*b < wn_hz, "joint {}: 99 % bandwidth {b} Hz is not below wn = {wn_hz} Hz", j + 1);
        }
    }
}

/// Peak |q̇| and |q̈| of joint `j` within `w` of `at` (periodic).
fn peak_near(g: &HumanGait, j: usize, at: f64, w: f64) -> [f64; 2] {
    (-1000..=1000).fold([0.0, 0.0], |p, i| {
        let r = g.at(at + w * i as f64 / 1000.0);
        [p[0].max(r.qd[j].abs()), p[1].max(r.qdd[j].abs())]
    })
}

#[test]
fn boundary_smoothing_removes_the_jumps() {
    let rec = GaitRecord::winter();
    let names = ["th1", "th2", "th3", "th4", "th5", "th6"];
    let stages = [
        (LowPass::Off, FilterStage::Periodic),
        (LowPass::default(), FilterStage::Periodic),
        (LowPass::default(), FilterStage::Record),
    ];
    for (filter, filter_stage) in stages {
        for ankle in [AnkleMapping::UprightTrunk, AnkleMapping::FootFlat] {
            let mk = |boundary| {
                HumanGait::winter(HumanGaitOptions { ankle, filter, filter_stage, boundary, ..Default::default() })
                    .unwrap()
            };
            let off = mk(BoundarySmoothing::Off);
            let fix = mk(BoundarySmoothing::AnkleEnd { window_s: 0.1 });
            let per = mk(BoundarySmoothing::Periodic { window_s: 0.1 });
            let j0 = off.boundary_jumps();
            let w = &j0.winter_before;
            if filter_stage == FilterStage::Periodic {
                // The value jump of the cut stride is the data's: row 96 minus row 27.
                assert!((w[0].value_rad - (rec.hip_rad[96] - rec.hip_rad[27])).abs() < 1e-12);
                assert!((w[1].value_rad - (rec.knee_rad[96] - rec.knee_rad[27])).abs() < 1e-12);
                assert!((w[2].value_rad - (rec.ankle_rad[96] - rec.ankle_rad[27])).abs() < 1e-12);
            }
            assert_eq!(j0.joints_after, j0.joints_before, "no smoothing, no change");
            if ankle == AnkleMapping::UprightTrunk {
                println!("{filter:?} {filter_stage:?}: jumps (value rad, rate rad/s, accel rad/s^2) before / after");
                for (i, n) in ["hip", "knee", "ankle"].iter().enumerate() {
                    let (b, a, p) = (w[i], fix.boundary_jumps().winter_after[i], per.boundary_jumps().winter_after[i]);
                    println!(
                        "  Winter {n:5}: before ({:+.4}, {:+.3}, {:+.2})  ankle fix ({:+.1e}, {:+.1e}, {:+.1e})  periodic ({:+.1e}, {:+.1e}, {:+.1e})",
                        b.value_rad,
                        b.rate_rad_s,
                        b.accel_rad_s2,
                        a.value_rad,
                        a.rate_rad_s,
                        a.accel_rad_s2,
                        p.value_rad,
                        p.rate_rad_s,
                        p.accel_rad_s2
                    );
                }
            }
            for (j, name) in names.iter().enumerate() {
                let (b, fa, pa) =
                    (j0.joints_before[j], fix.boundary_jumps().joints_after[j], per.boundary_jumps().joints_after[j]);
                let size =
                    |x: &icub_sim::gait::human::Jump| [x.value_rad.abs(), x.rate_rad_s.abs(), x.accel_rad_s2.abs()];
                // Periodic smoothing removes every jump, to rounding.
                assert!(size(&pa).iter().zip([1e-12, 1e-10, 1e-8]).all(|(x, tol)| *x < tol), "{name}: {pa:?}");
                // The ankle fix removes θ1's and leaves the others'.
                if j == 0 {
                    assert!(size(&fa).iter().zip([1e-12, 1e-10, 1e-8]).all(|(x, tol)| *x < tol), "{fa:?}");
                } else {
                    assert_eq!(fa, b);
                }
            }
            // On the final reference: the peak rate and acceleration at each joint's boundary.
            let line: Vec<String> = (0..6)
                .filter(|&j| j != 3)
                .map(|j| {
                    let at = j0.location_s[j];
                    let (a, b, c) =
                        (peak_near(&off, j, at, 0.05), peak_near(&fix, j, at, 0.05), peak_near(&per, j, at, 0.05));
                    format!("{}: {:.2}/{:.0}  {:.2}/{:.0}  {:.2}/{:.0}", names[j], a[0], a[1], b[0], b[1], c[0], c[1])
                })
                .collect();
            println!(
                "  {ankle:?}, {filter:?} {filter_stage:?}: peak |qd| (rad/s) / |qdd| (rad/s^2) within 50 ms of the boundary, off  ankle-fix  periodic:\n    {}",
                line.join("\n    ")
            );
            if filter == LowPass::Off || filter_stage == FilterStage::Record {
                // Unfiltered, or filtered before the cut, the stride jumps within one millisecond: a huge spike,
                // which both fixes remove from θ1 and the periodic one from every joint.
                let th1 = |g: &HumanGait| peak_near(g, 0, 0.0, 0.05)[1];
                assert!(th1(&off) > 1e3 && th1(&fix) < 0.1 * th1(&off) && th1(&per) < 0.1 * th1(&off));
                for j in [1, 2, 4, 5] {
                    let at = j0.location_s[j];
                    assert!(peak_near(&per, j, at, 0.05)[1] < 0.2 * peak_near(&off, j, at, 0.05)[1], "joint {}", j + 1);
                }
            }
        }
    }
}

#[test]
fn tracks_in_a_pinned_run() {
    // The report's 8.5 set-up: stance foot pinned, no ground, the stride repeated.
    let model = Model::icub();
    let mut g = HumanGait::winter(HumanGaitOptions::default()).unwrap();
    let (q0, qd0) = g.initial_state();
    assert!(g.sample(f64::NAN).is_err());
    g.begin_step(&model, 0, &q0, &qd0).unwrap();
    let mut ctl = JointPd::computed_torque(model.clone(), 50.0, 0.9);
    let opts =
        SimOptions { ground: false, duration_s: 2.0 * g.period_s(), saturate_torques: false, ..SimOptions::default() };
    let s = simulate(&model, &opts, &mut g, &mut ctl, q0, qd0, &mut NullRecorder).unwrap();
    assert_eq!(s.outcome, Outcome::Completed, "{}", s.outcome);
    assert_eq!(s.steps, 0, "no impacts when pinned");
    println!(
        "pinned computed torque: RMS error {:.2e} rad, peak torques {:.1?} N m",
        s.joints.rms_error_rad.amax(),
        s.joints.peak_torque_nm.as_slice()
    );
    assert!(s.joints.rms_error_rad.amax() < 1e-3, "{}", s.joints.rms_error_rad);
}
