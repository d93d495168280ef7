//! Integration tests of `glidersim::design::mass` (and `geometry`), ported from the scratch
//! crate `massprops` (tests/common/mod.rs, thickness.rs, wing_segment.rs, cylinder.rs,
//! assembly.rs, baseline.rs), one inline module per original file. No test reads files at
//! run time.

mod fixtures {
    //! Quadrature helpers shared by the tests (independent of the crate's closed forms).
    #![allow(dead_code)]

    use glidersim::aero::geometry::Section;
    use nalgebra::{Matrix3, Vector3};

    /// Gauss-Legendre nodes and weights on [0, 1] with `n` points, by Newton iteration on the
    /// Legendre recurrence. Exact for polynomials of degree <= 2n - 1.
    pub fn gauss_legendre_01(n: usize) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            // Initial guess (Tricomi), then Newton on P_n.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                // p1 = P_n(x), p0 = P_{n-1}(x)
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            out.push((0.5 * (x + 1.0), 0.5 * w));
        }
        out
    }

    /// NACA 4-digit open-TE full thickness / (t c) at chord fraction xi (as printed in design.md).
    pub fn naca4_thickness(xi: f64) -> f64 {
        2.969 * xi.sqrt() - 1.260 * xi - 3.516 * xi * xi + 2.843 * xi.powi(3) - 1.015 * xi.powi(4)
    }

    /// Composite Simpson rule of f on [0, 1] with `n` (even) intervals.
    pub fn simpson_01(f: impl Fn(f64) -> f64, n: usize) -> f64 {
        assert!(n.is_multiple_of(2));
        let h = 1.0 / n as f64;
        let mut s = f(0.0) + f(1.0);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * f(i as f64 * h);
        }
        s * h / 3.0
    }

    /// Relative difference |a - b| / |b|.
    pub fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Raw moments (mass, first moments, second moments ∫ r r^T dm) of the segment solid in body
    /// axes, integrated directly from the geometry conventions in geometry.rs (`root` is the
    /// piece's own root quarter chord; `left` builds the mirror image y -> -y of the right-hand
    /// shape about that root):
    /// a point at span fraction eta, chord fraction xi = s^2 and thickness fraction zeta in
    /// [-1/2, 1/2] is r = r_root + x' e_x + y' s_hat + z' (-n0), with y' = eta b,
    /// x' = -y' tan(sweep) + c (1/4 - xi), z' = zeta tau c T(xi), s_hat = (0, cos G, -sin G),
    /// n0 = (0, -sin G, -cos G); |d(x',y',z')/d(eta,s,zeta)| = b * 2 s c * tau c T.
    ///
    /// Resolution: in (eta, s, zeta) the integrands are polynomials of degree <= 4 in eta,
    /// <= 25 in s (T(s^2) 2s has degree 9, times T^2 for z'^2) and <= 2 in zeta, so Gauss-Legendre
    /// with (8, 16, 4) points (exact to degree 15, 31, 7) is exact up to round-off (~1e-15
    /// relative per term over 512 points): the comparison tolerance is 1e-11 relative.
    pub fn quadrature_segment(
        sec: &Section,
        rho: f64,
        root: Vector3<f64>,
        left: bool,
    ) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let tau = sec.airfoil.data().thickness;
        let (sg, cg) = sec.dihedral.sin_cos();
        let s_hat = Vector3::new(0.0, cg, -sg);
        let down = Vector3::new(0.0, sg, cg); // -n0
        let mirror = Vector3::new(1.0, if left { -1.0 } else { 1.0 }, 1.0);
        let (ge, gs, gz) = (
            gauss_legendre_01(8),
            gauss_legendre_01(16),
            gauss_legendre_01(4),
        );
        let (mut m, mut s1, mut s2) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for &(eta, we) in &ge {
            let yl = eta * sec.span;
            let c = sec.root_chord + (sec.tip_chord - sec.root_chord) * eta;
            for &(s, ws) in &gs {
                let xi = s * s;
                let t = naca4_thickness(xi);
                let xl = -yl * sec.sweep.tan() + c * (0.25 - xi);
                let jac = sec.span * 2.0 * s * c * tau * c * t;
                for &(zf, wz) in &gz {
                    let zl = (zf - 0.5) * tau * c * t;
                    let r_right = Vector3::new(xl, 0.0, 0.0) + yl * s_hat + zl * down;
                    let r = root + r_right.component_mul(&mirror);
                    let dm = rho * jac * we * ws * wz;
                    m += dm;
                    s1 += dm * r;
                    s2 += dm * r * r.transpose();
                }
            }
        }
        (m, s1, s2)
    }

    /// Mass, CG and the six course-convention inertia components about the CG from raw moments.
    pub fn central(m: f64, s1: Vector3<f64>, s2: Matrix3<f64>) -> (f64, Vector3<f64>, [f64; 6]) {
        let cg = s1 / m;
        let c = s2 - m * cg * cg.transpose(); // ∫ (r - cg)(r - cg)^T dm
        let (xx, yy, zz) = (c[(0, 0)], c[(1, 1)], c[(2, 2)]);
        (
            m,
            cg,
            [yy + zz, xx + zz, xx + yy, c[(0, 1)], c[(0, 2)], c[(1, 2)]],
        )
    }
}

mod thickness {
    //! The thickness-distribution integrals u0..u3 against numerical quadrature.
    //!
    //! With T(xi) the NACA 4-digit full thickness over (t c), xi from the leading edge:
    //!   u0 = ∫ T, u1 = 4 ∫ (xi - 1/4) T, u2 = (48/7) ∫ (xi - 1/4)^2 T, u3 = ∫ T^3  (xi in [0, 1]).
    //! Quadrature: substitute xi = s^2 (d xi = 2 s ds) so that the integrands become polynomials
    //! in s (T(s^2) = 2.969 s - 1.26 s^2 ...), then composite Simpson with 2000 intervals: the
    //! error bound h^4 max|f''''|/180 = (5e-4)^4 * max|f''''| / 180 is about 1e-12 for these
    //! polynomials of degree <= 25 (max|f''''| ~ 1e4 for T^3), so the check is to 1e-10
    //! (observed: <= 3e-12).

    use super::*;
    use fixtures::{naca4_thickness, simpson_01};
    use glidersim::design::mass::ThicknessIntegrals;

    fn quad(f: impl Fn(f64) -> f64) -> f64 {
        simpson_01(|s| f(s * s) * 2.0 * s, 2000)
    }

    #[test]
    fn u_integrals_match_quadrature_and_design_md() {
        let t = naca4_thickness;
        let q0 = quad(t);
        let q1 = 4.0 * quad(|x| (x - 0.25) * t(x));
        let q2 = 48.0 / 7.0 * quad(|x| (x - 0.25).powi(2) * t(x));
        let q3 = quad(|x| t(x).powi(3));
        let u = ThicknessIntegrals::naca4_open_te();
        for (name, closed, numeric, printed) in [
            ("u0", u.u0, q0, 0.68508),
            ("u1", u.u1, q1, 0.46705),
            ("u2", u.u2, q2, 0.39579),
            ("u3", u.u3, q3, 0.47289),
        ] {
            println!(
            "{name}: closed {closed:.12} quadrature {numeric:.12} diff {:.1e} design.md {printed}",
            closed - numeric
        );
            assert!(
                (closed - numeric).abs() < 1e-10,
                "{name} closed vs quadrature"
            );
            // design.md prints 5 decimals: agree within half a unit of the last digit.
            assert!((numeric - printed).abs() <= 5e-6, "{name} vs design.md");
        }
    }

    #[test]
    fn centroid_is_0_420_chord_behind_leading_edge() {
        // design.md §2: centroid 0.420 c from the leading edge, i.e. xi_bar = 1/4 + u1/(4 u0).
        let t = naca4_thickness;
        let xi_bar = quad(|x| x * t(x)) / quad(t);
        let u = ThicknessIntegrals::naca4_open_te();
        assert!((0.25 + u.u1 / (4.0 * u.u0) - xi_bar).abs() < 1e-11);
        assert!((xi_bar - 0.420).abs() <= 5e-4);
    }
}

mod wing_segment {
    //! Wing-segment closed form against brute-force 3-D quadrature of the same solid, and the
    //! rectangular segment against design.md §2's formulas.

    use super::*;
    use fixtures::{central, naca4_thickness, quadrature_segment as quadrature, rel, simpson_01};
    use glidersim::aero::geometry::{Airfoil, Section};
    use glidersim::design::mass::{wing_segment, Half, MassError, PartMass, ThicknessIntegrals};
    use nalgebra::Vector3;

    fn six(p: &PartMass) -> [f64; 6] {
        [p.ixx(), p.iyy(), p.izz(), p.ixy(), p.ixz(), p.iyz()]
    }

    fn tapered_swept_dihedral() -> Section {
        Section {
            span: 1.7,
            root_chord: 0.9,
            tip_chord: 0.35,
            sweep: 25f64.to_radians(),
            dihedral: 12f64.to_radians(),
            root_twist: 0.03, // ignored for mass
            tip_twist: -0.05,
            airfoil: Airfoil::Naca2412,
        }
    }

    fn check_against_quadrature(sec: &Section, root: Vector3<f64>, half: Half) {
        let rho = 0.025;
        let u = ThicknessIntegrals::naca4_open_te();
        let p = wing_segment(sec, rho, &u, root, half).unwrap();
        let (m, s1, s2) = quadrature(sec, rho, root, half == Half::Left);
        let (mq, cgq, iq) = central(m, s1, s2);
        let ic = six(&p);
        // Scale for the products and small components: the largest moment.
        let scale = iq.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        let len = sec.span + sec.root_chord;
        println!("{half:?}: mass rel err {:.1e}", rel(p.mass, mq));
        assert!(rel(p.mass, mq) < 1e-11);
        for k in 0..3 {
            println!("  cg[{k}] closed {:.12} quad {:.12}", p.cg[k], cgq[k]);
            assert!((p.cg[k] - cgq[k]).abs() < 1e-11 * len);
        }
        let names = ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"];
        for k in 0..6 {
            println!(
                "  {} closed {:.6e} quad {:.6e} err/scale {:.1e}",
                names[k],
                ic[k],
                iq[k],
                (ic[k] - iq[k]).abs() / scale
            );
            assert!((ic[k] - iq[k]).abs() < 1e-11 * scale, "{}", names[k]);
        }
    }

    #[test]
    fn tapered_swept_dihedral_segment_matches_quadrature_right_and_left() {
        let sec = tapered_swept_dihedral();
        let root = Vector3::new(-0.4, 0.3, -0.1);
        check_against_quadrature(&sec, root, Half::Right);
        check_against_quadrature(&sec, root, Half::Left);
    }

    #[test]
    fn fin_segment_matches_quadrature() {
        // 90 deg dihedral, forward sweep, taper ratio > 1: a fin pointing up (-z).
        let sec = Section {
            span: 0.8,
            root_chord: 0.5,
            tip_chord: 0.6,
            sweep: -15f64.to_radians(),
            dihedral: 90f64.to_radians(),
            root_twist: 0.0,
            tip_twist: 0.0,
            airfoil: Airfoil::Naca0012,
        };
        check_against_quadrature(&sec, Vector3::new(-3.0, 0.0, 0.0), Half::Right);
        let p = wing_segment(
            &sec,
            0.025,
            &ThicknessIntegrals::naca4_open_te(),
            Vector3::zeros(),
            Half::Right,
        )
        .unwrap();
        assert!(p.cg.z < -0.3 && p.cg.y.abs() < 1e-15, "fin points up");
    }

    #[test]
    fn rectangular_segment_matches_design_md_formulas() {
        // design.md §2: about the root quarter chord, span b, chord c, thickness ratio t,
        // m = rho b t c^2 u0, x = -c u1/(4 u0), y = b/2,
        // Ixx = m (b^2/3 + t^2 c^2 u3/(12 u0)), Iyy = m c^2 (7 u2/(48 u0) + t^2 u3/(12 u0)),
        // Izz = m (b^2/3 + 7 c^2 u2/(48 u0)).
        // The u's here come from this test's own quadrature (see thickness.rs), not the crate.
        let quad = |f: &dyn Fn(f64) -> f64| simpson_01(|s| f(s * s) * 2.0 * s, 2000);
        let t_ = naca4_thickness;
        let u0 = quad(&t_);
        let u1 = 4.0 * quad(&|x| (x - 0.25) * t_(x));
        let u2 = 48.0 / 7.0 * quad(&|x| (x - 0.25).powi(2) * t_(x));
        let u3 = quad(&|x| t_(x).powi(3));
        let (b, c, t, rho) = (4.5, 0.75, 0.12, 0.025);
        let sec = Section {
            span: b,
            root_chord: c,
            tip_chord: c,
            sweep: 0.0,
            dihedral: 0.0,
            root_twist: 0.0,
            tip_twist: 0.0,
            airfoil: Airfoil::Naca2412,
        };
        let p = wing_segment(
            &sec,
            rho,
            &ThicknessIntegrals::naca4_open_te(),
            Vector3::zeros(),
            Half::Right,
        )
        .unwrap();
        let m = rho * b * t * c * c * u0;
        let i_root = p.inertia_about(&Vector3::zeros());
        let expect = [
            (p.mass, m),
            (p.cg.x, -c * u1 / (4.0 * u0)),
            (p.cg.y, b / 2.0),
            (
                i_root[(0, 0)],
                m * (b * b / 3.0 + t * t * c * c * u3 / (12.0 * u0)),
            ),
            (
                i_root[(1, 1)],
                m * c * c * (7.0 * u2 / (48.0 * u0) + t * t * u3 / (12.0 * u0)),
            ),
            (
                i_root[(2, 2)],
                m * (b * b / 3.0 + 7.0 * c * c * u2 / (48.0 * u0)),
            ),
        ];
        // Tolerance 1e-10: the quadrature u's carry ~3e-12 absolute error (thickness.rs).
        for (k, (got, want)) in expect.iter().enumerate() {
            println!(
                "rect[{k}] {got:.12e} {want:.12e} rel {:.1e}",
                rel(*got, *want)
            );
            assert!(rel(*got, *want) < 1e-10, "component {k}");
        }
        // The chordwise centroid is 0.420 c behind the leading edge (design.md).
        assert!(((0.25 * c - p.cg.x) / c - 0.420).abs() < 5e-4);
        // No products for an unswept flat rectangle about the root quarter chord except Ixy = ∫xy dm.
        assert!(i_root[(0, 2)].abs() < 1e-18 && i_root[(1, 2)].abs() < 1e-18);
        assert!(rel(-i_root[(0, 1)], m * (-c * u1 / (4.0 * u0)) * b / 2.0) < 1e-10);
    }

    #[test]
    fn degenerate_sections_are_errors() {
        let u = ThicknessIntegrals::naca4_open_te();
        let base = tapered_swept_dihedral();
        let root = Vector3::zeros();
        let cases: Vec<(Section, f64)> = vec![
            (
                Section {
                    span: 0.0,
                    ..base.clone()
                },
                0.025,
            ),
            (
                Section {
                    span: -1.0,
                    ..base.clone()
                },
                0.025,
            ),
            (
                Section {
                    root_chord: 0.0,
                    ..base.clone()
                },
                0.025,
            ),
            (
                Section {
                    tip_chord: -0.1,
                    ..base.clone()
                },
                0.025,
            ),
            (
                Section {
                    span: f64::NAN,
                    ..base.clone()
                },
                0.025,
            ),
            (
                Section {
                    dihedral: f64::INFINITY,
                    ..base.clone()
                },
                0.025,
            ),
            (
                Section {
                    sweep: std::f64::consts::FRAC_PI_2,
                    ..base.clone()
                },
                0.025,
            ),
            (base.clone(), 0.0),
            (base.clone(), -0.025),
        ];
        for (sec, rho) in cases {
            assert!(
                wing_segment(&sec, rho, &u, root, Half::Right).is_err(),
                "{sec:?} rho {rho}"
            );
        }
        assert!(matches!(
            wing_segment(
                &base,
                0.025,
                &u,
                Vector3::new(f64::NAN, 0.0, 0.0),
                Half::Left
            ),
            Err(MassError::NonFinite { .. })
        ));
    }
}

mod cylinder {
    //! Hollow cylinder (tube, washer) against numerical quadrature and textbook limits.

    use super::*;
    use fixtures::{gauss_legendre_01, rel};
    use glidersim::design::mass::{
        ballast_mass_properties, hollow_cylinder_x, tube_mass_properties, Ballast, MassError,
        Materials, Tube,
    };
    use nalgebra::{Matrix3, Vector3};
    use std::f64::consts::PI;

    /// Brute-force moments in cylindrical coordinates: x = x0 + L a, y = r cos th, z = r sin th,
    /// dV = r dr dth dx. Gauss-Legendre in r (4 points; integrands r^1..r^3, exact) and x
    /// (4 points; degree <= 2, exact), and the rectangle rule in theta with 64 points, exact for
    /// trigonometric polynomials of degree < 64 (here <= 2). So only round-off remains:
    /// tolerance 1e-12 relative. Moments are accumulated relative to the aft end (x0, 0, 0),
    /// which avoids the cancellation of |x0|^2 against the small radial terms.
    fn quadrature(
        rho: f64,
        ro: f64,
        ri: f64,
        l: f64,
        x0: f64,
    ) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let (gr, gx) = (gauss_legendre_01(4), gauss_legendre_01(4));
        let nth = 64;
        let (mut m, mut s1, mut s2) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for &(a, wa) in &gr {
            let r = ri + (ro - ri) * a;
            for &(b, wb) in &gx {
                let x = x0 + l * b;
                for k in 0..nth {
                    let th = 2.0 * PI * (k as f64 + 0.3) / nth as f64;
                    let p = Vector3::new(x - x0, r * th.cos(), r * th.sin());
                    let dm = rho * r * (ro - ri) * wa * l * wb * 2.0 * PI / nth as f64;
                    m += dm;
                    s1 += dm * p;
                    s2 += dm * p * p.transpose();
                }
            }
        }
        (m, s1, s2)
    }

    #[test]
    fn tube_and_washer_match_quadrature() {
        for (rho, ro, ri, l, x0) in [
            (0.75, 0.375 / 12.0, 0.28125 / 12.0, 6.0, -3.3481), // course tube
            (37.3, 0.75 / 12.0, 0.375 / 12.0, 0.5 / 12.0, 0.699), // baseline washer
            (2.0, 0.3, 0.0, 0.2, 1.0),                          // solid disk
        ] {
            let p = hollow_cylinder_x(rho, ro, ri, l, x0).unwrap();
            let (m, s1, s2) = quadrature(rho, ro, ri, l, x0);
            let cg_rel = s1 / m;
            let c = s2 - m * cg_rel * cg_rel.transpose();
            let cg = cg_rel + Vector3::new(x0, 0.0, 0.0);
            let q = [
                c[(1, 1)] + c[(2, 2)],
                c[(0, 0)] + c[(2, 2)],
                c[(0, 0)] + c[(1, 1)],
            ];
            assert!(rel(p.mass, m) < 1e-12);
            assert!((p.cg - cg).norm() < 1e-12 * (1.0 + cg.norm()));
            let got = [p.ixx(), p.iyy(), p.izz()];
            for k in 0..3 {
                println!(
                    "ro {ro} I[{k}] {:.10e} quad {:.10e} rel {:.1e}",
                    got[k],
                    q[k],
                    rel(got[k], q[k])
                );
                assert!(rel(got[k], q[k]) < 1e-12);
            }
            let scale = q[1];
            assert!(p.ixy().abs() < 1e-30 && p.ixz().abs() < 1e-30 && p.iyz().abs() < 1e-30);
            assert!(c[(0, 1)].abs() < 1e-12 * scale && c[(0, 2)].abs() < 1e-12 * scale);
        }
    }

    #[test]
    fn thin_wall_and_solid_limits() {
        // Thin-walled tube of radius r: Ixx = m r^2, Iyy = Izz = m (r^2/2 + L^2/12).
        // Wall fraction eps = 1e-7: the formula's deviation is O(eps), so tolerance 1e-6.
        let (r, l) = (0.5, 2.0);
        let p = hollow_cylinder_x(1.0, r, r * (1.0 - 1e-7), l, 0.0).unwrap();
        assert!(rel(p.ixx(), p.mass * r * r) < 1e-6);
        assert!(rel(p.iyy(), p.mass * (r * r / 2.0 + l * l / 12.0)) < 1e-6);
        assert!(rel(p.mass, 1.0 * 2.0 * PI * r * (r * 1e-7) * l) < 1e-6);
        // Solid cylinder: Ixx = m r^2 / 2, Iyy = m (3 r^2 + L^2) / 12 (exact).
        let p = hollow_cylinder_x(1.0, r, 0.0, l, 0.0).unwrap();
        assert!(rel(p.ixx(), p.mass * r * r / 2.0) < 1e-14);
        assert!(rel(p.izz(), p.mass * (3.0 * r * r + l * l) / 12.0) < 1e-14);
    }

    #[test]
    fn tube_and_ballast_placement() {
        let mat = Materials::default();
        let t = tube_mass_properties(
            &Tube {
                length: 6.0,
                aft_end_x: -3.3481,
            },
            &mat,
        )
        .unwrap();
        assert!((t.cg - Vector3::new(-0.3481, 0.0, 0.0)).norm() < 1e-14);
        let b = Ballast {
            outer_diameter: 1.5 / 12.0,
            thickness: 0.5 / 12.0,
            aft_face_x: 0.699,
        };
        let w = ballast_mass_properties(&b, &mat).unwrap();
        assert!((w.cg.x - (0.699 + 0.25 / 12.0)).abs() < 1e-14);
        assert!(b.within(&Tube {
            length: 6.0,
            aft_end_x: -3.3481
        }));
        assert!(!Ballast {
            aft_face_x: 2.65,
            ..b
        }
        .within(&Tube {
            length: 6.0,
            aft_end_x: -3.3481
        }));
    }

    #[test]
    fn degenerate_cylinders_are_errors() {
        assert!(matches!(
            hollow_cylinder_x(1.0, 0.1, 0.1, 1.0, 0.0),
            Err(MassError::InnerNotBelowOuter { .. })
        ));
        assert!(hollow_cylinder_x(1.0, 0.1, 0.2, 1.0, 0.0).is_err());
        assert!(hollow_cylinder_x(1.0, 0.1, -0.01, 1.0, 0.0).is_err());
        assert!(hollow_cylinder_x(0.0, 0.1, 0.05, 1.0, 0.0).is_err());
        assert!(hollow_cylinder_x(1.0, 0.0, 0.0, 1.0, 0.0).is_err());
        assert!(hollow_cylinder_x(1.0, 0.1, 0.05, 0.0, 0.0).is_err());
        assert!(hollow_cylinder_x(1.0, 0.1, 0.05, -1.0, 0.0).is_err());
        assert!(hollow_cylinder_x(1.0, 0.1, 0.05, 1.0, f64::NAN).is_err());
        assert!(hollow_cylinder_x(f64::INFINITY, 0.1, 0.05, 1.0, 0.0).is_err());
        // A washer thinner than the tube it sits on.
        let mat = Materials::default();
        let b = Ballast {
            outer_diameter: 0.5 / 12.0,
            thickness: 0.5 / 12.0,
            aft_face_x: 0.0,
        };
        assert!(ballast_mass_properties(&b, &mat).is_err());
    }
}

mod assembly {
    //! Surface assembly (section chaining, mirroring, parallel-axis theorem) against the brute-force
    //! quadrature of every piece, summed as raw moments (no closed form, no parallel-axis step).

    use super::*;
    use fixtures::{central, quadrature_segment};
    use glidersim::aero::geometry::{Airfoil, Section, Side, Surface};
    use glidersim::design::mass::{
        surface_mass_properties, MassError, PartMass, ThicknessIntegrals,
    };
    use nalgebra::{Matrix3, Vector3};

    fn two_section_surface(side: Side) -> Surface {
        let inner = Section {
            span: 1.2,
            root_chord: 1.0,
            tip_chord: 0.8,
            sweep: 5f64.to_radians(),
            dihedral: 3f64.to_radians(),
            root_twist: 0.0,
            tip_twist: 0.0,
            airfoil: Airfoil::Naca2412,
        };
        let outer = Section {
            span: 0.9,
            root_chord: 0.8,
            tip_chord: 0.4,
            sweep: 30f64.to_radians(),
            dihedral: 20f64.to_radians(),
            root_twist: 0.0,
            tip_twist: -0.05,
            airfoil: Airfoil::Naca0012,
        };
        Surface {
            name: "test".into(),
            side,
            root_quarter_chord: [0.3, 0.0, 0.05],
            mounting_angle: 0.02,
            sections: vec![inner, outer],
            is_main: false,
        }
    }

    /// Tolerance 1e-11 relative: each piece's quadrature is exact up to round-off (common.rs).
    fn check(side: Side) {
        let s = two_section_surface(side);
        let rho = 0.025;
        let got = surface_mass_properties(&s, rho, &ThicknessIntegrals::naca4_open_te()).unwrap();
        // Chain roots by geometry.rs: r_tip = r_root + b (-tan L, cos G, -sin G).
        let mut root = Vector3::from(s.root_quarter_chord);
        let (mut m, mut s1, mut s2) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for sec in &s.sections {
            let mut pieces = vec![false];
            if side == Side::Both {
                pieces.push(true);
            }
            for left in pieces {
                // The left piece's own root is the mirror image of the right piece's root.
                let r = if left {
                    Vector3::new(root.x, -root.y, root.z)
                } else {
                    root
                };
                let (a, b, c) = quadrature_segment(sec, rho, r, left);
                m += a;
                s1 += b;
                s2 += c;
            }
            root +=
                sec.span * Vector3::new(-sec.sweep.tan(), sec.dihedral.cos(), -sec.dihedral.sin());
        }
        let (mq, cgq, iq) = central(m, s1, s2);
        let scale = iq.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        assert!((got.mass - mq).abs() < 1e-11 * mq);
        assert!((got.cg - cgq).norm() < 1e-11 * 3.0);
        let g = [
            got.ixx(),
            got.iyy(),
            got.izz(),
            got.ixy(),
            got.ixz(),
            got.iyz(),
        ];
        for k in 0..6 {
            println!(
                "{side:?} [{k}] {:.8e} {:.8e} err/scale {:.1e}",
                g[k],
                iq[k],
                (g[k] - iq[k]).abs() / scale
            );
            assert!((g[k] - iq[k]).abs() < 1e-11 * scale, "component {k}");
        }
        if side == Side::Both {
            // Symmetric about the x-z plane: cg on it, Ixy = Iyz = 0.
            assert!(
                got.cg.y.abs() < 1e-14
                    && got.ixy().abs() < 1e-14 * scale
                    && got.iyz().abs() < 1e-14 * scale
            );
        }
    }

    #[test]
    fn two_section_right_surface_matches_quadrature() {
        check(Side::Right);
    }

    #[test]
    fn two_section_mirrored_surface_matches_quadrature() {
        check(Side::Both);
    }

    #[test]
    fn combine_matches_point_masses_and_rejects_empty() {
        // Two point masses 1 and 3 slug at x = 0 and x = 4 ft: cg at 3, Iyy = Izz = 1*9 + 3*1 = 12.
        let a = PartMass::from_moments(1.0, Vector3::zeros(), [0.0; 3], [0.0; 3]);
        let b = PartMass::from_moments(3.0, Vector3::new(4.0, 0.0, 0.0), [0.0; 3], [0.0; 3]);
        let c = PartMass::combine(&[a, b]).unwrap();
        assert!(
            (c.cg.x - 3.0).abs() < 1e-15 && (c.iyy() - 12.0).abs() < 1e-14 && c.ixx().abs() < 1e-15
        );
        // Two masses on the x = z diagonal: Ixz = ∫ x z dm > 0 in the course convention.
        let p = PartMass::from_moments(1.0, Vector3::new(1.0, 0.0, 1.0), [0.0; 3], [0.0; 3]);
        let q = PartMass::from_moments(1.0, Vector3::new(-1.0, 0.0, -1.0), [0.0; 3], [0.0; 3]);
        let d = PartMass::combine(&[p, q]).unwrap();
        assert!((d.ixz() - 2.0).abs() < 1e-15 && (d.inertia[(0, 2)] + 2.0).abs() < 1e-15);
        let empty: [PartMass; 0] = [];
        assert_eq!(PartMass::combine(&empty), Err(MassError::NoParts));
        let s = Surface {
            sections: vec![],
            ..two_section_surface(Side::Both)
        };
        assert!(matches!(
            surface_mass_properties(&s, 0.025, &ThicknessIntegrals::naca4_open_te()),
            Err(MassError::NoSections { .. })
        ));
    }
}

mod baseline {
    //! The course baseline glider (handout Table 2, placement of design.md §3) against
    //! design.md §2–3 and /work/shared/gliders/baseline.json (numbers copied below; the test
    //! does not read /work/shared).

    use super::*;
    use glidersim::aero::geometry::{Airfoil, Section, Side, Surface};
    use glidersim::design::mass::{
        aircraft_mass_properties, AircraftMass, Ballast, Materials, Tube, G_STANDARD,
    };
    use std::f64::consts::PI;

    use fixtures::rel;

    /// From /work/shared/gliders/baseline.json ("aircraft" block), values copied when this test was written.
    const JSON_WEIGHT: f64 = 1.100913202; // "weight[lbf]"
    const JSON_IXX: f64 = 0.0707756; // "Ixx[slug-ft^2]"
    const JSON_IYY: f64 = 0.05264092; // "Iyy[slug-ft^2]"
    const JSON_IZZ: f64 = 0.11945926; // "Izz[slug-ft^2]"
    const JSON_IXZ: f64 = 0.00227187; // "Ixz[slug-ft^2]" (Ixy = Iyz = 0)

    fn section(span: f64, chord: f64, dihedral_deg: f64, airfoil: Airfoil) -> Section {
        Section {
            span,
            root_chord: chord,
            tip_chord: chord,
            sweep: 0.0,
            dihedral: dihedral_deg.to_radians(),
            root_twist: 0.0,
            tip_twist: 0.0,
            airfoil,
        }
    }

    pub struct Placement {
        pub dihedral_deg: f64,
        pub htail_x: f64,
        pub fin_x: f64,
        pub ballast_aft_x: f64,
    }

    /// design.md §3 as printed (mounting angles 4.86 and 2.28 deg are set on the surfaces but do
    /// not enter the mass properties).
    pub const PRINTED: Placement = Placement {
        dihedral_deg: 10.25,
        htail_x: -1.9453,
        fin_x: -3.3481,
        ballast_aft_x: 0.699,
    };

    pub fn baseline(p: &Placement) -> AircraftMass {
        let surfaces = vec![
            Surface {
                name: "main wing".into(),
                side: Side::Both,
                root_quarter_chord: [0.0, 0.0, 0.0],
                mounting_angle: 4.86f64.to_radians(),
                sections: vec![section(4.5, 0.75, p.dihedral_deg, Airfoil::Naca2412)],
                is_main: true,
            },
            Surface {
                name: "horizontal tail".into(),
                side: Side::Both,
                root_quarter_chord: [p.htail_x, 0.0, 0.0],
                mounting_angle: 2.28f64.to_radians(),
                sections: vec![section(1.0, 0.75, 0.0, Airfoil::Naca0012)],
                is_main: false,
            },
            Surface {
                name: "vertical tail".into(),
                side: Side::Right,
                root_quarter_chord: [p.fin_x, 0.0, 0.0],
                mounting_angle: 0.0,
                sections: vec![section(1.0, 0.75, 90.0, Airfoil::Naca0012)],
                is_main: false,
            },
        ];
        let tube = Tube {
            length: 6.0,
            aft_end_x: p.fin_x,
        };
        let ballast = Ballast {
            outer_diameter: 1.5 / 12.0,
            thickness: 0.5 / 12.0,
            aft_face_x: p.ballast_aft_x,
        };
        aircraft_mass_properties(&surfaces, &tube, &ballast, &Materials::default()).unwrap()
    }

    /// Gauss-Newton fit of (dihedral, htail x, fin x, ballast x) to the four JSON inertias,
    /// started from the printed placement.
    pub fn fit() -> (Placement, [f64; 4]) {
        let resid = |v: &[f64; 4]| -> [f64; 4] {
            let t = baseline(&Placement {
                dihedral_deg: v[0],
                htail_x: v[1],
                fin_x: v[2],
                ballast_aft_x: v[3],
            })
            .total;
            [
                t.ixx() / JSON_IXX - 1.0,
                t.iyy() / JSON_IYY - 1.0,
                t.izz() / JSON_IZZ - 1.0,
                t.ixz() / JSON_IXZ - 1.0,
            ]
        };
        let mut v = [
            PRINTED.dihedral_deg,
            PRINTED.htail_x,
            PRINTED.fin_x,
            PRINTED.ballast_aft_x,
        ];
        for _ in 0..8 {
            let r0 = resid(&v);
            let mut jac = nalgebra::Matrix4::zeros();
            for j in 0..4 {
                let h = 1e-6;
                let mut vp = v;
                vp[j] += h;
                let mut vm = v;
                vm[j] -= h;
                let (rp, rm) = (resid(&vp), resid(&vm));
                for i in 0..4 {
                    jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
                }
            }
            // Minimum-norm Gauss-Newton step (pseudo-inverse): the four inertias do not
            // determine four placement numbers independently (Izz - Iyy and Ixx both hinge on
            // the dihedral), so keep the smallest change from the printed placement.
            let svd = jac.svd(true, true);
            let dv = svd
                .solve(&-nalgebra::Vector4::from(r0), 1e-3 * svd.singular_values[0])
                .unwrap();

            for j in 0..4 {
                v[j] += dv[j];
            }
        }
        (
            Placement {
                dihedral_deg: v[0],
                htail_x: v[1],
                fin_x: v[2],
                ballast_aft_x: v[3],
            },
            resid(&v),
        )
    }

    /// The full-precision placement from [`fit`] (printed by `placement_fit_reproduces_json`):
    /// every number rounds to design.md's printed value except the dihedral, 10.25499 deg, which
    /// design.md prints as 10.25.
    pub const FITTED: Placement = Placement {
        dihedral_deg: 10.254989812,
        htail_x: -1.945327627,
        fin_x: -3.348134265,
        ballast_aft_x: 0.699023170,
    };

    const G: f64 = G_STANDARD;

    /// Part weights [lbf] as printed in design.md §2 (5 decimals).
    const DESIGN_MD_PARTS: [(&str, f64); 5] = [
        ("main wing", 0.33476),
        ("horizontal tail", 0.07439),
        ("vertical tail", 0.03720),
        ("tube", 0.19433),
        ("ballast", 0.46023),
    ];

    fn print_table(a: &AircraftMass) {
        let total = glidersim::design::mass::Part {
            name: "TOTAL".into(),
            props: a.total,
        };
        for p in a.parts.iter().chain(std::iter::once(&total)) {
            let m = &p.props;
            println!(
                "{:16} W={:.6} cg=({:+.5},{:+.5},{:+.5}) Ixx={:.8} Iyy={:.8} Izz={:.8} Ixz={:+.8}",
                p.name,
                m.weight(G),
                m.cg.x,
                m.cg.y,
                m.cg.z,
                m.ixx(),
                m.iyy(),
                m.izz(),
                m.ixz()
            );
        }
    }

    #[test]
    fn part_weights_match_design_md_and_hand_computation() {
        let a = baseline(&PRINTED);
        print_table(&a);
        // Hand computations: foam rho b t c^2 u0 per side, u0 = 2.969*2/3 - 1.26/2 - 3.516/3
        // + 2.843/4 - 1.015/5 (integral of the thickness polynomial); cylinders rho pi (ro^2 - ri^2) L.
        let u0 = 2.969 * 2.0 / 3.0 - 1.26 / 2.0 - 3.516 / 3.0 + 2.843 / 4.0 - 1.015 / 5.0;
        let foam = |b: f64, c: f64, sides: f64| sides * 0.025 * b * 0.12 * c * c * u0 * G;
        let cyl = |rho: f64, od_in: f64, id_in: f64, l: f64| {
            rho * PI * ((od_in / 24.0).powi(2) - (id_in / 24.0).powi(2)) * l * G
        };
        let hand = [
            foam(4.5, 0.75, 2.0),
            foam(1.0, 0.75, 2.0),
            foam(1.0, 0.75, 1.0),
            cyl(0.75, 0.75, 0.5625, 6.0),
            cyl(37.3, 1.5, 0.75, 0.5 / 12.0),
        ];
        for ((part, (name, printed)), h) in a.parts.iter().zip(DESIGN_MD_PARTS).zip(hand) {
            assert_eq!(part.name, name);
            let w = part.props.weight(G);
            println!("{name}: {w:.7} lbf, design.md {printed}, hand {h:.7}");
            assert!(
                (w - printed).abs() <= 5e-6,
                "{name} vs design.md (half a unit of 1e-5)"
            );
            assert!(rel(w, h) < 1e-13, "{name} vs hand computation");
        }
    }

    #[test]
    fn total_weight_matches_json() {
        let w = baseline(&PRINTED).total.weight(G);
        println!(
            "total {w:.7} lbf vs json {JSON_WEIGHT}: rel {:.2e}",
            rel(w, JSON_WEIGHT)
        );
        assert!(rel(w, JSON_WEIGHT) < 1e-5);
        // design.md §2: total 1.100909 lbf.
        assert!((w - 1.100909).abs() <= 5e-7);
    }

    fn inertia_errors(p: &Placement) -> [f64; 4] {
        let t = baseline(p).total;
        [
            rel(t.ixx(), JSON_IXX),
            rel(t.iyy(), JSON_IYY),
            rel(t.izz(), JSON_IZZ),
            rel(t.ixz(), JSON_IXZ),
        ]
    }

    #[test]
    fn inertias_match_json_with_printed_placement() {
        // Printed placement: measured 7.8e-6, 5.2e-5, 8.2e-6, 7.3e-5 (Ixx, Iyy, Izz, Ixz).
        let e = inertia_errors(&PRINTED);
        println!("printed placement rel errors Ixx Iyy Izz Ixz: {e:?}");
        for (k, ek) in e.iter().enumerate() {
            assert!(*ek < 1e-4, "component {k}: {ek}");
        }
        let t = baseline(&PRINTED).total;
        // Course sign: Ixz = ∫ x z dm > 0; the tensor element is -Ixz; no Ixy, Iyz (symmetric).
        assert!(t.ixz() > 0.0 && t.inertia[(0, 2)] < 0.0);
        assert!(t.ixy().abs() < 1e-15 && t.iyz().abs() < 1e-15);
    }

    #[test]
    fn inertias_match_json_with_full_precision_placement() {
        print_table(&baseline(&FITTED));
        let e = inertia_errors(&FITTED);
        println!("fitted placement rel errors Ixx Iyy Izz Ixz: {e:?}");
        for (k, ek) in e.iter().enumerate() {
            assert!(*ek < 2e-7, "component {k}: {ek}");
        }
    }

    #[test]
    fn placement_fit_reproduces_json() {
        let (p, r) = fit();
        println!(
            "fit: dihedral {:.9} htail {:.9} fin {:.9} ballast {:.9} resid {r:?}",
            p.dihedral_deg, p.htail_x, p.fin_x, p.ballast_aft_x
        );
        assert!(r.iter().all(|x| x.abs() < 2e-7));
        // The x positions round to the printed 4 (3) decimals; the dihedral is 10.255, not 10.25.
        assert!((p.htail_x - PRINTED.htail_x).abs() <= 5e-5);
        assert!((p.fin_x - PRINTED.fin_x).abs() <= 5e-5);
        assert!((p.ballast_aft_x - PRINTED.ballast_aft_x).abs() <= 5e-4);
        assert!((p.dihedral_deg - 10.255).abs() < 1e-3);
        assert!((p.dihedral_deg - FITTED.dihedral_deg).abs() < 1e-6);
    }

    #[test]
    fn cg_matches_design_md() {
        // design.md §3: CG (-0.0569, 0, -0.1387) ft, 4 decimals.
        let full = baseline(&FITTED).total.cg;
        println!("cg fitted {:.6} {:.6} {:.6}", full.x, full.y, full.z);
        assert!((full.x + 0.0569).abs() <= 5e-5);
        assert!(full.y.abs() < 1e-15);
        assert!((full.z + 0.1387).abs() <= 5e-5);
        // With the printed (rounded) dihedral 10.25 deg the CG z is -0.138637: 6.3e-5 from the
        // printed -0.1387, just outside half a unit; allow one unit of the last digit there.
        let printed = baseline(&PRINTED).total.cg;
        println!(
            "cg printed {:.6} {:.6} {:.6}",
            printed.x, printed.y, printed.z
        );
        assert!((printed.x + 0.0569).abs() <= 5e-5);
        assert!((printed.z + 0.1387).abs() <= 1e-4);
    }
}
