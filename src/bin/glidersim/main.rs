//! The `glidersim` command line: parses arguments, resolves them into library options,
//! calls the library and renders the results. No physics here.

#[macro_use]
mod out;
mod args;
mod commands;
mod render;
mod requests;
mod signals;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::CommandFactory;

use args::{Atmosphere, Cli, Command};
use glidersim::app;
use glidersim::io as gio;
use glidersim::linear::{self, ModesOptions};
use glidersim::sim::DensityChoice;
use glidersim::tools;
use glidersim::{Error, Parameter};

fn main() -> ExitCode {
    signals::install();
    let cli = match parse_args() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let result = run(cli);
    // A failed standard output fails the run, even after its files were written.
    let stdout_error = out::finish();
    match (result, stdout_error) {
        (Ok(()), None) => ExitCode::SUCCESS,
        (Err(e), _) => {
            errln!("error: {}", describe(&e));
            ExitCode::FAILURE
        }
        (Ok(()), Some(e)) => {
            errln!(
                "error: cannot write to standard output: {}",
                gio::io_reason(&e)
            );
            ExitCode::FAILURE
        }
    }
}

/// The command line, with negative numbers accepted as values of every option (`--dt -0.01`
/// reaches the domain check, which says that the step must be positive). Help and version
/// go to standard output, and a failure to print them fails the run.
fn parse_args() -> Result<Cli, ExitCode> {
    let command = allow_negative_values(Cli::command());
    let parsed = command
        .try_get_matches()
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m));
    parsed.map_err(|e| {
        use clap::error::ErrorKind;
        let informational = matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion);
        let printed = e.print().and_then(|()| {
            use std::io::Write;
            std::io::stdout().flush()
        });
        match (informational, printed) {
            (true, Ok(())) => ExitCode::SUCCESS,
            (true, Err(err)) => {
                errln!(
                    "error: cannot write to standard output: {}",
                    gio::io_reason(&err)
                );
                ExitCode::FAILURE
            }
            (false, _) => ExitCode::from(2),
        }
    })
}

/// Every numeric option, in every subcommand, takes a value that starts with `-` (`-0.01`,
/// `-inf`): the value parser, then the domain check, says what is wrong with it. Options
/// that take a path, a name or a choice keep clap's rule (a `-` starts the next option).
fn allow_negative_values(command: clap::Command) -> clap::Command {
    command
        .mut_args(|a| {
            let parser = format!("{:?}", a.get_value_parser());
            let numeric = a.get_action().takes_values()
                && !a.is_positional()
                && a.get_possible_values().is_empty()
                && !parser.contains("path_buf")
                && !parser.contains("ValueParser::string");
            if numeric {
                a.allow_hyphen_values(true)
            } else {
                a
            }
        })
        .mut_subcommands(allow_negative_values)
}

/// The command-line flag of a library parameter.
fn flag(p: Parameter) -> &'static str {
    match p {
        Parameter::LaunchEnergy | Parameter::EnergyGrid => "--energy",
        Parameter::SweepTolerance => "--tol",
        Parameter::Gravity => "--gravity",
        Parameter::Density => "--density",
        Parameter::TimeStep => "--dt",
        Parameter::RelativeTolerance => "--rtol",
        Parameter::AbsoluteTolerance => "--atol",
        Parameter::TimeLimit => "--time-limit",
        Parameter::LogRate => "--log-rate",
        Parameter::AlphaGrid => "--alpha",
        Parameter::ClMax => "--cl-max",
        Parameter::FitClRange => "--fit-cl",
        Parameter::Runs => "--runs",
        Parameter::GustRuns if command() == "sweep" => "--robust-runs",
        Parameter::GustRuns => "--gust-runs",
        Parameter::ObjectivePercentile => "--percentile",
        Parameter::BankLimit => "--bank-limit",
        Parameter::Population => "--population",
        Parameter::SearchTimeLimit => "--time-limit",
        Parameter::Generations => "--generations",
        Parameter::Candidates => "--population x (--generations + 1)",
        Parameter::Backoff => "--backoff",
        Parameter::Elements => "--elements",
        Parameter::TargetMargin => "--target-margin",
        Parameter::TargetCnBeta => "--target-cn-beta",
        Parameter::TargetClBeta => "--target-cl-beta",
        Parameter::Threads => "--threads",
        Parameter::EnergyMargin => "--margin",
        Parameter::Percentile => "--robust-percentile",
        Parameter::Amplitude => "--amplitude",
        Parameter::RrdLog => "--rrd",
        Parameter::StaticMarginMin => "--margin-min",
        Parameter::StaticMarginMax => "--margin-max",
        Parameter::SpiralDoublingMin => "--spiral-doubling",
        Parameter::CnBetaMin => "--cn-beta-min",
    }
}

/// The error as the user reads it: a parameter error names its flag.
fn describe(e: &Error) -> String {
    match e {
        Error::OutOfRange { parameter, .. } => format!("{}: {e}", flag(*parameter)),
        Error::Output { role, source } => format!("{}: {}", role_flag(*role), describe(source)),
        Error::Flight {
            file,
            flight,
            source,
        } => {
            format!("{}: {flight}: {}", file.display(), describe(source))
        }
        _ => e.to_string(),
    }
}

/// The subcommand being run, for the flags of output roles.
static SUBCOMMAND: std::sync::OnceLock<&'static str> = std::sync::OnceLock::new();

/// The running subcommand's name.
fn command() -> &'static str {
    SUBCOMMAND.get().copied().unwrap_or("")
}

/// The flag of an output role in the running subcommand.
fn role_flag(role: app::OutputRole) -> &'static str {
    use app::OutputRole as R;
    let command = command();
    match role {
        R::TrajectoryCsv => "--csv",
        R::FigureFolder if command == "fly" => "--plot",
        R::FigureFolder => "--plot-dir",
        R::Figure if command == "montecarlo" => "--hist",
        R::Figure => "--plot",
        R::LogFolder => "--log",
        R::Mcap => "--mcap",
        R::Rrd => "--rrd",
        R::CourseFile if command == "optimize" => "--course",
        R::CourseFile | R::DesignFile | R::ReportFolder | R::ManPage => "--output",
        R::PlacedDesign => "--design-output",
        R::History => "--history",
        R::Population => "--population-output",
        R::MachUpXFolder => "--export-machupx",
    }
}

fn run(cli: Cli) -> Result<(), Error> {
    let _ = SUBCOMMAND.set(cli.command.name());
    match cli.command {
        Command::Fly(a) => commands::run_fly(a),
        Command::Modes {
            files,
            gravity,
            density,
            cm0,
            plot,
            json,
        } => commands::run_modes(
            app::ModesRequest {
                files,
                options: ModesOptions {
                    gravity,
                    density,
                    cm0: cm0.into(),
                },
                plot,
            },
            json,
        ),
        Command::Polar(args) => commands::run_polar(args),
        Command::Score { paths, csv, json } => commands::run_score(paths, csv, json),
        Command::Crosscheck {
            file,
            trim,
            amplitude,
            atmosphere,
            stall,
            plot_dir,
            log,
            json,
        } => commands::run_crosscheck(
            app::CrosscheckRequest {
                file,
                options: linear::CrosscheckOptions {
                    trim: trim.into(),
                    amplitude: amplitude.0,
                    density: match atmosphere {
                        Some(Atmosphere::Standard) => DensityChoice::Standard,
                        Some(Atmosphere::Constant) | None => DensityChoice::Constant,
                    },
                    stall,
                    ..Default::default()
                },
                plot_dir,
                log_folder: log.then(|| PathBuf::from("logs")),
            },
            json,
        ),
        Command::Sweep {
            files,
            energy,
            tol,
            margin,
            robust_percentile,
            robust_runs,
            seed,
            plot,
            json,
        } => commands::run_sweep(
            app::SweepRequest {
                files,
                options: tools::SweepOptions {
                    grid: energy.0,
                    tol: tol.0,
                    margin: margin.0,
                    gust: robust_percentile.map(|p| tools::GustCriterion {
                        percentile: p,
                        runs: robust_runs,
                        seed,
                        method: tools::MONTECARLO_METHOD,
                    }),
                },
                plot,
            },
            json,
        ),
        Command::Montecarlo {
            files,
            runs,
            seed,
            energy,
            threads,
            rtol,
            bank_limit,
            hist,
            json,
        } => commands::run_montecarlo(
            app::MontecarloRequest {
                files,
                runs,
                seed,
                energy,
                threads,
                rtol: rtol.0,
                bank_limit_deg: bank_limit,
                histogram: hist,
                // Ctrl-C ends the process (signals.rs): the token stays unset.
                control: Default::default(),
            },
            json,
        ),
        Command::Design {
            file,
            output,
            elements,
            json,
            export_machupx,
            steps,
            steps_output,
        } => commands::run_design(
            app::DesignRequest {
                file,
                elements,
                steps: steps.steps.then(|| requests::step_targets(steps)),
                course_output: output,
                design_output: steps_output.design_output,
                machupx_folder: export_machupx,
                spread: !json,
            },
            json,
        ),
        Command::Optimize(a) => commands::run_optimize(a),
        Command::Report {
            baseline,
            design,
            output,
        } => commands::run_report(baseline, design, output),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "glidersim", &mut script);
            out!("{}", String::from_utf8_lossy(&script));
            Ok(())
        }
        Command::Man { output } => {
            let mut page = Vec::new();
            clap_mangen::Man::new(Cli::command())
                .render(&mut page)
                .map_err(|e| Error::Invalid(format!("cannot render the man page: {e}")))?;
            match output {
                Some(p) => {
                    app::check_outputs(&[], &[(app::OutputRole::ManPage, &p)], &[])?;
                    gio::write_atomic(&p, &page)
                }
                None => {
                    out!("{}", String::from_utf8_lossy(&page));
                    Ok(())
                }
            }
        }
    }
}
