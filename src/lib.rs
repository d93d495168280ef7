//! glidersim: flight dynamics for glider design competitions.
//!
//! The crate is layered, each layer importing only from those above it in this list:
//!
//! - [`error`], [`numeric`]: errors that name the file, field and reason; generic numerics.
//! - [`aero`]: surface geometry and the numerical lifting line (with a ground-plane image).
//! - [`model`]: the course JSON file ([`load`]), the [`Glider`] it describes, the aerodynamic
//!   model (handout Eqs. 11-17), atmosphere and wind.
//! - [`design`]: a glider from geometry and materials: mass properties, rules, derivatives.
//! - [`sim`]: equations of motion, integrators with exact ground contact, the competition
//!   launch and flight ([`competition_flight`], [`fly`]), trims, fixed-rate samples.
//! - [`linear`]: the linearized model, eigenmodes, handling qualities, and the cross-check of
//!   the linear predictions against the nonlinear simulator.
//! - [`tools`]: the rules, scoring a field, the energy sweep, gust Monte Carlo, the polar.
//! - [`io`]: atomic output files, SVG plots, MCAP and rerun logs.
//!
//! Units are the course's: slug, ft, s, lbf, with angles in radians inside the code.
//!
//! ```
//! // Fly the course baseline at 8 ft-lbf under the competition rules and print its range.
//! let glider = glidersim::load("scenarios/baseline.json".as_ref())?;
//! let options = glidersim::FlightOptions::default();
//! let (_flight, summary) = glidersim::competition_flight(&glider, 8.0, &options)?;
//! println!("{}: {:.2} ft in {:.2} s", summary.name, summary.range_ft, summary.flight_time_s);
//!
//! // Its linear modes, as `glidersim modes` prints them.
//! let modes = glidersim::linear::analyze(&glider, &glidersim::linear::ModesOptions::default())?;
//! println!("{}", modes.render_text());
//! # Ok::<(), glidersim::Error>(())
//! ```

pub mod aero;
pub mod app;
pub mod design;
pub mod domain;
pub mod error;
pub mod io;
pub mod linear;
pub mod model;
pub mod numeric;
pub mod sim;
pub mod tools;

pub use error::{Error, OutputRole, Parameter, Result};
pub use model::{load, parse, Glider, InitialState, G_STANDARD};
pub use sim::{competition_flight, fly, Flight, FlightOptions, FlightSummary, Method};
