//! Rotational dynamics against conservation laws and the NASA NESC check-cases.

mod common;

use glidersim::model;
use glidersim::model::InitialState;
use glidersim::sim::{body_to_earth, idx, initial_state, unit_quaternion, State};
use glidersim::sim::{integrate, Method, Never};
use glidersim::sim::{rigid_body, FlightOptions};
use nalgebra::Vector3;
use serde_json::{json, Value};

/// A body with no aerodynamic forces: mass and inertia as given, every coefficient zero.
fn inert_body(mass_slug: f64, inertia: [f64; 6], h: [f64; 3], g: f64) -> Value {
    let mut v = common::baseline_value();
    common::zero_all_coefficients(&mut v);
    common::clean_model(&mut v);
    v["simulation"]["constant_density"] = Value::Bool(false);
    let a = &mut v["aircraft"];
    a["weight[lbf]"] = json!(mass_slug * g);
    for (k, x) in ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"]
        .iter()
        .zip(inertia)
    {
        a[format!("{k}[slug-ft^2]")] = json!(x);
    }
    for (k, x) in ["hx", "hy", "hz"].iter().zip(h) {
        a[format!("{k}[slug-ft^2/s]")] = json!(x);
    }
    v
}

fn start(altitude: f64, rates_deg: [f64; 3]) -> InitialState {
    InitialState {
        p: rates_deg[0].to_radians(),
        q: rates_deg[1].to_radians(),
        r: rates_deg[2].to_radians(),
        ..InitialState::symmetric(0.0, altitude, 0.0, 0.0)
    }
}

#[test]
fn torque_free_body_keeps_inertial_angular_momentum_and_energy() {
    // Products of inertia and a rotor make every gyroscopic term of the equations work.
    let v = inert_body(
        0.05,
        [0.07, 0.05, 0.11, 0.004, 0.0023, -0.003],
        [0.002, -0.001, 0.0015],
        32.174,
    );
    let g = common::glider(&v);
    let opts = FlightOptions {
        method: Method::Dop853 {
            rtol: 1e-13,
            atol: 1e-13,
        },
        ..Default::default()
    };
    let model = rigid_body(&g, &opts);
    let rhs = |t: f64, y: &State| model.derivative(t, y);
    let y0 = initial_state(&start(30_000.0, [40.0, -25.0, 60.0]));
    let sol = integrate(&rhs, y0, 0.0, 30.0, opts.method, &Never).unwrap();
    let inertia = g.mass.inertia_matrix();
    let h = g.mass.rotor_momentum();
    let momentum = |y: &State| {
        let w = Vector3::new(y[idx::P], y[idx::Q], y[idx::R]);
        body_to_earth(unit_quaternion(y)) * (inertia * w + h)
    };
    let energy = |y: &State| {
        let w = Vector3::new(y[idx::P], y[idx::Q], y[idx::R]);
        0.5 * w.dot(&(inertia * w))
    };
    let (h0, e0) = (momentum(&y0), energy(&y0));
    assert!((sol.trajectory.last().0 - 30.0).abs() < 1e-12);
    assert!(
        sol.trajectory.states.len() > 100,
        "the body tumbles through many steps"
    );
    for y in &sol.trajectory.states {
        assert!((momentum(y) - h0).norm() / h0.norm() < 1e-10);
        assert!(((energy(y) - e0) / e0).abs() < 1e-10);
    }
}

/// Rotation angle between two attitudes [deg]: the angle of d = conj(qa) qb, computed as
/// 2 atan2(|vec(d)|, |d0|). (2 acos|qa . qb| is the same angle but loses half its digits
/// near zero: 10-digit reference quaternions would read as 1e-3 deg apart.)
fn attitude_error_deg(a: [f64; 4], b: [f64; 4]) -> f64 {
    let n = (b.iter().map(|x| x * x).sum::<f64>()).sqrt();
    let b = [b[0] / n, b[1] / n, b[2] / n, b[3] / n];
    let d0 = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    let dx = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
    let dy = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1];
    let dz = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0];
    2.0 * (dx * dx + dy * dy + dz * dz)
        .sqrt()
        .atan2(d0.abs())
        .to_degrees()
}

/// Integrate to each of `times` in turn with Dop853 and return the states there.
fn states_at(rhs: &impl Fn(f64, &State) -> State, y0: State, times: &[f64]) -> Vec<State> {
    let m = Method::Dop853 {
        rtol: 1e-13,
        atol: 1e-13,
    };
    let mut out = vec![y0];
    let (mut t, mut y) = (times[0], y0);
    for &t1 in &times[1..] {
        y = integrate(rhs, y, t, t1, m, &Never)
            .unwrap()
            .trajectory
            .last()
            .1;
        t = t1;
        out.push(y);
    }
    out
}

#[test]
fn nesc_case_02_tumbling_brick_matches_rates_and_attitude() {
    // TM-2015-218675 Atmos_02: brick, no products of inertia, inertial rates 10/20/30 deg/s.
    let dir = common::nesc_dir().join("Atmos_02_TumblingBrickNoDamping");
    let v = inert_body(
        0.155404754,
        [0.00189422, 0.006211019, 0.007194665, 0.0, 0.0, 0.0],
        [0.0; 3],
        32.174,
    );
    let g = common::glider(&v);
    let model = rigid_body(&g, &FlightOptions::default());
    let rhs = |t: f64, y: &State| model.derivative(t, y);
    let y0 = initial_state(&start(30_000.0, [10.0, 20.0, 30.0]));

    let (hr, rates) = common::read_csv(&dir.join("Atmos_02_sim_04.csv"));
    let (ha, att) = common::read_csv(&dir.join("derived_attitude_wrt_initial_NED_from_sim_04.csv"));
    let times: Vec<f64> = rates.iter().map(|r| r[0]).collect();
    assert_eq!(times.len(), 301);
    assert!((times[300] - 30.0).abs() < 1e-9, "the full 30 s");
    let ours = states_at(&rhs, y0, &times);
    let cp = common::column(&hr, "bodyAngularRateWrtEi_deg_s_Roll");
    let cq = common::column(&hr, "bodyAngularRateWrtEi_deg_s_Pitch");
    let cr = common::column(&hr, "bodyAngularRateWrtEi_deg_s_Yaw");
    let cq0 = common::column(&ha, "q0");
    let (mut worst_rate, mut worst_att) = (0.0f64, 0.0f64);
    for (k, y) in ours.iter().enumerate() {
        assert!((att[k][0] - times[k]).abs() < 1e-9);
        for (i, c) in [(idx::P, cp), (idx::Q, cq), (idx::R, cr)] {
            worst_rate = worst_rate.max((y[i].to_degrees() - rates[k][c]).abs());
        }
        let reference = [
            att[k][cq0],
            att[k][cq0 + 1],
            att[k][cq0 + 2],
            att[k][cq0 + 3],
        ];
        worst_att = worst_att.max(attitude_error_deg(unit_quaternion(y), reference));
    }
    // The reference README: flat-earth rates match sim 04 within 1e-5 deg/s and attitude the
    // derived sim-04 file within about 1e-4 deg; the bounds are 1e-4 deg/s and 1e-3 deg.
    eprintln!("case 02: rates {worst_rate:e} deg/s, attitude {worst_att:e} deg");
    assert!(worst_rate < 1e-4, "worst rate error {worst_rate:e} deg/s");
    assert!(worst_att < 1e-3, "worst attitude error {worst_att:e} deg");
}

#[test]
fn nesc_case_04_dropped_sphere_with_drag_matches_the_flat_earth_solution() {
    // Atmos_04: sphere (m = 1 slug, I = 3.6), CD = 0.1 on S = 0.1963495 ft^2, rates
    // 10/20/30 deg/s that stay constant. Checked against the README's independent flat-earth
    // solution at g = 32.12631 (same vehicle, US-1976 air) and NASA's Euler angles.
    let dir = common::nesc_dir();
    let gravity = 32.12631;
    let mut v = inert_body(1.0, [3.6, 3.6, 3.6, 0.0, 0.0, 0.0], [0.0; 3], gravity);
    v["aerodynamics"]["CD"]["L0"] = json!(0.1);
    v["aircraft"]["wing_area[ft^2]"] = json!(0.1963495);
    let g = common::glider(&v);
    let opts = FlightOptions {
        gravity,
        ..Default::default()
    };
    let model = rigid_body(&g, &opts);
    let rhs = |t: f64, y: &State| model.derivative(t, y);
    let y0 = initial_state(&start(30_000.0, [10.0, 20.0, 30.0]));
    let (hf, flat) = common::read_csv(&dir.join("flat_earth_solutions/flat_case04_g_32.12631.csv"));
    let times: Vec<f64> = flat.iter().map(|r| r[0]).collect();
    let ours = states_at(&rhs, y0, &times);
    let (calt, cvd, cq0) = (
        common::column(&hf, "altitude_ft"),
        common::column(&hf, "vD_ft_s"),
        common::column(&hf, "q0"),
    );
    let (mut worst_alt, mut worst_vd, mut worst_att) = (0.0f64, 0.0f64, 0.0f64);
    for (k, y) in ours.iter().enumerate() {
        worst_alt = worst_alt.max((-y[idx::Z] - flat[k][calt]).abs());
        let vel = body_to_earth(unit_quaternion(y)) * Vector3::new(y[idx::U], y[idx::V], y[idx::W]);
        worst_vd = worst_vd.max((vel.z - flat[k][cvd]).abs());
        let q = [
            flat[k][cq0],
            flat[k][cq0 + 1],
            flat[k][cq0 + 2],
            flat[k][cq0 + 3],
        ];
        worst_att = worst_att.max(attitude_error_deg(unit_quaternion(y), q));
    }
    // Both integrate the same equations tightly; what separates them is the CSV's printed
    // precision (10 significant figures, 1e-6 ft at 30,000 ft) and the atmosphere models
    // (agreeing to ~1e-6 relative in density).
    assert!(worst_alt < 1e-3, "altitude {worst_alt:e} ft");
    assert!(worst_vd < 1e-4, "vD {worst_vd:e} ft/s");
    assert!(worst_att < 1e-6, "attitude {worst_att:e} deg");
    eprintln!("case 04 vs flat: altitude {worst_alt:e} ft, vD {worst_vd:e} ft/s, attitude {worst_att:e} deg");

    // NASA's own Euler angles (round non-rotating earth: directly comparable) within 1e-3 deg.
    let (hn, nasa) =
        common::read_csv(&dir.join("Atmos_04_DroppedSphereRoundNonRotation/Atmos_04_sim_04.csv"));
    let (cy, cpi, cro) = (
        common::column(&hn, "eulerAngle_deg_Yaw"),
        common::column(&hn, "eulerAngle_deg_Pitch"),
        common::column(&hn, "eulerAngle_deg_Roll"),
    );
    let nasa_times: Vec<f64> = nasa.iter().map(|r| r[0]).collect();
    let ours = states_at(&rhs, y0, &nasa_times);
    let mut worst_euler = 0.0f64;
    for (k, y) in ours.iter().enumerate() {
        let e = glidersim::sim::quaternion_to_euler(unit_quaternion(y));
        let wrap = |d: f64| (d + 540.0).rem_euclid(360.0) - 180.0;
        for (ours, theirs) in [
            (e[2], nasa[k][cy]),
            (e[1], nasa[k][cpi]),
            (e[0], nasa[k][cro]),
        ] {
            worst_euler = worst_euler.max(wrap(ours.to_degrees() - theirs).abs());
        }
    }
    assert!(worst_euler < 1e-3, "Euler angles {worst_euler:e} deg");
}

#[test]
fn standard_atmosphere_matches_nasa_densities() {
    // The NESC sims evaluate US-1976; sim 05 samples densities from 30,000 ft down to ~16,000 ft.
    let (h, rows) = common::read_csv(
        &common::nesc_dir()
            .join("Atmos_06_DroppedSphereEllipsoidalNoWind/Atmos_06_sim_05_density.csv"),
    );
    let (ca, cr) = (
        common::column(&h, "altitudeMsl_ft"),
        common::column(&h, "airDensity_slug_ft3"),
    );
    let worst = rows
        .iter()
        .map(|r| ((model::standard_density(r[ca]) - r[cr]) / r[cr]).abs())
        .fold(0.0f64, f64::max);
    eprintln!("US-1976 density vs NASA sim 05: worst relative error {worst:e}");
    // The README's recommended bound for atmosphere properties.
    assert!(worst < 1e-5, "worst relative density error {worst:e}");
}
