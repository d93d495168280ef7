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
    println!("  rank  name                      range [ft]  time [s]  energy [ft-lbf]  V [ft/s]");
    for e in entries {
        match (e.rank, e.range_ft) {
            (Some(r), Some(x)) => println!(
                "  {r:>4}  {:<24} {x:>11.3} {:>9.3} {:>16.3} {:>9.3}",
                e.name,
                e.flight_time_s.unwrap_or(f64::NAN),
                e.launch_energy_ft_lbf.unwrap_or(f64::NAN),
                e.launch_airspeed_ft_s.unwrap_or(f64::NAN)
            ),
            _ => println!(
                "    DQ  {:<24} {}",
                e.name,
                e.reason.as_deref().unwrap_or("")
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
            "    {}: {} passed, {} failed, unchecked (data not in the file): {}",
            e.name,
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
