//! Design geometry shared by the mass-property and lifting-line modules.
//!
//! Body axes: x forward, y right (starboard), z down; lengths in ft, angles in rad.
//! The main wing's root quarter chord is the origin.

/// The two airfoils the rules allow, with the handout's linear section data (Section I.D.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Airfoil {
    Naca2412,
    Naca0012,
}

/// Linear section properties of an airfoil (handout table I.D.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirfoilData {
    /// Zero-lift angle of attack alpha_L0 [rad].
    pub alpha_l0: f64,
    /// Section lift slope CL_alpha [1/rad]: CL = CL_alpha (alpha - alpha_L0).
    pub cl_alpha: f64,
    /// Section quarter-chord moment at zero lift, Cm_L0.
    pub cm_l0: f64,
    /// Section moment slope Cm_alpha [1/rad]: Cm = Cm_L0 + Cm_alpha (alpha - alpha_L0).
    pub cm_alpha: f64,
    /// Section drag polar CD = CD0 + CD1 CL + CD2 CL^2.
    pub cd0: f64,
    pub cd1: f64,
    pub cd2: f64,
    /// Section maximum lift coefficient.
    pub cl_max: f64,
    /// Maximum thickness ratio t/c (0.12 for both NACA xx12 sections).
    pub thickness: f64,
}

impl Airfoil {
    pub fn data(self) -> AirfoilData {
        match self {
            Airfoil::Naca0012 => AirfoilData {
                alpha_l0: 0.0,
                cl_alpha: 6.118,
                cm_l0: 0.0,
                cm_alpha: 0.0,
                cd0: 0.0058,
                cd1: 0.0,
                cd2: 0.0059,
                cl_max: 1.2,
                thickness: 0.12,
            },
            Airfoil::Naca2412 => AirfoilData {
                alpha_l0: -0.0455,
                cl_alpha: 5.736,
                cm_l0: -0.0388,
                cm_alpha: -0.08,
                cd0: 0.0064,
                cd1: -0.0021,
                cd2: 0.0062,
                cl_max: 1.4,
                thickness: 0.12,
            },
        }
    }
}

/// Which sides a surface has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// A right half (+y side) and its mirror image in the x-z plane.
    Both,
    /// The right half only. With 90 deg dihedral it points straight up (-z): a fin.
    Right,
}

/// One hot-wire section: constant sweep and dihedral, linear chord and twist.
///
/// Sections of a surface are joined tip to root, starting at the surface's root quarter chord.
/// For the right half, the quarter-chord line runs from r_root to
/// r_tip = r_root + span (-tan(sweep), cos(dihedral), -sin(dihedral)):
/// `span` is the length of the quarter-chord line projected onto the y-z plane, sweep moves
/// the tip aft, positive dihedral raises the tip. Airfoil sections are streamwise: each section
/// lies in the plane spanned by the body x axis and the section's normal
/// n0 = (0, -sin(dihedral), -cos(dihedral)) (the "up" direction of the section, -z for a flat wing,
/// -y for a fin with 90 deg dihedral). The chord line at zero twist points along -x from the
/// leading edge to the trailing edge; the quarter chord is on the quarter-chord line.
/// Twist (plus the surface's mounting angle) rotates the section about the spanwise axis
/// s = (0, cos(dihedral), -sin(dihedral)) through its quarter chord, positive leading edge
/// toward n0 (more angle of attack). Planform (foam) area of the half: span (c_root + c_tip)/2.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// [ft], see above.
    pub span: f64,
    /// [ft]
    pub root_chord: f64,
    /// [ft]
    pub tip_chord: f64,
    /// Quarter-chord sweep [rad].
    pub sweep: f64,
    /// [rad]
    pub dihedral: f64,
    /// Geometric twist at the section's root and tip [rad], linear in between.
    pub root_twist: f64,
    pub tip_twist: f64,
    pub airfoil: Airfoil,
}

/// A lifting surface (main wing, horizontal tail, fin).
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    pub name: String,
    pub side: Side,
    /// Root quarter chord in body axes [ft].
    pub root_quarter_chord: [f64; 3],
    /// Mounting angle [rad], added to every section's twist.
    pub mounting_angle: f64,
    /// Sections from root to tip (at least one).
    pub sections: Vec<Section>,
    /// True for the main wing (the reference area, span and chord come from it).
    pub is_main: bool,
}
