//! The glider and the air it flies in: the course JSON file, the aircraft it describes, the
//! aerodynamic model of handout Eqs. 11-17, the atmosphere and wind fields. Depends on nothing
//! but [`crate::error`].

pub(crate) mod aerodynamics;
pub(crate) mod aircraft;
pub(crate) mod atmosphere;
pub mod course_file;
pub(crate) mod ground_effect;
pub mod ground_effect_universal;
pub(crate) mod input;
pub(crate) mod steady;
pub(crate) mod wind;

pub use aerodynamics::{
    flat_plate, force_coefficients, AeroModel, AeroSwitches, Coefficients, DragCoefficients, Flow,
    FlowDirection, GroundEffect, GroundEffectModel, LiftCoefficients, Loads, PitchCoefficients,
    RollCoefficients, SideCoefficients, Stall, YawCoefficients, GROUND_EFFECT_SOURCE,
    LIFTING_LINE_GROUND_EFFECT_SOURCE,
};
pub use aircraft::{Glider, GliderSource, InitialState, MassProperties, SimulationSettings};
pub use atmosphere::{standard, standard_density, AirState, Atmosphere, HANDOUT_DENSITY_5000FT};
pub use course_file::CourseFile;
pub use ground_effect::{node_ratios, GroundEffectTable, NodeRatios, TABLE_ELEMENTS};
pub use input::{from_course, load, parse, read_input, MAX_INPUT_BYTES};
pub use steady::steady_airspeed;
pub use wind::{GustEvent, GustField, LinearShear, SplitMix64, SteadyWind, Wind};

/// Launch platform height above the ground [ft] (handout Section I.C).
pub const PLATFORM_HEIGHT: f64 = 50.0;
/// Rule maximum of the launch kinetic energy [ft lbf] (I.C).
pub const MAX_LAUNCH_ENERGY: f64 = 20.0;

/// Standard gravity used by the course handout (Eq. 2) [ft/s^2].
pub const G_STANDARD: f64 = 32.174;
