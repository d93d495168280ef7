//! Integration tests of `glidersim::aero::lifting_line` (and `geometry`), ported from the
//! scratch crate `liftingline` (tests/common/mod.rs, planforms.rs, symmetry.rs, ground.rs,
//! baseline.rs), one inline module per original file. No test reads files at run time.

mod fixtures {
    //! Shared builders and independent reference methods for the tests.
    #![allow(dead_code)]

    use glidersim::aero::geometry::{Airfoil, AirfoilData, Section, Side, Surface};
    use glidersim::aero::lifting_line::{
        FlightCondition, LiftingLine, LiftingLineOptions, Reference,
    };

    pub const DEG: f64 = std::f64::consts::PI / 180.0;

    /// Ideal section: 2 pi lift slope, alpha_L0 = 0, no drag or moment.
    pub fn ideal() -> AirfoilData {
        AirfoilData {
            alpha_l0: 0.0,
            cl_alpha: 2.0 * std::f64::consts::PI,
            cm_l0: 0.0,
            cm_alpha: 0.0,
            cd0: 0.0,
            cd1: 0.0,
            cd2: 0.0,
            cl_max: 10.0,
            thickness: 0.12,
        }
    }

    pub fn section(span: f64, c0: f64, c1: f64, dihedral: f64, airfoil: Airfoil) -> Section {
        Section {
            span,
            root_chord: c0,
            tip_chord: c1,
            sweep: 0.0,
            dihedral,
            root_twist: 0.0,
            tip_twist: 0.0,
            airfoil,
        }
    }

    pub fn surface(
        name: &str,
        side: Side,
        root: [f64; 3],
        mounting: f64,
        sections: Vec<Section>,
        is_main: bool,
    ) -> Surface {
        Surface {
            name: name.into(),
            side,
            root_quarter_chord: root,
            mounting_angle: mounting,
            sections,
            is_main,
        }
    }

    /// Straight tapered wing (both halves) of span b, area s, taper ratio lambda.
    pub fn straight_wing(b: f64, s: f64, taper: f64) -> Surface {
        let cr = 2.0 * s / (b * (1.0 + taper));
        surface(
            "wing",
            Side::Both,
            [0.0; 3],
            0.0,
            vec![section(b / 2.0, cr, taper * cr, 0.0, Airfoil::Naca0012)],
            true,
        )
    }

    /// Faceted elliptic wing: `k` straight-tapered sections with breaks at eta = s cos(theta),
    /// theta equally spaced, chord c0 sqrt(1 - (2y/b)^2) at the breaks (0 at the tip).
    pub fn elliptic_wing(b: f64, c0: f64, k: usize) -> Surface {
        let s = b / 2.0;
        let pts: Vec<f64> = (0..=k)
            .map(|i| s * (1.0 - (i as f64 * std::f64::consts::FRAC_PI_2 / k as f64).cos()))
            .map(|y| y.min(s))
            .collect();
        let chord = |y: f64| c0 * (1.0 - (y / s).powi(2)).max(0.0).sqrt();
        let sections = (0..k)
            .map(|i| {
                section(
                    pts[i + 1] - pts[i],
                    chord(pts[i]),
                    chord(pts[i + 1]),
                    0.0,
                    Airfoil::Naca0012,
                )
            })
            .collect();
        surface("ellipse", Side::Both, [0.0; 3], 0.0, sections, true)
    }

    pub fn ideal_options(n: usize) -> LiftingLineOptions {
        LiftingLineOptions {
            elements_per_semispan: n,
            airfoil_override: Some(ideal()),
            ..Default::default()
        }
    }

    pub fn condition(alpha: f64, beta: f64, reference: Reference) -> FlightCondition {
        FlightCondition {
            airspeed: 10.0,
            alpha,
            beta,
            rates: [0.0; 3],
            density: 0.0023769,
            reference_point: [0.0; 3],
            reference,
            ground: None,
        }
    }

    /// Discretized planform area of the model (sum of element dA).
    pub fn model_area(ll: &LiftingLine) -> f64 {
        ll.elements().iter().map(|e| e.area).sum()
    }

    /// CL_alpha by central difference +-h about alpha0.
    pub fn cl_alpha(ll: &mut LiftingLine, reference: Reference, h: f64) -> f64 {
        let p = ll
            .solve(&condition(h, 0.0, reference))
            .unwrap()
            .coefficients
            .lift;
        let m = ll
            .solve(&condition(-h, 0.0, reference))
            .unwrap()
            .coefficients
            .lift;
        (p - m) / (2.0 * h)
    }

    /// Glauert's Fourier-series solution of Prandtl's lifting-line equation (independent method):
    /// Gamma = 2 b V sum A_n sin(n theta), y = -(b/2) cos theta, solving
    /// sum A_n sin(n theta_k) (n mu_k + sin theta_k) = mu_k alpha sin theta_k at collocation points,
    /// mu = a0 c(theta) / (4 b); CL = pi R_A A_1. Symmetric loading: odd n only.
    /// Returns CL per unit alpha (CL_alpha) for chord function `chord(|y|)`.
    pub fn glauert_cl_alpha(
        b: f64,
        area: f64,
        a0: f64,
        chord: impl Fn(f64) -> f64,
        terms: usize,
    ) -> f64 {
        let m = terms;
        // Collocation theta_k in (0, pi/2], equally spaced, excluding 0.
        let thetas: Vec<f64> = (1..=m)
            .map(|k| k as f64 * std::f64::consts::FRAC_PI_2 / m as f64)
            .collect();
        let mut a = nalgebra::DMatrix::<f64>::zeros(m, m);
        let mut rhs = nalgebra::DVector::<f64>::zeros(m);
        for (k, &th) in thetas.iter().enumerate() {
            let y = (b / 2.0 * th.cos()).abs();
            let mu = a0 * chord(y) / (4.0 * b);
            for j in 0..m {
                let n = (2 * j + 1) as f64;
                a[(k, j)] = (n * th).sin() * (n * mu + th.sin());
            }
            rhs[k] = mu * th.sin();
        }
        let sol = a.lu().solve(&rhs).unwrap();
        let ar = b * b / area;
        std::f64::consts::PI * ar * sol[0]
    }

    /// The baseline glider (handout Table 2, design.md §3).
    pub fn baseline() -> Vec<Surface> {
        vec![
            surface(
                "main",
                Side::Both,
                [0.0; 3],
                4.86 * DEG,
                vec![section(4.5, 0.75, 0.75, 10.25 * DEG, Airfoil::Naca2412)],
                true,
            ),
            surface(
                "htail",
                Side::Both,
                [-1.9453, 0.0, 0.0],
                2.28 * DEG,
                vec![section(1.0, 0.75, 0.75, 0.0, Airfoil::Naca0012)],
                false,
            ),
            surface(
                "vtail",
                Side::Right,
                [-3.3481, 0.0, 0.0],
                0.0,
                vec![section(1.0, 0.75, 0.75, 90.0 * DEG, Airfoil::Naca0012)],
                false,
            ),
        ]
    }
}

mod planforms {
    //! Elliptic and rectangular wings against classical lifting-line results.

    use super::*;
    use fixtures::*;
    use glidersim::aero::lifting_line::{LiftingLine, LiftingLineOptions, Reference};
    use std::f64::consts::PI;

    const N_DEFAULT: usize = 20;

    fn reference_of(ll: &LiftingLine, b: f64) -> Reference {
        let s = model_area(ll);
        Reference {
            area: s,
            span: b,
            chord: s / b,
        }
    }

    /// Elliptic planform (60 straight-tapered facets), 2 pi sections: Prandtl's
    /// CL_alpha = 2 pi/(1 + 2/R_A), CDi = CL^2/(pi R_A), R_A from the discretized area.
    /// Tolerance 0.5% (brief); measured ~0.1% at the shipped 20 elements per semispan.
    #[test]
    fn elliptic_wing_matches_prandtl() {
        let b = 8.0;
        let w = elliptic_wing(b, 4.0 / PI, 60);
        let mut ll = LiftingLine::new(
            &[w],
            LiftingLineOptions {
                elements_per_semispan: N_DEFAULT,
                ..ideal_options(N_DEFAULT)
            },
        )
        .unwrap();
        let r = reference_of(&ll, b);
        let ar = b * b / r.area;
        let cla = cl_alpha(&mut ll, r, 1e-3);
        let exact = 2.0 * PI / (1.0 + 2.0 / ar);
        let c = ll
            .solve(&condition(2.0 * DEG, 0.0, r))
            .unwrap()
            .coefficients;
        let cdi_exact = c.lift * c.lift / (PI * ar);
        let e1 = (cla / exact - 1.0).abs();
        let e2 = (c.induced_drag / cdi_exact - 1.0).abs();
        println!(
        "elliptic AR {ar:.4}: CLa {cla:.6} vs {exact:.6} (err {e1:.2e}); CDi {:.7} vs {cdi_exact:.7} (err {e2:.2e})",
        c.induced_drag
    );
        assert!(e1 < 5e-3 && e2 < 5e-3);
    }

    /// Rectangular AR 8: CL_alpha converges (second order) as N doubles and agrees with Glauert's
    /// Fourier-series solution (independent method, 400 odd terms, converged to 1e-8).
    /// Tolerance 0.1% at N = 20 (the discretization error measured below is ~0.03%).
    #[test]
    fn rectangular_wing_converges_to_glauert() {
        let b = 8.0;
        let glauert = glauert_cl_alpha(b, 8.0, 2.0 * PI, |_| 1.0, 400);
        let glauert2 = glauert_cl_alpha(b, 8.0, 2.0 * PI, |_| 1.0, 200);
        assert!((glauert - glauert2).abs() < 1e-7);
        let mut vals = Vec::new();
        for n in [10, 20, 40, 80, 160] {
            let w = straight_wing(b, 8.0, 1.0);
            let mut ll = LiftingLine::new(&[w], ideal_options(n)).unwrap();
            let r = reference_of(&ll, b);
            vals.push((n, cl_alpha(&mut ll, r, 1e-4)));
        }
        let mut prev_d = f64::NAN;
        for k in 1..vals.len() {
            let d = (vals[k].1 - vals[k - 1].1).abs();
            let order = (prev_d / d).log2();
            println!(
                "N {:4} CLa {:.8} diff {:.3e} order {:.2} err vs Glauert {:.2e}",
                vals[k].0,
                vals[k].1,
                d,
                order,
                vals[k].1 / glauert - 1.0
            );
            if k > 1 {
                assert!(d < 0.5 * prev_d, "differences must shrink");
            }
            prev_d = d;
        }
        println!("Glauert CLa = {glauert:.8}");
        let at20 = vals[1].1;
        assert!((at20 / glauert - 1.0).abs() < 1e-3);
        assert!((vals[4].1 / glauert - 1.0).abs() < 1e-4);
    }
}

mod symmetry {
    //! Symmetry, section-splitting invariance, sign conventions and input validation.

    use super::*;
    use fixtures::*;
    use glidersim::aero::geometry::{Airfoil, Side};
    use glidersim::aero::lifting_line::*;

    fn baseline_condition(alpha: f64, beta: f64) -> FlightCondition {
        FlightCondition {
            airspeed: 15.948,
            alpha,
            beta,
            rates: [0.0, 0.03, 0.0],
            density: 0.0020482,
            reference_point: [-0.0569, 0.0, -0.1387],
            reference: Reference {
                area: 6.75,
                span: 9.0,
                chord: 0.75,
            },
            ground: None,
        }
    }

    /// A symmetric aircraft at beta = p = r = 0 (q != 0) has no side force, roll or yaw:
    /// |CS|, |Cl|, |Cn| < 1e-12 |CL| (the fin sits in the symmetry plane with zero incidence).
    #[test]
    fn symmetric_flight_has_no_lateral_loads() {
        for wake in [
            WakeModel::Constrained,
            WakeModel::Freestream,
            WakeModel::BodyX,
        ] {
            let mut b = baseline();
            b.truncate(2); // wing + tail only, and the full glider with the fin in the symmetry plane
            let mut full = baseline();
            for s in [&mut b, &mut full] {
                let mut ll = LiftingLine::new(
                    s,
                    LiftingLineOptions {
                        wake,
                        ..Default::default()
                    },
                )
                .unwrap();
                let c = ll
                    .solve(&baseline_condition(3.0 * DEG, 0.0))
                    .unwrap()
                    .coefficients;
                let m = c.lift.abs();
                println!("{wake:?} CS {:e} Cl {:e} Cn {:e}", c.side, c.roll, c.yaw);
                assert!(
                    c.side.abs() < 1e-12 * m && c.roll.abs() < 1e-12 * m && c.yaw.abs() < 1e-12 * m
                );
            }
        }
    }

    /// Splitting a section into collinear sections (same linear chord and twist) adds nodes
    /// at the cuts (every section break is a node now) but describes the same wing. Without
    /// blending the two grids agree within 0.25% of the lift at 40 elements (measured 0.18%;
    /// that swept wing does not converge without blending, 0.669 / 0.676 / 0.680 at 40 / 160 /
    /// 320). With the blending the split moves the lift by 1.3% (asserted < 2%): the blending
    /// width is set by the span of the control point's own section, as in MachUpX.
    #[test]
    fn section_split_invariance() {
        let (c0, c1, t0, t1, span) = (1.0, 0.4, 2.0 * DEG, -3.0 * DEG, 5.0);
        let lin = |f: f64, a: f64, b: f64| a + f * (b - a);
        let mk = |cuts: &[f64]| {
            let mut secs = Vec::new();
            for k in 0..cuts.len() - 1 {
                let (f0, f1) = (cuts[k], cuts[k + 1]);
                let mut s = section(
                    span * (f1 - f0),
                    lin(f0, c0, c1),
                    lin(f1, c0, c1),
                    5.0 * DEG,
                    Airfoil::Naca2412,
                );
                s.sweep = 10.0 * DEG;
                s.root_twist = lin(f0, t0, t1);
                s.tip_twist = lin(f1, t0, t1);
                secs.push(s);
            }
            vec![surface("w", Side::Both, [0.0; 3], 1.0 * DEG, secs, true)]
        };
        let one = mk(&[0.0, 1.0]);
        let three = mk(&[0.0, 0.23, 0.61, 1.0]);
        let r = Reference::from_main_wing(&one).unwrap();
        let mut cond = condition(4.0 * DEG, 3.0 * DEG, r);
        cond.rates = [0.1, 0.2, 0.05];
        for (n, tol, blend) in [(40, 2.5e-3, 0.0), (40, 0.02, 1.0)] {
            // No blending: MachUpX's blending distance scales with the span of the control point's
            // section (sigma = (2 / (b_k d_b cos Lambda))^2), so splitting the root section changes
            // the effective lifting line near the root, by 1.3% of the lift here (a property of
            // the method as MachUpX implements it, kept for agreement with it; README).
            let o = LiftingLineOptions {
                elements_per_semispan: n,
                blending_distance: blend,
                ..Default::default()
            };
            let a = LiftingLine::new(&one, o.clone())
                .unwrap()
                .solve(&cond)
                .unwrap()
                .coefficients;
            let b = LiftingLine::new(&three, o)
                .unwrap()
                .solve(&cond)
                .unwrap()
                .coefficients;
            for (x, y) in a.as_array().into_iter().zip(b.as_array()) {
                println!("{n}: {x:.15e} {y:.15e}");
                assert!((x - y).abs() <= tol * a.lift.abs());
            }
        }
    }

    /// Physics signs in the course convention (model.md: CS along +y at beta = 0, the baseline file
    /// has CS_beta < 0, Cl_beta < 0, Cn_beta > 0): a wing with dihedral rolls away from the
    /// sideslip (Cl_beta < 0); a fin behind the CG gives Cn_beta > 0 and, for beta > 0 (air coming
    /// from the right), a side force toward -y.
    #[test]
    fn lateral_signs() {
        let h = 1.0 * DEG;
        let wing = vec![surface(
            "w",
            Side::Both,
            [0.0; 3],
            3.0 * DEG,
            vec![section(4.5, 0.75, 0.75, 10.0 * DEG, Airfoil::Naca2412)],
            true,
        )];
        let r = Reference::from_main_wing(&wing).unwrap();
        let mut ll = LiftingLine::new(&wing, Default::default()).unwrap();
        let clb = (ll.solve(&condition(0.0, h, r)).unwrap().coefficients.roll
            - ll.solve(&condition(0.0, -h, r)).unwrap().coefficients.roll)
            / (2.0 * h);
        let fin = vec![
            surface(
                "w",
                Side::Both,
                [0.0; 3],
                0.0,
                vec![section(4.5, 0.75, 0.75, 0.0, Airfoil::Naca0012)],
                true,
            ),
            surface(
                "fin",
                Side::Right,
                [-3.0, 0.0, 0.0],
                0.0,
                vec![section(1.0, 0.75, 0.75, 90.0 * DEG, Airfoil::Naca0012)],
                false,
            ),
        ];
        let mut ll = LiftingLine::new(&fin, Default::default()).unwrap();
        let p = ll.solve(&condition(0.0, h, r)).unwrap();
        let m = ll.solve(&condition(0.0, -h, r)).unwrap();
        let cnb = (p.coefficients.yaw - m.coefficients.yaw) / (2.0 * h);
        let fin_fy = p.surfaces[1].force[1];
        println!(
            "Cl_beta {clb:.5}, Cn_beta {cnb:.5}, fin Fy at +1 deg {fin_fy:.3e}, CS {:.5}",
            p.coefficients.side
        );
        assert!(clb < 0.0 && cnb > 0.0 && fin_fy < 0.0 && p.coefficients.side < 0.0);
    }

    /// Degenerate input gives errors, not panics or NaN.
    #[test]
    fn degenerate_input_is_rejected() {
        let mut w = straight_wing(8.0, 8.0, 1.0);
        w.sections[0].root_chord = 0.0;
        w.sections[0].tip_chord = 0.0;
        assert!(matches!(
            LiftingLine::new(&[w.clone()], Default::default()),
            Err(LiftingLineError::Geometry(_))
        ));
        w.sections[0].root_chord = 1.0;
        w.sections[0].tip_chord = 1.0;
        w.sections[0].span = 0.0;
        assert!(LiftingLine::new(&[w.clone()], Default::default()).is_err());
        w.sections[0].span = f64::NAN;
        assert!(LiftingLine::new(&[w.clone()], Default::default()).is_err());
        w.sections[0].span = 4.0;
        let mut ll = LiftingLine::new(&[w.clone()], Default::default()).unwrap();
        let r = Reference::from_main_wing(&[w]).unwrap();
        let mut c = condition(f64::INFINITY, 0.0, r);
        assert!(ll.solve(&c).is_err());
        c.alpha = 0.0;
        c.airspeed = 0.0;
        assert!(ll.solve(&c).is_err());
        c.airspeed = 10.0;
        c.ground = Some(Ground {
            height: -1.0,
            normal: [0.0, 0.0, 1.0],
        });
        assert!(ll.solve(&c).is_err());
        // Flow along the span: |V x dl| = 0 everywhere is singular.
        c.ground = None;
        c.beta = 90.0 * DEG;
        assert!(ll.solve(&c).is_err());
    }
}

mod ground {
    //! Ground effect by the image system.

    use super::*;
    use fixtures::*;
    use glidersim::aero::lifting_line::*;
    use std::f64::consts::PI;

    fn ratios(ar: f64, taper: f64, hb: f64) -> GroundEffectRatios {
        straight_wing_ground_effect(ar, ar, taper, 2.0 * DEG, hb, &LiftingLineOptions::default())
            .unwrap()
    }

    /// Far from the ground both ratios tend to 1: at h/b = 5 the image theory itself (elliptic
    /// quadrature below) still gives 1 - 1.1e-3 for drag, so |ratio - 1| < 2e-3 there and < 1e-3 at
    /// h/b = 10; and the drag ratio falls
    /// monotonically toward the ground over h/b in [0.05, 2] while the lift ratio rises.
    #[test]
    fn limits_and_monotonicity() {
        let far = ratios(8.0, 1.0, 5.0);
        println!("h/b = 5: {far:?}");
        let far10 = ratios(8.0, 1.0, 10.0);
        println!(
            "h/b = 10: {far10:?}; elliptic quadrature h/b = 5: {:.6}",
            elliptic_image_ratio(5.0, 400)
        );
        assert!((far.lift - 1.0).abs() < 1e-3 && (far.induced_drag - 1.0).abs() < 2e-3);
        assert!((far10.lift - 1.0).abs() < 1e-3 && (far10.induced_drag - 1.0).abs() < 1e-3);
        let hs: Vec<f64> = (0..=30)
            .map(|k| 0.05 * (2.0f64 / 0.05).powf(k as f64 / 30.0))
            .collect();
        let rs: Vec<_> = hs.iter().map(|&h| ratios(8.0, 1.0, h)).collect();
        for k in 1..rs.len() {
            assert!(
                rs[k].induced_drag > rs[k - 1].induced_drag,
                "CDi ratio must grow with h"
            );
            assert!(rs[k].lift < rs[k - 1].lift, "CL ratio must fall with h");
        }
        assert!(rs[0].induced_drag < 0.5 && rs[0].lift > 1.0);
    }

    /// Prandtl/Munk mutual induced drag of an elliptic loading and its (negative) image at gap 2h,
    /// by midpoint quadrature in the Trefftz plane (t = 2y/b = cos phi, t' = cos psi, g = 4h/b):
    /// ratio = 1 + 4 N / pi, N = (1/2pi) int int sin^2(phi) cos(psi) (t - t')/((t - t')^2 + g^2).
    fn elliptic_image_ratio(hb: f64, m: usize) -> f64 {
        let g2 = (4.0 * hb).powi(2);
        let d = PI / m as f64;
        let mut sum = 0.0;
        for i in 0..m {
            let phi = (i as f64 + 0.5) * d;
            let (t, s2) = (phi.cos(), phi.sin().powi(2));
            for j in 0..m {
                let tp = ((j as f64 + 0.5) * d).cos();
                let dt = t - tp;
                sum += s2 * tp * dt / (dt * dt + g2);
            }
        }
        1.0 + 4.0 / PI * sum * d * d / (2.0 * PI)
    }

    fn ll_dl(ll: &LiftingLine) -> Vec<f64> {
        ll.elements().iter().map(|e| e.dl.y).collect()
    }

    /// The elliptic planform's drag ratio (at fixed Kutta-Joukowski lift rho V sum Gamma dy, the
    /// lift of the Trefftz analysis) against the fixed-elliptic-loading image
    /// quadrature. Not identical physics: the image's upwash is not uniform, so the wing's loading
    /// departs from elliptic near the ground (lower drag than the fixed loading). Measured gap
    /// < 1.5% of the ratio at h/b >= 0.1; asserted 3%, plus the sign (lifting line <= fixed loading).
    #[test]
    fn elliptic_wing_vs_image_quadrature() {
        let b = 8.0;
        let w = elliptic_wing(b, 4.0 / PI, 60);
        let mut ll = LiftingLine::new(&[w], ideal_options(20)).unwrap();
        let s = model_area(&ll);
        let r = Reference {
            area: s,
            span: b,
            chord: s / b,
        };
        let dly = ll_dl(&ll);
        let gl = |sol: &Solution| -> f64 {
            dly.iter()
                .zip(&sol.elements)
                .map(|(d, e)| d * e.gamma)
                .sum()
        };
        let fs = ll.solve(&condition(2.0 * DEG, 0.0, r)).unwrap();
        let free = fs.coefficients;
        let k_free = free.induced_drag / gl(&fs).powi(2);
        for hb in [0.1, 0.25, 0.5, 1.0] {
            let mut c = condition(2.0 * DEG, 0.0, r);
            c.ground = Some(Ground {
                height: hb * b,
                normal: [-(2.0 * DEG).sin(), 0.0, (2.0 * DEG).cos()],
            });
            let gs = ll.solve(&c).unwrap();
            let g = gs.coefficients;
            let ratio = g.induced_drag / gl(&gs).powi(2) / k_free;
            let q = elliptic_image_ratio(hb, 1500);
            let q2 = elliptic_image_ratio(hb, 3000);
            assert!((q - q2).abs() < 1e-6);
            println!(
            "elliptic h/b {hb}: LL {ratio:.5} quadrature {q:.5} rel diff {:.2e}; CL ratio {:.5}",
            ratio / q - 1.0,
            g.lift / free.lift
        );
            assert!((ratio / q - 1.0).abs() < 0.03);
        }
    }

    /// Near-field drag with images equals the Trefftz-plane drag of the discrete wake (wing +
    /// image point vortices) computed independently here; both ratios agree to 1e-3 for h/b >= 0.1
    /// (classical horseshoes; with the 0.15-chord joints the near field differs by 0.14% at
    /// h/b = 0.1, the joints' own near-field contribution).
    #[test]
    fn near_field_matches_trefftz() {
        let (b, n) = (8.0, 40);
        let w = straight_wing(b, 8.0, 1.0);
        // Classical horseshoes (legs straight from the bound vortex, no joints): the identity
        // near field = Trefftz plane holds for them exactly.
        let opts = LiftingLineOptions {
            joint_length: 0.0,
            ..ideal_options(n)
        };
        let mut ll = LiftingLine::new(&[w], opts).unwrap();
        let r = Reference {
            area: 8.0,
            span: b,
            chord: 1.0,
        };
        let s = b / 2.0;
        // Nodes and elements sorted by y (full cosine clustering on each half).
        let half: Vec<f64> = (0..=n)
            .map(|k| 0.5 * s * (1.0 - (k as f64 * PI / n as f64).cos()))
            .collect();
        let mut nodes: Vec<f64> = half.iter().rev().map(|y| -y).collect();
        nodes.extend(half.iter().skip(1));
        let ys: Vec<f64> = ll.elements().iter().map(|e| e.control_point.y).collect();
        let trefftz = |sol: &Solution, h: Option<f64>| {
            let mut el: Vec<(f64, f64)> = ys
                .iter()
                .zip(&sol.elements)
                .map(|(y, x)| (*y, x.gamma))
                .collect();
            el.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            let gam = |k: isize| {
                if k < 0 || k as usize >= el.len() {
                    0.0
                } else {
                    el[k as usize].1
                }
            };
            let shed: Vec<f64> = (0..nodes.len())
                .map(|m| gam(m as isize) - gam(m as isize - 1))
                .collect();
            let (mut d, mut l) = (0.0, 0.0);
            for (i, &(y, g)) in el.iter().enumerate() {
                // Evaluated at the control point: the near-field legs give exactly half of this there.
                let mid = y;
                let mut wz = 0.0;
                for (m, &ym) in nodes.iter().enumerate() {
                    let dy = mid - ym;
                    wz += shed[m] * dy / (2.0 * PI * dy * dy);
                    if let Some(h) = h {
                        wz -= shed[m] * dy / (2.0 * PI * (dy * dy + 4.0 * h * h));
                    }
                }
                let dy = nodes[i + 1] - nodes[i];
                d += g * wz * dy;
                l += g * dy;
            }
            d / (l * l)
        };
        let free = ll.solve(&condition(2.0 * DEG, 0.0, r)).unwrap();
        let kf_t = trefftz(&free, None);
        let dly = ll_dl(&ll);
        let gl = |sol: &Solution| -> f64 {
            dly.iter()
                .zip(&sol.elements)
                .map(|(d, e)| d * e.gamma)
                .sum()
        };
        let kf = free.coefficients.induced_drag / gl(&free).powi(2);
        for hb in [0.1, 0.25, 0.5, 1.0, 5.0] {
            let mut c = condition(2.0 * DEG, 0.0, r);
            c.ground = Some(Ground {
                height: hb * b,
                normal: [-(2.0 * DEG).sin(), 0.0, (2.0 * DEG).cos()],
            });
            let g = ll.solve(&c).unwrap();
            let near = g.coefficients.induced_drag / gl(&g).powi(2) / kf;
            let far = trefftz(&g, Some(hb * b)) / kf_t;
            println!("h/b {hb}: near-field {near:.5} Trefftz {far:.5}");
            assert!((near / far - 1.0).abs() < 1e-3);
        }
    }

    /// Phillips-Hunsaker correlation (Eq. 5 as quoted by AeroSandbox) for rectangular wings,
    /// CDi ratio ~ 1 - exp(-4.01 (2h/b)^0.717). Measured max |deviation| over h/b in [0.1, 1] for
    /// AR 8 and 12 is 0.144 (asserted < 0.16); with h/b in place of 2h/b it is 0.057 (< 0.07); also prints the table for the
    /// report and checks the taper trend measured here (see report).
    #[test]
    fn correlation_and_taper() {
        let corr = |hb: f64| 1.0 - (-4.01 * (2.0 * hb).powf(0.717)).exp();
        let corr_hb = |hb: f64| 1.0 - (-4.01 * hb.powf(0.717)).exp();
        for ar in [8.0, 12.0] {
            let (mut worst, mut worst2): (f64, f64) = (0.0, 0.0);
            for k in 0..=18 {
                let hb = 0.1 + 0.05 * k as f64;
                let r = ratios(ar, 1.0, hb);
                worst = worst.max((r.induced_drag - corr(hb)).abs());
                worst2 = worst2.max((r.induced_drag - corr_hb(hb)).abs());
            }
            println!(
            "AR {ar}: max |CDi ratio - corr(2h/b)| over h/b in [0.1,1] = {worst:.4}; with h/b in place of 2h/b: {worst2:.4}"
        );
            // Band measured (see report): the quoted form sits well above image theory at low h.
            assert!(worst < 0.16 && worst2 < 0.07);
        }
        for hb in [0.1, 0.25, 0.5, 1.0] {
            let rect = ratios(12.0, 1.0, hb);
            println!(
                "AR12 rect h/b {hb}: CL ratio {:.4} CDi ratio {:.4} corr {:.4}",
                rect.lift,
                rect.induced_drag,
                corr(hb)
            );
        }
        for hb in [0.1, 0.25] {
            let t: Vec<f64> = [0.25, 0.5, 1.0]
                .iter()
                .map(|&l| ratios(8.0, l, hb).induced_drag)
                .collect();
            println!(
                "AR8 h/b {hb}: CDi ratio taper 0.25 {:.4}, 0.5 {:.4}, 1.0 {:.4}",
                t[0], t[1], t[2]
            );
            // Measured trend: a more tapered wing (lower lambda) loses a larger fraction of its
            // free-air induced drag near the ground.
            assert!(t[0] < t[1] && t[1] < t[2]);
        }
    }
}

mod baseline {
    //! Baseline glider derivatives beside MachUp 6 (/work/shared/gliders/baseline.json).

    use super::*;
    use fixtures::*;
    use glidersim::aero::lifting_line::*;

    /// Prints the table for the report. Asserts only CL_alpha within 5% and Cm_alpha within 8% of
    /// MachUp 6 (design.md §5: a few percent expected), and Cl_p within 5%; lateral terms printed only.
    #[test]
    fn baseline_derivatives() {
        let mut ll = LiftingLine::new(&baseline(), LiftingLineOptions::default()).unwrap();
        let r = Reference::from_main_wing(&baseline()).unwrap();
        assert!((r.area - 6.75).abs() < 1e-12 && (r.span - 9.0).abs() < 1e-12);
        let v = 15.948;
        let base = FlightCondition {
            airspeed: v,
            alpha: 0.0,
            beta: 0.0,
            rates: [0.0; 3],
            density: 0.0020482,
            reference_point: [-0.0569, 0.0, -0.1387],
            reference: r,
            ground: None,
        };
        let mut s = |f: &dyn Fn(&mut FlightCondition)| {
            let mut c = base;
            f(&mut c);
            ll.solve(&c).unwrap().coefficients
        };
        let h = 0.5 * DEG;
        let pb = 0.01;
        let c0 = s(&|_| {});
        let (ap, am) = (s(&|c| c.alpha = h), s(&|c| c.alpha = -h));
        let (bp, bm) = (s(&|c| c.beta = h), s(&|c| c.beta = -h));
        let (pp, pm) = (
            s(&|c| c.rates[0] = pb * 2.0 * v / 9.0),
            s(&|c| c.rates[0] = -pb * 2.0 * v / 9.0),
        );
        let (qp, qm) = (
            s(&|c| c.rates[1] = pb * 2.0 * v / 0.75),
            s(&|c| c.rates[1] = -pb * 2.0 * v / 0.75),
        );
        let (rp, rm) = (
            s(&|c| c.rates[2] = pb * 2.0 * v / 9.0),
            s(&|c| c.rates[2] = -pb * 2.0 * v / 9.0),
        );
        let ours = [
            c0.lift,
            (ap.lift - am.lift) / (2.0 * h),
            c0.pitch,
            (ap.pitch - am.pitch) / (2.0 * h),
            (bp.roll - bm.roll) / (2.0 * h),
            (bp.yaw - bm.yaw) / (2.0 * h),
            (bp.side - bm.side) / (2.0 * h),
            (pp.roll - pm.roll) / (2.0 * pb),
            (qp.pitch - qm.pitch) / (2.0 * pb),
            (rp.yaw - rm.yaw) / (2.0 * pb),
        ];
        // MachUp 6 values copied from /work/shared/gliders/baseline.json ("aerodynamics" block);
        // the test does not read /work/shared.
        let machup6 = [
            0.632167282023632,    // "CL" "0"
            5.47271555777417,     // "CL" "alpha"
            -0.00398467683255545, // "Cm" "0"
            -1.29421013907939,    // "Cm" "alpha"
            -0.142972543787414,   // "Cl" "beta"
            0.0851956315101946,   // "Cn" "beta"
            -0.379259507617684,   // "CS" "beta"
            -0.630845820666205,   // "Cl" "pbar"
            -9.7225187285533,     // "Cm" "qbar"
            -0.0796733481150116,  // "Cn" "rbar"
        ];
        let names = [
            "CL0", "CL_alpha", "Cm0", "Cm_alpha", "Cl_beta", "Cn_beta", "CS_beta", "Cl_pbar",
            "Cm_qbar", "Cn_rbar",
        ];
        for k in 0..10 {
            println!(
                "{:9} {:10.5} {:10.5} {:+7.1}%",
                names[k],
                ours[k],
                machup6[k],
                100.0 * (ours[k] / machup6[k] - 1.0)
            );
        }
        assert!((ours[1] / machup6[1] - 1.0).abs() < 0.05);
        assert!((ours[3] / machup6[3] - 1.0).abs() < 0.08);
        assert!((ours[7] / machup6[7] - 1.0).abs() < 0.05);
    }
}
