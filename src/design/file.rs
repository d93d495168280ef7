//! The design file: a glider as geometry and materials (JSON, units in brackets in the keys),
//! read as strictly as the course file: unknown keys are refused, errors name the file, the
//! JSON path of the field and the reason.
//!
//! ```json
//! { "name": "baseline",
//!   "surfaces": [ { "name": "main wing", "main": true, "side": "both",
//!       "root_quarter_chord[ft]": [0, 0, 0], "mounting_angle[deg]": 4.86,
//!       "sections": [ { "span[ft]": 4.5, "root_chord[ft]": 0.75, "tip_chord[ft]": 0.75,
//!           "sweep[deg]": 0, "dihedral[deg]": 10.25, "root_twist[deg]": 0,
//!           "tip_twist[deg]": 0, "airfoil": "NACA 2412" } ] } ],
//!   "tube": { "length[ft]": 6, "aft_end_x[ft]": -3.3481 },
//!   "ballast": { "outer_diameter[ft]": 0.125, "thickness[ft]": 0.0416667, "aft_face_x[ft]": 0.699 },
//!   "design": { "airspeed[ft/s]": 15.948 } }
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::design::domains::*;
use crate::design::geometry::{Airfoil, Section, Side, Surface};
use crate::design::mass::{Ballast, Tube};
use crate::error::{Error, Result};
use crate::model::atmosphere::{
    MAX_AIR_DENSITY, MAX_AIR_VISCOSITY, MAX_GROUND_ALTITUDE, MIN_AIR_DENSITY, MIN_AIR_VISCOSITY,
    MIN_GROUND_ALTITUDE,
};
use crate::model::MAX_LAUNCH_ENERGY;

/// The handout's density at the 5,000 ft launch site [slug/ft^3] (Section I.D.3).
pub const HANDOUT_DENSITY: f64 = 0.0020482;
/// The handout's dynamic viscosity there [slug/(ft s)] (Section I.D.3).
pub const HANDOUT_VISCOSITY: f64 = 3.6366e-7;
/// Logan, Utah field elevation of the course file [ft].
pub const LOGAN_GROUND_ALTITUDE: f64 = 4711.0;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesign {
    name: String,
    surfaces: Vec<RawSurface>,
    tube: RawTube,
    ballast: RawBallast,
    design: RawDesignPoint,
    #[serde(
        rename = "density[slugs/ft^3]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    density: Option<f64>,
    #[serde(
        rename = "viscosity[slugs/ft/s]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    viscosity: Option<f64>,
    #[serde(
        rename = "ground_altitude[ft]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    ground_altitude: Option<f64>,
    #[serde(
        rename = "launch_kinetic_energy[ft-lbf]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    launch_energy: Option<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurface {
    name: String,
    #[serde(default, skip_serializing_if = "is_false")]
    main: bool,
    side: RawSide,
    #[serde(rename = "root_quarter_chord[ft]")]
    root_quarter_chord: [f64; 3],
    #[serde(rename = "mounting_angle[deg]", default)]
    mounting_angle: f64,
    sections: Vec<RawSection>,
}

#[derive(Serialize, Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawSide {
    Both,
    /// One side; with 90 deg dihedral, a fin pointing up.
    One,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSection {
    #[serde(rename = "span[ft]")]
    span: f64,
    #[serde(rename = "root_chord[ft]")]
    root_chord: f64,
    #[serde(rename = "tip_chord[ft]")]
    tip_chord: f64,
    #[serde(rename = "sweep[deg]", default)]
    sweep: f64,
    #[serde(rename = "dihedral[deg]", default)]
    dihedral: f64,
    #[serde(rename = "root_twist[deg]", default)]
    root_twist: f64,
    #[serde(rename = "tip_twist[deg]", default)]
    tip_twist: f64,
    airfoil: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTube {
    #[serde(rename = "length[ft]")]
    length: f64,
    #[serde(rename = "aft_end_x[ft]")]
    aft_end_x: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBallast {
    #[serde(rename = "outer_diameter[ft]")]
    outer_diameter: f64,
    #[serde(rename = "thickness[ft]")]
    thickness: f64,
    #[serde(rename = "aft_face_x[ft]")]
    aft_face_x: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesignPoint {
    #[serde(
        rename = "airspeed[ft/s]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    airspeed: Option<f64>,
    #[serde(rename = "CL", default, skip_serializing_if = "Option::is_none")]
    cl: Option<f64>,
}

fn is_false(b: &bool) -> bool {
    !*b
}

/// The design point: the state the derivatives are taken about (alpha = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesignPoint {
    /// Airspeed [ft/s].
    Airspeed(f64),
    /// Lift coefficient; the airspeed follows from lift = weight.
    LiftCoefficient(f64),
}

/// A glider design, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub name: String,
    /// The file it came from (for messages).
    pub file: PathBuf,
    pub surfaces: Vec<Surface>,
    pub tube: Tube,
    pub ballast: Ballast,
    pub design_point: DesignPoint,
    /// Air density of the analysis [slug/ft^3].
    pub density: f64,
    /// Dynamic viscosity for the cylinder drag [slug/(ft s)].
    pub viscosity: f64,
    /// Ground altitude of the flight [ft].
    pub ground_altitude: f64,
    /// Launch kinetic energy [ft-lbf], if the design chooses one.
    pub launch_energy: Option<f64>,
}

/// Read a design file.
pub fn load_design(path: &Path) -> Result<Design> {
    parse_design(&crate::model::read_input(path)?, path)
}

/// Parse a design file's text; `file` names it in errors.
pub fn parse_design(text: &str, file: &Path) -> Result<Design> {
    let mut de = serde_json::Deserializer::from_str(text.trim_start_matches('\u{feff}'));
    let raw: RawDesign = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| field_error(file, e.path().to_string(), e.into_inner().to_string()))?;
    de.end().map_err(|e| {
        field_error(
            file,
            ".".into(),
            format!("trailing data after the design: {e}"),
        )
    })?;
    validate(raw, file)
}

/// A design file's layout already parsed into a JSON value (a converted MachUpX airplane):
/// the same checks as [`parse_design`]; `file` names it in errors.
pub fn design_from_value(value: Value, file: &Path) -> Result<Design> {
    let raw: RawDesign = serde_path_to_error::deserialize(value)
        .map_err(|e| field_error(file, e.path().to_string(), e.into_inner().to_string()))?;
    validate(raw, file)
}

/// A design as a design file (the layout [`parse_design`] reads; angles in degrees), keys
/// sorted.
pub fn design_json(d: &Design) -> Value {
    serde_json::to_value(raw_of(d)).expect("a design file is plain data")
}

fn field_error(file: &Path, path: String, reason: String) -> Error {
    Error::Field {
        file: file.to_path_buf(),
        path,
        reason,
    }
}

/// The file layout of a validated design (the inverse of [`validate`]).
fn raw_of(d: &Design) -> RawDesign {
    let section = |x: &Section| RawSection {
        span: x.span,
        root_chord: x.root_chord,
        tip_chord: x.tip_chord,
        sweep: x.sweep.to_degrees(),
        dihedral: x.dihedral.to_degrees(),
        root_twist: x.root_twist.to_degrees(),
        tip_twist: x.tip_twist.to_degrees(),
        airfoil: match x.airfoil {
            Airfoil::Naca2412 => "NACA 2412",
            Airfoil::Naca0012 => "NACA 0012",
        }
        .into(),
    };
    let surface = |s: &Surface| RawSurface {
        name: s.name.clone(),
        main: s.is_main,
        side: match s.side {
            Side::Both => RawSide::Both,
            Side::Right => RawSide::One,
        },
        root_quarter_chord: s.root_quarter_chord,
        mounting_angle: s.mounting_angle.to_degrees(),
        sections: s.sections.iter().map(section).collect(),
    };
    let (airspeed, cl) = match d.design_point {
        DesignPoint::Airspeed(a) => (Some(a), None),
        DesignPoint::LiftCoefficient(c) => (None, Some(c)),
    };
    RawDesign {
        name: d.name.clone(),
        surfaces: d.surfaces.iter().map(surface).collect(),
        tube: RawTube {
            length: d.tube.length,
            aft_end_x: d.tube.aft_end_x,
        },
        ballast: RawBallast {
            outer_diameter: d.ballast.outer_diameter,
            thickness: d.ballast.thickness,
            aft_face_x: d.ballast.aft_face_x,
        },
        design: RawDesignPoint { airspeed, cl },
        density: Some(d.density),
        viscosity: Some(d.viscosity),
        ground_altitude: Some(d.ground_altitude),
        launch_energy: d.launch_energy,
    }
}

/// Check a parsed design file against the domains of [`crate::design::domains`].
fn validate(raw: RawDesign, file: &Path) -> Result<Design> {
    let f = Fields { file };
    check_counts(
        &f,
        raw.surfaces.len(),
        &raw.surfaces
            .iter()
            .map(|s| s.sections.len())
            .collect::<Vec<_>>(),
    )?;
    let twist_why = "the airfoils stall at 12-16 deg; past 30 deg the handout's linear section properties do not hold";
    let mut surfaces = Vec::new();
    for (i, s) in raw.surfaces.iter().enumerate() {
        let at = |k: &str| format!("surfaces[{i}].{k}");
        for (k, x) in s.root_quarter_chord.iter().enumerate() {
            f.position(&format!("surfaces[{i}].root_quarter_chord[ft][{k}]"), *x)?;
        }
        let mut sections = Vec::new();
        for (j, sec) in s.sections.iter().enumerate() {
            let at = |k: &str| format!("surfaces[{i}].sections[{j}].{k}");
            let airfoil = match sec
                .airfoil
                .to_ascii_uppercase()
                .replace([' ', '-'], "")
                .as_str()
            {
                "NACA2412" => Airfoil::Naca2412,
                "NACA0012" => Airfoil::Naca0012,
                _ => {
                    return Err(f.error(
                        at("airfoil"),
                        format!(
                            "`{}` is not allowed: the rules allow NACA 2412 and NACA 0012 only",
                            sec.airfoil
                        ),
                    ))
                }
            };
            sections.push(Section {
                span: f.length(&at("span[ft]"), sec.span)?,
                root_chord: f.length(&at("root_chord[ft]"), sec.root_chord)?,
                tip_chord: f.length(&at("tip_chord[ft]"), sec.tip_chord)?,
                sweep: f
                    .angle(
                        &at("sweep[deg]"),
                        sec.sweep,
                        MAX_SWEEP_DEG,
                        "towards 90 deg the span turns into the flow and the lifting line degenerates",
                    )?
                    .to_radians(),
                dihedral: f
                    .angle(
                        &at("dihedral[deg]"),
                        sec.dihedral,
                        MAX_DIHEDRAL_DEG,
                        "90 deg is a fin standing straight up; beyond it the section folds back over the other half",
                    )?
                    .to_radians(),
                root_twist: f
                    .angle(&at("root_twist[deg]"), sec.root_twist, MAX_TWIST_DEG, twist_why)?
                    .to_radians(),
                tip_twist: f
                    .angle(&at("tip_twist[deg]"), sec.tip_twist, MAX_TWIST_DEG, twist_why)?
                    .to_radians(),
                airfoil,
            });
        }
        surfaces.push(Surface {
            name: s.name.clone(),
            side: match s.side {
                RawSide::Both => Side::Both,
                RawSide::One => Side::Right,
            },
            root_quarter_chord: s.root_quarter_chord,
            mounting_angle: f
                .angle(
                    &at("mounting_angle[deg]"),
                    s.mounting_angle,
                    MAX_TWIST_DEG,
                    twist_why,
                )?
                .to_radians(),
            sections,
            is_main: s.main,
        });
    }
    let mains: Vec<usize> = surfaces
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_main)
        .map(|(i, _)| i)
        .collect();
    if mains.len() != 1 {
        return Err(f.error(
            "surfaces",
            format!(
                "exactly one surface must be `\"main\": true` (the main wing), found {}",
                mains.len()
            ),
        ));
    }
    if surfaces[mains[0]].side != Side::Both {
        return Err(f.error(
            format!("surfaces[{}].side", mains[0]),
            "the main wing must have both sides",
        ));
    }
    let speed_why = "from walking pace to Mach 0.27 (the model is incompressible)";
    let design_point = match (raw.design.airspeed, raw.design.cl) {
        (Some(v), None) => DesignPoint::Airspeed(f.within(
            "design.airspeed[ft/s]",
            v,
            MIN_DESIGN_AIRSPEED,
            MAX_DESIGN_AIRSPEED,
            "ft/s",
            speed_why,
        )?),
        (None, Some(cl)) => DesignPoint::LiftCoefficient(f.above(
            "design.CL",
            cl,
            0.0,
            MAX_DESIGN_CL,
            "",
            "lift must hold the weight at a positive airspeed, below the airfoils' stall",
        )?),
        _ => return Err(f.error("design", "give exactly one of `airspeed[ft/s]` and `CL`")),
    };
    let bore = crate::design::mass::BALLAST_INNER_DIAMETER;
    let tube = Tube {
        length: f.within(
            "tube.length[ft]",
            raw.tube.length,
            MIN_LENGTH,
            MAX_TUBE_DOMAIN,
            "ft",
            "the kit's tube is 6 ft (longer breaks the rule, reported with its margin; beyond 12 ft it is not the kit's)",
        )?,
        aft_end_x: f.position("tube.aft_end_x[ft]", raw.tube.aft_end_x)?,
    };
    let ballast = Ballast {
        outer_diameter: f.above(
            "ballast.outer_diameter[ft]",
            raw.ballast.outer_diameter,
            bore,
            MAX_BALLAST_DIAMETER,
            "ft",
            "the washer sits on the tube (its 3/4 in bore), and a 12 in tungsten washer already weighs about 10 lbf",
        )?,
        thickness: f.within(
            "ballast.thickness[ft]",
            raw.ballast.thickness,
            MIN_BALLAST_THICKNESS,
            MAX_TUBE_DOMAIN,
            "ft",
            "a washer at least as thick as two sheets of paper and no longer than the tube it sits on",
        )?,
        aft_face_x: f.position("ballast.aft_face_x[ft]", raw.ballast.aft_face_x)?,
    };
    let density = match raw.density {
        Some(r) => f.within(
            "density[slugs/ft^3]",
            r,
            MIN_AIR_DENSITY,
            MAX_AIR_DENSITY,
            "slug/ft^3",
            "air a glider flies in: the standard atmosphere at 54,000 ft to twice its sea-level density",
        )?,
        None => HANDOUT_DENSITY,
    };
    let viscosity = match raw.viscosity {
        Some(m) => f.within(
            "viscosity[slugs/ft/s]",
            m,
            MIN_AIR_VISCOSITY,
            MAX_AIR_VISCOSITY,
            "slug/(ft s)",
            "Sutherland's law for air from 150 K to 400 K",
        )?,
        None => HANDOUT_VISCOSITY,
    };
    let ground_altitude = match raw.ground_altitude {
        Some(h) => f.within(
            "ground_altitude[ft]",
            h,
            MIN_GROUND_ALTITUDE,
            MAX_GROUND_ALTITUDE,
            "ft",
            "the ground on Earth, from below the Dead Sea to above Everest, with the launch and its climb inside the density table",
        )?,
        None => LOGAN_GROUND_ALTITUDE,
    };
    let launch_energy = match raw.launch_energy {
        Some(e) => Some(f.above(
            "launch_kinetic_energy[ft-lbf]",
            e,
            0.0,
            MAX_LAUNCH_ENERGY,
            "ft-lbf",
            "the rules allow a launch of at most 20 ft-lbf (I.C)",
        )?),
        None => None,
    };
    let d = Design {
        name: raw.name,
        file: file.to_path_buf(),
        surfaces,
        tube,
        ballast,
        design_point,
        density,
        viscosity,
        ground_altitude,
        launch_energy,
    };
    check_design_point(&f, &d)?;
    if let Some(&(i, j, c)) = crate::design::rules::surface_overlaps(&d.surfaces)
        .0
        .first()
    {
        return Err(f.error(
            format!("surfaces[{j}]"),
            format!(
                "`{}` overlaps `{}` (surfaces[{i}]) by {:.4} ft beyond their joint at the tube: each surface is a separate foam part joined to the tube (rules I.A-I.B)",
                d.surfaces[j].name, d.surfaces[i].name, -c
            ),
        ));
    }
    Ok(d)
}

/// The design point a `CL` gives: V = sqrt(2 W / (rho S CL)) must be a design airspeed.
fn check_design_point(f: &Fields, d: &Design) -> Result<()> {
    let DesignPoint::LiftCoefficient(cl) = d.design_point else {
        return Ok(());
    };
    // The mass and the reference area of a design inside the domains are finite; should they
    // fail anyway, the derivation reports it.
    let (Ok(mass), Ok(reference)) = (
        crate::design::mass::aircraft_mass_properties(
            &d.surfaces,
            &d.tube,
            &d.ballast,
            &crate::design::mass::Materials::default(),
        ),
        crate::aero::lifting_line::Reference::from_main_wing(&d.surfaces),
    ) else {
        return Ok(());
    };
    let weight = mass.total.weight(crate::model::G_STANDARD);
    let v = crate::model::steady_airspeed(weight, d.density, reference.area, cl);
    if v.is_finite() && (MIN_DESIGN_AIRSPEED..=MAX_DESIGN_AIRSPEED).contains(&v) {
        return Ok(());
    }
    Err(f.error(
        "design.CL",
        format!(
            "CL {cl} gives a design airspeed of {v} ft/s for {weight:.4} lbf on {:.4} ft^2 at {} slug/ft^3, outside the allowed {MIN_DESIGN_AIRSPEED}..={MAX_DESIGN_AIRSPEED} ft/s (from walking pace to Mach 0.27)",
            reference.area, d.density
        ),
    ))
}
