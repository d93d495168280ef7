//! Design: from geometry and materials to the course JSON. The design file, mass properties
//! by the closed forms of Moulton & Hunsaker, the competition's geometric rules, and the
//! aerodynamic derivatives by the numerical lifting line of [`crate::aero`]. Depends on
//! [`crate::aero`] and [`crate::model`] only: what it produces is a [`crate::Glider`] like any read from a file.
//!
//! ```
//! use glidersim::design::{derive, load_design};
//!
//! // The course baseline as geometry and materials, its derivatives by the lifting line.
//! let design = load_design("scenarios/baseline-design.json".as_ref())?;
//! let report = derive(&design)?;
//! let x = &report.derivatives;
//! // A stable glider: Cm_alpha < 0, weathercock stable, dihedral effect negative.
//! assert!(x.cm_alpha < 0.0 && x.cn_beta > 0.0 && x.croll_beta < 0.0);
//! assert!(report.rules.iter().all(|r| r.passed), "the baseline qualifies");
//!
//! // Its course file flies like any file read from disk.
//! let glider = report.glider("baseline-design.json".as_ref())?;
//! let (_, summary) = glidersim::competition_flight(&glider, 8.0, &Default::default())?;
//! assert!(summary.range_ft > 1000.0);
//! # Ok::<(), glidersim::Error>(())
//! ```

pub mod balance;
pub(crate) mod course;
pub(crate) mod derive;
pub mod domains;
pub(crate) mod file;
pub(crate) mod input;
pub(crate) use crate::aero::geometry;
pub(crate) use crate::aero::lifting_line;
pub mod machupx;
pub mod mass;
pub(crate) mod rules;
pub mod spread;
pub(crate) mod steps;

pub use balance::{balance_for_margin, derive_balanced, margin_line, MarginLine};
pub use course::to_glider;
pub use derive::{
    cylinder_drag, derive, derive_with, mass_properties, DerivativeSet, DesignReport, PartReport,
};
pub use domains::check_elements;
pub use file::{design_from_value, design_json, load_design, parse_design, Design, DesignPoint};
pub use geometry::{Airfoil, AirfoilData, Section, Side, Surface};
pub use input::{file_kind, load_any, load_design_any, parse_input, FileKind, Input};
pub use lifting_line::{
    CoreKernel, FlightCondition, Ground, LiftingLine, LiftingLineError, LiftingLineOptions,
    Reference, SectionModel, WakeModel,
};
pub use machupx::{design_from_machupx, export_machupx, machupx_airplane, machupx_scene};
pub use mass::{aircraft_mass_properties, AircraftMass, Ballast, MassError, Materials, Part, Tube};
pub use rules::{
    check_rules, planform_area, structural_checks, surface_overlaps, DesignRule, RuleId,
    StructuralCheck, FOAM_SHEET_AREA, MAX_TUBE_LENGTH,
};
pub use steps::{
    bracketed_root, check_targets, design_steps, tail_indices, StepResult, StepTargets, StepsReport,
};
