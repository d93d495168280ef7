//! Ground effect from glidersim's own lifting line: the influence ratios of lift and induced
//! drag of the file's wing (aspect ratio, taper ratio) over a ground plane, tabulated for that
//! wing the first time a flight uses them and interpolated in flight.
//!
//! The ratios are dimensionless functions of the wing's shape (aspect ratio b^2/S and taper
//! ratio), of h/b and of alpha only, so they are computed once for all wings: the universal
//! table of [`crate::model::ground_effect_universal`] holds the lifting line's ratios at this
//! table's nodes on a grid of aspect and taper ratios, and a wing's table is interpolated from
//! it in microseconds. Wings outside that grid get the direct lifting-line solves (tens of ms).

use std::sync::{Arc, OnceLock};

use crate::aero::lifting_line::{straight_wing_ground_table, LiftingLineOptions};
use crate::model::ground_effect_universal::UniversalTable;

/// Lowest tabulated height over span. Heights below it are floored smoothly,
/// h_e = (h^8 + h_min^8)^(1/8) (the CG reaches the ground at h/b = 0, where a lifting line is
/// singular); above 2 h_min the floor changes h by less than 4e-3 % (it is applied below
/// 4 h_min, where it changes h by 2e-7).
pub const MIN_HEIGHT_OVER_SPAN: f64 = 0.01;
/// Highest tabulated height over span; above it the image system's far field takes over
/// (the ratios are within 5e-4 of 1 there).
pub const MAX_HEIGHT_OVER_SPAN: f64 = 3.0;
/// Nodes of the table, evenly spaced in t = (h/b)^(1/4) (a smooth map that spreads the nodes
/// toward the ground like ln(h/b) does, at the cost of two square roots instead of a log).
pub const NODES: usize = 81;
/// Angles of attack of the tabulation [rad]. Near the ground the ratios depend on alpha (the
/// image of the bound vortex slows the flow along a chord tilted by alpha to the ground): at
/// h/b = 0.1 the lift ratio falls by about 0.006 a degree, with a little curvature closer
/// in. Each ratio is tabulated as r0(h/b) + r1(h/b) alpha + r2(h/b) alpha^2, the quadratic
/// through these three angles.
pub const TABLE_ALPHAS: [f64; 3] = [
    0.5 * std::f64::consts::PI / 180.0,
    4.0 * std::f64::consts::PI / 180.0,
    8.0 * std::f64::consts::PI / 180.0,
];
/// Angle-of-attack range of the quadratic model [rad]; beyond it alpha saturates smoothly
/// (smooth; a stalled glider near the ground is the only one to get there),
/// alpha_e = hi + w s((alpha - hi)/w) above and likewise below with s(x) = x/sqrt(1 + x^2)
/// (slope 1 at the edge, bounded by w; a square root instead of tanh, which cost 4% of a
/// gusty flight that dips below -2 deg), so a stalled or tumbling glider near the ground
/// does not extrapolate the fit.
const ALPHA_LOW: f64 = -2.0 * std::f64::consts::PI / 180.0;
const ALPHA_HIGH: f64 = 12.0 * std::f64::consts::PI / 180.0;
const ALPHA_SATURATION: f64 = 4.0 * std::f64::consts::PI / 180.0;
/// Elements per semispan of the tabulating lifting line (its default). 12 elements (the table
/// before the universal one) differ from it by 1e-3 from h/b 0.027 up and by up to 8.7e-3 at
/// h/b 0.01; tabulated once for all wings, the finer grid costs nothing per flight.
pub const TABLE_ELEMENTS: usize = 20;

/// The lifting line's ratios at the table's nodes, `TABLE_ALPHAS.len()` angles x [`NODES`]
/// heights x (lift, induced drag): entry `(k NODES + i) 2 + q` is angle k, height
/// h_i/b = t_i^4 with t_i = T_FIRST + i T_STEP, lift for q = 0 and drag for q = 1.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeRatios(pub Vec<f64>);

impl NodeRatios {
    /// Number of entries.
    pub const LEN: usize = 2 * NODES * TABLE_ALPHAS.len();

    fn get(&self, alpha: usize, height: usize, quantity: usize) -> f64 {
        self.0[(alpha * NODES + height) * 2 + quantity]
    }
}

/// Node heights over span, h_i/b = (T_FIRST + i T_STEP)^4.
pub fn node_heights() -> Vec<f64> {
    (0..NODES)
        .map(|k| (T_FIRST + k as f64 * T_STEP).powi(4))
        .collect()
}

/// The direct lifting-line solutions at the nodes for a straight wing of aspect ratio
/// `aspect_ratio` and taper ratio `taper` (unit span: the ratios do not depend on size) with
/// `elements` elements per semispan: `TABLE_ALPHAS.len()` (1 + [`NODES`]) solves.
pub fn node_ratios(aspect_ratio: f64, taper: f64, elements: usize) -> Result<NodeRatios, String> {
    let heights = node_heights();
    let options = LiftingLineOptions {
        elements_per_semispan: elements,
        cache_size: 1,
        ..Default::default()
    };
    let mut out = Vec::with_capacity(NodeRatios::LEN);
    for alpha in TABLE_ALPHAS {
        let r =
            straight_wing_ground_table(1.0, 1.0 / aspect_ratio, taper, alpha, &heights, &options)
                .map_err(|e| format!("ground-effect lifting line: {e}"))?;
        out.extend(r.iter().flat_map(|x| [x.lift, x.induced_drag]));
    }
    if !out.iter().all(|x| x.is_finite() && *x > 0.0) {
        return Err("ground-effect lifting line gave a non-positive ratio".into());
    }
    Ok(NodeRatios(out))
}

/// Ground-effect ratios of a wing against h/b (wing height over span) and alpha:
/// r(h/b, alpha) = r0(h/b) + r1(h/b) alpha_e + r2(h/b) alpha_e^2.
///
/// Between [`MIN_HEIGHT_OVER_SPAN`] and [`MAX_HEIGHT_OVER_SPAN`]: cubic splines in
/// t = (h/b)^(1/4), continuous to the second derivative, so that fixed-step integrators keep their
/// order through the table. Above: the far field of the image system, whose induced velocity
/// at the wing falls off as (b/h)^2: r = r_far + (r_N - r_far) rho^2 with rho = x_N/(h/b),
/// joined to the spline in value and slope (the spline is clamped to the tail's slope); the
/// curvature may differ there by up to 4 |r_N - r_far|.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundEffectTable {
    /// Lift ratio CL(h)/CL(inf) at the same alpha (r0, r1, r2), then the induced-drag ratio
    /// CDi(h)/CDi(inf) at the same CL (r0, r1, r2), throughout.
    /// The six splines' last values and far-field values (y_N, far): the tail above the table.
    ends: [(f64, f64); 6],
    /// Per node interval, the six splines (lift r0, r1, r2, drag r0, r1, r2) as cubics in the
    /// interval fraction s, c0 + c1 s + c2 s^2 + c3 s^3: one contiguous read a lookup.
    poly: Vec<[[f64; 4]; 6]>,
}

/// A cubic spline on nodes evenly spaced in t = (h/b)^(1/4), with its far-field tail.
#[derive(Debug, Clone, PartialEq)]
struct Spline {
    y: Vec<f64>,
    /// Second derivatives at the nodes (zero at the first; the last end is clamped in slope).
    m: Vec<f64>,
    /// Far-field value.
    far: f64,
}

pub(crate) const T_FIRST: f64 = 0.316_227_766_016_837_94; // 0.01^(1/4)
pub(crate) const T_LAST: f64 = 1.316_074_012_952_492_5; // 3^(1/4)
const T_STEP: f64 = (T_LAST - T_FIRST) / (NODES - 1) as f64;

impl Spline {
    fn new(y: Vec<f64>, far: f64) -> Spline {
        let n = y.len();
        let h = T_STEP;
        // Second derivatives: natural at the first node (M_0 = 0); interior rows
        // M_{i-1} + 4 M_i + M_{i+1} = 6 (y_{i+1} - 2 y_i + y_{i-1})/h^2; at the last node
        // clamped to the tail's slope dr/dt = -8 (y_N - far)/t_N (r = far + (y_N - far)(x_N/x)^2, x = t^4):
        // M_{N-1} + 2 M_N = (6/h) (slope - (y_N - y_{N-1})/h). Thomas algorithm.
        let slope_end = -8.0 * (y[n - 1] - far) / T_LAST;
        let sub = vec![1.0; n];
        let mut diag = vec![4.0; n];
        let mut sup = vec![1.0; n];
        let mut rhs = vec![0.0; n];
        diag[0] = 1.0;
        sup[0] = 0.0;
        for i in 1..n - 1 {
            rhs[i] = 6.0 * (y[i + 1] - 2.0 * y[i] + y[i - 1]) / (h * h);
        }
        diag[n - 1] = 2.0;
        rhs[n - 1] = 6.0 / h * (slope_end - (y[n - 1] - y[n - 2]) / h);
        for i in 1..n {
            let w = sub[i] / diag[i - 1];
            diag[i] -= w * sup[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut m = vec![0.0; n];
        m[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            m[i] = (rhs[i] - sup[i] * m[i + 1]) / diag[i];
        }
        Spline { y, m, far }
    }
}

impl GroundEffectTable {
    /// The ratios of a straight wing of span `span` [ft], area `area` [ft^2] and taper ratio
    /// `taper` (tip over root chord): interpolated from the universal table when the wing is
    /// inside its grid, else from direct lifting-line solves ([`GroundEffectTable::direct`]).
    pub fn new(span: f64, area: f64, taper: f64) -> Result<Self, String> {
        GroundEffectTable::for_wing(span * span / area, taper)
    }

    /// [`GroundEffectTable::new`] by aspect ratio b^2/S and taper ratio.
    pub fn for_wing(aspect_ratio: f64, taper: f64) -> Result<Self, String> {
        match UniversalTable::shipped().and_then(|u| u.node_ratios(aspect_ratio, taper)) {
            Some(r) => Ok(GroundEffectTable::from_node_ratios(&r)),
            None => GroundEffectTable::direct(aspect_ratio, taper),
        }
    }

    /// The ratios of a wing from direct lifting-line solves at the nodes ([`node_ratios`],
    /// [`TABLE_ELEMENTS`] elements per semispan).
    pub fn direct(aspect_ratio: f64, taper: f64) -> Result<Self, String> {
        let r = node_ratios(aspect_ratio, taper, TABLE_ELEMENTS)?;
        Ok(GroundEffectTable::from_node_ratios(&r))
    }

    /// The table through ratios given at the nodes: in alpha the quadratic through the three
    /// angles, in h/b the splines.
    pub fn from_node_ratios(r: &NodeRatios) -> Self {
        // The quadratic in alpha through the three angles at each height (Newton form).
        let fit = |pick: &dyn Fn(usize, usize) -> f64| -> [Spline; 3] {
            let [a0, a1, a2] = TABLE_ALPHAS;
            let mut out = [Vec::new(), Vec::new(), Vec::new()];
            for k in 0..NODES {
                let (y0, y1, y2) = (pick(0, k), pick(1, k), pick(2, k));
                let d01 = (y1 - y0) / (a1 - a0);
                let d12 = (y2 - y1) / (a2 - a1);
                let c2 = (d12 - d01) / (a2 - a0);
                let c1 = d01 - c2 * (a0 + a1);
                out[0].push(y0 - c1 * a0 - c2 * a0 * a0);
                out[1].push(c1);
                out[2].push(c2);
            }
            let [r0, r1, r2] = out;
            [
                Spline::new(r0, 1.0),
                Spline::new(r1, 0.0),
                Spline::new(r2, 0.0),
            ]
        };
        let lift = fit(&|j, k| r.get(j, k, 0));
        let drag = fit(&|j, k| r.get(j, k, 1));
        // y(s) = (1-s) y_i + s y_{i+1} + h^2/6 [((1-s)^3 - (1-s)) M_i + (s^3 - s) M_{i+1}]
        // expanded in powers of s.
        let h2 = T_STEP * T_STEP / 6.0;
        let poly = (0..NODES - 1)
            .map(|i| {
                let mut out = [[0.0; 4]; 6];
                for (k, sp) in lift.iter().chain(drag.iter()).enumerate() {
                    let (y0, y1, m0, m1) = (sp.y[i], sp.y[i + 1], sp.m[i], sp.m[i + 1]);
                    out[k] = [
                        y0,
                        y1 - y0 - h2 * (2.0 * m0 + m1),
                        3.0 * h2 * m0,
                        h2 * (m1 - m0),
                    ];
                }
                out
            })
            .collect();
        let ends = std::array::from_fn(|k| {
            let sp = if k < 3 { &lift[k] } else { &drag[k - 3] };
            (sp.y[NODES - 1], sp.far)
        });
        GroundEffectTable { ends, poly }
    }

    /// (CL(h)/CL(inf), CDi(h)/CDi(inf)) at wing height over span `h_over_b` and angle of
    /// attack `alpha` [rad].
    #[inline]
    pub fn ratios(&self, h_over_b: f64, alpha: f64) -> (f64, f64) {
        let sat = ALPHA_SATURATION;
        let soft = |x: f64| x / (1.0 + x * x).sqrt();
        let a = if alpha > ALPHA_HIGH {
            ALPHA_HIGH + sat * soft((alpha - ALPHA_HIGH) / sat)
        } else if alpha < ALPHA_LOW {
            ALPHA_LOW + sat * soft((alpha - ALPHA_LOW) / sat)
        } else {
            alpha
        };
        if h_over_b >= MAX_HEIGHT_OVER_SPAN {
            let rho = MAX_HEIGHT_OVER_SPAN / h_over_b;
            let rho2 = rho * rho;
            let tail = |k: usize| {
                let (y, far) = self.ends[k];
                far + (y - far) * rho2
            };
            return (
                tail(0) + a * (tail(1) + a * tail(2)),
                tail(3) + a * (tail(4) + a * tail(5)),
            );
        }
        // The smooth floor only matters within a few h_min of the ground.
        let h = h_over_b.max(0.0);
        let x = if h < 4.0 * MIN_HEIGHT_OVER_SPAN {
            let (h8, m8) = (h.powi(8), MIN_HEIGHT_OVER_SPAN.powi(8));
            (h8 + m8).sqrt().sqrt().sqrt()
        } else {
            h
        };
        let u = ((x.sqrt().sqrt() - T_FIRST) * (1.0 / T_STEP)).clamp(0.0, (NODES - 1) as f64);
        let i = (u as usize).min(NODES - 2);
        let s = u - i as f64;
        let c = &self.poly[i];
        let cubic = |k: usize| c[k][0] + s * (c[k][1] + s * (c[k][2] + s * c[k][3]));
        (
            cubic(0) + a * (cubic(1) + a * cubic(2)),
            cubic(3) + a * (cubic(4) + a * cubic(5)),
        )
    }
}

/// A wing's table, built the first time a flight asks for it and then shared by every clone
/// (the glider's, each flight's rigid body, the threads of a Monte Carlo run). Flights without
/// the lifting-line model (`--no-ground-effect`, McCormick's) never build it.
#[derive(Debug, Clone, Default)]
pub struct LazyTable(Arc<OnceLock<Result<GroundEffectTable, String>>>);

impl LazyTable {
    /// The table of a wing of `aspect_ratio` and `taper`, built on the first call.
    pub fn get(&self, aspect_ratio: f64, taper: f64) -> Result<&GroundEffectTable, &str> {
        self.0
            .get_or_init(|| GroundEffectTable::for_wing(aspect_ratio, taper))
            .as_ref()
            .map_err(String::as_str)
    }

    /// A cell holding `table` already.
    pub fn with(table: GroundEffectTable) -> Self {
        LazyTable(Arc::new(OnceLock::from(Ok(table))))
    }

    /// Whether the table has been built.
    pub fn is_built(&self) -> bool {
        self.0.get().is_some()
    }
}
