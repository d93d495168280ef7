//! The domain of every number of a design file and of the lifting line's element counts,
//! checked in one place before any solver runs. A value outside its domain is refused with the
//! file, the JSON path of the field in the file's own key spelling, the value and the allowed
//! range.
//!
//! The domains are wider than the competition rules ([`crate::design::rules`]): a design that
//! breaks a rule by a margin (a 6.5 ft tube, 9.2 ft^2 of foam) is read and reported with that
//! margin, while a number no glider made of the kit can have (a 1e30 ft tube, 180 deg dihedral)
//! is refused here.

use std::path::Path;

use crate::aero::lifting_line::{LiftingLineOptions, DEFAULT_ELEMENTS};
use crate::design::geometry::Surface;
use crate::design::rules::{FOAM_SHEET_AREA, MAX_TUBE_LENGTH};
use crate::error::{Error, Parameter, Result};

/// Shortest span, chord or tube length [ft] (0.12 in): about four kerfs of a hot wire (1/32 in);
/// no foam part of the kit is thinner, and below it a lifting-line element degenerates.
pub const MIN_LENGTH: f64 = 0.01;
/// Longest span of a section or chord [ft]: a strip of the 9 ft^2 sheet at least
/// [`MIN_LENGTH`] wide is at most 900 ft long. (The foam rule refuses far less; this only
/// keeps the numbers those of a part of the sheet.)
pub const MAX_LENGTH: f64 = FOAM_SHEET_AREA / MIN_LENGTH;
/// Longest tube a design may give [ft]: twice the kit's 6 ft ([`MAX_TUBE_LENGTH`]). A tube
/// longer than 6 ft breaks the rule and is reported with its margin; beyond 12 ft it is not
/// the kit's tube.
pub const MAX_TUBE_DOMAIN: f64 = 2.0 * MAX_TUBE_LENGTH;
/// Largest |coordinate| of a root quarter chord, the tube's aft end or the ballast's aft face
/// [ft]: every part sits on the tube, which is at most [`MAX_TUBE_DOMAIN`] long, with the main
/// wing's root at the origin.
pub const MAX_POSITION: f64 = MAX_TUBE_DOMAIN;
/// Largest ballast outer diameter [ft] (12 in): a tungsten washer that wide and 1/8 in thick
/// weighs about 10 lbf, nine times the baseline glider, far beyond what a 20 ft-lbf launch
/// flies.
pub const MAX_BALLAST_DIAMETER: f64 = 1.0;
/// Thinnest ballast washer [ft] (0.012 in, about two sheets of paper); thinner is no washer.
pub const MIN_BALLAST_THICKNESS: f64 = 1e-3;
/// Largest |quarter-chord sweep| [deg]: towards 90 deg the section's span direction turns into
/// the flow (tan(sweep) grows without bound) and its lifting-line elements degenerate.
pub const MAX_SWEEP_DEG: f64 = 80.0;
/// Largest |dihedral| [deg]: 90 deg is a fin standing straight up (or down); beyond it the
/// section folds back across the symmetry plane over the other half.
pub const MAX_DIHEDRAL_DEG: f64 = 90.0;
/// Largest |twist| or |mounting angle| [deg]: the NACA 2412 and 0012 stall at about 12-16 deg,
/// and beyond 30 deg a section at the design point is far outside the linear section
/// properties of the handout table that the lifting line uses.
pub const MAX_TWIST_DEG: f64 = 30.0;
/// Slowest design airspeed [ft/s] (0.7 mph): the baseline's design point is 15.9 ft/s.
pub const MIN_DESIGN_AIRSPEED: f64 = 1.0;
/// Fastest design airspeed [ft/s] (Mach 0.27 at sea level): the model is incompressible.
pub const MAX_DESIGN_AIRSPEED: f64 = 300.0;
/// Largest design lift coefficient: above the stall of either airfoil (CL_max about 1.4-1.6);
/// the baseline designs at 0.626.
pub const MAX_DESIGN_CL: f64 = 2.0;
/// Most lifting surfaces of a design: the baseline has three (wing, tail, fin); eight pieces
/// cover canards, twin fins and winglets cut separately. A design with 100 extra surfaces
/// would need thousands of lifting-line elements.
pub const MAX_SURFACES: usize = 8;
/// Most sections per surface: the baseline has one, the optimizer's wing two; 32 hot-wire
/// cuts per half approximate any planform (an elliptic wing to 0.1% of its area).
pub const MAX_SECTIONS: usize = 32;
pub use crate::domain::{MAX_ELEMENTS_PER_SEMISPAN, MAX_TOTAL_ELEMENTS};

/// A number as a message shows it: plain in 1e-4..1e6, else in exponent form (1e30, not 31
/// digits).
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The checks of one file: each names the field by its JSON path.
pub(crate) struct Fields<'a> {
    pub file: &'a Path,
}

impl Fields<'_> {
    pub fn error(&self, path: impl Into<String>, reason: impl Into<String>) -> Error {
        Error::Field {
            file: self.file.to_path_buf(),
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// `x` within [lo, hi] (`unit` names its unit, `why` the reason of the limits).
    pub fn within(
        &self,
        path: &str,
        x: f64,
        lo: f64,
        hi: f64,
        unit: &str,
        why: &str,
    ) -> Result<f64> {
        if x.is_finite() && (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(self.error(
                path,
                format!(
                    "{} {unit} is outside the allowed {}..={} {unit}: {why}",
                    number(x),
                    number(lo),
                    number(hi)
                ),
            ))
        }
    }

    /// `x` within (lo, hi]: above `lo`, not equal to it.
    pub fn above(
        &self,
        path: &str,
        x: f64,
        lo: f64,
        hi: f64,
        unit: &str,
        why: &str,
    ) -> Result<f64> {
        if x.is_finite() && x > lo && x <= hi {
            Ok(x)
        } else {
            Err(self.error(
                path,
                format!(
                    "{} {unit} is outside the allowed range: above {} and at most {} {unit}: {why}",
                    number(x),
                    number(lo),
                    number(hi)
                ),
            ))
        }
    }

    /// A length of a part of the foam sheet (span, chord).
    pub fn length(&self, path: &str, x: f64) -> Result<f64> {
        self.within(
            path,
            x,
            MIN_LENGTH,
            MAX_LENGTH,
            "ft",
            "a part cut from the 9 ft^2 sheet, no thinner than a few hot-wire kerfs",
        )
    }

    /// A position along or about the tube.
    pub fn position(&self, path: &str, x: f64) -> Result<f64> {
        self.within(
            path,
            x,
            -MAX_POSITION,
            MAX_POSITION,
            "ft",
            "every part sits on the tube, at most 12 ft long, with the main wing's root at the origin",
        )
    }

    /// An angle within +-`max` deg.
    pub fn angle(&self, path: &str, x: f64, max: f64, why: &str) -> Result<f64> {
        self.within(path, x, -max, max, "deg", why)
    }
}

/// The counts of a design: at least one and at most [`MAX_SURFACES`] surfaces, each with at
/// least one and at most [`MAX_SECTIONS`] sections.
pub(crate) fn check_counts(f: &Fields, surfaces: usize, sections: &[usize]) -> Result<()> {
    if surfaces == 0 || surfaces > MAX_SURFACES {
        return Err(f.error(
            "surfaces",
            format!(
                "{surfaces} surfaces; a design has 1..={MAX_SURFACES} (each a separate foam part joined to the tube; more would need thousands of lifting-line elements)"
            ),
        ));
    }
    for (i, &n) in sections.iter().enumerate() {
        if n == 0 || n > MAX_SECTIONS {
            return Err(f.error(
                format!("surfaces[{i}].sections"),
                format!("{n} sections; a surface has 1..={MAX_SECTIONS} (hot-wire cuts per half)"),
            ));
        }
    }
    Ok(())
}

/// The lifting line's element counts for these surfaces: every per-semispan count (the
/// default and each surface's override) in 1..=[`MAX_ELEMENTS_PER_SEMISPAN`], and all elements
/// together at most [`MAX_TOTAL_ELEMENTS`]. Every entry point that builds a lifting line for a
/// design (derivation, design steps, optimizer) calls it first.
pub fn check_elements(surfaces: &[Surface], options: &LiftingLineOptions) -> Result<()> {
    let per = |n: usize| -> Result<()> {
        if n == 0 || n > MAX_ELEMENTS_PER_SEMISPAN {
            return Err(Error::out_of_range(
                Parameter::Elements,
                n,
                format!(
                    "must be 1..={MAX_ELEMENTS_PER_SEMISPAN} lifting-line elements per semispan (the default {DEFAULT_ELEMENTS} is grid-converged to 0.5%; the dense solve grows as the cube of the count)"
                ),
            ));
        }
        Ok(())
    };
    per(options.elements_per_semispan)?;
    let mut total = 0usize;
    for (i, s) in surfaces.iter().enumerate() {
        let k = options.semispan_elements(i, s);
        if k > MAX_ELEMENTS_PER_SEMISPAN {
            // A fin's share is above 1: name the surface, not only the count asked for.
            return Err(Error::out_of_range(
                Parameter::Elements,
                options.elements_per_semispan,
                format!(
                    "gives {k} elements per half of `{}` (a fin gets {} of the count); 1..={MAX_ELEMENTS_PER_SEMISPAN} per half of any surface",
                    s.name, options.fin_share
                ),
            ));
        }
        per(k)?;
        total = total.saturating_add(options.surface_element_total(i, s));
    }
    if total > MAX_TOTAL_ELEMENTS {
        // The swept floor's share, named so that a user knows lowering the count only lowers
        // the rest.
        let unfloored = LiftingLineOptions {
            swept_element_width: 0.0,
            ..options.clone()
        };
        let rest: usize = surfaces
            .iter()
            .enumerate()
            .map(|(i, s)| unfloored.surface_element_total(i, s))
            .fold(0, usize::saturating_add);
        let floor = if total > rest {
            format!(
                ", {} of them from the main wing's swept sections (each element at most {} of their chord wide, whatever the count)",
                total - rest,
                options.swept_element_width
            )
        } else {
            String::new()
        };
        return Err(Error::out_of_range(
            Parameter::Elements,
            options.elements_per_semispan,
            format!(
                "gives {total} lifting-line elements on {} surfaces{floor}; at most {MAX_TOTAL_ELEMENTS} in all (the solve is dense: time grows as the cube, memory as the square of the total)",
                surfaces.len()
            ),
        ));
    }
    Ok(())
}
