//! From a design to the course JSON: mass properties, the design state, and every
//! aerodynamic derivative the simulator reads, by the numerical lifting line.

use serde::Serialize;

use crate::design::course::{course_file, CourseInputs, BLENDING_FACTOR};
use crate::design::file::{Design, DesignPoint};
use crate::design::geometry::{Side, Surface};
use crate::design::lifting_line::{
    Coefficients, FlightCondition, LiftingLine, LiftingLineError, LiftingLineOptions, Reference,
    Solution,
};
use crate::design::mass::{aircraft_mass_properties, AircraftMass, Materials};
use crate::design::rules::{check_rules, DesignRule};
use crate::error::{Error, Result};
use crate::model::{steady_airspeed, CourseFile, G_STANDARD};

/// Angle step of the alpha and beta central differences [rad] (0.5 deg, design.md section 4).
pub(crate) const ANGLE_STEP: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Sideslip of the CD_S2 fit [rad] (5 deg, the polar's range).
const SIDESLIP_FIT: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Step of the dimensionless rates pbar, qbar, rbar in their central differences. The perturbed
/// states lie on the solution's tangent (`LiftingLine::solve_rate_pairs`), so the difference is
/// the zero-step derivative up to the loads' own curvature; small all the same (at 0.005 an
/// exact central difference was up to 1.2e-3 from its zero-step limit, CD_qbar of a
/// two-section wing; at 1e-4 within 7e-7, test `rate_pairs_match_exact_solves`).
const RATE_STEP: f64 = 1e-4;
/// Angles of attack of the polar and the CL-dependent rate fits [rad] (-5, 0, +5 deg: A17).
const FIT_ALPHAS: [f64; 3] = [
    -5.0 * std::f64::consts::PI / 180.0,
    0.0,
    5.0 * std::f64::consts::PI / 180.0,
];

/// Cylinder drag increment of handout Eq. 9 (with Eqs. 3-8): a closed cylinder of radius R and
/// length L aligned with the flow, Delta CD0 = (1.12 A_f + 1.15 C_f A_s) / S_w with
/// A_f = pi R^2, A_s = 2 pi R L, C_f = 0.455 / (ln(0.06 Re))^2, Re = rho V L / mu.
pub fn cylinder_drag(
    radius: f64,
    length: f64,
    airspeed: f64,
    density: f64,
    viscosity: f64,
    wing_area: f64,
) -> f64 {
    let pi = std::f64::consts::PI;
    let re = density * airspeed * length / viscosity;
    let cf = 0.455 / (0.06 * re).ln().powi(2);
    (1.12 * pi * radius * radius + 1.15 * cf * 2.0 * pi * radius * length) / wing_area
}

/// The derivative set of the course JSON (handout Eqs. 11-17 and Section V).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DerivativeSet {
    pub cl0: f64,
    pub cl_alpha: f64,
    pub cl_qbar: f64,
    pub cl_alpha_hat: f64,
    pub cs_beta: f64,
    pub cs_pbar: f64,
    pub cs_lpbar: f64,
    pub cs_rbar: f64,
    pub cd_l0: f64,
    pub cd_l: f64,
    pub cd_l2: f64,
    pub cd_s2: f64,
    pub cd_qbar: f64,
    pub cd_lqbar: f64,
    pub cd_l2qbar: f64,
    pub croll_beta: f64,
    pub croll_pbar: f64,
    pub croll_rbar: f64,
    pub croll_lrbar: f64,
    pub cm0: f64,
    pub cm_alpha: f64,
    pub cm_qbar: f64,
    pub cm_alpha_hat: f64,
    pub cn_beta: f64,
    pub cn_pbar: f64,
    pub cn_lpbar: f64,
    pub cn_rbar: f64,
    /// Tube and ballast Delta CD0 (Eq. 9), included in `cd_l0`.
    pub cylinder_cd0: f64,
    /// Angle of attack at which the first main-wing section reaches its CL_max in the
    /// lifting line [deg].
    pub alpha_section_stall_deg: f64,
    /// Stall blend angle of the course model [deg]: chosen so that the blended lift curve
    /// (Eq. 11 with the flat-plate blend, M = 40) peaks at the lift coefficient the linear
    /// model has at `alpha_section_stall_deg`, CL0 + CL_alpha alpha_s.
    pub alpha_blend_deg: f64,
    /// Static margin -Cm_alpha / CL_alpha.
    pub static_margin: f64,
}

/// Everything `glidersim design` reports.
#[derive(Debug, Clone, Serialize)]
pub struct DesignReport {
    pub name: String,
    pub file: String,
    pub parts: Vec<PartReport>,
    pub total: PartReport,
    pub rules: Vec<DesignRule>,
    pub design_airspeed_ft_s: f64,
    pub design_cl: f64,
    /// Trim of the linear model (Cm = 0, rates zero): alpha = -Cm0/Cm_alpha [deg], its
    /// CL = CL0 + CL_alpha alpha, and the lift-equals-weight airspeed there [ft/s] (none when
    /// Cm_alpha is zero or the trim CL is not positive).
    pub trim_alpha_deg: Option<f64>,
    pub trim_cl: Option<f64>,
    pub trim_airspeed_ft_s: Option<f64>,
    pub density_slug_ft3: f64,
    pub reference_area_ft2: f64,
    pub reference_span_ft: f64,
    pub reference_chord_ft: f64,
    pub elements: usize,
    pub derivatives: DerivativeSet,
    /// The course file, ready for `fly`, `modes`, `polar` ([`DesignReport::glider`] flies it).
    #[serde(rename = "course_json", serialize_with = "sorted_course")]
    pub course: CourseFile,
}

impl DesignReport {
    /// The same report for the design at launch energy `e` [ft-lbf]: the energy is no input
    /// of the derivation, only of the course file's aircraft block.
    pub fn with_launch_energy(mut self, e: Option<f64>) -> Self {
        self.course.aircraft.launch_kinetic_energy = e;
        self
    }
}

/// Mass properties of one part, in the course's units and sign convention.
#[derive(Debug, Clone, Serialize)]
pub struct PartReport {
    pub name: String,
    pub weight_lbf: f64,
    pub cg_ft: [f64; 3],
    pub ixx_slug_ft2: f64,
    pub iyy_slug_ft2: f64,
    pub izz_slug_ft2: f64,
    pub ixy_slug_ft2: f64,
    pub ixz_slug_ft2: f64,
    pub iyz_slug_ft2: f64,
}

fn part_report(name: &str, p: &crate::design::mass::PartMass) -> PartReport {
    PartReport {
        name: name.to_string(),
        weight_lbf: p.weight(G_STANDARD),
        cg_ft: [p.cg.x, p.cg.y, p.cg.z],
        ixx_slug_ft2: p.ixx(),
        iyy_slug_ft2: p.iyy(),
        izz_slug_ft2: p.izz(),
        ixy_slug_ft2: p.ixy(),
        ixz_slug_ft2: p.ixz(),
        iyz_slug_ft2: p.iyz(),
    }
}

fn design_error(d: &Design, what: &str, e: impl std::fmt::Display) -> Error {
    Error::Field {
        file: d.file.clone(),
        path: what.to_string(),
        reason: e.to_string(),
    }
}

/// The mass properties of a design (per part and total).
pub fn mass_properties(d: &Design) -> Result<AircraftMass> {
    aircraft_mass_properties(&d.surfaces, &d.tube, &d.ballast, &Materials::default())
        .map_err(|e| design_error(d, "surfaces", e))
}

/// The horizontal tails: two-sided surfaces other than the main wing.
fn horizontal_tails(surfaces: &[Surface]) -> Vec<usize> {
    (0..surfaces.len())
        .filter(|&i| !surfaces[i].is_main && surfaces[i].side == Side::Both)
        .collect()
}

/// The design state's airspeed [ft/s]: the file's, or lift equals weight at its design lift
/// coefficient, V = sqrt(2 W / (rho S CL)).
pub(crate) fn design_airspeed(d: &Design, weight: f64, reference: &Reference) -> f64 {
    match d.design_point {
        DesignPoint::Airspeed(v) => v,
        DesignPoint::LiftCoefficient(cl) => steady_airspeed(weight, d.density, reference.area, cl),
    }
}

/// Derive the whole course JSON of a design, with the lifting line at its default options.
pub fn derive(d: &Design) -> Result<DesignReport> {
    derive_with(d, LiftingLineOptions::default())
}

/// [`derive`] with given lifting-line options (element count, wake).
pub fn derive_with(d: &Design, options: LiftingLineOptions) -> Result<DesignReport> {
    let mut ll = LiftingLine::new(&d.surfaces, options.clone())
        .map_err(|e| design_error(d, "surfaces", e))?;
    derive_on(d, &mut ll, options)
}

/// [`derive_with`] on a lifting line already built for `d.surfaces` at `options`, whose cached
/// influence matrices it reuses (those of the zero-rate states do not depend on the CG).
pub(crate) fn derive_on(
    d: &Design,
    ll: &mut LiftingLine,
    options: LiftingLineOptions,
) -> Result<DesignReport> {
    let mass = mass_properties(d)?;
    let ll_err = |e: LiftingLineError| design_error(d, "surfaces", e);
    let reference = Reference::from_main_wing(&d.surfaces).map_err(ll_err)?;
    let weight = mass.total.weight(G_STANDARD);
    let cg = [mass.total.cg.x, mass.total.cg.y, mass.total.cg.z];
    let rho = d.density;
    let airspeed = design_airspeed(d, weight, &reference);
    let condition = |alpha: f64, beta: f64, rates: [f64; 3]| FlightCondition {
        airspeed,
        alpha,
        beta,
        rates: [
            rates[0] * 2.0 * airspeed / reference.span,
            rates[1] * 2.0 * airspeed / reference.chord,
            rates[2] * 2.0 * airspeed / reference.span,
        ],
        density: rho,
        reference_point: cg,
        reference,
        ground: None,
    };
    let c = |s: &Solution| s.coefficients;
    let central =
        |plus: &Coefficients, minus: &Coefficients, h: f64, f: fn(&Coefficients) -> f64| {
            (f(plus) - f(minus)) / (2.0 * h)
        };

    // The design state and its alpha and beta derivatives.
    // The perturbed states with exact matrices, started from the design state's solution and
    // factorization (`LiftingLine::solve_near`: the same solutions to the Newton tolerance,
    // one factorization fewer each). The rate pairs' first-order matrices were not used here:
    // at 0.5 deg their central differences were up to 1.4e-2 from these (README, Cost).
    let (base, near) = ll
        .solve_near(
            &condition(0.0, 0.0, [0.0; 3]),
            &[
                condition(ANGLE_STEP, 0.0, [0.0; 3]),
                condition(-ANGLE_STEP, 0.0, [0.0; 3]),
                condition(0.0, ANGLE_STEP, [0.0; 3]),
                condition(0.0, -ANGLE_STEP, [0.0; 3]),
            ],
        )
        .map_err(ll_err)?;
    let [ap, am, bp, bm]: [Solution; 4] = near.try_into().expect("four conditions");
    let (bp, bm) = (c(&bp), c(&bm));
    let (b0, ap_c, am_c) = (c(&base), c(&ap), c(&am));
    let cl_alpha = central(&ap_c, &am_c, ANGLE_STEP, |k| k.lift);
    let cm_alpha = central(&ap_c, &am_c, ANGLE_STEP, |k| k.pitch);
    let cs_beta = central(&bp, &bm, ANGLE_STEP, |k| k.side);
    let croll_beta = central(&bp, &bm, ANGLE_STEP, |k| k.roll);
    let cn_beta = central(&bp, &bm, ANGLE_STEP, |k| k.yaw);
    // CD = CD(0) + CD_S2 CS^2 in sideslip (Eq. 14): the even part of CD against CS^2, over
    // +-5 deg like the polar (at +-0.5 deg the even part is 1e-5 of CD and changed 27% with the
    // grid on a swept wing).
    // Cold starts at +-5 deg: from the design state the base's factorization does not contract
    // fast enough there, and Newton would refactor three times instead of once.
    let mut solve = |beta: f64| ll.solve(&condition(0.0, beta, [0.0; 3])).map_err(ll_err);
    let (sp, sm) = (c(&solve(SIDESLIP_FIT)?), c(&solve(-SIDESLIP_FIT)?));
    let cs2 = 0.5 * (sp.side * sp.side + sm.side * sm.side);
    let cd_s2 = if cs2 > 0.0 {
        (0.5 * (sp.drag + sm.drag) - b0.drag) / cs2
    } else {
        0.0
    };

    // Polar and CL-dependent rate derivatives over the fit angles.
    let mut cls = Vec::new();
    let mut cds = Vec::new();
    let (mut cd_q, mut cs_p, mut cl_r, mut cn_p) = (vec![], vec![], vec![], vec![]);
    let (mut cl_q, mut cm_q, mut croll_p, mut cs_r, mut cn_r) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut stall_slope = (Vec::new(), Vec::new());
    // The rate steps in rad/s (the dimensionless rates' scales of `condition`).
    let rate_steps = [
        RATE_STEP * 2.0 * airspeed / reference.span,
        RATE_STEP * 2.0 * airspeed / reference.chord,
        RATE_STEP * 2.0 * airspeed / reference.span,
    ];
    for (k, &alpha) in FIT_ALPHAS.iter().enumerate() {
        // The state and its six rate perturbations on one influence matrix (the perturbed
        // states along the solution's tangent in each rate; `LiftingLine::solve_rate_pairs`).
        let (s, [[pp, pm], [qp, qm], [rp, rm]]) = ll
            .solve_rate_pairs(&condition(alpha, 0.0, [0.0; 3]), rate_steps)
            .map_err(ll_err)?;
        let at = c(&s);
        cls.push(at.lift);
        cds.push(at.drag);
        if k == 1 {
            stall_slope.0 = s.elements.iter().map(|e| e.cl).collect();
        }
        if k == 2 {
            stall_slope.1 = s.elements.iter().map(|e| e.cl).collect();
        }
        let [pp, pm, qp, qm, rp, rm] = [&pp, &pm, &qp, &qm, &rp, &rm].map(c);
        cd_q.push(central(&qp, &qm, RATE_STEP, |k| k.drag));
        cs_p.push(central(&pp, &pm, RATE_STEP, |k| k.side));
        cn_p.push(central(&pp, &pm, RATE_STEP, |k| k.yaw));
        cl_r.push(central(&rp, &rm, RATE_STEP, |k| k.roll));
        if k == 1 {
            cl_q = central(&qp, &qm, RATE_STEP, |k| k.lift);
            cm_q = central(&qp, &qm, RATE_STEP, |k| k.pitch);
            croll_p = central(&pp, &pm, RATE_STEP, |k| k.roll);
            cs_r = central(&rp, &rm, RATE_STEP, |k| k.side);
            cn_r = central(&rp, &rm, RATE_STEP, |k| k.yaw);
        }
    }
    let [cd_l0_wing, cd_l, cd_l2] = quadratic_fit(&cls, &cds);
    let [cd_l2qbar, cd_lqbar, cd_qbar] = {
        let [a0, a1, a2] = quadratic_fit(&cls, &cd_q);
        [a2, a1, a0]
    };
    let (cs_lpbar, _) = linear_fit(&cls, &cs_p);
    let (cn_lpbar, _) = linear_fit(&cls, &cn_p);
    let (croll_lrbar, _) = linear_fit(&cls, &cl_r);
    // The constant parts so that the model reproduces the design-state values at CL0:
    // X(CL0) = X_L CL0 + X_0.
    let cl0 = b0.lift;
    let cs_pbar = cs_p[1] - cs_lpbar * cl0;
    let cn_pbar = cn_p[1] - cn_lpbar * cl0;
    let croll_rbar = cl_r[1] - croll_lrbar * cl0;

    // Cylinder drag of the tube and the ballast at the design speed (Eq. 9).
    let mat = Materials::default();
    let cylinder_cd0 = cylinder_drag(
        0.5 * mat.tube_outer_diameter,
        d.tube.length,
        airspeed,
        rho,
        d.viscosity,
        reference.area,
    ) + cylinder_drag(
        0.5 * d.ballast.outer_diameter,
        d.ballast.thickness,
        airspeed,
        rho,
        d.viscosity,
        reference.area,
    );

    // alpha_hat terms from the downwash lag (Mechanics of Flight Eq. 7.7.9):
    // CL_alphahat = 2 eta_h (S_h/S_w)(l_h/c_w) CL_alpha_h d(eps)/d(alpha), with the tail's
    // isolated slope CL_alpha_h and d(eps)/d(alpha) = 1 - (its slope in the aircraft)/(isolated).
    let (mut cl_alpha_hat, mut cm_alpha_hat) = (0.0, 0.0);
    for t in horizontal_tails(&d.surfaces) {
        let tail = &d.surfaces[t];
        let area_h = crate::design::rules::planform_area(tail);
        let q_s = 0.5 * rho * airspeed * airspeed * area_h;
        let lift = |s: &Solution, index: usize, alpha: f64| {
            let f = s.surfaces[index].force;
            (f[0] * alpha.sin() - f[2] * alpha.cos()) / q_s
        };
        let slope_in = (lift(&ap, t, ANGLE_STEP) - lift(&am, t, -ANGLE_STEP)) / (2.0 * ANGLE_STEP);
        // The tail alone at its own count in the aircraft (a per-surface override is indexed
        // by the aircraft's surfaces).
        let alone_options = LiftingLineOptions {
            surface_elements: vec![options.surface_elements.get(t).copied().flatten()],
            ..options.clone()
        };
        let mut alone =
            LiftingLine::new(std::slice::from_ref(tail), alone_options).map_err(ll_err)?;
        let tail_lift = |ll: &mut LiftingLine, alpha: f64| -> Result<f64> {
            let s = ll.solve(&condition(alpha, 0.0, [0.0; 3])).map_err(ll_err)?;
            Ok(lift(&s, 0, alpha))
        };
        let slope_alone = (tail_lift(&mut alone, ANGLE_STEP)?
            - tail_lift(&mut alone, -ANGLE_STEP)?)
            / (2.0 * ANGLE_STEP);
        let deps = 1.0 - slope_in / slope_alone;
        let l_h = cg[0] - tail.root_quarter_chord[0];
        let k = 2.0 * (area_h / reference.area) * (l_h / reference.chord) * slope_alone * deps;
        cl_alpha_hat += k;
        cm_alpha_hat -= (l_h / reference.chord) * k;
    }

    // Stall blend angle: first main-wing section to reach its CL_max, extrapolating the
    // (linear) section lift between alpha = 0 and 5 deg.
    let mut alpha_blend = f64::INFINITY;
    for (e, (c0, c5)) in ll
        .elements()
        .iter()
        .zip(stall_slope.0.iter().zip(&stall_slope.1))
    {
        if !d.surfaces[e.surface].is_main || c5 <= c0 {
            continue;
        }
        let a = FIT_ALPHAS[2] * (e.airfoil.cl_max - c0) / (c5 - c0);
        alpha_blend = alpha_blend.min(a);
    }
    if !alpha_blend.is_finite() || alpha_blend <= 0.0 {
        return Err(design_error(
            d,
            "surfaces",
            format!(
                "no positive stall angle: a main-wing section is at or past its CL_max at alpha = 0 (alpha_blend {:.2} deg)",
                alpha_blend.to_degrees()
            ),
        ));
    }

    let alpha_section_stall = alpha_blend;
    let alpha_blend = blend_angle_for_peak(cl0, cl_alpha, alpha_section_stall);

    let derivatives = DerivativeSet {
        cl0,
        cl_alpha,
        cl_qbar: cl_q,
        cl_alpha_hat,
        cs_beta,
        cs_pbar,
        cs_lpbar,
        cs_rbar: cs_r,
        cd_l0: cd_l0_wing + cylinder_cd0,
        cd_l,
        cd_l2,
        cd_s2,
        cd_qbar,
        cd_lqbar,
        cd_l2qbar,
        croll_beta,
        croll_pbar: croll_p,
        croll_rbar,
        croll_lrbar,
        cm0: b0.pitch,
        cm_alpha,
        cm_qbar: cm_q,
        cm_alpha_hat,
        cn_beta,
        cn_pbar,
        cn_lpbar,
        cn_rbar: cn_r,
        cylinder_cd0,
        alpha_blend_deg: alpha_blend.to_degrees(),
        alpha_section_stall_deg: alpha_section_stall.to_degrees(),
        static_margin: -cm_alpha / cl_alpha,
    };
    let trim = (cm_alpha != 0.0)
        .then(|| -derivatives.cm0 / cm_alpha)
        .map(|a| (a, cl0 + cl_alpha * a))
        .filter(|&(_, c)| c > 0.0)
        .map(|(a, c)| (a, c, steady_airspeed(weight, rho, reference.area, c)));
    let main = d.surfaces.iter().find(|s| s.is_main).expect("validated");
    let taper = main.sections.last().expect("validated").tip_chord / main.sections[0].root_chord;
    let course = course_file(
        &CourseInputs {
            design: d,
            total: &mass.total,
            weight,
            area: reference.area,
            span: reference.span,
            airspeed,
            density: rho,
            taper,
        },
        &derivatives,
    );
    let parts: Vec<PartReport> = mass
        .parts
        .iter()
        .map(|p| part_report(&p.name, &p.props))
        .collect();
    Ok(DesignReport {
        name: d.name.clone(),
        file: d.file.display().to_string(),
        total: part_report("total", &mass.total),
        rules: check_rules(d, &mass),
        parts,
        design_airspeed_ft_s: airspeed,
        design_cl: cl0,
        trim_alpha_deg: trim.map(|(a, _, _)| a.to_degrees()),
        trim_cl: trim.map(|(_, c, _)| c),
        trim_airspeed_ft_s: trim.map(|(_, _, v)| v),
        density_slug_ft3: rho,
        reference_area_ft2: reference.area,
        reference_span_ft: reference.span,
        reference_chord_ft: reference.chord,
        elements: ll.len(),
        derivatives,
        course,
    })
}

/// The course file in the key order it is written in (sorted, as a JSON map).
fn sorted_course<S: serde::Serializer>(
    c: &CourseFile,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    c.to_value().serialize(s)
}

/// Exact quadratic through three points: y = a0 + a1 x + a2 x^2, returned as [a0, a1, a2].
fn quadratic_fit(x: &[f64], y: &[f64]) -> [f64; 3] {
    let (x0, x1, x2) = (x[0], x[1], x[2]);
    let d01 = (y[1] - y[0]) / (x1 - x0);
    let d12 = (y[2] - y[1]) / (x2 - x1);
    let a2 = (d12 - d01) / (x2 - x0);
    let a1 = d01 - a2 * (x0 + x1);
    let a0 = y[0] - a1 * x0 - a2 * x0 * x0;
    [a0, a1, a2]
}

/// Least-squares line y = slope x + intercept.
fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// The maximum of the blended lift curve of [`blend_angle_for_peak`] at blend angle `ab` [rad]:
/// over the grid a_k = k (ab + 0.35) / 2000, k = 0..=2000, every 10th point, then every point
/// within 10 of the best of those (the curve is smooth on that scale: the blend's e-folding is
/// 1/M = 0.025 rad, ten grid steps are under 0.006 rad).
fn blended_peak(cl0: f64, cl_alpha: f64, ab: f64) -> f64 {
    let stall = crate::model::Stall::new(ab, BLENDING_FACTOR);
    let value = |k: usize| {
        let a = k as f64 * (ab + 0.35) / 2000.0;
        let w = stall.attached_weight(a);
        w * (cl0 + cl_alpha * a) + (1.0 - w) * crate::model::flat_plate(a).0
    };
    let best = (0..=200)
        .map(|m| 10 * m)
        .max_by(|&a, &b| value(a).total_cmp(&value(b)))
        .unwrap_or(0);
    (best.saturating_sub(10)..=(best + 10).min(2000))
        .map(value)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The blend angle alpha_b at which the blended lift curve of the course model,
/// CL(alpha) = w(alpha) (CL0 + CL_alpha alpha) + (1 - w(alpha)) CL_plate(alpha) with the
/// attached-flow weight w of [`crate::model::Stall`], has its maximum equal to
/// CL_stall = CL0 + CL_alpha alpha_s. The peak grows with alpha_b, so a bracketing root finder
/// finds it.
fn blend_angle_for_peak(cl0: f64, cl_alpha: f64, alpha_s: f64) -> f64 {
    let target = cl0 + cl_alpha * alpha_s;
    let peak = |ab: f64| blended_peak(cl0, cl_alpha, ab);
    let (mut lo, mut hi) = (alpha_s, alpha_s + 0.5);
    let (mut f_lo, mut f_hi) = (peak(lo) - target, peak(hi) - target);
    if f_lo >= 0.0 {
        return lo;
    }
    if f_hi < 0.0 {
        return hi;
    }
    // To 1e-12 rad: alpha_blend is printed to 1e-6 deg. Illinois false position (about ten
    // peaks instead of bisection's forty: a peak is 221 blends), with a bisection step
    // whenever two steps have not halved the bracket, so never slower than twice bisection.
    let (mut side, mut width_before) = (0i8, f64::INFINITY);
    for step in 0.. {
        let width = hi - lo;
        if width <= 1e-12 || step >= 200 {
            break;
        }
        let bisect = step % 2 == 0 && width > 0.5 * width_before;
        if step % 2 == 0 {
            width_before = width;
        }
        let mut x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        if bisect || !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
        }
        let f = peak(x) - target;
        if f < 0.0 {
            (lo, f_lo) = (x, f);
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            (hi, f_hi) = (x, f);
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The false-position root of the blended peak against plain bisection to 1e-12 rad (the
    /// former method), over lift curves from a tail-like to a high-aspect wing's and stall
    /// angles of 6 to 14 deg: the same angle within 1e-11 rad.
    #[test]
    fn blend_angle_matches_bisection() {
        let bisect = |cl0: f64, cl_alpha: f64, alpha_s: f64| {
            let target = cl0 + cl_alpha * alpha_s;
            let (mut lo, mut hi) = (alpha_s, alpha_s + 0.5);
            if blended_peak(cl0, cl_alpha, lo) >= target {
                return lo;
            }
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                if blended_peak(cl0, cl_alpha, mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        for (cl0, cl_alpha) in [(0.0, 3.5), (0.2, 4.4), (0.45, 5.6), (0.7, 6.0)] {
            for deg in [6.0_f64, 10.0, 14.0] {
                let a = deg.to_radians();
                let (ours, reference) = (
                    blend_angle_for_peak(cl0, cl_alpha, a),
                    bisect(cl0, cl_alpha, a),
                );
                assert!(
                    (ours - reference).abs() < 1e-11,
                    "CL0 {cl0} CL_alpha {cl_alpha} stall {deg} deg: {ours} against {reference}"
                );
            }
        }
    }
}
