//! The domain of every run parameter: one table, checked in one place.
//!
//! Every numeric option of every command (the CLI's flags, the Python keyword arguments) has
//! a declared domain here: finite, a sign, a range, and for counts a cap sized so that the
//! work and memory the count implies fit a 2-core, 20 GB machine in minutes. A value outside
//! is an [`Error::OutOfRange`] naming the [`Parameter`], the value and the allowed range;
//! the faces map the parameter to their own spelling (a flag, a keyword).

use crate::error::{Error, Parameter, Result};

/// Where a number may lie: `min` and `max` are inclusive unless marked open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    pub min: f64,
    pub max: f64,
    /// `min` itself is excluded (a strictly positive quantity).
    pub min_open: bool,
    /// Why the range is what it is, for the doc and the README table.
    pub reason: &'static str,
}

impl Domain {
    const fn closed(min: f64, max: f64, reason: &'static str) -> Self {
        Domain {
            min,
            max,
            min_open: false,
            reason,
        }
    }

    const fn positive(max: f64, reason: &'static str) -> Self {
        Domain {
            min: 0.0,
            max,
            min_open: true,
            reason,
        }
    }

    /// Whether `x` lies in the domain (NaN never does).
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.min_open {
            x > self.min
        } else {
            x >= self.min
        };
        above && x <= self.max
    }

    /// The allowed range as a sentence fragment: "must be in (0, 20]".
    pub fn allowed(&self) -> String {
        format!(
            "must be a finite number in {}{}, {}] ({})",
            if self.min_open { "(" } else { "[" },
            short(self.min),
            short(self.max),
            self.reason
        )
    }
}

/// A number as a person writes it: `1e-9`, `20`, `0.5`.
fn short(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Densities of any atmosphere a glider flies in [slug/ft^3]: the 1976 standard atmosphere
/// at 65,000 ft (1.6e-4) up to 1.7 times sea level (a very cold, high-pressure day at the
/// Dead Sea is about 1.3 times).
pub const DENSITY_RANGE: (f64, f64) = (1e-4, 4e-3);

/// Most gust flights per candidate of the `Gusts` objective: every candidate flies them, so
/// the default search (40 x 81 candidates) at 1,000 flies three million flights, hours on two
/// cores; the default is 50.
pub const MAX_GUST_RUNS: usize = 1_000;
/// Most candidates per generation: the population and its scores are kept, and each
/// generation evaluates all of them.
pub const MAX_POPULATION: usize = 1_000;
/// Most generations of a search.
pub const MAX_GENERATIONS: usize = 10_000;
/// Most candidate evaluations of a search, population x (generations + 1): each derives a
/// lifting line and flies at least once (about 20-100 ms), so 50,000 take about half an hour
/// on two cores; the default search evaluates 3,240.
pub const MAX_EVALUATIONS: usize = 50_000;

/// Most flights of one Monte Carlo run: a flight through gusts takes about 5-20 ms, so
/// 100,000 take a few minutes to a quarter of an hour on two cores, and their results (about
/// 100 bytes each) 10 MB.
pub const MAX_RUNS: usize = 100_000;

/// Most lifting-line elements per surface half: the default is 20, and the derivatives change
/// by less than 0.1% from 40 to 80 (see the README). The solve is dense: time grows as
/// the cube and memory as the square of all elements together ([`MAX_TOTAL_ELEMENTS`]).
pub const MAX_ELEMENTS_PER_SEMISPAN: usize = 200;
/// Most lifting-line elements of a whole design (all surfaces, both halves): the influence
/// matrices and the Newton Jacobian are dense N x N (a few 8 MB at N = 1,000), and each of the
/// ~40 solves of a derivation factorizes them (N^3/3, 0.3 GFLOP at 1,000): about half a minute
/// on one core. 4,100 elements would take about 30 times as long.
pub const MAX_TOTAL_ELEMENTS: usize = 1_000;

/// The domain of `parameter`. Counts are here as reals (checked integral by [`check_count`]).
pub fn domain(parameter: Parameter) -> Domain {
    use Parameter as P;
    match parameter {
        P::LaunchEnergy => Domain::positive(20.0, "the competition's 20 ft-lbf launch rule"),
        P::EnergyGrid => Domain::positive(20.0, "the competition's 20 ft-lbf launch rule"),
        P::SweepTolerance => Domain::closed(
            1e-6,
            1.0,
            "finer than 1e-6 ft-lbf is below the flight's own precision",
        ),
        P::Gravity => Domain::closed(
            1.0,
            100.0,
            "from the Moon (5.3 ft/s^2) to Jupiter (81) and a margin",
        ),
        P::Density => Domain::closed(
            DENSITY_RANGE.0,
            DENSITY_RANGE.1,
            "any atmosphere a glider flies in: 65,000 ft to 1.7 times sea level [slug/ft^3]",
        ),
        P::TimeStep => {
            Domain::positive(1.0, "an RK4 step above 1 s cannot resolve the short period")
        }
        P::RelativeTolerance | P::AbsoluteTolerance => Domain::closed(
            1e-14,
            1e-3,
            "below 1e-14 is below double precision; above 1e-3 the range is not meaningful",
        ),
        P::TimeLimit => Domain::positive(
            86_400.0,
            "one day of flight; a glide from 50 ft lasts minutes",
        ),
        P::LogRate => Domain::positive(1000.0, "1000 Hz resolves every mode of the glider"),
        P::AlphaGrid => Domain::closed(-90.0, 90.0, "angles of attack of the course model"),
        P::ClMax => Domain::positive(5.0, "no section or aircraft exceeds CL = 5"),
        P::FitClRange => Domain::closed(-5.0, 5.0, "lift coefficients of the course model"),
        P::Runs => Domain::closed(
            1.0,
            MAX_RUNS as f64,
            "100,000 gusty flights take minutes on 2 cores",
        ),
        P::Threads => Domain::closed(1.0, 1024.0, "at most 8 per core"),
        P::EnergyMargin => Domain::closed(
            0.0,
            20.0,
            "below the 20 ft-lbf rule (or a percentage below 100)",
        ),
        P::Percentile | P::ObjectivePercentile => Domain::closed(0.0, 100.0, "a percentile"),
        P::Amplitude => Domain::positive(
            0.05,
            "a linear model holds for small perturbations (rad, or relative speed)",
        ),
        P::RrdLog => Domain::closed(0.0, 0.0, "not a number"),
        P::StaticMarginMin | P::StaticMarginMax => Domain::closed(
            -1.0,
            2.0,
            "static margins in mean chords; beyond these the glider cannot be trimmed",
        ),
        P::SpiralDoublingMin => Domain::positive(10_000.0, "a doubling time in seconds"),
        P::CnBetaMin => Domain::closed(-1.0, 1.0, "yaw stability derivatives of gliders [1/rad]"),
        P::BankLimit => Domain::positive(180.0, "a bank angle [deg]"),
        P::Population => Domain::closed(
            4.0,
            MAX_POPULATION as f64,
            "differential evolution needs 4 candidates a generation",
        ),
        P::Generations => Domain::closed(0.0, MAX_GENERATIONS as f64, "generations of the search"),
        P::Candidates => Domain::closed(
            1.0,
            MAX_EVALUATIONS as f64,
            "population x (generations + 1): 50,000 candidates take about half an hour on 2 cores",
        ),
        P::SearchTimeLimit => Domain::positive(86_400.0, "a search's wall time [s], at most a day"),
        P::Backoff => Domain::closed(
            0.0,
            19.0,
            "an energy below the 20 ft-lbf rule [ft-lbf]; 0 is the best energy",
        ),
        P::GustRuns => Domain::closed(
            1.0,
            MAX_GUST_RUNS as f64,
            "gust flights per candidate or energy",
        ),
        P::Elements => Domain::closed(
            1.0,
            MAX_ELEMENTS_PER_SEMISPAN as f64,
            "the dense solve grows as the cube of the elements",
        ),
        P::TargetMargin => Domain::closed(
            0.01,
            0.6,
            "a stable static margin in mean chords that the tail and ballast can reach",
        ),
        P::TargetCnBeta => Domain::closed(0.0, 0.4, "weathercock stability a fin can give [1/rad]"),
        P::TargetClBeta => Domain::closed(-0.4, 0.0, "roll stability dihedral can give [1/rad]"),
    }
}

/// `x` if it lies in `parameter`'s domain, else the error naming parameter, value and range.
pub fn check(parameter: Parameter, x: f64) -> Result<f64> {
    let d = domain(parameter);
    if d.contains(x) {
        Ok(x)
    } else {
        Err(Error::out_of_range(parameter, short_value(x), d.allowed()))
    }
}

/// An optional value: `None` passes.
pub fn check_opt(parameter: Parameter, x: Option<f64>) -> Result<Option<f64>> {
    x.map(|x| check(parameter, x)).transpose()
}

/// A count in `parameter`'s domain (its bounds are whole numbers).
pub fn check_count(parameter: Parameter, n: usize) -> Result<usize> {
    let d = domain(parameter);
    // Counts above 2^53 are far above every cap; the conversion cannot pass them.
    if d.contains(n as f64) {
        Ok(n)
    } else {
        Err(Error::out_of_range(
            parameter,
            n,
            format!(
                "must be a whole number from {} to {} ({})",
                d.min, d.max, d.reason
            ),
        ))
    }
}

/// The value as the user wrote it, near enough: `nan`, `inf`, `-1`, `1e300`.
fn short_value(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        short(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_and_closed_ends() {
        let e = domain(Parameter::LaunchEnergy);
        assert!(
            !e.contains(0.0) && e.contains(1e-12) && e.contains(20.0) && !e.contains(20.000001)
        );
        assert!(!e.contains(f64::NAN) && !e.contains(f64::INFINITY));
        let p = domain(Parameter::Percentile);
        assert!(p.contains(0.0) && p.contains(100.0) && !p.contains(100.5));
    }

    #[test]
    fn errors_name_value_and_range() {
        let e = check(Parameter::Percentile, 150.0).unwrap_err().to_string();
        assert!(e.contains("150") && e.contains("[0, 100]"), "{e}");
        let e = check_count(Parameter::Runs, usize::MAX)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("18446744073709551615") && e.contains("100000"),
            "{e}"
        );
    }
}
