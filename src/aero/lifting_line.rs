//! General numerical lifting line for swept and cranked wings (Phillips & Snyder, "Modern
//! Adaptation of Prandtl's Classic Lifting-Line Theory", J. Aircraft 37(4), 2000; with the
//! corrections of Reid & Hunsaker, "A General Approach to Lifting-Line Theory, Applied to Wings
//! with Sweep", and Goates & Hunsaker, "Practical Implementation of a General Numerical
//! Lifting-Line Method": the method MachUpX 2.7 implements).
//!
//! Body axes x forward, y right, z down; ft, s, slug, lbf, rad (see [`super::geometry`]).
//!
//! Model summary (defaults; each is an option):
//! - Nodes: cosine clustering per section, a node at every section break
//!   ([`super::discretize`]).
//! - Horseshoes with jointed trailing legs: from each node a joint segment runs 0.15 local
//!   chords aft along the swept section's chord, then the semi-infinite leg follows the local
//!   freestream at the joint, rotation included ([`WakeModel::Freestream`]): legs follow the
//!   sideslip as in MachUpX.
//! - Blended effective lifting line: each control point sees its own surface's nodes blended
//!   toward a straight line through itself near kinks (swept root, cranks).
//! - Swept sections ([`SectionModel::Swept`]): section vectors perpendicular to the
//!   quarter-chord line, the in-plane velocity `V_p = V - (V.s) s` in the section lift, and the
//!   thin-airfoil sweep correction of the zero-lift angle, `CL = CL_alpha (alpha - alpha_L0 /
//!   cos Lambda)`.
//! - The exact Biot-Savart kernel within a surface; between surfaces Vatistas' core of order 2
//!   and 0.08 mean chord of the shedding surface (see [`LiftingLineOptions::core_fraction`]).
//! - The near wake between surfaces ([`super::near_wake`]): a control point within about one
//!   element of another surface's trailing legs sees each node's leg spread into a sheet of 8
//!   sub-legs between the control points either side of it (a tail in the wing's wake plane
//!   otherwise sees the legs one by one, and its terms change with the grid).
//! - At each control point the nonlinear equation
//!   `|V_i x dl_i| Gamma_i = 1/2 |V_p,i|^2 dA_i CL_i(alpha_i)` is solved by Newton's method with
//!   the analytic Jacobian, starting from the linearized solution.

use super::discretize::{
    discretize_surface, effective_chains, section_counts, span_order, swept_axial, Chain,
    ElementGeometry,
};
use super::geometry::{AirfoilData, Side, Surface};
use super::near_wake::{near_wake, near_weight, Fan, NearWeight};
use nalgebra::{DMatrix, DVector, Vector3};
use rayon::prelude::*;
use std::borrow::Cow;
use std::f64::consts::PI;

type V3 = Vector3<f64>;

/// Errors of the lifting-line model.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum LiftingLineError {
    /// Geometry that cannot be discretized (zero chord or span, non-finite values, ...).
    #[error("degenerate geometry: {0}")]
    Geometry(String),
    /// A flight condition or option that is out of range or not finite.
    #[error("invalid input: {0}")]
    Input(String),
    /// The linear system or a Newton Jacobian is singular.
    #[error("singular system: {0}")]
    Singular(String),
    /// Newton's method did not reach the tolerance.
    #[error(
        "Newton did not converge: relative residual {residual:e} after {iterations} iterations"
    )]
    NotConverged { iterations: usize, residual: f64 },
}

/// Direction of the semi-infinite trailing legs (they start at the joints, see
/// [`super::discretize`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WakeModel {
    /// Along the local freestream at the leg's joint, `V_inf - omega x (J - r_ref)` (rotation
    /// included when [`LiftingLineOptions::wake_rotation`]): MachUpX's default. The influence
    /// matrix depends on alpha, beta and the rates; it is cached.
    #[default]
    Freestream,
    /// The freestream with its body-z component removed (legs in the body x-y plane): MachUpX's
    /// `constrain_vortex_sheet`. Legs follow the sideslip but not the angle of attack.
    BodyPlane,
    /// Along the freestream projected on the plane perpendicular to the local spanwise axis
    /// `s0 = (0, cos(dihedral), -sin(dihedral))` of the streamwise section (the symmetry-plane
    /// axis y at a two-sided surface's root): the legs stay perpendicular to the bound vortex
    /// and do not follow the sideslip on a flat surface (glidersim before the general method).
    Constrained,
    /// Along body -x: one influence matrix serves every flight condition.
    BodyX,
}

/// Section aerodynamics of a swept element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SectionModel {
    /// Airfoil sections perpendicular to the quarter-chord line (MachUpX `use_swept_sections`
    /// with `use_in_plane`): chord `u_a = normalize(a - (a.s) s)`, normal `u_n = u_a x s`,
    /// section lift on the in-plane velocity `|V - (V.s) s|^2`, `CL = CL_alpha (alpha -
    /// alpha_L0 / cos Lambda)`; section drag `CD(CL_alpha (alpha - alpha_L0))` on the whole
    /// velocity; section moment `Cm(alpha)` on the in-plane dynamic pressure.
    #[default]
    Swept,
    /// Streamwise sections on the whole velocity (no sweep correction).
    Streamwise,
}

/// Shape of the vortex core between surfaces ([`LiftingLineOptions::core_kernel`]): the
/// kernel's `h^2` (distance from the filament's line squared) becomes `K(h^2)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CoreKernel {
    /// Vatistas' core of order 2, `K = sqrt(h^4 + delta^4)` (Vatistas, Kozel & Mih, "A
    /// simpler model for concentrated vortices", Exp. Fluids 11, 1991: swirl
    /// `h / (2 pi sqrt(h^4 + delta^4))` of a unit line vortex): linear in h inside the core,
    /// off the exact kernel by `(delta/h)^4 / 2` outside it.
    #[default]
    Vatistas,
    /// Scully's core, `K = h^2 + delta^2`: linear inside the core, off the exact kernel by
    /// `(delta/h)^2` outside it (the default before Vatistas', at 0.05 chord).
    Scully,
}

/// Ground plane for the image system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Height of the reference point above the ground [ft], > 0.
    pub height: f64,
    /// Ground normal in body axes pointing from the aircraft into the ground (+z for a level
    /// glider at zero pitch). Need not be normalized.
    pub normal: [f64; 3],
}

/// Reference quantities for the coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Reference area S [ft^2].
    pub area: f64,
    /// Reference span b [ft].
    pub span: f64,
    /// Reference chord c [ft] (course convention c = S/b).
    pub chord: f64,
}

impl Reference {
    /// The main wing's planform area `S = sum span (c_root + c_tip)/2` (both halves for
    /// `Side::Both`), span `b = 2 sum span` (`sum span` for a one-sided surface) and `c = S/b`.
    pub fn from_main_wing(surfaces: &[Surface]) -> Result<Self, LiftingLineError> {
        let main = surfaces
            .iter()
            .find(|s| s.is_main)
            .ok_or_else(|| LiftingLineError::Input("no surface has is_main".into()))?;
        let halves = if main.side == Side::Both { 2.0 } else { 1.0 };
        let area: f64 = halves
            * main
                .sections
                .iter()
                .map(|s| s.span * 0.5 * (s.root_chord + s.tip_chord))
                .sum::<f64>();
        let span: f64 = halves * main.sections.iter().map(|s| s.span).sum::<f64>();
        if !(area > 0.0 && span > 0.0 && area.is_finite() && span.is_finite()) {
            return Err(LiftingLineError::Geometry(
                "main wing has no positive area/span".into(),
            ));
        }
        Ok(Reference {
            area,
            span,
            chord: area / span,
        })
    }
}

/// Options of [`LiftingLine::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct LiftingLineOptions {
    /// Horseshoe vortices per half of the main wing (the other surfaces get their shares of it,
    /// [`LiftingLineOptions::tail_share`] and [`LiftingLineOptions::fin_share`]), shared among
    /// its sections in proportion to their span, each section of a multi-section surface
    /// getting at least half of them (see [`LiftingLineOptions::semispan_elements`] and the
    /// README's grid-convergence table for the default).
    pub elements_per_semispan: usize,
    /// Share of `elements_per_semispan` per half of a two-sided surface other than the main
    /// wing (a horizontal tail): rounded, at least 2. Default [`DEFAULT_TAIL_SHARE`].
    pub tail_share: f64,
    /// Share of `elements_per_semispan` on a one-sided surface (a fin): rounded, at least 2.
    /// Default [`DEFAULT_FIN_SHARE`].
    pub fin_share: f64,
    /// Per-surface override of the count of [`LiftingLineOptions::semispan_elements`], indexed
    /// like the surface slice (missing or `None` entries use the rule).
    pub surface_elements: Vec<Option<usize>>,
    /// Trailing-leg direction.
    pub wake: WakeModel,
    /// Whether the leg direction at a joint includes the rotation term `-omega x (J - r_ref)`
    /// (MachUpX's default; false reproduces its `match_machup_pro`).
    pub wake_rotation: bool,
    /// Swept or streamwise sections.
    pub section_model: SectionModel,
    /// Joint length as a fraction of the local chord (MachUpX `joint_length`, 0.15; 0 puts
    /// the legs at the quarter chord).
    pub joint_length: f64,
    /// Blending distance of the effective lifting line (MachUpX `blending_distance`, 1.0;
    /// 0 disables the blending).
    pub blending_distance: f64,
    /// Widest element of a swept section of the main wing, in mean chords of the section (its
    /// count is raised to fit; see `section_counts` in `discretize`; default 0.2, 0 keeps the
    /// span rule alone, as the optimizer's search does).
    pub swept_element_width: f64,
    /// Cross-surface vortex core radius as a fraction of the shedding surface's mean chord
    /// (`delta = core_fraction * S_half / span_half`), on the filaments of one surface seen
    /// from another surface's control points only, with the kernel `core_kernel`. Default
    /// [`DEFAULT_CORE_FRACTION`].
    pub core_fraction: f64,
    /// Shape of that core (default Vatistas' of order 2, `1/sqrt(h^4 + delta^4)` for the exact
    /// `1/h^2`).
    pub core_kernel: CoreKernel,
    /// Whether another surface's control points within a few element widths of a surface's
    /// trailing legs see them spread into a sheet ([`super::near_wake`]; default true). False
    /// is the discrete legs of MachUpX.
    pub near_wake_spread: bool,
    /// Whether the influence builds use the surfaces' mirror symmetry about y = 0 where they
    /// have it (default true: the left halves' columns mirrored from the right halves', the
    /// other condition of a sideslip pair from the cached one; the same matrices to rounding).
    /// False computes every column (checks and benchmarks).
    pub mirror_symmetry: bool,
    /// If set, every section uses these airfoil data instead of the handout table (idealized
    /// studies and tests, e.g. a 2 pi lift slope).
    pub airfoil_override: Option<AirfoilData>,
    /// Newton tolerance on the relative residual `max_i |R_i| / max_i (1/2 |V_inf,i|^2 dA_i)`.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// Number of influence matrices (per wake direction, rates and ground) kept.
    pub cache_size: usize,
}

/// Default elements per semispan of the main wing (see the README's grid-convergence table:
/// every course-file term within 0.5% of its value at 8x the count on eighteen geometries).
pub const DEFAULT_ELEMENTS: usize = 40;

/// Default [`LiftingLineOptions::swept_element_width`]: the widest element of a swept main-wing
/// section 0.2 of its mean chord (README, grid convergence: the shipped optimum's 10.8 ft inner
/// panel of 0.37 ft chord then gets 229 elements, and every term is within 0.08% of 8 times
/// the resolution).
pub const DEFAULT_SWEPT_ELEMENT_WIDTH: f64 = 0.2;

/// Default [`LiftingLineOptions::tail_share`]: a horizontal tail at 0.65 of the count (26 of
/// 40 a half) keeps every term within the grid study's tolerance; at 0.5 a tail in a swept
/// wing's wake plane left CD_L2qbar at 0.48% (README, grid convergence).
pub const DEFAULT_TAIL_SHARE: f64 = 0.65;

/// Default [`LiftingLineOptions::fin_share`]: a fin at 1.4 times the wing's count (56 at 40).
/// A fin whose root sits over the tail's chord behind its quarter chord, on a flat wing, had
/// its CS_Lpbar (0.0020, near-cancelling parts) 0.5-0.7% of the floor from 8x at the wing's
/// count, set by the fin's own count (0.41-0.49% at 1.2, 0.37-0.45% at 1.4; README, grid
/// convergence); the derivative set costs about 1.2x.
pub const DEFAULT_FIN_SHARE: f64 = 1.4;

/// Default [`LiftingLineOptions::core_fraction`]. Where a control point sits in another
/// surface's trailing legs (a fin root in the tail's and the wing's root legs, which cross it
/// in sideslip) the exact kernel makes the lateral terms jump with the grid (3-5%); a core
/// makes them converge. Vatistas' kernel of order 2 at 0.08 chord does that and, unlike
/// Scully's `1/(h^2 + delta^2)` (off the exact kernel by `(delta/h)^2` far from the leg, where
/// Vatistas' is off by `(delta/h)^4 / 2`), leaves every term of the diagnostic with the tail
/// out of the wake plane within 0.32% of MachUpX (Scully's at 0.05: Cm0 0.54%; README, "The
/// lifting line").
pub const DEFAULT_CORE_FRACTION: f64 = 0.08;

impl LiftingLineOptions {
    /// Elements per half of surface `index`: its `surface_elements` entry if set, else
    /// `elements_per_semispan` on the main wing, `round(fin_share * elements_per_semispan)` on
    /// a one-sided surface (a fin, whose root sits in the other surfaces' root legs), else (a
    /// horizontal tail) `round(tail_share * elements_per_semispan)`, at least 2. The sections
    /// then share them ([`section_counts`]).
    pub fn semispan_elements(&self, index: usize, surface: &Surface) -> usize {
        if let Some(n) = self.surface_elements.get(index).copied().flatten() {
            return n;
        }
        let n = self.elements_per_semispan;
        let share = |k: f64| ((k * n as f64).round() as usize).max(2);
        if surface.is_main {
            n
        } else if surface.side != Side::Both {
            share(self.fin_share)
        } else {
            share(self.tail_share)
        }
    }

    /// Elements of surface `index` in all (both halves, every section).
    pub fn surface_element_total(&self, index: usize, surface: &Surface) -> usize {
        let per_half: usize = section_counts(
            surface,
            self.semispan_elements(index, surface),
            self.swept_element_width,
        )
        .iter()
        .sum();
        if surface.side == Side::Both {
            2 * per_half
        } else {
            per_half
        }
    }
}

impl Default for LiftingLineOptions {
    fn default() -> Self {
        LiftingLineOptions {
            elements_per_semispan: DEFAULT_ELEMENTS,
            tail_share: DEFAULT_TAIL_SHARE,
            fin_share: DEFAULT_FIN_SHARE,
            surface_elements: Vec::new(),
            wake: WakeModel::Freestream,
            wake_rotation: true,
            section_model: SectionModel::Swept,
            joint_length: 0.15,
            blending_distance: 1.0,
            swept_element_width: DEFAULT_SWEPT_ELEMENT_WIDTH,
            core_fraction: DEFAULT_CORE_FRACTION,
            core_kernel: CoreKernel::default(),
            near_wake_spread: true,
            mirror_symmetry: true,
            airfoil_override: None,
            tolerance: 1e-12,
            max_iterations: 30,
            cache_size: 32,
        }
    }
}

/// A flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// Airspeed V [ft/s] > 0.
    pub airspeed: f64,
    /// Angle of attack [rad]: the aircraft's velocity relative to the air is
    /// `(u, v, w) = V (cos a cos b, sin b, sin a cos b)`; the air moves past it with minus that.
    pub alpha: f64,
    /// Sideslip [rad].
    pub beta: f64,
    /// Body rates p, q, r [rad/s] about `reference_point`.
    pub rates: [f64; 3],
    /// Air density [slug/ft^3].
    pub density: f64,
    /// Moment reference point (the CG) in body axes [ft].
    pub reference_point: [f64; 3],
    /// Reference area, span, chord for the coefficients.
    pub reference: Reference,
    /// Ground plane (image system), `None` for free air.
    pub ground: Option<Ground>,
}

/// One horseshoe element (geometry only).
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Index of the surface in the slice given to [`LiftingLine::new`].
    pub surface: usize,
    /// True for the mirrored (left) half of a `Side::Both` surface.
    pub left: bool,
    /// Signed spanwise coordinate of the control point: `eta` (projected arc length from the
    /// surface root) on the right half, `-eta` on the left half [ft].
    pub span_coordinate: f64,
    /// Control point on the quarter-chord line [ft].
    pub control_point: V3,
    /// Bound-vortex vector `dl` from its first to its last node [ft], along `s`.
    pub dl: V3,
    /// Mean chord of the element `dA / d(eta)` [ft] (the section-moment chord).
    pub chord: f64,
    /// Planform area of the element `dA = integral of c d(eta)` [ft^2].
    pub area: f64,
    /// Chordwise unit vector, leading edge to trailing edge, including twist + mounting
    /// (of the swept section for [`SectionModel::Swept`]).
    pub a: V3,
    /// Section normal ("up" of the airfoil), including twist + mounting.
    pub n: V3,
    /// Spanwise unit vector `s = n x a` (positive nose-up moment axis).
    pub s: V3,
    /// Quarter-chord sweep of the element's section [rad].
    pub sweep: f64,
    /// Airfoil data of the section.
    pub airfoil: AirfoilData,
    /// Zero-lift angle used in the section lift: `alpha_L0 / cos Lambda` for swept sections.
    alpha_l0_lift: f64,
    /// Section lift on the in-plane velocity (swept sections).
    in_plane: bool,
}

impl Element {
    /// The velocity of the section lift: in-plane `w - (w.s) s` or all of it.
    fn lift_velocity(&self, w: V3) -> V3 {
        if self.in_plane {
            w - w.dot(&self.s) * self.s
        } else {
            w
        }
    }

    /// Section lift coefficient at local angle of attack `alpha`.
    fn cl(&self, alpha: f64) -> f64 {
        self.airfoil.cl_alpha * (alpha - self.alpha_l0_lift)
    }
}

/// A factored Newton (or linearized-start) matrix: faer's blocked LU with partial pivoting
/// (at the 100-200 unknowns of a glider it factors several times faster than nalgebra's
/// unblocked LU, which was a tenth of a derivative set).
#[derive(Debug, Clone)]
pub(crate) struct Lu(faer::linalg::solvers::PartialPivLu<f64>);

/// `out = m x` by faer's SIMD kernels (nalgebra's dynamic gemv took 3.5 instructions per
/// multiply-add; the residual's three products were a quarter of a derivative set).
fn matvec(out: &mut DVector<f64>, m: &DMatrix<f64>, x: &DVector<f64>) {
    let (r, c) = m.shape();
    faer::linalg::matmul::matmul(
        faer::MatMut::from_column_major_slice_mut(out.as_mut_slice(), r, 1),
        faer::Accum::Replace,
        faer::MatRef::from_column_major_slice(m.as_slice(), r, c),
        faer::MatRef::from_column_major_slice(x.as_slice(), c, 1),
        1.0,
        faer::Par::Seq,
    );
}

impl Lu {
    /// Factors the square matrix `m`.
    fn new(m: &DMatrix<f64>) -> Self {
        let n = m.nrows();
        Lu(faer::MatRef::from_column_major_slice(m.as_slice(), n, n).partial_piv_lu())
    }

    /// Overwrites `b` with the solution of `M x = b`; false if it is not finite (a singular
    /// matrix gives infinite or NaN entries: faer does not stop at a zero pivot).
    fn solve_mut(&self, b: &mut DVector<f64>) -> bool {
        use faer::prelude::Solve;
        let n = b.len();
        self.0
            .solve_in_place(faer::MatMut::from_column_major_slice_mut(
                b.as_mut_slice(),
                n,
                1,
            ));
        b.iter().all(|x| x.is_finite())
    }
}

#[derive(Debug, Clone)]
struct InfluenceEntry {
    key: Vec<u64>,
    v: [DMatrix<f64>; 3],
}

/// Force and moment of one surface (both halves).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceLoads {
    pub name: String,
    /// Body-axis force [lbf].
    pub force: [f64; 3],
    /// Body-axis moment about the reference point [ft lbf].
    pub moment: [f64; 3],
}

/// Per-element result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementResult {
    /// Vortex strength Gamma [ft^2/s].
    pub gamma: f64,
    /// Local angle of attack `alpha_i = atan2(V_i . n_i, V_i . a_i)` [rad].
    pub alpha: f64,
    /// Section lift coefficient `CL_alpha (alpha_i - alpha_L0)`.
    pub cl: f64,
    /// Local air velocity V_i at the control point [ft/s] (freestream, rotation and induced).
    pub velocity: [f64; 3],
}

/// Nondimensional coefficients (course convention, model.md §2).
///
/// With `e_D = -(cos a cos b, sin b, sin a cos b)`, `e_L = (sin a, 0, -cos a)` and
/// `e_S = (-cos a sin b, cos b, -sin a sin b)` (orthonormal; the inverse of the course's
/// `Fx = qS (CL sin a - CS cos a sin b - CD cos a cos b)` etc.):
/// `CL = F.e_L/(qS)`, `CD = F.e_D/(qS)`, `CS = F.e_S/(qS)` (= `Fy/(qS)` at beta = 0: positive
/// toward +y), `Cl = Mx/(qSb)`, `Cm = My/(qSc)`, `Cn = Mz/(qSb)`, `q = rho V^2/2`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    pub lift: f64,
    pub drag: f64,
    pub side: f64,
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    /// Induced drag: the inviscid force `sum rho Gamma_i V_i x dl_i` along `e_D`, over `qS`
    /// (near field).
    pub induced_drag: f64,
}

impl Coefficients {
    /// `[CL, CD, CS, Cl, Cm, Cn]` (the induced drag apart).
    pub fn as_array(&self) -> [f64; 6] {
        [
            self.lift, self.drag, self.side, self.roll, self.pitch, self.yaw,
        ]
    }
}

/// Result of [`LiftingLine::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Total body-axis force [lbf].
    pub force: [f64; 3],
    /// Total body-axis moment about the reference point [ft lbf].
    pub moment: [f64; 3],
    pub coefficients: Coefficients,
    pub surfaces: Vec<SurfaceLoads>,
    /// Same order as [`LiftingLine::elements`].
    pub elements: Vec<ElementResult>,
    /// Newton iterations used after the linearized start.
    pub iterations: usize,
    /// Final relative residual.
    pub residual: f64,
}

/// A discretized set of lifting surfaces with cached influence matrices.
#[derive(Debug, Clone)]
pub struct LiftingLine {
    names: Vec<String>,
    elements: Vec<Element>,
    geometry: Vec<ElementGeometry>,
    /// Per control point i: the effective chains of its own surface's elements
    /// (in span order), in `effective[eff_start[i]..]`.
    effective: Vec<Chain>,
    eff_start: Vec<usize>,
    /// Position of element j in its surface's span order.
    own_pos: Vec<usize>,
    /// The core of each surface's filaments seen from another surface.
    cores: Vec<Core>,
    /// The near wake ([`super::near_wake`]): the fans of each element's two nodes, and per
    /// element j the control points of other surfaces that may see a fan of it, with which of
    /// its two fans they may see.
    fans: Vec<[Fan; 2]>,
    near: Vec<Vec<(usize, [bool; 2])>>,
    /// The element each element becomes under the mirror `y -> -y` (left and right halves of a
    /// two-sided surface swap; an element in the symmetry plane is its own), when the whole
    /// set of surfaces is mirror-symmetric; `None` otherwise. Under a symmetric condition the
    /// influence columns of the left halves are then the right halves' mirrored
    /// ([`mirror_columns`]), and only the others are computed.
    mirror: Option<Vec<usize>>,
    /// Influence of the bound and joint segments (free air, geometry only), x, y, z.
    bound: [DMatrix<f64>; 3],
    options: LiftingLineOptions,
    cache: Vec<InfluenceEntry>,
    // Work vectors (reused between solves: no allocation in the Newton loop besides LU).
    v_inf: Vec<V3>,
    w: Vec<V3>,
    /// The induced velocity's components `V_c Gamma`.
    wc: [DVector<f64>; 3],
    gamma: DVector<f64>,
    rhs: DVector<f64>,
    jac: DMatrix<f64>,
    step: DVector<f64>,
    /// The last solutions' conditions ([`solution_key`]) and circulations: a start that is
    /// checked against the residual before it is taken ([`LiftingLine::remembered_start`]).
    recent: Vec<(Vec<u64>, DVector<f64>)>,
}

/// Solutions [`LiftingLine`] remembers as starts.
const RECENT_SOLUTIONS: usize = 8;

/// A reference point's |y| [ft] taken as in the plane y = 0 (a design's CG is there to
/// rounding, 1e-18).
const IN_PLANE_Y: f64 = 1e-12;

/// The mirror image `y -> -y` of a point or polar vector (`R = diag(1, -1, 1)`; a pseudovector,
/// the rates, is `-R`).
fn reflect_y(x: V3) -> V3 {
    V3::new(x.x, -x.y, x.z)
}

/// A flight condition's bits for [`LiftingLine`]'s remembered solutions: freestream, rates,
/// the reference point with a rounding-level y (a CG's) taken as 0, and the ground (signed
/// zeros alike). Only a
/// guess at a start: a remembered start is taken only where it meets the Newton tolerance.
fn solution_key(v_air: V3, omega: V3, ref_point: V3, ground: &Option<Ground>) -> Vec<u64> {
    let r = V3::new(
        ref_point.x,
        if ref_point.y.abs() <= IN_PLANE_Y {
            0.0
        } else {
            ref_point.y
        },
        ref_point.z,
    );
    let mut key: Vec<u64> = v_air
        .iter()
        .chain(omega.iter())
        .chain(r.iter())
        // x + 0 turns -0 into +0: a mirrored zero is the same key.
        .map(|x| (x + 0.0).to_bits())
        .collect();
    if let Some(g) = ground {
        key.extend(
            std::iter::once(g.height)
                .chain(g.normal)
                .map(|x| x.to_bits()),
        );
    }
    key
}

/// A filament's core as a control point sees it: radius squared `delta2` [ft^2] and shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Core {
    delta2: f64,
    kernel: CoreKernel,
}

impl Core {
    /// No core: the exact kernel (within a surface).
    const EXACT: Core = Core {
        delta2: 0.0,
        kernel: CoreKernel::Vatistas,
    };

    #[inline]
    fn is_exact(self) -> bool {
        self.delta2 == 0.0
    }

    /// The kernel's `K` of `h2` with the core radius squared `d2`: `sqrt(h2^2 + d2^2)`
    /// (Vatistas) or `h2 + d2` (Scully); `h2` itself without a core.
    #[inline]
    fn cored(self, h2: f64, d2: f64) -> f64 {
        if self.is_exact() {
            return h2;
        }
        match self.kernel {
            CoreKernel::Vatistas => (h2 * h2 + d2 * d2).sqrt(),
            CoreKernel::Scully => h2 + d2,
        }
    }

    /// The cored `h^2` [ft^2], `K(h^2)` ([`CoreKernel`]); `h^2` itself without a core.
    #[inline]
    fn denominator(self, h2: f64) -> f64 {
        self.cored(h2, self.delta2)
    }

    /// `L^2 K(c2 / L^2)` [ft^4] for a segment of length squared `l2` and `c2 = |r1 x r2|^2`,
    /// without the division: both kernels are homogeneous of degree 1 in `(h^2, delta^2)`, so
    /// it is `K` of `c2` with the radius squared `delta^2 L^2`.
    #[inline]
    fn segment_denominator(self, c2: f64, l2: f64) -> f64 {
        self.cored(c2, self.delta2 * l2)
    }

    /// `f (dK/dh^2) / K` at `h2`, given `k = K(h2)`: `f h^2 / K^2` for Vatistas' kernel and
    /// the exact one (`K = h^2`), `f / K` for Scully's.
    #[inline]
    fn times_slope_over_denominator(self, f: f64, h2: f64, k: f64) -> f64 {
        match self.kernel {
            CoreKernel::Scully if !self.is_exact() => f / k,
            _ => f * h2 / (k * k),
        }
    }
}

/// Semi-infinite vortex filament of unit strength starting at X, running along the unit vector
/// `u` to infinity, induced velocity at P with `r = P - X` [1/ft]:
/// `v = (u x r)(r + u.r) / (4 pi r K)`, `h^2 = |u x r|^2`, `K` the cored `h^2`
/// ([`Core::denominator`]; exact Biot-Savart `(u x r)/(4 pi r (r - u.r))` without a core).
#[inline]
fn leg_velocity(r: V3, u: V3, core: Core) -> V3 {
    let rn = r.norm();
    if rn < 1e-14 {
        return V3::zeros();
    }
    let c = u.cross(&r);
    let h2 = c.norm_squared();
    if core.is_exact() && h2 <= 1e-20 * rn * rn {
        // On the filament's line: zero upstream, principal value (zero) on it.
        return V3::zeros();
    }
    let a = u.dot(&r);
    // r + a without cancellation when a < 0.
    let rpa = if a >= 0.0 { rn + a } else { h2 / (rn - a) };
    c * (rpa / (4.0 * PI * rn * core.denominator(h2)))
}

/// Straight vortex segment of unit strength from A to B, induced velocity at P with
/// `r1 = P - A`, `r2 = P - B` [1/ft]:
/// `v = (r1 + r2)(r1 r2 - r1.r2)(r1 x r2) / (4 pi r1 r2 |B - A|^2 K)`, `K` the cored `h^2`
/// ([`Core::denominator`]) of the distance `h = |r1 x r2| / |B - A|` from the segment's line,
/// which is Phillips' `(r1 + r2)(r1 x r2)/(4 pi r1 r2 (r1 r2 + r1.r2))` without a core.
#[inline]
fn segment_velocity(r1: V3, r2: V3, core: Core) -> V3 {
    let n1 = r1.norm();
    let n2 = r2.norm();
    if n1 < 1e-14 || n2 < 1e-14 {
        return V3::zeros();
    }
    let c = r1.cross(&r2);
    let c2 = c.norm_squared();
    let p = n1 * n2;
    if core.is_exact() && c2 <= 1e-20 * p * p {
        return V3::zeros();
    }
    let d = r1.dot(&r2);
    let pm = if d <= 0.0 { p - d } else { c2 / (p + d) };
    let l2 = (r1 - r2).norm_squared();
    if l2 == 0.0 {
        // A segment of zero length (a joint of `joint_length` 0) induces nothing; with a core
        // the formula would be 0/0.
        return V3::zeros();
    }
    c * ((n1 + n2) * pm / (4.0 * PI * p * core.segment_denominator(c2, l2)))
}

/// Checks a flight condition; returns the air velocity relative to the aircraft `v_air`, the
/// rates and the reference point.
fn check_condition(c: &FlightCondition) -> Result<(V3, V3, V3), LiftingLineError> {
    let scal = [c.airspeed, c.alpha, c.beta, c.density];
    if scal.iter().any(|x| !x.is_finite()) || !finite3(&c.rates) || !finite3(&c.reference_point) {
        return Err(LiftingLineError::Input(
            "non-finite flight condition".into(),
        ));
    }
    if c.airspeed <= 0.0 || c.density <= 0.0 {
        return Err(LiftingLineError::Input(
            "airspeed and density must be > 0".into(),
        ));
    }
    let r = &c.reference;
    let positive = |x: f64| x > 0.0 && x.is_finite();
    if !(positive(r.area) && positive(r.span) && positive(r.chord)) {
        return Err(LiftingLineError::Input(
            "reference S, b, c must be > 0".into(),
        ));
    }
    if let Some(g) = &c.ground {
        let nn = V3::from(g.normal).norm();
        if !(g.height > 0.0 && g.height.is_finite() && finite3(&g.normal) && nn > 0.0) {
            return Err(LiftingLineError::Input(
                "ground height must be > 0 and normal non-zero".into(),
            ));
        }
    }
    let (sa, ca) = c.alpha.sin_cos();
    let (sb, cb) = c.beta.sin_cos();
    let v_air = -c.airspeed * V3::new(ca * cb, sb, sa * cb);
    Ok((v_air, V3::from(c.rates), V3::from(c.reference_point)))
}

/// Derivative of [`leg_velocity`] along changes `du[k]` of the leg's direction `u`:
/// `dv = (du x r) f + (u x r) (du.r / (4 pi r K) - f 2 (u x r).(du x r) (dK/dh^2) / K)`,
/// `f = (r + u.r) / (4 pi r K)`, `K` [`Core::denominator`], `f (dK/dh^2) / K`
/// [`Core::times_slope_over_denominator`] (zero where the kernel is).
#[inline]
fn leg_velocity_derivative(r: V3, u: V3, core: Core, du: &[V3; 3]) -> [V3; 3] {
    let rn = r.norm();
    if rn < 1e-14 {
        return [V3::zeros(); 3];
    }
    let c = u.cross(&r);
    let h2 = c.norm_squared();
    if core.is_exact() && h2 <= 1e-20 * rn * rn {
        return [V3::zeros(); 3];
    }
    let a = u.dot(&r);
    let rpa = if a >= 0.0 { rn + a } else { h2 / (rn - a) };
    let k = core.denominator(h2);
    let den = 1.0 / (4.0 * PI * rn * k);
    let f = rpa * den;
    let g = core.times_slope_over_denominator(f, h2, k);
    du.map(|d| {
        let dc = d.cross(&r);
        dc * f + c * (d.dot(&r) * den - 2.0 * g * c.dot(&dc))
    })
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The mirror map of [`LiftingLine`]'s `mirror`: two-sided surfaces swap their halves (the
/// right half's k-th element is the left half's k-th, as [`discretize_surface`] orders them);
/// a one-sided surface must lie in the symmetry plane (every point within 1e-12 of its size),
/// and then each element is its own mirror; any other one-sided surface leaves `None`.
fn mirror_map(geometry: &[ElementGeometry], surfaces: &[Surface]) -> Option<Vec<usize>> {
    let mut map: Vec<usize> = (0..geometry.len()).collect();
    let mut first = 0;
    for (si, surface) in surfaces.iter().enumerate() {
        let count = geometry[first..]
            .iter()
            .take_while(|g| g.surface == si)
            .count();
        let own = &geometry[first..first + count];
        if surface.side == Side::Both {
            let half = count / 2;
            for k in 0..half {
                map[first + k] = first + half + k;
                map[first + half + k] = first + k;
            }
        } else {
            let size = own.iter().map(|g| g.length).sum::<f64>().max(1e-9);
            let in_plane = own.iter().all(|g| {
                let c = &g.chain;
                [g.control_point, c.p0, c.p1, c.j0, c.j1]
                    .iter()
                    .all(|p| p.y.abs() <= 1e-12 * size)
            });
            if !in_plane {
                return None;
            }
        }
        first += count;
    }
    Some(map)
}

/// Whether column `j` is filled from its mirror (the left half of a two-sided surface) rather
/// than computed.
fn is_mirrored(mirror: Option<&[usize]>, j: usize) -> bool {
    mirror.is_some_and(|m| m[j] < j)
}

/// Fills the mirrored columns (`m[j] < j`) of the x, y, z matrices of a mirror-symmetric field
/// from the computed ones: `v_c(i, j) = sign s_c v_c(m(i), m(j))`, `s = (1, -1, 1)` (a mirrored
/// horseshoe runs the other way along the mirrored line, which undoes the reflection's sign
/// on the induced velocity, a pseudovector field: `v(R p) = R v(p)` with `R = diag(1, -1, 1)`);
/// `sign` is the parameter's own parity for a derivative matrix.
fn mirror_columns(v: &mut [DMatrix<f64>; 3], m: &[usize], sign: f64) {
    for (c, s) in [1.0, -1.0, 1.0].into_iter().enumerate() {
        let vc = &mut v[c];
        for j in (0..m.len()).filter(|&j| m[j] < j) {
            for i in 0..m.len() {
                vc[(i, j)] = sign * s * vc[(m[i], m[j])];
            }
        }
    }
}

/// The influence of the mirrored condition from `src` (every column):
/// `dst_c(i, j) = t_j s_c src_c(m(i), m(j))`, `s = (1, -1, 1)` (see [`mirror_columns`]), and
/// `t_j = -1` for an element that is its own mirror (it keeps its sense along its line, so the
/// reflection's sign stays), 1 otherwise.
fn mirror_all(src: &[DMatrix<f64>; 3], m: &[usize], dst: &mut [DMatrix<f64>; 3]) {
    for (c, s) in [1.0, -1.0, 1.0].into_iter().enumerate() {
        for j in 0..m.len() {
            let t = if m[j] == j { -s } else { s };
            for i in 0..m.len() {
                dst[c][(i, j)] = t * src[c][(m[i], m[j])];
            }
        }
    }
}

/// The public element of one discretized element: section vectors (swept or streamwise), the
/// zero-lift angle of the section lift, the airfoil.
fn make_element(
    g: &ElementGeometry,
    surfaces: &[Surface],
    options: &LiftingLineOptions,
) -> Element {
    let surface = &surfaces[g.surface];
    let airfoil = options
        .airfoil_override
        .unwrap_or_else(|| surface.sections[g.section].airfoil.data());
    let (a, n, s, alpha_l0_lift, in_plane) = match options.section_model {
        SectionModel::Swept => {
            let a = swept_axial(g.a_unswept, g.tangent);
            let n = a.cross(&g.tangent);
            (a, n, g.tangent, airfoil.alpha_l0 / g.sweep.cos(), true)
        }
        SectionModel::Streamwise => {
            let (a, n) = (g.a_unswept, g.n_unswept);
            (a, n, n.cross(&a), airfoil.alpha_l0, false)
        }
    };
    Element {
        surface: g.surface,
        left: g.left,
        span_coordinate: g.span_cp,
        control_point: g.control_point,
        dl: g.chain.p1 - g.chain.p0,
        chord: g.area / g.length,
        area: g.area,
        a,
        n,
        s,
        sweep: g.sweep,
        airfoil,
        alpha_l0_lift,
        in_plane,
    }
}

/// Velocity at `p` of the fixed part of a chain (joint segment `j0 -> p0`, bound `p0 -> p1`
/// unless `skip_bound`, joint segment `p1 -> j1`), unit strength.
fn chain_fixed_velocity(p: V3, c: &Chain, skip_bound: bool, core: Core) -> V3 {
    let mut v =
        segment_velocity(p - c.j0, p - c.p0, core) + segment_velocity(p - c.p1, p - c.j1, core);
    if !skip_bound {
        v += segment_velocity(p - c.p0, p - c.p1, core);
    }
    v
}

/// Leg directions of a chain: `(u0, u1)` at its two joints.
type LegDirs = (V3, V3);

/// The legs of the previous column of an influence build, seen from every row, for the next
/// column's joints that it shares: adjacent horseshoes meet at one joint with one leg
/// direction, so a control point of another surface sees the same leg from both (bit for bit:
/// the same inputs). A surface's own rows see blended joints, which differ per element.
struct LegCarry<T> {
    prev: Option<usize>,
    at: [Vec<T>; 2],
    now: [Vec<T>; 2],
}

impl<T: Copy + Default> LegCarry<T> {
    fn new(rows: usize) -> Self {
        let v = || vec![T::default(); rows];
        LegCarry {
            prev: None,
            at: [v(), v()],
            now: [v(), v()],
        }
    }

    /// For each joint of column `j` (0: j0, 1: j1), the previous column's end with the same
    /// `key(column, end)` (the joint, its leg direction and whatever else the kernel reads),
    /// if that column is of the same surface.
    fn shared<K: PartialEq>(
        &self,
        ll: &LiftingLine,
        j: usize,
        key: impl Fn(usize, usize) -> K,
    ) -> [Option<usize>; 2] {
        match self.prev {
            Some(q) if ll.geometry[q].surface == ll.geometry[j].surface => {
                std::array::from_fn(|e| (0..2).find(|&f| key(j, e) == key(q, f)))
            }
            _ => [None, None],
        }
    }

    /// Both legs of row `i`: carried where `shared` says so, else `eval(end)`; kept for the
    /// next column.
    fn legs(
        &mut self,
        i: usize,
        shared: [Option<usize>; 2],
        mut eval: impl FnMut(usize) -> T,
    ) -> [T; 2] {
        let out: [T; 2] = std::array::from_fn(|e| match shared[e] {
            Some(f) => self.at[f][i],
            None => eval(e),
        });
        self.now[0][i] = out[0];
        self.now[1][i] = out[1];
        out
    }

    /// Column `j` is done: its legs are the carried ones now.
    fn next(&mut self, j: usize) {
        std::mem::swap(&mut self.at, &mut self.now);
        self.prev = Some(j);
    }
}

/// Mutable columns `start..` of the x, y, z influence matrices (column-major, `rows` each).
struct Columns<'a> {
    start: usize,
    rows: usize,
    data: [&'a mut [f64]; 3],
}

impl Columns<'_> {
    fn add(&mut self, i: usize, j: usize, v: V3) {
        let k = (j - self.start) * self.rows + i;
        for c in 0..3 {
            self.data[c][k] += v[c];
        }
    }

    fn set(&mut self, i: usize, j: usize, v: V3) {
        let k = (j - self.start) * self.rows + i;
        for c in 0..3 {
            self.data[c][k] = v[c];
        }
    }
}

/// The column where the columns `j` with `computed(j)` split in two halves of equal count.
fn balanced_split(n: usize, computed: impl Fn(usize) -> bool) -> usize {
    let total = (0..n).filter(|&j| computed(j)).count();
    let mut seen = 0;
    for j in 0..n {
        if seen >= total / 2 {
            return j;
        }
        seen += usize::from(computed(j));
    }
    n
}

/// Fills the columns of `v` in two column ranges, one per task on the current rayon pool
/// (each range as it would be in order: `fill(range, columns)`), split so that each holds half
/// of the columns with `computed(j)`. The columns are independent, so the result is the
/// sequential one bit for bit; inside an already busy pool (the optimizer's candidates) the
/// second range simply runs after the first.
fn fill_columns_parallel(
    v: &mut [DMatrix<f64>; 3],
    computed: impl Fn(usize) -> bool,
    fill: impl Fn(std::ops::Range<usize>, &mut Columns) + Sync,
) {
    let rows = v[0].nrows();
    let n = v[0].ncols();
    let split = balanced_split(n, computed);
    let [x, y, z] = v;
    let (xa, xb) = x.as_mut_slice().split_at_mut(split * rows);
    let (ya, yb) = y.as_mut_slice().split_at_mut(split * rows);
    let (za, zb) = z.as_mut_slice().split_at_mut(split * rows);
    let mut a = Columns {
        start: 0,
        rows,
        data: [xa, ya, za],
    };
    let mut b = Columns {
        start: split,
        rows,
        data: [xb, yb, zb],
    };
    rayon::join(|| fill(0..split, &mut a), || fill(split..n, &mut b));
}

fn mirror_about(x: V3, plane: (V3, V3)) -> V3 {
    x - 2.0 * (x - plane.0).dot(&plane.1) * plane.1
}

/// Unit-strength fixed segments and legs along `u` of a fan (its sub-legs leaving the lifting
/// line at `places`, `k` of them) against its node's single joint segment and leg, at `p`:
/// `1/k sum_m (n -> X_m + X_m -> X_m + (J - n) + leg_m) - (n -> J) - leg`.
fn fan_places_excess(p: V3, f: &Fan, places: &[V3], u: V3, core: Core) -> V3 {
    let mut v = V3::zeros();
    for &x in places {
        let joint = f.sub_joint(x);
        v += segment_velocity(p - f.node, p - x, core)
            + segment_velocity(p - x, p - joint, core)
            + leg_velocity(p - joint, u, core);
    }
    v / places.len() as f64
        - segment_velocity(p - f.node, p - f.joint, core)
        - leg_velocity(p - f.joint, u, core)
}

/// The fan's two rules with their weights: its `SPREAD` places at `fine`, its Gauss pair at
/// `1 - fine`; a rule of weight 0 is left out (not evaluated).
fn fan_rules(f: &Fan, fine: f64) -> impl Iterator<Item = (&[V3], f64)> {
    [(&f.places[..], fine), (&f.coarse[..], 1.0 - fine)]
        .into_iter()
        .filter(|&(_, t)| t > 0.0)
}

/// [`fan_places_excess`] of the fan as `w` weighs it between its fine and its coarse places
/// (the spread share `w.spread` not applied).
fn fan_excess(p: V3, f: &Fan, w: NearWeight, u: V3, core: Core) -> V3 {
    fan_rules(f, w.fine).fold(V3::zeros(), |v, (places, t)| {
        v + fan_places_excess(p, f, places, u, core) * t
    })
}

/// [`leg_velocity_derivative`] of the legs of [`fan_excess`].
fn fan_leg_excess_derivative(
    p: V3,
    f: &Fan,
    w: NearWeight,
    u: V3,
    core: Core,
    du: &[V3; 3],
) -> [V3; 3] {
    let of = |places: &[V3]| -> [V3; 3] {
        let mut v = [V3::zeros(); 3];
        for &x in places {
            let d = leg_velocity_derivative(p - f.sub_joint(x), u, core, du);
            for k in 0..3 {
                v[k] += d[k] / places.len() as f64;
            }
        }
        let d = leg_velocity_derivative(p - f.joint, u, core, du);
        std::array::from_fn(|k| v[k] - d[k])
    };
    fan_rules(f, w.fine).fold([V3::zeros(); 3], |v, (places, t)| {
        let d = of(places);
        std::array::from_fn(|k| v[k] + d[k] * t)
    })
}

impl LiftingLine {
    /// Discretizes the surfaces (see [`super::discretize`]) and computes the geometry-only
    /// influence of the bound and joint segments.
    pub fn new(
        surfaces: &[Surface],
        options: LiftingLineOptions,
    ) -> Result<Self, LiftingLineError> {
        if surfaces.is_empty() {
            return Err(LiftingLineError::Geometry("no surfaces".into()));
        }
        let nonneg = |x: f64| x >= 0.0 && x.is_finite();
        if !(nonneg(options.core_fraction)
            && nonneg(options.joint_length)
            && nonneg(options.blending_distance)
            && nonneg(options.swept_element_width))
        {
            return Err(LiftingLineError::Input(
                "core_fraction, joint_length, blending_distance and swept_element_width must be >= 0"
                    .into(),
            ));
        }
        if !(options.tail_share > 0.0 && options.tail_share <= 1.0) {
            return Err(LiftingLineError::Input(format!(
                "tail_share {} must be in (0, 1]",
                options.tail_share
            )));
        }
        if !(options.fin_share > 0.0 && options.fin_share <= 4.0) {
            return Err(LiftingLineError::Input(format!(
                "fin_share {} must be in (0, 4]",
                options.fin_share
            )));
        }
        if options.tolerance.is_nan() || options.tolerance <= 0.0 || options.max_iterations == 0 {
            return Err(LiftingLineError::Input(
                "tolerance must be > 0 and max_iterations >= 1".into(),
            ));
        }
        let mut geometry = Vec::new();
        let mut cores = Vec::new();
        for (si, surface) in surfaces.iter().enumerate() {
            let n_el = options.semispan_elements(si, surface);
            if n_el == 0 {
                return Err(LiftingLineError::Input(format!(
                    "{}: zero elements",
                    surface.name
                )));
            }
            let first = geometry.len();
            discretize_surface(si, surface, n_el, &options, &mut geometry)?;
            let half: Vec<&ElementGeometry> =
                geometry[first..].iter().filter(|g| !g.left).collect();
            let (span, area) = half
                .iter()
                .fold((0.0, 0.0), |(s, a), g| (s + g.length, a + g.area));
            let delta = options.core_fraction * area / span;
            cores.push(Core {
                delta2: delta * delta,
                kernel: options.core_kernel,
            });
        }
        let elements: Vec<Element> = geometry
            .iter()
            .map(|g| make_element(g, surfaces, &options))
            .collect();
        let own: Vec<Vec<usize>> = (0..surfaces.len())
            .map(|si| span_order(&geometry, si))
            .collect();
        let mut own_pos = vec![0; geometry.len()];
        for list in &own {
            for (k, &j) in list.iter().enumerate() {
                own_pos[j] = k;
            }
        }
        // Each control point's effective chains are its own (on the current rayon pool).
        let per_point: Vec<Vec<Chain>> = (0..geometry.len())
            .into_par_iter()
            .map(|i| {
                let wing = &own[geometry[i].surface];
                let (joint, blend) = (options.joint_length, options.blending_distance);
                effective_chains(&geometry, wing, i, joint, blend)
            })
            .collect();
        let mut effective = Vec::new();
        let mut eff_start = Vec::with_capacity(geometry.len());
        for chains in per_point {
            eff_start.push(effective.len());
            effective.extend(chains);
        }
        let ne = elements.len();
        let (fans, near) = if options.near_wake_spread {
            near_wake(&geometry, &own)
        } else {
            (Vec::new(), vec![Vec::new(); ne])
        };
        let mirror = if options.mirror_symmetry {
            mirror_map(&geometry, surfaces)
        } else {
            None
        };
        let mut ll = LiftingLine {
            names: surfaces.iter().map(|s| s.name.clone()).collect(),
            mirror,
            bound: [
                DMatrix::zeros(ne, ne),
                DMatrix::zeros(ne, ne),
                DMatrix::zeros(ne, ne),
            ],
            elements,
            geometry,
            effective,
            eff_start,
            own_pos,
            cores,
            fans,
            near,
            options,
            cache: Vec::new(),
            v_inf: vec![V3::zeros(); ne],
            w: vec![V3::zeros(); ne],
            wc: [DVector::zeros(ne), DVector::zeros(ne), DVector::zeros(ne)],
            gamma: DVector::zeros(ne),
            recent: Vec::new(),
            rhs: DVector::zeros(ne),
            jac: DMatrix::zeros(ne, ne),
            step: DVector::zeros(ne),
        };
        // The geometry is mirror-symmetric whenever the map exists.
        let mut bound =
            std::mem::replace(&mut ll.bound, std::array::from_fn(|_| DMatrix::zeros(0, 0)));
        let mirror = ll.mirror.as_deref();
        let computed = |j: usize| !is_mirrored(mirror, j);
        fill_columns_parallel(&mut bound, computed, |range, out| {
            for j in range.filter(|&j| computed(j)) {
                for i in 0..ne {
                    let (chain, core) = ll.chain_seen(i, j);
                    let p = ll.elements[i].control_point;
                    out.set(i, j, chain_fixed_velocity(p, &chain, i == j, core));
                }
            }
        });
        if let Some(m) = mirror {
            mirror_columns(&mut bound, m, 1.0);
        }
        ll.bound = bound;
        Ok(ll)
    }

    /// The elements, right half then left half per surface, root to tip on each half.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// Number of horseshoe vortices.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// True if there are no elements (never after a successful `new`).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// Chain of element j as control point i sees it (effective on its own surface, actual on
    /// another), and the core between them ([`Core::EXACT`] within a surface).
    fn chain_seen(&self, i: usize, j: usize) -> (Chain, Core) {
        let (si, sj) = (self.geometry[i].surface, self.geometry[j].surface);
        if si == sj {
            (
                self.effective[self.eff_start[i] + self.own_pos[j]],
                Core::EXACT,
            )
        } else {
            (self.geometry[j].chain, self.cores[sj])
        }
    }

    /// The legs' directions at zero rate (the near wake's weights follow them), none when the
    /// near wake is off.
    fn zero_rate_directions(&self, u_air: V3) -> Vec<LegDirs> {
        if self.fans.is_empty() {
            return Vec::new();
        }
        self.leg_directions(u_air, V3::zeros(), V3::zeros())
    }

    /// The control points that see a fan of element j with a non-zero weight, for the legs'
    /// directions at zero rate `dirs0` (every chain's): `(i, control point, w0, w1)`, the weights
    /// of its fans at p0 and p1 ([`super::near_wake`]).
    fn near_pairs<'a>(
        &'a self,
        j: usize,
        dirs0: &'a [LegDirs],
    ) -> impl Iterator<Item = (usize, V3, NearWeight, NearWeight)> + 'a {
        const UNSEEN: NearWeight = NearWeight {
            spread: 0.0,
            fine: 0.0,
        };
        self.near[j].iter().filter_map(move |&(i, seen)| {
            let p = self.elements[i].control_point;
            let (w0, [f0, f1]) = (dirs0[j], &self.fans[j]);
            let w = |on: bool, f: &Fan, u: V3| if on { near_weight(p, f, u) } else { UNSEEN };
            let (s0, s1) = (w(seen[0], f0, w0.0), w(seen[1], f1, w0.1));
            (s0.spread > 0.0 || s1.spread > 0.0).then_some((i, p, s0, s1))
        })
    }

    /// The near-wake correction of element j (leg directions `u0`, `u1`; every chain's at zero
    /// rate `dirs0`) at each control point that sees it ([`super::near_wake`]): its fans' fixed
    /// segments and legs against the chain's, weighted per fan.
    fn near_excess(
        &self,
        j: usize,
        dirs0: &[LegDirs],
        (u0, u1): LegDirs,
        f: &mut impl FnMut(usize, V3),
    ) {
        let core = self.cores[self.geometry[j].surface];
        for (i, p, s0, s1) in self.near_pairs(j, dirs0) {
            let [f0, f1] = &self.fans[j];
            let mut v = V3::zeros();
            // The chain runs j0 -> p0 -> p1 -> j1: out of the lifting line at p1, into it at p0.
            if s1.spread > 0.0 {
                v += s1.spread * fan_excess(p, f1, s1, u1, core);
            }
            if s0.spread > 0.0 {
                v -= s0.spread * fan_excess(p, f0, s0, u0, core);
            }
            f(i, v);
        }
    }

    /// Leg directions of every chain for the freestream `v_air` (air relative to the aircraft),
    /// rates `omega` about `ref_point`, under the wake model.
    fn leg_directions(&self, v_air: V3, omega: V3, ref_point: V3) -> Vec<LegDirs> {
        let rot = self.options.wake_rotation;
        let dir = |joint: V3, span_dir: V3| -> V3 {
            let mut u = v_air;
            if rot {
                u -= omega.cross(&(joint - ref_point));
            }
            u /= u.norm();
            let d = match self.options.wake {
                WakeModel::Freestream => u,
                WakeModel::BodyPlane => V3::new(u.x, u.y, 0.0),
                WakeModel::Constrained => u - u.dot(&span_dir) * span_dir,
                WakeModel::BodyX => -V3::x(),
            };
            let dn = d.norm();
            if dn > 1e-9 {
                d / dn
            } else {
                u
            }
        };
        self.geometry
            .iter()
            .map(|g| (dir(g.chain.j0, g.span_dir0), dir(g.chain.j1, g.span_dir1)))
            .collect()
    }

    /// Full influence (fixed segments + legs + images) for the given leg directions and ground,
    /// into `v` (matrices of the right size, every entry overwritten).
    fn build_influence(
        &self,
        u_air: V3,
        dirs: &[LegDirs],
        image: Option<(V3, V3)>,
        symmetric: bool,
        v: &mut [DMatrix<f64>; 3],
    ) {
        let ne = self.elements.len();
        let dirs0 = self.zero_rate_directions(u_air);
        let mirror = self
            .mirror
            .as_deref()
            .filter(|_| symmetric && image.is_none());
        // Column by column: the matrices are column-major. Other surfaces' rows see a joint
        // that the previous column shares with this one (same place, same direction) through
        // the same leg: its velocities are carried over instead of evaluated twice.
        let computed = |j: usize| !is_mirrored(mirror, j);
        fill_columns_parallel(v, computed, |range, out| {
            let mut carry = LegCarry::new(ne);
            for j in range.filter(|&j| computed(j)) {
                self.influence_column(j, dirs, &dirs0, image, &mut carry, out);
                carry.next(j);
            }
        });
        if let Some(m) = mirror {
            mirror_columns(v, m, 1.0);
        }
    }

    /// Column `j` of the whole influence into `out`: the bound and joint segments' (`bound`)
    /// plus the legs', the ground image's and the near wake's (see [`Self::build_influence`]);
    /// `carry` holds the previous column's legs.
    fn influence_column(
        &self,
        j: usize,
        dirs: &[LegDirs],
        dirs0: &[LegDirs],
        image: Option<(V3, V3)>,
        carry: &mut LegCarry<V3>,
        out: &mut Columns,
    ) {
        let ne = self.elements.len();
        let (u0, u1) = dirs[j];
        let joint = |k: usize, e: usize| {
            let (c, d) = (&self.geometry[k].chain, dirs[k]);
            if e == 0 {
                (c.j0, d.0)
            } else {
                (c.j1, d.1)
            }
        };
        let shared = carry.shared(self, j, joint);
        let (c, sj) = (self.geometry[j].chain, self.geometry[j].surface);
        for i in 0..ne {
            let p = self.elements[i].control_point;
            let same = self.geometry[i].surface == sj;
            let core = if same { Core::EXACT } else { self.cores[sj] };
            let mut vij = if same {
                let (chain, _) = self.chain_seen(i, j);
                leg_velocity(p - chain.j1, u1, core) - leg_velocity(p - chain.j0, u0, core)
            } else {
                let [l0, l1] = carry.legs(i, shared, |end| {
                    let (joint, u) = if end == 0 { (c.j0, u0) } else { (c.j1, u1) };
                    leg_velocity(p - joint, u, core)
                });
                l1 - l0
            };
            if let Some(plane) = image {
                vij -= self.image_velocity(p, &self.geometry[j].chain, dirs[j], plane, core);
            }
            let b = &self.bound;
            out.set(
                i,
                j,
                vij + V3::new(b[0][(i, j)], b[1][(i, j)], b[2][(i, j)]),
            );
        }
        self.near_excess(j, dirs0, dirs[j], &mut |i, dv| out.add(i, j, dv));
    }

    /// Velocity at p of the ground image (mirror `plane = (origin, normal)`) of a chain, with
    /// the same circulation sense as the chain itself (the caller subtracts it).
    fn image_velocity(&self, p: V3, c: &Chain, dirs: LegDirs, plane: (V3, V3), core: Core) -> V3 {
        let m = |x: V3| mirror_about(x, plane);
        let n = plane.1;
        let mc = Chain {
            p0: m(c.p0),
            p1: m(c.p1),
            j0: m(c.j0),
            j1: m(c.j1),
        };
        let (u0, u1) = (
            dirs.0 - 2.0 * dirs.0.dot(&n) * n,
            dirs.1 - 2.0 * dirs.1.dot(&n) * n,
        );
        chain_fixed_velocity(p, &mc, false, core) + leg_velocity(p - mc.j1, u1, core)
            - leg_velocity(p - mc.j0, u0, core)
    }

    fn influence_index(
        &mut self,
        v_air: V3,
        omega: V3,
        ground: &Option<Ground>,
        ref_point: V3,
    ) -> usize {
        let image = ground.map(|g| {
            let n = V3::from(g.normal).normalize();
            // The ground plane passes through ref_point + h n.
            (ref_point + g.height * n, n)
        });
        let key = self.influence_key(v_air, omega, ref_point, image);
        if let Some(k) = self.cache.iter().position(|e| e.key == key) {
            return k;
        }
        // The mirror image of a cached condition (the other sideslip, roll or yaw rate of a
        // pair) is that entry's matrices mirrored: no kernel evaluated.
        let r = reflect_y;
        let mirrored = (self.mirror.is_some() && image.is_none())
            .then(|| self.influence_key(r(v_air), -r(omega), r(ref_point), None))
            .and_then(|mk| self.cache.iter().position(|e| e.key == mk));
        // The oldest entry's matrices are reused when the cache is full (no new allocation,
        // no fresh pages to fault in), unless they are the mirror's source.
        let full = self.cache.len() >= self.options.cache_size.max(1);
        let evict = full && mirrored != Some(0);
        let mut v = if evict {
            self.cache.remove(0).v
        } else {
            self.bound.clone()
        };
        match (mirrored, self.mirror.as_deref()) {
            (Some(k), Some(m)) => {
                let k = if evict { k - 1 } else { k };
                mirror_all(&self.cache[k].v, m, &mut v);
                if full && !evict {
                    self.cache.remove(0);
                }
            }
            _ => {
                let u = v_air / v_air.norm();
                let dirs = self.leg_directions(u, omega / v_air.norm(), ref_point);
                // Mirror-symmetric legs: no sideslip, no roll or yaw rate (a pitch rate keeps
                // the legs symmetric about any point, since (omega x r).y = 0 for omega along y).
                let symmetric = v_air.y == 0.0 && omega.x == 0.0 && omega.z == 0.0;
                self.build_influence(u, &dirs, image, symmetric, &mut v);
            }
        }
        self.cache.push(InfluenceEntry { key, v });
        self.cache.len() - 1
    }

    /// The cache key of an influence: the bits of what it depends on under the options.
    fn influence_key(
        &self,
        v_air: V3,
        omega: V3,
        ref_point: V3,
        image: Option<(V3, V3)>,
    ) -> Vec<u64> {
        let mut key: Vec<u64> = Vec::with_capacity(15);
        let uses_dir = self.options.wake != WakeModel::BodyX;
        if uses_dir {
            let u = v_air / v_air.norm();
            key.extend(u.iter().map(|x| x.to_bits()));
        }
        // The reference point enters the legs only through omega x (r - r_ref): a zero-rate
        // matrix is the same about any point (so a CG moved by the ballast keeps it).
        if uses_dir && self.options.wake_rotation && omega != V3::zeros() {
            let w = omega / v_air.norm();
            key.extend(w.iter().chain(ref_point.iter()).map(|x| x.to_bits()));
        }
        if let Some((o, n)) = image {
            key.extend(o.iter().chain(n.iter()).map(|x| x.to_bits()));
        }
        key
    }
    /// Solves the lifting line at a flight condition.
    ///
    /// Freestream at control point i: `V_inf,i = -(u, v, w) - omega x (r_i - r_ref)`.
    /// Unknowns Gamma_i satisfy `R_i = |V_i x dl_i| Gamma_i - 1/2 |V_i|^2 dA_i CL_i(alpha_i) = 0`,
    /// `V_i = V_inf,i + sum_j v_ij Gamma_j`, `alpha_i = atan2(V_i.n_i, V_i.a_i)`,
    /// `CL_i = CL_alpha (alpha_i - alpha_L0)`.
    /// Start: the linearized system `|V_inf,i x dl_i| Gamma_i - 1/2 |V_inf,i| dA_i CL_alpha
    /// sum_j (v_ij.n_i) Gamma_j = 1/2 |V_inf,i|^2 dA_i CL_alpha (alpha_inf,i - alpha_L0)`.
    /// Newton: `J_ij = delta_ij |V_i x dl_i| + v_ij . k_i` with
    /// `k_i = Gamma_i dl_i x (V_i x dl_i)/|V_i x dl_i| - dA_i CL_i V_i
    ///  - 1/2 |V_i|^2 dA_i CL_alpha ((V_i.a_i) n_i - (V_i.n_i) a_i)/((V_i.a_i)^2 + (V_i.n_i)^2)`.
    pub fn solve(&mut self, cond: &FlightCondition) -> Result<Solution, LiftingLineError> {
        let (v_air, omega, ref_point) = check_condition(cond)?;
        let idx = self.influence_index(v_air, omega, &cond.ground, ref_point);
        Ok(self.solve_at(cond, idx, None)?.0)
    }

    /// The solution at `base` and at each of `near` (conditions close to it: a few degrees in
    /// alpha or beta, say), each with its own exact influence matrix, the solves of `near`
    /// started from the base solution and iterating with the base's factored matrix while it
    /// contracts the residual (see [`Self::solve`]; a new factorization where it does not).
    /// Each solution meets the Newton tolerance on its own equations, so they are those of
    /// [`Self::solve`] to that tolerance; what is saved is the linearized start's
    /// factorization. Worth it within about a degree: at 5 deg of sideslip from zero the base
    /// factorization did not contract by 10 per step and Newton refactored three times, where
    /// a cold solve factors once (the linearized start's matrix then contracts).
    pub fn solve_near(
        &mut self,
        base: &FlightCondition,
        near: &[FlightCondition],
    ) -> Result<(Solution, Vec<Solution>), LiftingLineError> {
        let (v_air, omega, ref_point) = check_condition(base)?;
        let idx = self.influence_index(v_air, omega, &base.ground, ref_point);
        let (sol, lu) = self.solve_at(base, idx, None)?;
        // A cold solve's factorization is owned: no copy.
        let lu = self.owned_lu(lu, idx)?;
        let gamma0 = self.gamma.clone();
        let mut out = Vec::with_capacity(near.len());
        for c in near {
            let (v_air, omega, ref_point) = check_condition(c)?;
            let idx = self.influence_index(v_air, omega, &c.ground, ref_point);
            out.push(self.solve_at(c, idx, Some((&gamma0, &lu)))?.0);
        }
        Ok((sol, out))
    }

    /// The solution at `cond` and, for each body axis `k`, the loads at `cond` with the rate
    /// `omega_k` changed by `+steps[k]` and by `-steps[k]` [rad/s], to first order in the step:
    /// `(base, [[p+, p-], [q+, q-], [r+, r-]])`, for central differences in the rates at the
    /// cost of one influence matrix and, beyond the base solve's, one factorization (the Newton
    /// Jacobian at the converged base: the base solve's last one was taken an iterate earlier).
    ///
    /// The rate enters the residual `R(Gamma, omega)` of [`Self::solve`] through the local
    /// freestream, `dV_inf,i/d(omega_k) = -e_k x (r_i - r_ref)`, and, where the legs follow it
    /// (default [`WakeModel::Freestream`] with [`LiftingLineOptions::wake_rotation`]), through
    /// the legs' directions: `dV/d(omega_k) = sum_legs (d v_leg / d u)(d u / d omega_k)` (the
    /// analytic derivative of the leg kernel, [`leg_velocity_derivative`]), of which only the
    /// product with the base circulation is formed ([`Self::rate_influence_times`]).
    /// Linearized at the base solution: `J dGamma_k = -k . (dV_inf,k + dV_k Gamma)` (J the
    /// Newton Jacobian at the solution, `k_i = dR_i/dW_i`) and
    /// `dW_k = dV_inf,k + V dGamma_k + dV_k Gamma`; the state `k, +-` is the loads at
    /// `Gamma +- h dGamma_k`, `W +- h dW_k`. A central difference of these is the derivative of
    /// the loads along the solution's exact tangent, so it differs from one of exact perturbed
    /// solves (a new matrix each) only by `O(h^2)` and the solves' tolerance over `h` (test
    /// `rate_pairs_match_exact_solves`: 5.1e-8 relative from exact solves at a quarter of
    /// `derive`'s step 1e-4 in the dimensionless rates, 7.0e-7 at the full step, which is the
    /// exact difference's own truncation). The perturbed states report no iterations and the
    /// base's residual.
    /// With a ground plane and legs that follow the rotation they are exact solves instead.
    pub fn solve_rate_pairs(
        &mut self,
        cond: &FlightCondition,
        steps: [f64; 3],
    ) -> Result<(Solution, [[Solution; 2]; 3]), LiftingLineError> {
        let (v_air, omega, ref_point) = check_condition(cond)?;
        if !finite3(&steps) {
            return Err(LiftingLineError::Input("non-finite rate step".into()));
        }
        let perturbed = |k: usize, sign: f64| {
            let mut c = *cond;
            c.rates[k] += sign * steps[k];
            c
        };
        let depends = self.options.wake != WakeModel::BodyX && self.options.wake_rotation;
        if depends && cond.ground.is_some() {
            let base = self.solve(cond)?;
            let mut pair = |k: usize| -> Result<[Solution; 2], LiftingLineError> {
                Ok([
                    self.solve(&perturbed(k, 1.0))?,
                    self.solve(&perturbed(k, -1.0))?,
                ])
            };
            return Ok((base, [pair(0)?, pair(1)?, pair(2)?]));
        }
        let idx = self.influence_index(v_air, omega, &cond.ground, ref_point);
        let base = self.solve_at(cond, idx, None)?.0;
        let ne = self.elements.len();
        let (mut kvec, mut diag) = (vec![V3::zeros(); ne], vec![0.0; ne]);
        let lu = self.newton_lu(idx, &mut kvec, &mut diag)?;
        let (gamma0, w0) = (self.gamma.clone(), self.w.clone());
        let speed = v_air.norm();
        let dv_gamma = if depends {
            self.rate_influence_times(v_air / speed, omega / speed, ref_point, &gamma0)
        } else {
            std::array::from_fn(|_| vec![V3::zeros(); ne])
        };
        let mut pairs = Vec::with_capacity(3);
        for (k, dvg) in dv_gamma.iter().enumerate() {
            // The change of W at fixed Gamma; dV_k Gamma was taken per unit omega / V.
            let e_k = V3::ith(k, 1.0);
            let mut dw: Vec<V3> = (0..ne)
                .map(|i| -e_k.cross(&(self.elements[i].control_point - ref_point)) + dvg[i] / speed)
                .collect();
            let mut dgamma = DVector::from_iterator(ne, (0..ne).map(|i| -kvec[i].dot(&dw[i])));
            if !lu.solve_mut(&mut dgamma) {
                return Err(LiftingLineError::Singular("Newton Jacobian".into()));
            }
            for c in 0..3 {
                matvec(&mut self.wc[c], &self.cache[idx].v[c], &dgamma);
            }
            for (i, d) in dw.iter_mut().enumerate() {
                *d += V3::new(self.wc[0][i], self.wc[1][i], self.wc[2][i]);
            }
            let mut state = |sign: f64| {
                let h = sign * steps[k];
                self.gamma.copy_from(&gamma0);
                self.gamma.axpy(h, &dgamma, 1.0);
                for ((w, a), d) in self.w.iter_mut().zip(&w0).zip(&dw) {
                    *w = a + h * d;
                }
                self.loads(&perturbed(k, sign), v_air, 0, base.residual)
            };
            pairs.push([state(1.0), state(-1.0)]);
        }
        // The base solution stays the current state.
        self.gamma.copy_from(&gamma0);
        self.w.copy_from_slice(&w0);
        let [p, q, r]: [[Solution; 2]; 3] = pairs.try_into().expect("three axes");
        Ok((base, [p, q, r]))
    }

    /// `(dV/d(omega_k / V)) gamma` for k = x, y, z at the freestream direction `u_air` and
    /// normalized rates `omega_n = omega / V`: per axis, the change of the induced velocity at
    /// each control point (see [`Self::solve_rate_pairs`]). Under a mirror-symmetric condition
    /// only the computed columns are evaluated: a column `m(j) > j` stands for its mirror too,
    /// `dV_k(m(i), m(j)) = t_k R dV_k(i, j)` (`R = diag(1, -1, 1)` as in [`mirror_columns`],
    /// `t = (-1, 1, -1)` the parity of the rates, a pseudovector).
    fn rate_influence_times(
        &self,
        u_air: V3,
        omega_n: V3,
        ref_point: V3,
        gamma: &DVector<f64>,
    ) -> [Vec<V3>; 3] {
        let dirs = self.leg_directions(u_air, omega_n, ref_point);
        let ddirs = self.direction_derivatives(|k, eps| {
            self.leg_directions(u_air, omega_n + eps * V3::ith(k, 1.0), ref_point)
        });
        // The derivatives along the roll and yaw rates turn the legs about the reference point:
        // mirror-symmetric only with it in the plane y = 0 (a CG's y is rounding).
        let symmetric = u_air.y == 0.0
            && omega_n.x == 0.0
            && omega_n.z == 0.0
            && ref_point.y.abs() <= IN_PLANE_Y;
        let mirror = self.mirror.as_deref().filter(|_| symmetric);
        let ne = self.elements.len();
        let dirs0 = self.zero_rate_directions(u_air);
        let parity = [-1.0, 1.0, -1.0];
        // Two column ranges, one task each on the current rayon pool, summed (the sum's order
        // is fixed, so the result does not depend on the pool).
        let part = |columns: std::ops::Range<usize>| {
            let mut out: [Vec<V3>; 3] = std::array::from_fn(|_| vec![V3::zeros(); ne]);
            let dirs = (&dirs[..], &dirs0[..]);
            self.influence_derivative(dirs, &ddirs, mirror, columns, |i, j, dv| {
                for k in 0..3 {
                    out[k][i] += dv[k] * gamma[j];
                }
                if let Some(m) = mirror.filter(|m| m[j] > j) {
                    for k in 0..3 {
                        out[k][m[i]] += reflect_y(dv[k] * (parity[k] * gamma[m[j]]));
                    }
                }
            });
            out
        };
        let split = balanced_split(ne, |j| !is_mirrored(mirror, j));
        let (mut out, rest) = rayon::join(|| part(0..split), || part(split..ne));
        for (o, r) in out.iter_mut().zip(&rest) {
            for (a, b) in o.iter_mut().zip(r) {
                *a += b;
            }
        }
        out
    }

    /// The derivatives of every leg direction with respect to three parameters, from `dirs(k, eps)`
    /// (the leg directions with parameter k changed by eps): a central difference of the
    /// (per-joint, cheap) direction function with step 1e-6, which covers every wake model's
    /// projection (error ~1e-10 relative). `[chain][parameter]`.
    fn direction_derivatives(
        &self,
        dirs: impl Fn(usize, f64) -> Vec<LegDirs>,
    ) -> Vec<[LegDirs; 3]> {
        const EPS: f64 = 1e-6;
        let d: Vec<(Vec<LegDirs>, Vec<LegDirs>)> =
            (0..3).map(|k| (dirs(k, EPS), dirs(k, -EPS))).collect();
        (0..self.elements.len())
            .map(|j| {
                std::array::from_fn(|k| {
                    let (p, m) = (d[k].0[j], d[k].1[j]);
                    ((p.0 - m.0) / (2.0 * EPS), (p.1 - m.1) / (2.0 * EPS))
                })
            })
            .collect()
    }

    /// `dV/dx_k = sum_legs (d v_leg / d u) (d u / d x_k)` for the three parameters of `ddirs`
    /// (leg directions `dirs`, their derivatives `ddirs[chain][k]`), by the analytic derivative
    /// of the leg kernel ([`leg_velocity_derivative`]); free air (the bound and joint segments
    /// do not depend on the legs). Each contribution to entry `(i, j)` goes to
    /// `sink(i, j, [dV_0, dV_1, dV_2](i, j))` (an entry may come in parts: the near wake's
    /// correction after the legs), for the columns in `columns`; with `mirror`, only those
    /// that are not mirrored.
    fn influence_derivative(
        &self,
        (dirs, dirs0): (&[LegDirs], &[LegDirs]),
        ddirs: &[[LegDirs; 3]],
        mirror: Option<&[usize]>,
        columns: std::ops::Range<usize>,
        mut sink: impl FnMut(usize, usize, &[V3; 3]),
    ) {
        let ne = self.elements.len();
        // Other surfaces' rows carry a shared joint's derivatives over (see build_influence).
        let mut carry = LegCarry::new(ne);
        for j in columns.filter(|&j| !is_mirrored(mirror, j)) {
            let (u0, u1) = dirs[j];
            let du0 = ddirs[j].map(|d| d.0);
            let du1 = ddirs[j].map(|d| d.1);
            let joint = |k: usize, e: usize| {
                let (c, d) = (&self.geometry[k].chain, dirs[k]);
                if e == 0 {
                    (c.j0, d.0, ddirs[k].map(|d| d.0))
                } else {
                    (c.j1, d.1, ddirs[k].map(|d| d.1))
                }
            };
            let shared = carry.shared(self, j, joint);
            let (c, sj) = (self.geometry[j].chain, self.geometry[j].surface);
            for i in 0..ne {
                let p = self.elements[i].control_point;
                let [b, a] = if self.geometry[i].surface == sj {
                    let (chain, core) = self.chain_seen(i, j);
                    [
                        leg_velocity_derivative(p - chain.j0, u0, core, &du0),
                        leg_velocity_derivative(p - chain.j1, u1, core, &du1),
                    ]
                } else {
                    let core = self.cores[sj];
                    carry.legs(i, shared, |end| {
                        let (joint, u, du) = if end == 0 {
                            (c.j0, u0, &du0)
                        } else {
                            (c.j1, u1, &du1)
                        };
                        leg_velocity_derivative(p - joint, u, core, du)
                    })
                };
                sink(i, j, &std::array::from_fn(|k| a[k] - b[k]));
            }
            let core = self.cores[self.geometry[j].surface];
            for (i, p, s0, s1) in self.near_pairs(j, dirs0) {
                let [f0, f1] = &self.fans[j];
                let a = fan_leg_excess_derivative(p, f1, s1, u1, core, &du1);
                let b = fan_leg_excess_derivative(p, f0, s0, u0, core, &du0);
                sink(
                    i,
                    j,
                    &std::array::from_fn(|k| s1.spread * a[k] - s0.spread * b[k]),
                );
            }
            carry.next(j);
        }
    }

    /// Solves at `c` (checked) with the influence `idx` (a cache entry); `warm`: a start for Gamma and a
    /// factored matrix to iterate with instead of the linearized start (borrowed: a warm solve
    /// that keeps it copies no matrix). A remembered solution ([`Self::remembered_start`]) that
    /// already meets the tolerance is taken first. Returns the solution and the last
    /// factorization used (none when the remembered start was taken: [`Self::newton_lu`]
    /// factors one where a caller needs it).
    fn solve_at<'a>(
        &mut self,
        c: &FlightCondition,
        idx: usize,
        warm: Option<(&DVector<f64>, &'a Lu)>,
    ) -> Result<(Solution, Option<Cow<'a, Lu>>), LiftingLineError> {
        let (sa, ca) = c.alpha.sin_cos();
        let (sb, cb) = c.beta.sin_cos();
        let v_air = -c.airspeed * V3::new(ca * cb, sb, sa * cb);
        let ref_point = V3::from(c.reference_point);
        let omega = V3::from(c.rates);
        let ne = self.elements.len();
        for i in 0..ne {
            self.v_inf[i] = v_air - omega.cross(&(self.elements[i].control_point - ref_point));
        }
        let scale = (0..ne)
            .map(|i| 0.5 * self.v_inf[i].norm_squared() * self.elements[i].area)
            .fold(0.0, f64::max);
        if scale.is_nan() || scale <= 0.0 {
            return Err(LiftingLineError::Input("zero local freestream".into()));
        }
        let key = solution_key(v_air, omega, ref_point, &c.ground);
        if self.remembered_start(&key, (v_air, omega, ref_point), c.ground.is_some()) {
            self.residual(idx);
            let rel = self.rhs.amax() / scale;
            if rel <= self.options.tolerance {
                return Ok((self.loads(c, v_air, 0, rel), None));
            }
        }
        let mut kvec = vec![V3::zeros(); ne];
        let mut diag = vec![0.0; ne];
        let mut lu = match warm {
            Some((gamma, lu)) => {
                self.gamma.copy_from(gamma);
                Cow::Borrowed(lu)
            }
            None => Cow::Owned(self.linearized_start(idx, &mut kvec, &mut diag)?),
        };

        // Newton, reusing the factored Jacobian while it contracts the residual fast (the
        // nonlinearity is mild: the linearized system's matrix is close to the Jacobian), and
        // refactoring only when it does not: most solves then need one factorization.
        self.residual(idx);
        let mut rel = self.rhs.amax() / scale;
        let mut iterations = 0;
        let mut fresh = false;
        while rel > self.options.tolerance {
            if iterations < self.options.max_iterations && !fresh {
                iterations += 1;
                self.rhs.neg_mut();
                if lu.solve_mut(&mut self.rhs) && self.rhs.iter().all(|g| g.is_finite()) {
                    self.step.copy_from(&self.rhs);
                    self.gamma.axpy(1.0, &self.step, 1.0);
                    self.residual(idx);
                    let new_rel = self.rhs.amax() / scale;
                    if new_rel <= 0.1 * rel {
                        rel = new_rel;
                        continue;
                    }
                    // Too slow (or growing): undo, and take full Newton steps from here.
                    self.gamma.axpy(-1.0, &self.step, 1.0);
                    self.residual(idx);
                }
                fresh = true;
                continue;
            }
            if iterations >= self.options.max_iterations {
                return Err(LiftingLineError::NotConverged {
                    iterations,
                    residual: rel,
                });
            }
            iterations += 1;
            lu = Cow::Owned(self.newton_lu(idx, &mut kvec, &mut diag)?);
            // rhs holds R; the step solves J d = -R.
            self.rhs.neg_mut();
            if !lu.solve_mut(&mut self.rhs) || self.rhs.iter().any(|g| !g.is_finite()) {
                return Err(LiftingLineError::Singular("Newton Jacobian".into()));
            }
            // Damped step: halve while the residual grows (protects far-from-linear starts).
            self.step.copy_from(&self.rhs);
            let mut lambda = 1.0;
            loop {
                self.gamma.axpy(lambda, &self.step, 1.0);
                self.residual(idx);
                let new_rel = self.rhs.amax() / scale;
                if new_rel < rel || lambda < 1e-3 || new_rel <= self.options.tolerance {
                    rel = new_rel;
                    break;
                }
                self.gamma.axpy(-lambda, &self.step, 1.0);
                lambda *= 0.5;
            }
        }
        if self.recent.len() >= RECENT_SOLUTIONS {
            self.recent.remove(0);
        }
        self.recent.push((key, self.gamma.clone()));
        Ok((self.loads(c, v_air, iterations, rel), Some(lu)))
    }

    /// Sets Gamma to a remembered solution of this condition, or to the mirror image of one of
    /// its mirror condition (y -> -y: freestream and reference point reflected, the rates a
    /// pseudovector, `(p, q, r) -> (-p, q, -r)`; an element's circulation is its mirror
    /// element's, negated on an element that is its own mirror, a fin in the plane). True if
    /// one was found: the caller checks its residual (a cambered fin, say, is not mirror-
    /// symmetric however its geometry is).
    fn remembered_start(
        &mut self,
        key: &[u64],
        (v_air, omega, ref_point): (V3, V3, V3),
        ground: bool,
    ) -> bool {
        if let Some((_, g)) = self.recent.iter().rev().find(|(k, _)| k[..] == key[..]) {
            self.gamma.copy_from(g);
            return true;
        }
        let Some(map) = self.mirror.as_deref().filter(|_| !ground) else {
            return false;
        };
        let r = reflect_y;
        let mirrored = solution_key(r(v_air), -r(omega), r(ref_point), &None);
        let Some((_, g)) = self.recent.iter().rev().find(|(k, _)| *k == mirrored) else {
            return false;
        };
        for (j, &m) in map.iter().enumerate() {
            self.gamma[j] = if m == j { -g[m] } else { g[m] };
        }
        true
    }

    /// The Newton Jacobian at the current Gamma (whose residual `self.w` holds), factored.
    fn newton_lu(
        &mut self,
        idx: usize,
        kvec: &mut [V3],
        diag: &mut [f64],
    ) -> Result<Lu, LiftingLineError> {
        for i in 0..self.elements.len() {
            let e = &self.elements[i];
            let w = self.w[i];
            let cr = w.cross(&e.dl);
            let g = cr.norm();
            let wa = w.dot(&e.a);
            let wn = w.dot(&e.n);
            let alpha = wn.atan2(wa);
            let cl = e.cl(alpha);
            let wp = e.lift_velocity(w);
            let den = wa * wa + wn * wn;
            if !(g > 0.0 && den > 0.0) {
                return Err(LiftingLineError::Singular(
                    "local velocity along the span or zero".into(),
                ));
            }
            diag[i] = g;
            kvec[i] = self.gamma[i] * e.dl.cross(&cr) / g
                - e.area * cl * wp
                - 0.5 * wp.norm_squared() * e.area * e.airfoil.cl_alpha * (wa * e.n - wn * e.a)
                    / den;
        }
        let v = &self.cache[idx].v;
        assemble(&mut self.jac, v, kvec, diag);
        Ok(Lu::new(&self.jac))
    }

    /// The factorization a warm start needs: the one a solve used, else the Newton Jacobian at
    /// the remembered solution it took.
    fn owned_lu(&mut self, lu: Option<Cow<'_, Lu>>, idx: usize) -> Result<Lu, LiftingLineError> {
        match lu {
            Some(lu) => Ok(lu.into_owned()),
            None => {
                let ne = self.elements.len();
                self.newton_lu(idx, &mut vec![V3::zeros(); ne], &mut vec![0.0; ne])
            }
        }
    }

    /// The linearized start (see [`Self::solve`]): sets Gamma, returns the factored matrix.
    fn linearized_start(
        &mut self,
        idx: usize,
        kvec: &mut [V3],
        diag: &mut [f64],
    ) -> Result<Lu, LiftingLineError> {
        let ne = self.elements.len();
        for i in 0..ne {
            let e = &self.elements[i];
            let vi = self.v_inf[i];
            let vn = vi.norm();
            let vp = e.lift_velocity(vi).norm();
            let cla = e.airfoil.cl_alpha;
            diag[i] = vi.cross(&e.dl).norm();
            if diag[i].is_nan() || diag[i] <= 1e-9 * vn * e.dl.norm() {
                return Err(LiftingLineError::Singular(
                    "freestream along the bound vortex".into(),
                ));
            }
            kvec[i] = -0.5 * vp * e.area * cla * e.n;
            let a_inf = vi.dot(&e.n).atan2(vi.dot(&e.a));
            self.rhs[i] = 0.5 * vp * vp * e.area * e.cl(a_inf);
        }
        let v = &self.cache[idx].v;
        assemble(&mut self.jac, v, kvec, diag);
        let lu = Lu::new(&self.jac);
        self.gamma.copy_from(&self.rhs);
        if !lu.solve_mut(&mut self.gamma) || self.gamma.iter().any(|g| !g.is_finite()) {
            return Err(LiftingLineError::Singular("linearized system".into()));
        }
        Ok(lu)
    }

    /// Computes W_i into self.w and R_i into self.rhs; returns max |R_i|.
    fn residual(&mut self, idx: usize) -> f64 {
        let v = &self.cache[idx].v;
        let ne = self.elements.len();
        // W = V_inf + sum_c e_c (V_c Gamma): three matrix-vector products (contiguous columns).
        for c in 0..3 {
            matvec(&mut self.wc[c], &v[c], &self.gamma);
        }
        for i in 0..ne {
            self.w[i] = self.v_inf[i] + V3::new(self.wc[0][i], self.wc[1][i], self.wc[2][i]);
        }
        let mut mx: f64 = 0.0;
        for i in 0..ne {
            let e = &self.elements[i];
            let w = self.w[i];
            let alpha = w.dot(&e.n).atan2(w.dot(&e.a));
            let wp2 = e.lift_velocity(w).norm_squared();
            let r = w.cross(&e.dl).norm() * self.gamma[i] - 0.5 * wp2 * e.area * e.cl(alpha);
            self.rhs[i] = r;
            mx = mx.max(r.abs());
        }
        mx
    }

    fn loads(&self, c: &FlightCondition, v_air: V3, iterations: usize, rel: f64) -> Solution {
        let rho = c.density;
        let ref_point = V3::from(c.reference_point);
        let mut sf = vec![(V3::zeros(), V3::zeros()); self.names.len()];
        let mut inviscid = V3::zeros();
        let mut elements = Vec::with_capacity(self.elements.len());
        for (i, e) in self.elements.iter().enumerate() {
            let w = self.w[i];
            let g = self.gamma[i];
            let alpha = w.dot(&e.n).atan2(w.dot(&e.a));
            let cl = e.cl(alpha);
            // Section drag on the airfoil's own CL(alpha) and the whole velocity; section
            // moment on the in-plane dynamic pressure (MachUpX's swept-section model).
            let cl_airfoil = e.airfoil.cl_alpha * (alpha - e.airfoil.alpha_l0);
            let q_loc = 0.5 * rho * w.norm_squared() * e.area;
            let q_lift = 0.5 * rho * e.lift_velocity(w).norm_squared() * e.area;
            let f_inv = rho * g * w.cross(&e.dl);
            let cd = e.airfoil.cd0
                + e.airfoil.cd1 * cl_airfoil
                + e.airfoil.cd2 * cl_airfoil * cl_airfoil;
            let wn = w.norm();
            let f_drag = if wn > 0.0 {
                q_loc * cd * w / wn
            } else {
                V3::zeros()
            };
            let cm = e.airfoil.cm_l0 + e.airfoil.cm_alpha * (alpha - e.airfoil.alpha_l0);
            let f = f_inv + f_drag;
            let m = (e.control_point - ref_point).cross(&f) + q_lift * e.chord * cm * e.s;
            inviscid += f_inv;
            sf[e.surface].0 += f;
            sf[e.surface].1 += m;
            elements.push(ElementResult {
                gamma: g,
                alpha,
                cl,
                velocity: [w.x, w.y, w.z],
            });
        }
        let force: V3 = sf.iter().map(|x| x.0).sum();
        let moment: V3 = sf.iter().map(|x| x.1).sum();
        let (sa, ca) = c.alpha.sin_cos();
        let (sb, cb) = c.beta.sin_cos();
        let e_d = v_air / c.airspeed;
        let e_l = V3::new(sa, 0.0, -ca);
        let e_s = V3::new(-ca * sb, cb, -sa * sb);
        let r = &c.reference;
        let qs = 0.5 * rho * c.airspeed * c.airspeed * r.area;
        let coefficients = Coefficients {
            lift: force.dot(&e_l) / qs,
            drag: force.dot(&e_d) / qs,
            side: force.dot(&e_s) / qs,
            roll: moment.x / (qs * r.span),
            pitch: moment.y / (qs * r.chord),
            yaw: moment.z / (qs * r.span),
            induced_drag: inviscid.dot(&e_d) / qs,
        };
        Solution {
            force: force.into(),
            moment: moment.into(),
            coefficients,
            surfaces: self
                .names
                .iter()
                .zip(sf)
                .map(|(n, (f, m))| SurfaceLoads {
                    name: n.clone(),
                    force: f.into(),
                    moment: m.into(),
                })
                .collect(),
            elements,
            iterations,
            residual: rel,
        }
    }
}

/// `J_ij = delta_ij diag_i + sum_c k_i[c] v_c(i, j)`.
fn assemble(jac: &mut DMatrix<f64>, v: &[DMatrix<f64>; 3], k: &[V3], diag: &[f64]) {
    let ne = diag.len();
    for j in 0..ne {
        let (cx, cy, cz) = (v[0].column(j), v[1].column(j), v[2].column(j));
        let mut out = jac.column_mut(j);
        for i in 0..ne {
            out[i] = k[i].x * cx[i] + k[i].y * cy[i] + k[i].z * cz[i];
        }
        out[j] += diag[j];
    }
}

/// Ideal section: `CL = 2 pi alpha`, no section drag or moment.
pub fn ideal_airfoil() -> AirfoilData {
    AirfoilData {
        alpha_l0: 0.0,
        cl_alpha: 2.0 * PI,
        cm_l0: 0.0,
        cm_alpha: 0.0,
        cd0: 0.0,
        cd1: 0.0,
        cd2: 0.0,
        cl_max: f64::INFINITY,
        thickness: 0.12,
    }
}

/// Ground-effect ratios of a wing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundEffectRatios {
    /// `CL(h)/CL(inf)` at the same angle of attack.
    pub lift: f64,
    /// `CDi(h)/CDi(inf)` at the same CL, from `(CDi/CL^2)(h) / (CDi/CL^2)(inf)`
    /// (exact for a linear model; the Newton solution's nonlinearity at a few degrees is ~1e-4).
    pub induced_drag: f64,
}

/// Ground effect of a straight wing (no sweep, dihedral or twist) of span `b` [ft], area `S`
/// [ft^2] (aspect ratio `b^2/S`) and taper ratio `lambda` (`c_root = 2 S/(b (1 + lambda))`,
/// `c_tip = lambda c_root`) with ideal 2 pi sections, at angle of attack `alpha` [rad] and height
/// `h = h_over_b b` of the root quarter chord above a ground plane parallel to the freestream.
/// CDi is the near-field inviscid force `sum rho Gamma_i V_i x dl_i` along the freestream; with
/// the image system this equals the Trefftz-plane drag of the wing and its image (tested).
pub fn straight_wing_ground_effect(
    span: f64,
    area: f64,
    taper: f64,
    alpha: f64,
    h_over_b: f64,
    options: &LiftingLineOptions,
) -> Result<GroundEffectRatios, LiftingLineError> {
    Ok(straight_wing_ground_table(span, area, taper, alpha, &[h_over_b], options)?[0])
}

/// [`straight_wing_ground_effect`] at several heights `h/b`, sharing one lifting line and
/// its free-air solution.
pub fn straight_wing_ground_table(
    span: f64,
    area: f64,
    taper: f64,
    alpha: f64,
    heights_over_span: &[f64],
    options: &LiftingLineOptions,
) -> Result<Vec<GroundEffectRatios>, LiftingLineError> {
    use super::geometry::{Airfoil, Section};
    let ok = span > 0.0 && area > 0.0 && taper >= 0.0;
    if !ok || ![span, area, taper, alpha].iter().all(|x| x.is_finite()) {
        return Err(LiftingLineError::Input(
            "span and area must be > 0 and taper >= 0".into(),
        ));
    }
    if heights_over_span
        .iter()
        .any(|h| !(h.is_finite() && *h > 0.0))
    {
        return Err(LiftingLineError::Input("h/b must be > 0".into()));
    }
    let cr = 2.0 * area / (span * (1.0 + taper));
    let wing = Surface {
        name: "wing".into(),
        side: Side::Both,
        root_quarter_chord: [0.0; 3],
        mounting_angle: 0.0,
        sections: vec![Section {
            span: 0.5 * span,
            root_chord: cr,
            tip_chord: taper * cr,
            sweep: 0.0,
            dihedral: 0.0,
            root_twist: 0.0,
            tip_twist: 0.0,
            airfoil: Airfoil::Naca0012,
        }],
        is_main: true,
    };
    let mut opts = options.clone();
    opts.airfoil_override = Some(ideal_airfoil());
    let mut ll = LiftingLine::new(&[wing], opts)?;
    let mut cond = FlightCondition {
        airspeed: 1.0,
        alpha,
        beta: 0.0,
        rates: [0.0; 3],
        density: 1.0,
        reference_point: [0.0; 3],
        reference: Reference {
            area,
            span,
            chord: area / span,
        },
        ground: None,
    };
    let free = ll.solve(&cond)?.coefficients;
    let mut out = Vec::with_capacity(heights_over_span.len());
    for &h_over_b in heights_over_span {
        cond.ground = Some(Ground {
            height: h_over_b * span,
            normal: [-alpha.sin(), 0.0, alpha.cos()],
        });
        let near = ll.solve(&cond)?.coefficients;
        out.push(GroundEffectRatios {
            lift: near.lift / free.lift,
            induced_drag: (near.induced_drag / (near.lift * near.lift))
                / (free.induced_drag / (free.lift * free.lift)),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::near_wake::{fan, SPREAD};
    use super::*;

    /// A fan's sub-legs seen far downstream are the uniform vortex strip they stand for: unit
    /// circulation spread over `y` in `[a, b]` (the two control points), legs along `-x`, at
    /// `(y, z)` the 2D strip `v_y = (atan((y - a) / z) - atan((y - b) / z)) / (2 pi w)`,
    /// `v_z = -ln(((y - a)^2 + z^2) / ((y - b)^2 + z^2)) / (4 pi w)`, `w = b - a`. The midpoint
    /// rule of 8 sub-legs errs by about `(w / 8)^2 / (24 d^2)` at distance `d`, more close to
    /// the strip (measured 4.7e-4 to 6.5e-4 at points 1.25-1.8 widths from its centre): 1e-3
    /// allowed. The two Gauss sub-legs, used from 1 to 5 widths, err by about
    /// `w^4 / (180 d^4)` (1.3e-4 at 2.3 widths): measured 2.1e-4 at 2.25-2.3 widths, 1e-3
    /// allowed. The single leg at the node (0.1 off the strip's centre) is off by 5-11% at the
    /// near points and 4-7% at the far ones (checked, so the test bites).
    #[test]
    fn a_fan_far_downstream_is_a_uniform_strip() {
        let (a, b) = (-0.3, 0.5);
        let f = fan(
            V3::new(0.0, a, 0.0),
            V3::zeros(),
            V3::new(0.0, b, 0.0),
            V3::zeros(),
        );
        let u = -V3::x();
        let w = b - a;
        let near = [(1.5, 0.2), (-1.2, 0.4), (0.1, 1.0)];
        let far = [(1.9, 0.3), (-1.5, 0.9), (0.1, 1.8)];
        for (places, points) in [(&f.places[..], near), (&f.coarse[..], far)] {
            for (y, z) in points {
                let p = V3::new(-1e5, y, z);
                let single = leg_velocity(p - f.joint, u, Core::EXACT);
                let spread = fan_places_excess(p, &f, places, u, Core::EXACT) + single;
                let vy = (((y - a) / z).atan() - ((y - b) / z).atan()) / (2.0 * PI * w);
                let vz =
                    -(((y - a).powi(2) + z * z) / ((y - b).powi(2) + z * z)).ln() / (4.0 * PI * w);
                let exact = V3::new(0.0, vy, vz);
                let err = |v: V3| (v - exact).norm() / exact.norm();
                println!(
                    "{} places, ({y}, {z}): {:.2e}, single {:.2e}",
                    places.len(),
                    err(spread),
                    err(single)
                );
                assert!(
                    err(spread) < 1e-3,
                    "({y}, {z}): {spread:?} against {exact:?}"
                );
                assert!(
                    err(single) > 1e-2,
                    "({y}, {z}): the single leg {}",
                    err(single)
                );
            }
        }
    }

    /// A surface of the given sections (radians), root quarter chord at `root`.
    fn surface(name: &str, side: Side, root: [f64; 3], sections: &[(f64, f64, f64)]) -> Surface {
        Surface {
            name: name.into(),
            side,
            root_quarter_chord: root,
            mounting_angle: 0.02,
            sections: sections
                .iter()
                .map(|&(span, sweep, dihedral)| super::super::geometry::Section {
                    span,
                    root_chord: 0.5,
                    tip_chord: 0.4,
                    sweep,
                    dihedral,
                    root_twist: 0.0,
                    tip_twist: -0.02,
                    airfoil: super::super::geometry::Airfoil::Naca2412,
                })
                .collect(),
            is_main: name == "wing",
        }
    }

    /// The swept floor of `section_counts`: on a swept main-wing section no element is wider
    /// than `swept_element_width` mean chords (6 ft at 0.45 ft: 105 elements instead of 40, the
    /// widest 0.0898 ft against 0.09 allowed), an unswept section keeps the span rule, a tail
    /// gets no floor, and a planform that would need more is held to the budget (a 600 ft
    /// panel: 450 a half, not 10,472).
    #[test]
    fn swept_sections_are_resolved_to_their_chord() {
        let widest = |s: &Surface| -> (usize, f64) {
            let ll =
                LiftingLine::new(std::slice::from_ref(s), LiftingLineOptions::default()).unwrap();
            let right: Vec<&ElementGeometry> = ll.geometry.iter().filter(|g| !g.left).collect();
            (
                right.len(),
                right.iter().map(|g| g.length).fold(0.0, f64::max),
            )
        };
        let swept = surface("wing", Side::Both, [0.0; 3], &[(6.0, 0.3, 0.0)]);
        let (n, w) = widest(&swept);
        assert_eq!(n, 105);
        assert!(w <= 0.2 * 0.45 && w > 0.19 * 0.45, "{w}");
        let unswept = surface("wing", Side::Both, [0.0; 3], &[(6.0, 0.0, 0.0)]);
        assert_eq!(widest(&unswept).0, DEFAULT_ELEMENTS);
        let tail = surface("tail", Side::Both, [-2.0, 0.0, 0.0], &[(6.0, 0.3, 0.0)]);
        let span_rule = LiftingLineOptions::default().semispan_elements(0, &tail);
        assert_eq!(widest(&tail).0, span_rule);
        let hostile = surface("wing", Side::Both, [0.0; 3], &[(600.0, 0.3, 0.0)]);
        assert_eq!(
            widest(&hostile).0,
            super::super::discretize::SWEPT_HALF_BUDGET
        );
    }

    /// A two-section wing with sweep and dihedral changing at the break.
    fn two_section_wing() -> Surface {
        surface(
            "wing",
            Side::Both,
            [0.0; 3],
            &[(2.0, 0.1, 0.05), (1.5, 0.4, 0.2)],
        )
    }

    /// The two elements of a node see the same fan, bit for bit (so that equal circulations
    /// cancel there): at every interior node, every section break (sweep and dihedral change),
    /// the root of a two-sided surface; the tips and a one-sided root reflect the element's own
    /// control point through the node. On a two-section wing with dihedral, a tail and a fin.
    #[test]
    fn both_elements_of_a_node_see_the_same_fan() {
        let wing = two_section_wing();
        let tail = surface("tail", Side::Both, [-2.0, 0.0, 0.0], &[(0.8, 0.0, 0.0)]);
        let fin = surface(
            "fin",
            Side::Right,
            [-2.2, 0.0, 0.0],
            &[(0.7, 0.0, PI / 2.0)],
        );
        let surfaces = [wing, tail, fin];
        let options = LiftingLineOptions::default();
        let totals: Vec<usize> = (0..3)
            .map(|s| options.surface_element_total(s, &surfaces[s]))
            .collect();
        let ll = LiftingLine::new(&surfaces, options).unwrap();
        assert_eq!(totals.iter().sum::<usize>(), ll.len());
        let (mut shared, mut ends) = (0, 0);
        for (j, g) in ll.geometry.iter().enumerate() {
            for (end, node) in [(0, g.chain.p0), (1, g.chain.p1)] {
                let twin = ll.geometry.iter().enumerate().find(|(k, h)| {
                    *k != j && h.surface == g.surface && [h.chain.p0, h.chain.p1].contains(&node)
                });
                let f = &ll.fans[j][end];
                match twin {
                    Some((k, h)) => {
                        let e = if h.chain.p0 == node { 0 } else { 1 };
                        let t = &ll.fans[k][e];
                        assert_eq!(
                            (f.node, f.joint, f.places, f.width),
                            (t.node, t.joint, t.places, t.width)
                        );
                        shared += 1;
                    }
                    None => {
                        // Reflected: the fan is symmetric about the node along the line.
                        let mid = 0.5 * (f.places[0] + f.places[SPREAD - 1]);
                        assert!((mid - node).norm() < 1e-12, "end fan of {j} not centred");
                        ends += 1;
                    }
                }
            }
        }
        // Each surface of N elements: N - 1 shared nodes (the root of a two-sided one and the
        // break included), each seen from both its elements, and two ends (the tips; a fin's
        // root and tip).
        let expected: usize = totals.iter().map(|n| 2 * (n - 1)).sum();
        assert_eq!((shared, ends), (expected, 6));
    }

    /// A solve of the mirror condition of a remembered one (the other sideslip, the roll and
    /// yaw rates reversed) starts from the mirrored solution and takes it without an iteration
    /// when it meets the tolerance; with a cambered fin (in the plane, so the geometry has a
    /// mirror, but not its aerodynamics) the mirrored start misses the tolerance and Newton runs.
    /// Either way the solution is a cold solve's on a fresh lifting line, within 1e-10.
    #[test]
    fn a_mirror_condition_starts_from_the_mirrored_solution() {
        use super::super::geometry::Airfoil;
        for (airfoil, taken) in [(Airfoil::Naca0012, true), (Airfoil::Naca2412, false)] {
            let tail = surface("tail", Side::Both, [-2.0, 0.0, 0.0], &[(0.8, 0.0, 0.0)]);
            let mut fin = surface(
                "fin",
                Side::Right,
                [-2.2, 0.0, 0.0],
                &[(0.7, 0.0, PI / 2.0)],
            );
            fin.mounting_angle = 0.0;
            fin.sections[0].tip_twist = 0.0;
            fin.sections[0].airfoil = airfoil;
            let surfaces = [two_section_wing(), tail, fin];
            let options = LiftingLineOptions {
                elements_per_semispan: 12,
                ..Default::default()
            };
            let cond = |sign: f64| FlightCondition {
                airspeed: 20.0,
                alpha: 0.08,
                beta: sign * 0.05,
                rates: [sign * 0.3, 0.1, -sign * 0.2],
                density: 0.002,
                reference_point: [-0.3, 0.0, -0.05],
                reference: Reference::from_main_wing(&surfaces).unwrap(),
                ground: None,
            };
            let mut ll = LiftingLine::new(&surfaces, options.clone()).unwrap();
            assert!(ll.mirror.is_some());
            assert!(ll.solve(&cond(1.0)).unwrap().iterations > 0);
            let mirrored = ll.solve(&cond(-1.0)).unwrap();
            assert_eq!(mirrored.iterations == 0, taken, "{airfoil:?}");
            let cold = LiftingLine::new(&surfaces, options)
                .unwrap()
                .solve(&cond(-1.0))
                .unwrap();
            let (a, b) = (mirrored.coefficients, cold.coefficients);
            for (x, y) in a.as_array().into_iter().zip(b.as_array()) {
                assert!(
                    (x - y).abs() <= 1e-10 * y.abs().max(1e-3),
                    "{airfoil:?}: {x} {y}"
                );
            }
        }
    }

    /// The two column ranges of [`fill_columns_parallel`] hold half of the computed columns
    /// each and together write every computed column once, at its own place: each entry is
    /// set to a code of its row and column, and read back from the three matrices.
    #[test]
    fn parallel_columns_write_each_column_once_in_place() {
        // Computed: 0..4 and 8..10 of 12 (a mirror's pattern); 3 in each half.
        let computed = |j: usize| j < 4 || (8..10).contains(&j);
        assert_eq!(balanced_split(12, computed), 3);
        assert_eq!(balanced_split(5, |_| true), 2);
        assert_eq!(balanced_split(3, |_| false), 0);
        let (rows, n) = (7, 12);
        let mut v: [DMatrix<f64>; 3] =
            std::array::from_fn(|_| DMatrix::from_element(rows, n, -1.0));
        fill_columns_parallel(&mut v, computed, |range, out| {
            for j in range.filter(|&j| computed(j)) {
                for i in 0..rows {
                    let code = (100 * j + i) as f64;
                    out.set(i, j, V3::new(code, code + 0.25, code + 0.5));
                    out.add(i, j, V3::new(1.0, 1.0, 1.0));
                }
            }
        });
        for j in 0..n {
            for i in 0..rows {
                let want = |c: usize| match computed(j) {
                    true => (100 * j + i) as f64 + 0.25 * c as f64 + 1.0,
                    false => -1.0,
                };
                for (c, m) in v.iter().enumerate() {
                    assert_eq!(m[(i, j)], want(c), "entry ({i}, {j}) of matrix {c}");
                }
            }
        }
    }

    /// The mirrored columns equal the computed ones ([`mirror_columns`]): on a two-section wing
    /// with dihedral, a tail and a fin in the symmetry plane (near wake on), the bound matrices,
    /// the influence at 5 deg with a pitch rate and its three rate derivatives, each filled
    /// from the mirror, agree with every column computed directly within 1e-12 of the matrix's
    /// largest entry (rounding: the mirrored geometry is the right half's with y negated, the
    /// fin's y is cos(90 deg) = 6e-17 of its span). A sign error would be off by twice the
    /// entry, and a wrong map by the entries' spread. The rate derivatives are compared as
    /// their products with a circulation (the only form the solver forms).
    #[test]
    fn mirrored_columns_are_the_computed_ones() {
        let wing = two_section_wing();
        let tail = surface("tail", Side::Both, [-2.0, 0.0, 0.0], &[(0.8, 0.0, 0.0)]);
        let mut fin = surface(
            "fin",
            Side::Right,
            [-2.2, 0.0, 0.0],
            &[(0.7, 0.0, PI / 2.0)],
        );
        // A twisted or mounted fin leans out of the plane: no mirror then.
        let surfaces = [wing, tail, fin.clone()];
        let twisted = LiftingLine::new(&surfaces, LiftingLineOptions::default()).unwrap();
        assert!(twisted.mirror.is_none());
        fin.mounting_angle = 0.0;
        fin.sections[0].tip_twist = 0.0;
        let surfaces = [surfaces[0].clone(), surfaces[1].clone(), fin];
        let ll = LiftingLine::new(&surfaces, LiftingLineOptions::default()).unwrap();
        assert!(ll.mirror.is_some());
        let mut full = ll.clone();
        full.mirror = None;
        let ne = ll.len();
        let close = |a: &[DMatrix<f64>; 3], b: &[DMatrix<f64>; 3], what: &str| {
            for c in 0..3 {
                let scale = b[c].amax();
                let err = (&a[c] - &b[c]).amax();
                assert!(err <= 1e-12 * scale, "{what}[{c}]: {err:e} of {scale:e}");
            }
        };
        // The bound matrices against a direct evaluation of every pair.
        let mut direct = ll.bound.clone();
        for j in 0..ne {
            for i in 0..ne {
                let (chain, core) = ll.chain_seen(i, j);
                let v = chain_fixed_velocity(ll.elements[i].control_point, &chain, i == j, core);
                for c in 0..3 {
                    direct[c][(i, j)] = v[c];
                }
            }
        }
        close(&ll.bound, &direct, "bound");
        let alpha: f64 = 0.087;
        let u = -V3::new(alpha.cos(), 0.0, alpha.sin());
        let omega = V3::new(0.0, 0.02, 0.0);
        let dirs = ll.leg_directions(u, omega, V3::new(-0.3, 0.0, 0.05));
        let mut sym = ll.bound.clone();
        let mut all = ll.bound.clone();
        ll.build_influence(u, &dirs, None, true, &mut sym);
        full.build_influence(u, &dirs, None, true, &mut all);
        close(&sym, &all, "influence");
        // The rate derivatives' products with a circulation that is not symmetric (so that a
        // wrong sign or map in the mirrored columns' share shows), every column computed against
        // half of them standing for their mirrors.
        let gamma = DVector::from_fn(ne, |j, _| 1.0 + 0.37 * j as f64 - 0.002 * (j * j) as f64);
        let close_products = |a: &[Vec<V3>; 3], b: &[Vec<V3>; 3], what: &str| {
            for k in 0..3 {
                let scale = b[k].iter().map(|v| v.amax()).fold(0.0, f64::max);
                let err = a[k]
                    .iter()
                    .zip(&b[k])
                    .map(|(x, y)| (x - y).amax())
                    .fold(0.0, f64::max);
                assert!(
                    scale > 0.0 && err <= 1e-12 * scale,
                    "{what} {k}: {err:e} of {scale:e}"
                );
            }
        };
        let on = V3::new(-0.3, 0.0, 0.05);
        close_products(
            &ll.rate_influence_times(u, omega, on, &gamma),
            &full.rate_influence_times(u, omega, on, &gamma),
            "rate derivative times gamma",
        );
        // A reference point off the plane: the roll and yaw derivatives are not symmetric, and
        // the mirror must not be used.
        let off = V3::new(-0.3, 0.4, 0.05);
        close_products(
            &ll.rate_influence_times(u, omega, off, &gamma),
            &full.rate_influence_times(u, omega, off, &gamma),
            "rate derivative times gamma, reference off the plane",
        );
        // A condition with sideslip and all three rates, then its mirror image, which the
        // cache fills from the first; against the mirror built directly. The first entry is
        // doubled before the mirror is asked for, so that a direct build (the mirror's lookup
        // missed) fails the comparison with twice the direct mirror.
        let (mut ll, v_air, omega, r_ref) = (
            ll.clone(),
            -V3::new(0.99, 0.05, 0.087),
            V3::new(0.1, 0.02, -0.05),
            V3::new(-0.3, 0.01, 0.05),
        );
        let r = reflect_y;
        let first = ll.influence_index(v_air, omega, &None, r_ref);
        for m in ll.cache[first].v.iter_mut() {
            *m *= 2.0;
        }
        let k = ll.influence_index(r(v_air), -r(omega), &None, r(r_ref));
        let d = full.influence_index(r(v_air), -r(omega), &None, r(r_ref));
        assert_eq!(ll.cache.len(), 2);
        let twice = full.cache[d].v.clone().map(|m| m * 2.0);
        close(&ll.cache[k].v, &twice, "mirrored condition");
    }

    /// Under [`WakeModel::BodyX`] one influence matrix serves every condition (its cache key has
    /// no direction), so the near wake's weights must not depend on the freestream there: a
    /// solve after another at a different angle equals a fresh one.
    #[test]
    fn body_x_legs_give_the_same_answer_in_any_order() {
        let wing = two_section_wing();
        let tail = surface("tail", Side::Both, [-2.0, 0.0, 0.05], &[(0.8, 0.0, 0.0)]);
        let options = LiftingLineOptions {
            wake: WakeModel::BodyX,
            ..Default::default()
        };
        let surfaces = [wing, tail];
        let cond = |alpha: f64| FlightCondition {
            airspeed: 20.0,
            alpha,
            beta: 0.0,
            rates: [0.0; 3],
            density: 0.002,
            reference_point: [0.0; 3],
            reference: Reference::from_main_wing(&surfaces).unwrap(),
            ground: None,
        };
        let mut after = LiftingLine::new(&surfaces, options.clone()).unwrap();
        after.solve(&cond(-0.2)).unwrap();
        let a = after.solve(&cond(0.2)).unwrap().coefficients;
        let mut fresh = LiftingLine::new(&surfaces, options).unwrap();
        let b = fresh.solve(&cond(0.2)).unwrap().coefficients;
        assert!(
            (a.lift - b.lift).abs() < 1e-12 * b.lift.abs(),
            "{a:?} against {b:?}"
        );
        assert!(
            (a.pitch - b.pitch).abs() < 1e-12 * b.pitch.abs().max(1e-3),
            "{a:?} against {b:?}"
        );
    }
}
