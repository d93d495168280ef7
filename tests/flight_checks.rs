//! The simulator against closed-form solutions, conservation laws and itself.

mod common;

use glidersim::model::InitialState;
use glidersim::sim::{competition_start, launch_airspeed};
use glidersim::sim::{fly, FlightOptions};
use glidersim::sim::{idx, quaternion_to_euler, unit_quaternion};
use glidersim::sim::{integrate, Method, Never};
use serde_json::Value;

const G: f64 = glidersim::G_STANDARD;

fn tight() -> Method {
    Method::Dop853 {
        rtol: 1e-13,
        atol: 1e-13,
    }
}

#[test]
fn ballistic_flight_matches_the_projectile_solution() {
    // With every coefficient zero only gravity acts: t = sqrt(2 h/g), range = V t.
    let mut v = common::baseline_value();
    common::zero_all_coefficients(&mut v);
    // The flat-plate stall blend would add forces of its own.
    common::clean_model(&mut v);
    let g = common::glider(&v);
    let speed = launch_airspeed(20.0, g.mass.weight, G);
    let start = competition_start(&g, speed);
    let t_exact = (2.0 * 50.0 / G).sqrt();
    let r_exact = speed * t_exact;
    for method in [
        tight(),
        Method::Rk4 { dt: 0.05 },
        Method::Dopri5 {
            rtol: 1e-12,
            atol: 1e-12,
        },
    ] {
        let opts = FlightOptions {
            method,
            ..Default::default()
        };
        let s = fly(&g, &start, &opts).unwrap().summary(&g, None);
        // The motion is a quadratic in t, which every method integrates exactly up to
        // rounding, and the contact is located to 1e-10 ft in height.
        assert!(
            (s.flight_time_s - t_exact).abs() < 1e-7,
            "{}: t {}",
            method.name(),
            s.flight_time_s
        );
        assert!(
            (s.range_ft - r_exact).abs() < 1e-6,
            "{}: range {}",
            method.name(),
            s.range_ft
        );
    }
}

/// Trim of the clean model at qbar = alpha_hat = 0: Cm0 + Cm_a alpha = 0.
fn trimmed_glide(v: &Value) -> (glidersim::model::Glider, InitialState, f64) {
    let g = common::glider(v);
    let a = &g.aero;
    let alpha = -a.pitch.cm0 / a.pitch.alpha;
    let cl = a.lift.cl0 + a.lift.alpha * alpha;
    let d = &a.drag;
    let cd = d.l0 + d.l * cl + d.l2 * cl * cl;
    let gamma = (cd / cl).atan();
    let rho = g.analysis_density.unwrap();
    let speed = (2.0 * g.mass.weight * gamma.cos() / (rho * g.wing_area * cl)).sqrt();
    let start = InitialState::symmetric(
        speed,
        g.simulation.ground_altitude + 50.0,
        alpha,
        alpha - gamma,
    );
    (g, start, cl / cd)
}

#[test]
fn steady_glide_keeps_its_state_and_flies_cl_over_cd() {
    let mut v = common::baseline_value();
    common::clean_model(&mut v);
    let (g, start, ratio) = trimmed_glide(&v);
    let opts = FlightOptions {
        method: tight(),
        ..Default::default()
    };
    let f = fly(&g, &start, &opts).unwrap();
    let traj = &f.solution.trajectory;
    let y0 = traj.states[0];
    for y in &traj.states {
        for i in [idx::U, idx::V, idx::W] {
            assert!(
                (y[i] - y0[i]).abs() < 1e-9 * start.airspeed,
                "velocity drifted"
            );
        }
        for i in [idx::P, idx::Q, idx::R] {
            assert!(y[i].abs() < 1e-11, "rates drifted: {}", y[i]);
        }
        let e = quaternion_to_euler(unit_quaternion(y));
        assert!((e[1] - start.elevation).abs() < 1e-10);
    }
    let s = f.summary(&g, None);
    let glide_ratio = s.range_ft / 50.0;
    assert!(
        ((glide_ratio - ratio) / ratio).abs() < 1e-6,
        "{glide_ratio} vs {ratio}"
    );
}

#[test]
fn without_drag_translational_energy_is_conserved() {
    // Lift and side force are normal to the velocity, so KE + PE stays constant.
    let mut v = common::baseline_value();
    common::clean_model(&mut v);
    v["simulation"]["constant_density"] = Value::Bool(false);
    for (_, c) in v["aerodynamics"]["CD"].as_object_mut().unwrap().iter_mut() {
        *c = Value::from(0.0);
    }
    let g = common::glider(&v);
    let start = competition_start(&g, launch_airspeed(8.0, g.mass.weight, G));
    // Without drag nothing damps the phugoid and the glider never lands: fly 60 s.
    let opts = FlightOptions {
        method: tight(),
        ..Default::default()
    };
    let model = glidersim::sim::rigid_body(&g, &opts);
    let rhs = |t: f64, y: &glidersim::sim::State| model.derivative(t, y);
    let y0 = glidersim::sim::initial_state(&start);
    let f = integrate(&rhs, y0, 0.0, 60.0, opts.method, &Never).unwrap();
    let m = g.mass.weight / G;
    let energy = |y: &glidersim::sim::State| {
        let v2 = y[idx::U].powi(2) + y[idx::V].powi(2) + y[idx::W].powi(2);
        0.5 * m * v2 + g.mass.weight * (-y[idx::Z] - g.simulation.ground_altitude)
    };
    let e0 = energy(&f.trajectory.states[0]);
    let worst = f
        .trajectory
        .states
        .iter()
        .map(|y| ((energy(y) - e0) / e0).abs())
        .fold(0.0, f64::max);
    assert!(f.trajectory.states.len() > 50);
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
}

#[test]
fn a_symmetric_launch_stays_symmetric() {
    let v = common::baseline_value();
    let g = common::glider(&v);
    let start = competition_start(&g, launch_airspeed(20.0, g.mass.weight, G));
    for method in [tight(), Method::Rk4 { dt: 0.01 }] {
        let opts = FlightOptions {
            method,
            ..Default::default()
        };
        let f = fly(&g, &start, &opts).unwrap();
        for y in &f.solution.trajectory.states {
            // Exactly zero: every lateral derivative vanishes identically at beta = p = r = 0.
            // The attitude stays a pure pitch rotation (ex = ez = 0): zero bank and heading,
            // also through the loop this flight flies (where Euler angles jump to 180 deg).
            assert_eq!(y[idx::V], 0.0);
            assert_eq!(y[idx::P], 0.0);
            assert_eq!(y[idx::R], 0.0);
            assert_eq!(y[idx::Y], 0.0);
            assert_eq!(y[idx::EX], 0.0, "bank");
            assert_eq!(y[idx::EZ], 0.0, "heading");
        }
        assert_eq!(f.summary(&g, None).crossrange_ft, 0.0);
    }
}

fn baseline_range(method: Method) -> f64 {
    let g = common::glider(&common::baseline_value());
    let start = competition_start(&g, launch_airspeed(20.0, g.mass.weight, G));
    let opts = FlightOptions {
        method,
        ..Default::default()
    };
    fly(&g, &start, &opts).unwrap().summary(&g, None).range_ft
}

#[test]
fn rk4_converges_at_fourth_order_and_agrees_with_the_adaptive_methods() {
    let reference = baseline_range(tight());
    let dts = [0.005, 0.0025, 0.00125];
    let errors: Vec<f64> = dts
        .iter()
        .map(|&dt| (baseline_range(Method::Rk4 { dt }) - reference).abs())
        .collect();
    // 2^4 = 16 per halving. The error of this looping, stalling flight is a sum of parts of
    // both signs (the stall blend, the ground-effect table near touchdown), so single ratios
    // wander (measured 12.9 and 23.5 with the lifting-line ground effect, 16.1 and 16.4 with
    // McCormick's); their geometric mean over the two halvings estimates the order: it must be
    // 11-23 (third order would give 8, fifth 32), and each ratio must show at least third order.
    let mean = (errors[0] / errors[2]).sqrt();
    assert!(
        (11.0..23.0).contains(&mean),
        "errors {errors:?}, mean ratio {mean}"
    );
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (8.0..32.0).contains(&ratio),
            "errors {errors:?}, ratio {ratio}"
        );
    }
    // The adaptive methods at tight tolerance agree with RK4 at small dt.
    let rk4_fine = baseline_range(Method::Rk4 { dt: 0.00125 });
    for m in [
        Method::Dopri5 {
            rtol: 1e-12,
            atol: 1e-12,
        },
        Method::Dop853 {
            rtol: 1e-12,
            atol: 1e-12,
        },
    ] {
        let r = baseline_range(m);
        assert!(
            (r - rk4_fine).abs() < 0.01,
            "{}: {r} vs {rk4_fine}",
            m.name()
        );
    }
}
