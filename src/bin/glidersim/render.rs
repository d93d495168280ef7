//! Text output of the commands: the library's results, laid out for a terminal.

use std::path::Path;

use glidersim::sim::{EnergySource, FlightSummary, NoteKind};
use glidersim::tools::{Entry, MonteCarlo, Status, Sweep};

/// Where a launch energy came from, in the command line's words.
pub fn energy_source(source: EnergySource) -> &'static str {
    match source {
        EnergySource::Given => "from --energy",
        EnergySource::File => "from aircraft.launch_kinetic_energy[ft-lbf]",
        EnergySource::RuleMaximum => "rule maximum (no energy given)",
    }
}

/// What `fly` knows about a flight beyond its summary.
pub struct FlyContext<'a> {
    /// The file as given on the command line (for the suggested next command).
    pub file: &'a Path,
    /// Whether the glider flew backwards at a step or landed behind the launch point.
    pub looped: bool,
    /// Print the model notes in full.
    pub verbose: bool,
    pub gust_seed: Option<u64>,
}

/// The model notes in one short line.
fn models_line(s: &FlightSummary, c: &FlyContext) -> String {
    let mut parts = Vec::new();
    match s.ground_effect_model {
        Some(glidersim::model::GroundEffectModel::LiftingLine) => {
            parts.push("lifting-line ground effect".to_string())
        }
        Some(glidersim::model::GroundEffectModel::McCormick) => {
            parts.push("McCormick ground effect".to_string())
        }
        None if s.notes.iter().any(|n| n.kind == NoteKind::GroundEffect) => {
            parts.push("ground effect off".to_string())
        }
        None => {}
    }
    parts.push(match (s.gusts_applied, c.gust_seed) {
        (true, Some(seed)) => format!("{} ft/s gusts of seed {seed}", s.gust_magnitude_ft_s),
        (true, None) => format!("{} ft/s gusts", s.gust_magnitude_ft_s),
        (false, _) if s.gust_magnitude_ft_s > 0.0 => {
            format!("calm air (file's {} ft/s gusts off)", s.gust_magnitude_ft_s)
        }
        (false, _) => "calm air".to_string(),
    });
    if s.notes.iter().any(|n| n.kind == NoteKind::Time) {
        parts.push("total_time ignored".to_string());
    }
    format!("{} (--verbose for details)", parts.join(", "))
}

/// The next step after a flight that stalled or looped, in one line; none after a clean one.
fn next_step(s: &FlightSummary, c: &FlyContext) -> Option<String> {
    let what = match (s.stalled, c.looped) {
        (false, false) => return None,
        (true, false) => format!("stalled (|alpha| up to {:.1} deg)", s.max_alpha_deg),
        (false, true) => "looped (flew backwards)".to_string(),
        (true, true) => format!(
            "stalled (|alpha| up to {:.1} deg) and looped (flew backwards)",
            s.max_alpha_deg
        ),
    };
    Some(if s.scored {
        format!(
            "{what}; `glidersim sweep {}` finds the launch energies that fly clean",
            c.file.display()
        )
    } else {
        what
    })
}

pub fn flight_summary(s: &FlightSummary, c: &FlyContext) {
    let title = if s.scored {
        "competition flight"
    } else {
        "free flight from the file's initial state (not scored)"
    };
    outln!("glidersim fly: {} ({title})", s.name);
    if let (Some(e), Some(src)) = (s.launch_energy_ft_lbf, s.launch_energy_source) {
        outln!("  launch energy     {e:.4} ft-lbf ({})", energy_source(src));
    }
    outln!("  launch airspeed   {:.4} ft/s", s.launch_airspeed_ft_s);
    outln!("  range             {:.2} ft", s.range_ft);
    outln!("    downrange       {:.2} ft", s.downrange_ft);
    outln!("    crossrange      {:.2} ft", s.crossrange_ft);
    outln!("  flight time       {:.4} s", s.flight_time_s);
    outln!("  max height AGL    {:.4} ft", s.max_height_agl_ft);
    outln!("  min airspeed      {:.4} ft/s", s.min_airspeed_ft_s);
    outln!("  max alpha         {:.4} deg", s.max_alpha_deg);
    outln!(
        "  stalled           {}",
        if s.stalled { "yes" } else { "no" }
    );
    outln!("  touchdown speed   {:.4} ft/s", s.touchdown_airspeed_ft_s);
    outln!("  density           {}", s.density_model);
    outln!(
        "  stall model       {}",
        if s.stall_model { "on" } else { "off" }
    );
    outln!(
        "  integrator        {}: {} steps, {} rhs evaluations",
        s.integrator,
        s.steps,
        s.rhs_evaluations
    );
    if c.verbose {
        for n in &s.notes {
            outln!("  note: {n}");
        }
    } else {
        outln!("  models            {}", models_line(s, c));
        for n in s.notes.iter().filter(|n| !n.is_model_note()) {
            outln!("  note: {n}");
        }
    }
    if let Some(step) = next_step(s, c) {
        outln!("  next step: {step}");
    }
}

/// Several flights of `fly` side by side: (label, summary, looped).
pub fn fly_comparison(rows: &[(&str, &FlightSummary, bool)]) {
    outln!("glidersim fly: {} flights side by side", rows.len());
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(6).max(6);
    outln!(
        "  {:<w$}  {:>10}  {:>9}  {:>14}  {:>12}  {:>7}  {:>6}",
        "flight",
        "range [ft]",
        "time [s]",
        "max AGL [ft]",
        "min V [ft/s]",
        "stalled",
        "looped"
    );
    let yn = |b: bool| if b { "yes" } else { "no" };
    for (label, s, looped) in rows {
        outln!(
            "  {label:<w$}  {:>10.2}  {:>9.3}  {:>14.3}  {:>12.3}  {:>7}  {:>6}",
            s.range_ft,
            s.flight_time_s,
            s.max_height_agl_ft,
            s.min_airspeed_ft_s,
            yn(s.stalled),
            yn(*looped)
        );
    }
}

pub fn score_table(entries: &[Entry]) {
    outln!("glidersim score: {} entries (launch 50 ft, 0 deg alpha and elevation, energy <= 20 ft-lbf)", entries.len());
    outln!(
        "  rank  name                      range [ft]  time [s]  energy [ft-lbf]  V [ft/s]  file"
    );
    for e in entries {
        match (e.rank, e.range_ft) {
            (Some(r), Some(x)) => outln!(
                "  {r:>4}  {:<24} {x:>11.3} {:>9.3} {:>16.3} {:>9.3}  {}",
                e.name,
                e.flight_time_s.unwrap_or(f64::NAN),
                e.launch_energy_ft_lbf.unwrap_or(f64::NAN),
                e.launch_airspeed_ft_s.unwrap_or(f64::NAN),
                e.file
            ),
            _ => outln!(
                "    DQ  {:<24} {} ({})",
                e.name,
                e.reason.as_deref().unwrap_or(""),
                e.file
            ),
        }
    }
    outln!("  rule checks:");
    for e in entries {
        let count = |s: Status| e.rules.iter().filter(|r| r.status == s).count();
        let unchecked: Vec<&str> = e
            .rules
            .iter()
            .filter(|r| r.status == Status::Unchecked)
            .map(|r| r.rule.as_str())
            .collect();
        outln!(
            "    {} ({}): {} passed, {} failed, unchecked (data not in the file): {}",
            e.name,
            e.file,
            count(Status::Passed),
            count(Status::Failed),
            if unchecked.is_empty() {
                "none".into()
            } else {
                unchecked.join("; ")
            }
        );
    }
}

pub fn sweep(sw: &Sweep) {
    outln!("glidersim sweep: {} ({} flights)", sw.name, sw.flights);
    outln!("  energy [ft-lbf]  range [ft]  time [s]  stalled  looped");
    let yn = |b: bool| if b { "yes" } else { "no" };
    for p in &sw.points {
        outln!(
            "  {:>15.4} {:>11.3} {:>9.3}  {:<7}  {}",
            p.energy_ft_lbf,
            p.range_ft,
            p.flight_time_s,
            yn(p.stalled),
            yn(p.looped)
        );
    }
    let b = sw.best;
    outln!(
        "  longest range {:.4} ft at {:.5} ft-lbf (flight time {:.3} s), refined to {} ft-lbf",
        b.range_ft,
        b.energy_ft_lbf,
        b.flight_time_s,
        sw.tol
    );
    match (sw.cliff, sw.margin_ft_lbf, sw.robust) {
        (Some(c), Some(m), robust) => {
            outln!(
                "  cliff: clean at {:.5} ft-lbf ({:.3} ft), stalls or loops at {:.5} ft-lbf ({:.3} ft)",
                c.last_clean_ft_lbf, c.range_before_ft, c.energy_ft_lbf, c.range_after_ft
            );
            match robust {
                Some(r) => outln!(
                    "  robust energy {:.5} ft-lbf: {:.3} ft, {:.4} ft-lbf below the cliff (margin {})",
                    r.energy_ft_lbf,
                    r.range_ft,
                    c.last_clean_ft_lbf - r.energy_ft_lbf,
                    margin(&sw.margin, m)
                ),
                None => outln!("  robust energy: none (no clean flight keeps the margin)"),
            }
        }
        (_, _, Some(_)) => {
            outln!("  cliff: no grid energy stalls or loops; the robust energy is the best one")
        }
        (_, _, None) => outln!(
            "  no energy flies clean (every one stalls or loops): no robust energy is recommended"
        ),
    }
    if let Some(g) = &sw.gusty {
        outln!(
            "  gusty: p{} of the range is largest at {:.4} ft-lbf: {:.3} ft (mean {:.3} ft, stalled {:.1}%, {} runs, seed {}, {} failed)",
            g.percentile,
            g.energy_ft_lbf,
            g.range_percentile_ft,
            g.mean_range_ft,
            100.0 * g.stall_share,
            g.runs,
            g.seed,
            g.failed
        );
    }
    if let Some(w) = &sw.warning {
        outln!("  warning: {w}");
    }
    for f in &sw.failures {
        outln!("  failed at {} ft-lbf: {}", f.energy_ft_lbf, f.error);
    }
}

fn margin(m: &glidersim::tools::Margin, ft_lbf: f64) -> String {
    match m {
        glidersim::tools::Margin::FtLbf(v) => format!("{v} ft-lbf"),
        glidersim::tools::Margin::Percent(p) => format!("{p}% = {ft_lbf:.4} ft-lbf"),
    }
}

/// Several files' sweeps side by side.
pub fn sweep_comparison(all: &[Sweep]) {
    outln!("glidersim sweep: {} files side by side", all.len());
    outln!(
        "  {:<24} {:>12} {:>11} {:>12} {:>13} {:>11}",
        "name",
        "best [ft-lbf]",
        "range [ft]",
        "cliff",
        "robust",
        "range [ft]"
    );
    for sw in all {
        outln!(
            "  {:<24} {:>12.4} {:>11.3} {:>12} {:>13} {:>11}",
            sw.name,
            sw.best.energy_ft_lbf,
            sw.best.range_ft,
            sw.cliff
                .map(|c| format!("{:.4}", c.energy_ft_lbf))
                .unwrap_or_else(|| "none".into()),
            sw.robust
                .map(|r| format!("{:.4}", r.energy_ft_lbf))
                .unwrap_or_else(|| "none".into()),
            sw.robust
                .map(|r| format!("{:.3}", r.range_ft))
                .unwrap_or_else(|| "none".into())
        );
    }
}

pub fn montecarlo(mc: &MonteCarlo, file: &std::path::Path, rtol: f64) {
    outln!(
        "glidersim montecarlo: {} ({} flights, seed {}, gusts {} ft/s, launch {} ft-lbf)",
        mc.name,
        mc.flights,
        mc.seed,
        mc.gust_magnitude_ft_s,
        mc.launch_energy_ft_lbf
    );
    for (what, s) in [
        ("range [ft]", &mc.range_ft),
        ("crossrange [ft]", &mc.crossrange_ft),
        ("heading [deg]", &mc.final_heading_deg),
        ("flight time [s]", &mc.flight_time_s),
    ] {
        outln!(
            "  {what:<16} mean {:.3}  std {:.3}  p5 {:.3}  p10 {:.3}  p50 {:.3}  p95 {:.3}  min {:.3}  max {:.3}",
            s.mean, s.std_dev, s.p5, s.p10, s.p50, s.p95, s.min, s.max
        );
    }
    outln!(
        "  stalled {:.1}%, spiralled (|bank| > {} deg) {:.1}%, landed behind the launch point {:.1}%",
        100.0 * mc.stall_share,
        mc.spiral_bank_limit_deg,
        100.0 * mc.spiral_share,
        100.0 * mc.behind_share
    );
    let by_range =
        |a: &&glidersim::tools::Run, b: &&glidersim::tools::Run| a.range_ft.total_cmp(&b.range_ft);
    let energy = mc.launch_energy_ft_lbf;
    let replay = |seed: u64| {
        format!(
            "glidersim fly {} --energy {energy} --gust-seed {seed} --rtol {rtol:e}",
            file.display()
        )
    };
    if let (Some(lo), Some(hi)) = (
        mc.runs.iter().min_by(by_range),
        mc.runs.iter().max_by(by_range),
    ) {
        outln!(
            "  shortest: run {} (gust seed {}) {:.3} ft; replay: {}",
            lo.index,
            lo.seed,
            lo.range_ft,
            replay(lo.seed)
        );
        outln!(
            "  longest:  run {} (gust seed {}) {:.3} ft",
            hi.index,
            hi.seed,
            hi.range_ft
        );
    }
    if !mc.failures.is_empty() {
        outln!(
            "  {} of {} flights failed (the statistics are of the other {}):",
            mc.failures.len(),
            mc.flights,
            mc.runs.len()
        );
        for f in &mc.failures {
            outln!("    run {} (gust seed {}): {}", f.index, f.seed, f.error);
        }
    }
}

/// Several files' Monte Carlo statistics side by side.
pub fn montecarlo_comparison(all: &[&MonteCarlo]) {
    outln!("glidersim montecarlo: {} files side by side", all.len());
    outln!(
        "  {:<24} {:>9} {:>9} {:>9} {:>9} {:>9} {:>11} {:>8} {:>8} {:>7}",
        "name",
        "mean [ft]",
        "p5",
        "p10",
        "p50",
        "p95",
        "cross std",
        "stalled",
        "spiral",
        "failed"
    );
    for mc in all {
        let r = &mc.range_ft;
        outln!(
            "  {:<24} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>11.2} {:>7.1}% {:>7.1}% {:>7}",
            mc.name,
            r.mean,
            r.p5,
            r.p10,
            r.p50,
            r.p95,
            mc.crossrange_ft.std_dev,
            100.0 * mc.stall_share,
            100.0 * mc.spiral_share,
            mc.failures.len()
        );
    }
}

pub fn design(r: &glidersim::design::DesignReport) {
    outln!("glidersim design: {} ({})", r.name, r.file);
    outln!("  mass properties (about each part's CG; total about the aircraft CG; course sign of products)");
    outln!("    part                  weight [lbf]   CG x, y, z [ft]              Ixx        Iyy        Izz        Ixz [slug ft^2]");
    for p in r.parts.iter().chain(std::iter::once(&r.total)) {
        outln!(
            "    {:<20} {:>12.6}   ({:>8.4}, {:>7.4}, {:>7.4})   {:>10.6} {:>10.6} {:>10.6} {:>10.6}",
            p.name, p.weight_lbf, p.cg_ft[0], p.cg_ft[1], p.cg_ft[2], p.ixx_slug_ft2, p.iyy_slug_ft2,
            p.izz_slug_ft2, p.ixz_slug_ft2
        );
    }
    outln!("  rules");
    for x in &r.rules {
        outln!(
            "    {} {}: {} (margin {:.4} {})",
            if x.passed { "pass" } else { "FAIL" },
            x.rule,
            x.detail,
            x.margin,
            x.unit
        );
    }
    outln!(
        "  design state: alpha 0, V {:.4} ft/s, CL {:.5}, density {} slug/ft^3; reference S {} ft^2, b {} ft, c {:.4} ft",
        r.design_airspeed_ft_s, r.design_cl, r.density_slug_ft3, r.reference_area_ft2, r.reference_span_ft, r.reference_chord_ft
    );
    match (r.trim_alpha_deg, r.trim_cl, r.trim_airspeed_ft_s) {
        (Some(a), Some(c), Some(v)) => outln!(
            "  trim (Cm = 0): alpha {a:.4} deg, CL {c:.5}, V {v:.4} ft/s at {} slug/ft^3",
            r.density_slug_ft3
        ),
        _ => outln!("  trim (Cm = 0): none (Cm_alpha is zero or the trim CL is not positive)"),
    }
    outln!(
        "  lifting line: {} horseshoe elements (cosine-clustered), trailing legs along the local freestream, seen as a sheet near another surface",
        r.elements
    );
    let d = &r.derivatives;
    outln!("  derivatives (per rad; rates per pbar, qbar, rbar)");
    for (k, v) in [
        ("CL0", d.cl0),
        ("CL_alpha", d.cl_alpha),
        ("CL_qbar", d.cl_qbar),
        ("CL_alphahat", d.cl_alpha_hat),
        ("CS_beta", d.cs_beta),
        ("CS_pbar", d.cs_pbar),
        ("CS_Lpbar", d.cs_lpbar),
        ("CS_rbar", d.cs_rbar),
        ("CD_L0 (with cylinders)", d.cd_l0),
        ("CD_L", d.cd_l),
        ("CD_L2", d.cd_l2),
        ("CD_S2", d.cd_s2),
        ("CD_qbar", d.cd_qbar),
        ("CD_Lqbar", d.cd_lqbar),
        ("CD_L2qbar", d.cd_l2qbar),
        ("Cl_beta", d.croll_beta),
        ("Cl_pbar", d.croll_pbar),
        ("Cl_rbar", d.croll_rbar),
        ("Cl_Lrbar", d.croll_lrbar),
        ("Cm0", d.cm0),
        ("Cm_alpha", d.cm_alpha),
        ("Cm_qbar", d.cm_qbar),
        ("Cm_alphahat", d.cm_alpha_hat),
        ("Cn_beta", d.cn_beta),
        ("Cn_pbar", d.cn_pbar),
        ("Cn_Lpbar", d.cn_lpbar),
        ("Cn_rbar", d.cn_rbar),
        ("cylinder Delta CD0", d.cylinder_cd0),
        ("stall blend angle [deg]", d.alpha_blend_deg),
        ("static margin", d.static_margin),
    ] {
        outln!("    {k:<24} {v:>12.6}");
    }
}

pub fn design_steps(r: &glidersim::design::StepsReport) {
    let t = &r.targets;
    outln!(
        "glidersim design --steps: handout II.A A4-A13 (targets: static margin {}, Cn_beta {}, Cl_beta {}; tolerance {:e} on each)",
        t.static_margin, t.cn_beta, t.cl_beta, t.tolerance
    );
    for s in &r.steps {
        outln!(
            "  {:<4} {:<32} {:>12.6} {:<4}  {} {:.6} (target {:.6}, {} evaluations) [{}]",
            s.step,
            s.variable,
            s.value,
            s.unit,
            s.quantity,
            s.achieved,
            s.target,
            s.evaluations,
            s.configuration
        );
    }
}

pub fn optimize(r: &glidersim::tools::OptimizeReport) {
    let o = &r.options;
    outln!(
        "glidersim optimize: {} candidates of a budget of {} (evolution: population {} shrinking to {}; CMA-ES about its best: the last {:.0}%), seed {}, objective {:?}, {:.1} s",
        r.evaluations,
        o.de.budget(),
        o.de.population,
        o.de.final_population,
        100.0 * o.de.polish,
        o.de.seed,
        o.objective,
        r.elapsed_s
    );
    if let Some(why) = r.stopped_early {
        outln!(
            "  STOPPED EARLY ({}): the optimum below is the best design found so far",
            match why {
                glidersim::tools::StopReason::Cancelled => "interrupted",
                glidersim::tools::StopReason::TimeLimit => "time limit",
            }
        );
    }
    outln!("  variables (* at a bound)");
    for (v, x) in r.variables.iter().zip(&r.best_x) {
        let at = (x - v.lower).abs() < 1e-6 * (v.upper - v.lower)
            || (v.upper - x).abs() < 1e-6 * (v.upper - v.lower);
        outln!(
            "   {} {:<48} {:>10.4} {:<6} [{}, {}]",
            if at { "*" } else { " " },
            v.name,
            x,
            v.unit,
            v.lower,
            v.upper
        );
    }
    for e in [&r.baseline, &r.optimum] {
        outln!(
            "  {}: weight {:.4} lbf, static margin {:.4}, feasible {}",
            e.name,
            e.weight_lbf,
            e.static_margin,
            if e.feasible { "yes" } else { "no" }
        );
        if e.objective.is_nan() && e.search_violation > 0.0 {
            outln!(
                "    objective ({} elements, rtol {:e}): not flown there, a rule or constraint fails on that grid by {:.2e}{}",
                o.elements,
                o.rtol,
                e.search_violation,
                if e.feasible { " (it holds on design's grid, where the design is balanced)" } else { "" }
            );
        } else {
            outln!(
                "    objective ({} elements, rtol {:e}; a design without an energy flies at 20 ft-lbf) {:.3}",
                o.elements, o.rtol, e.objective
            );
        }
        if let Some(b) = e.best_energy {
            outln!(
                "    best energy below the cliff: {:.3} ft at {:.4} ft-lbf (cliff {:.4} ft-lbf, {} flights)",
                b.range_ft, b.energy_ft_lbf, b.cliff_ft_lbf, b.flights
            );
        }
        if let Some(b) = e.at_launch_energy {
            outln!(
                "    at its launch energy {:.4} ft-lbf: {:.3} ft{}",
                b.energy_ft_lbf,
                b.range_ft,
                if b.stalled { " (stalls)" } else { "" }
            );
        }
        if let Some(err) = &e.error {
            outln!("    error: {err}");
        }
    }
    if let Some(ee) = r.design.launch_energy {
        outln!("  written launch energy {ee:.4} ft-lbf");
    }
    if let Some(rb) = &r.robustness {
        outln!(
            "  robustness of the optimum: sweep best {:.1} ft at {:.3} ft-lbf; cliff {}; robust energy {}",
            rb.best.range_ft,
            rb.best.energy_ft_lbf,
            rb.cliff
                .map(|c| format!("{:.3} ft-lbf (last clean {:.3})", c.energy_ft_lbf, c.last_clean_ft_lbf))
                .unwrap_or("none below 20 ft-lbf".into()),
            rb.robust
                .map(|p| format!("{:.3} ft-lbf: {:.1} ft", p.energy_ft_lbf, p.range_ft))
                .unwrap_or("none".into())
        );
        outln!(
            "    {} gusty flights at {:.3} ft-lbf (seed {}): mean {:.1} ft, p10 {:.1} ft, stalled {:.1}%",
            rb.gust_runs,
            rb.gust_energy_ft_lbf,
            rb.gust_seed,
            rb.gust_mean_ft,
            rb.gust_p10_ft,
            100.0 * rb.gust_stall_share
        );
        if let Some(w) = &rb.warning {
            outln!("    warning: {w}");
        }
    }
    outln!("  active at the optimum (bounds with their reasons, rules, constraints)");
    for a in &r.active {
        if a.side.is_empty() {
            outln!("    {} {}: {}", a.kind, a.name, a.reason);
        } else {
            outln!(
                "    {} {} at its {} bound: {}",
                a.kind,
                a.name,
                a.side,
                a.reason
            );
        }
    }
    outln!("  rules and constraints of the optimum (margin: positive inside; * active, within 2%)");
    for x in &r.optimum.rules {
        let active = x.margin.abs() <= 0.02 * x.margin.abs().max(1.0) && !x.unit.is_empty();
        outln!(
            "   {}{} {}: {} (margin {:.4} {})",
            if active { "*" } else { " " },
            if x.passed { "pass" } else { "FAIL" },
            x.rule,
            x.detail,
            x.margin,
            x.unit
        );
    }
    for c in &r.optimum.constraints {
        let active = c.margin.abs() <= 0.02 * c.limit.abs().max(0.05);
        // A convergent mode has no doubling time: its value and margin are unbounded.
        let number = |x: f64| {
            if x.is_finite() {
                format!("{x:.4}")
            } else {
                "unbounded".to_string()
            }
        };
        outln!(
            "   {}{} {}: {} against {:.4} (margin {})",
            if active { "*" } else { " " },
            if c.margin >= 0.0 { "pass" } else { "FAIL" },
            c.constraint,
            number(c.value),
            c.limit,
            number(c.margin)
        );
    }
    outln!("  modes of the optimum");
    for m in &r.optimum.modes {
        let t = match (m.time_to_99_percent_s, m.doubling_time_s) {
            (Some(t), _) => format!("99% damping {t:.3} s"),
            (_, Some(t)) => format!("doubling {t:.3} s"),
            _ => "neutral".into(),
        };
        outln!(
            "    {:<14} sigma {:>9.4} 1/s  {t:<22} period {:<10} zeta {:<8} level {}",
            m.mode,
            m.damping_rate_per_s,
            m.period_s
                .map(|p| format!("{p:.3} s"))
                .unwrap_or("-".into()),
            m.damping_ratio
                .map(|z| format!("{z:.4}"))
                .unwrap_or("-".into()),
            m.level.map(|l| l.to_string()).unwrap_or("-".into())
        );
    }
}
