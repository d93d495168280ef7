//! Fixed-rate samples of a finished flight and the events along it, for the logging sinks.

use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::sim::dynamics::{idx, quaternion_to_euler, unit_quaternion, Evaluation, State};
use crate::sim::flight::Flight;
use crate::sim::integration::state_at;

/// Most samples of one log, CSV or figure set. A logged sample costs about
/// [`BYTES_PER_LOGGED_SAMPLE`] at the peak (the sample, and the sinks' encoded messages
/// staged until the file is complete), so this keeps a log within about 1 GB.
pub const MAX_SAMPLES: usize = 250_000;

/// Peak memory of a logged sample [bytes], measured: `fly tests/data/long-glide.json
/// --log-rate 1000 --mcap` holds 218,000 samples at a 906 MB peak resident size.
pub const BYTES_PER_LOGGED_SAMPLE: usize = 4_200;

/// Default log rate [Hz].
pub const DEFAULT_LOG_RATE: f64 = 100.0;

/// One logged instant.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// Time since launch [s].
    pub time: f64,
    pub state: State,
    pub eval: Evaluation,
}

impl Sample {
    /// Height of the CG above the ground [ft].
    pub fn height_agl(&self, ground_altitude: f64) -> f64 {
        -self.state[idx::Z] - ground_altitude
    }
    /// Euler angles (bank, elevation, heading) [rad].
    pub fn euler(&self) -> [f64; 3] {
        quaternion_to_euler(unit_quaternion(&self.state))
    }
    /// Load factor n = L/W, with L = qS CL [g].
    pub fn load_factor(&self, weight: f64, area: f64) -> f64 {
        0.5 * self.eval.density * self.eval.airspeed.powi(2) * area * self.eval.coefficients.cl
            / weight
    }
}

/// Sample times: 0, 1/rate, 2/rate, ... before touchdown, then the touchdown time itself.
pub fn sample_times(t_end: f64, rate: f64) -> Vec<f64> {
    let dt = 1.0 / rate;
    let n = (t_end * rate).floor() as usize;
    let mut t: Vec<f64> = (0..=n)
        .map(|k| k as f64 * dt)
        .filter(|&x| x < t_end - 1e-12)
        .collect();
    t.push(t_end);
    t
}

/// States at a fixed rate, from the integrator's own solution: each sample is the recorded
/// step end at that time or the method advanced from the step end before it, so samples are
/// independent of the step size and never interpolated at lower order.
pub fn sample(flight: &Flight, rate: f64) -> Result<Vec<Sample>> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(Error::out_of_range(
            Parameter::LogRate,
            rate,
            "must be positive",
        ));
    }
    let traj = &flight.solution.trajectory;
    let (t_end, _) = traj.last();
    if t_end * rate > MAX_SAMPLES as f64 {
        return Err(Error::out_of_range(
            Parameter::LogRate,
            rate,
            format!(
                "over a {t_end:.1} s flight gives more than {MAX_SAMPLES} samples (about {} MB in memory with the logs); lower the rate",
                MAX_SAMPLES * BYTES_PER_LOGGED_SAMPLE / 1_000_000
            ),
        ));
    }
    let f = |t: f64, y: &State| flight.model.derivative(t, y);
    sample_times(t_end, rate)
        .into_iter()
        .map(|t| {
            let state = if t == t_end {
                traj.last().1
            } else {
                state_at(&f, flight.method, traj, t)?
            };
            Ok(Sample {
                time: t,
                state,
                eval: flight.model.evaluate(t, &state),
            })
        })
        .collect()
}

/// Kinds of flight events.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    Launch,
    Apex,
    StallOnset,
    StallRecovery,
    Touchdown,
}

/// One event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightEvent {
    pub kind: EventKind,
    /// [s].
    pub time_s: f64,
    pub height_agl_ft: f64,
    pub detail: String,
}

/// Launch, apexes (local maxima of height, refined by a parabola through three samples),
/// stall onset and recovery (|alpha| crossing the blend angle, interpolated between
/// samples) and touchdown.
pub fn events(
    samples: &[Sample],
    ground: f64,
    stall_angle: Option<f64>,
    range_ft: f64,
) -> Vec<FlightEvent> {
    let mut out = Vec::new();
    let first = &samples[0];
    out.push(FlightEvent {
        kind: EventKind::Launch,
        time_s: first.time,
        height_agl_ft: first.height_agl(ground),
        detail: format!("airspeed {:.3} ft/s", first.eval.airspeed),
    });
    for w in samples.windows(3) {
        let (h0, h1, h2) = (
            w[0].height_agl(ground),
            w[1].height_agl(ground),
            w[2].height_agl(ground),
        );
        if h1 > h0 && h1 >= h2 {
            // Vertex of the parabola through the three samples (uniform spacing dt).
            let dt = w[1].time - w[0].time;
            let denom = h0 - 2.0 * h1 + h2;
            let (t, h) = if denom < 0.0 && (w[2].time - w[1].time - dt).abs() < 1e-9 {
                let s = 0.5 * (h0 - h2) / denom;
                (w[1].time + s * dt, h1 - 0.25 * (h0 - h2) * s)
            } else {
                (w[1].time, h1)
            };
            out.push(FlightEvent {
                kind: EventKind::Apex,
                time_s: t,
                height_agl_ft: h,
                detail: format!("height {h:.3} ft above ground"),
            });
        }
    }
    if let Some(ab) = stall_angle {
        for w in samples.windows(2) {
            let (a0, a1) = (
                w[0].eval.flow.alpha.abs() - ab,
                w[1].eval.flow.alpha.abs() - ab,
            );
            if (a0 <= 0.0) != (a1 <= 0.0) {
                let s = a0 / (a0 - a1);
                let t = w[0].time + s * (w[1].time - w[0].time);
                let h = w[0].height_agl(ground)
                    + s * (w[1].height_agl(ground) - w[0].height_agl(ground));
                let (kind, word) = if a1 > 0.0 {
                    (EventKind::StallOnset, "rises above")
                } else {
                    (EventKind::StallRecovery, "falls below")
                };
                out.push(FlightEvent {
                    kind,
                    time_s: t,
                    height_agl_ft: h,
                    detail: format!("|alpha| {word} the blend angle {:.2} deg", ab.to_degrees()),
                });
            }
        }
    }
    let last = samples.last().expect("at least launch and touchdown");
    out.push(FlightEvent {
        kind: EventKind::Touchdown,
        time_s: last.time,
        height_agl_ft: last.height_agl(ground),
        detail: format!("range {range_ft:.3} ft"),
    });
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}
