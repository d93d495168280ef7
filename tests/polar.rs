//! Static performance tables against their defining relations and textbook results.

mod common;

use glidersim::tools::{polar, PolarOptions, PolarReport};
use serde_json::{json, Value};

fn report(v: &Value, stall: bool, alpha: (f64, f64, f64)) -> PolarReport {
    let g = common::glider(v);
    let opts = PolarOptions {
        alpha_deg: alpha,
        density: g.analysis_density.unwrap(),
        stall,
        cl_max: None,
        fit_cl: None,
    };
    polar(&g, &opts).unwrap()
}

#[test]
fn tabulated_quantities_satisfy_their_defining_relations() {
    let v = common::baseline_value();
    let g = common::glider(&v);
    let (w, s, rho) = (g.mass.weight, g.wing_area, g.analysis_density.unwrap());
    let r = report(&v, true, (-10.0, 10.0, 0.5));
    let mut checked = 0;
    for p in &r.points {
        assert!((p.lift_to_drag - p.cl / p.cd).abs() <= 1e-12 * p.lift_to_drag.abs());
        let Some(vel) = p.velocity_ft_s else {
            assert!(p.cl <= 0.0, "no speed only where there is no positive lift");
            continue;
        };
        let q_s = 0.5 * rho * vel * vel * s;
        assert!((q_s * p.cl - w).abs() <= 1e-12 * w, "lift = weight");
        let d = p.drag_lbf.unwrap();
        assert!((d - q_s * p.cd).abs() <= 1e-12 * d, "drag = q S CD");
        assert!(
            (p.power_ft_lbf_s.unwrap() - d * vel).abs() <= 1e-12 * d * vel,
            "power = D V"
        );
        let gamma = (p.cd / p.cl).atan();
        assert!(
            (p.sink_rate_ft_s.unwrap() - vel * gamma.sin()).abs() <= 1e-12 * vel,
            "sink = V sin(gamma)"
        );
        checked += 1;
    }
    assert!(checked >= 30);
}

#[test]
fn best_glide_is_where_the_slope_of_lift_to_drag_changes_sign() {
    let v = common::baseline_value();
    let g = common::glider(&v);
    let r = report(&v, true, (-10.0, 10.0, 1.0));
    let best = r.best_glide.unwrap();
    let sf = glidersim::tools::SteadyFlight {
        glider: &g,
        density: g.analysis_density.unwrap(),
        switches: glidersim::model::AeroSwitches {
            stall: true,
            ground_effect: false,
            ground_model: glidersim::model::GroundEffectModel::LiftingLine,
        },
    };
    let ld = |a_deg: f64| {
        let (cl, cd, _) = sf.coefficients(a_deg.to_radians());
        cl / cd
    };
    // Fine brute-force search, 1e-4 deg steps over the whole range.
    let (mut a_fine, mut ld_fine) = (0.0, f64::NEG_INFINITY);
    for k in 0..=200_000 {
        let a = -10.0 + k as f64 * 1e-4;
        if ld(a) > ld_fine {
            (a_fine, ld_fine) = (a, ld(a));
        }
    }
    assert!(
        (best.alpha_deg - a_fine).abs() < 2e-4,
        "{} vs {a_fine}",
        best.alpha_deg
    );
    let h = 1e-3;
    assert!(ld(best.alpha_deg + h) - ld(best.alpha_deg) < 0.0);
    assert!(ld(best.alpha_deg) - ld(best.alpha_deg - h) > 0.0);
    assert!(best.value >= ld_fine - 1e-12);
    // Minimum sink: no grid point sinks slower.
    let ms = r.min_sink.unwrap();
    for p in &r.points {
        if let Some(s) = p.sink_rate_ft_s {
            assert!(s >= ms.value - 1e-12);
        }
    }
}

#[test]
fn an_exactly_quadratic_polar_is_recovered_and_its_speed_ratio_is_textbook() {
    // Without stall (and qbar = 0) CD = CD_L0 + CD_L CL + CD_L2 CL^2 exactly.
    let v = common::baseline_value();
    let g = common::glider(&v);
    let r = report(&v, false, (-6.0, 8.0, 1.0));
    let d = r.drag_polar.as_ref().unwrap();
    let m = &g.aero.drag;
    assert!(
        (d.cd0 - m.l0).abs() < 1e-10 && (d.cd1 - m.l).abs() < 1e-10 && (d.cd2 - m.l2).abs() < 1e-10
    );
    assert!(d.max_residual < 1e-10);
    // Oswald e = 1/(pi A CD2), A = 9^2/6.75 = 12.
    assert!((d.oswald_efficiency - 1.0 / (std::f64::consts::PI * 12.0 * m.l2)).abs() < 1e-9);
    // Static margin -Cm_alpha/CL_alpha = 1.29421013907939/5.47271555777417 without stall.
    for p in &r.points {
        assert!((p.static_margin - 1.29421013907939 / 5.47271555777417).abs() < 1e-7);
    }

    // Parabolic polar (CD1 = 0): V_MDV/V_MD = 3^(-1/4).
    let mut v = common::baseline_value();
    v["aerodynamics"]["CD"]["L"] = json!(0.0);
    let r = report(&v, false, (-6.0, 8.0, 1.0));
    let ratio = r.min_power.unwrap().velocity_ft_s / r.min_drag.unwrap().velocity_ft_s;
    assert!((ratio - 3f64.powf(-0.25)).abs() < 1e-9, "{ratio}");
    // And CL_MD = sqrt(CD0/CD2).
    let m = &common::glider(&v).aero.drag;
    assert!((r.min_drag.unwrap().cl - (m.l0 / m.l2).sqrt()).abs() < 1e-9);
}

#[test]
fn steady_glide_from_the_platform_is_fifty_feet_times_the_glide_ratio() {
    let v = common::baseline_value();
    let g = common::glider(&v);
    let r = report(&v, false, (-10.0, 10.0, 1.0));
    let trim = r.glide_at_trim.unwrap();
    let a = -g.aero.pitch.cm0 / g.aero.pitch.alpha;
    assert!((trim.alpha_deg - a.to_degrees()).abs() < 1e-12);
    let cl = g.aero.lift.cl0 + g.aero.lift.alpha * a;
    let d = &g.aero.drag;
    let cd = d.l0 + d.l * cl + d.l2 * cl * cl;
    assert!((trim.distance_ft - 50.0 * cl / cd).abs() < 1e-9);
}
