//! Where the ballast goes for a static margin: the margin is a straight line in the CG's
//! station at fixed mass and CG height, so one lifting-line pair places the washer.
//!
//! Moving the CG by dx along the body x axis moves the pitching moment about it by
//! dCm = dx CZ / c (CZ the body-axis normal-force coefficient, positive down; the CG height is
//! unchanged because the washer slides along the tube axis). So
//! `Cm_alpha(x) = Cm_alpha(x0) + (x - x0) CZ_alpha / c` and the static margin
//! `SM(x) = -Cm_alpha(x) / CL_alpha = SM(x0) - (x - x0) CZ_alpha / (c CL_alpha)`,
//! about +1/c per ft (CZ_alpha is about -CL_alpha). The lifting-line solution itself does not
//! depend on the CG (it is only the moment's reference point) nor on the weight at a design
//! lift coefficient, so the pair is the one [`crate::design::derive_with`] solves.

use crate::design::derive::{
    derive_on, design_airspeed, mass_properties, DesignReport, ANGLE_STEP,
};
use crate::design::file::Design;
use crate::design::lifting_line::{FlightCondition, LiftingLine, LiftingLineOptions, Reference};
use crate::design::mass::{ballast_mass_properties, Materials};
use crate::error::{Error, Result};
use crate::model::G_STANDARD;

/// The static margin of a design against its CG's station x [ft] at fixed mass and height:
/// `SM(x) = static_margin + per_ft (x - cg_x_ft)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginLine {
    /// The design's CG station [ft] and its static margin -Cm_alpha/CL_alpha there.
    pub cg_x_ft: f64,
    pub static_margin: f64,
    /// dSM/dx = -CZ_alpha / (c CL_alpha) [1/ft].
    pub per_ft: f64,
}

impl MarginLine {
    /// The CG station [ft] of a static margin: x = cg_x + (SM - SM(cg_x)) / per_ft.
    pub fn cg_x_for(&self, static_margin: f64) -> f64 {
        self.cg_x_ft + (static_margin - self.static_margin) / self.per_ft
    }
}

/// A design's [`MarginLine`] from the alpha pair of its design state (+-0.5 deg, the steps of
/// the derivative set), at the given lifting-line options.
pub fn margin_line(d: &Design, options: &LiftingLineOptions) -> Result<MarginLine> {
    margin_line_on(d, &mut lifting_line(d, options)?)
}

fn surfaces_error(d: &Design, e: crate::design::LiftingLineError) -> Error {
    Error::Field {
        file: d.file.clone(),
        path: "surfaces".into(),
        reason: e.to_string(),
    }
}

fn lifting_line(d: &Design, options: &LiftingLineOptions) -> Result<LiftingLine> {
    LiftingLine::new(&d.surfaces, options.clone()).map_err(|e| surfaces_error(d, e))
}

/// [`margin_line`] on a lifting line built for `d.surfaces`.
fn margin_line_on(d: &Design, ll: &mut LiftingLine) -> Result<MarginLine> {
    let err = |e| surfaces_error(d, e);
    let mass = mass_properties(d)?;
    let reference = Reference::from_main_wing(&d.surfaces).map_err(err)?;
    let weight = mass.total.weight(G_STANDARD);
    let airspeed = design_airspeed(d, weight, &reference);
    let cg = [mass.total.cg.x, mass.total.cg.y, mass.total.cg.z];
    let condition = |alpha: f64| FlightCondition {
        airspeed,
        alpha,
        beta: 0.0,
        rates: [0.0; 3],
        density: d.density,
        reference_point: cg,
        reference,
        ground: None,
    };
    let (_, near) = ll
        .solve_near(
            &condition(0.0),
            &[condition(ANGLE_STEP), condition(-ANGLE_STEP)],
        )
        .map_err(err)?;
    let (p, m) = (&near[0], &near[1]);
    let h = 2.0 * ANGLE_STEP;
    let cl_alpha = (p.coefficients.lift - m.coefficients.lift) / h;
    let cm_alpha = (p.coefficients.pitch - m.coefficients.pitch) / h;
    let qs = 0.5 * d.density * airspeed * airspeed * reference.area;
    let cz_alpha = (p.force[2] - m.force[2]) / (qs * h);
    Ok(MarginLine {
        cg_x_ft: cg[0],
        static_margin: -cm_alpha / cl_alpha,
        per_ft: -cz_alpha / (reference.chord * cl_alpha),
    })
}

/// The design with its ballast slid along the tube to give the static margin `target`
/// (moving the washer's centre by dx M / m_b moves the CG by dx), clamped to the tube: where
/// the washer cannot reach it, the margin is the nearest the tube allows. The washer's size,
/// and so the weight, is unchanged.
pub fn balance_for_margin(d: &Design, target: f64, options: &LiftingLineOptions) -> Result<Design> {
    balance_on(d, target, &mut lifting_line(d, options)?)
}

/// [`balance_for_margin`] and the balanced design's [`crate::design::derive_with`], on one
/// lifting line (the derivation reuses the balance's zero-rate matrices).
pub fn derive_balanced(
    d: &Design,
    target: f64,
    options: &LiftingLineOptions,
) -> Result<(Design, DesignReport)> {
    let mut ll = lifting_line(d, options)?;
    let balanced = balance_on(d, target, &mut ll)?;
    let report = derive_on(&balanced, &mut ll, options.clone())?;
    Ok((balanced, report))
}

fn balance_on(d: &Design, target: f64, ll: &mut LiftingLine) -> Result<Design> {
    let line = margin_line_on(d, ll)?;
    let mass = mass_properties(d)?;
    let washer = ballast_mass_properties(&d.ballast, &Materials::default())
        .map_err(|e| Error::Invalid(format!("{}: ballast: {e}", d.file.display())))?;
    let mut out = d.clone();
    if washer.mass > 0.0 && line.per_ft.is_finite() && line.per_ft != 0.0 {
        let shift = (line.cg_x_for(target) - line.cg_x_ft) * mass.total.mass / washer.mass;
        let aft = d.tube.aft_end_x;
        let fore = aft + d.tube.length - d.ballast.thickness;
        let x = d.ballast.aft_face_x + shift;
        out.ballast.aft_face_x = if fore >= aft { x.clamp(aft, fore) } else { aft };
    }
    Ok(out)
}
