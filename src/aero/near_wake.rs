//! The near wake of one surface as another surface sees it.
//!
//! A horseshoe sheds its circulation at its two nodes, so the trailing vorticity of a surface
//! is a row of discrete legs one element apart. Seen from afar that row acts like the
//! continuous sheet it stands for; seen from a control point within about one element of it
//! (a tail in the wing's wake plane, a fin root in the tail's root legs) the point sees the
//! legs one by one, and the answer then changes with the grid (the error of a row of vortices
//! against its sheet falls off like `exp(-2 pi d / h)` at distance `d`, spacing `h`).
//!
//! Where that happens, each node's joint segment and leg are seen as a [`Fan`] of `SPREAD`
//! sub-legs of strength `1/SPREAD`, spread evenly along the lifting line between the control
//! points on either side of the node (the trailing vorticity of a circulation that varies
//! linearly between control points), each joined to the node along the lifting line so that
//! the fan is a closed vortex system. The two elements of a node see the same fan, so equal
//! circulations still cancel there exactly. The converged answer is unchanged (a fan is one
//! node wide and vanishes with refinement); the coarse grid gets the sheet's answer.
//!
//! The row against its sheet is not only the exponential term: a node's single leg stands for
//! its strip of width `w` with a relative error of about `w^2 / (24 d^2)` at distance `d`
//! (0.4% at 2.5 widths, where the spread used to end), and a tail in the wing's wake plane
//! sums that error over the wing's nodes near it (the swept wing's CD_L2qbar moved 1.08% from
//! 40 to 320 elements with the spread ending at 2 widths, 0.18% with it ending at 5).
//!
//! A fan costs `SPREAD` kernels, so it is used only near the legs: the weight [`near_weight`]
//! is 1 within `NEAR_INNER` node widths of the node's legs (the half-line from its joint along
//! the freestream), 0 beyond `NEAR_OUTER`, a smooth step between, per node and control point;
//! the influence is `(1 - s) v_leg + s v_fan`. Beyond `FINE_INNER` widths the fan's strip is
//! integrated by two Gauss points instead of the `SPREAD`-point midpoint rule (error about
//! `w^4 / (180 d^4)`: 4e-4 at 2 widths, below the midpoint rule's 6.5e-4 at 1 width), with a
//! smooth step from `FINE_INNER` to `FINE_OUTER`: `v_fan = t v_8 + (1 - t) v_2`. Per node, not per element: an element whose two
//! nodes had different weights from the element beside it would leave a node's fan carrying
//! that element's whole circulation instead of the difference of the two. The weight is
//! measured along the node's leg direction at zero rate (the freestream under the wake model,
//! not the rotation), so the rate perturbations of one state share it and the first-order rate
//! matrices stay exact to first order. Candidate fans are found once per geometry, per fan (a
//! fan's candidacy, like its weight, is the same for both elements of its node), for legs
//! within `CANDIDATE_SLOPE` of body x; legs steeper than that (26.6 deg) can miss a near pair,
//! which then sees the discrete legs. The ground image of a surface stays discrete.

use super::discretize::ElementGeometry;
use nalgebra::Vector3;

type V3 = Vector3<f64>;

/// Sub-legs per node in the near wake (README: 8 and 16 give the same grid study within
/// 0.02%; 4 leaves the high-aspect wing's alpha_hat pair at 4.1%).
pub(crate) const SPREAD: usize = 8;

/// Gauss points of the coarse fan (two-point Gauss-Legendre on the strip).
pub(crate) const COARSE: usize = 2;
/// Shares of the path of the coarse fan's sub-legs: `1/2 -+ 1/(2 sqrt 3)`.
const GAUSS_SHARES: [f64; COARSE] = [0.211_324_865_405_187_1, 0.788_675_134_594_812_9];

/// Inside this many node widths of a joint the spread is used in full...
const NEAR_INNER: f64 = 3.0;
/// ...and beyond this many not at all.
const NEAR_OUTER: f64 = 5.0;
/// Inside this many node widths the fan has its `SPREAD` sub-legs...
const FINE_INNER: f64 = 1.0;
/// ...and beyond this many its two Gauss sub-legs.
const FINE_OUTER: f64 = 2.0;
/// Slope of the legs to body x up to which the candidates of [`near_candidate`] hold
/// (tan 26.6 deg, beyond the lifting line's range of alpha and beta).
const CANDIDATE_SLOPE: f64 = 0.5;

/// The spread legs of one node of one element: the node, its joint, the `SPREAD` places its
/// sub-legs leave the lifting line (shares `(m + 1/2) / SPREAD` of the path from the control
/// point before the node, through it, to the control point after it), the `COARSE` places of
/// the two-point Gauss rule on the same path, and the node's width (that path's length) [ft].
/// Both elements of a node see the same fan.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fan {
    pub node: V3,
    pub joint: V3,
    pub places: [V3; SPREAD],
    pub coarse: [V3; COARSE],
    pub width: f64,
}

impl Fan {
    /// Where the joint of a sub-leg leaving the lifting line at `place` is: the place moved by
    /// the node's joint offset.
    pub fn sub_joint(&self, place: V3) -> V3 {
        place + (self.joint - self.node)
    }
}

/// How a control point sees a fan: `spread`, the share of the fan against the single leg, and
/// `fine`, the share of the `SPREAD`-point fan against the two-point one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NearWeight {
    pub spread: f64,
    pub fine: f64,
}

/// A point at share `t` of the path `a -> b -> e`, by length.
fn along(a: V3, b: V3, e: V3, t: f64) -> V3 {
    let (l1, l2) = ((b - a).norm(), (e - b).norm());
    let s = t * (l1 + l2);
    if s <= l1 {
        a + (b - a) * (s / l1.max(f64::MIN_POSITIVE))
    } else {
        b + (e - b) * ((s - l1) / l2.max(f64::MIN_POSITIVE))
    }
}

/// The control points on either side of element `pos` of `list` (one surface in span order):
/// the neighbour's where it shares the node, else the element's own reflected through the node
/// (a tip, or the root of a one-sided surface).
fn neighbours(geo: &[ElementGeometry], list: &[usize], pos: usize) -> (V3, V3) {
    let g = &geo[list[pos]];
    let c = g.chain;
    let shares = |node: V3, other: Option<usize>| -> Option<V3> {
        let o = &geo[other?];
        let tol = 1e-9 * (1.0 + node.norm());
        ((o.chain.p0 - node).norm() < tol || (o.chain.p1 - node).norm() < tol)
            .then_some(o.control_point)
    };
    let prev =
        shares(c.p0, pos.checked_sub(1).map(|q| list[q])).unwrap_or(2.0 * c.p0 - g.control_point);
    let next = shares(c.p1, list.get(pos + 1).copied()).unwrap_or(2.0 * c.p1 - g.control_point);
    (prev, next)
}

/// The fan of `node` between the control points `before` and `after`, its joint at `joint`.
pub(crate) fn fan(before: V3, node: V3, after: V3, joint: V3) -> Fan {
    Fan {
        node,
        joint,
        places: std::array::from_fn(|m| {
            along(before, node, after, (m as f64 + 0.5) / SPREAD as f64)
        }),
        coarse: GAUSS_SHARES.map(|t| along(before, node, after, t)),
        width: (node - before).norm() + (after - node).norm(),
    }
}

/// The fans of every element's two nodes, `[at p0, at p1]`; `own` lists each surface's
/// elements in span order.
fn fans(geo: &[ElementGeometry], own: &[Vec<usize>]) -> Vec<[Fan; 2]> {
    let mut out = vec![None; geo.len()];
    for list in own {
        for (pos, &j) in list.iter().enumerate() {
            let g = &geo[j];
            let c = g.chain;
            let (prev, next) = neighbours(geo, list, pos);
            out[j] = Some([
                fan(prev, c.p0, g.control_point, c.j0),
                fan(g.control_point, c.p1, next, c.j1),
            ]);
        }
    }
    out.into_iter()
        .map(|f| f.expect("every element is in its surface's list"))
        .collect()
}

/// Distance from `p` to the half-line from a fan's joint along the unit leg direction `u` (to
/// the joint itself when `p` is upstream of it) [ft].
fn distance_to_legs(p: V3, f: &Fan, u: V3) -> f64 {
    let r = p - f.joint;
    let a = r.dot(&u);
    if a <= 0.0 {
        r.norm()
    } else {
        (r - a * u).norm()
    }
}

/// Whether `p` may see the fan within `NEAR_OUTER` widths for legs within `CANDIDATE_SLOPE` of
/// body -x, found once per geometry. A superset: a point within `D` of a leg of slope at most
/// `sigma` lies within `D sqrt(1 + sigma^2) + sigma aft` of the joint's body-x line across
/// body x (1% added for rounding).
fn near_candidate(p: V3, f: &Fan) -> bool {
    let d = p - f.joint;
    let aft = (-d.x).max(0.0);
    let reach = 1.01 * NEAR_OUTER * f.width * (1.0 + CANDIDATE_SLOPE * CANDIDATE_SLOPE).sqrt();
    d.yz().norm() - CANDIDATE_SLOPE * aft < reach
}

/// 1 within `inner` widths, 0 beyond `outer`, `3 t^2 - 2 t^3` between
/// (`t = (outer - d) / (outer - inner)`), at `d` widths.
fn smooth_step(d: f64, inner: f64, outer: f64) -> f64 {
    let t = ((outer - d) / (outer - inner)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The weights of a fan seen from `p` for legs along the unit direction `u` (the node's leg
/// direction at zero rate: it follows the freestream and the wake model, not the rotation):
/// `spread` steps from 1 within `NEAR_INNER` widths of the legs to 0 beyond `NEAR_OUTER`,
/// `fine` from 1 within `FINE_INNER` to 0 beyond `FINE_OUTER` ([`smooth_step`]).
pub(crate) fn near_weight(p: V3, f: &Fan, u: V3) -> NearWeight {
    let d = distance_to_legs(p, f, u) / f.width.max(f64::MIN_POSITIVE);
    NearWeight {
        spread: smooth_step(d, NEAR_INNER, NEAR_OUTER),
        fine: smooth_step(d, FINE_INNER, FINE_OUTER),
    }
}

/// The near wake of a discretization: the fans of every element and, per element, the
/// control points of other surfaces that may see either fan, with which ([`near_candidate`]).
pub(crate) type NearWake = (Vec<[Fan; 2]>, Vec<Vec<(usize, [bool; 2])>>);

/// [`NearWake`] of the elements `geo`, `own` listing each surface's elements in span order.
pub(crate) fn near_wake(geo: &[ElementGeometry], own: &[Vec<usize>]) -> NearWake {
    let fans = fans(geo, own);
    let near = (0..geo.len())
        .map(|j| {
            (0..geo.len())
                .filter(|&i| geo[i].surface != geo[j].surface)
                .filter_map(|i| {
                    let seen = fans[j].map(|f| near_candidate(geo[i].control_point, &f));
                    (seen[0] || seen[1]).then_some((i, seen))
                })
                .collect()
        })
        .collect();
    (fans, near)
}
