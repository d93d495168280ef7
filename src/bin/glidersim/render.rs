//! Text output of the commands: the library's results, laid out for a terminal.

use glidersim::sim::{EnergySource, FlightSummary};
use glidersim::tools::{Entry, MonteCarlo, Status, Sweep};

/// Where a launch energy came from, in the command line's words.
pub fn energy_source(source: EnergySource) -> &'static str {
    match source {
        EnergySource::CommandLine => "from --energy",
        EnergySource::File => "from aircraft.launch_kinetic_energy[ft-lbf]",
        EnergySource::RuleMaximum => "rule maximum (no energy given)",
    }
}

pub fn flight_summary(s: &FlightSummary) {
    let title = if s.scored {
        "competition flight"
    } else {
        "free flight from the file's initial state (not scored)"
    };
    println!("glidersim fly: {} ({title})", s.name);
    if let (Some(e), Some(src)) = (s.launch_energy_ft_lbf, s.launch_energy_source) {
        println!("  launch energy     {e:.4} ft-lbf ({})", energy_source(src));
    }
    println!("  launch airspeed   {:.4} ft/s", s.launch_airspeed_ft_s);
    println!("  range             {:.4} ft", s.range_ft);
    println!("    downrange       {:.4} ft", s.downrange_ft);
    println!("    crossrange      {:.4} ft", s.crossrange_ft);
    println!("  flight time       {:.4} s", s.flight_time_s);
    println!("  max height AGL    {:.4} ft", s.max_height_agl_ft);
    println!("  min airspeed      {:.4} ft/s", s.min_airspeed_ft_s);
    println!("  max alpha         {:.4} deg", s.max_alpha_deg);
    println!(
        "  stalled           {}",
        if s.stalled { "yes" } else { "no" }
    );
    println!("  touchdown speed   {:.4} ft/s", s.touchdown_airspeed_ft_s);
    println!("  density           {}", s.density_model);
    println!(
        "  stall model       {}",
        if s.stall_model { "on" } else { "off" }
    );
    println!(
        "  integrator        {}: {} steps, {} rhs evaluations",
        s.integrator, s.steps, s.rhs_evaluations
    );
    for n in &s.notes {
        println!("  note: {n}");
    }
}

pub fn score_table(entries: &[Entry]) {
    println!("glidersim score: {} entries (launch 50 ft, 0 deg alpha and elevation, energy <= 20 ft-lbf)", entries.len());
    println!(
        "  rank  name                      range [ft]  time [s]  energy [ft-lbf]  V [ft/s]  file"
    );
    for e in entries {
        match (e.rank, e.range_ft) {
            (Some(r), Some(x)) => println!(
                "  {r:>4}  {:<24} {x:>11.3} {:>9.3} {:>16.3} {:>9.3}  {}",
                e.name,
                e.flight_time_s.unwrap_or(f64::NAN),
                e.launch_energy_ft_lbf.unwrap_or(f64::NAN),
                e.launch_airspeed_ft_s.unwrap_or(f64::NAN),
                e.file
            ),
            _ => println!(
                "    DQ  {:<24} {} ({})",
                e.name,
                e.reason.as_deref().unwrap_or(""),
                e.file
            ),
        }
    }
    println!("  rule checks:");
    for e in entries {
        let count = |s: Status| e.rules.iter().filter(|r| r.status == s).count();
        let unchecked: Vec<&str> = e
            .rules
            .iter()
            .filter(|r| r.status == Status::Unchecked)
            .map(|r| r.rule.as_str())
            .collect();
        println!(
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

pub fn sweep(sw: &Sweep, tol: f64) {
    println!("glidersim sweep: {} ({} flights)", sw.name, sw.flights);
    println!("  energy [ft-lbf]  range [ft]  time [s]  stalled");
    for p in &sw.points {
        println!(
            "  {:>15.4} {:>11.3} {:>9.3}  {}",
            p.energy_ft_lbf,
            p.range_ft,
            p.flight_time_s,
            if p.stalled { "yes" } else { "no" }
        );
    }
    let b = sw.best;
    println!(
        "  longest range {:.4} ft at {:.5} ft-lbf (flight time {:.3} s), refined to {tol} ft-lbf",
        b.range_ft, b.energy_ft_lbf, b.flight_time_s
    );
}

pub fn montecarlo(mc: &MonteCarlo, runs: usize, seed: u64) {
    println!(
        "glidersim montecarlo: {} ({runs} flights, seed {seed}, gusts {} ft/s, launch {} ft-lbf)",
        mc.name, mc.gust_magnitude_ft_s, mc.launch_energy_ft_lbf
    );
    for (what, s) in [
        ("range [ft]", &mc.range_ft),
        ("flight time [s]", &mc.flight_time_s),
    ] {
        println!(
            "  {what:<16} mean {:.3}  std {:.3}  p5 {:.3}  p50 {:.3}  p95 {:.3}  min {:.3}  max {:.3}",
            s.mean, s.std_dev, s.p5, s.p50, s.p95, s.min, s.max
        );
    }
    println!("  stalled in {:.1}% of the flights", 100.0 * mc.stall_share);
}

pub fn design(r: &glidersim::design::DesignReport) {
    println!("glidersim design: {} ({})", r.name, r.file);
    println!("  mass properties (about each part's CG; total about the aircraft CG; course sign of products)");
    println!("    part                  weight [lbf]   CG x, y, z [ft]              Ixx        Iyy        Izz        Ixz [slug ft^2]");
    for p in r.parts.iter().chain(std::iter::once(&r.total)) {
        println!(
            "    {:<20} {:>12.6}   ({:>8.4}, {:>7.4}, {:>7.4})   {:>10.6} {:>10.6} {:>10.6} {:>10.6}",
            p.name, p.weight_lbf, p.cg_ft[0], p.cg_ft[1], p.cg_ft[2], p.ixx_slug_ft2, p.iyy_slug_ft2,
            p.izz_slug_ft2, p.ixz_slug_ft2
        );
    }
    println!("  rules");
    for x in &r.rules {
        println!(
            "    {} {}: {} (margin {:.4} {})",
            if x.passed { "pass" } else { "FAIL" },
            x.rule,
            x.detail,
            x.margin,
            x.unit
        );
    }
    println!(
        "  design state: alpha 0, V {:.4} ft/s, CL {:.5}, density {} slug/ft^3; reference S {} ft^2, b {} ft, c {:.4} ft",
        r.design_airspeed_ft_s, r.design_cl, r.density_slug_ft3, r.reference_area_ft2, r.reference_span_ft, r.reference_chord_ft
    );
    println!(
        "  lifting line: {} horseshoe elements (cosine-clustered), constrained wake",
        r.elements
    );
    let d = &r.derivatives;
    println!("  derivatives (per rad; rates per pbar, qbar, rbar)");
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
        println!("    {k:<24} {v:>12.6}");
    }
}

pub fn design_steps(r: &glidersim::design::StepsReport) {
    let t = &r.targets;
    println!(
        "glidersim design --steps: handout II.A A4-A13 (targets: static margin {}, Cn_beta {}, Cl_beta {}; tolerance {:e} on each)",
        t.static_margin, t.cn_beta, t.cl_beta, t.tolerance
    );
    for s in &r.steps {
        println!(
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
    println!(
        "glidersim optimize: {} candidates ({} x {} generations + initial), seed {}, objective {:?}",
        r.evaluations, o.de.population, o.de.generations, o.de.seed, o.objective
    );
    println!("  variables (* at a bound)");
    for (v, x) in r.variables.iter().zip(&r.best_x) {
        let at = (x - v.lower).abs() < 1e-6 * (v.upper - v.lower)
            || (v.upper - x).abs() < 1e-6 * (v.upper - v.lower);
        println!(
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
        println!(
            "  {}: weight {:.4} lbf, static margin {:.4}, feasible {}",
            e.name,
            e.weight_lbf,
            e.static_margin,
            if e.feasible { "yes" } else { "no" }
        );
        println!("    objective (search model) {:.3}", e.objective);
        if let Some(b) = e.best_energy {
            println!(
                "    best energy below the cliff: {:.3} ft at {:.4} ft-lbf (cliff {:.4} ft-lbf, {} flights)",
                b.range_ft, b.energy_ft_lbf, b.cliff_ft_lbf, b.flights
            );
        }
        if let Some(err) = &e.error {
            println!("    error: {err}");
        }
    }
    if let Some(ee) = r.design.launch_energy {
        println!("  written launch energy {ee:.4} ft-lbf");
    }
    println!(
        "  rules and constraints of the optimum (margin: positive inside; * active, within 2%)"
    );
    for x in &r.optimum.rules {
        let active = x.margin.abs() <= 0.02 * x.margin.abs().max(1.0) && !x.unit.is_empty();
        println!(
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
        println!(
            "   {}{} {}: {:.4} against {:.4} (margin {:.4})",
            if active { "*" } else { " " },
            if c.margin >= 0.0 { "pass" } else { "FAIL" },
            c.constraint,
            c.value,
            c.limit,
            c.margin
        );
    }
    println!("  modes of the optimum");
    for m in &r.optimum.modes {
        let t = match (m.time_to_99_percent_s, m.doubling_time_s) {
            (Some(t), _) => format!("99% damping {t:.3} s"),
            (_, Some(t)) => format!("doubling {t:.3} s"),
            _ => "neutral".into(),
        };
        println!(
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
