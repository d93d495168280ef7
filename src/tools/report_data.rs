//! The data of the course report (handout IV.B, items 2-13) for a baseline and a new glider.
//!
//! Nothing is computed here that the library does not already compute: each item is the
//! result of the analysis that owns it (design mass properties and rules, the simulator's
//! trim, the polar, the modal analysis, the competition flight and the energy sweep), called
//! with the report's settings and kept as typed data for `io::write_report` to render.
//! A course JSON carries no geometry, parts or materials: those items are `None` for it.

use std::path::{Path, PathBuf};

use crate::design::{self, Design, DesignReport, Side};
use crate::error::Result;
use crate::linear::{self, DensitySource, ModalAnalysis, ModesOptions};
use crate::model::Glider;
use crate::sim::{self, DensityChoice, FlightOptions, FlightSummary, LaunchEnergy, Sample, Trim};
use crate::tools::competition::{self, Sweep, SweepOptions};
use crate::tools::polar::{self, PolarOptions, PolarReport};

/// Settings of the report's analyses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportOptions {
    /// Angle-of-attack grid of the performance plots [deg]: the handout asks for -10 to +10
    /// deg in steps of at most 2 deg (report item 8).
    pub alpha_deg: (f64, f64, f64),
    /// The energy sweep (default grid 0.5 to 20 by 0.5 ft-lbf).
    pub sweep: SweepOptions,
    /// Integrator and models of the competition flights and the sweep.
    pub flight: FlightOptions,
    /// Sample rate of the trajectory figures [Hz].
    pub sample_rate_hz: f64,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            alpha_deg: (-10.0, 10.0, 1.0),
            sweep: SweepOptions::default(),
            flight: FlightOptions::default(),
            sample_rate_hz: 20.0,
        }
    }
}

/// Which glider of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Baseline,
    NewGlider,
}

impl Role {
    /// The handout's name of the column (Table 1).
    pub fn label(&self) -> &'static str {
        match self {
            Role::Baseline => "Baseline",
            Role::NewGlider => "New glider",
        }
    }
}

/// Planform (foam) area of one lifting surface (report item 4).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanformArea {
    pub surface: String,
    /// Both halves, or one side (a fin).
    pub both_sides: bool,
    /// Tip-to-tip span of a two-sided surface, the height of a one-sided one [ft].
    pub span_ft: f64,
    /// [`design::planform_area`] [ft^2].
    pub area_ft2: f64,
}

/// What a design file adds: geometry, parts, areas, rules (report items 2-5).
#[derive(Debug, Clone)]
pub struct DesignData {
    pub design: Design,
    /// `design::derive`: parts, total, rules, design trim, derivatives.
    pub derived: DesignReport,
    pub planform: Vec<PlanformArea>,
    /// Sum of the planform areas [ft^2] against [`design::FOAM_SHEET_AREA`].
    pub total_area_ft2: f64,
    pub structural: Vec<design::StructuralCheck>,
    /// Tube and ballast [lbf].
    pub fuselage_weight_lbf: f64,
}

/// The competition flight at the file's energy (report: range, time, trajectory).
#[derive(Debug, Clone)]
pub struct CompetitionRun {
    pub energy: LaunchEnergy,
    pub summary: FlightSummary,
    /// Flew backwards at some step (a loop), from [`competition::point`].
    pub looped: bool,
    /// Samples at [`ReportOptions::sample_rate_hz`], launch and touchdown included.
    pub samples: Vec<Sample>,
}

/// Everything the report shows of one glider. Analyses that can fail on a given glider (no
/// trim, a flight that does not land) keep their error as text, and the report says so.
#[derive(Debug, Clone)]
pub struct GliderData {
    pub role: Role,
    pub file: PathBuf,
    pub glider: Glider,
    /// Present for design files.
    pub design: Option<DesignData>,
    /// The analysis density of the polar, the trim and the modes.
    pub density: DensitySource,
    /// Steady glide of the nonlinear model ([`sim::trim`], [`sim::TrimKind::Glide`]) at the
    /// launch altitude and the analysis density, out of ground effect.
    pub trim: std::result::Result<Trim, String>,
    pub polar: PolarReport,
    pub modes: std::result::Result<ModalAnalysis, String>,
    pub flight: std::result::Result<CompetitionRun, String>,
    pub sweep: std::result::Result<Sweep, String>,
    /// When the flight at the file's energy stalls or loops: the flight at the sweep's robust
    /// energy (the longest clean one that keeps the margin below the cliff).
    pub robust_flight: Option<std::result::Result<CompetitionRun, String>>,
}

/// The report's data: the baseline and the new glider.
#[derive(Debug, Clone)]
pub struct Report {
    pub baseline: GliderData,
    pub new_glider: GliderData,
    pub options: ReportOptions,
}

impl Report {
    /// Both gliders, baseline first.
    pub fn gliders(&self) -> [&GliderData; 2] {
        [&self.baseline, &self.new_glider]
    }
}

/// Gather the report of a baseline and a new glider, each a course JSON or a design file.
pub fn build_report(baseline: &Path, new_glider: &Path, opts: &ReportOptions) -> Result<Report> {
    Ok(Report {
        baseline: gather_glider(baseline, Role::Baseline, opts)?,
        new_glider: gather_glider(new_glider, Role::NewGlider, opts)?,
        options: *opts,
    })
}

/// The data of one file.
pub fn gather_glider(file: &Path, role: Role, opts: &ReportOptions) -> Result<GliderData> {
    // One read and, for a design file, one derivation: its course JSON is the glider.
    let text = crate::model::read_input(file)?;
    let (glider, design) = match design::parse_input(&text, file)? {
        design::Input::Design(d) => {
            let derived = design::derive(&d)?;
            let glider = derived.glider(file)?;
            (glider, Some(design_data(d, derived)?))
        }
        design::Input::Course(g) => (g, None),
    };
    let density = linear::analysis_density(&glider, None)?;
    let altitude = glider.simulation.ground_altitude + sim::PLATFORM_HEIGHT;
    let trim_opts = FlightOptions {
        density: DensityChoice::Given(density.density),
        ground_effect: false,
        ..opts.flight
    };
    let trim = sim::trim(
        &sim::rigid_body(&glider, &trim_opts),
        sim::TrimKind::Glide,
        altitude,
    )
    .map_err(|e| e.to_string());
    let polar = polar::polar(
        &glider,
        &PolarOptions {
            alpha_deg: opts.alpha_deg,
            density: density.density,
            stall: true,
            cl_max: None,
            fit_cl: None,
        },
    )?;
    let modes = linear::analyze(&glider, &ModesOptions::default()).map_err(|e| e.to_string());
    let flight = competition_run(&glider, None, opts).map_err(|e| e.to_string());
    let sweep =
        competition::sweep_with(&glider, &opts.sweep, &opts.flight).map_err(|e| e.to_string());
    let unclean = flight.as_ref().is_ok_and(|c| c.summary.stalled || c.looped);
    // No robust flight when no energy of the sweep flies clean: none is recommended.
    let robust_flight = match (&sweep, unclean) {
        (Ok(sw), true) => sw.robust.map(|r| {
            competition_run(&glider, Some(r.energy_ft_lbf), opts).map_err(|e| e.to_string())
        }),
        _ => None,
    };
    Ok(GliderData {
        role,
        file: file.to_path_buf(),
        glider,
        design,
        density,
        trim,
        polar,
        modes,
        flight,
        sweep,
        robust_flight,
    })
}

/// The competition flight at `energy` (none: the file's, else the rule maximum).
fn competition_run(
    glider: &Glider,
    energy: Option<f64>,
    opts: &ReportOptions,
) -> Result<CompetitionRun> {
    let energy = sim::resolve_energy(energy, glider)?;
    let (flight, summary) = sim::competition_flight(glider, energy, &opts.flight)?;
    let samples = sim::sample(&flight, opts.sample_rate_hz)?;
    // The sweep's test (flew backwards at a step), on this flight rather than a second one.
    let looped = flight.flew_backwards();
    Ok(CompetitionRun {
        energy,
        summary,
        looped,
        samples,
    })
}

/// What a design file adds, from its derivation (`derived`, done once by the caller).
fn design_data(d: Design, derived: DesignReport) -> Result<DesignData> {
    let structural = design::structural_checks(&d, &design::mass_properties(&d)?);
    let fuselage_weight_lbf = derived
        .parts
        .iter()
        .filter(|p| p.name == "tube" || p.name == "ballast")
        .map(|p| p.weight_lbf)
        .sum();
    let planform: Vec<PlanformArea> = d
        .surfaces
        .iter()
        .map(|s| {
            let half: f64 = s.sections.iter().map(|x| x.span).sum();
            PlanformArea {
                surface: s.name.clone(),
                both_sides: s.side == Side::Both,
                span_ft: if s.side == Side::Both {
                    2.0 * half
                } else {
                    half
                },
                area_ft2: design::planform_area(s),
            }
        })
        .collect();
    let total_area_ft2 = planform.iter().map(|p| p.area_ft2).sum();
    Ok(DesignData {
        design: d,
        derived,
        planform,
        total_area_ft2,
        structural,
        fuselage_weight_lbf,
    })
}
