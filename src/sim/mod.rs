//! Flying the model: rigid-body equations of motion, integrators with exact ground contact,
//! the competition launch, flights and their summaries, trims and fixed-rate samples.
//! Depends on [`crate::model`].

pub(crate) mod dop853;
pub(crate) mod dynamics;
pub(crate) mod flight;
pub(crate) mod integration;
pub(crate) mod launch;
pub(crate) mod sampling;
pub(crate) mod trim;

pub use dynamics::{
    body_to_earth, idx, initial_state, quaternion_to_euler, unit_quaternion, Evaluation, RigidBody,
    State,
};
pub use flight::{
    competition_flight, fly, fly_in_wind, launch_probe, rigid_body, time_limit, DensityChoice,
    Flight, FlightOptions, FlightSummary, GroundContact, LaunchProbe, Note, NoteKind,
    DEFAULT_TIME_LIMIT, DEFAULT_TOLERANCE, SCORED_TIME_CAP,
};
pub use integration::{
    integrate, Event, IntegrationStats, Method, Never, Solution, Termination, Trajectory,
    DEFAULT_RK4_STEP,
};
pub use launch::{
    competition_start, launch_airspeed, launch_state, resolve_energy, EnergySource, LaunchEnergy,
};
pub use sampling::{events, sample, EventKind, FlightEvent, Sample, DEFAULT_LOG_RATE};
pub use trim::{trim, Trim, TrimKind};

// Helpers of the layers above, not part of the public API.
pub(crate) use launch::file_start;
// The rule constants live in `model`; these names keep the simulator's own paths short.
pub(crate) use launch::{MAX_LAUNCH_ENERGY, PLATFORM_HEIGHT};
