//! Cross-check of the linear mode predictions against the nonlinear simulator: the course
//! reference model, the trim-reference linear model, the numerical Jacobian at the trim, and
//! damping and frequency identified from perturbation flights.

use num_complex::Complex64;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::linear::identification::matrix_pencil;
use crate::linear::jacobian::{
    block_eigen, default_steps, from_body, jacobian, to_body, WindState, LATERAL, LONGITUDINAL,
};
use crate::linear::model::{Cm0Convention, LinearModel};
use crate::linear::modes::{self, Character, GroupModes, Mode, ModeName};
use crate::model::aircraft::Glider;
use crate::sim::dynamics::{RigidBody, State};
use crate::sim::flight::{rigid_body, DensityChoice, Flight, FlightOptions};
use crate::sim::integration::{integrate, state_at, Method, Never, Solution};
use crate::sim::trim::{trim, Trim, TrimKind};

/// Integration of the perturbation flights: tight, so that the fitted roots measure the model
/// and not the integrator.
const PERTURBATION_METHOD: Method = Method::Dop853 {
    rtol: 1e-12,
    atol: 1e-12,
};

/// Options of `glidersim crosscheck`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrosscheckOptions {
    /// The reference trim of the trim-reference model, the Jacobian and the flights.
    pub trim: TrimKind,
    /// Perturbation size: largest angle (rad) or relative speed change.
    pub amplitude: f64,
    /// Longest perturbation flight [s]; slower modes are reported as too slow.
    pub max_time: f64,
    pub gravity: f64,
    /// Constant density (the linear model's assumption) or the standard atmosphere.
    pub density: DensityChoice,
    pub stall: bool,
}

impl Default for CrosscheckOptions {
    fn default() -> Self {
        CrosscheckOptions {
            trim: TrimKind::Glide,
            amplitude: 1e-3,
            max_time: 600.0,
            gravity: crate::model::G_STANDARD,
            density: DensityChoice::Constant,
            stall: false,
        }
    }
}

/// Tolerances that make the cross-check fail (and `glidersim crosscheck` exit non-zero).
pub const TOL_JACOBIAN: f64 = 1e-3;
pub const TOL_FIT: f64 = 1e-2;
pub const TOL_FIT_SPIRAL: f64 = 2e-2;
pub const TOL_FIT_SPIRAL_ABS: f64 = 5e-3;

/// Damping rate and damped frequency of one root.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// sigma = -Re(lambda) [1/s].
    pub damping_rate_per_s: f64,
    /// |Im(lambda)| [rad/s].
    pub damped_frequency_rad_s: f64,
}

impl From<Complex64> for Estimate {
    fn from(l: Complex64) -> Self {
        Estimate {
            damping_rate_per_s: -l.re,
            damped_frequency_rad_s: l.im.abs(),
        }
    }
}

/// One row of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct ModeComparison {
    pub mode: ModeName,
    /// Which root of the mode (0 for a pair or a single root; 0 slower, 1 faster for two
    /// real roots).
    pub root: usize,
    pub label: String,
    /// (1) the course reference model.
    pub course: Option<Estimate>,
    /// (2) the trim-reference linear model.
    pub trim_linear: Estimate,
    /// (3) the numerical Jacobian.
    pub jacobian: Estimate,
    /// (4) the perturbation-flight fit, and the same at half the amplitude.
    pub fit: Option<Estimate>,
    pub fit_half_amplitude: Option<Estimate>,
    /// |lambda_trim - lambda_jacobian| / |lambda_jacobian| [%].
    pub trim_vs_jacobian_percent: f64,
    /// Course against trim-reference model, damping rate and damped frequency [%].
    pub course_vs_trim_percent: Option<[Option<f64>; 2]>,
    /// Fit against the Jacobian, damping rate and damped frequency [%].
    pub fit_vs_jacobian_percent: Option<[Option<f64>; 2]>,
    /// Fit at half amplitude against full amplitude, damping rate [%].
    pub amplitude_effect_percent: Option<f64>,
    /// Length of the perturbation flight [s].
    pub flight_time_s: Option<f64>,
    pub note: String,
    /// What the differences say.
    pub reading: String,
    pub pass: bool,
}

/// The cross-check of one glider.
#[derive(Debug, Clone, Serialize)]
pub struct Crosscheck {
    pub name: String,
    pub trim_level: Trim,
    pub trim_glide: Trim,
    pub reference: TrimKind,
    /// Largest relative change of a Jacobian eigenvalue between step sizes h and 2h.
    pub jacobian_step_check: f64,
    pub modes: Vec<ModeComparison>,
    pub pass: bool,
    pub tolerances: String,
    /// Assumptions of the comparison.
    pub notes: Vec<String>,
}

fn pct(a: f64, b: f64) -> Option<f64> {
    (b.abs() > 1e-12).then(|| crate::numeric::percent_error(a, b))
}

fn pct_pair(a: &Estimate, b: &Estimate) -> [Option<f64>; 2] {
    [
        pct(a.damping_rate_per_s, b.damping_rate_per_s),
        pct(a.damped_frequency_rad_s, b.damped_frequency_rad_s),
    ]
}

/// The representative roots of a mode: the upper root of a pair, each root of a real mode.
fn roots_of(m: &Mode) -> Vec<Complex64> {
    match m.character {
        Character::Oscillatory => m
            .lambdas()
            .into_iter()
            .filter(|l| l.im > 0.0)
            .take(1)
            .collect(),
        _ => m.lambdas(),
    }
}

fn find(g: &GroupModes, name: ModeName) -> Option<&Mode> {
    g.mode(name)
}

/// A perturbation flight and its identified root.
pub struct Perturbation {
    pub solution: Solution,
    pub body: RigidBody,
    pub times: Vec<f64>,
    /// Channel deviations from trim (block states).
    pub channels: Vec<Vec<f64>>,
    pub fitted: Complex64,
    /// The linear (Jacobian) root the flight was started on.
    pub predicted: Complex64,
}

/// Fly from trim + amplitude x Re(eigenvector) and identify the mode's root.
#[allow(clippy::too_many_arguments)]
pub fn perturbation_flight(
    body: &RigidBody,
    s0: &WindState,
    altitude: f64,
    block: &[usize; 4],
    lambda: Complex64,
    vector: &[Complex64; 4],
    amplitude: f64,
    duration: f64,
) -> Result<Perturbation> {
    // Rotate the eigenvector so its largest angle-like component is real, then scale it.
    let v0 = s0[0];
    let weight = |i: usize| {
        if block[i] == 0 {
            1.0 / v0
        } else if [3, 4, 5].contains(&block[i]) {
            0.0
        } else {
            1.0
        }
    };
    let (imax, _) = (0..4)
        .map(|i| (i, vector[i].norm() * weight(i)))
        .fold((0, -1.0), |b, x| if x.1 > b.1 { x } else { b });
    let rot = vector[imax].conj() / vector[imax].norm();
    let re: Vec<f64> = vector.iter().map(|c| (c * rot).re).collect();
    let scale = amplitude / (re[imax].abs() * weight(imax));
    let mut s = *s0;
    for i in 0..4 {
        s[block[i]] += re[i] * scale;
    }
    let y0 = to_body(&s, altitude);
    let f = |t: f64, y: &State| body.derivative(t, y);
    let solution = integrate(&f, y0, 0.0, duration, PERTURBATION_METHOD, &Never)?;
    let n = 300;
    let dt = duration / (n - 1) as f64;
    let times: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let mut channels: Vec<Vec<f64>> = (0..4).map(|_| Vec::with_capacity(n)).collect();
    for &t in &times {
        let y = state_at(&f, PERTURBATION_METHOD, &solution.trajectory, t)?;
        let w = from_body(&y);
        for i in 0..4 {
            channels[i].push(w[block[i]] - s0[block[i]]);
        }
    }
    // Each channel normalized by its largest deviation, so all carry weight.
    let norm: Vec<Vec<f64>> = channels
        .iter()
        .map(|c| {
            let mx = c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            c.iter()
                .map(|v| if mx > 0.0 { v / mx } else { 0.0 })
                .collect()
        })
        .filter(|c: &Vec<f64>| c.iter().any(|v| *v != 0.0))
        .collect();
    let order = if lambda.im.abs() > 1e-9 * lambda.norm() {
        2
    } else {
        1
    };
    let poles = matrix_pencil(&norm, dt, order);
    let fitted = poles
        .into_iter()
        .min_by(|a, b| (a - lambda).norm().total_cmp(&(b - lambda).norm()))
        .ok_or_else(|| Error::Invalid("matrix pencil returned no pole".into()))?;
    Ok(Perturbation {
        solution,
        body: body.clone(),
        times,
        channels,
        fitted,
        predicted: lambda,
    })
}

/// Length of a flight that shows a root: four periods or until the envelope falls to 1%,
/// whichever is first (oscillatory), three time constants (real).
pub fn observation_time(l: Complex64) -> f64 {
    let sigma = -l.re;
    if l.im.abs() > 1e-9 * l.norm() {
        let four_periods = 4.0 * 2.0 * std::f64::consts::PI / l.im.abs();
        if sigma > 0.0 {
            // Past a 1% envelope the mode sinks under the second-order response of the others.
            four_periods.min(100f64.ln() / sigma)
        } else {
            four_periods
        }
    } else {
        3.0 / sigma.abs()
    }
}

/// Run the cross-check.
pub fn crosscheck(
    glider: &Glider,
    opts: &CrosscheckOptions,
) -> Result<(Crosscheck, Vec<(String, Perturbation)>)> {
    let a = opts.amplitude;
    if !(a.is_finite() && a > 0.0 && a < 0.1) {
        return Err(crate::error::Error::out_of_range(
            crate::error::Parameter::Amplitude,
            a,
            "must be in (0, 0.1)",
        ));
    }
    let fopts = FlightOptions {
        gravity: opts.gravity,
        density: opts.density,
        stall: opts.stall,
        ground_effect: false,
        ..Default::default()
    };
    let body0 = rigid_body(glider, &fopts);
    let altitude = glider.simulation.ground_altitude + crate::sim::launch::PLATFORM_HEIGHT;
    let trim_level = trim(&body0, TrimKind::LevelWithThrust, altitude)?;
    let trim_glide = trim(&body0, TrimKind::Glide, altitude)?;
    let t = match opts.trim {
        TrimKind::LevelWithThrust => trim_level,
        TrimKind::Glide => trim_glide,
    };
    let body_of = |tr: &Trim| {
        let mut b = body0.clone();
        b.thrust = tr.thrust;
        b
    };
    let body = body_of(&t);
    let rho = body.atmosphere.density(altitude);

    let analyze = |m: &LinearModel| -> Result<(GroupModes, GroupModes)> {
        Ok((modes::longitudinal(m)?, modes::lateral(m)?))
    };
    let course_file = LinearModel::course(glider, rho, opts.gravity, Cm0Convention::File)?;
    let course_zero = LinearModel::course(glider, rho, opts.gravity, Cm0Convention::Zero)?;
    let mut course_cy = course_zero;
    course_cy.derivatives.cy_beta -= course_cy.derivatives.cd0;
    let lin_level = LinearModel::at_trim(&body_of(&trim_level), &trim_level);
    let lin_glide = LinearModel::at_trim(&body_of(&trim_glide), &trim_glide);
    let lin_ref = match opts.trim {
        TrimKind::LevelWithThrust => lin_level,
        TrimKind::Glide => lin_glide,
    };
    let (c_long, c_lat) = analyze(&course_file)?;
    let (z_long, z_lat) = analyze(&course_zero)?;
    let (y_long, y_lat) = analyze(&course_cy)?;
    let (l_long, l_lat) = analyze(&lin_level)?;
    let (g_long, g_lat) = analyze(&lin_glide)?;
    let (r_long, r_lat) = analyze(&lin_ref)?;

    let s0 =
        WindState::from_column_slice(&[t.airspeed, t.alpha, 0.0, 0.0, 0.0, 0.0, 0.0, t.theta, 0.0]);
    let j1 = jacobian(&body, &s0, altitude, &default_steps(t.airspeed, 1.0));
    let j2 = jacobian(&body, &s0, altitude, &default_steps(t.airspeed, 2.0));
    let mut step_check = 0.0f64;
    for block in [&LONGITUDINAL, &LATERAL] {
        let (e1, e2) = (block_eigen(&j1, block), block_eigen(&j2, block));
        for (l, _) in &e1 {
            let d = e2
                .iter()
                .map(|(m, _)| (m - l).norm())
                .fold(f64::INFINITY, f64::min);
            step_check = step_check.max(d / l.norm());
        }
    }

    let mut rows = Vec::new();
    let mut flights = Vec::new();
    let groups: [(&GroupModes, [&GroupModes; 5], &GroupModes, &[usize; 4]); 2] = [
        (
            &r_long,
            [&c_long, &z_long, &y_long, &l_long, &g_long],
            &c_long,
            &LONGITUDINAL,
        ),
        (
            &r_lat,
            [&c_lat, &z_lat, &y_lat, &l_lat, &g_lat],
            &c_lat,
            &LATERAL,
        ),
    ];
    for (reference, chain, course_group, block) in groups {
        let jac = block_eigen(&j1, block);
        for m in &reference.modes {
            if m.character == Character::Neutral {
                continue;
            }
            for (root, lr) in roots_of(m).into_iter().enumerate() {
                let (lj, vj) = jac
                    .iter()
                    .min_by(|a, b| (a.0 - lr).norm().total_cmp(&(b.0 - lr).norm()))
                    .copied()
                    .expect("four Jacobian eigenvalues");
                let trim_vs_jac = (lr - lj).norm() / lj.norm();
                let course =
                    find(course_group, m.name).and_then(|cm| roots_of(cm).get(root).copied());
                // The chain course(file Cm0) -> course(Cm0 = 0) -> CY_beta with CD0 -> level
                // trim -> glide trim.
                let chain_est: Vec<Option<Estimate>> = chain
                    .iter()
                    .map(|g| {
                        find(g, m.name)
                            .and_then(|cm| roots_of(cm).get(root).copied())
                            .map(Estimate::from)
                    })
                    .collect();
                let reading_course =
                    course_reading(&chain_est, opts.trim, &trim_level, &trim_glide, glider);
                let duration = observation_time(lj);
                let label = if roots_of(m).len() > 1 {
                    format!("{} (root {})", m.label, root + 1)
                } else {
                    m.label.to_string()
                };
                let mut row = ModeComparison {
                    mode: m.name,
                    root,
                    label: label.clone(),
                    course: course.map(Estimate::from),
                    trim_linear: lr.into(),
                    jacobian: lj.into(),
                    fit: None,
                    fit_half_amplitude: None,
                    trim_vs_jacobian_percent: 100.0 * trim_vs_jac,
                    course_vs_trim_percent: course.map(|c| pct_pair(&c.into(), &lr.into())),
                    fit_vs_jacobian_percent: None,
                    amplitude_effect_percent: None,
                    flight_time_s: None,
                    note: String::new(),
                    reading: String::new(),
                    pass: trim_vs_jac <= TOL_JACOBIAN,
                };
                if duration > opts.max_time {
                    row.note = format!(
                        "too slow to identify: needs {duration:.0} s of flight, limit {:.0} s",
                        opts.max_time
                    );
                } else if duration < 1e-3 {
                    row.note = format!("too fast to identify: time constant {:.2e} s", duration);
                } else {
                    let full = perturbation_flight(
                        &body,
                        &s0,
                        altitude,
                        block,
                        lj,
                        &vj,
                        opts.amplitude,
                        duration,
                    )?;
                    let half = perturbation_flight(
                        &body,
                        &s0,
                        altitude,
                        block,
                        lj,
                        &vj,
                        0.5 * opts.amplitude,
                        duration,
                    )?;
                    let (ef, eh) = (Estimate::from(full.fitted), Estimate::from(half.fitted));
                    let d = pct_pair(&ef, &lj.into());
                    let tol = if m.name == ModeName::Spiral {
                        TOL_FIT_SPIRAL
                    } else {
                        TOL_FIT
                    };
                    let ok = |p: Option<f64>, abs: f64| match p {
                        None => {
                            abs < 1e-9 || (m.name == ModeName::Spiral && abs <= TOL_FIT_SPIRAL_ABS)
                        }
                        Some(p) => {
                            p.abs() <= 100.0 * tol
                                || (m.name == ModeName::Spiral && abs <= TOL_FIT_SPIRAL_ABS)
                        }
                    };
                    let fit_ok = ok(d[0], (ef.damping_rate_per_s + lj.re).abs())
                        && ok(d[1], (ef.damped_frequency_rad_s - lj.im.abs()).abs());
                    row.pass &= fit_ok;
                    row.fit = Some(ef);
                    row.fit_half_amplitude = Some(eh);
                    row.fit_vs_jacobian_percent = Some(d);
                    row.amplitude_effect_percent =
                        pct(eh.damping_rate_per_s, ef.damping_rate_per_s);
                    row.flight_time_s = Some(duration);
                    row.note = format!(
                        "perturbation {:.1e} along the Jacobian eigenvector, {duration:.2} s of flight",
                        opts.amplitude
                    );
                    flights.push((label.clone(), full));
                }
                row.reading = format!(
                    "{reading_course}; trim model vs Jacobian {:.2e}%: {}{}",
                    row.trim_vs_jacobian_percent,
                    if trim_vs_jac <= TOL_JACOBIAN {
                        "the trim model is the linearization of the simulator"
                    } else {
                        "DISAGREE: the trim model misses a term of the simulator"
                    },
                    match (row.fit_vs_jacobian_percent, row.amplitude_effect_percent) {
                        (Some(d), Some(a)) => format!(
                            "; flight fit {:+.3}% in damping, {} in frequency, amplitude effect {:+.3}%{}",
                            d[0].unwrap_or(0.0),
                            d[1].map(|x| format!("{x:+.3}%")).unwrap_or_else(|| "n/a".into()),
                            a,
                            if a.abs() > 0.1 { " (nonlinear)" } else { " (linear range)" }
                        ),
                        _ => String::new(),
                    }
                );
                rows.push(row);
            }
        }
    }
    let pass = rows.iter().all(|r| r.pass) && step_check < 1e-4;
    Ok((
        Crosscheck {
            name: glider.name.clone(),
            trim_level,
            trim_glide,
            reference: opts.trim,
            jacobian_step_check: step_check,
            modes: rows,
            pass,
            tolerances: format!(
                "trim model vs Jacobian {:.1}%; flight fit vs Jacobian {:.0}% in damping rate and damped frequency ({:.0}% or {} 1/s for the spiral); Jacobian step sizes h vs 2h 1e-4",
                100.0 * TOL_JACOBIAN,
                100.0 * TOL_FIT,
                100.0 * TOL_FIT_SPIRAL,
                TOL_FIT_SPIRAL_ABS
            ),
            notes: vec![
                format!(
                    "density {} (the linear model has no density gradient); stall {}; no ground effect",
                    match opts.density {
                        DensityChoice::Standard => "from the 1976 standard atmosphere",
                        _ => "constant",
                    },
                    if opts.stall { "on" } else { "off" }
                ),
                "trim-reference model in stability axes fixed to the body at the trim alpha, derivatives from the aerodynamic model by central differences".into(),
            ],
        },
        flights,
    ))
}

/// Attribute the course-vs-trim difference along the chain course(file Cm0) ->
/// course(Cm0 = 0) -> course with CY_beta = CS_beta - CD0 -> level trim -> glide trim.
fn course_reading(
    chain: &[Option<Estimate>],
    kind: TrimKind,
    level: &Trim,
    glide: &Trim,
    g: &Glider,
) -> String {
    let Some(Some(first)) = chain.first() else {
        return "no matching course mode".into();
    };
    let last = match kind {
        TrimKind::LevelWithThrust => 4,
        TrimKind::Glide => 5,
    };
    let steps = [
        format!("Cm0 convention (file Cm0 {:+.5} vs trim 0)", g.aero.pitch.cm0),
        "side force from drag (CY_beta = CS_beta - CD0 instead of the course's CS_beta)".to_string(),
        format!(
            "reference lift and speed (trim alpha {:+.3} deg, CL {:.4}, V {:.3} ft/s vs alpha 0, CL0 {:.4})",
            level.alpha.to_degrees(),
            level.cl,
            level.airspeed,
            g.aero.lift.cl0
        ),
        format!("glide angle (theta0 = gamma = {:+.3} deg, no thrust)", glide.gamma.to_degrees()),
    ];
    let mut parts = Vec::new();
    let mut largest = (0.0f64, String::new());
    let mut prev = *first;
    for k in 1..last {
        let Some(Some(next)) = chain.get(k) else {
            continue;
        };
        let d = pct(next.damping_rate_per_s, prev.damping_rate_per_s).unwrap_or(0.0);
        let w = pct(next.damped_frequency_rad_s, prev.damped_frequency_rad_s).unwrap_or(0.0);
        parts.push(format!(
            "{} {:+.2}%/{:+.2}%",
            steps[k - 1].split(" (").next().unwrap_or(""),
            d,
            w
        ));
        if d.abs().max(w.abs()) > largest.0 {
            largest = (d.abs().max(w.abs()), steps[k - 1].clone());
        }
        prev = *next;
    }
    if largest.0 < 1e-3 {
        "course and trim models agree".into()
    } else {
        format!(
            "course vs trim (damping/frequency): {}; mostly the {}",
            parts.join(", "),
            largest.1
        )
    }
}

/// The perturbation flight as a [`Flight`], for the logging sinks.
pub fn as_flight(p: &Perturbation) -> Flight {
    let y0 = p.solution.trajectory.states[0];
    let w = from_body(&y0);
    Flight {
        solution: p.solution.clone(),
        model: p.body.clone(),
        start: crate::model::aircraft::InitialState {
            airspeed: w[0],
            altitude: -y0[crate::sim::dynamics::idx::Z],
            heading: w[8],
            elevation: w[7],
            bank: w[6],
            alpha: w[1],
            beta: w[2],
            p: w[3],
            q: w[4],
            r: w[5],
        },
        method: PERTURBATION_METHOD,
        notes: vec![crate::sim::Note::new(
            crate::sim::NoteKind::Origin,
            "cross-check perturbation flight",
        )],
    }
}

fn est(e: &Option<Estimate>) -> String {
    match e {
        Some(e) => format!(
            "{:>9.5} {:>9.5}",
            e.damping_rate_per_s, e.damped_frequency_rad_s
        ),
        None => format!("{:>9} {:>9}", "-", "-"),
    }
}

/// The text report.
pub fn render_text(c: &Crosscheck) -> String {
    let mut s = format!("glidersim crosscheck: {}\n", c.name);
    for (what, t) in [
        ("level flight, thrust = drag", &c.trim_level),
        ("steady glide", &c.trim_glide),
    ] {
        s += &format!(
            "  trim ({what}): alpha {:+.5} deg, V {:.5} ft/s, gamma {:+.5} deg, theta {:+.5} deg, thrust {:.6} lbf, CL {:.6}, CD {:.6}; residuals {:.1e} {:.1e} {:.1e} ({} Newton iterations)\n",
            t.alpha.to_degrees(),
            t.airspeed,
            t.gamma.to_degrees(),
            t.theta.to_degrees(),
            t.thrust,
            t.cl,
            t.cd,
            t.residuals[0],
            t.residuals[1],
            t.residuals[2],
            t.iterations
        );
    }
    s += &format!(
        "  reference: {:?}; Jacobian eigenvalues change by {:.1e} (relative) between step sizes h and 2h\n",
        c.reference, c.jacobian_step_check
    );
    s += "  damping rate [1/s] and damped frequency [rad/s]:\n";
    s += "  mode                              (1) course          (2) trim model      (3) Jacobian        (4) flight fit      pass\n";
    for m in &c.modes {
        s += &format!(
            "  {:<32} {}  {}  {}  {}  {}\n",
            m.label,
            est(&m.course),
            est(&Some(m.trim_linear)),
            est(&Some(m.jacobian)),
            est(&m.fit),
            if m.pass { "yes" } else { "NO" }
        );
        s += &format!("      {}\n", m.reading);
        if !m.note.is_empty() {
            s += &format!("      {}\n", m.note);
        }
    }
    s += &format!("  tolerances: {}\n", c.tolerances);
    for n in &c.notes {
        s += &format!("  note: {n}\n");
    }
    s += &format!(
        "  result: {}\n",
        if c.pass {
            "all comparisons within tolerance"
        } else {
            "FAILED"
        }
    );
    s
}
