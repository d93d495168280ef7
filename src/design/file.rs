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

use serde::Deserialize;

use crate::design::geometry::{Airfoil, Section, Side, Surface};
use crate::design::mass::{Ballast, Tube};
use crate::error::{Error, Result};

/// The handout's density at the 5,000 ft launch site [slug/ft^3] (Section I.D.3).
pub const HANDOUT_DENSITY: f64 = 0.0020482;
/// The handout's dynamic viscosity there [slug/(ft s)] (Section I.D.3).
pub const HANDOUT_VISCOSITY: f64 = 3.6366e-7;
/// Logan, Utah field elevation of the course file [ft].
pub const LOGAN_GROUND_ALTITUDE: f64 = 4711.0;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesign {
    name: String,
    surfaces: Vec<RawSurface>,
    tube: RawTube,
    ballast: RawBallast,
    design: RawDesignPoint,
    #[serde(rename = "density[slugs/ft^3]", default)]
    density: Option<f64>,
    #[serde(rename = "viscosity[slugs/ft/s]", default)]
    viscosity: Option<f64>,
    #[serde(rename = "ground_altitude[ft]", default)]
    ground_altitude: Option<f64>,
    #[serde(rename = "launch_kinetic_energy[ft-lbf]", default)]
    launch_energy: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurface {
    name: String,
    #[serde(default)]
    main: bool,
    side: RawSide,
    #[serde(rename = "root_quarter_chord[ft]")]
    root_quarter_chord: [f64; 3],
    #[serde(rename = "mounting_angle[deg]", default)]
    mounting_angle: f64,
    sections: Vec<RawSection>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawSide {
    Both,
    /// One side; with 90 deg dihedral, a fin pointing up.
    One,
}

#[derive(Deserialize)]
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTube {
    #[serde(rename = "length[ft]")]
    length: f64,
    #[serde(rename = "aft_end_x[ft]")]
    aft_end_x: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBallast {
    #[serde(rename = "outer_diameter[ft]")]
    outer_diameter: f64,
    #[serde(rename = "thickness[ft]")]
    thickness: f64,
    #[serde(rename = "aft_face_x[ft]")]
    aft_face_x: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesignPoint {
    #[serde(rename = "airspeed[ft/s]", default)]
    airspeed: Option<f64>,
    #[serde(rename = "CL", default)]
    cl: Option<f64>,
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

/// Whether a JSON text is a design file (it has a top-level `surfaces` list) rather than a
/// course file.
pub fn is_design(text: &str) -> bool {
    // The first JSON value decides, so that trailing data is reported by the design reader.
    serde_json::Deserializer::from_str(text.trim_start_matches('\u{feff}'))
        .into_iter::<serde_json::Value>()
        .next()
        .and_then(|v| v.ok())
        .is_some_and(|v| v.get("surfaces").is_some_and(|s| s.is_array()))
}

/// Parse a design file's text; `file` names it in errors.
pub fn parse_design(text: &str, file: &Path) -> Result<Design> {
    let field = |path: String, reason: String| Error::Field {
        file: file.to_path_buf(),
        path,
        reason,
    };
    let mut de = serde_json::Deserializer::from_str(text.trim_start_matches('\u{feff}'));
    let raw: RawDesign = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| field(e.path().to_string(), e.into_inner().to_string()))?;
    de.end()
        .map_err(|e| field(".".into(), format!("trailing data after the design: {e}")))?;
    let positive = |path: String, x: f64| -> Result<f64> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(field(path, format!("must be positive, got {x}")))
        }
    };
    let finite = |path: String, x: f64| -> Result<f64> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(field(path, format!("must be finite, got {x}")))
        }
    };
    if raw.surfaces.is_empty() {
        return Err(field(
            "surfaces".into(),
            "at least one surface is needed".into(),
        ));
    }
    let mut surfaces = Vec::new();
    for (i, s) in raw.surfaces.iter().enumerate() {
        let at = |k: &str| format!("surfaces[{i}].{k}");
        if s.sections.is_empty() {
            return Err(field(
                at("sections"),
                "at least one section is needed".into(),
            ));
        }
        for (k, x) in s.root_quarter_chord.iter().enumerate() {
            finite(format!("surfaces[{i}].root_quarter_chord[ft][{k}]"), *x)?;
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
                    return Err(field(
                        at("airfoil"),
                        format!(
                            "`{}` is not allowed: the rules allow NACA 2412 and NACA 0012 only",
                            sec.airfoil
                        ),
                    ))
                }
            };
            let sweep = finite(at("sweep[deg]"), sec.sweep)?;
            if sweep.abs() >= 80.0 {
                return Err(field(
                    at("sweep[deg]"),
                    format!("must be within +-80 deg, got {sweep}"),
                ));
            }
            sections.push(Section {
                span: positive(at("span[ft]"), sec.span)?,
                root_chord: positive(at("root_chord[ft]"), sec.root_chord)?,
                tip_chord: positive(at("tip_chord[ft]"), sec.tip_chord)?,
                sweep: sweep.to_radians(),
                dihedral: finite(at("dihedral[deg]"), sec.dihedral)?.to_radians(),
                root_twist: finite(at("root_twist[deg]"), sec.root_twist)?.to_radians(),
                tip_twist: finite(at("tip_twist[deg]"), sec.tip_twist)?.to_radians(),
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
            mounting_angle: finite(at("mounting_angle[deg]"), s.mounting_angle)?.to_radians(),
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
        return Err(field(
            "surfaces".into(),
            format!(
                "exactly one surface must be `\"main\": true` (the main wing), found {}",
                mains.len()
            ),
        ));
    }
    if surfaces[mains[0]].side != Side::Both {
        return Err(field(
            format!("surfaces[{}].side", mains[0]),
            "the main wing must have both sides".into(),
        ));
    }
    let design_point = match (raw.design.airspeed, raw.design.cl) {
        (Some(v), None) => DesignPoint::Airspeed(positive("design.airspeed[ft/s]".into(), v)?),
        (None, Some(cl)) => DesignPoint::LiftCoefficient(positive("design.CL".into(), cl)?),
        _ => {
            return Err(field(
                "design".into(),
                "give exactly one of `airspeed[ft/s]` and `CL`".into(),
            ))
        }
    };
    let bore = crate::design::mass::BALLAST_INNER_DIAMETER;
    if !(raw.ballast.outer_diameter > bore) {
        return Err(field(
            "ballast.outer_diameter[ft]".into(),
            format!(
                "{} ft is not larger than the washer's 3/4 in ({bore:.5} ft) bore",
                raw.ballast.outer_diameter
            ),
        ));
    }
    Ok(Design {
        name: raw.name,
        file: file.to_path_buf(),
        surfaces,
        tube: Tube {
            length: positive("tube.length[ft]".into(), raw.tube.length)?,
            aft_end_x: finite("tube.aft_end_x[ft]".into(), raw.tube.aft_end_x)?,
        },
        ballast: Ballast {
            outer_diameter: positive(
                "ballast.outer_diameter[ft]".into(),
                raw.ballast.outer_diameter,
            )?,
            thickness: positive("ballast.thickness[ft]".into(), raw.ballast.thickness)?,
            aft_face_x: finite("ballast.aft_face_x[ft]".into(), raw.ballast.aft_face_x)?,
        },
        design_point,
        density: match raw.density {
            Some(r) => positive("density[slugs/ft^3]".into(), r)?,
            None => HANDOUT_DENSITY,
        },
        viscosity: match raw.viscosity {
            Some(m) => positive("viscosity[slugs/ft/s]".into(), m)?,
            None => HANDOUT_VISCOSITY,
        },
        ground_altitude: match raw.ground_altitude {
            Some(h) => finite("ground_altitude[ft]".into(), h)?,
            None => LOGAN_GROUND_ALTITUDE,
        },
        launch_energy: raw.launch_energy,
    })
}
