//! Trajectory tables: a flight's fixed-rate samples ([`crate::sim::sample`], the same samples
//! the MCAP and rerun logs hold) as CSV, one row per sample, units in the header.

use crate::model::aircraft::Glider;
use crate::sim::dynamics::idx;
use crate::sim::flight::Flight;
use crate::sim::sampling::Sample;

/// The CSV header: NED position of the CG, height of the CG above the ground, body-axis
/// velocity relative to the earth and body rates, Euler angles, air-relative airspeed and
/// flow angles, the wind in earth axes (north, east, down: zero in calm air), the final
/// coefficients (alpha_hat included) and the load factor n = qS CL / W.
pub const TRAJECTORY_COLUMNS: [&str; 27] = [
    "time[s]",
    "north[ft]",
    "east[ft]",
    "down[ft]",
    "height_agl[ft]",
    "u[ft/s]",
    "v[ft/s]",
    "w[ft/s]",
    "p[deg/s]",
    "q[deg/s]",
    "r[deg/s]",
    "bank[deg]",
    "elevation[deg]",
    "heading[deg]",
    "airspeed[ft/s]",
    "alpha[deg]",
    "beta[deg]",
    "wind_north[ft/s]",
    "wind_east[ft/s]",
    "wind_down[ft/s]",
    "CL",
    "CD",
    "CS",
    "Cl",
    "Cm",
    "Cn",
    "load_factor[g]",
];

/// One sample's values in the order of [`TRAJECTORY_COLUMNS`], computed as the MCAP
/// `glider.State` message computes them (so the two agree to the last bit). The wind is the
/// flight's field at the sample's time and position, the one its aerodynamics saw.
pub fn trajectory_row(flight: &Flight, glider: &Glider, s: &Sample) -> [f64; 27] {
    let y = &s.state;
    let eu = s.euler();
    let c = &s.eval.coefficients;
    let wind = flight.model.wind.as_ref().map_or([0.0; 3], |w| {
        w.velocity(s.time, [y[idx::X], y[idx::Y], y[idx::Z]])
    });
    [
        s.time,
        y[idx::X],
        y[idx::Y],
        y[idx::Z],
        s.height_agl(glider.simulation.ground_altitude),
        y[idx::U],
        y[idx::V],
        y[idx::W],
        y[idx::P].to_degrees(),
        y[idx::Q].to_degrees(),
        y[idx::R].to_degrees(),
        eu[0].to_degrees(),
        eu[1].to_degrees(),
        eu[2].to_degrees(),
        s.eval.airspeed,
        s.eval.flow.alpha.to_degrees(),
        s.eval.flow.beta.to_degrees(),
        wind[0],
        wind[1],
        wind[2],
        c.cl,
        c.cd,
        c.cs,
        c.croll,
        c.cm,
        c.cn,
        s.load_factor(glider.mass.weight, glider.wing_area),
    ]
}

/// A number in the shortest form that reads back as the same f64 (Rust's `Display`, or its
/// exponent form outside 1e-6..1e16 so tiny values stay short).
pub fn csv_number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-6..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The samples of a flight as CSV: the [`TRAJECTORY_COLUMNS`] header, then one line per
/// sample, every number in [`csv_number`]'s round-trip form.
pub fn trajectory_csv(flight: &Flight, glider: &Glider, samples: &[Sample]) -> String {
    let mut out = TRAJECTORY_COLUMNS.join(",");
    out.push('\n');
    for s in samples {
        let row = trajectory_row(flight, glider, s);
        let cells: Vec<String> = row.iter().map(|&x| csv_number(x)).collect();
        out += &cells.join(",");
        out.push('\n');
    }
    out
}
