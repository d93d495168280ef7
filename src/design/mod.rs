//! Design: from geometry and materials to the course JSON. The design file, mass properties
//! by the closed forms of Moulton & Hunsaker, the competition's geometric rules, and the
//! aerodynamic derivatives by the numerical lifting line of [`crate::aero`]. Depends on
//! [`crate::aero`] and [`crate::model`] only: what it produces is a [`crate::Glider`] like any read from a file.

pub(crate) mod derive;
pub mod domains;
pub(crate) mod file;
pub use crate::aero::geometry;
pub use crate::aero::lifting_line;
pub mod machupx;
pub mod mass;
pub(crate) mod rules;
pub mod spread;
pub(crate) mod steps;

pub use derive::{
    cylinder_drag, derive, derive_with, mass_properties, to_glider, DerivativeSet, DesignReport,
    PartReport,
};
pub use domains::check_elements;
pub use file::{is_design, load_design, parse_design, Design, DesignPoint};
pub use geometry::{Airfoil, AirfoilData, Section, Side, Surface};
pub use lifting_line::{
    FlightCondition, Ground, LiftingLine, LiftingLineError, LiftingLineOptions, Reference,
    SectionModel, WakeModel,
};
pub use machupx::{
    design_from_machupx, export_machupx, is_machupx_airplane, machupx_airplane, machupx_scene,
};
pub use mass::{aircraft_mass_properties, AircraftMass, Ballast, MassError, Materials, Part, Tube};
pub use rules::{
    check_rules, planform_area, structural_checks, surface_overlaps, DesignRule, RuleId,
    StructuralCheck, FOAM_SHEET_AREA, MAX_TUBE_LENGTH,
};
pub use steps::{
    bracketed_root, check_targets, design_json, design_steps, tail_indices, StepResult,
    StepTargets, StepsReport,
};

/// Read a glider from a course file or a design file (converted in memory).
pub fn load_any(path: &std::path::Path) -> crate::Result<crate::Glider> {
    let text = crate::model::read_input(path)?;
    if is_machupx_airplane(&text) {
        to_glider(&design_from_machupx(&text, path)?)
    } else if is_design(&text) {
        to_glider(&parse_design(&text, path)?)
    } else {
        crate::model::parse(&text, path)
    }
}

/// Read a design file, or a MachUpX airplane file written by [`export_machupx`] (or of the
/// same subset, with its `glidersim` block).
pub fn load_design_any(path: &std::path::Path) -> crate::Result<Design> {
    let text = crate::model::read_input(path)?;
    if is_machupx_airplane(&text) {
        design_from_machupx(&text, path)
    } else {
        parse_design(&text, path)
    }
}
