//! Competition tools: score a field of gliders under the rules (handout Section I), sweep the
//! launch energy for the longest range, and fly Monte Carlo flights through gusts.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;

use crate::design::{RuleId, FOAM_SHEET_AREA};
use crate::error::{Error, Parameter, Result};
use crate::model::aircraft::Glider;
use crate::model::wind::{GustField, Wind};
use crate::sim::dynamics::{body_to_earth, idx, quaternion_to_euler, unit_quaternion};
use crate::sim::flight::{
    competition_flight, fly_in_wind, time_limit, Flight, FlightOptions, FlightSummary,
};
use crate::sim::integration::Method;
use crate::sim::launch::{
    check_energy, check_given_energy, launch_state, resolve_energy, MAX_LAUNCH_ENERGY,
};
use crate::tools::control::Control;

/// Outcome of one rule check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Passed,
    Failed,
    /// The file lacks the data to check it.
    Unchecked,
}

/// One rule and its outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleCheck {
    /// Which rule (not serialized: `rule` is its text).
    #[serde(skip)]
    pub id: RuleId,
    pub rule: String,
    pub status: Status,
    pub reason: String,
}

/// Rule checks a glider file allows (handout Sections I.A-I.C).
pub fn rule_checks(glider: &Glider) -> Vec<RuleCheck> {
    let mut out = Vec::new();
    let energy = glider.launch_energy.unwrap_or(MAX_LAUNCH_ENERGY);
    out.push(match check_energy(energy) {
        Ok(()) => RuleCheck {
            id: RuleId::LaunchEnergy,
            rule: "launch kinetic energy at most 20 ft-lbf (I.C)".into(),
            status: Status::Passed,
            reason: match glider.launch_energy {
                Some(e) => format!("{e} ft-lbf from aircraft.launch_kinetic_energy[ft-lbf]"),
                None => "no energy in the file: flown at the 20 ft-lbf maximum".into(),
            },
        },
        Err(reason) => RuleCheck {
            id: RuleId::LaunchEnergy,
            rule: "launch kinetic energy at most 20 ft-lbf (I.C)".into(),
            status: Status::Failed,
            reason,
        },
    });
    out.push(RuleCheck {
        id: RuleId::Launch,
        rule: "launch from 50 ft at 0 deg angle of attack and elevation (I.C)".into(),
        status: Status::Passed,
        reason: "set by the simulator".into(),
    });
    let controls: Vec<String> = glider
        .control_derivatives
        .iter()
        .filter(|(_, v)| *v != 0.0)
        .map(|(p, v)| format!("{p} = {v}"))
        .collect();
    out.push(if controls.is_empty() {
        RuleCheck {
            id: RuleId::NoControlSurfaces,
            rule: "no control surfaces (I.B)".into(),
            status: Status::Passed,
            reason: "every control derivative is zero".into(),
        }
    } else {
        RuleCheck {
            id: RuleId::NoControlSurfaces,
            rule: "no control surfaces (I.B)".into(),
            status: Status::Failed,
            reason: format!("non-zero control derivatives: {}", controls.join(", ")),
        }
    });
    out.push(if glider.wing_area > FOAM_SHEET_AREA {
        RuleCheck {
            id: RuleId::FoamSheet,
            rule: "lifting surfaces from one 9 ft^2 foam sheet (I.A)".into(),
            status: Status::Failed,
            reason: format!("the main wing alone is {} ft^2", glider.wing_area),
        }
    } else {
        RuleCheck {
            id: RuleId::FoamSheet,
            rule: "lifting surfaces from one 9 ft^2 foam sheet (I.A)".into(),
            status: Status::Unchecked,
            reason: format!(
                "the file gives only the main wing area ({} ft^2); the tail areas are not in it",
                glider.wing_area
            ),
        }
    });
    for (id, rule, why) in [
        (
            RuleId::Airfoils,
            "NACA 2412 or 0012 airfoils (I.B)",
            "the file has no airfoil data",
        ),
        (
            RuleId::Structure,
            "aspect-ratio structural limit, Eq. 1 (I.B)",
            "needs wing and fuselage weights and thickness, which the file does not give",
        ),
        (
            RuleId::BallastInTube,
            "ballast within the fuselage tube (I.B)",
            "the file has no geometry",
        ),
    ] {
        out.push(RuleCheck {
            id,
            rule: rule.into(),
            status: Status::Unchecked,
            reason: why.into(),
        });
    }
    out
}

/// One entry of a scored field.
#[derive(Debug, Clone, Serialize)]
pub struct Entry {
    /// 1-based rank among qualified entries; none when disqualified.
    pub rank: Option<usize>,
    pub name: String,
    pub file: String,
    pub disqualified: bool,
    /// Why it was disqualified.
    pub reason: Option<String>,
    pub range_ft: Option<f64>,
    pub flight_time_s: Option<f64>,
    pub launch_energy_ft_lbf: Option<f64>,
    pub launch_airspeed_ft_s: Option<f64>,
    pub rules: Vec<RuleCheck>,
}

/// The `*.json` files of a folder, or the given files, in a stable order.
pub fn collect_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|source| Error::Io {
                    file: p.clone(),
                    source,
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "json"))
                .collect();
            files.sort();
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

fn score_one(path: &Path, opts: &FlightOptions) -> Entry {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dq = |name: String, reason: String, rules: Vec<RuleCheck>| Entry {
        rank: None,
        name,
        file: path.display().to_string(),
        disqualified: true,
        reason: Some(reason),
        range_ft: None,
        flight_time_s: None,
        launch_energy_ft_lbf: None,
        launch_airspeed_ft_s: None,
        rules,
    };
    // A design file is converted in memory, and its geometry decides the rules a course file
    // leaves unchecked.
    let input = crate::model::read_input(path).and_then(|t| crate::design::parse_input(&t, path));
    let (glider, design_rules) = match input {
        Ok(crate::design::Input::Design(d)) => match crate::design::derive(&d).and_then(|r| {
            let g = r.glider(path)?;
            Ok((g, r.rules))
        }) {
            Ok((g, rules)) => (g, Some(rules)),
            Err(e) => return dq(stem, format!("unusable design: {e}"), Vec::new()),
        },
        Ok(crate::design::Input::Course(g)) => (g, None),
        Err(e) => return dq(stem, format!("unreadable file: {e}"), Vec::new()),
    };
    let mut rules = rule_checks(&glider);
    if let Some(design_rules) = design_rules {
        // The geometric rules replace what the course file could not check.
        rules.retain(|r| r.status != Status::Unchecked && r.id != RuleId::FoamSheet);
        rules.extend(design_rules.into_iter().map(|r| RuleCheck {
            id: r.id,
            rule: r.rule,
            status: if r.passed {
                Status::Passed
            } else {
                Status::Failed
            },
            reason: format!("{} (margin {:.4} {})", r.detail, r.margin, r.unit),
        }));
    }
    if let Some(failed) = rules.iter().find(|r| r.status == Status::Failed) {
        return dq(
            glider.name.clone(),
            format!("{}: {}", failed.rule, failed.reason),
            rules,
        );
    }
    let result = resolve_energy(None, &glider)
        .and_then(|e| Ok((e, competition_flight(&glider, e, opts)?.1)));
    match result {
        Ok((e, s)) => Entry {
            rank: None,
            name: glider.name.clone(),
            file: path.display().to_string(),
            disqualified: false,
            // A flight that ends behind the launch point scores its range as negative, so it
            // ranks below every forward flight instead of by |range|.
            reason: s.landed_behind_launch.then(|| {
                format!(
                    "landed {:.3} ft behind the launch point: its range counts as negative",
                    -s.downrange_ft
                )
            }),
            range_ft: Some(if s.landed_behind_launch {
                -s.range_ft
            } else {
                s.range_ft
            }),
            flight_time_s: Some(s.flight_time_s),
            launch_energy_ft_lbf: Some(e.energy),
            launch_airspeed_ft_s: Some(s.launch_airspeed_ft_s),
            rules,
        },
        Err(err) => dq(
            glider.name.clone(),
            format!("the flight failed: {err}"),
            rules,
        ),
    }
}

/// Fly every file under the rules and rank them: by range (longest first), ties broken by
/// flight time (longer first), then name, then file path; disqualified entries last.
pub fn score(files: &[PathBuf], opts: &FlightOptions) -> Vec<Entry> {
    let mut entries: Vec<Entry> = files.par_iter().map(|p| score_one(p, opts)).collect();
    entries.sort_by(|a, b| {
        a.disqualified
            .cmp(&b.disqualified)
            .then(
                b.range_ft
                    .unwrap_or(0.0)
                    .total_cmp(&a.range_ft.unwrap_or(0.0)),
            )
            .then(
                b.flight_time_s
                    .unwrap_or(0.0)
                    .total_cmp(&a.flight_time_s.unwrap_or(0.0)),
            )
            .then(a.name.cmp(&b.name))
            .then(a.file.cmp(&b.file))
    });
    for (i, e) in entries.iter_mut().filter(|e| !e.disqualified).enumerate() {
        e.rank = Some(i + 1);
    }
    entries
}

/// The scored field as CSV.
pub fn score_csv(entries: &[Entry]) -> String {
    let mut s = String::from("rank,name,file,range_ft,flight_time_s,launch_energy_ft_lbf,launch_airspeed_ft_s,status,reason,unchecked_rules\n");
    let o = |x: Option<f64>| x.map(|v| format!("{v:.6}")).unwrap_or_default();
    let q = |x: &str| format!("\"{}\"", x.replace('"', "\"\""));
    for e in entries {
        let unchecked: Vec<&str> = e
            .rules
            .iter()
            .filter(|r| r.status == Status::Unchecked)
            .map(|r| r.rule.as_str())
            .collect();
        s += &format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            e.rank.map(|r| r.to_string()).unwrap_or_else(|| "DQ".into()),
            q(&e.name),
            q(&e.file),
            o(e.range_ft),
            o(e.flight_time_s),
            o(e.launch_energy_ft_lbf),
            o(e.launch_airspeed_ft_s),
            if e.disqualified {
                "disqualified"
            } else {
                "scored"
            },
            q(e.reason.as_deref().unwrap_or("")),
            q(&unchecked.join("; ")),
        );
    }
    s
}

/// Range and time at one launch energy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepPoint {
    pub energy_ft_lbf: f64,
    pub range_ft: f64,
    pub flight_time_s: f64,
    pub stalled: bool,
    /// Whether the glider flew backwards at some step (a loop over the top, or a stall that
    /// fell back): negative downrange velocity.
    pub looped: bool,
}

impl SweepPoint {
    /// A flight that neither stalls nor loops.
    pub fn clean(&self) -> bool {
        !self.stalled && !self.looped
    }
}

/// A flight of a sweep or a Monte Carlo run that failed, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepFailure {
    pub energy_ft_lbf: f64,
    pub error: String,
}

/// Smallest refinement tolerance of a sweep [ft-lbf]. Below it the search only resolves the
/// integration error: the range is computed to about 1e-8 ft, and near the cliff the range
/// changes by hundreds of feet per ft-lbf, so 1e-6 ft-lbf already locates the edge to well
/// under a foot of range, in about 20 golden-section steps from a 0.5 ft-lbf bracket (each
/// step shrinks the bracket by 0.618). A tolerance at rounding level (1e-300) never closes.
pub const MIN_SWEEP_TOLERANCE: f64 = 1e-6;

/// Most energies a sweep grid may hold: 10,000 flights (about 10 s on two cores; the grid
/// and its results are a few MB).
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// The margin a robust launch energy keeps below the cliff.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Margin {
    /// In ft-lbf.
    FtLbf(f64),
    /// In percent of the cliff energy.
    Percent(f64),
}

impl Margin {
    /// The margin in ft-lbf below a cliff at `cliff` ft-lbf.
    pub fn ft_lbf(&self, cliff: f64) -> f64 {
        match *self {
            Margin::FtLbf(m) => m,
            Margin::Percent(p) => p / 100.0 * cliff,
        }
    }
}

impl Default for Margin {
    /// 5% of the cliff energy (0.5 ft-lbf at the baseline's 10.0 ft-lbf): in 2 ft/s gusts the
    /// baseline stalls in 4.7% of 1,000 flights at 9.9 ft-lbf and in 0.2% at 9.4, whose p5
    /// range is 282 ft against 176 ft.
    fn default() -> Self {
        Margin::Percent(5.0)
    }
}

/// The optional gusty criterion of a sweep: the energy that maximizes a low percentile of the
/// Monte Carlo range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustCriterion {
    /// The percentile (0-100) to maximize, e.g. 10.
    pub percentile: f64,
    /// Monte Carlo flights at each energy tried (the same seeds at every energy, so the
    /// comparison between energies is not blurred by different gusts).
    pub runs: usize,
    pub seed: u64,
    /// Integrator of the gusty flights.
    pub method: Method,
}

/// Options of [`sweep_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// MIN:MAX:STEP [ft-lbf].
    pub grid: (f64, f64, f64),
    /// Refinement tolerance of the best energy and of the cliff [ft-lbf].
    pub tol: f64,
    pub margin: Margin,
    pub gust: Option<GustCriterion>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            grid: (0.5, 20.0, 0.5),
            tol: 1e-4,
            margin: Margin::default(),
            gust: None,
        }
    }
}

/// Where the flight starts to stall or loop, bracketed to the sweep tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cliff {
    /// The lowest energy found that stalls or loops [ft-lbf].
    pub energy_ft_lbf: f64,
    /// The highest clean energy below it [ft-lbf] (within the tolerance).
    pub last_clean_ft_lbf: f64,
    /// Range at the last clean energy and at the cliff [ft].
    pub range_before_ft: f64,
    pub range_after_ft: f64,
}

/// The energy that maximizes a low percentile of the gusty range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GustyBest {
    pub percentile: f64,
    pub runs: usize,
    pub seed: u64,
    pub energy_ft_lbf: f64,
    /// The percentile of the range at that energy [ft].
    pub range_percentile_ft: f64,
    pub mean_range_ft: f64,
    pub stall_share: f64,
    /// Flights that failed at that energy.
    pub failed: usize,
    /// Energies tried and their percentile [ft-lbf, ft].
    pub tried: Vec<(f64, f64)>,
}

/// Result of [`sweep`].
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    pub name: String,
    pub points: Vec<SweepPoint>,
    /// The longest range, refined by a golden-section search around the best grid point.
    pub best: SweepPoint,
    /// Where the flight starts to stall or loop (none when no grid energy does).
    pub cliff: Option<Cliff>,
    /// The margin asked for, and its value in ft-lbf below the cliff.
    pub margin: Margin,
    pub margin_ft_lbf: Option<f64>,
    /// The longest clean range at or below the cliff minus the margin (the best point itself
    /// when there is no cliff); none when no energy flown flies clean (every one stalls or
    /// loops): then no energy is recommended.
    pub robust: Option<SweepPoint>,
    /// The energy maximizing a low percentile of the gusty range, when asked for.
    pub gusty: Option<GustyBest>,
    /// Set when the best energy lies within the margin of the cliff (or on a flight that
    /// stalls or loops).
    pub warning: Option<String>,
    /// Flights that failed; the sweep goes on without them.
    pub failures: Vec<SweepFailure>,
    /// Flights flown, refinement included.
    pub flights: usize,
    /// Refinement tolerance [ft-lbf].
    pub tol: f64,
}

/// Fly the competition launch at one energy.
pub fn flight_at(glider: &Glider, energy: f64, opts: &FlightOptions) -> Result<FlightSummary> {
    Ok(competition_flight(glider, energy, opts)?.1)
}

/// The calm competition flight at one energy as a sweep point.
pub fn point(glider: &Glider, energy: f64, opts: &FlightOptions) -> Result<SweepPoint> {
    Ok(costed_point(glider, energy, opts)?.0)
}

/// [`point`] and the right-hand-side evaluations its flight took.
fn costed_point(glider: &Glider, energy: f64, opts: &FlightOptions) -> Result<(SweepPoint, u64)> {
    let (f, s) = competition_flight(glider, energy, opts)?;
    Ok((
        SweepPoint {
            energy_ft_lbf: energy,
            range_ft: s.range_ft,
            flight_time_s: s.flight_time_s,
            stalled: s.stalled,
            looped: f.flew_backwards(),
        },
        f.solution.stats.rhs_evaluations,
    ))
}

/// Budget of a sweep's calm flights, in right-hand-side evaluations of the equations of
/// motion (the gusty criterion's Monte Carlo flights are not counted). The baseline's whole
/// default sweep, 76 flights of about 12,000-15,000 evaluations each, takes about 1.1 million
/// (about a second); a stiff glider whose every flight needs hundreds of thousands of tiny
/// steps took 397 s for one sweep. At 60 million (about 50 baseline sweeps, roughly a minute)
/// the sweep stops, with an error that says so, instead of running for many minutes. One
/// flight is bounded on its own by the integrator's step limit (a million steps).
pub const SWEEP_EVALUATION_BUDGET: u64 = 60_000_000;

/// Check a sweep's grid and tolerance: 0 < MIN <= MAX <= 20, STEP > 0, at most
/// [`MAX_SWEEP_POINTS`] energies; the tolerance finite and at least [`MIN_SWEEP_TOLERANCE`].
pub fn check_sweep(grid: (f64, f64, f64), tol: f64) -> Result<Vec<f64>> {
    let (lo, hi, step) = grid;
    let text = format!("{lo}:{hi}:{step}");
    if !(lo > 0.0 && hi >= lo && step > 0.0 && hi.is_finite() && step.is_finite()) {
        return Err(Error::out_of_range(
            Parameter::EnergyGrid,
            text,
            "needs 0 < MIN <= MAX and STEP > 0, all finite",
        ));
    }
    if hi > MAX_LAUNCH_ENERGY {
        return Err(Error::out_of_range(
            Parameter::EnergyGrid,
            text,
            format!("MAX exceeds the rule limit of {MAX_LAUNCH_ENERGY} ft-lbf"),
        ));
    }
    let count = ((hi - lo) / step + 1e-9).floor() + 1.0;
    if count > MAX_SWEEP_POINTS as f64 {
        return Err(Error::out_of_range(
            Parameter::EnergyGrid,
            text,
            format!(
                "would fly {count:.0} energies; at most {MAX_SWEEP_POINTS} (use a larger STEP, and --tol for precision)"
            ),
        ));
    }
    if !(tol.is_finite() && tol >= MIN_SWEEP_TOLERANCE) {
        return Err(Error::out_of_range(
            Parameter::SweepTolerance,
            format!("{tol:e}"),
            format!(
                "must be a finite number of at least {MIN_SWEEP_TOLERANCE:e} ft-lbf (finer only resolves the integration error, and a bracket at rounding level never closes)"
            ),
        ));
    }
    let n = count as usize;
    Ok((0..n).map(|k| (lo + k as f64 * step).min(hi)).collect())
}

/// Range against launch energy on the grid MIN:MAX:STEP (within the 20 ft-lbf rule), then a
/// golden-section search on the two grid intervals around the best point, to `tol` ft-lbf.
/// Range can fall off a cliff where a faster launch makes the glider loop and stall: the
/// search then converges on the edge of the cliff from the side that flies. See
/// [`sweep_with`] for the cliff, the robust energy and the gusty criterion.
pub fn sweep(
    glider: &Glider,
    grid: (f64, f64, f64),
    tol: f64,
    opts: &FlightOptions,
) -> Result<Sweep> {
    sweep_with(
        glider,
        &SweepOptions {
            grid,
            tol,
            ..Default::default()
        },
        opts,
    )
}

/// The sweep of [`sweep`], and beside the best calm energy:
/// - the cliff: scanning the grid up from the best point (down when the best flight itself
///   stalls or loops) to the first change between clean and not, bisected to `tol`;
/// - the robust energy: the longest range at or below cliff - margin (golden-section refined
///   on the grid interval under that limit), with a warning when the best energy lies within
///   the margin of the cliff;
/// - optionally the energy maximizing a low percentile of the gusty Monte Carlo range.
///
/// A flight that fails is reported in `failures` with its energy and error, and left out.
pub fn sweep_with(glider: &Glider, so: &SweepOptions, opts: &FlightOptions) -> Result<Sweep> {
    sweep_with_budget(glider, so, opts, SWEEP_EVALUATION_BUDGET)
}

/// [`sweep_with`] with the budget of its calm flights in right-hand-side evaluations
/// (default [`SWEEP_EVALUATION_BUDGET`]): once the flights flown have spent it, no more fly
/// and the sweep is an error that says so.
pub fn sweep_with_budget(
    glider: &Glider,
    so: &SweepOptions,
    opts: &FlightOptions,
    budget: u64,
) -> Result<Sweep> {
    let energies = check_sweep(so.grid, so.tol)?;
    {
        let (Margin::FtLbf(m) | Margin::Percent(m)) = so.margin;
        let percent = matches!(so.margin, Margin::Percent(_));
        if !(m.is_finite() && m >= 0.0 && (!percent || m < 100.0)) {
            return Err(Error::out_of_range(
                Parameter::EnergyMargin,
                m,
                if percent {
                    "must be a percentage in [0, 100)"
                } else {
                    "must be a finite energy of at least 0 ft-lbf"
                },
            ));
        }
    }
    if let Some(gc) = &so.gust {
        check_gust_criterion(gc)?;
    }
    let tol = so.tol;
    let failures = std::sync::Mutex::new(Vec::new());
    let flights = std::sync::atomic::AtomicUsize::new(0);
    let spent = std::sync::atomic::AtomicU64::new(0);
    let over_budget = || spent.load(std::sync::atomic::Ordering::Relaxed) >= budget;
    // One flight; a failure is recorded and yields None. Past the budget nothing more flies.
    let fly = |e: f64| -> Option<SweepPoint> {
        if over_budget() {
            return None;
        }
        flights.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        match costed_point(glider, e, opts) {
            Ok((p, cost)) => {
                spent.fetch_add(cost, std::sync::atomic::Ordering::Relaxed);
                Some(p)
            }
            Err(err) => {
                failures
                    .lock()
                    .expect("no panics hold it")
                    .push(SweepFailure {
                        energy_ft_lbf: e,
                        error: err.to_string(),
                    });
                None
            }
        }
    };
    let grid: Vec<Option<SweepPoint>> = energies.par_iter().map(|&e| fly(e)).collect();
    let budget_error = || {
        let n = flights.load(std::sync::atomic::Ordering::Relaxed);
        let used = spent.load(std::sync::atomic::Ordering::Relaxed);
        Error::Invalid(format!(
            "the sweep stopped after {n} flights: they took {used} evaluations of the equations of motion ({} per flight), past the sweep's budget of {budget} (the default {SWEEP_EVALUATION_BUDGET} is about 50 baseline sweeps, a minute); the glider is stiff (its flights need very small steps). Sweep fewer energies (a coarser energy grid) or fly single energies",
            used / n.max(1) as u64
        ))
    };
    if over_budget() {
        return Err(budget_error());
    }
    let points: Vec<SweepPoint> = grid.iter().flatten().copied().collect();
    let Some(k) = (0..grid.len())
        .filter(|&i| grid[i].is_some())
        .max_by(|&a, &b| {
            let r = |i: usize| grid[i].map(|p| p.range_ft).unwrap_or(f64::NEG_INFINITY);
            r(a).total_cmp(&r(b))
        })
    else {
        let f = failures.into_inner().expect("no panics hold it");
        return Err(Error::Invalid(format!(
            "every flight of the sweep failed; at {} ft-lbf: {}",
            f[0].energy_ft_lbf, f[0].error
        )));
    };
    // Golden-section refinement of the maximum of range on [a, b], keeping the best flight.
    let refine = |a: f64, b: f64, start: SweepPoint| -> SweepPoint {
        let mut best = start;
        if b > a {
            let _ = crate::numeric::golden_section_max(
                |e| {
                    let r = match fly(e) {
                        Some(p) => {
                            if p.range_ft > best.range_ft {
                                best = p;
                            }
                            p.range_ft
                        }
                        None => f64::NEG_INFINITY,
                    };
                    Ok::<f64, Error>(r)
                },
                a,
                b,
                tol,
            );
        }
        best
    };
    let best = refine(
        energies[k.saturating_sub(1)],
        energies[(k + 1).min(energies.len() - 1)],
        grid[k].expect("k has a flight"),
    );

    // The cliff: from the best grid point towards the first change of "clean".
    let clean_at_best = grid[k].expect("k has a flight").clean();
    let neighbour = |from: usize, up: bool| -> Option<usize> {
        let mut i = from;
        loop {
            i = if up {
                i.checked_add(1)?
            } else {
                i.checked_sub(1)?
            };
            if i >= grid.len() {
                return None;
            }
            if let Some(p) = grid[i] {
                if p.clean() != clean_at_best {
                    return Some(i);
                }
            }
        }
    };
    let cliff = neighbour(k, clean_at_best).map(|j| {
        // Bracket [clean, not clean] on the energy axis.
        let (mut lo, mut hi) = if clean_at_best {
            let below = (k..j).rev().find_map(|i| grid[i]).expect("k is clean");
            (below, grid[j].expect("j has a flight"))
        } else {
            let above = (j + 1..=k).find_map(|i| grid[i]).expect("k is not clean");
            (grid[j].expect("j has a flight"), above)
        };
        while hi.energy_ft_lbf - lo.energy_ft_lbf > tol {
            let e = 0.5 * (lo.energy_ft_lbf + hi.energy_ft_lbf);
            match fly(e) {
                Some(p) if p.clean() => lo = p,
                Some(p) => hi = p,
                // A failed flight is not a clean one.
                None => {
                    hi = SweepPoint {
                        energy_ft_lbf: e,
                        range_ft: f64::NAN,
                        flight_time_s: f64::NAN,
                        stalled: true,
                        looped: true,
                    }
                }
            }
        }
        Cliff {
            energy_ft_lbf: hi.energy_ft_lbf,
            last_clean_ft_lbf: lo.energy_ft_lbf,
            range_before_ft: lo.range_ft,
            range_after_ft: hi.range_ft,
        }
    });
    // A cliff below the best point (the best flight stalls or loops) still bounds the robust
    // energy: it is the energy where clean flight ends.
    let margin_ft_lbf = cliff.map(|c| so.margin.ft_lbf(c.last_clean_ft_lbf));
    let robust_or_best = match (cliff, margin_ft_lbf) {
        (Some(c), Some(m)) => {
            let limit = c.last_clean_ft_lbf - m;
            if best.energy_ft_lbf <= limit && best.clean() {
                best
            } else if limit < so.grid.0.min(c.last_clean_ft_lbf) || limit <= 0.0 {
                // Nothing flies below the margin: the lowest clean energy is all there is.
                fly(c.last_clean_ft_lbf.min(so.grid.0).max(1e-3)).unwrap_or(best)
            } else {
                let at_limit = fly(limit);
                let below: Vec<SweepPoint> = points
                    .iter()
                    .copied()
                    .filter(|p| p.energy_ft_lbf <= limit)
                    .chain(at_limit)
                    .collect();
                let top = below
                    .iter()
                    .copied()
                    .max_by(|a, b| a.range_ft.total_cmp(&b.range_ft))
                    .unwrap_or(best);
                if top.energy_ft_lbf == limit {
                    top
                } else {
                    let a = (top.energy_ft_lbf - so.grid.2).max(so.grid.0);
                    let b = (top.energy_ft_lbf + so.grid.2).min(limit);
                    refine(a, b, top)
                }
            }
        }
        _ => best,
    };
    // Only a clean flight is recommended: when every energy stalls or loops there is none.
    let robust = Some(robust_or_best).filter(|p| p.clean());
    let warning = match (cliff, margin_ft_lbf, robust) {
        (_, _, None) if points.iter().all(|p| !p.clean()) => Some(format!(
            "no energy flies clean: every one of the {} grid energies from {} to {} ft-lbf that flew stalls or loops, so no robust energy is recommended",
            points.len(),
            so.grid.0,
            so.grid.1
        )),
        (_, _, None) => Some(
            "no clean flight keeps the margin below the cliff, so no robust energy is recommended"
                .into(),
        ),
        (Some(c), Some(m), Some(robust))
            if best.energy_ft_lbf > c.last_clean_ft_lbf - m || !best.clean() =>
        {
            Some(format!(
                "the best calm energy {:.4} ft-lbf lies within the margin of {:.4} ft-lbf of the cliff at {:.4} ft-lbf (where the flight starts to stall or loop): a faster launch or a gust puts it over the edge; {:.4} ft-lbf keeps the margin ({:.2} ft against {:.2} ft)",
                best.energy_ft_lbf,
                m,
                c.energy_ft_lbf,
                robust.energy_ft_lbf,
                robust.range_ft,
                best.range_ft
            ))
        }
        _ => None,
    };
    if over_budget() {
        return Err(budget_error());
    }
    let gusty = match &so.gust {
        Some(gc) => Some(gusty_best(glider, &points, best, cliff, gc, tol, opts)?),
        None => None,
    };
    let mut failures = failures.into_inner().expect("no panics hold it");
    failures.sort_by(|a, b| a.energy_ft_lbf.total_cmp(&b.energy_ft_lbf));
    Ok(Sweep {
        name: glider.name.clone(),
        points,
        best,
        cliff,
        margin: so.margin,
        margin_ft_lbf,
        robust,
        gusty,
        warning,
        failures,
        flights: flights.into_inner(),
        tol,
    })
}

/// Check a sweep's gusty criterion: a percentile in [0, 100] and 1..=[`MAX_RUNS`] flights.
fn check_gust_criterion(gc: &GustCriterion) -> Result<()> {
    if !(gc.percentile.is_finite() && (0.0..=100.0).contains(&gc.percentile)) {
        return Err(Error::out_of_range(
            Parameter::Percentile,
            gc.percentile,
            "must be in [0, 100]",
        ));
    }
    if gc.runs == 0 || gc.runs > MAX_RUNS {
        return Err(Error::out_of_range(
            Parameter::Runs,
            gc.runs,
            format!("must be 1..={MAX_RUNS}"),
        ));
    }
    Ok(())
}

/// The energy that maximizes the `percentile` of the gusty range: the grid energies up to the
/// cliff (or the best energy), then a golden-section search (to 0.01 ft-lbf or `tol`) on the
/// intervals beside the best of them. Every energy flies the same seeds.
fn gusty_best(
    glider: &Glider,
    points: &[SweepPoint],
    best: SweepPoint,
    cliff: Option<Cliff>,
    gc: &GustCriterion,
    tol: f64,
    opts: &FlightOptions,
) -> Result<GustyBest> {
    check_gust_criterion(gc)?;
    let top = cliff.map(|c| c.energy_ft_lbf).unwrap_or(best.energy_ft_lbf);
    let gust_opts = FlightOptions {
        method: gc.method,
        ..*opts
    };
    let eval = |e: f64| -> Result<(f64, MonteCarlo)> {
        let mc = montecarlo(glider, e, gc.runs, gc.seed, &gust_opts, &|| {})?;
        let mut r: Vec<f64> = mc.runs.iter().map(|r| r.range_ft).collect();
        r.sort_by(f64::total_cmp);
        Ok((percentile(&r, gc.percentile), mc))
    };
    let mut tried: Vec<(f64, f64)> = Vec::new();
    let best_mc: std::cell::RefCell<Option<(f64, f64, MonteCarlo)>> = Default::default();
    let consider = |e: f64, tried: &mut Vec<(f64, f64)>| -> Result<f64> {
        let (q, mc) = match eval(e) {
            Ok(x) => x,
            // Every flight failed at this energy: it cannot be the robust one.
            Err(Error::AllFlightsFailed { .. }) => return Ok(f64::NEG_INFINITY),
            Err(e) => return Err(e),
        };
        tried.push((e, q));
        let mut b = best_mc.borrow_mut();
        if b.as_ref().is_none_or(|b| q > b.1) {
            *b = Some((e, q, mc));
        }
        Ok(q)
    };
    let coarse: Vec<f64> = points
        .iter()
        .map(|p| p.energy_ft_lbf)
        .filter(|&e| e <= top)
        .chain([top.min(MAX_LAUNCH_ENERGY)])
        .collect();
    for &e in &coarse {
        consider(e, &mut tried)?;
    }
    let Some(e0) = best_mc.borrow().as_ref().map(|b| b.0) else {
        return Err(Error::Invalid(
            "every gusty flight of the percentile search failed".into(),
        ));
    };
    let step = coarse.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let (a, b) = ((e0 - step).max(coarse[0]), (e0 + step).min(top));
    if b > a {
        crate::numeric::golden_section_max(|e| consider(e, &mut tried), a, b, tol.max(0.01))?;
    }
    let (energy, q, mc) = best_mc.into_inner().expect("set above");
    tried.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(GustyBest {
        percentile: gc.percentile,
        runs: gc.runs,
        seed: gc.seed,
        energy_ft_lbf: energy,
        range_percentile_ft: q,
        mean_range_ft: mc.range_ft.mean,
        stall_share: mc.stall_share,
        failed: mc.failures.len(),
        tried,
    })
}

/// Statistics of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampleStats {
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub std_dev: f64,
    pub p5: f64,
    pub p10: f64,
    pub p50: f64,
    pub p95: f64,
    pub min: f64,
    pub max: f64,
}

/// Percentile p (0-100) of sorted data, linear between order statistics. A p outside
/// [0, 100] is clamped to it and NaN data or p give NaN (callers check p); no
/// data gives NaN.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() || p.is_nan() {
        return f64::NAN;
    }
    let x = p.clamp(0.0, 100.0) / 100.0 * (sorted.len() - 1) as f64;
    let i = x.floor() as usize;
    let f = x - i as f64;
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

impl SampleStats {
    pub fn of(data: &[f64]) -> SampleStats {
        let n = data.len() as f64;
        let mean = data.iter().sum::<f64>() / n;
        let var = if data.len() > 1 {
            data.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let mut s = data.to_vec();
        s.sort_by(f64::total_cmp);
        SampleStats {
            mean,
            std_dev: var.sqrt(),
            p5: percentile(&s, 5.0),
            p10: percentile(&s, 10.0),
            p50: percentile(&s, 50.0),
            p95: percentile(&s, 95.0),
            min: s[0],
            max: s[s.len() - 1],
        }
    }
}

/// One Monte Carlo flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Run {
    pub index: usize,
    /// The run's gust seed: `fly --gust-seed` with it replays this flight.
    pub seed: u64,
    pub range_ft: f64,
    pub downrange_ft: f64,
    /// Positive to the right of the launch heading (east) [ft].
    pub crossrange_ft: f64,
    pub flight_time_s: f64,
    /// Heading at touchdown, wrapped to (-180, 180] [deg].
    pub final_heading_deg: f64,
    /// Largest |bank angle| over the steps [deg].
    pub max_bank_deg: f64,
    pub stalled: bool,
    /// |bank| passed the spiral limit.
    pub spiralled: bool,
    /// Touched down behind the launch point (negative downrange).
    pub landed_behind: bool,
}

/// A Monte Carlo flight that failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunFailure {
    pub index: usize,
    pub seed: u64,
    pub error: String,
}

/// Result of [`montecarlo`].
#[derive(Debug, Clone, Serialize)]
pub struct MonteCarlo {
    pub name: String,
    /// The flights that landed, in run order.
    pub runs: Vec<Run>,
    /// The flights that failed, in run order; the statistics are of the others.
    pub failures: Vec<RunFailure>,
    /// Flights asked for (runs + failures).
    pub flights: usize,
    pub seed: u64,
    pub gust_magnitude_ft_s: f64,
    pub launch_energy_ft_lbf: f64,
    pub range_ft: SampleStats,
    pub crossrange_ft: SampleStats,
    pub final_heading_deg: SampleStats,
    pub flight_time_s: SampleStats,
    /// Share of the landed flights whose |alpha| passed the stall blend angle.
    pub stall_share: f64,
    /// Share of the landed flights whose |bank| passed `spiral_bank_limit_deg`.
    pub spiral_share: f64,
    pub spiral_bank_limit_deg: f64,
    /// Share of the landed flights that touched down behind the launch point.
    pub behind_share: f64,
}

/// Default bank angle past which a Monte Carlo flight counts as spiralled [deg].
pub const SPIRAL_BANK_LIMIT_DEG: f64 = 60.0;

pub use crate::domain::MAX_RUNS;

/// The Monte Carlo default tolerance of Dop853 (rtol = atol). On 5,000 flights of
/// `baseline-10ftlbf.json` in 2 ft/s gusts, against the rtol 1e-10 solution: median range
/// error 6.5e-5 ft, 99% within 0.013 ft, 8 flights beyond 0.1 ft and one beyond 1 ft (21 ft:
/// a flight on the edge of a stall, whose outcome bifurcates; it already appears at 3e-6),
/// the same flights stall, and the mean range is within 0.005 ft, against a spread of 110 ft
/// standard deviation (a sampling error of the mean of 1.6 ft). 14% fewer evaluations than
/// 1e-6 (whose worst flight is 0.42 ft off); `--rtol` sets it per run.
pub const MONTECARLO_TOLERANCE: f64 = 1e-5;

/// The Monte Carlo's integration: Dop853 at [`MONTECARLO_TOLERANCE`] (rtol = atol).
pub const MONTECARLO_METHOD: Method = Method::Dop853 {
    rtol: MONTECARLO_TOLERANCE,
    atol: MONTECARLO_TOLERANCE,
};

/// First horizon of a flight's gust field [s]: the field is drawn this far, and four times as
/// far again whenever a flight is still airborne at the horizon (then flown again from the
/// launch with the longer field, which starts with the same events), up to the time limit.
pub const GUST_HORIZON: f64 = 128.0;

/// The gust seed of run `index`: a SplitMix64 hash of (seed, index), so every run's gusts
/// depend only on the two numbers, never on scheduling.
pub fn run_seed(seed: u64, index: usize) -> u64 {
    crate::model::wind::SplitMix64::new(seed ^ (index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
        .next_u64()
}

/// The scored competition flight at `energy` through the file's gust model drawn from
/// `gust_seed` (a run seed of [`montecarlo`], which flies exactly this): the gust field is
/// drawn to [`GUST_HORIZON`] and extended only if the flight is still airborne there, so a
/// long time limit costs nothing until a flight uses it.
pub fn gust_flight(
    glider: &Glider,
    energy: f64,
    gust_seed: u64,
    opts: &FlightOptions,
) -> Result<(Flight, FlightSummary)> {
    let f = gusty(glider, energy, gust_seed, GUST_HORIZON, opts)?;
    let s = f.summary(glider, Some(energy.into()));
    Ok((f, s))
}

/// The flight of [`gust_flight`] without its summary, its field first drawn to
/// `first_horizon` [s]. The flight does not depend on it: a field drawn further has the same
/// events up to the old horizon, and a flight still airborne at the horizon is flown again
/// with a field four times as long, so every event that starts before it lands is there.
fn gusty(
    glider: &Glider,
    energy: f64,
    gust_seed: u64,
    first_horizon: f64,
    opts: &FlightOptions,
) -> Result<Flight> {
    check_given_energy(energy)?;
    // Scored flights run to touchdown under the safety cap, not the file's total time.
    let opts = opts.scored();
    let start = launch_state(glider, energy, opts.gravity);
    let limit = time_limit(glider, &opts);
    let mut field = GustField::generate(
        glider.aero.gust_magnitude,
        first_horizon.min(limit),
        gust_seed,
    );
    loop {
        let horizon = field.horizon().min(limit);
        let o = FlightOptions {
            time_limit: Some(horizon),
            ..opts
        };
        let wind = Arc::new(field);
        match fly_in_wind(glider, &start, &o, Some(wind.clone() as Arc<dyn Wind>)) {
            // The field's horizon, not the flight's limit, stopped it: draw further and fly
            // again. The flight's error is wrapped with the file's name, so look inside.
            Err(e) if horizon < limit && stopped_by_time_limit(&e) => {
                field = wind.extended((4.0 * horizon).min(limit));
            }
            other => return other,
        }
    }
}

/// The first horizon of a Monte Carlo's gust fields [s]: 1.25 times the calm flight's time,
/// at least [`GUST_HORIZON`]. A glider that glides for minutes (the optimizer's, 290 s) would
/// otherwise fly most runs twice, to 128 s and again from the launch; the runs' outcomes do
/// not depend on it (see [`gusty`]), only the cost: one calm flight more.
fn first_gust_horizon(glider: &Glider, energy: f64, opts: &FlightOptions) -> f64 {
    competition_flight(glider, energy, opts)
        .map(|(_, s)| 1.25 * s.flight_time_s)
        .unwrap_or(GUST_HORIZON)
        .max(GUST_HORIZON)
}

/// Whether a flight ended at its time limit, directly or as the source of a
/// [`Error::Flight`].
fn stopped_by_time_limit(e: &Error) -> bool {
    match e {
        Error::TimeLimit { .. } => true,
        Error::Flight { source, .. } => stopped_by_time_limit(source),
        _ => false,
    }
}

/// Fly `runs` competition flights through independent gust fields of the file's magnitude,
/// in parallel on the current rayon pool; results are in run order. `progress` is called
/// once per finished flight (from worker threads). A flight that fails is reported in
/// `failures` (index, seed, error) and the statistics are of the rest; it is an error only
/// when every flight fails.
pub fn montecarlo(
    glider: &Glider,
    energy: f64,
    runs: usize,
    seed: u64,
    opts: &FlightOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<MonteCarlo> {
    montecarlo_with(
        glider,
        energy,
        runs,
        seed,
        SPIRAL_BANK_LIMIT_DEG,
        opts,
        progress,
    )
}

/// [`montecarlo`] with the bank angle [deg] past which a flight counts as spiralled.
pub fn montecarlo_with(
    glider: &Glider,
    energy: f64,
    runs: usize,
    seed: u64,
    spiral_bank_limit_deg: f64,
    opts: &FlightOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<MonteCarlo> {
    let control = Control::default();
    montecarlo_until(
        glider,
        energy,
        runs,
        seed,
        spiral_bank_limit_deg,
        opts,
        &control,
        progress,
    )
}

/// [`montecarlo_with`] that stops when `control` is set: no flight starts after it, and the
/// run ends with [`Error::Cancelled`] (the flights in the air when it was set land first).
#[allow(clippy::too_many_arguments)]
pub fn montecarlo_until(
    glider: &Glider,
    energy: f64,
    runs: usize,
    seed: u64,
    spiral_bank_limit_deg: f64,
    opts: &FlightOptions,
    control: &Control,
    progress: &(dyn Fn() + Sync),
) -> Result<MonteCarlo> {
    if runs == 0 || runs > MAX_RUNS {
        return Err(Error::out_of_range(
            Parameter::Runs,
            runs,
            format!("must be 1..={MAX_RUNS} (about 15 minutes of flights on two cores)"),
        ));
    }
    if !(spiral_bank_limit_deg > 0.0 && spiral_bank_limit_deg < 180.0) {
        return Err(Error::out_of_range(
            Parameter::BankLimit,
            crate::design::domains::number(spiral_bank_limit_deg),
            "must be a bank angle in (0, 180) deg (|bank| is at most 180 deg, and 0 counts every flight)",
        ));
    }
    check_given_energy(energy)?;
    opts.validate()?;
    let horizon = first_gust_horizon(glider, energy, opts);
    let outcomes: Vec<Option<std::result::Result<Run, RunFailure>>> = (0..runs)
        .into_par_iter()
        .map(|i| {
            if control.is_stopped() {
                return None;
            }
            let s = run_seed(seed, i);
            let out = gusty(glider, energy, s, horizon, opts)
                .map(|f| run_of(glider, i, s, &f, spiral_bank_limit_deg))
                .map_err(|e| RunFailure {
                    index: i,
                    seed: s,
                    error: e.to_string(),
                });
            progress();
            Some(out)
        })
        .collect();
    if outcomes.iter().any(Option::is_none) {
        return Err(Error::Cancelled {
            done: outcomes.iter().flatten().count(),
            total: runs,
        });
    }
    let mut done = Vec::with_capacity(runs);
    let mut failures = Vec::new();
    for o in outcomes.into_iter().flatten() {
        match o {
            Ok(r) => done.push(r),
            Err(f) => failures.push(f),
        }
    }
    if done.is_empty() {
        let f = &failures[0];
        return Err(Error::AllFlightsFailed {
            flights: runs,
            first: format!("run {} (gust seed {}): {}", f.index, f.seed, f.error),
        });
    }
    let n = done.len() as f64;
    let col = |f: fn(&Run) -> f64| -> SampleStats {
        SampleStats::of(&done.iter().map(f).collect::<Vec<_>>())
    };
    let share = |f: fn(&Run) -> bool| done.iter().filter(|r| f(r)).count() as f64 / n;
    Ok(MonteCarlo {
        name: glider.name.clone(),
        flights: runs,
        seed,
        gust_magnitude_ft_s: glider.aero.gust_magnitude,
        launch_energy_ft_lbf: energy,
        range_ft: col(|r| r.range_ft),
        crossrange_ft: col(|r| r.crossrange_ft),
        final_heading_deg: col(|r| r.final_heading_deg),
        flight_time_s: col(|r| r.flight_time_s),
        stall_share: share(|r| r.stalled),
        spiral_share: share(|r| r.spiralled),
        spiral_bank_limit_deg,
        behind_share: share(|r| r.landed_behind),
        runs: done,
        failures,
    })
}

/// A Monte Carlo run from its flight. Range, stall and touchdown are those of
/// [`Flight::summary`] (the same operations, so a replay with `fly --gust-seed` agrees bit for
/// bit), without its full model evaluation at every step: alpha needs only the air-relative
/// velocity.
fn run_of(glider: &Glider, index: usize, seed: u64, f: &Flight, bank_limit: f64) -> Run {
    let traj = &f.solution.trajectory;
    let stall_angle = glider.aero.stall.map(|s| s.alpha_blend);
    let mut stalled = false;
    let mut max_bank: f64 = 0.0;
    for (&t, y) in traj.times.iter().zip(&traj.states) {
        let e = unit_quaternion(y);
        max_bank = max_bank.max(quaternion_to_euler(e)[0].abs());
        if let (Some(ab), false) = (stall_angle, stalled) {
            let rot = body_to_earth(e);
            let body = nalgebra::Vector3::new(y[idx::U], y[idx::V], y[idx::W]);
            let air = match &f.model.wind {
                None => body,
                Some(w) => {
                    let pos = [y[idx::X], y[idx::Y], y[idx::Z]];
                    body - rot.transpose() * nalgebra::Vector3::from(w.velocity(t, pos))
                }
            };
            let (u, v, w) = (air.x, air.y, air.z);
            let uw2 = u * u + w * w;
            let alpha = if (u * u + v * v + w * w).sqrt() > 1e-9 && uw2 > 0.0 {
                w.atan2(u)
            } else {
                0.0
            };
            stalled = alpha.abs() > ab;
        }
    }
    let (t_end, y_end) = traj.last();
    let y0 = &traj.states[0];
    let down = y_end[idx::X] - y0[idx::X];
    let cross = y_end[idx::Y] - y0[idx::Y];
    let heading = |y: &crate::sim::dynamics::State| quaternion_to_euler(unit_quaternion(y))[2];
    let mut dpsi = (heading(&y_end) - heading(y0)).to_degrees() % 360.0;
    if dpsi > 180.0 {
        dpsi -= 360.0;
    } else if dpsi <= -180.0 {
        dpsi += 360.0;
    }
    let max_bank = max_bank.to_degrees();
    Run {
        index,
        seed,
        range_ft: down.hypot(cross),
        downrange_ft: down,
        crossrange_ft: cross,
        flight_time_s: t_end,
        final_heading_deg: dpsi,
        max_bank_deg: max_bank,
        stalled,
        spiralled: max_bank > bank_limit,
        landed_behind: down < 0.0,
    }
}

/// Most worker threads per core: the flights are CPU-bound, so more threads than cores only
/// add memory (a stack each) and scheduling; a few per core is generous.
pub const MAX_THREADS_PER_CORE: usize = 8;

/// Check a worker-thread count: at least 1 and at most [`MAX_THREADS_PER_CORE`] per core of
/// this machine.
pub fn check_threads(threads: usize) -> Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = MAX_THREADS_PER_CORE * cores;
    if threads == 0 || threads > max {
        return Err(Error::out_of_range(
            Parameter::Threads,
            threads,
            format!(
                "must be between 1 and {max} ({MAX_THREADS_PER_CORE} per core on this machine's {cores} cores)"
            ),
        ));
    }
    Ok(threads)
}
