//! The linear modal analysis against second methods, hand checks and naming rules.

mod common;

use std::path::Path;

use glidersim::linear::{self, Character, ModeName};
use glidersim::linear::{analyze, ModalAnalysis, ModesOptions};
use glidersim::linear::{generalized_eigen, relative_residual, Cm0Convention, LinearModel};
use nalgebra::Matrix6;
use num_complex::Complex64;
use serde_json::{json, Value};

fn analysis_of(v: &Value) -> ModalAnalysis {
    analyze(&common::glider(v), &ModesOptions::default()).unwrap()
}

/// The course baseline (overdamped short period, divergent spiral).
fn baseline() -> Value {
    common::baseline_value()
}

/// Oscillatory short period: a stiffer, less pitch-damped baseline
/// (Cm_alpha -1.294 -> -4.0, Cm_qbar -9.72 -> -4.0).
fn oscillatory_short_period() -> Value {
    let mut v = common::baseline_value();
    v["aerodynamics"]["Cm"]["alpha"] = json!(-4.0);
    v["aerodynamics"]["Cm"]["qbar"] = json!(-4.0);
    v
}

/// Convergent spiral: more dihedral effect, less weathercock stability
/// (Cl_beta -0.143 -> -0.40, Cn_beta 0.085 -> 0.04), so Cl_b Cn_r - Cl_r Cn_b changes sign.
fn convergent_spiral() -> Value {
    let mut v = common::baseline_value();
    v["aerodynamics"]["Cl"]["beta"] = json!(-0.40);
    v["aerodynamics"]["Cn"]["beta"] = json!(0.04);
    v
}

fn all_variants() -> Vec<(&'static str, Value)> {
    vec![
        ("baseline", baseline()),
        ("oscillatory short period", oscillatory_short_period()),
        ("convergent spiral", convergent_spiral()),
    ]
}

fn matrices(m: &LinearModel) -> [(Matrix6<f64>, Matrix6<f64>); 2] {
    [m.longitudinal(), m.lateral()]
}

fn model_of(v: &Value) -> LinearModel {
    let g = common::glider(v);
    LinearModel::course(&g, g.analysis_density.unwrap(), 32.174, Cm0Convention::File).unwrap()
}

#[test]
fn every_eigenpair_has_a_backward_error_below_1e_12() {
    for (name, v) in all_variants() {
        for (a, b) in matrices(&model_of(&v)) {
            for p in generalized_eigen(&a, &b, name).unwrap() {
                let r = relative_residual(&a, &b, &p);
                assert!(r <= 1e-12, "{name}: residual {r:e} for {}", p.value);
            }
        }
    }
}

#[test]
fn eigenvalues_agree_with_the_schur_eigenvalues_of_b_inverse_a() {
    // Second method: nalgebra's real Schur decomposition of B^-1 A (not QZ on the pencil),
    // on the four dynamic states; the two position/heading states have zero columns in A,
    // so the other two eigenvalues are exactly zero.
    for (name, v) in all_variants() {
        for ((a, b), keep) in matrices(&model_of(&v))
            .into_iter()
            .zip([[0, 1, 2, 5], [0, 1, 2, 4]])
        {
            let qz: Vec<Complex64> = generalized_eigen(&a, &b, name)
                .unwrap()
                .iter()
                .map(|p| p.value)
                .collect();
            let pick = |m: &Matrix6<f64>| nalgebra::Matrix4::from_fn(|i, j| m[(keep[i], keep[j])]);
            let (a4, b4) = (pick(&a), pick(&b));
            let mut reference: Vec<Complex64> = (b4.try_inverse().unwrap() * a4)
                .complex_eigenvalues()
                .iter()
                .copied()
                .collect();
            reference.extend([Complex64::new(0.0, 0.0); 2]);
            let mut used = [false; 6];
            for z in &qz {
                let (k, d) = reference
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !used[*k])
                    .map(|(k, s)| (k, (s - z).norm()))
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .unwrap();
                used[k] = true;
                assert!(
                    d < 1e-10,
                    "{name}: {z} has no partner within 1e-10 (nearest {d:e})"
                );
            }
        }
    }
}

fn mode(a: &ModalAnalysis, name: ModeName) -> &linear::ModeReport {
    a.longitudinal
        .mode(name)
        .or_else(|| a.lateral.mode(name))
        .unwrap_or_else(|| panic!("no {name:?}"))
}

#[test]
fn modes_are_named_from_magnitudes_and_eigenvector_content() {
    let base = analysis_of(&baseline());
    let sp = mode(&base, ModeName::ShortPeriod);
    assert_eq!(sp.character, Character::Overdamped);
    assert!(
        sp.damping_ratio.is_none(),
        "an overdamped short period has no damping ratio"
    );
    assert_eq!(
        mode(&base, ModeName::Phugoid).character,
        Character::Oscillatory
    );
    assert_eq!(
        mode(&base, ModeName::Spiral).character,
        Character::Divergent
    );
    assert_eq!(mode(&base, ModeName::Roll).character, Character::Convergent);
    assert_eq!(
        mode(&base, ModeName::DutchRoll).character,
        Character::Oscillatory
    );
    // The phugoid is slower than every short-period root; roll faster than spiral.
    let ph = mode(&base, ModeName::Phugoid).lambdas()[0].norm();
    assert!(sp.lambdas().iter().all(|l| l.norm() > 3.0 * ph));
    assert!(
        mode(&base, ModeName::Roll).lambdas()[0].norm()
            > 10.0 * mode(&base, ModeName::Spiral).lambdas()[0].norm()
    );

    let osc = analysis_of(&oscillatory_short_period());
    let sp = mode(&osc, ModeName::ShortPeriod);
    assert_eq!(sp.character, Character::Oscillatory);
    assert!(sp.damping_ratio.unwrap() > 0.0);
    let ph = mode(&osc, ModeName::Phugoid);
    // Airspeed content: the phugoid carries mu, the short period alpha.
    let content = |m: &linear::ModeReport| {
        let v = &m.eigenvectors[0];
        v[0].amplitude / (v[0].amplitude + v[1].amplitude)
    };
    assert!(content(ph) > 0.5 && content(sp) < 0.5);

    let conv = analysis_of(&convergent_spiral());
    assert_eq!(
        mode(&conv, ModeName::Spiral).character,
        Character::Convergent
    );
    for a in [&base, &osc, &conv] {
        for g in [&a.longitudinal, &a.lateral] {
            let zeros = g
                .modes
                .iter()
                .find(|m| m.character == Character::Neutral)
                .unwrap();
            assert!(zeros.lambdas().iter().all(|l| l.norm() < 1e-12));
        }
    }
}

#[test]
fn mode_properties_follow_from_the_eigenvalues() {
    let a = analysis_of(&oscillatory_short_period());
    for m in a.longitudinal.modes.iter().chain(&a.lateral.modes) {
        if m.character == Character::Neutral {
            continue;
        }
        let l = m.lambdas();
        let sigma = -l[0].re;
        assert!((m.properties.damping_rate_per_s - sigma).abs() < 1e-12 * sigma.abs().max(1.0));
        if sigma > 0.0 {
            assert!(
                (m.properties.time_to_99_percent_s.unwrap() * sigma - 100f64.ln()).abs() < 1e-12
            );
        } else {
            assert!((m.properties.doubling_time_s.unwrap() * -sigma - 2f64.ln()).abs() < 1e-12);
        }
        if m.character == Character::Oscillatory {
            let wd = l[0].im.abs();
            assert!(
                (m.properties.period_s.unwrap() * wd - 2.0 * std::f64::consts::PI).abs() < 1e-12
            );
            let wn = m.natural_frequency_rad_s.unwrap();
            let zeta = m.damping_ratio.unwrap();
            // omega_n^2 = sigma^2 + omega_d^2 and zeta omega_n = sigma.
            assert!((wn * wn - (sigma * sigma + wd * wd)).abs() < 1e-10 * wn * wn);
            assert!((zeta * wn - sigma).abs() < 1e-12 * wn);
        }
        // The dimensional eigenvalue is the dimensionless one times 2V0/c or 2V0/b.
        let scale = if a.longitudinal.modes.contains(m) {
            a.longitudinal.time_scale_per_s
        } else {
            a.lateral.time_scale_per_s
        };
        let d = m.eigenvalues[0];
        assert!((d.re * scale - l[0].re).abs() < 1e-12 * l[0].norm());
    }
    // Baseline V0 from the file: sqrt(2 W/(rho S CL0)) = sqrt(2 1.100913202/(0.0020664 6.75 0.632167282)).
    let base = analysis_of(&baseline());
    assert!((base.v0_ft_s - 15.8021).abs() < 1e-4, "{}", base.v0_ft_s);
}

/// Eigenvalues of a 2x2 pencil (A, B) by the quadratic det(A - lambda B) = 0.
fn pencil2(a: [[f64; 2]; 2], b: [[f64; 2]; 2]) -> [Complex64; 2] {
    let qa = b[0][0] * b[1][1] - b[0][1] * b[1][0];
    let qb = -(a[0][0] * b[1][1] + a[1][1] * b[0][0] - a[0][1] * b[1][0] - a[1][0] * b[0][1]);
    let qc = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    linear::quadratic_roots(qa, qb, qc)
}

fn close_roots(x: [Complex64; 2], y: [Complex64; 2], tol: f64) -> bool {
    let d1 = (x[0] - y[0]).norm() + (x[1] - y[1]).norm();
    let d2 = (x[0] - y[1]).norm() + (x[1] - y[0]).norm();
    d1.min(d2) < tol * x[0].norm().max(1.0)
}

#[test]
fn approximations_reproduce_their_formulas() {
    for (_, v) in all_variants() {
        let m = model_of(&v);
        let (a, b) = m.longitudinal();
        // Short period = the alpha-qbar sub-pencil of the full matrices.
        let s = m.reference.longitudinal_time_scale();
        let sub = pencil2(
            [[a[(1, 1)], a[(1, 2)]], [a[(2, 1)], a[(2, 2)]]],
            [[b[(1, 1)], b[(1, 2)]], [b[(2, 1)], b[(2, 2)]]],
        )
        .map(|x| x * s);
        assert!(close_roots(linear::short_period_roots(&m), sub, 1e-12));
        // Dutch roll = the beta-rbar sub-pencil with the Ixz coupling removed.
        let (a, b) = m.lateral();
        let s = m.reference.lateral_time_scale();
        let sub = pencil2(
            [[a[(0, 0)], a[(0, 2)]], [a[(2, 0)], a[(2, 2)]]],
            [[b[(0, 0)], 0.0], [0.0, b[(2, 2)]]],
        )
        .map(|x| x * s);
        assert!(close_roots(linear::dutch_roll_roots(&m), sub, 1e-12));
    }
    // Hand check on the baseline at g = 32.174, rho = 0.0020664:
    // V0 = 15.80215 ft/s, 2V0/b = 3.511589 1/s, R_xx = 8(0.0707756)/(0.0020664 6.75 9^3) = 0.0556837,
    // roll: Cl_pbar/R_xx = -0.6308458/0.0556837 = -11.32915 -> -39.7832 1/s.
    let m = model_of(&baseline());
    assert!(
        (linear::roll_root(&m).re - -39.7832).abs() < 1e-3,
        "{}",
        linear::roll_root(&m)
    );
    // Spiral: R_gy = 32.174 9/(2 15.80215^2) = 0.579806; Cl_rbar = 0.2739430 0.6321673 + 0.1026843
    // = 0.2758621, Cn_pbar = -0.1623731 0.6321673 + 0.0516700 = -0.0509770;
    // num = (-0.1429725)(-0.0796733) - (0.2758621)(0.0851956) = -0.0121107,
    // den = (-0.1429725)(-0.0509770) - (-0.6308458)(0.0851956) = 0.0610336,
    // lambda = -0.579806 (-0.0121107/0.0610336) = 0.1150478 -> 0.404 1/s (divergent).
    assert!(
        (linear::spiral_root(&m).re - 0.40400).abs() < 2e-4,
        "{}",
        linear::spiral_root(&m)
    );
    // Phugoid with Cm_qbar = CD_qbar = 0 reduces to Lanchester's: omega_n = sqrt(2) g/V0,
    // sigma = (g/V0) CD0/CL0.
    let mut v = baseline();
    v["aerodynamics"]["Cm"]["qbar"] = json!(0.0);
    for k in ["qbar", "Lqbar", "L2qbar"] {
        v["aerodynamics"]["CD"][k] = json!(0.0);
    }
    let m = model_of(&v);
    let r = linear::phugoid_roots(&m);
    let g_v = 32.174 / m.reference.airspeed;
    let d = &m.derivatives;
    assert!(((r[0] * r[1]).re.sqrt() - 2f64.sqrt() * g_v).abs() < 1e-12 * g_v);
    assert!((-r[0].re - g_v * d.cd0 / d.cl0).abs() < 1e-14);
}

#[test]
fn percent_errors_are_against_the_matching_exact_mode() {
    for (_, v) in all_variants() {
        let a = analysis_of(&v);
        let mut seen = 0;
        for m in a.longitudinal.modes.iter().chain(&a.lateral.modes) {
            let Some(ap) = &m.approximation else { continue };
            seen += 1;
            assert_eq!(ap.mode, m.name);
            let exact = m.properties.damping_rate_per_s;
            let expect = 100.0 * (ap.properties.damping_rate_per_s - exact) / exact.abs();
            assert!((ap.percent_error.damping_rate.unwrap() - expect).abs() < 1e-9);
            if let (Some(wa), Some(we)) = (
                ap.properties.damped_frequency_rad_s,
                m.properties.damped_frequency_rad_s,
            ) {
                assert!(
                    (ap.percent_error.damped_frequency.unwrap() - 100.0 * (wa - we) / we).abs()
                        < 1e-9
                );
            }
        }
        assert_eq!(seen, 5, "one approximation for each of the five modes");
    }
}

#[test]
fn handling_qualities_of_the_baseline() {
    let a = analysis_of(&baseline());
    let hq = |n| mode(&a, n).handling_quality.clone().unwrap();
    // Spiral time to double ln2/0.297 = 2.33 s < 4 s: worse than Level 3 (3.3.1.3).
    let t2 = mode(&a, ModeName::Spiral)
        .properties
        .doubling_time_s
        .unwrap();
    assert!(t2 < 4.0 && hq(ModeName::Spiral).level == Some(4));
    // Roll time constant 1/39 s: Level 1.
    assert_eq!(hq(ModeName::Roll).level, Some(1));
    // Overdamped short period: the damping criterion does not apply, CAP sets the level.
    let sp = hq(ModeName::ShortPeriod);
    assert!(sp
        .criteria
        .iter()
        .any(|c| c.level.is_none() && c.note.contains("overdamped")));
    let cap = a.cap.as_ref().unwrap();
    let l = mode(&a, ModeName::ShortPeriod).lambdas();
    let expect = (l[0] * l[1]).re / (a.model.derivatives.cl_alpha / a.model.derivatives.cl0);
    assert!((cap.cap_per_s2 - expect).abs() < 1e-12 * expect);
    assert_eq!(sp.level, Some(if cap.cap_per_s2 > 10.0 { 3 } else { 2 }));
    // Phugoid zeta 0.036 < 0.04: Level 2.
    let z = mode(&a, ModeName::Phugoid).damping_ratio.unwrap();
    assert!((0.0..0.04).contains(&z) && hq(ModeName::Phugoid).level == Some(2));
}

#[test]
fn bad_input_for_the_linear_analysis_is_refused_clearly() {
    // No analysis density and no ground altitude to fall back on.
    let mut v = baseline();
    v.as_object_mut().unwrap().remove("analysis");
    v["simulation"]
        .as_object_mut()
        .unwrap()
        .remove("ground_altitude[ft]");
    let e = analyze(&common::glider(&v), &ModesOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("analysis.density[slugs/ft^3]"), "{e}");
    // The fallback, when there is a ground altitude, is named in the output.
    let mut v = baseline();
    v.as_object_mut().unwrap().remove("analysis");
    let a = analyze(&common::glider(&v), &ModesOptions::default()).unwrap();
    assert!(a.density.source.contains("standard atmosphere"));
    assert!((a.density.density - glidersim::model::standard_density(4761.0)).abs() < 1e-15);
    // Zero CL0.
    let mut v = baseline();
    v["aerodynamics"]["CL"]["0"] = json!(0.0);
    let e = analyze(&common::glider(&v), &ModesOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("aerodynamics.CL.0"), "{e}");
    // Singular B: CL_alphahat = -R_rho_x makes B22 = 0.
    let mut v = baseline();
    let m = model_of(&v);
    v["aerodynamics"]["CL"]["alpha_hat"] = json!(-m.reference.ratios().r_rho_x);
    let e = analyze(&common::glider(&v), &ModesOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("singular"), "{e}");
}

#[test]
fn the_eigenvalue_plot_labels_every_mode_and_file() {
    let a = analysis_of(&baseline());
    let mut b = analysis_of(&oscillatory_short_period());
    b.name = "stiff".into();
    let svg = glidersim::io::eigenvalue_plot_svg(&[a, b]).unwrap();
    for label in [
        "\nSP\n",
        "\nPh\n",
        "\nRoll\n",
        "\nSpiral\n",
        "\nDR\n",
        "baseline (V0",
        "stiff (V0",
    ] {
        assert!(svg.contains(label), "missing {label}");
    }
    // Written atomically, the file holds exactly the SVG.
    let dir = std::env::temp_dir().join(format!("glidersim-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("eig.svg");
    glidersim::io::write_atomic(Path::new(&path), svg.as_bytes()).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), svg);
    std::fs::remove_dir_all(&dir).ok();
}

/// Entries of [A] and [B] for the course baseline against values computed by hand (Python,
/// double precision) from `scenarios/baseline.json` with handout Section IV.A's definitions,
/// at rho = 0.0020664 slug/ft^3 (the file's analysis density) and g = 32.174 ft/s^2:
/// V0 = sqrt(2W/(rho S CL0)) = 15.802159722669 ft/s, c = S/b = 0.75 ft,
/// CD0 = CD_L0 + CD_L CL0 + CD_L2 CL0^2, CD_alpha = CD_L CL_alpha + 2 CD_L2 CL0 CL_alpha,
/// CD_qbar = CD_L2qbar CL0^2 + CD_Lqbar CL0 + CD_qbar, R_rho_x = 4(W/g)/(rho S c),
/// R_rho_y = 4(W/g)/(rho S b), R_gx = g c/(2 V0^2), R_gy = g b/(2 V0^2),
/// R_yy = 8 Iyy/(rho S c^3), R_xx = 8 Ixx/(rho S b^3), R_zz = 8 Izz/(rho S b^3),
/// R_xz = 8 Ixz/(rho S b^3). The values are printed to 11 significant digits: 1e-9 relative.
#[test]
fn baseline_matrix_entries_match_a_hand_computation() {
    let g = glidersim::load(&common::repo().join("scenarios/baseline.json")).unwrap();
    let a = analyze(&g, &ModesOptions::default()).unwrap();
    assert!((a.v0_ft_s - 15.802159722669).abs() < 1e-9);
    let long = [
        ("A", 0, 0, -4.9512819284e-02), // -2 CD0
        ("A", 0, 1, 4.0305080404e-01),  // CL0 - CD_alpha
        ("A", 0, 2, -1.2464927159e-01), // -CD_qbar
        ("A", 0, 5, -6.3216728202e-01), // -R_rho_x R_gx (= -CL0)
        ("A", 1, 0, -1.2643345640e+00), // -2 CL0
        ("A", 1, 1, -5.4974719674e+00), // -CL_alpha - CD0
        ("A", 1, 2, 1.0745691962e+01),  // -CL_qbar + R_rho_x
        ("A", 2, 0, -7.9693536651e-03), // 2 Cm0 (the file's)
        ("A", 2, 1, -1.2942101391e+00), // Cm_alpha
        ("A", 2, 2, -9.7225187286e+00), // Cm_qbar
        ("B", 0, 0, 1.3083639950e+01),  // R_rho_x
        ("B", 1, 1, 1.3948239950e+01),  // R_rho_x + CL_alphahat
        ("B", 2, 1, 2.1773000000e+00),  // -Cm_alphahat
        ("B", 2, 2, 7.1566783979e+01),  // R_yy
    ];
    let lat = [
        ("A", 0, 0, -3.7925950762e-01), // CY_beta
        ("A", 0, 1, -3.4628678685e-01), // CS_Lpbar CL0 + CS_pbar
        ("A", 0, 2, -7.3993194357e-01), // CY_rbar - R_rho_y
        ("A", 0, 4, 6.3216728202e-01),  // R_rho_y R_gy
        ("A", 1, 2, 2.7586213934e-01),  // Cl_Lrbar CL0 + Cl_rbar
        ("A", 2, 1, -5.0977006008e-02), // Cn_Lpbar CL0 + Cn_pbar
        ("B", 0, 0, 1.0903033291e+00),  // R_rho_y
        ("B", 1, 1, 5.5683670183e-02),  // R_xx
        ("B", 1, 2, -1.7874247591e-03), // -R_xz
        ("B", 2, 1, -1.7874247591e-03), // -R_xz
        ("B", 2, 2, 9.3986204768e-02),  // R_zz
    ];
    for (group, entries) in [(&a.longitudinal, &long[..]), (&a.lateral, &lat[..])] {
        for &(m, i, j, hand) in entries {
            let got = if m == "A" {
                group.a[i][j]
            } else {
                group.b[i][j]
            };
            assert!(
                ((got - hand) / hand).abs() < 1e-9,
                "{m}[{i}][{j}] = {got}, hand {hand}"
            );
        }
    }
    // The kinematic rows are exact at theta0 = 0.
    assert_eq!(a.longitudinal.a[3][0], 1.0);
    assert_eq!(a.longitudinal.a[4][1], 1.0);
    assert_eq!(a.longitudinal.a[4][5], -1.0);
    assert_eq!(a.longitudinal.a[5][2], 1.0);
    assert_eq!(a.lateral.a[3][0], 1.0);
    assert_eq!(a.lateral.a[5][2], 1.0);
}
