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
    body_state, body_to_earth, euler_to_quaternion, idx, initial_state, normalize_quaternion,
    quaternion_to_euler, unit_quaternion, Evaluation, RigidBody, State,
};
pub use flight::{
    atmosphere_for, competition_flight, describe_method, fly, fly_in_wind, rigid_body, time_limit,
    DensityChoice, Flight, FlightOptions, FlightSummary, GroundContact, Note, NoteKind,
    DEFAULT_TIME_LIMIT, DEFAULT_TOLERANCE, SCORED_TIME_CAP,
};
pub use integration::{
    integrate, integrate_with_breaks, state_at, Event, Method, Never, Solution, Stats, Termination,
    Trajectory, DEFAULT_RK4_STEP,
};
pub use launch::{
    check_energy, competition_start, file_start, launch_airspeed, launch_state, resolve_energy,
    EnergySource, LaunchEnergy, MAX_LAUNCH_ENERGY, PLATFORM_HEIGHT,
};
pub use sampling::{
    events, sample, sample_times, EventKind, FlightEvent, Sample, DEFAULT_LOG_RATE,
};
pub use trim::{trim, Trim, TrimKind};
