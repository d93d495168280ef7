//! Logging sinks: MCAP (Foxglove) and rerun `.rrd`, written together through an
//! [`crate::io::output::OutputBatch`] (both or neither).

use std::path::{Path, PathBuf};

use crate::error::{Error, Parameter, Result};

/// Whether this build can write `.rrd` files.
pub const RERUN_AVAILABLE: bool = cfg!(feature = "rerun");

/// Which logs to write for a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRequest {
    pub mcap: Option<PathBuf>,
    pub rrd: Option<PathBuf>,
    /// Sample rate [Hz].
    pub rate: f64,
    /// The output folder (`logs/`) whose files glidersim names: a path in it replaces an
    /// existing file only when that file is recorded as ours ([`crate::io::check_owned`]).
    pub folder: Option<PathBuf>,
}

impl LogRequest {
    /// `logs/<name>.mcap` and `logs/<name>.rrd` (the `.rrd` only when this build has rerun).
    pub fn default_paths(dir: &Path, name: &str, rate: f64) -> Self {
        LogRequest {
            mcap: Some(dir.join(format!("{name}.mcap"))),
            rrd: RERUN_AVAILABLE.then(|| dir.join(format!("{name}.rrd"))),
            rate,
            folder: Some(dir.to_path_buf()),
        }
    }

    /// The requested files that glidersim names in its output folder.
    pub fn folder_paths(&self) -> Vec<&Path> {
        self.paths()
            .into_iter()
            .filter(|p| {
                self.folder
                    .as_deref()
                    .is_some_and(|d| p.parent() == Some(d))
            })
            .collect()
    }

    /// The requested log files.
    pub fn paths(&self) -> Vec<&Path> {
        self.mcap
            .iter()
            .chain(&self.rrd)
            .map(|p| p.as_path())
            .collect()
    }

    /// Refuse what cannot be done before anything is flown: an `.rrd` without rerun, a
    /// sample rate that is not positive, and outputs [`crate::io::check_outputs`] refuses
    /// (folders, devices, links, the same file twice, a folder that cannot be written).
    pub fn check(&self) -> Result<()> {
        if self.rrd.is_some() && !RERUN_AVAILABLE {
            return Err(Error::out_of_range(
                Parameter::RrdLog,
                self.rrd.as_ref().map(|p| p.display().to_string()).unwrap_or_default(),
                "this glidersim was built without the `rerun` feature; rebuild with default features",
            ));
        }
        if !(self.rate.is_finite() && self.rate > 0.0) {
            return Err(Error::out_of_range(
                Parameter::LogRate,
                self.rate,
                "must be positive",
            ));
        }
        crate::io::output::check_outputs(&[], &self.paths())
    }
}

/// Sample a finished flight and write the requested logs, all or none; returns the paths
/// written.
pub fn write_flight_logs(
    req: &LogRequest,
    glider: &crate::model::aircraft::Glider,
    flight: &crate::sim::flight::Flight,
    summary: &crate::sim::flight::FlightSummary,
) -> Result<Vec<PathBuf>> {
    let mut batch = crate::io::output::OutputBatch::new();
    stage_flight_logs(&mut batch, req, glider, flight, summary)?;
    batch.commit()
}

/// Sample a finished flight and write the requested logs into `batch` (renamed to their
/// names when the batch is committed); returns the paths staged.
pub fn stage_flight_logs(
    batch: &mut crate::io::output::OutputBatch,
    req: &LogRequest,
    glider: &crate::model::aircraft::Glider,
    flight: &crate::sim::flight::Flight,
    summary: &crate::sim::flight::FlightSummary,
) -> Result<Vec<PathBuf>> {
    let samples = crate::sim::sampling::sample(flight, req.rate)?;
    let stall = glider.aero.stall.map(|s| s.alpha_blend);
    let events = crate::sim::sampling::events(
        &samples,
        glider.simulation.ground_altitude,
        stall,
        summary.range_ft,
    );
    let mut staged = Vec::new();
    if let Some(p) = &req.mcap {
        super::mcap_sink::write(batch, p, glider, &samples, &events, summary)?;
        staged.push(p.clone());
    }
    #[cfg(feature = "rerun")]
    if let Some(p) = &req.rrd {
        super::rrd_sink::write(batch, p, glider, &samples, &events, summary)?;
        staged.push(p.clone());
    }
    for p in req.folder_paths() {
        batch.own(p);
    }
    Ok(staged)
}
