//! The handout's design steps (Section II.A, A4-A13): from the surfaces of Table 2 to a
//! placed, trimmed baseline. Each step that places or turns something is a 1-D root find on
//! the lifting line ([`bracketed_root`], Illinois regula falsi: superlinear and never leaves
//! its bracket), on the partial configuration the handout's sequence has at that step:
//!
//! | step | configuration | variable | target |
//! |---|---|---|---|
//! | A4 | weight of all parts | design CL, speed | CL_D = sqrt(CD0 pi e R_A), V = sqrt(2W/(rho S CL_D)) |
//! | A6 | main wing (no dihedral) | main-wing mounting angle | CL = CL_D at alpha 0 |
//! | A7 | main wing | CG x | Cm = 0 at alpha 0 |
//! | A8 | wing + horizontal tail (mounting 0) | tail root quarter chord x | static margin -Cm_a/CL_a |
//! | A9 | + vertical tail | fin root quarter chord x | Cn_beta |
//! | A10 | + dihedral | main-wing dihedral (every section) | Cl_beta |
//! | A11 | all surfaces | tail mounting angle | Cm = 0 at alpha 0 |
//! | A12 | + tube | tube aft end | at the aftmost root quarter chord |
//! | A13 | + ballast | ballast aft face x | CG x of A7 (mass properties) |
//!
//! Moments are taken about (x_cg, 0, 0) until the ballast exists, as the handout places the
//! CG by x only. Derivatives are central differences of 0.5 deg, as in [`super::derive`].

use serde::Serialize;

use crate::design::derive::mass_properties;
use crate::design::file::{Design, DesignPoint};
use crate::design::geometry::{Side, Surface};
use crate::design::lifting_line::{
    Coefficients, FlightCondition, LiftingLine, LiftingLineOptions, Reference,
};
use crate::error::{Error, Parameter, Result};
use crate::model::G_STANDARD;

/// Central-difference step of the stability derivatives [rad] (0.5 deg).
const STEP: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Targets and assumptions of the design steps (defaults: the handout's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepTargets {
    /// Oswald efficiency of A4.
    pub oswald: f64,
    /// Zero-lift drag coefficient of A4.
    pub cd0: f64,
    /// Static margin of A8, -Cm_alpha/CL_alpha.
    pub static_margin: f64,
    /// Yaw stability Cn_beta of A9 [1/rad].
    pub cn_beta: f64,
    /// Roll stability Cl_beta of A10 [1/rad].
    pub cl_beta: f64,
    /// Tolerance on each step's target quantity (|achieved - target|).
    pub tolerance: f64,
}

impl Default for StepTargets {
    fn default() -> Self {
        StepTargets {
            oswald: 0.8,
            cd0: 0.013,
            static_margin: 0.20,
            cn_beta: 0.10,
            cl_beta: -0.15,
            tolerance: 1e-9,
        }
    }
}

/// Largest target static margin of A8: the neutral point a whole mean chord behind the CG;
/// the handout's target is 0.20 and the optimizer's default band 0.05-0.40.
pub const MAX_TARGET_STATIC_MARGIN: f64 = 1.0;
/// Largest target |Cn_beta| and |Cl_beta| of A9 and A10 [1/rad]: five times the handout's
/// 0.10 and -0.15 targets; a fin or dihedral giving more does not fit the kit's tube and sheet.
pub const MAX_TARGET_STABILITY_DERIVATIVE: f64 = 0.75;

/// Check the targets of the steps before any root finding: a static margin in (0, 1], a
/// positive Cn_beta (weathercock stability) and a negative Cl_beta (dihedral effect), each of
/// magnitude at most [`MAX_TARGET_STABILITY_DERIVATIVE`], and A4's Oswald efficiency in (0, 1],
/// CD0 in (0, 0.1] and the tolerance in (0, 1e-3].
pub fn check_targets(t: &StepTargets) -> Result<()> {
    use crate::design::domains::number;
    let inside = |x: f64, lo: f64, hi: f64| x.is_finite() && x > lo && x <= hi;
    if !inside(t.static_margin, 0.0, MAX_TARGET_STATIC_MARGIN) {
        return Err(Error::out_of_range(
            Parameter::TargetMargin,
            number(t.static_margin),
            format!(
                "must be in (0, {MAX_TARGET_STATIC_MARGIN}] (a stable glider; the handout's target is 0.20)"
            ),
        ));
    }
    let m = MAX_TARGET_STABILITY_DERIVATIVE;
    if !inside(t.cn_beta, 0.0, m) {
        return Err(Error::out_of_range(
            Parameter::TargetCnBeta,
            number(t.cn_beta),
            format!(
                "must be in (0, {m}] 1/rad (weathercock stability; the handout's target is 0.10)"
            ),
        ));
    }
    if !inside(-t.cl_beta, 0.0, m) {
        return Err(Error::out_of_range(
            Parameter::TargetClBeta,
            number(t.cl_beta),
            format!("must be in [-{m}, 0) 1/rad (a stabilizing dihedral effect; the handout's target is -0.15)"),
        ));
    }
    for (what, x, hi) in [
        ("Oswald efficiency", t.oswald, 1.0),
        ("zero-lift drag coefficient CD0", t.cd0, 0.1),
        ("step tolerance", t.tolerance, 1e-3),
    ] {
        if !inside(x, 0.0, hi) {
            return Err(Error::Invalid(format!(
                "design steps: {what} {x} must be in (0, {hi}]"
            )));
        }
    }
    Ok(())
}

/// One step's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepResult {
    /// Handout label ("A8").
    pub step: &'static str,
    /// What the step does.
    pub action: String,
    /// The surfaces and parts present.
    pub configuration: String,
    /// The variable set, its value and unit.
    pub variable: String,
    pub value: f64,
    pub unit: &'static str,
    /// The quantity driven to its target, the target and the value reached.
    pub quantity: String,
    pub target: f64,
    pub achieved: f64,
    /// Function evaluations of the root find (0 for a closed form).
    pub evaluations: usize,
}

/// Everything the design steps produce.
#[derive(Debug, Clone)]
pub struct StepsReport {
    pub steps: Vec<StepResult>,
    /// The placed design (design point: the A4 airspeed).
    pub design: Design,
    pub targets: StepTargets,
    /// Total weight of A4 [lbf].
    pub weight_lbf: f64,
    pub design_cl: f64,
    pub design_airspeed_ft_s: f64,
    /// CG x of A7 [ft].
    pub cg_x_ft: f64,
}

/// Root of `f` by the Illinois variant of regula falsi, starting from the interval [a, b].
/// When f(a) and f(b) have the same sign the interval is widened (the end with the smaller
/// |f| moves outward by twice the width, up to 12 times). Stops when |f| <= `ftol` or the
/// bracket is narrower than `xtol`. Returns (x, f(x), evaluations).
pub fn bracketed_root<E>(
    mut f: impl FnMut(f64) -> std::result::Result<f64, E>,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    ftol: f64,
) -> std::result::Result<std::result::Result<(f64, f64, usize), String>, E> {
    let mut fa = f(a)?;
    let mut fb = f(b)?;
    let mut n = 2;
    let mut widen = 0;
    while fa.signum() == fb.signum() && fa != 0.0 && fb != 0.0 {
        if widen == 12 || !fa.is_finite() || !fb.is_finite() {
            return Ok(Err(format!(
                "no sign change on [{a:.6}, {b:.6}] (f = {fa:.6e}, {fb:.6e})"
            )));
        }
        let w = b - a;
        if fa.abs() < fb.abs() {
            a -= 2.0 * w;
            fa = f(a)?;
        } else {
            b += 2.0 * w;
            fb = f(b)?;
        }
        n += 1;
        widen += 1;
    }
    if fa.abs() <= ftol {
        return Ok(Ok((a, fa, n)));
    }
    if fb.abs() <= ftol {
        return Ok(Ok((b, fb, n)));
    }
    // Illinois: halve the retained end's value when the same end is kept twice.
    let mut side = 0;
    for _ in 0..200 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c)?;
        n += 1;
        if fc.abs() <= ftol || (b - a).abs() < xtol {
            return Ok(Ok((c, fc, n)));
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(Err(format!(
        "no convergence in 200 iterations on [{a:.6}, {b:.6}]"
    )))
}

/// The horizontal tail (first two-sided surface other than the main wing) and the fin (first
/// one-sided surface) of a design.
pub fn tail_indices(d: &Design) -> (Option<usize>, Option<usize>) {
    let h =
        (0..d.surfaces.len()).find(|&i| !d.surfaces[i].is_main && d.surfaces[i].side == Side::Both);
    let v = (0..d.surfaces.len()).find(|&i| d.surfaces[i].side == Side::Right);
    (h, v)
}

/// Aerodynamic evaluator of a partial configuration at the design speed.
struct Aero {
    reference: Reference,
    airspeed: f64,
    density: f64,
    options: LiftingLineOptions,
}

impl Aero {
    fn coefficients(
        &self,
        surfaces: &[Surface],
        cg_x: f64,
        alphas_betas: &[(f64, f64)],
    ) -> std::result::Result<Vec<Coefficients>, String> {
        let mut ll = LiftingLine::new(surfaces, self.options.clone()).map_err(|e| e.to_string())?;
        alphas_betas
            .iter()
            .map(|&(alpha, beta)| {
                ll.solve(&FlightCondition {
                    airspeed: self.airspeed,
                    alpha,
                    beta,
                    rates: [0.0; 3],
                    density: self.density,
                    reference_point: [cg_x, 0.0, 0.0],
                    reference: self.reference,
                    ground: None,
                })
                .map(|s| s.coefficients)
                .map_err(|e| e.to_string())
            })
            .collect()
    }
    fn at_zero(
        &self,
        surfaces: &[Surface],
        cg_x: f64,
    ) -> std::result::Result<Coefficients, String> {
        Ok(self.coefficients(surfaces, cg_x, &[(0.0, 0.0)])?[0])
    }
    /// -Cm_alpha / CL_alpha by central differences.
    fn static_margin(&self, surfaces: &[Surface], cg_x: f64) -> std::result::Result<f64, String> {
        let c = self.coefficients(surfaces, cg_x, &[(STEP, 0.0), (-STEP, 0.0)])?;
        Ok(-(c[0].pitch - c[1].pitch) / (c[0].lift - c[1].lift))
    }
    /// (Cl_beta, Cn_beta) by central differences [1/rad].
    fn lateral(&self, surfaces: &[Surface], cg_x: f64) -> std::result::Result<(f64, f64), String> {
        let c = self.coefficients(surfaces, cg_x, &[(0.0, STEP), (0.0, -STEP)])?;
        Ok((
            (c[0].roll - c[1].roll) / (2.0 * STEP),
            (c[0].yaw - c[1].yaw) / (2.0 * STEP),
        ))
    }
}

/// Run the handout's design steps A4-A13 on the surfaces, tube and ballast of `template`
/// (positions, mounting angles and dihedral of the template are starting points only; the
/// main wing stays at the origin). Needs a main wing, a horizontal tail and a fin.
pub fn design_steps(
    template: &Design,
    targets: &StepTargets,
    options: &LiftingLineOptions,
) -> Result<StepsReport> {
    check_targets(targets)?;
    crate::design::domains::check_elements(&template.surfaces, options)?;
    let fail = |step: &str, why: String| Error::Field {
        file: template.file.clone(),
        path: "surfaces".into(),
        reason: format!("design step {step}: {why}"),
    };
    let (Some(ih), Some(iv)) = tail_indices(template) else {
        return Err(fail(
            "A8/A9",
            "needs a horizontal tail (a two-sided surface besides the main wing) and a fin (a one-sided surface)".into(),
        ));
    };
    let im = template
        .surfaces
        .iter()
        .position(|s| s.is_main)
        .expect("validated");
    let mut d = template.clone();
    let tol = targets.tolerance;
    let xtol = 1e-12;
    let mut options = options.clone();
    options.surface_elements.clear(); // indexed per surface slice; partial slices differ
    d.surfaces[im].root_quarter_chord = [0.0; 3];
    d.surfaces[im].mounting_angle = 0.0;
    for s in &mut d.surfaces[im].sections {
        s.dihedral = 0.0;
    }
    d.surfaces[ih].mounting_angle = 0.0;
    let mut steps = Vec::new();

    // A4: design CL and speed for the best glide of CD = CD0 + CL^2/(pi e R_A).
    let mass = mass_properties(&d)?;
    let weight = mass.total.weight(G_STANDARD);
    let reference =
        Reference::from_main_wing(&d.surfaces).map_err(|e| fail("A4", e.to_string()))?;
    let aspect = reference.span * reference.span / reference.area;
    let cl_d = (targets.cd0 * std::f64::consts::PI * targets.oswald * aspect).sqrt();
    let v_d = crate::model::steady_airspeed(weight, d.density, reference.area, cl_d);
    steps.push(StepResult {
        step: "A4",
        action: format!(
            "design CL for the best glide, CL = sqrt(CD0 pi e R_A) with CD0 {}, e {}, R_A {aspect:.4}; V = sqrt(2W/(rho S CL)) at W {weight:.6} lbf",
            targets.cd0, targets.oswald
        ),
        configuration: "weight of every part".into(),
        variable: "design airspeed".into(),
        value: v_d,
        unit: "ft/s",
        quantity: "design CL".into(),
        target: cl_d,
        achieved: cl_d,
        evaluations: 0,
    });
    let aero = Aero {
        reference,
        airspeed: v_d,
        density: d.density,
        options,
    };

    // A6: main-wing mounting for CL_D at alpha 0 (wing alone).
    let wing_only = |d: &Design| vec![d.surfaces[im].clone()];
    let (m, fm, n) = {
        let mut f = |m: f64| -> std::result::Result<f64, String> {
            let mut s = wing_only(&d);
            s[0].mounting_angle = m;
            Ok(aero.at_zero(&s, 0.0)?.lift - cl_d)
        };
        bracketed_root(&mut f, 0.0, 0.1, xtol, tol)
            .and_then(|r| r)
            .map_err(|e| fail("A6", e))?
    };
    d.surfaces[im].mounting_angle = m;
    steps.push(StepResult {
        step: "A6",
        action: "main-wing mounting angle so the wing alone gives the design CL at alpha 0".into(),
        configuration: "main wing".into(),
        variable: "main-wing mounting angle".into(),
        value: m.to_degrees(),
        unit: "deg",
        quantity: "CL".into(),
        target: cl_d,
        achieved: fm + cl_d,
        evaluations: n,
    });

    // A7: CG x for zero pitching moment of the wing at alpha 0.
    let (cg_x, fc, n) = {
        let s = wing_only(&d);
        let mut f = |x: f64| -> std::result::Result<f64, String> { Ok(aero.at_zero(&s, x)?.pitch) };
        bracketed_root(&mut f, -0.2, 0.2, xtol, tol)
            .and_then(|r| r)
            .map_err(|e| fail("A7", e))?
    };
    steps.push(StepResult {
        step: "A7",
        action: "CG x so the wing is trim at the design CL at alpha 0 (Cm = 0)".into(),
        configuration: "main wing".into(),
        variable: "CG x".into(),
        value: cg_x,
        unit: "ft",
        quantity: "Cm".into(),
        target: 0.0,
        achieved: fc,
        evaluations: n,
    });

    // A8: horizontal tail x for the static margin (wing + tail, tail mounting 0).
    let x0 = d.surfaces[ih].root_quarter_chord[0].min(-0.5);
    let (xh, fh, n) = {
        let mut f = |x: f64| -> std::result::Result<f64, String> {
            let mut s = vec![d.surfaces[im].clone(), d.surfaces[ih].clone()];
            s[1].root_quarter_chord = [x, 0.0, 0.0];
            Ok(aero.static_margin(&s, cg_x)? - targets.static_margin)
        };
        bracketed_root(&mut f, x0, x0 - 0.5, xtol, tol)
            .and_then(|r| r)
            .map_err(|e| fail("A8", e))?
    };
    d.surfaces[ih].root_quarter_chord = [xh, 0.0, 0.0];
    steps.push(StepResult {
        step: "A8",
        action: "horizontal tail root quarter chord x for the target static margin".into(),
        configuration: "main wing, horizontal tail".into(),
        variable: "horizontal tail x".into(),
        value: xh,
        unit: "ft",
        quantity: "static margin -Cm_alpha/CL_alpha".into(),
        target: targets.static_margin,
        achieved: fh + targets.static_margin,
        evaluations: n,
    });

    // A9: fin x for Cn_beta (wing + tail + fin).
    let x0 = d.surfaces[iv].root_quarter_chord[0].min(-0.5);
    let (xv, fv, n) = {
        let mut f = |x: f64| -> std::result::Result<f64, String> {
            let mut s = vec![
                d.surfaces[im].clone(),
                d.surfaces[ih].clone(),
                d.surfaces[iv].clone(),
            ];
            s[2].root_quarter_chord = [x, 0.0, 0.0];
            Ok(aero.lateral(&s, cg_x)?.1 - targets.cn_beta)
        };
        bracketed_root(&mut f, x0, x0 - 0.5, xtol, tol)
            .and_then(|r| r)
            .map_err(|e| fail("A9", e))?
    };
    d.surfaces[iv].root_quarter_chord = [xv, 0.0, 0.0];
    steps.push(StepResult {
        step: "A9",
        action: "vertical tail root quarter chord x for the target Cn_beta".into(),
        configuration: "main wing, horizontal tail, vertical tail".into(),
        variable: "vertical tail x".into(),
        value: xv,
        unit: "ft",
        quantity: "Cn_beta [1/rad]".into(),
        target: targets.cn_beta,
        achieved: fv + targets.cn_beta,
        evaluations: n,
    });

    // A10: main-wing dihedral for Cl_beta.
    let three = |d: &Design| {
        vec![
            d.surfaces[im].clone(),
            d.surfaces[ih].clone(),
            d.surfaces[iv].clone(),
        ]
    };
    let (gam, fg, n) = {
        let mut f = |g: f64| -> std::result::Result<f64, String> {
            let mut s = three(&d);
            for sec in &mut s[0].sections {
                sec.dihedral = g;
            }
            Ok(aero.lateral(&s, cg_x)?.0 - targets.cl_beta)
        };
        bracketed_root(&mut f, 0.0, 0.1, xtol, tol)
            .and_then(|r| r)
            .map_err(|e| fail("A10", e))?
    };
    for sec in &mut d.surfaces[im].sections {
        sec.dihedral = gam;
    }
    steps.push(StepResult {
        step: "A10",
        action: "main-wing dihedral (every section) for the target Cl_beta".into(),
        configuration: "main wing, horizontal tail, vertical tail".into(),
        variable: "main-wing dihedral".into(),
        value: gam.to_degrees(),
        unit: "deg",
        quantity: "Cl_beta [1/rad]".into(),
        target: targets.cl_beta,
        achieved: fg + targets.cl_beta,
        evaluations: n,
    });

    // A11: tail mounting for Cm = 0 at alpha 0.
    let (it, ft, n) = {
        let mut f = |i: f64| -> std::result::Result<f64, String> {
            let mut s = three(&d);
            s[1].mounting_angle = i;
            Ok(aero.at_zero(&s, cg_x)?.pitch)
        };
        bracketed_root(&mut f, 0.0, 0.05, xtol, tol)
            .and_then(|r| r)
            .map_err(|e| fail("A11", e))?
    };
    d.surfaces[ih].mounting_angle = it;
    steps.push(StepResult {
        step: "A11",
        action: "horizontal tail mounting angle for trim at alpha 0".into(),
        configuration: "main wing, horizontal tail, vertical tail".into(),
        variable: "horizontal tail mounting angle".into(),
        value: it.to_degrees(),
        unit: "deg",
        quantity: "Cm".into(),
        target: 0.0,
        achieved: ft,
        evaluations: n,
    });

    // A12: tube aft end at the aftmost root quarter chord.
    let aft = d
        .surfaces
        .iter()
        .map(|s| s.root_quarter_chord[0])
        .fold(f64::INFINITY, f64::min);
    d.tube.aft_end_x = aft;
    steps.push(StepResult {
        step: "A12",
        action: format!(
            "tube ({} ft) with its aft end at the aftmost root quarter chord",
            d.tube.length
        ),
        configuration: "surfaces, tube".into(),
        variable: "tube aft end x".into(),
        value: aft,
        unit: "ft",
        quantity: "aftmost root quarter chord x [ft]".into(),
        target: aft,
        achieved: aft,
        evaluations: 0,
    });

    // A13: ballast aft face for the CG x of A7.
    let lo = d.tube.aft_end_x;
    let hi = d.tube.aft_end_x + d.tube.length - d.ballast.thickness;
    let (xb, fb, n) = {
        let mut f = |x: f64| -> Result<f64> {
            let mut t = d.clone();
            t.ballast.aft_face_x = x;
            Ok(mass_properties(&t)?.total.cg.x - cg_x)
        };
        bracketed_root(&mut f, lo, hi, xtol, tol * 1e-3)?.map_err(|e| {
            fail(
                "A13",
                format!(
                    "the CG x of A7 ({cg_x:.4} ft) is out of reach of the ballast on the tube: {e}"
                ),
            )
        })?
    };
    d.ballast.aft_face_x = xb;
    if !(xb >= lo && xb <= hi) {
        return Err(fail(
            "A13",
            format!(
                "the ballast would sit at x = {xb:.4} ft, off the tube ({lo:.4} to {hi:.4} ft)"
            ),
        ));
    }
    steps.push(StepResult {
        step: "A13",
        action: "ballast aft face x so the CG x is that of A7".into(),
        configuration: "surfaces, tube, ballast".into(),
        variable: "ballast aft face x".into(),
        value: xb,
        unit: "ft",
        quantity: "CG x [ft]".into(),
        target: cg_x,
        achieved: fb + cg_x,
        evaluations: n,
    });
    d.design_point = DesignPoint::Airspeed(v_d);
    d.name = format!("{} (design steps)", template.name);
    Ok(StepsReport {
        steps,
        design: d,
        targets: *targets,
        weight_lbf: weight,
        design_cl: cl_d,
        design_airspeed_ft_s: v_d,
        cg_x_ft: cg_x,
    })
}
