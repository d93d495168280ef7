//! The course file's layout (MachUp 6's export, as the course handout's derivative file), key
//! for key with units in brackets: the one definition that both reads a course file
//! ([`super::parse`]) and writes one (`design`'s derived glider). Optional keys are `Option`s
//! written only when present; missing coefficients read as zero (unknown keys inside a known
//! block are reported by the reader, see [`super::parse`]).

use serde::{Deserialize, Serialize};

/// A whole course file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CourseFile {
    /// Who wrote the file (MachUp's `tag` block; `design` names itself): carried, never read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tag: Option<serde_json::Value>,
    #[serde(default)]
    pub simulation: Simulation,
    pub aircraft: Aircraft,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<Analysis>,
    pub aerodynamics: Aerodynamics,
}

impl CourseFile {
    /// As a JSON value with its keys sorted (the order `design` has always written).
    pub fn to_value(&self) -> serde_json::Value {
        // Through `Value`, whose map is ordered by key; every field is a number, string,
        // bool or map, so this cannot fail.
        serde_json::to_value(self).expect("a course file is plain data")
    }

    /// Pretty-printed JSON text with a final newline, as the command layer writes files.
    pub fn to_json_text(&self) -> String {
        let mut s = serde_json::to_string_pretty(&self.to_value()).expect("plain data");
        s.push('\n');
        s
    }
}

/// `simulation`: integration settings and the ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Simulation {
    #[serde(
        rename = "time_step[sec]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub time_step: Option<f64>,
    #[serde(
        rename = "total_time[sec]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub total_time: Option<f64>,
    #[serde(default)]
    pub constant_density: bool,
    #[serde(
        rename = "ground_altitude[ft]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub ground_altitude: Option<f64>,
}

/// `aircraft`: reference geometry [ft, ft^2], weight [lbf] and inertia [slug ft^2].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aircraft {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(rename = "wing_area[ft^2]")]
    pub wing_area: f64,
    #[serde(rename = "wing_span[ft]")]
    pub wing_span: f64,
    #[serde(rename = "weight[lbf]")]
    pub weight: f64,
    #[serde(rename = "Ixx[slug-ft^2]", alias = "Ixx[slugs*ft^2]")]
    pub ixx: f64,
    #[serde(rename = "Iyy[slug-ft^2]", alias = "Iyy[slugs*ft^2]")]
    pub iyy: f64,
    #[serde(rename = "Izz[slug-ft^2]", alias = "Izz[slugs*ft^2]")]
    pub izz: f64,
    #[serde(rename = "Ixy[slug-ft^2]", alias = "Ixy[slugs*ft^2]", default)]
    pub ixy: f64,
    #[serde(rename = "Ixz[slug-ft^2]", alias = "Ixz[slugs*ft^2]", default)]
    pub ixz: f64,
    #[serde(rename = "Iyz[slug-ft^2]", alias = "Iyz[slugs*ft^2]", default)]
    pub iyz: f64,
    #[serde(rename = "hx[slug-ft^2/s]", alias = "hx[slugs*ft^2/s]", default)]
    pub hx: f64,
    #[serde(rename = "hy[slug-ft^2/s]", alias = "hy[slugs*ft^2/s]", default)]
    pub hy: f64,
    #[serde(rename = "hz[slug-ft^2/s]", alias = "hz[slugs*ft^2/s]", default)]
    pub hz: f64,
    #[serde(
        rename = "launch_kinetic_energy[ft-lbf]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub launch_kinetic_energy: Option<f64>,
}

/// `initial`: the launch state (airspeed [ft/s], altitude [ft], heading [deg]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Initial {
    #[serde(rename = "airspeed[ft/s]")]
    pub airspeed: f64,
    #[serde(rename = "altitude[ft]")]
    pub altitude: f64,
    #[serde(rename = "heading[deg]", default)]
    pub heading: f64,
    /// MachUp's `"type": "state"`: carried, never read.
    #[serde(rename = "type", default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    #[serde(default)]
    pub state: InitialAttitude,
}

/// `initial.state`: attitude [deg] and body rates [deg/s] at release.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct InitialAttitude {
    #[serde(rename = "elevation_angle[deg]", default)]
    pub elevation_angle: f64,
    #[serde(rename = "bank_angle[deg]", default)]
    pub bank_angle: f64,
    #[serde(rename = "alpha[deg]", default)]
    pub alpha: f64,
    #[serde(rename = "beta[deg]", default)]
    pub beta: f64,
    #[serde(rename = "p[deg/s]", default)]
    pub p: f64,
    #[serde(rename = "q[deg/s]", default)]
    pub q: f64,
    #[serde(rename = "r[deg/s]", default)]
    pub r: f64,
}

/// `analysis`: the density of the linear analysis [slug/ft^3].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Analysis {
    #[serde(
        rename = "density[slugs/ft^3]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub density: Option<f64>,
}

/// `aerodynamics`: the coefficients of handout Eqs. 11-17 (rates nondimensional, per radian).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aerodynamics {
    #[serde(default)]
    pub ground_effect: GroundEffectBlock,
    #[serde(rename = "gust_magnitude[ft/s]", default)]
    pub gust_magnitude: f64,
    #[serde(default)]
    pub stall: StallBlock,
    #[serde(rename = "CL")]
    pub cl: Lift,
    #[serde(rename = "CS", alias = "CY", default)]
    pub cs: Side,
    #[serde(rename = "CD")]
    pub cd: Drag,
    #[serde(rename = "Cl", default)]
    pub roll: Roll,
    #[serde(rename = "Cm")]
    pub cm: Pitch,
    #[serde(rename = "Cn", default)]
    pub cn: Yaw,
}

/// `aerodynamics.ground_effect`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct GroundEffectBlock {
    #[serde(default)]
    pub use_ground_effect: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taper_ratio: Option<f64>,
}

/// `aerodynamics.stall`: the blended flat-plate stall model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct StallBlock {
    #[serde(default)]
    pub use_stall_model: bool,
    #[serde(
        rename = "alpha_blend[deg]",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub alpha_blend: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blending_factor: Option<f64>,
}

/// `aerodynamics.CL`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lift {
    #[serde(rename = "0")]
    pub zero: f64,
    pub alpha: f64,
    #[serde(default)]
    pub alpha_hat: f64,
    #[serde(default)]
    pub qbar: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub de: Option<f64>,
}

/// `aerodynamics.CS` (also read as `CY`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Side {
    #[serde(default)]
    pub beta: f64,
    #[serde(default)]
    pub pbar: f64,
    #[serde(rename = "Lpbar", default)]
    pub lpbar: f64,
    #[serde(default)]
    pub rbar: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub da: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dr: Option<f64>,
}

/// `aerodynamics.CD`: CD = CD_L0 + CD_L CL + CD_L2 CL^2 + CD_S2 CS^2 + ...
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Drag {
    #[serde(rename = "L0")]
    pub l0: f64,
    #[serde(rename = "L", default)]
    pub l: f64,
    #[serde(rename = "L2", default)]
    pub l2: f64,
    #[serde(rename = "S2", default)]
    pub s2: f64,
    #[serde(default)]
    pub qbar: f64,
    #[serde(rename = "Lqbar", default)]
    pub lqbar: f64,
    #[serde(rename = "L2qbar", default)]
    pub l2qbar: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub de: Option<f64>,
    #[serde(rename = "Lde", default, skip_serializing_if = "Option::is_none")]
    pub lde: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub de2: Option<f64>,
}

/// `aerodynamics.Cl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Roll {
    #[serde(default)]
    pub beta: f64,
    #[serde(default)]
    pub pbar: f64,
    #[serde(default)]
    pub rbar: f64,
    #[serde(rename = "Lrbar", default)]
    pub lrbar: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub da: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dr: Option<f64>,
}

/// `aerodynamics.Cm`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pitch {
    #[serde(rename = "0", default)]
    pub zero: f64,
    pub alpha: f64,
    #[serde(default)]
    pub alpha_hat: f64,
    #[serde(default)]
    pub qbar: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub de: Option<f64>,
}

/// `aerodynamics.Cn`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Yaw {
    #[serde(default)]
    pub beta: f64,
    #[serde(default)]
    pub pbar: f64,
    #[serde(rename = "Lpbar", default)]
    pub lpbar: f64,
    #[serde(default)]
    pub rbar: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub da: Option<f64>,
    #[serde(rename = "Lda", default, skip_serializing_if = "Option::is_none")]
    pub lda: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dr: Option<f64>,
}
