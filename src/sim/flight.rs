//! Flying a glider from a start state to ground contact, and scoring the flight.

use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::model::aerodynamics::{AeroSwitches, GroundEffectModel};
use crate::model::aircraft::{Glider, InitialState};
use crate::model::atmosphere::{Atmosphere, HANDOUT_DENSITY_5000FT};
use crate::sim::dynamics::{body_to_earth, idx, initial_state, unit_quaternion, RigidBody, State};
use crate::sim::integration::{
    integrate_with_breaks, Event, IntegrationStats, Method, Solution, Termination,
};
use crate::sim::launch::{check_given_energy, launch_state, LaunchEnergy};

/// Default rtol and atol of the adaptive integrators: on the baseline competition flight
/// Dop853 at 1e-9 gives the range within 1e-8 ft of its 1e-12 solution.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Default time limit of a free flight when the file gives none [s].
pub const DEFAULT_TIME_LIMIT: f64 = 600.0;

/// Safety cap of a scored flight [s]: the competition scores range at ground contact, so a
/// scored flight runs to touchdown, and only a glider that never lands (a thermal, a
/// divergence) is stopped here.
pub const SCORED_TIME_CAP: f64 = 3600.0;

/// Density model requested for a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DensityChoice {
    /// Whatever the file's `simulation.constant_density` says.
    FromFile,
    /// The 1976 standard atmosphere.
    Standard,
    /// Constant: the file's analysis density, else the handout's 5,000 ft value.
    Constant,
    /// Constant at this density [slug/ft^3].
    Given(f64),
}

/// Options of one flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightOptions {
    pub method: Method,
    /// Gravity [ft/s^2].
    pub gravity: f64,
    pub density: DensityChoice,
    /// Apply the stall model when the file asks for it.
    pub stall: bool,
    /// Apply ground effect when the file asks for it.
    pub ground_effect: bool,
    /// The ground-effect model (default: the lifting line).
    pub ground_model: GroundEffectModel,
    /// Time limit [s]; `None` uses the file's `total_time[sec]` or [`DEFAULT_TIME_LIMIT`]
    /// for a free flight, [`SCORED_TIME_CAP`] for a scored one ([`FlightOptions::scored`]).
    pub time_limit: Option<f64>,
}

impl Default for FlightOptions {
    fn default() -> Self {
        FlightOptions {
            method: Method::Dop853 {
                rtol: DEFAULT_TOLERANCE,
                atol: DEFAULT_TOLERANCE,
            },
            gravity: crate::model::G_STANDARD,
            density: DensityChoice::FromFile,
            stall: true,
            ground_effect: true,
            ground_model: GroundEffectModel::LiftingLine,
            time_limit: None,
        }
    }
}

impl FlightOptions {
    /// The options of a scored flight: the given time limit, else [`SCORED_TIME_CAP`]; the
    /// file's `total_time[sec]` does not apply.
    pub fn scored(&self) -> FlightOptions {
        FlightOptions {
            time_limit: Some(self.time_limit.unwrap_or(SCORED_TIME_CAP)),
            ..*self
        }
    }

    /// Refuse options no flight can use: gravity or a given density that is not positive
    /// and finite, a time limit that is not positive.
    pub fn validate(&self) -> Result<()> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.gravity) {
            return Err(Error::out_of_range(
                Parameter::Gravity,
                self.gravity,
                "must be positive",
            ));
        }
        if let DensityChoice::Given(rho) = self.density {
            if !positive(rho) {
                return Err(Error::out_of_range(
                    Parameter::Density,
                    rho,
                    "must be positive",
                ));
            }
        }
        if let Some(t) = self.time_limit {
            if !positive(t) {
                return Err(Error::out_of_range(
                    Parameter::TimeLimit,
                    t,
                    "must be positive",
                ));
            }
        }
        Ok(())
    }
}

/// The atmosphere a flight of `glider` uses under `choice`; constant density is the
/// file's analysis density, else the handout's 5,000 ft value.
pub fn atmosphere_for(glider: &Glider, choice: DensityChoice) -> Atmosphere {
    let constant = match choice {
        DensityChoice::FromFile => glider.simulation.constant_density,
        DensityChoice::Standard => false,
        DensityChoice::Constant => true,
        DensityChoice::Given(rho) => return Atmosphere::Constant(rho),
    };
    if constant {
        Atmosphere::Constant(glider.analysis_density.unwrap_or(HANDOUT_DENSITY_5000FT))
    } else {
        Atmosphere::Standard
    }
}

/// Build the rigid-body model of a glider for these options.
pub fn rigid_body(glider: &Glider, opts: &FlightOptions) -> RigidBody {
    RigidBody::new(
        glider,
        opts.gravity,
        atmosphere_for(glider, opts.density),
        AeroSwitches {
            stall: opts.stall,
            ground_effect: opts.ground_effect,
            ground_model: opts.ground_model,
        },
    )
}

/// Ground contact: the CG height above the ground, h = -z - ground altitude.
pub struct GroundContact {
    pub ground_altitude: f64,
}

impl Event for GroundContact {
    fn value(&self, y: &State) -> f64 {
        -y[idx::Z] - self.ground_altitude
    }
    fn rate(&self, _y: &State, dy: &State) -> f64 {
        -dy[idx::Z]
    }
    fn tolerance(&self) -> f64 {
        1e-10
    }
}

/// What a flight note is about: the faces decide by this, never by the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoteKind {
    /// The ground-effect model applied, or that it was switched off.
    GroundEffect,
    /// The file's gusts, applied or not.
    Gusts,
    /// The file's total time, not applied to a scored flight.
    Time,
    /// Where the glider landed (behind the launch point).
    Landing,
    /// What the flight is (a cross-check's perturbation flight).
    Origin,
}

/// A note for the user about a flight; serialized as its text (the JSON layout of `notes`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Note {
    pub kind: NoteKind,
    pub text: String,
}

impl Note {
    pub fn new(kind: NoteKind, text: impl Into<String>) -> Self {
        Note {
            kind,
            text: text.into(),
        }
    }

    /// A note about the models applied (ground effect, gusts, time), as opposed to the
    /// flight itself.
    pub fn is_model_note(&self) -> bool {
        matches!(
            self.kind,
            NoteKind::GroundEffect | NoteKind::Gusts | NoteKind::Time
        )
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl Serialize for Note {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&self.text)
    }
}

/// A finished flight.
#[derive(Debug, Clone)]
pub struct Flight {
    pub solution: Solution,
    pub model: RigidBody,
    pub start: InitialState,
    /// The integrator that flew it.
    pub method: Method,
    /// Notes for the user about the models applied (ground effect source, gusts).
    pub notes: Vec<Note>,
}

/// Scored result of a flight (the `--json` output of `fly`).
#[derive(Debug, Clone, Serialize)]
pub struct FlightSummary {
    pub name: String,
    /// Horizontal distance from launch to ground contact [ft].
    pub range_ft: f64,
    pub downrange_ft: f64,
    pub crossrange_ft: f64,
    pub flight_time_s: f64,
    pub launch_energy_ft_lbf: Option<f64>,
    pub launch_energy_source: Option<crate::sim::launch::EnergySource>,
    pub launch_airspeed_ft_s: f64,
    pub max_height_agl_ft: f64,
    pub min_airspeed_ft_s: f64,
    /// Largest |alpha| over the integrator's steps [deg].
    pub max_alpha_deg: f64,
    /// Whether |alpha| passed the stall blend angle at any integrator step.
    pub stalled: bool,
    pub touchdown_airspeed_ft_s: f64,
    pub steps: u64,
    pub rhs_evaluations: u64,
    pub integrator: String,
    pub density_model: String,
    pub stall_model: bool,
    pub ground_effect: Option<String>,
    /// The ground-effect model applied, typed (`ground_effect` is its description).
    #[serde(skip)]
    pub ground_effect_model: Option<crate::model::GroundEffectModel>,
    pub gust_magnitude_ft_s: f64,
    pub gusts_applied: bool,
    pub scored: bool,
    /// Whether the touchdown point is behind the launch point (negative downrange).
    pub landed_behind_launch: bool,
    pub notes: Vec<Note>,
}

/// The time limit of a flight [s]: the options', else the file's `total_time[sec]`, else
/// [`DEFAULT_TIME_LIMIT`].
pub fn time_limit(glider: &Glider, opts: &FlightOptions) -> f64 {
    opts.time_limit
        .or(glider.simulation.total_time)
        .unwrap_or(DEFAULT_TIME_LIMIT)
}

/// The scored competition flight at a launch energy: the rule check on the energy, the start
/// of [`crate::sim::launch::launch_state`] (50 ft, 0 deg alpha and elevation, V from Eq. 2),
/// the flight to ground contact in calm air, and its summary.
pub fn competition_flight(
    glider: &Glider,
    energy: impl Into<LaunchEnergy>,
    opts: &FlightOptions,
) -> Result<(Flight, FlightSummary)> {
    let energy = energy.into();
    let opts = &opts.scored();
    check_given_energy(energy.energy)?;
    let start = launch_state(glider, energy.energy, opts.gravity);
    let mut flight = fly(glider, &start, opts).map_err(|e| match e {
        Error::Flight { file, source, .. } => Error::Flight {
            file,
            flight: format!("competition flight at {} ft-lbf", energy.energy),
            source,
        },
        e => e,
    })?;
    if let Some(t) = glider.simulation.total_time {
        flight.notes.push(Note::new(NoteKind::Time, format!(
            "time: the file's total_time[sec] of {t} s is not applied to a scored flight, which runs to touchdown (safety cap {} s)",
            opts.time_limit.unwrap_or(SCORED_TIME_CAP)
        )));
    }
    let summary = flight.summary(glider, Some(energy));
    Ok((flight, summary))
}

/// What the first `horizon` seconds of a competition launch show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchProbe {
    /// |alpha| passed the stall model's blend angle at an accepted step (as in
    /// [`FlightSummary::stalled`]).
    pub stalled: bool,
    /// It touched down within the horizon (the probe was the whole flight).
    pub landed: bool,
}

/// The competition launch at `energy` flown for at most `horizon` seconds [s]: whether it
/// stalls there, and whether it lands first. A launch that stalls does so in its first
/// pull-up (within 3.4 s on the optimizer's candidates, `tools::PROBE_HORIZON_S`), so a
/// probe answers "does it stall" for a few percent of a 300-500 s glide; a flight that only
/// stalls later is seen by whoever flies it whole.
pub fn launch_probe(
    glider: &Glider,
    energy: f64,
    horizon: f64,
    opts: &FlightOptions,
) -> Result<LaunchProbe> {
    check_given_energy(energy)?;
    let opts = FlightOptions {
        time_limit: Some(horizon),
        ..*opts
    };
    let start = launch_state(glider, energy, opts.gravity);
    let flight = fly_unnamed(glider, &start, &opts, None, true)
        .map_err(|e| named(glider, format!("launch probe at {energy} ft-lbf"), e))?;
    Ok(LaunchProbe {
        stalled: flight.summary(glider, Some(energy.into())).stalled,
        landed: flight.solution.termination != Termination::TimeLimit,
    })
}

/// Fly from `start` to ground contact in calm air.
pub fn fly(glider: &Glider, start: &InitialState, opts: &FlightOptions) -> Result<Flight> {
    fly_in_wind(glider, start, opts, None)
}

/// Fly from `start` to ground contact through a wind field (gusts), if one is given.
pub fn fly_in_wind(
    glider: &Glider,
    start: &InitialState,
    opts: &FlightOptions,
    wind: Option<std::sync::Arc<dyn crate::model::wind::Wind>>,
) -> Result<Flight> {
    let what = if wind.is_some() {
        "flight through gusts"
    } else {
        "flight"
    };
    fly_unnamed(glider, start, opts, wind, false).map_err(|e| named(glider, what.into(), e))
}

/// A flight's failure as the error of the glider's file and that flight; bad options name
/// their parameter, not a flight.
fn named(glider: &Glider, flight: String, e: Error) -> Error {
    match e {
        Error::OutOfRange { .. } => e,
        _ => Error::Flight {
            file: glider.file.clone(),
            flight,
            source: Box::new(e),
        },
    }
}

/// Build the wing's lifting-line ground-effect table now if this flight uses it, so that a
/// wing the lifting line cannot tabulate is an error naming the file, not a panic in flight.
fn check_ground_effect_table(glider: &Glider, opts: &FlightOptions) -> Result<()> {
    let uses_table = opts.ground_effect && opts.ground_model == GroundEffectModel::LiftingLine;
    match &glider.aero.ground_effect {
        Some(g) if uses_table => g.table().map(|_| ()).map_err(|e| Error::Field {
            file: glider.file.clone(),
            path: "aerodynamics.ground_effect".into(),
            reason: format!(
                "{e} (wing aspect ratio {:e}, taper ratio {})",
                g.aspect_ratio, g.taper_ratio
            ),
        }),
        _ => Ok(()),
    }
}

/// A flight to ground contact; `partial`: to the time limit if it comes first (a launch
/// probe; the energy check then waits for a flight that lands).
fn fly_unnamed(
    glider: &Glider,
    start: &InitialState,
    opts: &FlightOptions,
    wind: Option<std::sync::Arc<dyn crate::model::wind::Wind>>,
    partial: bool,
) -> Result<Flight> {
    opts.validate()?;
    check_ground_effect_table(glider, opts)?;
    let gusty = wind.is_some();
    let model = rigid_body(glider, opts).with_wind(wind);
    let limit = time_limit(glider, opts);
    let event = GroundContact {
        ground_altitude: glider.simulation.ground_altitude,
    };
    let y0 = initial_state(start);
    if event.value(&y0) <= 0.0 {
        return Err(Error::Invalid(format!(
            "start altitude {} ft is not above the ground altitude {} ft",
            start.altitude, glider.simulation.ground_altitude
        )));
    }
    let f = |t: f64, y: &State| model.derivative(t, y);
    let breaks = model
        .wind
        .as_ref()
        .map(|w| w.breakpoints())
        .unwrap_or_default();
    let solution = integrate_with_breaks(&f, y0, 0.0, limit, opts.method, &event, &breaks)?;
    if solution.termination == Termination::TimeLimit && !partial {
        let (_, y) = solution.trajectory.last();
        return Err(Error::TimeLimit {
            limit,
            height_agl: event.value(&y),
        });
    }
    if !gusty && model.thrust == 0.0 && solution.termination != Termination::TimeLimit {
        check_energy_budget(&model, &solution, glider.simulation.ground_altitude, opts)?;
    }
    let mut notes = Vec::new();
    if glider.aero.ground_effect.is_some() {
        notes.push(Note::new(
            NoteKind::GroundEffect,
            if opts.ground_effect {
                format!("ground effect: {}", opts.ground_model.describe())
            } else {
                "ground effect: requested by the file, switched off for this run".into()
            },
        ));
    }
    if glider.aero.gust_magnitude > 0.0 && !gusty {
        notes.push(Note::new(NoteKind::Gusts, format!(
            "gusts: the file's gust_magnitude of {} ft/s is not applied (calm air, so the scored flight is reproducible)",
            glider.aero.gust_magnitude
        )));
    }
    Ok(Flight {
        solution,
        model,
        start: start.clone(),
        method: opts.method,
        notes,
    })
}

/// Largest relative growth of total energy a flight in calm air may show: the integration
/// error of the methods at their accepted settings is far below it (Dop853 at 1e-9 keeps the
/// energy of a drag-free flight to 1e-9), while a step too large for the dynamics shows as
/// growth of order one.
pub const ENERGY_GROWTH_TOLERANCE: f64 = 1e-3;

/// Total mechanical energy [ft lbf]: (1/2) m |v|^2 + (1/2) w^T I w + W h, with h the CG height
/// above the ground.
pub fn total_energy(body: &RigidBody, y: &State, ground_altitude: f64) -> f64 {
    let m = body.weight / body.gravity;
    let v2 = y[idx::U] * y[idx::U] + y[idx::V] * y[idx::V] + y[idx::W] * y[idx::W];
    let w = nalgebra::Vector3::new(y[idx::P], y[idx::Q], y[idx::R]);
    0.5 * m * v2 + 0.5 * w.dot(&(body.inertia * w)) + body.weight * (-y[idx::Z] - ground_altitude)
}

/// A glider without thrust in calm air cannot gain energy (aerodynamic drag only takes it):
/// refuse a flight whose energy grew past [`ENERGY_GROWTH_TOLERANCE`], with the time and the
/// likely cause.
fn check_energy_budget(
    body: &RigidBody,
    solution: &Solution,
    ground_altitude: f64,
    opts: &FlightOptions,
) -> Result<()> {
    let traj = &solution.trajectory;
    let e0 = total_energy(body, &traj.states[0], ground_altitude);
    let allowed = e0.abs() * (1.0 + ENERGY_GROWTH_TOLERANCE) + 1e-9;
    for (&t, y) in traj.times.iter().zip(&traj.states) {
        let e = total_energy(body, y, ground_altitude);
        if e > allowed {
            let hint = match opts.method {
                Method::Rk4 { dt } => format!("the RK4 step of {dt} s is too large for this glider; try a smaller one or an adaptive integrator"),
                Method::Dopri5 { rtol, .. } | Method::Dop853 { rtol, .. } => format!("the tolerance {rtol:e} is too loose; try a tighter one"),
            };
            return Err(Error::Diverged {
                time: t,
                what: format!(
                    "the total energy grew from {e0:.4} to {e:.4} ft-lbf, which a glider without thrust cannot do in calm air: {hint}"
                ),
            });
        }
    }
    Ok(())
}

impl Flight {
    /// Whether the glider flew backwards at an accepted step: the earth-relative velocity
    /// (body velocity rotated to earth axes) had a negative north (downrange) component, the
    /// sign of a loop. The sweep's cliff and `fly`'s next-step hint use this test.
    pub fn flew_backwards(&self) -> bool {
        self.solution.trajectory.states.iter().any(|y| {
            let rot = body_to_earth(unit_quaternion(y));
            (rot * nalgebra::Vector3::new(y[idx::U], y[idx::V], y[idx::W])).x < 0.0
        })
    }

    /// Summarize and score the flight.
    pub fn summary(
        &self,
        glider: &Glider,
        energy: Option<crate::sim::launch::LaunchEnergy>,
    ) -> FlightSummary {
        let traj = &self.solution.trajectory;
        let ground = glider.simulation.ground_altitude;
        let (t_end, y_end) = traj.last();
        let (x0, y0) = (traj.states[0][idx::X], traj.states[0][idx::Y]);
        let down = y_end[idx::X] - x0;
        let cross = y_end[idx::Y] - y0;
        // Airspeed and alpha from the model's own evaluation (air-relative in wind), the
        // same numbers the log samples and events use.
        let stall_angle = glider.aero.stall.map(|s| s.alpha_blend);
        let mut max_h = f64::NEG_INFINITY;
        let mut min_v = f64::INFINITY;
        let mut max_alpha = f64::NEG_INFINITY;
        let mut stalled = false;
        let mut v_end = f64::NAN;
        for (&t, s) in traj.times.iter().zip(&traj.states) {
            let e = self.model.evaluate(t, s);
            max_h = max_h.max(-s[idx::Z] - ground);
            min_v = min_v.min(e.airspeed);
            max_alpha = max_alpha.max(e.flow.alpha.abs());
            stalled |= stall_angle.is_some_and(|ab| e.flow.alpha.abs() > ab);
            v_end = e.airspeed;
        }
        let IntegrationStats {
            steps,
            rhs_evaluations,
            ..
        } = self.solution.stats;
        let mut notes = self.notes.clone();
        if down < 0.0 {
            notes.push(Note::new(NoteKind::Landing, format!(
                "landed {:.3} ft behind the launch point (downrange {down:.3} ft): the glider flew backwards",
                -down
            )));
        }
        FlightSummary {
            name: glider.name.clone(),
            range_ft: down.hypot(cross),
            downrange_ft: down,
            crossrange_ft: cross,
            flight_time_s: t_end,
            launch_energy_ft_lbf: energy.map(|e| e.energy),
            launch_energy_source: energy.map(|e| e.source),
            launch_airspeed_ft_s: self.start.airspeed,
            max_height_agl_ft: max_h,
            min_airspeed_ft_s: min_v,
            max_alpha_deg: max_alpha.to_degrees(),
            stalled,
            touchdown_airspeed_ft_s: v_end,
            steps,
            rhs_evaluations,
            integrator: describe_method(&self.method),
            density_model: match self.model.atmosphere {
                Atmosphere::Standard => "1976 standard atmosphere".into(),
                Atmosphere::Constant(rho) => format!("constant {rho} slug/ft^3"),
            },
            stall_model: self.model.switches.stall && glider.aero.use_stall,
            ground_effect: (self.model.switches.ground_effect
                && glider.aero.ground_effect.is_some())
            .then(|| self.model.switches.ground_model.describe().to_string()),
            ground_effect_model: (self.model.switches.ground_effect
                && glider.aero.ground_effect.is_some())
            .then_some(self.model.switches.ground_model),
            gust_magnitude_ft_s: glider.aero.gust_magnitude,
            gusts_applied: self.model.wind.is_some(),
            scored: energy.is_some(),
            landed_behind_launch: down < 0.0,
            notes,
        }
    }
}

/// "dop853 (rtol 1e-10, atol 1e-10)" and the like.
pub fn describe_method(m: &Method) -> String {
    match m {
        Method::Rk4 { dt } => format!("rk4 (dt {dt} s)"),
        Method::Dopri5 { rtol, atol } => format!("dopri5 (rtol {rtol:e}, atol {atol:e})"),
        Method::Dop853 { rtol, atol } => format!("dop853 (rtol {rtol:e}, atol {atol:e})"),
    }
}
