//! `glidersim optimize`: the differential evolution on problems with known optima, its
//! reproducibility across thread counts, and a short glider run whose result is checked
//! against every rule by the rule code and by a recomputation here.

mod common;

use glidersim::design::{check_rules, derive, load_design, mass_properties, parse_design};
use glidersim::tools::{
    differential_evolution, optimize, Control, DeOptions, GliderProblem, Objective,
    OptimizeOptions, Problem, Scored, StopReason,
};

struct Rosenbrock {
    shift: [f64; 4],
}

impl Problem for Rosenbrock {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-5.0, 5.0); 4]
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        // Maximize minus the shifted Rosenbrock function; optimum at x = shift + 1, value 0.
        let y: Vec<f64> = x.iter().zip(&self.shift).map(|(a, s)| a - s).collect();
        let f: f64 = (0..3)
            .map(|i| 100.0 * (y[i + 1] - y[i] * y[i]).powi(2) + (1.0 - y[i]).powi(2))
            .sum();
        Scored {
            objective: -f,
            violation: 0.0,
            detail: (),
        }
    }
}

#[test]
fn finds_the_shifted_rosenbrock_optimum() {
    let p = Rosenbrock {
        shift: [0.5, -1.25, 2.0, -0.75],
    };
    let opts = DeOptions {
        population: 40,
        generations: 600,
        seed: 7,
        ..Default::default()
    };
    let r = differential_evolution(&p, &opts, &|| {}).unwrap();
    for (x, s) in r.best_x.iter().zip(&p.shift) {
        // Rosenbrock's valley is flat along its floor: 1e-4 in x is about 1e-8 in f.
        assert!((x - (s + 1.0)).abs() < 1e-4, "{:?}", r.best_x);
    }
    assert!(r.best.objective > -1e-8);
    // Elitist selection: the best never gets worse.
    assert!(r
        .history
        .windows(2)
        .all(|w| w[1].best_objective >= w[0].best_objective));
}

/// Rises to a cliff at x0 = 0.7317 and drops to -10 beyond it (like range against energy).
struct Cliff;

impl Problem for Cliff {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0), (-1.0, 1.0)]
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        let f = if x[0] <= 0.7317 { x[0] } else { -10.0 };
        Scored {
            objective: f - (x[1] - 0.3).powi(2),
            violation: 0.0,
            detail: (),
        }
    }
}

#[test]
fn converges_on_a_cliff_edge_from_the_side_that_flies() {
    let r = differential_evolution(
        &Cliff,
        &DeOptions {
            population: 20,
            generations: 200,
            seed: 3,
            ..Default::default()
        },
        &|| {},
    )
    .unwrap();
    assert!(
        r.best_x[0] <= 0.7317 && r.best_x[0] > 0.7317 - 1e-6,
        "{:?}",
        r.best_x
    );
    assert!((r.best_x[1] - 0.3).abs() < 1e-3);
}

/// Maximize x + y inside the unit circle: optimum (1, 1)/sqrt(2) on the constraint.
struct Disc;

impl Problem for Disc {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-2.0, 2.0); 2]
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        Scored {
            objective: x[0] + x[1],
            violation: (x[0] * x[0] + x[1] * x[1] - 1.0).max(0.0),
            detail: (),
        }
    }
}

#[test]
fn meets_an_active_constraint() {
    let r = differential_evolution(
        &Disc,
        &DeOptions {
            population: 20,
            generations: 300,
            seed: 5,
            ..Default::default()
        },
        &|| {},
    )
    .unwrap();
    let s = 0.5f64.sqrt();
    assert_eq!(r.best.violation, 0.0);
    assert!(
        (r.best_x[0] - s).abs() < 1e-3 && (r.best_x[1] - s).abs() < 1e-3,
        "{:?}",
        r.best_x
    );
}

fn small_run(threads: usize, seed: u64) -> glidersim::tools::OptimizeReport {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let opts = OptimizeOptions {
        objective: Objective::Range,
        de: DeOptions {
            population: 10,
            generations: 4,
            seed,
            ..Default::default()
        },
        ..Default::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| optimize(&d, &opts, &|| {})).unwrap()
}

#[test]
fn same_seed_same_result_on_one_and_two_threads() {
    let (a, b) = (small_run(1, 11), small_run(2, 11));
    assert_eq!(a.best_x, b.best_x);
    let objectives = |r: &glidersim::tools::OptimizeReport| -> Vec<(f64, f64, f64)> {
        r.history
            .iter()
            .map(|h| (h.best_objective, h.best_violation, h.feasible_share))
            .collect()
    };
    assert_eq!(objectives(&a), objectives(&b));
    assert_eq!(a.design_json, b.design_json);
    let p = Rosenbrock { shift: [0.0; 4] };
    let opts = DeOptions {
        population: 12,
        generations: 30,
        seed: 9,
        ..Default::default()
    };
    let run = |t: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap();
        pool.install(|| differential_evolution(&p, &opts, &|| {}).unwrap().best_x)
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn the_optimum_satisfies_every_rule_and_beats_its_start() {
    let r = small_run(2, 4);
    // Read the written design file back: the rule code on it.
    let d = parse_design(&r.design_json.to_string(), "optimized.json".as_ref()).unwrap();
    let mass = mass_properties(&d).unwrap();
    for rule in check_rules(&d, &mass) {
        assert!(rule.passed, "{}: {}", rule.rule, rule.detail);
    }
    // Independently: foam area, tube, ballast on the tube, joins, Eq. 1 from the part weights.
    let area: f64 = d
        .surfaces
        .iter()
        .map(|s| {
            let half: f64 = s
                .sections
                .iter()
                .map(|x| x.span * (x.root_chord + x.tip_chord) / 2.0)
                .sum();
            if s.side == glidersim::design::Side::Both {
                2.0 * half
            } else {
                half
            }
        })
        .sum();
    assert!(area <= 9.0, "foam {area}");
    assert!(d.tube.length <= 6.0);
    let (aft, fore) = (d.tube.aft_end_x, d.tube.aft_end_x + d.tube.length);
    assert!(d.ballast.aft_face_x >= aft && d.ballast.aft_face_x + d.ballast.thickness <= fore);
    for s in &d.surfaces {
        let x = s.root_quarter_chord[0];
        assert!(x >= aft - 1e-12 && x <= fore + 1e-12 && s.root_quarter_chord[1] == 0.0);
    }
    let report = derive(&d).unwrap();
    let weight = |n: &str| {
        report
            .parts
            .iter()
            .find(|p| p.name == n)
            .unwrap()
            .weight_lbf
    };
    let w_f = weight("tube") + weight("ballast");
    for (k, s) in d.surfaces.iter().enumerate().take(2) {
        let b = 2.0 * s.sections.iter().map(|x| x.span).sum::<f64>();
        let sa: f64 = 2.0
            * s.sections
                .iter()
                .map(|x| x.span * (x.root_chord + x.tip_chord) / 2.0)
                .sum::<f64>();
        let limit = 16.0 * 0.12 * 7200.0 * report.parts[k].weight_lbf / (21.0 * w_f * b * 0.804);
        assert!(
            b * b / sa <= limit,
            "{}: R_A {} > {limit}",
            s.name,
            b * b / sa
        );
    }
    assert!(r.optimum.feasible);
    // The baseline is in the initial population (flown at 8 ft-lbf: 1,348 ft) and selection is
    // elitist, so the optimum is at least that.
    assert!(
        r.history[0].best_objective >= 1340.0,
        "{}",
        r.history[0].best_objective
    );
    assert!(r
        .history
        .windows(2)
        .all(|w| w[1].best_objective >= w[0].best_objective));
    // The written course JSON flies at its launch energy (default integrator) and the range
    // reported for the optimum's best energy is not below it.
    let g = glidersim::model::parse(&r.course_json.to_string(), "c.json".as_ref()).unwrap();
    let e = g.launch_energy.unwrap();
    let (_, s) = glidersim::competition_flight(&g, e, &Default::default()).unwrap();
    assert!(!s.stalled);
    let best = r.optimum.best_energy.unwrap();
    assert!(best.range_ft >= s.range_ft - 1e-6 || best.energy_ft_lbf != e);
}

#[test]
fn the_yaw_stability_floor_is_kept_and_bad_limits_are_refused() {
    // The baseline design has Cn_beta 0.077 (lifting line, README): a floor of 0.09 rules
    // the baseline itself out, with the margin reported.
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let mut opts = OptimizeOptions {
        objective: Objective::Range,
        de: DeOptions {
            population: 10,
            generations: 4,
            seed: 3,
            ..Default::default()
        },
        ..Default::default()
    };
    opts.stability.cn_beta_min = 0.09;
    // The short search finds no candidate above the floor: that is an error naming it, and
    // nothing called an optimum.
    match optimize(&d, &opts, &|| {}) {
        Err(glidersim::Error::NoFeasibleDesign { blocked, .. }) => assert!(
            blocked.iter().any(|(c, n)| c.contains("Cn_beta") && *n > 0),
            "{blocked:?}"
        ),
        Err(e) => panic!("{e}"),
        // A lucky search may meet it; then its optimum does.
        Ok(r) => assert!(r.optimum.feasible),
    }
    let problem = glidersim::tools::GliderProblem::new(d.clone(), opts.clone()).unwrap();
    let baseline = glidersim::tools::evaluate_for_report(&problem, &d);
    let floor = |e: &glidersim::tools::Evaluated| {
        e.constraints
            .iter()
            .find(|c| c.constraint.contains("Cn_beta"))
            .map(|c| (c.value, c.margin))
            .expect("the Cn_beta constraint is reported")
    };
    let (base_value, base_margin) = floor(&baseline);
    assert!(base_value < 0.09 && base_margin < 0.0 && !baseline.feasible);
    // A floor the short search can meet (the baseline's 0.077 is above it): its optimum is
    // feasible, and re-derived independently it meets the floor.
    let mut met = opts.clone();
    met.stability.cn_beta_min = 0.05;
    let r2 = optimize(&d, &met, &|| {}).unwrap();
    assert!(r2.optimum.feasible);
    let optimum = parse_design(&r2.design_json.to_string(), "o.json".as_ref()).unwrap();
    // The search's grid is `derive`'s: the same number (to the design file's round trip).
    let cn_beta = derive(&optimum).unwrap().derivatives.cn_beta;
    assert!(cn_beta >= 0.05 - 1e-9, "Cn_beta {cn_beta}");
    let (value, margin) = floor(&r2.optimum);
    assert!(margin >= 0.0 && (margin - (value - 0.05)).abs() < 1e-12);
    for (field, value) in [("cn", f64::NAN), ("max", 0.01), ("spiral", 0.0)] {
        let mut bad = opts.clone();
        match field {
            "cn" => bad.stability.cn_beta_min = value,
            "max" => bad.stability.static_margin_max = value,
            _ => bad.stability.spiral_doubling_min_s = value,
        }
        let e = optimize(&d, &bad, &|| {}).unwrap_err();
        assert!(
            matches!(e, glidersim::Error::OutOfRange { .. }),
            "{field}: {e}"
        );
    }
}

#[test]
fn the_energy_search_finds_a_clean_band_below_its_last_two_ft_lbf_step() {
    // An earlier shipped optimum (a light glider, kept as tests/data/light-optimum.json) flies
    // clean only up to about 1.68 ft-lbf: every 2 ft-lbf step from 20 down to 2 stalls, so the
    // search must try its lowest energy (1 ft-lbf) too. The sweep's bisected cliff is the
    // independent reference.
    let g = glidersim::model::load(&common::repo().join("tests/data/light-optimum.json")).unwrap();
    let opts = glidersim::sim::FlightOptions::default();
    let tol = 1.0 / 64.0;
    let found = glidersim::tools::energy_search(&g, 0.0, tol, &opts).unwrap();
    let sweep = glidersim::tools::sweep_with(&g, &glidersim::tools::SweepOptions::default(), &opts)
        .unwrap();
    let cliff = sweep.cliff.expect("the optimum stalls at 20 ft-lbf");
    assert!(!found.stalled, "{found:?}");
    assert!(
        (found.cliff_ft_lbf - cliff.energy_ft_lbf).abs() <= tol + 1e-3,
        "search cliff {} against the sweep's {}",
        found.cliff_ft_lbf,
        cliff.energy_ft_lbf
    );
    // Its best clean flight is within the golden-section tolerance's range loss of the
    // sweep's refined best (range is flat near the optimum: a few feet).
    assert!(
        found.range_ft > sweep.best.range_ft - 10.0 && found.range_ft <= sweep.best.range_ft + 1e-6
    );
}

#[test]
fn the_wing_variable_is_its_share_of_the_eq1_limit_and_encoding_inverts_the_design() {
    // For random points: the design's main-wing R_A / Eq. 1 limit (the rule code's
    // structural check, a second computation) equals the variable, and encoding the design
    // (a two-section wing) gives the point back.
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let p = GliderProblem::new(d, OptimizeOptions::default()).unwrap();
    let bounds = p.bounds();
    let mut rng = glidersim::model::SplitMix64::new(17);
    for _ in 0..50 {
        let x: Vec<f64> = bounds.iter().map(|(a, b)| rng.range(*a, *b)).collect();
        let design = p.design(&x);
        let mass = mass_properties(&design).unwrap();
        let c = &glidersim::design::structural_checks(&design, &mass)[0];
        assert!(
            (c.aspect_ratio / c.limit - x[0]).abs() < 1e-9,
            "R_A {} / limit {} against {}",
            c.aspect_ratio,
            c.limit,
            x[0]
        );
        // The tube: at most 6 ft, from the aftmost tail root to at least the wing root.
        let fore = design.tube.aft_end_x + design.tube.length;
        assert!(design.tube.length <= 6.0 + 1e-12 && fore >= -1e-12);
        let back = p.encode(&design).unwrap();
        for (k, (a, b)) in back.iter().zip(&x).enumerate() {
            // Airfoil variables come back as 0.25 or 0.75 (the same airfoil).
            if k == 12 || k == 18 {
                assert_eq!(*a < 0.5, *b < 0.5);
            } else if k == 26 {
                // The static margin share: the ballast slides to it (a margin the lifting
                // line gives the design back to its Newton tolerance), unless the washer
                // stopped at an end of the tube short of it.
                let (aft, fore) = (
                    design.tube.aft_end_x,
                    design.tube.aft_end_x + design.tube.length - design.ballast.thickness,
                );
                let inside = design.ballast.aft_face_x > aft + 1e-12
                    && design.ballast.aft_face_x < fore - 1e-12;
                assert!(
                    !inside || (a - b).abs() < 1e-6,
                    "static margin share {a} against {b}"
                );
            } else {
                assert!(
                    (a - b).abs() < 1e-9 * (1.0 + b.abs()),
                    "variable {k}: {a} against {b}"
                );
            }
        }
    }
}

/// A design balanced onto the static margin floor (its share variable 0, where the best designs
/// sit) meets the floor: the balance lands within about 1e-8 of its target, on either side, and
/// with the floor itself as the target 14 of these 24 designs came out below it by 1.4e-16 to
/// 9.3e-15, infeasible by rounding alone (so was the re-encoded best known design, which a warm
/// start then dropped). The washer is balanced `MARGIN_INSET` (1e-6) inside.
#[test]
fn designs_balanced_onto_the_margin_floor_meet_it() {
    use glidersim::tools::{Grid, MARGIN_INSET};
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let p = GliderProblem::new(d, OptimizeOptions::default()).unwrap();
    let floor = OptimizeOptions::default().stability.static_margin_min;
    let bounds = p.bounds();
    let mut rng = glidersim::model::SplitMix64::new(23);
    let mut checked = 0;
    for _ in 0..1000 {
        if checked == 24 {
            break;
        }
        let mut x: Vec<f64> = bounds.iter().map(|(a, b)| rng.range(*a, *b)).collect();
        x[26] = 0.0;
        let design = p.design_on(&x, Grid::Search);
        let a = p.assess_design(&design, Grid::Search);
        let Some(report) = a.report else { continue };
        let (aft, fore) = (
            design.tube.aft_end_x,
            design.tube.aft_end_x + design.tube.length - design.ballast.thickness,
        );
        let x_washer = design.ballast.aft_face_x;
        if x_washer <= aft + 1e-12 || x_washer >= fore - 1e-12 {
            continue; // the washer stopped at an end of the tube, short of the margin
        }
        let sm = report.derivatives.static_margin;
        assert!(sm >= floor, "static margin {sm} below the floor {floor}");
        assert!((sm - floor - MARGIN_INSET).abs() < 1e-7, "{sm}");
        checked += 1;
    }
    assert_eq!(
        checked, 24,
        "too few designs reached the balance in 1,000 draws"
    );
}

/// The Rosenbrock problem, stopping its search through a token after `after` evaluations.
struct Stopping {
    inner: Rosenbrock,
    count: std::sync::atomic::AtomicUsize,
    after: usize,
    control: Control,
}

impl Problem for Stopping {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.inner.bounds()
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        if self.count.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1 >= self.after {
            self.control.stop();
        }
        self.inner.evaluate(x)
    }
}

#[test]
fn a_stopped_search_returns_its_best_so_far_and_says_why() {
    let control = Control::default();
    let p = Stopping {
        inner: Rosenbrock { shift: [0.0; 4] },
        count: Default::default(),
        after: 100,
        control: control.clone(),
    };
    let opts = DeOptions {
        population: 20,
        generations: 100,
        seed: 2,
        control: control.clone(),
        ..Default::default()
    };
    let r = differential_evolution(&p, &opts, &|| {}).unwrap();
    assert_eq!(r.stopped, Some(StopReason::Cancelled));
    // Stopped between evaluations: the 100th sets the token, nothing after it is evaluated
    // (on one thread exactly 100; in-flight evaluations on more threads finish).
    let n = p.count.load(std::sync::atomic::Ordering::SeqCst);
    assert_eq!(r.evaluations, n);
    assert!(
        (100..100 + rayon::current_num_threads()).contains(&n),
        "{n}"
    );
    // The best so far is the best of the points evaluated: re-evaluated independently.
    assert_eq!(p.inner.evaluate(&r.best_x).objective, r.best.objective);
    assert_eq!(control.best_objective(), Some(r.best.objective));
    // A token set before the start: nothing is evaluated, which is an error, not an optimum.
    let e = differential_evolution(&p.inner, &opts, &|| {}).unwrap_err();
    assert!(
        e.to_string().contains("stopped before any candidate"),
        "{e}"
    );
}

/// A problem whose every evaluation takes 2 ms.
struct Slow;

impl Problem for Slow {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-1.0, 1.0); 3]
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        std::thread::sleep(std::time::Duration::from_millis(2));
        Scored {
            objective: -x.iter().map(|v| v * v).sum::<f64>(),
            violation: 0.0,
            detail: (),
        }
    }
}

#[test]
fn the_time_limit_ends_the_search_early() {
    // 10,000 evaluations of 2 ms would take at least 10 s on two threads; 0.3 s allows at most
    // 0.3 / 0.002 x threads (+ those in flight) of them.
    let opts = DeOptions {
        population: 20,
        generations: 499,
        time_limit_s: Some(0.3),
        ..Default::default()
    };
    let t = std::time::Instant::now();
    let r = differential_evolution(&Slow, &opts, &|| {}).unwrap();
    assert_eq!(r.stopped, Some(StopReason::TimeLimit));
    let threads = rayon::current_num_threads();
    assert!(
        r.evaluations <= 150 * threads + threads,
        "{}",
        r.evaluations
    );
    assert!(t.elapsed().as_secs_f64() < 5.0);
    assert!(r.history.last().unwrap().elapsed_s >= 0.0);
}

/// An ill-conditioned ellipsoid turned off the axes: maximize -sum 10^(4 i / (n - 1)) y_i^2,
/// y = Q (x - c), Q two Householder reflections (no axis of it along a variable), on
/// [-3, 3]^8; optimum x = c, value 0. Its valleys run diagonally at an axis ratio of 100,
/// which a search along one variable at a time crawls along and CMA-ES learns.
struct TurnedEllipsoid;

impl TurnedEllipsoid {
    const N: usize = 8;
    fn centre(i: usize) -> f64 {
        0.3 * i as f64 - 1.1
    }
}

impl Problem for TurnedEllipsoid {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-3.0, 3.0); Self::N]
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        let n = Self::N;
        let mut y: Vec<f64> = (0..n).map(|i| x[i] - Self::centre(i)).collect();
        for v in [
            (0..n).map(|i| 1.0 + i as f64).collect::<Vec<f64>>(),
            (0..n)
                .map(|i| if i % 2 == 0 { 1.0 } else { -0.5 })
                .collect(),
        ] {
            let vv: f64 = v.iter().map(|a| a * a).sum();
            let vy: f64 = v.iter().zip(&y).map(|(a, b)| a * b).sum();
            for (yi, vi) in y.iter_mut().zip(&v) {
                *yi -= 2.0 * vy / vv * vi;
            }
        }
        let f: f64 = (0..n)
            .map(|i| 10f64.powf(4.0 * i as f64 / (n - 1) as f64) * y[i] * y[i])
            .sum();
        Scored {
            objective: -f,
            violation: 0.0,
            detail: (),
        }
    }
}

/// The search of the ellipsoid tests: 20 x 150, seed 2 (3,020 evaluations).
fn ellipsoid_search() -> DeOptions {
    DeOptions {
        population: 20,
        generations: 150,
        seed: 2,
        ..Default::default()
    }
}

#[test]
fn the_local_stage_follows_a_turned_ill_conditioned_valley_to_its_optimum() {
    let opts = ellipsoid_search();
    let r = differential_evolution(&TurnedEllipsoid, &opts, &|| {}).unwrap();
    // f < 1e-6 puts |y| = |x - c| within 1e-3 (every weight at least 1, Q orthogonal). The
    // evolution alone on the same 3,020 evaluations (polish 0) reaches f = 0.022, |x - c| up
    // to 0.066; the local stage 6.5e-8.
    assert!(
        r.best.objective > -1e-6,
        "{:?} {:?}",
        r.best.objective,
        r.best_x
    );
    for (i, x) in r.best_x.iter().enumerate() {
        assert!(
            (x - TurnedEllipsoid::centre(i)).abs() < 1e-3,
            "{:?}",
            r.best_x
        );
    }
    assert!(r.evaluations <= opts.budget());
}

/// [`TurnedEllipsoid`] with 40 fixed variables (lower == upper) between its eight: variable
/// `6 k` is the ellipsoid's k-th, the five after it fixed at 0.1 times their index.
struct PaddedEllipsoid;

impl PaddedEllipsoid {
    const N: usize = 6 * TurnedEllipsoid::N;
    fn free(i: usize) -> bool {
        i.is_multiple_of(6)
    }
}

impl Problem for PaddedEllipsoid {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        (0..Self::N)
            .map(|i| {
                if Self::free(i) {
                    (-3.0, 3.0)
                } else {
                    (0.1 * i as f64, 0.1 * i as f64)
                }
            })
            .collect()
    }
    fn evaluate(&self, x: &[f64]) -> Scored<()> {
        let y: Vec<f64> = x.iter().step_by(6).copied().collect();
        TurnedEllipsoid.evaluate(&y)
    }
}

/// Fixed variables are no dimensions of the local stage: with 40 of them between its eight, the
/// turned ellipsoid reaches its optimum as it does without (when the stage sized its constants
/// for all 48 variables, its covariance learnt at a rate 2 / (n + 1.3)^2 about 28 times slower,
/// and the same budget ended at an objective of -2.13 instead, with the fixed variables last;
/// with them between, as here, the eigensolver left their axes of C at rounding size, not zero,
/// and until the samples pinned them the stage ended at -430), and the stage's generations are
/// Hansen's population for the eight free variables, 4 + floor(3 ln 8) = 10 (15 for 48),
/// doubled at each restart.
#[test]
fn fixed_variables_do_not_count_in_the_local_stage() {
    let opts = ellipsoid_search();
    let r = differential_evolution(&PaddedEllipsoid, &opts, &|| {}).unwrap();
    assert!(r.best.objective > -1e-6, "{:?}", r.best.objective);
    // The local stage's rows: those past the evolution's tenth of the budget.
    let de_budget = opts.budget() - (opts.polish * opts.budget() as f64) as usize;
    let local: Vec<usize> = r
        .history
        .iter()
        .filter(|h| h.evaluations > de_budget)
        .map(|h| h.population)
        .collect();
    assert!(local.len() > 100, "{}", local.len());
    assert!(local.iter().all(|p| [10, 20, 40].contains(p)), "{local:?}");
    for (i, x) in r.best_x.iter().enumerate() {
        if !PaddedEllipsoid::free(i) {
            assert_eq!(*x, 0.1 * i as f64);
        }
    }
}

#[test]
fn the_polish_converges_onto_an_active_bound_and_the_population_shrinks() {
    // Maximize -(x - 2)^2 - (y - 0.3)^2 on [-1, 1]^2: the optimum x = 1 is on the bound, y
    // inside; the population shrinks linearly to its final size.
    struct Edge;
    impl Problem for Edge {
        type Detail = ();
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(-1.0, 1.0); 2]
        }
        fn evaluate(&self, x: &[f64]) -> Scored<()> {
            Scored {
                objective: -(x[0] - 2.0).powi(2) - (x[1] - 0.3).powi(2),
                violation: 0.0,
                detail: (),
            }
        }
    }
    let opts = DeOptions {
        population: 20,
        generations: 30,
        final_population: 6,
        seed: 4,
        ..Default::default()
    };
    let r = differential_evolution(&Edge, &opts, &|| {}).unwrap();
    assert_eq!(r.best_x[0], 1.0);
    assert!((r.best_x[1] - 0.3).abs() < 1e-4, "{:?}", r.best_x);
    let sizes: Vec<usize> = r.history.iter().map(|h| h.population).collect();
    assert_eq!(sizes[0], 20);
    // The evolution shrinks to 6; the local stage's generations are Hansen's population for
    // two variables (also 6), doubled at each restart.
    let evolution = sizes.iter().position(|&s| s == 6).expect("shrinks to 6");
    assert!(sizes[..=evolution].windows(2).all(|w| w[1] <= w[0]));
    assert!(
        sizes[evolution..]
            .iter()
            .all(|s| [6, 12, 24, 48, 96].contains(s)),
        "{sizes:?}"
    );
    assert!(r.evaluations <= opts.budget());
}

#[test]
fn a_population_file_round_trips_and_resumes_a_search() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let p = GliderProblem::new(d, OptimizeOptions::default()).unwrap();
    let vars = p.variables();
    let pts = vec![p.encode(&p.template).unwrap(); 3];
    let text = glidersim::tools::population_json(&vars, &pts).to_string();
    let back = glidersim::tools::parse_population(&text, "p.json".as_ref(), &vars).unwrap();
    assert_eq!(back, pts);
    // Another search's variables (the gust objective's: the energy is one of them) are refused.
    let gusts = GliderProblem::new(
        p.template.clone(),
        OptimizeOptions {
            objective: Objective::Gusts {
                runs: 4,
                percentile: 10.0,
                seed: 1,
            },
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(gusts.variables().len(), vars.len() + 1);
    let e = glidersim::tools::parse_population(&text, "p.json".as_ref(), &gusts.variables())
        .unwrap_err()
        .to_string();
    assert!(e.contains("p.json") && e.contains("variables"), "{e}");
}

#[test]
fn the_optimum_flies_as_fly_flies_its_written_file_and_its_rules_are_designs() {
    let r = small_run(2, 4);
    // `fly` on the written course file: read it back and fly its own launch energy with the
    // default options (what `glidersim fly` does).
    let g = glidersim::model::parse(&r.course_json.to_string(), "c.json".as_ref()).unwrap();
    let e = g.launch_energy.unwrap();
    let (_, s) = glidersim::competition_flight(&g, e, &Default::default()).unwrap();
    let reported = r.optimum.at_launch_energy.unwrap();
    assert_eq!(reported.energy_ft_lbf, e);
    // The same integrator on the same numbers (the JSON round trip is exact): equal to
    // rounding, far inside the 1e-9 integration tolerance.
    assert!(
        (reported.range_ft - s.range_ft).abs() <= 1e-9 * s.range_ft,
        "{} against fly's {}",
        reported.range_ft,
        s.range_ft
    );
    // `design` on the written design file: the same rules, pass and margin.
    let d = parse_design(&r.design_json.to_string(), "o.json".as_ref()).unwrap();
    let rules = check_rules(&d, &mass_properties(&d).unwrap());
    assert_eq!(rules.len(), r.optimum.rules.len());
    for (a, b) in rules.iter().zip(&r.optimum.rules) {
        assert_eq!(a.passed, b.passed, "{}", a.rule);
        assert!(
            (a.margin - b.margin).abs() <= 1e-9 * (1.0 + a.margin.abs()),
            "{}",
            a.rule
        );
    }
    // The robustness beside it: the sweep's refined best is at least the written energy's
    // range (to its 1e-4 ft-lbf refinement), and the gusty flights are those of the written
    // file, each replayed alone from its seed (mean and p10; p10 can exceed the mean when a
    // few flights stall).
    let rb = r.robustness.expect("the optimum's sweep and Monte Carlo");
    assert!(
        rb.best.range_ft >= s.range_ft - 1.0,
        "sweep best {} against {}",
        rb.best.range_ft,
        s.range_ft
    );
    let opts = glidersim::sim::FlightOptions {
        method: glidersim::tools::MONTECARLO_METHOD,
        ..Default::default()
    };
    let mut ranges: Vec<f64> = (0..rb.gust_runs)
        .map(|i| {
            let seed = glidersim::tools::run_seed(rb.gust_seed, i);
            glidersim::tools::gust_flight(&g, e, seed, &opts)
                .unwrap()
                .1
                .range_ft
        })
        .collect();
    let mean = ranges.iter().sum::<f64>() / ranges.len() as f64;
    ranges.sort_by(f64::total_cmp);
    assert!(
        (rb.gust_mean_ft - mean).abs() <= 1e-9 * mean,
        "{} against {mean}",
        rb.gust_mean_ft
    );
    let p10 = glidersim::tools::percentile(&ranges, 10.0);
    assert!(
        (rb.gust_p10_ft - p10).abs() <= 1e-9 * p10,
        "{} against {p10}",
        rb.gust_p10_ft
    );
}
