//! The competition's geometric and material rules (handout Sections I.A-I.B), checked on a
//! design with a margin each: positive margins pass, a negative margin says by how much a rule
//! is broken.

use serde::Serialize;

use crate::design::file::Design;
use crate::design::geometry::Side;
use crate::design::mass::AircraftMass;
use crate::model::G_STANDARD;

/// The foam sheet [ft^2] (I.A).
pub const FOAM_SHEET_AREA: f64 = 9.0;
/// Longest tube [ft] (I.A).
pub const MAX_TUBE_LENGTH: f64 = 6.0;
/// EPS foam maximum stress [lbf/ft^2] and specific weight [lbf/ft^3] (I.D.2).
pub const FOAM_MAX_STRESS: f64 = 7200.0;
pub const FOAM_SPECIFIC_WEIGHT: f64 = 0.804;
/// Position tolerance of the join checks [ft] (a thousandth of an inch).
pub const JOIN_TOLERANCE: f64 = 1e-3 / 12.0;

/// One rule and how well the design meets it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignRule {
    pub rule: String,
    pub passed: bool,
    /// Distance to the limit in `unit`: positive inside, negative outside.
    pub margin: f64,
    pub unit: &'static str,
    pub detail: String,
}

fn rule(rule: &str, margin: f64, unit: &'static str, detail: String) -> DesignRule {
    DesignRule {
        rule: rule.to_string(),
        passed: margin >= 0.0,
        margin,
        unit,
        detail,
    }
}

/// Planform (foam) area of a surface, both halves when it has two [ft^2].
pub fn planform_area(s: &crate::design::geometry::Surface) -> f64 {
    let half: f64 = s
        .sections
        .iter()
        .map(|x| x.span * 0.5 * (x.root_chord + x.tip_chord))
        .sum();
    if s.side == Side::Both {
        2.0 * half
    } else {
        half
    }
}

/// Eq. 1 (I.B) for one main wing or horizontal tail, with its inputs:
/// R_A = b^2/S <= 16 (t/c) sigma_max W_w / (21 W_f b gamma).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructuralCheck {
    pub surface: String,
    /// Thinnest airfoil's t/c.
    pub thickness: f64,
    /// Foam maximum stress sigma_max [lbf/ft^2].
    pub max_stress_lbf_ft2: f64,
    /// Foam specific weight gamma [lbf/ft^3].
    pub specific_weight_lbf_ft3: f64,
    /// The surface's weight W_w [lbf].
    pub surface_weight_lbf: f64,
    /// Fuselage weight W_f, tube and ballast [lbf].
    pub fuselage_weight_lbf: f64,
    /// Span b, both halves [ft].
    pub span_ft: f64,
    /// R_A = b^2 / S.
    pub aspect_ratio: f64,
    /// The right-hand side of Eq. 1.
    pub limit: f64,
}

impl StructuralCheck {
    /// limit - R_A: positive inside.
    pub fn margin(&self) -> f64 {
        self.limit - self.aspect_ratio
    }
}

/// Eq. 1 for the main wing and the horizontal stabilizer(s) (surfaces with two halves).
pub fn structural_checks(d: &Design, mass: &AircraftMass) -> Vec<StructuralCheck> {
    let fuselage = mass
        .parts
        .iter()
        .filter(|p| p.name == "tube" || p.name == "ballast")
        .map(|p| p.props.weight(G_STANDARD))
        .sum::<f64>();
    let mut out = Vec::new();
    for (i, s) in d.surfaces.iter().enumerate() {
        if !(s.is_main || s.side == Side::Both) {
            continue;
        }
        let span = 2.0 * s.sections.iter().map(|x| x.span).sum::<f64>();
        let aspect = span * span / planform_area(s);
        let w_w = mass.parts[i].props.weight(G_STANDARD);
        let t = s
            .sections
            .iter()
            .map(|x| x.airfoil.data().thickness)
            .fold(f64::INFINITY, f64::min);
        out.push(StructuralCheck {
            surface: s.name.clone(),
            thickness: t,
            max_stress_lbf_ft2: FOAM_MAX_STRESS,
            specific_weight_lbf_ft3: FOAM_SPECIFIC_WEIGHT,
            surface_weight_lbf: w_w,
            fuselage_weight_lbf: fuselage,
            span_ft: span,
            aspect_ratio: aspect,
            limit: 16.0 * t * FOAM_MAX_STRESS * w_w
                / (21.0 * fuselage * span * FOAM_SPECIFIC_WEIGHT),
        });
    }
    out
}

/// Every rule the design's geometry and materials decide.
pub fn check_rules(d: &Design, mass: &AircraftMass) -> Vec<DesignRule> {
    let mut out = Vec::new();
    let area: f64 = d.surfaces.iter().map(planform_area).sum();
    out.push(rule(
        "lifting surfaces from one 9 ft^2 foam sheet, all surfaces, both sides (I.A)",
        FOAM_SHEET_AREA - area,
        "ft^2",
        format!("{area:.4} ft^2 of {FOAM_SHEET_AREA} ft^2"),
    ));
    out.push(rule(
        "tube at most 6 ft (I.A)",
        MAX_TUBE_LENGTH - d.tube.length,
        "ft",
        format!("{:.4} ft", d.tube.length),
    ));
    let fore = d.tube.aft_end_x + d.tube.length;
    let (aft_gap, fore_gap) = (
        d.ballast.aft_face_x - d.tube.aft_end_x,
        fore - (d.ballast.aft_face_x + d.ballast.thickness),
    );
    out.push(rule(
        "ballast within the tube (I.B)",
        aft_gap.min(fore_gap),
        "ft",
        format!("{aft_gap:.4} ft from the aft end, {fore_gap:.4} ft from the fore end"),
    ));
    let ballast_id = crate::design::mass::BALLAST_INNER_DIAMETER;
    out.push(rule(
        "ballast washer outer diameter above its 3/4 in bore (I.A)",
        d.ballast.outer_diameter - ballast_id,
        "ft",
        format!("OD {:.4} in", 12.0 * d.ballast.outer_diameter),
    ));
    out.push(rule(
        "NACA 2412 or 0012 airfoils (I.B)",
        0.0,
        "",
        "every section names an allowed airfoil (others are refused on reading)".into(),
    ));
    out.push(rule(
        "hot-wire sections: constant sweep and dihedral, linear chord and twist (I.B)",
        0.0,
        "",
        "every section is defined that way".into(),
    ));
    let main = d.surfaces.iter().find(|s| s.is_main).expect("validated");
    let r = main.root_quarter_chord;
    let off = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    out.push(rule(
        "main wing root quarter chord at the origin (I.B)",
        JOIN_TOLERANCE - off,
        "ft",
        format!("{off:.3e} ft from the origin"),
    ));
    for s in &d.surfaces {
        let r = s.root_quarter_chord;
        let off_axis = r[1].hypot(r[2]);
        let along = (r[0] - d.tube.aft_end_x).min(fore - r[0]).min(0.0);
        out.push(rule(
            &format!("{} joins the tube at its root quarter chord (I.B)", s.name),
            JOIN_TOLERANCE - off_axis + along,
            "ft",
            format!(
                "root quarter chord {off_axis:.3e} ft off the tube axis, x = {:.4} ft on a tube from {:.4} to {fore:.4} ft",
                r[0], d.tube.aft_end_x
            ),
        ));
    }
    for c in structural_checks(d, mass) {
        out.push(rule(
            &format!("{}: aspect-ratio structural limit, Eq. 1 (I.B)", c.surface),
            c.limit - c.aspect_ratio,
            "",
            format!(
                "R_A {:.3} against a limit of {:.3}",
                c.aspect_ratio, c.limit
            ),
        ));
    }
    out
}
