//! The wind formulation against the NESC check-cases 7 and 8 (wind increments over case 6).

mod common;

use std::sync::Arc;

use glidersim::model::InitialState;
use glidersim::model::{LinearShear, SteadyWind, Wind};
use glidersim::sim::{body_to_earth, idx, initial_state, unit_quaternion, State};
use glidersim::sim::{integrate, Method, Never};
use glidersim::sim::{rigid_body, FlightOptions};
use nalgebra::Vector3;
use serde_json::{json, Value};

const G_EFF: f64 = 31.9951;

/// The NESC sphere: m = 1 slug, I = 3.6, CD = 0.1 on S = 0.1963495 ft^2, no other aerodynamics.
fn sphere() -> Value {
    let mut v = common::baseline_value();
    common::zero_all_coefficients(&mut v);
    common::clean_model(&mut v);
    v["simulation"]["constant_density"] = Value::Bool(false);
    let a = &mut v["aircraft"];
    a["weight[lbf]"] = json!(G_EFF);
    for k in ["Ixx", "Iyy", "Izz"] {
        a[format!("{k}[slug-ft^2]")] = json!(3.6);
    }
    for k in ["Ixy", "Ixz", "Iyz"] {
        a[format!("{k}[slug-ft^2]")] = json!(0.0);
    }
    a["wing_area[ft^2]"] = json!(0.1963495);
    v["aerodynamics"]["CD"]["L0"] = json!(0.1);
    v
}

/// (time, east position, east velocity, altitude) every 0.1 s over 30 s.
fn drop(wind: Option<Arc<dyn Wind>>) -> Vec<(f64, f64, f64, f64)> {
    let g = common::glider(&sphere());
    let opts = FlightOptions {
        gravity: G_EFF,
        ..Default::default()
    };
    let model = rigid_body(&g, &opts).with_wind(wind);
    let rhs = |t: f64, y: &State| model.derivative(t, y);
    let start = InitialState::symmetric(0.0, 30_000.0, 0.0, 0.0);
    let mut y = initial_state(&start);
    let mut out = Vec::new();
    let m = Method::Dop853 {
        rtol: 1e-12,
        atol: 1e-12,
    };
    for k in 0..=300 {
        let t = k as f64 * 0.1;
        if k > 0 {
            y = integrate(&rhs, y, t - 0.1, t, m, &Never)
                .unwrap()
                .trajectory
                .last()
                .1;
        }
        let v = body_to_earth(unit_quaternion(&y)) * Vector3::new(y[idx::U], y[idx::V], y[idx::W]);
        out.push((t, y[idx::Y], v.y, -y[idx::Z]));
    }
    out
}

fn check_increment(case: &str, wind: Arc<dyn Wind>, tol_east_pos: f64) {
    let calm = drop(None);
    let windy = drop(Some(wind));
    let path = common::nesc_dir()
        .join(case)
        .join("derived_wind_increment_vs_case06_sim_05.csv");
    let (h, rows) = common::read_csv(&path);
    let (ct, cpos, cvel, calt) = (
        common::column(&h, "time"),
        common::column(&h, "d_east_position_ft"),
        common::column(&h, "d_east_velocity_ft_s"),
        common::column(&h, "d_altitude_ft"),
    );
    let (mut wp, mut wv, mut wa) = (0.0f64, 0.0f64, 0.0f64);
    let mut matched = 0;
    for r in &rows {
        // Our samples are on the 0.1 s grid; the increment file is at sim 05's times.
        let k = (r[ct] / 0.1).round() as usize;
        if k > 300 || (k as f64 * 0.1 - r[ct]).abs() > 1e-6 {
            continue;
        }
        matched += 1;
        wp = wp.max((windy[k].1 - calm[k].1 - r[cpos]).abs());
        wv = wv.max((windy[k].2 - calm[k].2 - r[cvel]).abs());
        wa = wa.max((windy[k].3 - calm[k].3 - r[calt]).abs());
    }
    assert!(
        matched >= 250,
        "{case}: only {matched} rows on the 0.1 s grid"
    );
    eprintln!(
        "{case}: east position {wp:.2e} ft, east velocity {wv:.2e} ft/s, altitude {wa:.2e} ft"
    );
    // Bounds recommended by the reference README for a flat-earth simulator.
    assert!(wv < 0.005, "{case}: east velocity increment off by {wv}");
    assert!(
        wp < tol_east_pos,
        "{case}: east position increment off by {wp}"
    );
    assert!(wa < 0.05, "{case}: altitude increment off by {wa}");
}

#[test]
fn nesc_case_07_steady_wind_increment() {
    // The air moves east at 20 ft/s at every altitude.
    check_increment(
        "Atmos_07_DroppedSphereSteadyWind",
        Arc::new(SteadyWind([0.0, 20.0, 0.0])),
        0.05,
    );
}

#[test]
fn nesc_case_08_linear_shear_increment() {
    // Eastward wind W_E = 0.003 h - 20 ft/s (h altitude in ft).
    let shear = LinearShear {
        base: -20.0,
        gradient: 0.003,
        direction: [0.0, 1.0, 0.0],
    };
    check_increment("Atmos_08_DroppedSphere2DWindShear", Arc::new(shear), 0.1);
}

/// The flight summary takes airspeed and angle of attack from the air-relative flow, the same
/// evaluation the log events use: recomputed here by hand from each step's state and the wind
/// field, they match the summary; the ground-relative values do not.
#[test]
fn gust_summary_extremes_are_air_relative() {
    use glidersim::model::GustField;
    use glidersim::sim::{fly_in_wind, launch_state};
    let mut v = common::baseline_value();
    v["aerodynamics"]["stall"]["use_stall_model"] = Value::Bool(false);
    let g = common::glider(&v);
    let opts = FlightOptions::default();
    let start = launch_state(&g, 8.0, opts.gravity);
    // A 5 ft/s headwind in air sinking at 1 ft/s (felt from launch on) plus 3 ft/s gusts, so
    // the two frames differ at every extreme.
    #[derive(Debug)]
    struct Sum(SteadyWind, GustField);
    impl Wind for Sum {
        fn velocity(&self, t: f64, p: [f64; 3]) -> [f64; 3] {
            let (a, b) = (self.0.velocity(t, p), self.1.velocity(t, p));
            [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
        }
        fn rate(&self, t: f64, p: [f64; 3], v: [f64; 3]) -> [f64; 3] {
            let (a, b) = (self.0.rate(t, p, v), self.1.rate(t, p, v));
            [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
        }
        fn breakpoints(&self) -> Vec<f64> {
            self.1.breakpoints()
        }
    }
    let field: Arc<dyn Wind> = Arc::new(Sum(
        SteadyWind([-5.0, 0.0, 1.0]),
        GustField::generate(3.0, 400.0, 7),
    ));
    let flight = fly_in_wind(&g, &start, &opts, Some(field.clone())).unwrap();
    let summary = flight.summary(&g, None);
    let traj = &flight.solution.trajectory;
    let (mut air_v, mut air_a) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut ground_v, mut ground_a) = (f64::INFINITY, f64::NEG_INFINITY);
    for (&t, y) in traj.times.iter().zip(&traj.states) {
        let rot = body_to_earth(unit_quaternion(y));
        let wind_e = Vector3::from(field.velocity(t, [y[idx::X], y[idx::Y], y[idx::Z]]));
        let ground = Vector3::new(y[idx::U], y[idx::V], y[idx::W]);
        let air = ground - rot.transpose() * wind_e;
        air_v = air_v.min(air.norm());
        air_a = air_a.max(air.z.atan2(air.x));
        ground_v = ground_v.min(ground.norm());
        ground_a = ground_a.max(ground.z.atan2(ground.x));
    }
    // Same formulas on the same states: only rounding separates them.
    assert!(
        (summary.min_airspeed_ft_s - air_v).abs() < 1e-9,
        "{} vs {air_v}",
        summary.min_airspeed_ft_s
    );
    assert!((summary.max_alpha_deg - air_a.to_degrees()).abs() < 1e-9);
    let (_, y_end) = traj.last();
    let t_end = *traj.times.last().unwrap();
    let rot = body_to_earth(unit_quaternion(&y_end));
    let wind_e =
        Vector3::from(field.velocity(t_end, [y_end[idx::X], y_end[idx::Y], y_end[idx::Z]]));
    let ground_end = Vector3::new(y_end[idx::U], y_end[idx::V], y_end[idx::W]);
    let air_end = (ground_end - rot.transpose() * wind_e).norm();
    assert!((summary.touchdown_airspeed_ft_s - air_end).abs() < 1e-9);
    eprintln!(
        "min V air {air_v} ground {ground_v}; max alpha air {} ground {}; touchdown air {air_end} ground {}",
        air_a.to_degrees(),
        ground_a.to_degrees(),
        ground_end.norm()
    );
    // The wind moves every extreme well beyond rounding.
    assert!((summary.min_airspeed_ft_s - ground_v).abs() > 0.5);
    assert!((summary.max_alpha_deg - ground_a.to_degrees()).abs() > 1.0);
    assert!((summary.touchdown_airspeed_ft_s - ground_end.norm()).abs() > 0.05);
}
