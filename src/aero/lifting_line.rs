//! Numerical lifting line (Phillips & Snyder, "Modern Adaptation of Prandtl's Classic
//! Lifting-Line Theory", J. Aircraft 37(4), 2000; Phillips, *Mechanics of Flight* 2nd ed. §1.9).
//!
//! Body axes x forward, y right, z down; ft, s, slug, lbf, rad (see [`super::geometry`]).
//!
//! Model summary:
//! - Each surface half is split into horseshoe vortices. Node positions are cosine-clustered
//!   over the *whole* semispan of the surface, `eta_k = L (1 - cos(k pi / N)) / 2`, `k = 0..=N`,
//!   where `eta` is the arc length of the quarter-chord line projected on the y-z plane and `L`
//!   the semispan; control points sit at the midpoint in the cosine parameter,
//!   `eta = L (1 - cos((k + 1/2) pi / N)) / 2`. Sections are only used to look up the geometry at a
//!   given `eta`, so splitting a surface into collinear sections with the same linear chord/twist
//!   does not move a single node (results agree to round-off). An element that straddles a
//!   section boundary where the quarter-chord line bends (sweep/dihedral break) gets a bent
//!   bound vortex (a polyline through the break point); its area is the exact integral of the
//!   piecewise-linear chord.
//! - Trailing legs leave each node along the freestream projected perpendicular to the local
//!   span (default [`WakeModel::Constrained`]; the two root nodes of a two-sided surface share the
//!   symmetry-plane projection), along the raw freestream (Phillips-Snyder) or along body -x.
//! - Bound segments always carry the vortex core below (collinear segments are unaffected; it
//!   removes the log(N) growth from the other arm of a dihedral/sweep break).
//! - Near-leg trap: interactions between *different* surfaces use a Scully (Vatistas n = 1)
//!   vortex core: every filament's Biot-Savart kernel `1/h^2` (h = distance from the filament's
//!   line) becomes `1/(h^2 + delta^2)`. The induced velocity is then finite everywhere and tends
//!   to zero on the filament (as for a real viscous core), so a control point sitting on or next to
//!   another surface's trailing leg (the fin root in the horizontal tail's root legs, which share
//!   a point) sees a bounded, smooth velocity instead of a `1/h` spike. Within one surface the
//!   kernel is the exact singular one: control points lie between that surface's own legs by
//!   construction and a core there would bias the converged solution near the tips.
//! - At each control point the nonlinear Phillips-Snyder equation
//!   `|V_i x dl_i| Gamma_i = 1/2 |V_i|^2 dA_i CL_i(alpha_i)` is solved by Newton's method with
//!   the analytic Jacobian, starting from the linearized solution.

use super::geometry::{AirfoilData, Side, Surface};
use nalgebra::{DMatrix, DVector, Vector3};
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

/// Direction of the trailing vortex legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WakeModel {
    /// Along the freestream projected on the plane perpendicular to the local spanwise axis
    /// `s0 = (0, cos(dihedral), -sin(dihedral))` of the node's section (mirrored on the left half):
    /// `u_k = (u - (u.s0) s0)/|...|`. Keeps every trailing leg perpendicular to its bound vortex, as
    /// classical lifting-line theory assumes; with a leg that is oblique to the bound line (dihedral
    /// at alpha != 0, any wing in sideslip), the legs next to a control point add an odd
    /// `(u.s)/distance` term that makes the discrete sum grow like log(N) (measured: Cl_beta of the
    /// baseline drifts 4% per doubling of N with `Freestream`, see the tests).
    #[default]
    Constrained,
    /// Along the freestream velocity (air velocity relative to the aircraft, rotation excluded),
    /// as in Phillips & Snyder. The influence matrix then depends on alpha and beta; it is cached.
    Freestream,
    /// Along body -x: one influence matrix serves every flight condition.
    BodyX,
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
    /// Horseshoe vortices per surface half (default 20, see the crate report for convergence).
    pub elements_per_semispan: usize,
    /// Per-surface override of `elements_per_semispan`, indexed like the surface slice
    /// (missing or `None` entries use the default).
    pub surface_elements: Vec<Option<usize>>,
    /// Trailing-leg direction.
    pub wake: WakeModel,
    /// Cross-surface vortex core radius as a fraction of the shedding surface's mean chord
    /// (`delta = core_fraction * S_half / span_half`). Default 0.1.
    pub core_fraction: f64,
    /// If set, every section uses these airfoil data instead of the handout table (idealized
    /// studies and tests, e.g. a 2 pi lift slope).
    pub airfoil_override: Option<AirfoilData>,
    /// Newton tolerance on the relative residual `max_i |R_i| / max_i (1/2 |V_inf,i|^2 dA_i)`.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// Number of influence matrices (per wake direction and ground) kept.
    pub cache_size: usize,
}

impl Default for LiftingLineOptions {
    fn default() -> Self {
        LiftingLineOptions {
            elements_per_semispan: 20,
            surface_elements: Vec::new(),
            wake: WakeModel::Constrained,
            core_fraction: 0.1,
            airfoil_override: None,
            tolerance: 1e-12,
            max_iterations: 30,
            cache_size: 8,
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
    /// Chord at the control point [ft].
    pub chord: f64,
    /// Planform area of the element `dA = integral of c d(eta)` [ft^2].
    pub area: f64,
    /// Chordwise unit vector, leading edge to trailing edge, including twist + mounting.
    pub a: V3,
    /// Section normal ("up" of the airfoil), including twist + mounting.
    pub n: V3,
    /// Spanwise unit vector `s = n x a` (positive nose-up moment axis).
    pub s: V3,
    /// Airfoil data of the section.
    pub airfoil: AirfoilData,
    /// First and last node indices (`node_a` -> `node_b` along `dl`).
    node_a: usize,
    node_b: usize,
    /// Range of this element's bound polyline in `LiftingLine::points`.
    points: (usize, usize),
}

#[derive(Debug, Clone)]
struct Node {
    position: V3,
    surface: usize,
    /// Spanwise axis s0 of the node's section (for the constrained wake).
    span_dir: V3,
}

#[derive(Debug, Clone)]
struct InfluenceEntry {
    key: [u64; 8],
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
    nodes: Vec<Node>,
    points: Vec<V3>,
    /// Core radius squared per surface [ft^2].
    core2: Vec<f64>,
    /// Bound-vortex influence (free air, geometry only), components x, y, z.
    bound: [DMatrix<f64>; 3],
    options: LiftingLineOptions,
    cache: Vec<InfluenceEntry>,
    // Work vectors (reused between solves: no allocation in the Newton loop besides LU).
    v_inf: Vec<V3>,
    w: Vec<V3>,
    gamma: DVector<f64>,
    rhs: DVector<f64>,
    jac: DMatrix<f64>,
    step: DVector<f64>,
    scratch_legs: Vec<V3>,
}

/// Semi-infinite vortex filament of unit strength starting at X, running along the unit vector
/// `u` to infinity, induced velocity at P with `r = P - X` [1/ft]:
/// `v = (u x r)(r + u.r) / (4 pi r (h^2 + delta^2))`, `h^2 = |u x r|^2`
/// (exact Biot-Savart `(u x r)/(4 pi r (r - u.r))` when `delta = 0`).
#[inline]
fn leg_velocity(r: V3, u: V3, delta2: f64) -> V3 {
    let rn = r.norm();
    if rn < 1e-14 {
        return V3::zeros();
    }
    let c = u.cross(&r);
    let h2 = c.norm_squared();
    if delta2 == 0.0 && h2 <= 1e-20 * rn * rn {
        // On the filament's line: zero upstream, principal value (zero) on it.
        return V3::zeros();
    }
    let a = u.dot(&r);
    // r + a without cancellation when a < 0.
    let rpa = if a >= 0.0 { rn + a } else { h2 / (rn - a) };
    c * (rpa / (4.0 * PI * rn * (h2 + delta2)))
}

/// Straight vortex segment of unit strength from A to B, induced velocity at P with
/// `r1 = P - A`, `r2 = P - B` [1/ft]:
/// `v = (r1 + r2)(r1 r2 - r1.r2)(r1 x r2) / (4 pi r1 r2 (|r1 x r2|^2 + delta^2 |B - A|^2))`,
/// which is Phillips' `(r1 + r2)(r1 x r2)/(4 pi r1 r2 (r1 r2 + r1.r2))` when `delta = 0`.
#[inline]
fn segment_velocity(r1: V3, r2: V3, delta2: f64) -> V3 {
    let n1 = r1.norm();
    let n2 = r2.norm();
    if n1 < 1e-14 || n2 < 1e-14 {
        return V3::zeros();
    }
    let c = r1.cross(&r2);
    let c2 = c.norm_squared();
    let p = n1 * n2;
    if delta2 == 0.0 && c2 <= 1e-20 * p * p {
        return V3::zeros();
    }
    let d = r1.dot(&r2);
    let pm = if d <= 0.0 { p - d } else { c2 / (p + d) };
    let l2 = (r1 - r2).norm_squared();
    c * ((n1 + n2) * pm / (4.0 * PI * p * (c2 + delta2 * l2)))
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Geometry of one surface half (right side) as a function of the spanwise coordinate eta.
struct HalfGeometry<'a> {
    surface: &'a Surface,
    /// Cumulative span at section starts, len = sections + 1.
    edges: Vec<f64>,
    /// Quarter-chord point at section starts.
    starts: Vec<V3>,
    dirs: Vec<V3>,
}

impl<'a> HalfGeometry<'a> {
    fn new(surface: &'a Surface) -> Result<Self, LiftingLineError> {
        let name = &surface.name;
        if surface.sections.is_empty() {
            return Err(LiftingLineError::Geometry(format!("{name}: no sections")));
        }
        if !finite3(&surface.root_quarter_chord) || !surface.mounting_angle.is_finite() {
            return Err(LiftingLineError::Geometry(format!(
                "{name}: non-finite root or mounting"
            )));
        }
        let mut edges = vec![0.0];
        let mut starts = vec![V3::from(surface.root_quarter_chord)];
        let mut dirs = Vec::new();
        for (k, s) in surface.sections.iter().enumerate() {
            let vals = [
                s.span,
                s.root_chord,
                s.tip_chord,
                s.sweep,
                s.dihedral,
                s.root_twist,
                s.tip_twist,
            ];
            if vals.iter().any(|x| !x.is_finite()) {
                return Err(LiftingLineError::Geometry(format!(
                    "{name} section {k}: non-finite value"
                )));
            }
            if s.span <= 0.0 {
                return Err(LiftingLineError::Geometry(format!(
                    "{name} section {k}: span must be > 0"
                )));
            }
            if s.root_chord < 0.0 || s.tip_chord < 0.0 || s.root_chord + s.tip_chord <= 0.0 {
                return Err(LiftingLineError::Geometry(format!(
                    "{name} section {k}: chord must be >= 0 and not zero at both ends"
                )));
            }
            if s.sweep.abs() >= 0.5 * PI - 1e-6 {
                return Err(LiftingLineError::Geometry(format!(
                    "{name} section {k}: sweep must be within +-90 deg"
                )));
            }
            let d = V3::new(-s.sweep.tan(), s.dihedral.cos(), -s.dihedral.sin());
            let last = *starts.last().unwrap_or(&V3::zeros());
            starts.push(last + s.span * d);
            dirs.push(d);
            edges.push(edges[k] + s.span);
        }
        Ok(HalfGeometry {
            surface,
            edges,
            starts,
            dirs,
        })
    }

    fn semispan(&self) -> f64 {
        *self.edges.last().unwrap_or(&0.0)
    }

    /// Section index and local span coordinate for eta.
    fn locate(&self, eta: f64) -> (usize, f64) {
        let m = self.dirs.len();
        for k in 0..m {
            if eta <= self.edges[k + 1] || k == m - 1 {
                return (
                    k,
                    (eta - self.edges[k]).clamp(0.0, self.surface.sections[k].span),
                );
            }
        }
        (0, 0.0)
    }

    fn point(&self, eta: f64) -> V3 {
        let (k, t) = self.locate(eta);
        self.starts[k] + t * self.dirs[k]
    }

    fn chord_twist(&self, eta: f64) -> (f64, f64, usize) {
        let (k, t) = self.locate(eta);
        let s = &self.surface.sections[k];
        let f = t / s.span;
        (
            s.root_chord + f * (s.tip_chord - s.root_chord),
            s.root_twist + f * (s.tip_twist - s.root_twist) + self.surface.mounting_angle,
            k,
        )
    }

    /// Exact integral of the piecewise-linear chord over [e0, e1].
    fn area(&self, e0: f64, e1: f64) -> f64 {
        let mut total = 0.0;
        for k in 0..self.dirs.len() {
            let lo = e0.max(self.edges[k]);
            let hi = e1.min(self.edges[k + 1]);
            if hi > lo {
                let s = &self.surface.sections[k];
                let c = |e: f64| {
                    s.root_chord + (e - self.edges[k]) / s.span * (s.tip_chord - s.root_chord)
                };
                total += 0.5 * (c(lo) + c(hi)) * (hi - lo);
            }
        }
        total
    }

    /// Bound polyline from e0 to e1 (break points where the quarter-chord line bends).
    fn polyline(&self, e0: f64, e1: f64, out: &mut Vec<V3>) {
        out.push(self.point(e0));
        for k in 1..self.dirs.len() {
            let e = self.edges[k];
            if e > e0 && e < e1 && (self.dirs[k] - self.dirs[k - 1]).norm() > 1e-13 {
                out.push(self.starts[k]);
            }
        }
        out.push(self.point(e1));
    }
}

fn mirror(v: V3) -> V3 {
    V3::new(v.x, -v.y, v.z)
}

fn cache_key(u: &V3, ground: &Option<Ground>) -> [u64; 8] {
    let mut k = [0u64; 8];
    k[0] = u.x.to_bits();
    k[1] = u.y.to_bits();
    k[2] = u.z.to_bits();
    if let Some(g) = ground {
        k[3] = 1;
        k[4] = g.height.to_bits();
        k[5] = g.normal[0].to_bits();
        k[6] = g.normal[1].to_bits();
        k[7] = g.normal[2].to_bits();
    }
    k
}

impl LiftingLine {
    /// Discretizes the surfaces (see the module docs) and computes the geometry-only
    /// bound-vortex influence.
    pub fn new(
        surfaces: &[Surface],
        options: LiftingLineOptions,
    ) -> Result<Self, LiftingLineError> {
        if surfaces.is_empty() {
            return Err(LiftingLineError::Geometry("no surfaces".into()));
        }
        if !(options.core_fraction >= 0.0 && options.core_fraction.is_finite()) {
            return Err(LiftingLineError::Input("core_fraction must be >= 0".into()));
        }
        if options.tolerance.is_nan() || options.tolerance <= 0.0 || options.max_iterations == 0 {
            return Err(LiftingLineError::Input(
                "tolerance must be > 0 and max_iterations >= 1".into(),
            ));
        }
        let mut elements = Vec::new();
        let mut nodes = Vec::new();
        let mut points = Vec::new();
        let mut core2 = Vec::new();
        let mut poly = Vec::new();
        for (si, surface) in surfaces.iter().enumerate() {
            let geo = HalfGeometry::new(surface)?;
            let n_el = options
                .surface_elements
                .get(si)
                .copied()
                .flatten()
                .unwrap_or(options.elements_per_semispan);
            if n_el == 0 {
                return Err(LiftingLineError::Input(format!(
                    "{}: zero elements",
                    surface.name
                )));
            }
            let semispan = geo.semispan();
            let half_area = geo.area(0.0, semispan);
            let delta = options.core_fraction * half_area / semispan;
            core2.push(delta * delta);
            let eta_node = |k: usize| 0.5 * semispan * (1.0 - (k as f64 * PI / n_el as f64).cos());
            let halves: &[bool] = if surface.side == Side::Both {
                &[false, true]
            } else {
                &[false]
            };
            for &left in halves {
                let node0 = nodes.len();
                for k in 0..=n_el {
                    let e = eta_node(k);
                    let p = geo.point(e);
                    let dih = surface.sections[geo.locate(e).0].dihedral;
                    // The root nodes of the two halves share a point and carry opposite leg
                    // strengths: give them one direction (in the symmetry plane) so that they
                    // cancel instead of forming a diverging vortex pair.
                    let s0 = if k == 0 && surface.side == Side::Both {
                        V3::y()
                    } else {
                        V3::new(0.0, dih.cos(), -dih.sin())
                    };
                    nodes.push(Node {
                        position: if left { mirror(p) } else { p },
                        surface: si,
                        span_dir: if left { mirror(s0) } else { s0 },
                    });
                }
                for k in 0..n_el {
                    let (e0, e1) = (eta_node(k), eta_node(k + 1));
                    let ec = 0.5 * semispan * (1.0 - ((k as f64 + 0.5) * PI / n_el as f64).cos());
                    let (chord, twist, sec) = geo.chord_twist(ec);
                    let area = geo.area(e0, e1);
                    if !(chord > 0.0 && area > 0.0) {
                        return Err(LiftingLineError::Geometry(format!(
                            "{}: element {k} has zero chord or area",
                            surface.name
                        )));
                    }
                    let dih = surface.sections[sec].dihedral;
                    let xh = V3::x();
                    let n0 = V3::new(0.0, -dih.sin(), -dih.cos());
                    let mut a = -twist.cos() * xh - twist.sin() * n0;
                    let mut n = twist.cos() * n0 - twist.sin() * xh;
                    let mut cp = geo.point(ec);
                    poly.clear();
                    geo.polyline(e0, e1, &mut poly);
                    let (na, nb);
                    let start = points.len();
                    if left {
                        a = mirror(a);
                        n = mirror(n);
                        cp = mirror(cp);
                        // Left half runs tip -> root so that dl points along s = n x a.
                        points.extend(poly.iter().rev().map(|p| mirror(*p)));
                        na = node0 + k + 1;
                        nb = node0 + k;
                    } else {
                        points.extend(poly.iter().copied());
                        na = node0 + k;
                        nb = node0 + k + 1;
                    }
                    let end = points.len();
                    let dl = points[end - 1] - points[start];
                    let airfoil = options
                        .airfoil_override
                        .unwrap_or_else(|| surface.sections[sec].airfoil.data());
                    elements.push(Element {
                        surface: si,
                        left,
                        span_coordinate: if left { -ec } else { ec },
                        control_point: cp,
                        dl,
                        chord,
                        area,
                        a,
                        n,
                        s: n.cross(&a),
                        airfoil,
                        node_a: na,
                        node_b: nb,
                        points: (start, end),
                    });
                }
            }
        }
        let ne = elements.len();
        let mut ll = LiftingLine {
            names: surfaces.iter().map(|s| s.name.clone()).collect(),
            bound: [
                DMatrix::zeros(ne, ne),
                DMatrix::zeros(ne, ne),
                DMatrix::zeros(ne, ne),
            ],
            scratch_legs: vec![V3::zeros(); nodes.len()],
            elements,
            nodes,
            points,
            core2,
            options,
            cache: Vec::new(),
            v_inf: vec![V3::zeros(); ne],
            w: vec![V3::zeros(); ne],
            gamma: DVector::zeros(ne),
            rhs: DVector::zeros(ne),
            jac: DMatrix::zeros(ne, ne),
            step: DVector::zeros(ne),
        };
        for i in 0..ne {
            for j in 0..ne {
                let v = ll.bound_velocity(i, j, None);
                for c in 0..3 {
                    ll.bound[c][(i, j)] = v[c];
                }
            }
        }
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

    /// Core radius squared between a filament of surface `from` and a control point of `to`.
    fn delta2(&self, from: usize, to: usize) -> f64 {
        if from == to {
            0.0
        } else {
            self.core2[from]
        }
    }

    /// Velocity at control point i of element j's bound polyline (unit strength), optionally of
    /// its image in the ground plane (mirror `m`: point -> point - 2 ((point - o).n) n).
    fn bound_velocity(&self, i: usize, j: usize, image: Option<(V3, V3)>) -> V3 {
        let p = self.elements[i].control_point;
        let ej = &self.elements[j];
        // Bound segments always carry the core (also within a surface): collinear segments
        // are unaffected (zero on their line either way), but at a dihedral/sweep break the
        // other arm's exact 1/distance velocity would make the result grow like log(N).
        let d2 = self.core2[ej.surface];
        let map = |x: V3| match image {
            Some((o, n)) => x - 2.0 * (x - o).dot(&n) * n,
            None => x,
        };
        let mut v = V3::zeros();
        let (s, e) = ej.points;
        for k in s..e - 1 {
            v += segment_velocity(p - map(self.points[k]), p - map(self.points[k + 1]), d2);
        }
        v
    }

    /// Full influence (bound + legs + images) for a wake direction and ground.
    fn build_influence(
        &mut self,
        u: V3,
        ground: &Option<Ground>,
        ref_point: V3,
    ) -> [DMatrix<f64>; 3] {
        let ne = self.elements.len();
        let mut v = self.bound.clone();
        let image = ground.map(|g| {
            let n = V3::from(g.normal).normalize();
            // Ground plane passes through ref_point + h n.
            (ref_point + g.height * n, n)
        });
        let dirs: Vec<V3> = self
            .nodes
            .iter()
            .map(|node| match self.options.wake {
                WakeModel::Constrained => {
                    let d = u - u.dot(&node.span_dir) * node.span_dir;
                    let dn = d.norm();
                    if dn > 1e-9 {
                        d / dn
                    } else {
                        u
                    }
                }
                _ => u,
            })
            .collect();
        let dirs_img: Vec<V3> = match image {
            Some((_, n)) => dirs.iter().map(|d| d - 2.0 * d.dot(&n) * n).collect(),
            None => Vec::new(),
        };
        let mut legs = std::mem::take(&mut self.scratch_legs);
        let mut legs_img = vec![V3::zeros(); if image.is_some() { self.nodes.len() } else { 0 }];
        for i in 0..ne {
            let p = self.elements[i].control_point;
            let si = self.elements[i].surface;
            for (k, node) in self.nodes.iter().enumerate() {
                legs[k] = leg_velocity(p - node.position, dirs[k], self.delta2(node.surface, si));
            }
            if let Some((o, n)) = image {
                for (k, node) in self.nodes.iter().enumerate() {
                    let x = node.position - 2.0 * (node.position - o).dot(&n) * n;
                    legs_img[k] = leg_velocity(p - x, dirs_img[k], self.delta2(node.surface, si));
                }
            }
            for j in 0..ne {
                let ej = &self.elements[j];
                // Horseshoe: leg from infinity into node_a, bound, leg from node_b to infinity.
                let mut vij = legs[ej.node_b] - legs[ej.node_a];
                if image.is_some() {
                    // Image with opposite circulation.
                    vij -= legs_img[ej.node_b] - legs_img[ej.node_a];
                    vij -= self.bound_velocity(i, j, image);
                }
                for c in 0..3 {
                    v[c][(i, j)] += vij[c];
                }
            }
        }
        self.scratch_legs = legs;
        v
    }

    fn influence_index(&mut self, u: V3, ground: &Option<Ground>, ref_point: V3) -> usize {
        // Ground images depend on the reference point through the plane position.
        let mut key = cache_key(&u, ground);
        if ground.is_some() {
            key[3] ^= ref_point.x.to_bits()
                ^ ref_point.y.to_bits().rotate_left(21)
                ^ ref_point.z.to_bits().rotate_left(42);
        }
        if let Some(k) = self.cache.iter().position(|e| e.key == key) {
            return k;
        }
        let v = self.build_influence(u, ground, ref_point);
        if self.cache.len() >= self.options.cache_size.max(1) {
            self.cache.remove(0);
        }
        self.cache.push(InfluenceEntry { key, v });
        self.cache.len() - 1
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
        let c = cond;
        let scal = [c.airspeed, c.alpha, c.beta, c.density];
        if scal.iter().any(|x| !x.is_finite()) || !finite3(&c.rates) || !finite3(&c.reference_point)
        {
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
        let u = match self.options.wake {
            WakeModel::Freestream | WakeModel::Constrained => v_air / c.airspeed,
            WakeModel::BodyX => -V3::x(),
        };
        let ref_point = V3::from(c.reference_point);
        let idx = self.influence_index(u, &c.ground, ref_point);
        let ne = self.elements.len();
        let omega = V3::from(c.rates);
        for i in 0..ne {
            self.v_inf[i] = v_air - omega.cross(&(self.elements[i].control_point - ref_point));
        }
        let scale = (0..ne)
            .map(|i| 0.5 * self.v_inf[i].norm_squared() * self.elements[i].area)
            .fold(0.0, f64::max);
        if scale.is_nan() || scale <= 0.0 {
            return Err(LiftingLineError::Input("zero local freestream".into()));
        }

        // Linearized start.
        let v = &self.cache[idx].v;
        let mut kvec = vec![V3::zeros(); ne];
        let mut diag = vec![0.0; ne];
        for i in 0..ne {
            let e = &self.elements[i];
            let vi = self.v_inf[i];
            let vn = vi.norm();
            let cla = e.airfoil.cl_alpha;
            diag[i] = vi.cross(&e.dl).norm();
            if diag[i].is_nan() || diag[i] <= 1e-9 * vn * e.dl.norm() {
                return Err(LiftingLineError::Singular(
                    "freestream along the bound vortex".into(),
                ));
            }
            kvec[i] = -0.5 * vn * e.area * cla * e.n;
            let a_inf = vi.dot(&e.n).atan2(vi.dot(&e.a));
            self.rhs[i] = 0.5 * vn * vn * e.area * cla * (a_inf - e.airfoil.alpha_l0);
        }
        assemble(&mut self.jac, v, &kvec, &diag);
        let mut lu = self.jac.clone().lu();
        self.gamma.copy_from(&self.rhs);
        if !lu.solve_mut(&mut self.gamma) || self.gamma.iter().any(|g| !g.is_finite()) {
            return Err(LiftingLineError::Singular("linearized system".into()));
        }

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
            for i in 0..ne {
                let e = &self.elements[i];
                let w = self.w[i];
                let cr = w.cross(&e.dl);
                let g = cr.norm();
                let wa = w.dot(&e.a);
                let wn = w.dot(&e.n);
                let alpha = wn.atan2(wa);
                let cl = e.airfoil.cl_alpha * (alpha - e.airfoil.alpha_l0);
                let den = wa * wa + wn * wn;
                if !(g > 0.0 && den > 0.0) {
                    return Err(LiftingLineError::Singular(
                        "local velocity along the span or zero".into(),
                    ));
                }
                diag[i] = g;
                kvec[i] = self.gamma[i] * e.dl.cross(&cr) / g
                    - e.area * cl * w
                    - 0.5 * w.norm_squared() * e.area * e.airfoil.cl_alpha * (wa * e.n - wn * e.a)
                        / den;
            }
            let v = &self.cache[idx].v;
            assemble(&mut self.jac, v, &kvec, &diag);
            lu = self.jac.clone().lu();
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
        Ok(self.loads(c, v_air, iterations, rel))
    }

    /// Computes W_i into self.w and R_i into self.rhs; returns max |R_i|.
    fn residual(&mut self, idx: usize) -> f64 {
        let v = &self.cache[idx].v;
        let ne = self.elements.len();
        for i in 0..ne {
            self.w[i] = self.v_inf[i];
        }
        for (c, m) in v.iter().enumerate() {
            for j in 0..ne {
                let gj = self.gamma[j];
                let col = m.column(j);
                for i in 0..ne {
                    self.w[i][c] += col[i] * gj;
                }
            }
        }
        let mut mx: f64 = 0.0;
        for i in 0..ne {
            let e = &self.elements[i];
            let w = self.w[i];
            let alpha = w.dot(&e.n).atan2(w.dot(&e.a));
            let cl = e.airfoil.cl_alpha * (alpha - e.airfoil.alpha_l0);
            let r = w.cross(&e.dl).norm() * self.gamma[i] - 0.5 * w.norm_squared() * e.area * cl;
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
            let cl = e.airfoil.cl_alpha * (alpha - e.airfoil.alpha_l0);
            let q_loc = 0.5 * rho * w.norm_squared() * e.area;
            let f_inv = rho * g * w.cross(&e.dl);
            let cd = e.airfoil.cd0 + e.airfoil.cd1 * cl + e.airfoil.cd2 * cl * cl;
            let wn = w.norm();
            let f_drag = if wn > 0.0 {
                q_loc * cd * w / wn
            } else {
                V3::zeros()
            };
            let cm = e.airfoil.cm_l0 + e.airfoil.cm_alpha * (alpha - e.airfoil.alpha_l0);
            let f = f_inv + f_drag;
            let m = (e.control_point - ref_point).cross(&f) + q_loc * e.chord * cm * e.s;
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
