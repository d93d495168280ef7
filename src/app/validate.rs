//! The run options of each command against the parameter domains ([`crate::domain`]):
//! called once by the command layer before any work, so every face refuses the same values
//! with the same message.

use crate::domain::{check, check_count, check_opt};
use crate::error::{Error, Parameter, Result};
use crate::tools::{Margin, Objective, OptimizeOptions, SweepOptions};

/// `sweep`: the grid, tolerance, margin and the gusty criterion.
pub fn sweep(o: &SweepOptions) -> Result<()> {
    let (lo, hi, step) = o.grid;
    for x in [lo, hi] {
        check(Parameter::EnergyGrid, x).map_err(|_| grid_error(o.grid))?;
    }
    if !(step.is_finite() && step > 0.0 && hi >= lo) {
        return Err(grid_error(o.grid));
    }
    crate::tools::check_sweep(o.grid, o.tol)?;
    check(Parameter::SweepTolerance, o.tol)?;
    match o.margin {
        Margin::FtLbf(m) => {
            check(Parameter::EnergyMargin, m)?;
        }
        Margin::Percent(p) if !(p.is_finite() && (0.0..100.0).contains(&p)) => {
            return Err(Error::out_of_range(
                Parameter::EnergyMargin,
                format!("{p}%"),
                "a percentage must be a finite number in [0, 100)",
            ))
        }
        Margin::Percent(_) => {}
    }
    if let Some(g) = &o.gust {
        check(Parameter::Percentile, g.percentile)?;
        check_count(Parameter::GustRuns, g.runs)?;
    }
    Ok(())
}

fn grid_error(grid: (f64, f64, f64)) -> Error {
    let (lo, hi, step) = grid;
    Error::out_of_range(
        Parameter::EnergyGrid,
        format!("{lo}:{hi}:{step}"),
        "needs 0 < MIN <= MAX <= 20 ft-lbf (the launch rule) and STEP > 0, all finite",
    )
}

/// `montecarlo`: flights, energy, tolerance, spiral bank limit.
pub fn montecarlo(runs: usize, energy: Option<f64>, rtol: f64, bank_limit_deg: f64) -> Result<()> {
    check_count(Parameter::Runs, runs)?;
    check_opt(Parameter::LaunchEnergy, energy)?;
    check(Parameter::RelativeTolerance, rtol)?;
    check(Parameter::BankLimit, bank_limit_deg)?;
    Ok(())
}

/// Worker threads of a pool.
pub fn threads(threads: Option<usize>) -> Result<()> {
    // The machine-dependent cap (8 per core) is the domain of a thread count.
    if let Some(n) = threads {
        crate::tools::check_threads(n)?;
    }
    Ok(())
}

/// `optimize`: the search's size, objective, stability limits and grid.
pub fn optimize(o: &OptimizeOptions) -> Result<()> {
    check_count(Parameter::Population, o.de.population)?;
    check_count(Parameter::Generations, o.de.generations)?;
    let candidates =
        o.de.population
            .saturating_mul(o.de.generations.saturating_add(1));
    check_count(Parameter::Candidates, candidates)?;
    if let Some(t) = o.de.time_limit_s {
        check(Parameter::SearchTimeLimit, t)?;
    }
    match o.objective {
        Objective::Range => {}
        Objective::Backoff { backoff_ft_lbf } => {
            check(Parameter::Backoff, backoff_ft_lbf)?;
        }
        Objective::Gusts {
            runs, percentile, ..
        } => {
            check_count(Parameter::GustRuns, runs)?;
            check(Parameter::ObjectivePercentile, percentile)?;
        }
    }
    let s = &o.stability;
    check(Parameter::StaticMarginMin, s.static_margin_min)?;
    check(Parameter::StaticMarginMax, s.static_margin_max)?;
    check(Parameter::SpiralDoublingMin, s.spiral_doubling_min_s)?;
    check(Parameter::CnBetaMin, s.cn_beta_min)?;
    check_count(Parameter::Elements, o.elements)?;
    check_count(Parameter::Elements, o.final_elements)?;
    Ok(())
}

/// `design` and its steps: the grid and the step targets.
pub fn design(elements: usize, targets: Option<&crate::design::StepTargets>) -> Result<()> {
    check_count(Parameter::Elements, elements)?;
    if let Some(t) = targets {
        check(Parameter::TargetMargin, t.static_margin)?;
        check(Parameter::TargetCnBeta, t.cn_beta)?;
        check(Parameter::TargetClBeta, t.cl_beta)?;
    }
    Ok(())
}

/// `modes`: gravity and the density override.
pub fn modes(gravity: f64, density: Option<f64>) -> Result<()> {
    check(Parameter::Gravity, gravity)?;
    check_opt(Parameter::Density, density)?;
    Ok(())
}

/// `polar`: the alpha grid, density override, CLmax and the fit range.
pub fn polar(
    alpha_deg: (f64, f64, f64),
    density: Option<f64>,
    cl_max: Option<f64>,
    fit_cl: Option<(f64, f64)>,
) -> Result<()> {
    let (lo, hi, step) = alpha_deg;
    let grid = || {
        Error::out_of_range(
            Parameter::AlphaGrid,
            format!("{lo}:{hi}:{step}"),
            "needs -90 <= MIN <= MAX <= 90 deg and STEP > 0 with at most 10,000 angles, all finite",
        )
    };
    check(Parameter::AlphaGrid, lo).map_err(|_| grid())?;
    check(Parameter::AlphaGrid, hi).map_err(|_| grid())?;
    if !(step.is_finite() && step > 0.0 && hi >= lo && (hi - lo) / step <= 10_000.0) {
        return Err(grid());
    }
    check_opt(Parameter::Density, density)?;
    check_opt(Parameter::ClMax, cl_max)?;
    if let Some((a, b)) = fit_cl {
        let interval = || {
            Error::out_of_range(
                Parameter::FitClRange,
                format!("{a}:{b}"),
                "needs -5 <= MIN < MAX <= 5, finite",
            )
        };
        check(Parameter::FitClRange, a).map_err(|_| interval())?;
        check(Parameter::FitClRange, b).map_err(|_| interval())?;
        if !(a < b) {
            return Err(interval());
        }
    }
    Ok(())
}

/// `crosscheck`: the perturbation amplitude.
pub fn crosscheck(amplitude: f64) -> Result<()> {
    check(Parameter::Amplitude, amplitude).map(drop)
}
