//! Mass, center of gravity and inertia of a glider built from constant-density parts.
//!
//! Method: Moulton and Hunsaker, "Simplified Mass and Inertial Estimates for Aircraft with
//! Components of Constant Density", AIAA 2023-2432, and "Analytic Solutions for Volume, Mass,
//! Center of Gravity, and Inertia of Wing Segments and Rotors of Constant Density",
//! Aerospace 11(6):492, 2024 (the method MachUp 6 uses for the course JSON files).
//!
//! * Lifting surfaces: solid foam segments with the NACA 4-digit thickness distribution,
//!   linear chord, constant sweep and dihedral ([`wing_segment`]). Camber, twist and the
//!   mounting angle are ignored for mass, as in the papers.
//! * Fuselage tube and ballast washer: hollow circular cylinders on the body x axis
//!   ([`hollow_cylinder_x`]).
//! * Assembly: parallel-axis theorem to the total CG ([`PartMass::combine`],
//!   [`aircraft_mass_properties`]).
//!
//! Units: slug, ft, rad; inertias in slug ft^2. Body axes: x forward, y right, z down
//! (see [`super::geometry`]).
//!
//! # Product-of-inertia convention
//! The products are the plain integrals `Ixy = ∫ x y dm`, `Ixz = ∫ x z dm`, `Iyz = ∫ y z dm`
//! (coordinates relative to the CG, body axes), and the inertia tensor is
//! ```text
//!     [  Ixx  -Ixy  -Ixz ]
//! I = [ -Ixy   Iyy  -Iyz ]      (angular momentum h = I ω)
//!     [ -Ixz  -Iyz   Izz ]
//! ```
//! This is the convention of the course JSON (Phillips, *Mechanics of Flight*): the baseline's
//! `"Ixz[slug-ft^2]": 0.00227187` is `∫ x z dm > 0` (the fin sits aft of and above the CG,
//! the ballast forward of and below it: both give x z > 0). MMoIpy prints the off-diagonal
//! tensor element `-∫ x z dm`, hence its `-0.00227`. [`PartMass::ixz`] returns the
//! course value; [`PartMass::inertia`] holds the tensor with the minus signs.

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use super::geometry::{Section, Side, Surface};

/// Standard gravity used by the course \[ft/s^2\] (handout: W = m g), the model's one value.
pub use crate::model::G_STANDARD;
/// EPS foam (and glue) density \[slug/ft^3\] (handout).
pub const FOAM_DENSITY: f64 = 0.025;
/// Carbon-fiber tube density \[slug/ft^3\] (handout).
pub const CARBON_DENSITY: f64 = 0.75;
/// Tungsten density \[slug/ft^3\] (handout).
pub const TUNGSTEN_DENSITY: f64 = 37.3;
/// Tube outer diameter, 3/4 in \[ft\].
pub const TUBE_OUTER_DIAMETER: f64 = 0.75 / 12.0;
/// Tube inner diameter, 9/16 in \[ft\].
pub const TUBE_INNER_DIAMETER: f64 = 0.5625 / 12.0;
/// Ballast washer inner diameter, 3/4 in \[ft\] (it sits on the tube).
pub const BALLAST_INNER_DIAMETER: f64 = 0.75 / 12.0;
/// NACA 4-digit thickness coefficients, open trailing edge:
/// t(ξ)/(τ c) = a0 √ξ + a1 ξ + a2 ξ² + a3 ξ³ + a4 ξ⁴ (full thickness, ξ = distance from the
/// leading edge / chord).
pub const NACA4_OPEN_TE: [f64; 5] = [2.969, -1.260, -3.516, 2.843, -1.015];

/// Exponents of ξ in the NACA 4-digit thickness polynomial.
const NACA4_EXPONENTS: [f64; 5] = [0.5, 1.0, 2.0, 3.0, 4.0];

/// Degenerate or invalid input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MassError {
    /// A quantity that must be strictly positive is not.
    #[error("{what} must be positive (got {value})")]
    NonPositive { what: &'static str, value: f64 },
    /// A quantity is NaN or infinite.
    #[error("{what} is not finite (got {value})")]
    NonFinite { what: &'static str, value: f64 },
    /// A hollow cylinder's inner radius is not below its outer radius.
    #[error("inner radius {inner} ft must be smaller than outer radius {outer} ft")]
    InnerNotBelowOuter { inner: f64, outer: f64 },
    /// Sweep at or beyond ±90 deg.
    #[error("sweep {value} rad must lie strictly between -pi/2 and pi/2")]
    SweepOutOfRange { value: f64 },
    /// A surface without sections.
    #[error("surface '{name}' has no sections")]
    NoSections { name: String },
    /// Nothing to combine.
    #[error("cannot combine an empty set of parts")]
    NoParts,
}

fn finite(what: &'static str, value: f64) -> Result<f64, MassError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MassError::NonFinite { what, value })
    }
}

fn positive(what: &'static str, value: f64) -> Result<f64, MassError> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(MassError::NonPositive { what, value })
    }
}

fn finite_vec(what: &'static str, v: &Vector3<f64>) -> Result<(), MassError> {
    for &c in v.iter() {
        finite(what, c)?;
    }
    Ok(())
}

/// Weight \[lbf\] of a mass \[slug\] in gravity `g` \[ft/s^2\]: W = m g.
pub fn weight(mass: f64, g: f64) -> f64 {
    mass * g
}

/// Mass \[slug\], CG \[ft, body axes\] and inertia tensor about the CG \[slug ft^2\].
///
/// `inertia` = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]] with
/// Ixx = ∫(y²+z²) dm, Ixy = ∫ x y dm, ... relative to the CG (course convention, see the
/// module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartMass {
    /// \[slug\]
    pub mass: f64,
    /// \[ft\], body axes.
    pub cg: Vector3<f64>,
    /// About the CG, body axes \[slug ft^2\].
    pub inertia: Matrix3<f64>,
}

impl PartMass {
    /// Builds the tensor from moments and course-convention products \[slug ft^2\].
    pub fn from_moments(
        mass: f64,
        cg: Vector3<f64>,
        [ixx, iyy, izz]: [f64; 3],
        [ixy, ixz, iyz]: [f64; 3],
    ) -> Self {
        let inertia = Matrix3::new(ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz);
        Self { mass, cg, inertia }
    }

    /// Ixx = ∫(y² + z²) dm about the CG \[slug ft^2\].
    pub fn ixx(&self) -> f64 {
        self.inertia[(0, 0)]
    }
    /// Iyy = ∫(x² + z²) dm about the CG \[slug ft^2\].
    pub fn iyy(&self) -> f64 {
        self.inertia[(1, 1)]
    }
    /// Izz = ∫(x² + y²) dm about the CG \[slug ft^2\].
    pub fn izz(&self) -> f64 {
        self.inertia[(2, 2)]
    }
    /// Ixy = ∫ x y dm about the CG (course sign) \[slug ft^2\].
    pub fn ixy(&self) -> f64 {
        -self.inertia[(0, 1)]
    }
    /// Ixz = ∫ x z dm about the CG (course sign; baseline +0.00227) \[slug ft^2\].
    pub fn ixz(&self) -> f64 {
        -self.inertia[(0, 2)]
    }
    /// Iyz = ∫ y z dm about the CG (course sign) \[slug ft^2\].
    pub fn iyz(&self) -> f64 {
        -self.inertia[(1, 2)]
    }

    /// Weight \[lbf\] in gravity `g` \[ft/s^2\]: W = m g.
    pub fn weight(&self, g: f64) -> f64 {
        weight(self.mass, g)
    }

    /// Inertia tensor about an arbitrary point `p` \[slug ft^2\], parallel-axis theorem:
    /// I_p = I_cg + m (|d|² E − d dᵀ), d = cg − p.
    pub fn inertia_about(&self, p: &Vector3<f64>) -> Matrix3<f64> {
        let d = self.cg - p;
        self.inertia + self.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
    }

    /// The mirror image in the x-z plane (y → −y): cg_y and the products Ixy, Iyz change sign.
    pub fn mirrored_y(&self) -> Self {
        let m = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        Self {
            mass: self.mass,
            cg: m * self.cg,
            inertia: m * self.inertia * m,
        }
    }

    /// Sum of parts: m = Σ mᵢ, cg = Σ mᵢ cgᵢ / m, I = Σ [Iᵢ + mᵢ (|dᵢ|² E − dᵢ dᵢᵀ)],
    /// dᵢ = cgᵢ − cg (parallel-axis theorem).
    pub fn combine<'a, I>(parts: I) -> Result<Self, MassError>
    where
        I: IntoIterator<Item = &'a PartMass>,
        I::IntoIter: Clone,
    {
        let parts = parts.into_iter();
        let mut mass = 0.0;
        let mut first = Vector3::zeros();
        let mut any = false;
        for p in parts.clone() {
            mass += p.mass;
            first += p.mass * p.cg;
            any = true;
        }
        if !any {
            return Err(MassError::NoParts);
        }
        positive("total mass", mass)?;
        let cg = first / mass;
        let inertia = parts.fold(Matrix3::zeros(), |acc, p| acc + p.inertia_about(&cg));
        Ok(Self { mass, cg, inertia })
    }
}

/// Integrals of the thickness distribution T(ξ) = Σ aₖ ξ^pₖ (full thickness / (τ c), ξ from
/// the leading edge, p = ½, 1, 2, 3, 4) that the wing-segment solution needs:
///
/// * u0 = ∫₀¹ T dξ (section area = τ c² u0),
/// * u1 = 4 ∫₀¹ (ξ − ¼) T dξ (centroid ξ̄ = ¼ + u1/(4 u0)),
/// * u2 = (48/7) ∫₀¹ (ξ − ¼)² T dξ (chordwise second moment about the quarter chord),
/// * u3 = ∫₀¹ T³ dξ (thickness-wise second moment: ∫ z² dA = τ³ c⁴ u3 / 12).
///
/// For the open-trailing-edge NACA 4-digit family: 0.68508, 0.46705, 0.39579, 0.47289.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThicknessIntegrals {
    pub u0: f64,
    pub u1: f64,
    pub u2: f64,
    pub u3: f64,
}

impl ThicknessIntegrals {
    /// Exact integrals for coefficients `a` of the NACA 4-digit form: with
    /// Mₙ = ∫ ξⁿ T dξ = Σₖ aₖ / (pₖ + n + 1): u0 = M0, u1 = 4 (M1 − M0/4),
    /// u2 = (48/7)(M2 − M1/2 + M0/16), u3 = Σᵢⱼₖ aᵢ aⱼ aₖ / (pᵢ + pⱼ + pₖ + 1).
    pub fn naca4(a: [f64; 5]) -> Self {
        let moment = |n: f64| -> f64 {
            a.iter()
                .zip(NACA4_EXPONENTS)
                .map(|(ak, pk)| ak / (pk + n + 1.0))
                .sum()
        };
        let (m0, m1, m2) = (moment(0.0), moment(1.0), moment(2.0));
        let mut u3 = 0.0;
        for (ai, pi) in a.iter().zip(NACA4_EXPONENTS) {
            for (aj, pj) in a.iter().zip(NACA4_EXPONENTS) {
                for (ak, pk) in a.iter().zip(NACA4_EXPONENTS) {
                    u3 += ai * aj * ak / (pi + pj + pk + 1.0);
                }
            }
        }
        Self {
            u0: m0,
            u1: 4.0 * (m1 - 0.25 * m0),
            u2: 48.0 / 7.0 * (m2 - 0.5 * m1 + m0 / 16.0),
            u3,
        }
    }

    /// [`Self::naca4`] with [`NACA4_OPEN_TE`].
    pub fn naca4_open_te() -> Self {
        Self::naca4(NACA4_OPEN_TE)
    }
}

/// Densities and stock sizes; [`Default`] gives the handout's values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Materials {
    /// Foam (lifting surfaces) \[slug/ft^3\].
    pub foam_density: f64,
    /// Thickness coefficients of the lifting surfaces' airfoils ([`NACA4_OPEN_TE`]).
    pub thickness_coefficients: [f64; 5],
    /// Tube \[slug/ft^3\].
    pub tube_density: f64,
    /// \[ft\]
    pub tube_outer_diameter: f64,
    /// \[ft\]
    pub tube_inner_diameter: f64,
    /// Ballast \[slug/ft^3\].
    pub ballast_density: f64,
    /// \[ft\]
    pub ballast_inner_diameter: f64,
}

impl Default for Materials {
    fn default() -> Self {
        Self {
            foam_density: FOAM_DENSITY,
            thickness_coefficients: NACA4_OPEN_TE,
            tube_density: CARBON_DENSITY,
            tube_outer_diameter: TUBE_OUTER_DIAMETER,
            tube_inner_diameter: TUBE_INNER_DIAMETER,
            ballast_density: TUNGSTEN_DENSITY,
            ballast_inner_diameter: BALLAST_INNER_DIAMETER,
        }
    }
}

/// Fuselage tube on the body x axis (y = z = 0), from `aft_end_x` to `aft_end_x + length`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tube {
    /// \[ft\] (at most 6 ft by the rules; not enforced here).
    pub length: f64,
    /// x of the aft end \[ft\].
    pub aft_end_x: f64,
}

/// Ballast washer on the tube axis (y = z = 0), from `aft_face_x` to `aft_face_x + thickness`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ballast {
    /// \[ft\]
    pub outer_diameter: f64,
    /// Axial length \[ft\].
    pub thickness: f64,
    /// x of the aft face \[ft\].
    pub aft_face_x: f64,
}

impl Ballast {
    /// The rules' placement check: the washer does not extend past either end of the tube.
    pub fn within(&self, tube: &Tube) -> bool {
        self.aft_face_x >= tube.aft_end_x
            && self.aft_face_x + self.thickness <= tube.aft_end_x + tube.length
    }
}

/// Which half of a surface a segment belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    /// +y side, as described by [`Section`].
    Right,
    /// Mirror image of the right half in the x-z plane (y → −y). The root quarter chord passed
    /// to [`wing_segment`] is then the left piece's own root (y ≤ 0 for a left wing); the
    /// spanwise direction is (−tan Λ, −cos Γ, −sin Γ).
    Left,
}

/// Rotation from a segment's local axes to body axes for dihedral Γ (about x):
/// local x' = x, local y' = spanwise s = (0, cos Γ, −sin Γ), local z' = −n0 = (0, sin Γ, cos Γ).
fn dihedral_rotation(dihedral: f64) -> Matrix3<f64> {
    let (s, c) = dihedral.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Tip quarter chord of a section \[ft\]: r_tip = r_root + b (−tan Λ, ±cos Γ, −sin Γ)
/// (− on y for [`Half::Left`]).
pub fn section_tip_quarter_chord(
    section: &Section,
    root_quarter_chord: Vector3<f64>,
    half: Half,
) -> Vector3<f64> {
    let sign = match half {
        Half::Right => 1.0,
        Half::Left => -1.0,
    };
    root_quarter_chord
        + section.span
            * Vector3::new(
                -section.sweep.tan(),
                sign * section.dihedral.cos(),
                -section.dihedral.sin(),
            )
}

/// ∫₀ᵇ yᵏ c(y)ⁿ dy for c linear from `cr` (y = 0) to `ct` (y = b), exactly (Bernstein form):
/// b^(k+1) Σⱼ C(n,j) crⁿ⁻ʲ ctʲ (k+j)! (n−j)! / (n+k+1)!.
fn chord_moment(b: f64, cr: f64, ct: f64, k: u32, n: u32) -> f64 {
    let fact = |m: u32| -> f64 { (1..=m).map(f64::from).product() };
    let sum: f64 = (0..=n)
        .map(|j| {
            let binom = fact(n) / (fact(j) * fact(n - j));
            binom * cr.powi((n - j) as i32) * ct.powi(j as i32) * fact(k + j) * fact(n - j)
                / fact(n + k + 1)
        })
        .sum();
    b.powi(k as i32 + 1) * sum
}

/// Mass properties of one section of one half of a lifting surface (solid, density ρ).
///
/// Local axes at the root quarter chord: x' = x (forward), y' spanwise in [0, b], z' normal
/// to the section plane (down for Γ = 0). At y' the chord is c = c_r + (c_t − c_r) y'/b, the
/// quarter chord at x' = −y' tan Λ, a point of the section at chord fraction ξ has
/// x' = −y' tan Λ + c (¼ − ξ) and |z'| ≤ τ c T(ξ)/2, τ the airfoil's thickness ratio
/// (camber and twist ignored). With Jₖₙ = ∫₀ᵇ y'ᵏ cⁿ dy' and the u's of [`ThicknessIntegrals`]:
///
/// * m = ρ τ u0 J02
/// * ∫x' dm = −ρ τ (u0 tan Λ J12 + u1 J03 / 4), ∫y' dm = ρ τ u0 J12, ∫z' dm = 0
/// * ∫x'² dm = ρ τ (u0 tan²Λ J22 + (u1/2) tan Λ J13 + (7 u2/48) J04)
/// * ∫y'² dm = ρ τ u0 J22, ∫z'² dm = ρ τ³ u3 J04 / 12
/// * ∫x'y' dm = −ρ τ (u0 tan Λ J22 + u1 J13 / 4), ∫x'z' dm = ∫y'z' dm = 0
///
/// For a rectangle these reduce to the papers' m = ρ b τ c² u0, x̄ = −c u1/(4 u0), ȳ = b/2,
/// Ixx = m (b²/3 + τ²c² u3/(12 u0)), Iyy = m c² (7 u2/(48 u0) + τ² u3/(12 u0)),
/// Izz = m (b²/3 + 7 c² u2/(48 u0)) about the root quarter chord (Moulton & Hunsaker 2024;
/// their κ polynomials are the expanded Jₖₙ). The tensor is shifted to the segment CG,
/// rotated to body axes by the dihedral (I = R I' Rᵀ, cg = r_root + R cg') and, for
/// [`Half::Left`], mirrored (y → −y).
///
/// Errors: non-positive span, chords, density or thickness; |Λ| ≥ π/2; non-finite input.
pub fn wing_segment(
    section: &Section,
    density: f64,
    u: &ThicknessIntegrals,
    root_quarter_chord: Vector3<f64>,
    half: Half,
) -> Result<PartMass, MassError> {
    let b = positive("section span", section.span)?;
    let cr = positive("root chord", section.root_chord)?;
    let ct = positive("tip chord", section.tip_chord)?;
    let rho = positive("foam density", density)?;
    let tau = positive("thickness ratio", section.airfoil.data().thickness)?;
    let sweep = finite("sweep", section.sweep)?;
    if sweep.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(MassError::SweepOutOfRange { value: sweep });
    }
    let dihedral = finite("dihedral", section.dihedral)?;
    finite_vec("root quarter chord", &root_quarter_chord)?;
    for (what, v) in [("u0", u.u0), ("u1", u.u1), ("u2", u.u2), ("u3", u.u3)] {
        finite(what, v)?;
    }
    positive("u0", u.u0)?;

    let j = |k, n| chord_moment(b, cr, ct, k, n);
    let tl = sweep.tan();
    let k = rho * tau;

    let mass = k * u.u0 * j(0, 2);
    let sx = -k * (u.u0 * tl * j(1, 2) + 0.25 * u.u1 * j(0, 3));
    let sy = k * u.u0 * j(1, 2);
    let pxx =
        k * (u.u0 * tl * tl * j(2, 2) + 0.5 * u.u1 * tl * j(1, 3) + 7.0 / 48.0 * u.u2 * j(0, 4));
    let pyy = k * u.u0 * j(2, 2);
    let pzz = k * tau * tau * u.u3 * j(0, 4) / 12.0;
    let pxy = -k * (u.u0 * tl * j(2, 2) + 0.25 * u.u1 * j(1, 3));

    // About the root quarter chord, local axes.
    let about_root = PartMass::from_moments(
        mass,
        Vector3::new(sx / mass, sy / mass, 0.0),
        [pyy + pzz, pxx + pzz, pxx + pyy],
        [pxy, 0.0, 0.0],
    );
    // Shift to the segment's own CG: I_cg = I_root − m (|c|² E − c cᵀ).
    let c = about_root.cg;
    let i_cg_local =
        about_root.inertia - mass * (Matrix3::identity() * c.norm_squared() - c * c.transpose());

    let r = dihedral_rotation(dihedral);
    let right = PartMass {
        mass,
        cg: root_quarter_chord_right(root_quarter_chord, half) + r * c,
        inertia: r * i_cg_local * r.transpose(),
    };
    Ok(match half {
        Half::Right => right,
        Half::Left => right.mirrored_y(),
    })
}

/// The left half is built as the mirror image of a right half rooted at the mirrored point.
fn root_quarter_chord_right(root: Vector3<f64>, half: Half) -> Vector3<f64> {
    match half {
        Half::Right => root,
        Half::Left => Vector3::new(root.x, -root.y, root.z),
    }
}

/// Hollow circular cylinder of density ρ on the body x axis (y = z = 0), from `aft_end_x` to
/// `aft_end_x + length` (a washer is a short one).
///
/// m = ρ π (r_o² − r_i²) L, cg = (aft_end_x + L/2, 0, 0),
/// Ixx = m (r_o² + r_i²)/2, Iyy = Izz = m ((r_o² + r_i²)/4 + L²/12), no products.
///
/// Errors: non-positive density, radii or length; r_i ≥ r_o; non-finite input.
/// `inner_radius` may be 0 (solid cylinder).
pub fn hollow_cylinder_x(
    density: f64,
    outer_radius: f64,
    inner_radius: f64,
    length: f64,
    aft_end_x: f64,
) -> Result<PartMass, MassError> {
    let rho = positive("cylinder density", density)?;
    let ro = positive("outer radius", outer_radius)?;
    let ri = finite("inner radius", inner_radius)?;
    if ri < 0.0 {
        return Err(MassError::NonPositive {
            what: "inner radius (>= 0)",
            value: ri,
        });
    }
    if ri >= ro {
        return Err(MassError::InnerNotBelowOuter {
            inner: ri,
            outer: ro,
        });
    }
    let l = positive("cylinder length", length)?;
    let x0 = finite("cylinder aft end x", aft_end_x)?;
    let mass = rho * std::f64::consts::PI * (ro * ro - ri * ri) * l;
    let r2 = ro * ro + ri * ri;
    let ixx = 0.5 * mass * r2;
    let iyy = mass * (0.25 * r2 + l * l / 12.0);
    Ok(PartMass::from_moments(
        mass,
        Vector3::new(x0 + 0.5 * l, 0.0, 0.0),
        [ixx, iyy, iyy],
        [0.0; 3],
    ))
}

/// The fuselage tube: [`hollow_cylinder_x`] with the materials' tube density and diameters.
pub fn tube_mass_properties(tube: &Tube, materials: &Materials) -> Result<PartMass, MassError> {
    hollow_cylinder_x(
        materials.tube_density,
        0.5 * materials.tube_outer_diameter,
        0.5 * materials.tube_inner_diameter,
        tube.length,
        tube.aft_end_x,
    )
}

/// The ballast washer: [`hollow_cylinder_x`] with the ballast density and inner diameter.
pub fn ballast_mass_properties(
    ballast: &Ballast,
    materials: &Materials,
) -> Result<PartMass, MassError> {
    hollow_cylinder_x(
        materials.ballast_density,
        0.5 * ballast.outer_diameter,
        0.5 * materials.ballast_inner_diameter,
        ballast.thickness,
        ballast.aft_face_x,
    )
}

/// All segments of a surface: its sections chained tip to root from the root quarter chord
/// (each section's root at the previous tip, [`section_tip_quarter_chord`]); for [`Side::Both`]
/// each right segment plus its mirror image. Returns one entry per segment (right first).
pub fn surface_segments(
    surface: &Surface,
    density: f64,
    u: &ThicknessIntegrals,
) -> Result<Vec<PartMass>, MassError> {
    if surface.sections.is_empty() {
        return Err(MassError::NoSections {
            name: surface.name.clone(),
        });
    }
    let mut root = Vector3::from(surface.root_quarter_chord);
    let mut out = Vec::with_capacity(2 * surface.sections.len());
    for section in &surface.sections {
        let right = wing_segment(section, density, u, root, Half::Right)?;
        out.push(right);
        if surface.side == Side::Both {
            // Mirror of this segment: the same solid reflected in the x-z plane.
            out.push(right.mirrored_y());
        }
        root = section_tip_quarter_chord(section, root, Half::Right);
    }
    Ok(out)
}

/// One surface as a single part: [`PartMass::combine`] of [`surface_segments`].
pub fn surface_mass_properties(
    surface: &Surface,
    density: f64,
    u: &ThicknessIntegrals,
) -> Result<PartMass, MassError> {
    PartMass::combine(&surface_segments(surface, density, u)?)
}

/// A named part of the assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Surface name, "tube" or "ballast".
    pub name: String,
    /// About the part's own CG.
    pub props: PartMass,
}

/// Per-part and total mass properties.
#[derive(Debug, Clone, PartialEq)]
pub struct AircraftMass {
    /// Each surface (in input order), then the tube, then the ballast.
    pub parts: Vec<Part>,
    /// Whole aircraft about its CG.
    pub total: PartMass,
}

/// Mass properties of the glider: each surface ([`surface_mass_properties`] with the foam
/// density and the materials' thickness coefficients), the tube and the ballast, combined by
/// the parallel-axis theorem about the total CG.
pub fn aircraft_mass_properties(
    surfaces: &[Surface],
    tube: &Tube,
    ballast: &Ballast,
    materials: &Materials,
) -> Result<AircraftMass, MassError> {
    let u = ThicknessIntegrals::naca4(materials.thickness_coefficients);
    let mut parts = Vec::with_capacity(surfaces.len() + 2);
    for s in surfaces {
        parts.push(Part {
            name: s.name.clone(),
            props: surface_mass_properties(s, materials.foam_density, &u)?,
        });
    }
    parts.push(Part {
        name: "tube".into(),
        props: tube_mass_properties(tube, materials)?,
    });
    parts.push(Part {
        name: "ballast".into(),
        props: ballast_mass_properties(ballast, materials)?,
    });
    let total = PartMass::combine(parts.iter().map(|p| &p.props))?;
    Ok(AircraftMass { parts, total })
}
