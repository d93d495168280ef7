//! The linear mode predictions against the nonlinear simulator.

mod common;

use glidersim::linear::ModeName;
use glidersim::linear::{crosscheck, CrosscheckOptions};
use glidersim::sim::{idx, State};
use glidersim::sim::{integrate, Method, Never};
use glidersim::sim::{rigid_body, DensityChoice, FlightOptions};
use glidersim::sim::{trim, TrimKind};
use serde_json::{json, Value};

/// The three gliders of the modes tests: the baseline (overdamped short period, divergent
/// spiral), a stiffer less pitch-damped one (Cm_alpha -4, Cm_qbar -4: oscillatory short
/// period) and one with more dihedral effect (Cl_beta -0.40, Cn_beta 0.04: convergent spiral).
fn gliders() -> Vec<(&'static str, Value)> {
    let base = common::baseline_value();
    let mut osc = base.clone();
    osc["aerodynamics"]["Cm"]["alpha"] = json!(-4.0);
    osc["aerodynamics"]["Cm"]["qbar"] = json!(-4.0);
    let mut conv = base.clone();
    conv["aerodynamics"]["Cl"]["beta"] = json!(-0.40);
    conv["aerodynamics"]["Cn"]["beta"] = json!(0.04);
    vec![
        ("baseline", base),
        ("oscillatory short period", osc),
        ("convergent spiral", conv),
    ]
}

#[test]
fn trim_model_jacobian_and_flights_agree_on_every_mode() {
    for (name, v) in gliders() {
        let g = common::glider(&v);
        let (c, _) = crosscheck(&g, &CrosscheckOptions::default()).unwrap();
        assert!(
            c.jacobian_step_check < 1e-6,
            "{name}: Jacobian step sizes differ by {}",
            c.jacobian_step_check
        );
        let names: Vec<ModeName> = c.modes.iter().map(|m| m.mode).collect();
        for needed in [
            ModeName::ShortPeriod,
            ModeName::Phugoid,
            ModeName::Roll,
            ModeName::Spiral,
            ModeName::DutchRoll,
        ] {
            assert!(names.contains(&needed), "{name}: no {needed:?}");
        }
        for m in &c.modes {
            // Trim-reference linear eigenvalues against the Jacobian: within 0.1%.
            assert!(
                m.trim_vs_jacobian_percent < 0.1,
                "{name} {}: {}%",
                m.label,
                m.trim_vs_jacobian_percent
            );
            let fit = m
                .fit
                .unwrap_or_else(|| panic!("{name} {}: not identified ({})", m.label, m.note));
            let j = m.jacobian;
            let (tol, abs) = if m.mode == ModeName::Spiral {
                (0.02, 0.005)
            } else {
                (0.01, 0.0)
            };
            let close = |a: f64, b: f64| (a - b).abs() <= tol * b.abs() || (a - b).abs() <= abs;
            assert!(
                close(fit.damping_rate_per_s, j.damping_rate_per_s),
                "{name} {}: damping {} vs {}",
                m.label,
                fit.damping_rate_per_s,
                j.damping_rate_per_s
            );
            assert!(
                close(fit.damped_frequency_rad_s, j.damped_frequency_rad_s),
                "{name} {}: frequency {} vs {}",
                m.label,
                fit.damped_frequency_rad_s,
                j.damped_frequency_rad_s
            );
            // Half the amplitude gives the same damping to 0.5%: the flights are linear.
            assert!(
                m.amplitude_effect_percent.unwrap().abs() < 0.5,
                "{name} {}",
                m.label
            );
        }
        assert!(c.pass, "{name}");
    }
}

#[test]
fn trims_have_tiny_residuals_and_hold_in_the_nonlinear_simulator() {
    for (name, v) in gliders() {
        let g = common::glider(&v);
        let opts = FlightOptions {
            density: DensityChoice::Constant,
            stall: false,
            ground_effect: false,
            ..Default::default()
        };
        let body = rigid_body(&g, &opts);
        for kind in [TrimKind::LevelWithThrust, TrimKind::Glide] {
            let t = trim(&body, kind, 4761.0).unwrap();
            assert!(
                t.residuals.iter().all(|r| r.abs() < 1e-10),
                "{name} {kind:?}: {:?}",
                t.residuals
            );
            // Flown for 20 s from the trim, the state stays put (independent of the Newton solve).
            let mut b = body.clone();
            b.thrust = t.thrust;
            let f = |time: f64, y: &State| b.derivative(time, y);
            let y0 = t.state();
            let y1 = integrate(
                &f,
                y0,
                0.0,
                20.0,
                Method::Dop853 {
                    rtol: 1e-12,
                    atol: 1e-12,
                },
                &Never,
            )
            .unwrap()
            .trajectory
            .last()
            .1;
            for i in [
                idx::U,
                idx::V,
                idx::W,
                idx::P,
                idx::Q,
                idx::R,
                idx::E0,
                idx::EX,
                idx::EY,
                idx::EZ,
            ] {
                assert!(
                    (y1[i] - y0[i]).abs() < 1e-8 * (1.0 + y0[i].abs()),
                    "{name} {kind:?}: state {i} drifted {} -> {}",
                    y0[i],
                    y1[i]
                );
            }
            if kind == TrimKind::LevelWithThrust {
                assert!(
                    (y1[idx::Z] - y0[idx::Z]).abs() < 1e-6,
                    "level flight keeps its altitude"
                );
                assert!(
                    (t.thrust
                        / (0.5 * g.analysis_density.unwrap() * t.airspeed.powi(2) * g.wing_area)
                        - t.cd)
                        .abs()
                        < 1e-6
                );
            } else {
                // The glide descends at gamma = -atan(CD/CL) (drag and lift balance weight).
                assert!((t.gamma + (t.cd / t.cl).atan()).abs() < 1e-12, "{name}");
            }
        }
    }
}
