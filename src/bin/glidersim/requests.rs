//! Flags -> requests of the command layer: every choice a flag makes, resolved once.

use std::path::PathBuf;

use glidersim::app;
use glidersim::sim::DensityChoice;
use glidersim::tools;
use glidersim::Error;

use crate::args::{self, Atmosphere, FlyArgs};

/// `--atmosphere` with `--density`: a given density is a constant-density model.
pub fn density_choice(
    atmosphere: Option<Atmosphere>,
    density: Option<f64>,
) -> Result<DensityChoice, Error> {
    match (atmosphere, density) {
        (Some(Atmosphere::Standard), Some(_)) => Err(Error::Invalid(
            "--density gives a constant density; it cannot go with --atmosphere standard".into(),
        )),
        (_, Some(rho)) => Ok(DensityChoice::Given(rho)),
        (Some(Atmosphere::Standard), None) => Ok(DensityChoice::Standard),
        (Some(Atmosphere::Constant), None) => Ok(DensityChoice::Constant),
        (None, None) => Ok(DensityChoice::FromFile),
    }
}

/// `fly`'s flags as a request of the command layer.
pub fn fly_request(a: &FlyArgs) -> Result<app::FlyRequest, Error> {
    Ok(app::FlyRequest {
        files: a.files.clone(),
        energies: a.energy.clone(),
        integrator: a.integrator.into(),
        dt: a.dt,
        rtol: a.rtol.map(|n| n.0),
        atol: a.atol.map(|n| n.0),
        gust_seed: a.gust_seed,
        density: density_choice(a.air.atmosphere, a.air.density)?,
        stall: !a.no_stall,
        ground_effect: !a.no_ground_effect,
        ground_model: a.ground_effect_model.into(),
        gravity: a.gravity,
        time_limit: a.time_limit,
        initial_from_file: a.initial_from_file,
        csv: a.csv.clone(),
        plot: a.plot.clone(),
        log_folder: a.log.then(|| PathBuf::from("logs")),
        mcap: a.mcap.clone(),
        rrd: a.rrd.clone(),
        log_rate: a.log_rate,
    })
}

/// The design steps' targets of the flags.
pub fn step_targets(steps: args::StepsArgs) -> glidersim::design::StepTargets {
    glidersim::design::StepTargets {
        static_margin: steps.target_margin,
        cn_beta: steps.target_cn_beta,
        cl_beta: steps.target_cl_beta,
        ..Default::default()
    }
}

/// `optimize`'s flags as a request of the command layer.
pub fn optimize_request(a: args::OptimizeArgs) -> app::OptimizeRequest {
    app::OptimizeRequest {
        options: tools::OptimizeOptions {
            objective: match a.objective {
                args::ObjectiveArg::Range => tools::Objective::Range,
                args::ObjectiveArg::Backoff => tools::Objective::Backoff {
                    backoff_ft_lbf: a.backoff,
                },
                args::ObjectiveArg::Gusts => tools::Objective::Gusts {
                    runs: a.gust_runs,
                    percentile: a.percentile,
                    seed: a.seed,
                },
            },
            stability: tools::Stability {
                static_margin_min: a.margin_min,
                static_margin_max: a.margin_max,
                spiral_doubling_min_s: a.spiral_doubling,
                cn_beta_min: a.cn_beta_min,
                convergent_modes: !a.allow_divergent,
                over_model_spread: a.robust_constraints,
            },
            de: tools::DeOptions {
                population: a.population,
                generations: a.generations,
                seed: a.seed,
                time_limit_s: a.time_limit,
                ..Default::default()
            },
            elements: a.elements,
            ..Default::default()
        },
        file: a.file,
        threads: a.threads,
        design_output: a.output,
        course_output: a.course,
        history: a.history,
        plot: a.plot,
        population_output: a.population_output,
        resume: a.resume,
    }
}
