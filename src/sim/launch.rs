//! The competition launch (handout Section I.C) and the launch-energy rule.

use crate::error::{Error, Parameter, Result};
use crate::model::aircraft::{Glider, InitialState};

pub use crate::model::{MAX_LAUNCH_ENERGY, PLATFORM_HEIGHT};

/// Where the launch energy came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EnergySource {
    /// Given by the caller (a flag, an argument). Serialized as before the rename, so JSON
    /// results keep their spelling.
    #[serde(rename = "command_line")]
    Given,
    /// `aircraft.launch_kinetic_energy[ft-lbf]` in the file.
    File,
    /// Neither was given: the rule maximum.
    RuleMaximum,
}

/// A launch energy that obeys the rule, with its source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchEnergy {
    /// Kinetic energy E [ft lbf].
    pub energy: f64,
    pub source: EnergySource,
}

impl From<f64> for LaunchEnergy {
    /// An energy given by the caller ([`EnergySource::Given`]).
    fn from(energy: f64) -> Self {
        LaunchEnergy {
            energy,
            source: EnergySource::Given,
        }
    }
}

/// Choose the launch energy: the given one, else the file's, else the rule maximum;
/// refuse one that is not positive or above the 20 ft-lbf rule limit.
pub fn resolve_energy(given: Option<f64>, glider: &Glider) -> Result<LaunchEnergy> {
    let (energy, source) = match (given, glider.launch_energy) {
        (Some(e), _) => (e, EnergySource::Given),
        (None, Some(e)) => (e, EnergySource::File),
        (None, None) => (MAX_LAUNCH_ENERGY, EnergySource::RuleMaximum),
    };
    check_energy(energy).map_err(|reason| match source {
        EnergySource::File => Error::Field {
            file: glider.file.clone(),
            path: "aircraft.launch_kinetic_energy[ft-lbf]".into(),
            reason,
        },
        _ => Error::out_of_range(Parameter::LaunchEnergy, energy, reason),
    })?;
    Ok(LaunchEnergy { energy, source })
}

/// [`check_energy`] as the error a flight or run with a given energy returns: out of range,
/// naming the launch energy.
pub fn check_given_energy(energy: f64) -> Result<()> {
    check_energy(energy)
        .map_err(|reason| Error::out_of_range(Parameter::LaunchEnergy, energy, reason))
}

/// The rule check on a launch energy.
pub fn check_energy(energy: f64) -> std::result::Result<(), String> {
    if !energy.is_finite() || energy <= 0.0 {
        Err(format!(
            "launch energy must be positive, got {energy} ft-lbf"
        ))
    } else if energy > MAX_LAUNCH_ENERGY {
        Err(format!(
            "launch energy {energy} ft-lbf exceeds the rule limit of {MAX_LAUNCH_ENERGY} ft-lbf"
        ))
    } else {
        Ok(())
    }
}

/// Launch airspeed from the kinetic energy, handout Eq. 2: V = sqrt(2 E g / W) [ft/s].
pub fn launch_airspeed(energy: f64, weight: f64, gravity: f64) -> f64 {
    (2.0 * energy * gravity / weight).sqrt()
}

/// The competition start: 50 ft above the ground, 0 deg angle of attack, 0 deg elevation,
/// wings level, heading 0, no rotation.
pub fn competition_start(glider: &Glider, airspeed: f64) -> InitialState {
    InitialState::symmetric(
        airspeed,
        glider.simulation.ground_altitude + PLATFORM_HEIGHT,
        0.0,
        0.0,
    )
}

/// The competition start for a launch kinetic energy E [ft lbf]: [`competition_start`] at
/// the airspeed of Eq. 2.
pub fn launch_state(glider: &Glider, energy: f64, gravity: f64) -> InitialState {
    competition_start(glider, launch_airspeed(energy, glider.mass.weight, gravity))
}

/// The file's own `initial` block.
pub fn file_start(glider: &Glider) -> Result<InitialState> {
    glider.initial.clone().ok_or_else(|| Error::Field {
        file: glider.file.clone(),
        path: "initial".into(),
        reason: "missing: a free flight from the file's initial state needs the `initial` block"
            .into(),
    })
}
