//! Competition tools: score a field of gliders under the rules (handout Section I), sweep the
//! launch energy for the longest range, and fly Monte Carlo flights through gusts.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::model::aircraft::Glider;
use crate::model::wind::{GustField, Wind};
use crate::sim::flight::{competition_flight, fly_in_wind, FlightOptions, FlightSummary};
use crate::sim::launch::{check_energy, launch_state, resolve_energy, MAX_LAUNCH_ENERGY};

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
            rule: "launch kinetic energy at most 20 ft-lbf (I.C)".into(),
            status: Status::Passed,
            reason: match glider.launch_energy {
                Some(e) => format!("{e} ft-lbf from aircraft.launch_kinetic_energy[ft-lbf]"),
                None => "no energy in the file: flown at the 20 ft-lbf maximum".into(),
            },
        },
        Err(reason) => RuleCheck {
            rule: "launch kinetic energy at most 20 ft-lbf (I.C)".into(),
            status: Status::Failed,
            reason,
        },
    });
    out.push(RuleCheck {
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
            rule: "no control surfaces (I.B)".into(),
            status: Status::Passed,
            reason: "every control derivative is zero".into(),
        }
    } else {
        RuleCheck {
            rule: "no control surfaces (I.B)".into(),
            status: Status::Failed,
            reason: format!("non-zero control derivatives: {}", controls.join(", ")),
        }
    });
    out.push(if glider.wing_area > 9.0 {
        RuleCheck {
            rule: "lifting surfaces from one 9 ft^2 foam sheet (I.A)".into(),
            status: Status::Failed,
            reason: format!("the main wing alone is {} ft^2", glider.wing_area),
        }
    } else {
        RuleCheck {
            rule: "lifting surfaces from one 9 ft^2 foam sheet (I.A)".into(),
            status: Status::Unchecked,
            reason: format!(
                "the file gives only the main wing area ({} ft^2); the tail areas are not in it",
                glider.wing_area
            ),
        }
    });
    for (rule, why) in [
        (
            "NACA 2412 or 0012 airfoils (I.B)",
            "the file has no airfoil data",
        ),
        (
            "aspect-ratio structural limit, Eq. 1 (I.B)",
            "needs wing and fuselage weights and thickness, which the file does not give",
        ),
        (
            "ballast within the fuselage tube (I.B)",
            "the file has no geometry",
        ),
    ] {
        out.push(RuleCheck {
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
    let design = std::fs::read_to_string(path)
        .ok()
        .filter(|t| crate::design::is_design(t))
        .map(|t| crate::design::parse_design(&t, path));
    let (glider, design_rules) = match design {
        Some(Ok(d)) => match crate::design::derive(&d).and_then(|r| {
            let g = crate::model::parse(&r.course_json.to_string(), path)?;
            Ok((g, r.rules))
        }) {
            Ok((g, rules)) => (g, Some(rules)),
            Err(e) => return dq(stem, format!("unusable design: {e}"), Vec::new()),
        },
        Some(Err(e)) => return dq(stem, format!("unreadable file: {e}"), Vec::new()),
        None => match crate::model::input::load(path) {
            Ok(g) => (g, None),
            Err(e) => return dq(stem, format!("unreadable file: {e}"), Vec::new()),
        },
    };
    let mut rules = rule_checks(&glider);
    if let Some(design_rules) = design_rules {
        // The geometric rules replace what the course file could not check.
        rules.retain(|r| r.status != Status::Unchecked && !r.rule.contains("9 ft^2"));
        rules.extend(design_rules.into_iter().map(|r| RuleCheck {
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
            reason: None,
            range_ft: Some(s.range_ft),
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
}

/// Result of [`sweep`].
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    pub name: String,
    pub points: Vec<SweepPoint>,
    /// The longest range, refined by a golden-section search around the best grid point.
    pub best: SweepPoint,
    /// Flights flown, refinement included.
    pub flights: usize,
}

/// Fly the competition launch at one energy.
pub fn flight_at(glider: &Glider, energy: f64, opts: &FlightOptions) -> Result<FlightSummary> {
    Ok(competition_flight(glider, energy, opts)?.1)
}

fn point(glider: &Glider, energy: f64, opts: &FlightOptions) -> Result<SweepPoint> {
    let s = flight_at(glider, energy, opts)?;
    Ok(SweepPoint {
        energy_ft_lbf: energy,
        range_ft: s.range_ft,
        flight_time_s: s.flight_time_s,
        stalled: s.stalled,
    })
}

/// Range against launch energy on the grid MIN:MAX:STEP (within the 20 ft-lbf rule), then a
/// golden-section search on the two grid intervals around the best point, to `tol` ft-lbf.
/// Range can fall off a cliff where a faster launch makes the glider loop and stall: the
/// search then converges on the edge of the cliff from the side that flies.
pub fn sweep(
    glider: &Glider,
    grid: (f64, f64, f64),
    tol: f64,
    opts: &FlightOptions,
) -> Result<Sweep> {
    let (lo, hi, step) = grid;
    if !(lo > 0.0 && hi >= lo && step > 0.0 && hi.is_finite()) {
        return Err(Error::out_of_range(
            Parameter::EnergyGrid,
            format!("{lo}:{hi}:{step}"),
            "needs 0 < MIN <= MAX and STEP > 0",
        ));
    }
    if hi > MAX_LAUNCH_ENERGY {
        return Err(Error::out_of_range(
            Parameter::EnergyGrid,
            format!("{lo}:{hi}:{step}"),
            format!("MAX exceeds the rule limit of {MAX_LAUNCH_ENERGY} ft-lbf"),
        ));
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize;
    let energies: Vec<f64> = (0..=n).map(|k| (lo + k as f64 * step).min(hi)).collect();
    let points: Vec<SweepPoint> = energies
        .par_iter()
        .map(|&e| point(glider, e, opts))
        .collect::<Result<_>>()?;
    let (k, _) = points
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.range_ft.total_cmp(&b.1.range_ft))
        .expect("at least one energy");
    let mut best = points[k];
    let mut flights = points.len();
    // Refine on the grid intervals either side of the best point, keeping the best flight.
    crate::numeric::golden_section_max(
        |e| {
            let p = point(glider, e, opts)?;
            flights += 1;
            if p.range_ft > best.range_ft {
                best = p;
            }
            Ok::<f64, Error>(p.range_ft)
        },
        energies[k.saturating_sub(1)],
        energies[(k + 1).min(energies.len() - 1)],
        tol,
    )?;
    Ok(Sweep {
        name: glider.name.clone(),
        points,
        best,
        flights,
    })
}

/// Statistics of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub std_dev: f64,
    pub p5: f64,
    pub p50: f64,
    pub p95: f64,
    pub min: f64,
    pub max: f64,
}

/// Percentile p (0-100) of sorted data, linear between order statistics.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let x = p / 100.0 * (sorted.len() - 1) as f64;
    let i = x.floor() as usize;
    let f = x - i as f64;
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

impl Stats {
    pub fn of(data: &[f64]) -> Stats {
        let n = data.len() as f64;
        let mean = data.iter().sum::<f64>() / n;
        let var = if data.len() > 1 {
            data.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let mut s = data.to_vec();
        s.sort_by(f64::total_cmp);
        Stats {
            mean,
            std_dev: var.sqrt(),
            p5: percentile(&s, 5.0),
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
    pub seed: u64,
    pub range_ft: f64,
    pub flight_time_s: f64,
    pub stalled: bool,
}

/// Result of [`montecarlo`].
#[derive(Debug, Clone, Serialize)]
pub struct MonteCarlo {
    pub name: String,
    pub runs: Vec<Run>,
    pub gust_magnitude_ft_s: f64,
    pub launch_energy_ft_lbf: f64,
    pub range_ft: Stats,
    pub flight_time_s: Stats,
    /// Share of flights whose |alpha| passed the stall blend angle.
    pub stall_share: f64,
}

/// The gust seed of run `index`: a SplitMix64 hash of (seed, index), so every run's gusts
/// depend only on the two numbers, never on scheduling.
pub fn run_seed(seed: u64, index: usize) -> u64 {
    crate::model::wind::SplitMix64::new(seed ^ (index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
        .next_u64()
}

/// Fly `runs` competition flights through independent gust fields of the file's magnitude,
/// in parallel on the current rayon pool; results are in run order. `progress` is called
/// once per finished flight (from worker threads).
pub fn montecarlo(
    glider: &Glider,
    energy: f64,
    runs: usize,
    seed: u64,
    opts: &FlightOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<MonteCarlo> {
    if runs == 0 {
        return Err(Error::out_of_range(
            Parameter::Runs,
            runs,
            "must be at least 1",
        ));
    }
    check_energy(energy)
        .map_err(|reason| Error::out_of_range(Parameter::LaunchEnergy, energy, reason))?;
    let start = launch_state(glider, energy, opts.gravity);
    // Scored flights run to touchdown under the safety cap, not the file's total time.
    let opts = &opts.scored();
    let duration = crate::sim::flight::time_limit(glider, opts);
    let g = glider.aero.gust_magnitude;
    let results: Vec<Run> = (0..runs)
        .into_par_iter()
        .map(|i| {
            let s = run_seed(seed, i);
            let wind: Arc<dyn Wind> = Arc::new(GustField::generate(g, duration, s));
            let f = fly_in_wind(glider, &start, opts, Some(wind))?;
            let sum = f.summary(glider, None);
            progress();
            Ok(Run {
                index: i,
                seed: s,
                range_ft: sum.range_ft,
                flight_time_s: sum.flight_time_s,
                stalled: sum.stalled,
            })
        })
        .collect::<Result<_>>()?;
    let ranges: Vec<f64> = results.iter().map(|r| r.range_ft).collect();
    let times: Vec<f64> = results.iter().map(|r| r.flight_time_s).collect();
    let stalled = results.iter().filter(|r| r.stalled).count();
    Ok(MonteCarlo {
        name: glider.name.clone(),
        gust_magnitude_ft_s: g,
        launch_energy_ft_lbf: energy,
        range_ft: Stats::of(&ranges),
        flight_time_s: Stats::of(&times),
        stall_share: stalled as f64 / runs as f64,
        runs: results,
    })
}
