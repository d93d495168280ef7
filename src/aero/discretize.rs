//! Discretization of lifting surfaces into jointed horseshoe vortices, and the blended
//! effective lifting line of Reid & Hunsaker ("A General Approach to Lifting-Line Theory,
//! Applied to Wings with Sweep", AIAA SciTech 2020) and Goates & Hunsaker ("Practical
//! Implementation of a General Numerical Lifting-Line Method", AIAA SciTech 2021), the method of
//! MachUpX 2.7.
//!
//! Nodes: each section (constant sweep and dihedral, linear chord and twist) gets its own
//! cosine-clustered nodes `eta = e_k + L_k (1 - cos(m pi / n_k))/2`, `m = 0..=n_k`, control points
//! at `(m + 1/2) pi / n_k`, so that every section break (change of sweep, dihedral, taper or
//! twist slope) is a node and no element straddles one. `n_k = max(2, round(N L_k / L))`.
//!
//! Each horseshoe `j` is the chain: semi-infinite leg from infinity to the joint `J0`, the joint
//! segment `J0 -> P0`, the bound segment `P0 -> P1` on the quarter-chord line, the joint segment
//! `P1 -> J1`, the semi-infinite leg `J1 -> infinity`. The joint is `J = P + delta_j c(P) u_a(P)`
//! (`delta_j` = joint length, 0.15 by default as in MachUpX): the trailing legs leave the wing
//! behind its quarter chord, along the chord of the swept section, and only then turn into the
//! freestream. A leg therefore never passes through another element's control point of the
//! same wing, and the leg direction change that makes a swept wing's legs oblique to its bound
//! vortices happens a fraction of a chord behind the lifting line.
//!
//! Effective lifting line (for the control points of the shedding surface only): seen from
//! control point `i` with span coordinate `s_i` and unit tangent `T_i`, the node `P` at span
//! coordinate `s` is moved to
//! `P_eff = w (P_i + T_i' (s - s_i)) + (1 - w) P`, `w = exp(-sigma_i (s - s_i)^2)`,
//! `T_i' = T_i / |T_i (y,z)|` (so that `s` is a projected span distance),
//! `sigma_i = (2 / (b_k d_b cos(Lambda_i)))^2` with `b_k` the semispan of the control point's
//! section and `d_b` the blending distance (1 by default). A control point near a kink (a swept
//! wing's root, a crank) thus sees a locally straight lifting line: the bound vortex of the
//! other arm no longer induces the `1/distance` velocity that grows without bound as the grid
//! is refined, which is what made the swept and cranked wings diverge (Reid & Hunsaker §III).
//! The effective joints use the tangent `T` of the effective line at each node (second-order
//! finite differences in arc length) and a blended chord direction
//! `u_a = normalize(w_c u_a,i + (1 - w_c) u_a,j)` made perpendicular to `T`:
//! `u_j = normalize(u_a - (u_a.T) T)`.

use super::geometry::{Side, Surface};
use super::lifting_line::{
    LiftingLineError, LiftingLineOptions, SectionModel, DEFAULT_SWEPT_ELEMENT_WIDTH,
};
use nalgebra::Vector3;
use std::f64::consts::PI;

type V3 = Vector3<f64>;

/// The vortex chain of one horseshoe (see the module docs): `j0 -> p0 -> p1 -> j1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Chain {
    pub p0: V3,
    pub p1: V3,
    pub j0: V3,
    pub j1: V3,
}

/// Everything the solver needs of one element besides the public [`super::lifting_line::Element`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ElementGeometry {
    pub surface: usize,
    pub left: bool,
    /// Signed projected span coordinate of the control point and the two nodes (left tip
    /// negative), increasing along `dl`.
    pub span_cp: f64,
    pub span0: f64,
    pub span1: f64,
    pub control_point: V3,
    /// Actual chain (nodes on the quarter-chord line, joints along the swept chord).
    pub chain: Chain,
    /// Chords at the nodes [ft].
    pub c0: f64,
    pub c1: f64,
    /// Projected-span length of the element [ft] and its area [ft^2].
    pub length: f64,
    pub area: f64,
    /// Unit tangent of the quarter-chord line (along dl).
    pub tangent: V3,
    /// Chordwise unit vector of the streamwise section with twist (MachUpX's unswept u_a) and
    /// its normal.
    pub a_unswept: V3,
    pub n_unswept: V3,
    /// Spanwise axis of the streamwise section `(0, cos dihedral, -sin dihedral)` (mirrored),
    /// the symmetry-plane axis y at the root node of a two-sided surface: for
    /// [`super::lifting_line::WakeModel::Constrained`].
    pub span_dir0: V3,
    pub span_dir1: V3,
    /// Quarter-chord sweep [rad] and the semispan of the element's section [ft].
    pub sweep: f64,
    pub section_span: f64,
    pub section: usize,
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn mirror(v: V3) -> V3 {
    V3::new(v.x, -v.y, v.z)
}

/// Checks one surface and returns its section directions `(-tan sweep, cos dih, -sin dih)`.
fn section_directions(surface: &Surface) -> Result<Vec<V3>, LiftingLineError> {
    let name = &surface.name;
    let geo = |m: String| LiftingLineError::Geometry(m);
    if surface.sections.is_empty() {
        return Err(geo(format!("{name}: no sections")));
    }
    if !finite3(&surface.root_quarter_chord) || !surface.mounting_angle.is_finite() {
        return Err(geo(format!("{name}: non-finite root or mounting")));
    }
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
            return Err(geo(format!("{name} section {k}: non-finite value")));
        }
        if s.span <= 0.0 {
            return Err(geo(format!("{name} section {k}: span must be > 0")));
        }
        if s.root_chord < 0.0 || s.tip_chord < 0.0 || s.root_chord + s.tip_chord <= 0.0 {
            return Err(geo(format!(
                "{name} section {k}: chord must be >= 0 and not zero at both ends"
            )));
        }
        if s.sweep.abs() >= 0.5 * PI - 1e-6 {
            return Err(geo(format!(
                "{name} section {k}: sweep must be within +-90 deg"
            )));
        }
        dirs.push(V3::new(-s.sweep.tan(), s.dihedral.cos(), -s.dihedral.sin()));
    }
    Ok(dirs)
}

/// Sweep below which a section counts as unswept for [`section_counts`]' floor [rad].
const UNSWEPT: f64 = 1e-6;
/// Most elements a half of the main wing gets from [`section_counts`]' swept floor at the
/// default width, `SWEPT_HALF_BUDGET * 0.2 / w` at width `w` (the floors' increments over the
/// span rule are scaled down to fit; a span-rule count above it stays): a bound on the work
/// of any planform.
pub const SWEPT_HALF_BUDGET: usize = 450;

/// Elements per section: `N` for a lone section, else `max(2, ceil(N / 2), round(N L_k / L))`
/// (a short outer panel resolves its break and tip like a long one: with counts by span share
/// alone the shipped optimum's 0.3-semispan outer panel kept CS_Lpbar and CD_L2 0.7% from
/// their converged values at 40 per semispan).
///
/// On the main wing a swept section gets at least `ceil(pi L_k / (2 w c_k))` elements (`w` =
/// `swept_width`, `c_k` its mean chord; 0 for none), so that its widest cosine-spaced element,
/// about `pi L_k / (2 n_k)`, is at most `w` mean chords: on a swept section the joint segments
/// (a fraction of the chord long) turn each leg by the sweep angle, and the answer converges
/// only once the elements are narrower than a few joint lengths (README, grid convergence:
/// the shipped optimum's CL_qbar moved 17% from 40 to 320 with 35 inner elements 1.3 chords
/// wide). A half has at most [`SWEPT_HALF_BUDGET`] `0.2 / w` elements by the floors.
pub(crate) fn section_counts(surface: &Surface, n: usize, swept_width: f64) -> Vec<usize> {
    let total: f64 = surface.sections.iter().map(|s| s.span).sum();
    let single = surface.sections.len() == 1;
    let base: Vec<usize> = surface
        .sections
        .iter()
        .map(|s| {
            let k = (n as f64 * s.span / total).round() as usize;
            if single {
                n
            } else {
                k.max(n.div_ceil(2)).max(2)
            }
        })
        .collect();
    if !(surface.is_main && swept_width > 0.0) {
        return base;
    }
    let budget = (SWEPT_HALF_BUDGET as f64 * DEFAULT_SWEPT_ELEMENT_WIDTH / swept_width)
        .min(1e6)
        .ceil() as usize;
    let floored: Vec<usize> = surface
        .sections
        .iter()
        .zip(&base)
        .map(|(s, &b)| {
            let chord = 0.5 * (s.root_chord + s.tip_chord);
            if s.sweep.abs() < UNSWEPT || chord.is_nan() || chord <= 0.0 {
                return b;
            }
            let floor = (PI * s.span / (2.0 * swept_width * chord)).ceil();
            b.max(floor.min(budget as f64) as usize)
        })
        .collect();
    let (sum_base, sum_floored) = (base.iter().sum::<usize>(), floored.iter().sum::<usize>());
    let cap = sum_base.max(budget);
    if sum_floored <= cap {
        return floored;
    }
    let (extra, room) = (sum_floored - sum_base, cap - sum_base);
    base.iter()
        .zip(&floored)
        .map(|(&b, &f)| b + (f - b) * room / extra)
        .collect()
}

/// Streamwise chordwise and normal unit vectors with twist `t` on a section of dihedral `d`
/// (right half): `n0 = (0, -sin d, -cos d)`, `a = -cos t x - sin t n0`, `n = cos t n0 - sin t x`.
fn streamwise_vectors(twist: f64, dihedral: f64) -> (V3, V3) {
    let n0 = V3::new(0.0, -dihedral.sin(), -dihedral.cos());
    let a = -twist.cos() * V3::x() - twist.sin() * n0;
    let n = twist.cos() * n0 - twist.sin() * V3::x();
    (a, n)
}

/// The swept-section chord direction: `u_a` of the streamwise section made perpendicular to the
/// lifting-line tangent, `normalize(a - (a.T) T)`.
pub(crate) fn swept_axial(a: V3, tangent: V3) -> V3 {
    let v = a - a.dot(&tangent) * tangent;
    v / v.norm()
}

/// The right half of one surface (elements root to tip), then its mirror for `Side::Both`.
pub(crate) fn discretize_surface(
    si: usize,
    surface: &Surface,
    n: usize,
    options: &LiftingLineOptions,
    out: &mut Vec<ElementGeometry>,
) -> Result<(), LiftingLineError> {
    let dirs = section_directions(surface)?;
    let counts = section_counts(surface, n, options.swept_element_width);
    let two_sided = surface.side == Side::Both;
    let start = out.len();
    let mut root = V3::from(surface.root_quarter_chord);
    let mut eta0 = 0.0;
    for (k, sec) in surface.sections.iter().enumerate() {
        let nk = counts[k];
        let d = dirs[k];
        let tangent = d / d.norm();
        let frac = |m: f64| 0.5 * (1.0 - (m * PI / nk as f64).cos());
        let chord = |f: f64| sec.root_chord + f * (sec.tip_chord - sec.root_chord);
        let twist =
            |f: f64| sec.root_twist + f * (sec.tip_twist - sec.root_twist) + surface.mounting_angle;
        let s0 = V3::new(0.0, sec.dihedral.cos(), -sec.dihedral.sin());
        for m in 0..nk {
            let (f0, f1, fc) = (frac(m as f64), frac(m as f64 + 1.0), frac(m as f64 + 0.5));
            let (c0, c1) = (chord(f0), chord(f1));
            let length = (f1 - f0) * sec.span;
            let area = 0.5 * (c0 + c1) * length;
            if !(area > 0.0 && chord(fc) > 0.0) {
                return Err(LiftingLineError::Geometry(format!(
                    "{}: element {m} of section {k} has zero chord or area",
                    surface.name
                )));
            }
            let (a_c, n_c) = streamwise_vectors(twist(fc), sec.dihedral);
            let axial = |f: f64| match options.section_model {
                SectionModel::Swept => {
                    swept_axial(streamwise_vectors(twist(f), sec.dihedral).0, tangent)
                }
                SectionModel::Streamwise => streamwise_vectors(twist(f), sec.dihedral).0,
            };
            let p0 = root + f0 * sec.span * d;
            let p1 = root + f1 * sec.span * d;
            let dj = options.joint_length;
            let root_dir = if k == 0 && m == 0 && two_sided {
                V3::y()
            } else {
                s0
            };
            out.push(ElementGeometry {
                surface: si,
                left: false,
                span_cp: eta0 + fc * sec.span,
                span0: eta0 + f0 * sec.span,
                span1: eta0 + f1 * sec.span,
                control_point: root + fc * sec.span * d,
                chain: Chain {
                    p0,
                    p1,
                    j0: p0 + dj * c0 * axial(f0),
                    j1: p1 + dj * c1 * axial(f1),
                },
                c0,
                c1,
                length,
                area,
                tangent,
                a_unswept: a_c,
                n_unswept: n_c,
                span_dir0: root_dir,
                span_dir1: s0,
                sweep: sec.sweep,
                section_span: sec.span,
                section: k,
            });
        }
        root += sec.span * d;
        eta0 += sec.span;
    }
    share_joints(&mut out[start..], two_sided);
    if two_sided {
        let right: Vec<ElementGeometry> = out[start..].to_vec();
        for e in right {
            out.push(mirrored(&e));
        }
    }
    Ok(())
}

/// One joint per node of the actual lifting line (what other surfaces see). Where two elements
/// meet at a section break their swept chord directions differ, and at the root of a two-sided
/// surface the two halves' twisted chords lean apart in y (`a_y = sin(twist) sin(dihedral)`):
/// MachUpX then sheds two chains from two joints a few thousandths of a foot apart, an opposite
/// pair whose strengths cancel but whose fields do not, and a fin in the symmetry plane sits in
/// that dipole (its derivatives then jump with the grid). Here the two chains share the mean
/// joint (the root joint in the symmetry plane), so that equal strengths cancel exactly and
/// only the net shed vorticity is left.
fn share_joints(half: &mut [ElementGeometry], two_sided: bool) {
    for k in 1..half.len() {
        let j = 0.5 * (half[k - 1].chain.j1 + half[k].chain.j0);
        half[k - 1].chain.j1 = j;
        half[k].chain.j0 = j;
    }
    if two_sided {
        if let Some(first) = half.first_mut() {
            first.chain.j0.y = first.chain.p0.y;
        }
    }
}

/// The left-half image of a right-half element; it runs tip to root so that `dl` stays along
/// `s = n x a` (+y for a flat wing), its nodes swap.
fn mirrored(e: &ElementGeometry) -> ElementGeometry {
    let c = &e.chain;
    ElementGeometry {
        left: true,
        span_cp: -e.span_cp,
        span0: -e.span1,
        span1: -e.span0,
        control_point: mirror(e.control_point),
        chain: Chain {
            p0: mirror(c.p1),
            p1: mirror(c.p0),
            j0: mirror(c.j1),
            j1: mirror(c.j0),
        },
        c0: e.c1,
        c1: e.c0,
        tangent: -mirror(e.tangent),
        a_unswept: mirror(e.a_unswept),
        n_unswept: mirror(e.n_unswept),
        span_dir0: mirror(e.span_dir1),
        span_dir1: mirror(e.span_dir0),
        ..e.clone()
    }
}

/// `d points / d t` at every point of a polyline by numpy's `gradient(..., edge_order=2)`:
/// second-order differences on the non-uniform arc-length grid `t` (first order below 3 points).
fn gradient(points: &[V3]) -> Vec<V3> {
    let n = points.len();
    let mut t = vec![0.0; n];
    for k in 1..n {
        t[k] = t[k - 1] + (points[k] - points[k - 1]).norm();
    }
    if n < 3 {
        let d = points[n - 1] - points[0];
        return vec![d; n];
    }
    let mut g = vec![V3::zeros(); n];
    for k in 1..n - 1 {
        let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
        g[k] = -h1 / (h0 * (h0 + h1)) * points[k - 1]
            + (h1 - h0) / (h0 * h1) * points[k]
            + h0 / (h1 * (h0 + h1)) * points[k + 1];
    }
    let (d1, d2) = (t[1] - t[0], t[2] - t[1]);
    g[0] = -(2.0 * d1 + d2) / (d1 * (d1 + d2)) * points[0] + (d1 + d2) / (d1 * d2) * points[1]
        - d1 / (d2 * (d1 + d2)) * points[2];
    let (d1, d2) = (t[n - 2] - t[n - 3], t[n - 1] - t[n - 2]);
    g[n - 1] = d2 / (d1 * (d1 + d2)) * points[n - 3] - (d1 + d2) / (d1 * d2) * points[n - 2]
        + (2.0 * d2 + d1) / (d2 * (d1 + d2)) * points[n - 1];
    g
}

/// The effective chains of the elements `wing` (one surface, ordered along the span) seen from
/// control point `i` (module docs). `blend_distance <= 0` returns the actual chains.
pub(crate) fn effective_chains(
    geo: &[ElementGeometry],
    wing: &[usize],
    i: usize,
    joint_length: f64,
    blend_distance: f64,
) -> Vec<Chain> {
    if blend_distance <= 0.0 {
        return wing.iter().map(|&j| geo[j].chain).collect();
    }
    let ei = &geo[i];
    let sigma = (2.0 / (ei.section_span * blend_distance * ei.sweep.cos())).powi(2);
    let t_proj = ei.tangent / ei.tangent.yz().norm();
    let blend = |p: V3, s: f64| {
        let ds = s - ei.span_cp;
        let w = (-sigma * ds * ds).exp();
        w * (ei.control_point + ds * t_proj) + (1.0 - w) * p
    };
    let p0: Vec<V3> = wing
        .iter()
        .map(|&j| blend(geo[j].chain.p0, geo[j].span0))
        .collect();
    let p1: Vec<V3> = wing
        .iter()
        .map(|&j| blend(geo[j].chain.p1, geo[j].span1))
        .collect();
    let (t0, t1) = (gradient(&p0), gradient(&p1));
    wing.iter()
        .enumerate()
        .map(|(k, &j)| {
            let ej = &geo[j];
            let ds = ej.span_cp - ei.span_cp;
            let w = (-sigma * ds * ds).exp();
            let ua = w * ei.a_unswept + (1.0 - w) * ej.a_unswept;
            let ua = ua / ua.norm();
            let joint = |p: V3, t: V3, c: f64| {
                let t = t / t.norm();
                p + joint_length * c * swept_axial(ua, t)
            };
            Chain {
                p0: p0[k],
                p1: p1[k],
                j0: joint(p0[k], t0[k], ej.c0),
                j1: joint(p1[k], t1[k], ej.c1),
            }
        })
        .collect()
}

/// Elements of surface `si` ordered along the span (left tip to right tip, or root to tip).
pub(crate) fn span_order(geo: &[ElementGeometry], si: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..geo.len()).filter(|&j| geo[j].surface == si).collect();
    idx.sort_by(|&a, &b| geo[a].span_cp.total_cmp(&geo[b].span_cp));
    idx
}
