//! The competition's geometric and material rules (handout Sections I.A-I.B), checked on a
//! design with a margin each: positive margins pass, a negative margin says by how much a rule
//! is broken.

use serde::Serialize;

use nalgebra::Vector3;

use crate::design::file::Design;
use crate::design::geometry::{Side, Surface};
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
/// Relative tolerance of the "at most" rules on sums of lengths and areas (foam sheet, tube):
/// a design passes when it exceeds the limit by less than 1e-9 of it. Summing the same area
/// in other pieces rounds differently (the baseline wing split into 14 equal sections sums to
/// 9 ft^2 plus 1.8e-15), and 1e-9 of the 9 ft^2 sheet is 1.3e-6 in^2, a millionth of any
/// difference a hot wire can cut, while it is a million times the rounding of such a sum.
pub const RULE_RELATIVE_TOLERANCE: f64 = 1e-9;

/// Which rule of the handout (Sections I.A-I.C) a check is: code decides by this, never by
/// the rule's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RuleId {
    /// Lifting surfaces from one 9 ft^2 foam sheet (I.A).
    FoamSheet,
    /// Tube at most 6 ft (I.A).
    TubeLength,
    /// Ballast within the tube (I.B).
    BallastInTube,
    /// Ballast washer outer diameter above its bore (I.A).
    BallastDiameter,
    /// NACA 2412 or 0012 airfoils (I.B).
    Airfoils,
    /// Hot-wire sections (I.B).
    HotWireSections,
    /// Main wing root quarter chord at the origin (I.B).
    MainWingAtOrigin,
    /// A surface joins the tube at its root quarter chord (I.B).
    Joins,
    /// Surfaces are separate foam parts (I.A-I.B).
    SeparateParts,
    /// The aspect-ratio structural limit, Eq. 1 (I.B).
    Structure,
    /// Launch kinetic energy at most 20 ft-lbf (I.C).
    LaunchEnergy,
    /// Launch from 50 ft at 0 deg angle of attack and elevation (I.C).
    Launch,
    /// No control surfaces (I.B).
    NoControlSurfaces,
}

/// One rule and how well the design meets it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignRule {
    /// Which rule (not serialized: `rule` is its text).
    #[serde(skip)]
    pub id: RuleId,
    pub rule: String,
    pub passed: bool,
    /// Distance to the limit in `unit`: positive inside, negative outside.
    pub margin: f64,
    pub unit: &'static str,
    pub detail: String,
}

fn rule(id: RuleId, rule: &str, margin: f64, unit: &'static str, detail: String) -> DesignRule {
    DesignRule {
        id,
        rule: rule.to_string(),
        passed: margin >= 0.0,
        margin,
        unit,
        detail,
    }
}

/// An "at most `limit`" rule: passed within [`RULE_RELATIVE_TOLERANCE`] of the limit; the
/// margin is the exact distance.
fn at_most(
    id: RuleId,
    rule_name: &str,
    value: f64,
    limit: f64,
    unit: &'static str,
    detail: String,
) -> DesignRule {
    let margin = limit - value;
    DesignRule {
        passed: margin >= -RULE_RELATIVE_TOLERANCE * limit,
        ..rule(id, rule_name, margin, unit, detail)
    }
}

impl DesignRule {
    /// How far the rule is broken (0 when it passes): what an optimizer minimizes.
    pub fn violation(&self) -> f64 {
        if self.passed {
            0.0
        } else {
            (-self.margin).max(0.0)
        }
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
    out.push(at_most(
        RuleId::FoamSheet,
        "lifting surfaces from one 9 ft^2 foam sheet, all surfaces, both sides (I.A)",
        area,
        FOAM_SHEET_AREA,
        "ft^2",
        format!("{area:.4} ft^2 of {FOAM_SHEET_AREA} ft^2"),
    ));
    out.push(at_most(
        RuleId::TubeLength,
        "tube at most 6 ft (I.A)",
        d.tube.length,
        MAX_TUBE_LENGTH,
        "ft",
        format!("{:.4} ft", d.tube.length),
    ));
    let fore = d.tube.aft_end_x + d.tube.length;
    let (aft_gap, fore_gap) = (
        d.ballast.aft_face_x - d.tube.aft_end_x,
        fore - (d.ballast.aft_face_x + d.ballast.thickness),
    );
    out.push(rule(
        RuleId::BallastInTube,
        "ballast within the tube (I.B)",
        aft_gap.min(fore_gap),
        "ft",
        format!("{aft_gap:.4} ft from the aft end, {fore_gap:.4} ft from the fore end"),
    ));
    let ballast_id = crate::design::mass::BALLAST_INNER_DIAMETER;
    out.push(rule(
        RuleId::BallastDiameter,
        "ballast washer outer diameter above its 3/4 in bore (I.A)",
        d.ballast.outer_diameter - ballast_id,
        "ft",
        format!("OD {:.4} in", 12.0 * d.ballast.outer_diameter),
    ));
    out.push(rule(
        RuleId::Airfoils,
        "NACA 2412 or 0012 airfoils (I.B)",
        0.0,
        "",
        "every section names an allowed airfoil (others are refused on reading)".into(),
    ));
    out.push(rule(
        RuleId::HotWireSections,
        "hot-wire sections: constant sweep and dihedral, linear chord and twist (I.B)",
        0.0,
        "",
        "every section is defined that way".into(),
    ));
    let main = d.surfaces.iter().find(|s| s.is_main).expect("validated");
    let r = main.root_quarter_chord;
    let off = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    out.push(rule(
        RuleId::MainWingAtOrigin,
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
            RuleId::Joins,
            &format!("{} joins the tube at its root quarter chord (I.B)", s.name),
            JOIN_TOLERANCE - off_axis + along,
            "ft",
            format!(
                "root quarter chord {off_axis:.3e} ft off the tube axis, x = {:.4} ft on a tube from {:.4} to {fore:.4} ft",
                r[0], d.tube.aft_end_x
            ),
        ));
    }
    let (overlaps, clearance) = surface_overlaps(&d.surfaces);
    out.push(rule(
        RuleId::SeparateParts,
        "surfaces are separate foam parts: none overlaps another (I.A-I.B)",
        if clearance.is_finite() {
            clearance
        } else {
            0.0
        },
        "ft",
        if overlaps.is_empty() {
            format!("smallest clearance between parts outside their joints {clearance:.4} ft")
        } else {
            overlaps
                .iter()
                .map(|&(i, j, c)| {
                    format!(
                        "{} and {} overlap by {:.4} ft",
                        d.surfaces[i].name, d.surfaces[j].name, -c
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        },
    ));
    for c in structural_checks(d, mass) {
        out.push(rule(
            RuleId::Structure,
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

// ---------------------------------------------------------------------------------------------
// Overlapping surfaces
// ---------------------------------------------------------------------------------------------

/// Samples per section edge of the overlap check: 17 x 17 points on each section's planform,
/// a sixteenth of its span and chord apart.
const OVERLAP_SAMPLES: usize = 16;

/// One section half's planform in body axes: leading edge root, leading edge tip, trailing
/// edge tip, trailing edge root (a trapezoid; twist and mounting are left out, as the foam is
/// cut flat), and its foam half-thickness.
#[derive(Debug, Clone, Copy)]
struct Panel {
    v: [Vector3<f64>; 4],
    normal: Vector3<f64>,
    half_thickness: f64,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

fn panels(s: &Surface) -> Vec<Panel> {
    let mut out = Vec::new();
    let halves: &[f64] = if s.side == Side::Both {
        &[1.0, -1.0]
    } else {
        &[1.0]
    };
    for &side in halves {
        let mut r = Vector3::from(s.root_quarter_chord);
        for sec in &s.sections {
            let dir = Vector3::new(-sec.sweep.tan(), sec.dihedral.cos(), -sec.dihedral.sin());
            let r1 = r + sec.span * dir;
            let x = Vector3::x();
            let mut v = [
                r + 0.25 * sec.root_chord * x,
                r1 + 0.25 * sec.tip_chord * x,
                r1 - 0.75 * sec.tip_chord * x,
                r - 0.75 * sec.root_chord * x,
            ];
            for p in &mut v {
                p.y *= side;
            }
            let normal = (v[1] - v[0]).cross(&(v[3] - v[0])).normalize();
            let lo = v.iter().fold(v[0], |a, b| a.inf(b));
            let hi = v.iter().fold(v[0], |a, b| a.sup(b));
            out.push(Panel {
                v,
                normal,
                half_thickness: 0.5
                    * sec.airfoil.data().thickness
                    * sec.root_chord.max(sec.tip_chord),
                lo,
                hi,
            });
            r = r1;
        }
    }
    out
}

/// The distance from a point to a (convex, planar) panel's plane, when the point lies over
/// the panel (its foot on the plane inside the panel or on its edge).
fn distance_over(p: &Vector3<f64>, q: &Panel) -> Option<f64> {
    let d = (p - q.v[0]).dot(&q.normal);
    let foot = p - d * q.normal;
    let side = |k: usize| {
        let (a, b) = (q.v[k], q.v[(k + 1) % 4]);
        (b - a).cross(&(foot - a)).dot(&q.normal)
    };
    let sides = [side(0), side(1), side(2), side(3)];
    let eps = 1e-12 * (q.hi - q.lo).norm_squared();
    (sides.iter().all(|&x| x >= -eps) || sides.iter().all(|&x| x <= eps)).then_some(d.abs())
}

/// The smallest clearance between a sample of `a` and the panel `b`: the distance across to
/// `b` minus the two half-thicknesses, over the samples outside the joint that lie over `b`
/// (infinite when none does; see [`surface_overlaps`]).
fn panel_clearance(a: &Panel, b: &Panel) -> f64 {
    let foam = a.half_thickness + b.half_thickness;
    let joint = 0.5 * crate::design::mass::TUBE_OUTER_DIAMETER + foam;
    let n = OVERLAP_SAMPLES;
    let mut best = f64::INFINITY;
    for i in 0..=n {
        let u = i as f64 / n as f64;
        let le = a.v[0] + u * (a.v[1] - a.v[0]);
        let te = a.v[3] + u * (a.v[2] - a.v[3]);
        for j in 0..=n {
            let p = le + (j as f64 / n as f64) * (te - le);
            if p.y.hypot(p.z) <= joint {
                continue;
            }
            if let Some(d) = distance_over(&p, b) {
                best = best.min(d - foam);
            }
        }
    }
    best
}

/// Gap between two boxes (0 when they intersect).
fn box_gap(a: &Panel, b: &Panel) -> f64 {
    let gap = (a.lo - b.hi).sup(&(b.lo - a.hi)).sup(&Vector3::zeros());
    gap.norm()
}

/// Pairs of surfaces whose foam parts overlap, with the smallest clearance between them [ft]
/// (negative: they interpenetrate by that much), and the smallest clearance of the design.
///
/// Each surface is a separate foam part joined to the tube (rules I.A-I.B). Every section half
/// is its flat planform (twist and mounting left out) with the foam's thickness, t/c times its
/// larger chord; two parts overlap where a point of one lies over the other's planform (its
/// foot on the other's plane inside it) closer across than their two half-thicknesses. A
/// part beside another (a tail behind the wing's trailing edge) does not lie over it. Near
/// the tube, within its radius plus the two half-thicknesses, parts meet at their joint and
/// are not compared: a fin standing on the tail's root is joined, not overlapping, while two
/// parts crossing at less than about 48 deg (a tail inside the wing's root, a second fin in
/// the first) overlap beyond the joint. Each section is sampled at a sixteenth of its span and
/// chord. Two sections whose bounding boxes are farther apart than the foam are not sampled:
/// their clearance is that gap less the foam (a lower bound); between sampled sections that
/// lie over no part of each other it is infinite.
pub fn surface_overlaps(surfaces: &[Surface]) -> (Vec<(usize, usize, f64)>, f64) {
    let all: Vec<Vec<Panel>> = surfaces.iter().map(panels).collect();
    let mut overlaps = Vec::new();
    let mut smallest = f64::INFINITY;
    for i in 0..all.len() {
        for j in i + 1..all.len() {
            let mut clearance = f64::INFINITY;
            for a in &all[i] {
                for b in &all[j] {
                    let foam = a.half_thickness + b.half_thickness;
                    let gap = box_gap(a, b);
                    let c = if gap > foam {
                        // Apart by more than the foam: the box gap bounds the clearance.
                        gap - foam
                    } else {
                        panel_clearance(a, b).min(panel_clearance(b, a))
                    };
                    clearance = clearance.min(c);
                }
            }
            if clearance < 0.0 {
                overlaps.push((i, j, clearance));
            }
            smallest = smallest.min(clearance);
        }
    }
    (overlaps, smallest)
}
