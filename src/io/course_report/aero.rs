//! Aerodynamics: the trim state (item 6), performance against velocity and the polar
//! figures (item 8), the locus of aerodynamic centers (item 9) and the characteristic
//! speeds (item 10).

use super::doc::{header2, rows2, Doc};
use super::format::{deg, fixed, legend, opt, sig};
use crate::error::Result;
use crate::io::plot;
use crate::tools::{GliderData, Report};

pub(super) fn trim(doc: &mut Doc, r: &Report) {
    doc.section("6. Trim state");
    doc.para("The steady glide of the nonlinear model (Newton on the force and moment equations, no thrust) at the launch altitude and the analysis density, out of ground effect; for design files also the design's trim of the linear model (Cm = 0, lift = weight); and the course linear model's reference condition (alpha = 0, CL = CL0) that the modes and Table 1 use.");
    let t = |f: fn(&crate::sim::Trim) -> String| {
        move |g: &GliderData| match &g.trim {
            Ok(t) => f(t),
            Err(_) => "n/a".into(),
        }
    };
    let dt = |f: fn(&crate::design::DesignReport) -> Option<f64>, p: usize| {
        move |g: &GliderData| {
            opt(g.design.as_ref().and_then(|d| f(&d.derived)), |x| {
                fixed(x, p)
            })
        }
    };
    let rows = rows2(
        r,
        &[
            ("glide trim: angle of attack [deg]", &t(|t| deg(t.alpha))),
            ("glide trim: CL", &t(|t| fixed(t.cl, 4))),
            ("glide trim: CD", &t(|t| fixed(t.cd, 5))),
            ("glide trim: airspeed [ft/s]", &t(|t| fixed(t.airspeed, 3))),
            ("glide trim: flight path angle [deg]", &t(|t| deg(t.gamma))),
            ("glide trim: pitch attitude [deg]", &t(|t| deg(t.theta))),
            ("glide trim: L/D", &t(|t| fixed(t.cl / t.cd, 3))),
            ("glide trim: altitude [ft]", &t(|t| fixed(t.altitude, 1))),
            (
                "design trim (Cm = 0): angle of attack [deg]",
                &dt(|d| d.trim_alpha_deg, 3),
            ),
            ("design trim (Cm = 0): CL", &dt(|d| d.trim_cl, 4)),
            (
                "design trim (Cm = 0): airspeed [ft/s]",
                &dt(|d| d.trim_airspeed_ft_s, 3),
            ),
            ("linear-model reference: CL0", &|g| {
                fixed(g.glider.aero.lift.cl0, 4)
            }),
            ("linear-model reference: V0 [ft/s]", &|g| match &g.modes {
                Ok(m) => fixed(m.v0_ft_s, 3),
                Err(_) => "n/a".into(),
            }),
        ],
    );
    doc.table("Trim state", &header2("quantity", r), rows);
    for g in r.gliders() {
        if let Err(e) = &g.trim {
            doc.para(format!("{}: no glide trim: {e}", g.role.label()));
        }
    }
}

/// The polar reports with the role as the name, for the figures' legends.
fn named_polars(r: &Report) -> Vec<crate::tools::PolarReport> {
    r.gliders()
        .iter()
        .map(|g| crate::tools::PolarReport {
            name: legend(g),
            ..g.polar.clone()
        })
        .collect()
}

pub(super) fn performance(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("8. Performance against velocity");
    let (a0, a1, da) = r.options.alpha_deg;
    doc.para(format!(
        "Steady flight with lift equal to weight at angles of attack from {} to {} deg in steps of {} deg, at each glider's analysis density, stall blend included, out of ground effect. The lift, drag and moment curves come first (handout A17), then the report item 8 quantities against the velocity for lift = weight, sqrt(2 W / (rho S CL)), which points with CL <= 0 do not have.",
        fixed(a0, 1), fixed(a1, 1), fixed(da, 1)
    ));
    let polars = named_polars(r);
    for q in plot::polar_quantities() {
        let svg = plot::polar_plot_svg(&polars, &q)?;
        let against = match q.x {
            plot::PolarAxis::Velocity => "against velocity",
            plot::PolarAxis::Alpha => "against angle of attack",
            plot::PolarAxis::Lift => "against lift coefficient (the drag polar)",
        };
        doc.figure(
            &format!("polar_{}.svg", q.key),
            svg,
            &format!("{} {against}, both gliders", q.label),
        );
    }
    // The course model's roll and yaw stability derivatives do not change with alpha: a
    // figure of them would be a flat line, so they are tabulated.
    let first = |g: &GliderData, f: fn(&crate::tools::polar::PolarPoint) -> f64| {
        opt(g.polar.points.first().map(f), |x| sig(x, 5))
    };
    let rows = rows2(
        r,
        &[
            ("roll stability Cl_beta [1/rad]", &|g| {
                first(g, |p| p.cl_beta)
            }),
            ("yaw stability Cn_beta [1/rad]", &|g| {
                first(g, |p| p.cn_beta)
            }),
        ],
    );
    doc.table(
        "Roll and yaw stability derivatives (the same at every angle of attack in the course model)",
        &header2("quantity", r),
        rows,
    );
    Ok(())
}

pub(super) fn aero_center(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("9. Locus of aerodynamic centers");
    let has = |g: &GliderData| {
        g.polar
            .points
            .iter()
            .any(|p| p.aerodynamic_center.is_some())
    };
    if !r.gliders().iter().any(|g| has(g)) {
        doc.para("Not available: the polar of these files has no aerodynamic center.");
        return Ok(());
    }
    doc.para("The point of the body x-z plane about which the pitching moment does not change with angle of attack, from the CG (x forward, z down) [ft].");
    let svg = plot::aero_center_plot_svg(&named_polars(r))?;
    doc.figure(
        "aero_center.svg",
        svg,
        "Aerodynamic center x and z from the CG against angle of attack, both gliders",
    );
    let mut rows = Vec::new();
    for (i, p) in r.baseline.polar.points.iter().enumerate() {
        let mut row = vec![fixed(p.alpha_deg, 2)];
        for g in r.gliders() {
            let ac = g.polar.points.get(i).and_then(|q| q.aerodynamic_center);
            row.push(opt(ac.map(|a| a.x_ft), |x| fixed(x, 5)));
            row.push(opt(ac.map(|a| a.z_ft), |x| fixed(x, 5)));
        }
        rows.push(row);
    }
    let [b, n] = r.gliders().map(|g| g.role.label());
    let hb = [format!("{b} x_ac [ft]"), format!("{b} z_ac [ft]")];
    let hn = [format!("{n} x_ac [ft]"), format!("{n} z_ac [ft]")];
    doc.table(
        "Aerodynamic center from the CG against angle of attack",
        &["alpha [deg]", &hb[0], &hb[1], &hn[0], &hn[1]],
        rows,
    );
    Ok(())
}

pub(super) fn speeds(doc: &mut Doc, r: &Report) {
    doc.section("10. Stall, minimum-drag and minimum-power speeds");
    doc.para("V_min = sqrt(2 W / (rho S CLmax)); the fitted drag polar CD = CD0 + CD1 CL + CD2 CL^2 gives V_MD at CL_MD = sqrt(CD0/CD2) and V_MDV at CL_MDV = 1/x with 3 CD0 x^2 + CD1 x - CD2 = 0 (CL_MDV = sqrt(3 CD0/CD2) when CD1 = 0); each speed is sqrt(2 W / (rho S CL)).");
    let p = |f: fn(&crate::tools::PolarReport) -> Option<f64>, digits: usize| {
        move |g: &GliderData| opt(f(&g.polar), |x| sig(x, digits))
    };
    let rows = rows2(
        r,
        &[
            ("weight W [lbf]", &|g| fixed(g.glider.mass.weight, 6)),
            ("reference area S [ft^2]", &|g| sig(g.glider.wing_area, 6)),
            ("density rho [slug/ft^3]", &|g| {
                sig(g.polar.density_slug_ft3, 6)
            }),
            ("CLmax", &p(|p| p.stall_speed.as_ref().map(|s| s.cl_max), 5)),
            ("CD0", &p(|p| p.drag_polar.as_ref().map(|d| d.cd0), 5)),
            ("CD1", &p(|p| p.drag_polar.as_ref().map(|d| d.cd1), 5)),
            ("CD2", &p(|p| p.drag_polar.as_ref().map(|d| d.cd2), 5)),
            (
                "Oswald efficiency e",
                &p(|p| p.drag_polar.as_ref().map(|d| d.oswald_efficiency), 4),
            ),
            (
                "stall speed V_min [ft/s]",
                &p(|p| p.stall_speed.as_ref().map(|s| s.velocity_ft_s), 5),
            ),
            ("CL_MD", &p(|p| p.min_drag.map(|s| s.cl), 5)),
            (
                "minimum-drag speed V_MD [ft/s]",
                &p(|p| p.min_drag.map(|s| s.velocity_ft_s), 5),
            ),
            ("CL_MDV", &p(|p| p.min_power.map(|s| s.cl), 5)),
            (
                "minimum-power speed V_MDV [ft/s]",
                &p(|p| p.min_power.map(|s| s.velocity_ft_s), 5),
            ),
            (
                "best glide ratio L/D",
                &p(|p| p.best_glide.map(|o| o.value), 5),
            ),
            (
                "speed of best glide [ft/s]",
                &p(|p| p.best_glide.map(|o| o.velocity_ft_s), 5),
            ),
            (
                "minimum sink rate [ft/s]",
                &p(|p| p.min_sink.map(|o| o.value), 5),
            ),
            (
                "speed of minimum sink [ft/s]",
                &p(|p| p.min_sink.map(|o| o.velocity_ft_s), 5),
            ),
        ],
    );
    doc.table(
        "Characteristic speeds and the parameters they use",
        &header2("quantity", r),
        rows,
    );
    for g in r.gliders() {
        if let Some(s) = &g.polar.stall_speed {
            doc.para(format!("{}: CLmax is {}.", g.role.label(), s.source));
        }
        if let Some(d) = &g.polar.drag_polar {
            doc.para(format!(
                "{}: drag polar fitted over the {} (CL {} to {}, largest residual {}).",
                g.role.label(),
                d.fitted,
                fixed(d.cl_min, 3),
                fixed(d.cl_max, 3),
                sig(d.max_residual, 2)
            ));
        }
    }
}
