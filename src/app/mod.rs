//! The command layer: one request type per command, validated once against the parameter
//! domains ([`crate::domain`]), and a `run` that returns a typed result with the files it
//! wrote, each tagged with its [`OutputRole`]. The faces (the CLI, the Python package) only
//! build requests and render results: they map roles and [`crate::Parameter`]s to their own
//! spelling (a flag, a keyword). The only defaults of a command are its request's `Default`.
//!
//! Depends on every layer below; nothing below depends on it.
//!
//! ```
//! use glidersim::app::{fly, FlyRequest};
//!
//! // `glidersim fly scenarios/baseline.json -e 8`: the defaults are the request's.
//! let request = FlyRequest {
//!     files: vec!["scenarios/baseline.json".into()],
//!     energies: vec![8.0],
//!     ..FlyRequest::default()
//! };
//! let outcome = fly(&request)?;
//! let run = &outcome.runs[0];
//! assert!(run.summary.range_ft > 1000.0, "{}", run.summary.range_ft);
//! assert!(outcome.written.is_empty()); // no output was asked for
//!
//! // A bad value is refused before any file is read, naming the parameter and its range.
//! let bad = FlyRequest { energies: vec![-1.0], ..request };
//! let err = fly(&bad).unwrap_err();
//! assert!(matches!(err, glidersim::Error::OutOfRange { .. }), "{err}");
//! # Ok::<(), glidersim::Error>(())
//! ```

pub(crate) mod crosscheck;
pub(crate) mod design;
pub(crate) mod fly;
pub(crate) mod inputs;
pub(crate) mod modes;
pub(crate) mod montecarlo;
pub(crate) mod optimize;
pub(crate) mod outputs;
pub(crate) mod polar;
pub(crate) mod report;
pub(crate) mod score;
pub(crate) mod sweep;
pub mod validate;

pub use crate::error::OutputRole;
pub use crosscheck::{crosscheck, CrosscheckOutcome, CrosscheckRequest};
pub use design::{design, DesignOutcome, DesignRequest};
pub use fly::{fly, fly_loaded, FlownRun, FlyOutcome, FlyRequest, Integrator};
pub use inputs::{load_all, warnings};
pub use modes::{modes, ModesOutcome, ModesRequest};
pub use montecarlo::{montecarlo, MontecarloOutcome, MontecarloRequest};
pub use optimize::{
    optimize, OptimizeOutcome, OptimizeRequest, DEFAULT_BACKOFF, DEFAULT_GUST_PERCENTILE,
    DEFAULT_GUST_RUNS,
};
pub use outputs::{check_outputs, run_labels, Written};
pub use polar::{polar, PolarOutcome, PolarRequest, PolarResult};
pub use report::{report, ReportOutcome, ReportRequest};
pub use score::{score, ScoreRequest};
pub use sweep::{sweep, SweepOutcome, SweepRequest, DEFAULT_ROBUST_RUNS, DEFAULT_ROBUST_SEED};

/// A pool of `threads` workers (`None`: one per core) for a command's parallel flights.
pub(crate) fn thread_pool(threads: Option<usize>) -> crate::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|err| {
            crate::Error::out_of_range(
                crate::Parameter::Threads,
                threads.unwrap_or(0),
                err.to_string(),
            )
        })
}
