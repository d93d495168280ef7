//! The universal ground-effect table: the lifting line's ground-effect ratios at the nodes of
//! [`crate::model::GroundEffectTable`] (3 angles x 81 heights x lift and drag) for a grid of
//! straight wings, aspect ratio b^2/S by taper ratio, computed once and shipped with the crate
//! (`ground_effect_ratios.bin`, written by `cargo run --release --example ground_effect_table`).
//!
//! The ratios of a straight wing with ideal sections depend on its shape only (aspect and
//! taper ratio), h/b and alpha: lengths scale out of the lifting line's equations. A wing's
//! node ratios are the tensor-product 4-point Lagrange interpolant of the grid's,
//! r(v, s) = sum_m sum_n w_m(v) w_n(s) r(v_m, s_n), v = ln(b^2/S), s = sqrt(taper), on the
//! 4 x 4 nodes around the wing (one-sided at the edges of the grid): exact for cubics, so the
//! error falls as the fourth power of the node spacing (tests/ground_effect.rs measures it).
//!
//! Regenerate after any change to the lifting line; a test compares the shipped values with
//! direct solutions at nodes and says so when they differ.

use std::sync::OnceLock;

use rayon::prelude::*;

use crate::model::ground_effect::{node_ratios, NodeRatios, NODES, TABLE_ALPHAS, TABLE_ELEMENTS};

/// Evenly spaced nodes of one coordinate from `lo` to `hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub count: usize,
}

impl Axis {
    /// Node `i`.
    pub fn node(&self, i: usize) -> f64 {
        self.lo + (self.hi - self.lo) * i as f64 / (self.count - 1) as f64
    }

    /// The 4-point Lagrange stencil at `x`: its first node j and the weights of nodes
    /// j..j+4, w_m(s) = prod_{n != m} (s - n)/(m - n) with s = (x - x_j)/step, on the interval
    /// around x (the first or last four nodes at the ends); `None` outside [lo, hi].
    fn stencil(&self, x: f64) -> Option<(usize, [f64; 4])> {
        let last = (self.count - 1) as f64;
        let u = (x - self.lo) / (self.hi - self.lo) * last;
        // Rounding of the coordinate's map at the ends of the grid.
        if !(-1e-9..=last + 1e-9).contains(&u) {
            return None;
        }
        let interval = (u.max(0.0) as usize).min(self.count - 2);
        let j = interval.saturating_sub(1).min(self.count - 4);
        let s = u - j as f64;
        let (a, b, c, d) = (s, s - 1.0, s - 2.0, s - 3.0);
        Some((
            j,
            [
                -b * c * d / 6.0,
                a * c * d / 2.0,
                -a * b * d / 2.0,
                a * b * c / 6.0,
            ],
        ))
    }

    /// Every other node (the count must be odd and at least 7, so that four remain).
    fn coarsened(&self) -> Option<Axis> {
        (self.count % 2 == 1 && self.count >= 7).then_some(Axis {
            count: self.count.div_ceil(2),
            ..*self
        })
    }
}

/// The wings of a universal table: aspect ratios evenly spaced in ln(b^2/S), taper ratios
/// evenly spaced in sqrt(taper) (the ratios change fastest toward a pointed tip), and the
/// lifting line's elements per semispan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// ln(aspect ratio).
    pub log_aspect_ratio: Axis,
    /// sqrt(taper ratio).
    pub sqrt_taper: Axis,
    pub elements: usize,
}

impl Grid {
    /// The grid of the shipped table: aspect ratio 3 to 126.9 (the course baseline is 12; the
    /// optimizer's wings at their Eq. 1 limit reach 70), taper ratio 0 to 1.
    pub const SHIPPED: Grid = Grid {
        log_aspect_ratio: Axis {
            lo: 1.098_612_288_668_109_8, // ln 3
            // ln(3 20^1.25): the nodes of ln 3..ln 60 in 16 steps, four steps further.
            hi: 4.843_277_630_610_598, // ln 126.9
            count: 21,
        },
        sqrt_taper: Axis {
            lo: 0.0,
            hi: 1.0,
            count: 17,
        },
        elements: TABLE_ELEMENTS,
    };

    /// Aspect ratio of node `i`.
    pub fn aspect_ratio(&self, i: usize) -> f64 {
        self.log_aspect_ratio.node(i).exp()
    }

    /// Taper ratio of node `j`.
    pub fn taper(&self, j: usize) -> f64 {
        self.sqrt_taper.node(j).powi(2)
    }

    fn len(&self) -> usize {
        self.log_aspect_ratio.count * self.sqrt_taper.count
    }
}

/// Node ratios of the grid's wings, `NodeRatios::LEN` per wing, aspect ratio major.
#[derive(Debug, Clone, PartialEq)]
pub struct UniversalTable {
    pub grid: Grid,
    values: Vec<f32>,
}

const MAGIC: &[u8; 8] = b"GSGE0001";

impl UniversalTable {
    /// Solve the lifting line for every wing of the grid (on the current rayon pool).
    pub fn generate(grid: Grid) -> Result<Self, String> {
        let wings: Vec<(usize, usize)> = (0..grid.log_aspect_ratio.count)
            .flat_map(|i| (0..grid.sqrt_taper.count).map(move |j| (i, j)))
            .collect();
        let blocks = wings
            .par_iter()
            .map(|&(i, j)| {
                let (ar, taper) = (grid.aspect_ratio(i), grid.taper(j));
                node_ratios(ar, taper, grid.elements)
                    .map_err(|e| format!("aspect ratio {ar}, taper {taper}: {e}"))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let values = blocks.iter().flat_map(|b| b.0.iter().map(|&x| x as f32));
        Ok(UniversalTable {
            grid,
            values: values.collect(),
        })
    }

    /// The shipped table, or `None` when the file does not fit this code (its nodes, angles or
    /// element count differ: every wing then gets direct solves until it is regenerated).
    pub fn shipped() -> Option<&'static UniversalTable> {
        static TABLE: OnceLock<Option<UniversalTable>> = OnceLock::new();
        TABLE
            .get_or_init(|| {
                let t = UniversalTable::from_bytes(include_bytes!("ground_effect_ratios.bin"));
                t.ok().filter(|t| t.grid == Grid::SHIPPED)
            })
            .as_ref()
    }

    /// The stored ratios of grid wing (aspect-ratio node `i`, taper node `j`).
    pub fn at_node(&self, i: usize, j: usize) -> NodeRatios {
        let k = (i * self.grid.sqrt_taper.count + j) * NodeRatios::LEN;
        let block = &self.values[k..k + NodeRatios::LEN];
        NodeRatios(block.iter().map(|&x| x as f64).collect())
    }

    /// The node ratios of a wing of `aspect_ratio` and `taper`, interpolated; `None` outside
    /// the grid.
    pub fn node_ratios(&self, aspect_ratio: f64, taper: f64) -> Option<NodeRatios> {
        let (i0, wa) = self.grid.log_aspect_ratio.stencil(aspect_ratio.ln())?;
        let (j0, wt) = self.grid.sqrt_taper.stencil(taper.sqrt())?;
        let mut out = vec![0.0; NodeRatios::LEN];
        for (di, a) in wa.iter().enumerate() {
            for (dj, t) in wt.iter().enumerate() {
                let k = ((i0 + di) * self.grid.sqrt_taper.count + j0 + dj) * NodeRatios::LEN;
                let block = &self.values[k..k + NodeRatios::LEN];
                for (o, &x) in out.iter_mut().zip(block) {
                    *o += a * t * x as f64;
                }
            }
        }
        Some(NodeRatios(out))
    }

    /// The table on every other node in both coordinates (for convergence studies).
    pub fn coarsened(&self) -> Option<UniversalTable> {
        let grid = Grid {
            log_aspect_ratio: self.grid.log_aspect_ratio.coarsened()?,
            sqrt_taper: self.grid.sqrt_taper.coarsened()?,
            ..self.grid
        };
        let mut values = Vec::with_capacity(grid.len() * NodeRatios::LEN);
        for i in (0..self.grid.log_aspect_ratio.count).step_by(2) {
            for j in (0..self.grid.sqrt_taper.count).step_by(2) {
                let k = (i * self.grid.sqrt_taper.count + j) * NodeRatios::LEN;
                values.extend_from_slice(&self.values[k..k + NodeRatios::LEN]);
            }
        }
        Some(UniversalTable { grid, values })
    }
}

/// The file format, little-endian: the magic `GSGE0001`; u32 elements per semispan, height
/// nodes, angles, aspect-ratio nodes, taper nodes; f64 ln AR from and to, sqrt(taper) from and to,
/// the angles [rad], the first and last height node in (h/b)^(1/4); then the ratios as f32
/// (relative rounding 6e-8), `NodeRatios::LEN` per wing, aspect ratio major.
impl UniversalTable {
    /// The table as the bytes of its file.
    pub fn to_bytes(&self) -> Vec<u8> {
        let g = &self.grid;
        let mut out = MAGIC.to_vec();
        let counts = [
            g.elements,
            NODES,
            TABLE_ALPHAS.len(),
            g.log_aspect_ratio.count,
            g.sqrt_taper.count,
        ];
        for n in counts {
            out.extend((n as u32).to_le_bytes());
        }
        for x in header_reals(g) {
            out.extend(x.to_le_bytes());
        }
        for x in &self.values {
            out.extend(x.to_le_bytes());
        }
        out
    }

    /// The table a file holds, refused when its heights or angles are not this code's.
    pub fn from_bytes(bytes: &[u8]) -> Result<UniversalTable, String> {
        let rest = bytes
            .strip_prefix(MAGIC)
            .ok_or("not a ground-effect table (magic)")?;
        let (counts, rest) = rest.split_at_checked(20).ok_or("truncated header")?;
        let n: Vec<usize> = counts
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap()) as usize)
            .collect();
        let axis = |count| Axis {
            lo: 0.0,
            hi: 1.0,
            count,
        };
        let mut grid = Grid {
            log_aspect_ratio: axis(n[3]),
            sqrt_taper: axis(n[4]),
            elements: n[0],
        };
        let (reals, rest) = rest.split_at_checked(72).ok_or("truncated header")?;
        let r: Vec<f64> = reals
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        (grid.log_aspect_ratio.lo, grid.log_aspect_ratio.hi) = (r[0], r[1]);
        (grid.sqrt_taper.lo, grid.sqrt_taper.hi) = (r[2], r[3]);
        if n[1] != NODES || n[2] != TABLE_ALPHAS.len() || r != header_reals(&grid) {
            return Err("heights or angles differ from this code's table".into());
        }
        if grid.log_aspect_ratio.count < 4 || grid.sqrt_taper.count < 4 {
            return Err("fewer than four nodes in a coordinate".into());
        }
        if rest.len() != 4 * grid.len() * NodeRatios::LEN {
            return Err("wrong number of values".into());
        }
        let values = rest
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        Ok(UniversalTable { grid, values })
    }
}

/// The header's f64 fields.
fn header_reals(g: &Grid) -> [f64; 9] {
    use crate::model::ground_effect::{T_FIRST, T_LAST};
    let [a0, a1, a2] = TABLE_ALPHAS;
    let (v, t) = (g.log_aspect_ratio, g.sqrt_taper);
    [v.lo, v.hi, t.lo, t.hi, a0, a1, a2, T_FIRST, T_LAST]
}
