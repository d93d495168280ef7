//! The U.S. Standard Atmosphere 1976 (0-86 km geometric), in English units.
//!
//! Geometric altitude Z is converted to geopotential H = r0 Z/(r0 + Z); within each
//! layer T = Tb + L (H - Hb) and the hydrostatic equation gives
//! P = Pb (Tb/T)^(g0/(R L)) (L != 0) or P = Pb exp(-g0 (H - Hb)/(R Tb)) (L = 0);
//! density is rho = P/(R T).

/// Effective earth radius for the geopotential conversion, 6,356,766 m [ft].
const R0: f64 = 6_356_766.0 / 0.3048;
/// Standard gravity of the 1976 atmosphere, 9.80665 m/s^2 [ft/s^2].
const G0: f64 = 9.806_65 / 0.3048;
/// Gas constant of air, 287.0531 J/(kg K) [ft lbf/(slug degR)].
const R_AIR: f64 = 287.0531 / (0.3048 * 0.3048 * 1.8);
/// Sea-level temperature, 288.15 K [degR].
const T_SL: f64 = 518.67;
/// Sea-level pressure, 101,325 Pa [lbf/ft^2].
const P_SL: f64 = 101_325.0 * 0.3048 * 0.3048 / 4.448_221_615_260_5;
/// Ratio of specific heats.
const GAMMA: f64 = 1.4;

/// Lowest altitude of the 1976 standard atmosphere's tables, -5 km [ft].
pub const ATMOSPHERE_BOTTOM: f64 = -5_000.0 / 0.3048;
/// Top of its seven layers, 86 km geometric [ft] (this module extends the last layer above,
/// where it reaches 0 K a few hundred thousand ft higher).
pub const ATMOSPHERE_TOP: f64 = 86_000.0 / 0.3048;
/// Height a launch may climb above its start [ft]: a 20 ft-lbf launch turned wholly into
/// height lifts a glider of W lbf by 20/W ft, so 950 ft covers any glider above 0.021 lbf.
pub const CLIMB_ALLOWANCE: f64 = 950.0;

/// Lowest ground altitude of a design file [ft]: below the shore of the Dead Sea (-1,412 ft),
/// the lowest land on Earth. (A course file may go down to [`ATMOSPHERE_BOTTOM`].)
pub const MIN_GROUND_ALTITUDE: f64 = -1_500.0;
/// Highest ground altitude of a design file [ft]: above Everest (29,032 ft), and with the
/// 50 ft launch and [`CLIMB_ALLOWANCE`] still inside the density table ([`TABLE_TOP`],
/// 36,000 ft), so a standard-atmosphere flight never leaves it.
pub const MAX_GROUND_ALTITUDE: f64 = 35_000.0;
/// Lowest air density a design or a polar accepts [slug/ft^3]: the standard atmosphere at
/// about 54,000 ft, far above the highest ground ([`MAX_GROUND_ALTITUDE`] is 7.4e-4). Below it
/// the speeds of a foam glider (V ~ 1/sqrt(rho)) leave every model's range: at 1e-300 a
/// polar printed speeds of 1e150 ft/s.
pub const MIN_AIR_DENSITY: f64 = 3.0e-4;
/// Highest air density a design or a polar accepts [slug/ft^3]: twice the standard sea-level
/// 2.3769e-3; the densest surface air (-89 C at the Dead Sea's pressure) is about 3.9e-3.
pub const MAX_AIR_DENSITY: f64 = 5.0e-3;
/// Lowest dynamic viscosity of air a design accepts [slug/(ft s)]: Sutherland's law at 150 K
/// (-123 C, colder than any air a glider flies in) gives 2.15e-7.
pub const MIN_AIR_VISCOSITY: f64 = 2.0e-7;
/// Highest dynamic viscosity of air a design accepts [slug/(ft s)]: Sutherland's law at 400 K
/// (127 C, hotter than any air a glider flies in) gives 4.8e-7; the handout's is 3.6366e-7.
pub const MAX_AIR_VISCOSITY: f64 = 5.0e-7;

/// Layer bases (geopotential km) and lapse rates (K/km), from the 1976 standard.
const LAYERS_KM: [(f64, f64); 7] = [
    (0.0, -6.5),
    (11.0, 0.0),
    (20.0, 1.0),
    (32.0, 2.8),
    (47.0, 0.0),
    (51.0, -2.8),
    (71.0, -2.0),
];

/// Air properties at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Temperature [degR].
    pub temperature: f64,
    /// Pressure [lbf/ft^2].
    pub pressure: f64,
    /// Density [slug/ft^3].
    pub density: f64,
    /// Speed of sound sqrt(gamma R T) [ft/s].
    pub speed_of_sound: f64,
}

/// Layer bases in English units: (H_base [ft], lapse [degR/ft], T_base [degR], P_base [lbf/ft^2]).
fn layers() -> &'static [(f64, f64, f64, f64); 7] {
    use std::sync::OnceLock;
    static TABLE: OnceLock<[(f64, f64, f64, f64); 7]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut out = [(0.0, 0.0, 0.0, 0.0); 7];
        let (mut t, mut p) = (T_SL, P_SL);
        for (i, &(h_km, l_km)) in LAYERS_KM.iter().enumerate() {
            let hb = h_km * 1000.0 / 0.3048;
            let lapse = l_km * 1.8 / (1000.0 / 0.3048);
            out[i] = (hb, lapse, t, p);
            if i + 1 < LAYERS_KM.len() {
                let top = LAYERS_KM[i + 1].0 * 1000.0 / 0.3048;
                let (tt, pt) = layer_state(hb, lapse, t, p, top);
                t = tt;
                p = pt;
            }
        }
        out
    })
}

fn layer_state(hb: f64, lapse: f64, tb: f64, pb: f64, h: f64) -> (f64, f64) {
    if lapse == 0.0 {
        (tb, pb * (-G0 * (h - hb) / (R_AIR * tb)).exp())
    } else {
        let t = tb + lapse * (h - hb);
        (t, pb * (tb / t).powf(G0 / (R_AIR * lapse)))
    }
}

/// Standard-atmosphere properties at geometric altitude `altitude` [ft] above sea level.
/// Below sea level the first layer is extended; above 86 km the last one is.
pub fn standard(altitude: f64) -> AirState {
    let (t, p) = temperature_pressure(altitude);
    AirState {
        temperature: t,
        pressure: p,
        density: p / (R_AIR * t),
        speed_of_sound: (GAMMA * R_AIR * t).sqrt(),
    }
}

/// Standard-atmosphere density [slug/ft^3] at geometric altitude [ft].
///
/// The equations of motion call this at every evaluation, and the troposphere's
/// P = Pb (Tb/T)^(g0/(R L)) costs a `pow` (14% of a gusty competition flight). So from
/// [`TABLE_BOTTOM`] to [`TABLE_TOP`] it reads a table of the exact formula instead:
/// 250 ft cells, each a degree-[`CHEBYSHEV_DEGREE`] Chebyshev interpolant through the exact
/// values at its Chebyshev points. Over half a cell the density changes by about 0.4%, a
/// nearly exponential e^(-z/H) with H about 30,000 ft, whose Chebyshev coefficients on a
/// cell fall as 2 (a/2)^n/n! with a = 125/H: the sixth is 1e-19, so the degree-5 table is
/// exact to rounding (tested against the formula to 1e-14). Elsewhere the formula itself.
pub fn standard_density(altitude: f64) -> f64 {
    if (TABLE_BOTTOM..TABLE_TOP).contains(&altitude) {
        let table = density_table();
        let u = (altitude - TABLE_BOTTOM) / TABLE_CELL;
        let i = (u as usize).min(table.len() - 1);
        // Cell coordinate x in [-1, 1], Clenshaw's recurrence.
        let x = 2.0 * (u - i as f64) - 1.0;
        let c = &table[i];
        let (mut b1, mut b2) = (0.0, 0.0);
        for &ck in c[1..].iter().rev() {
            let b0 = 2.0 * x * b1 - b2 + ck;
            b2 = b1;
            b1 = b0;
        }
        x * b1 - b2 + c[0]
    } else {
        exact_density(altitude)
    }
}

/// rho = P/(R T) from the layer formulas [slug/ft^3].
fn exact_density(altitude: f64) -> f64 {
    let (t, p) = temperature_pressure(altitude);
    p / (R_AIR * t)
}

/// Geometric altitudes covered by the density table [ft]: from well below sea level to just
/// under the tropopause (geopotential 11 km is geometric 36,152 ft), so one layer formula,
/// smooth, holds in every cell.
pub const TABLE_BOTTOM: f64 = -5_000.0;
pub const TABLE_TOP: f64 = 36_000.0;
const TABLE_CELL: f64 = 250.0;
/// Degree of each cell's interpolant.
pub const CHEBYSHEV_DEGREE: usize = 5;

type Cell = [f64; CHEBYSHEV_DEGREE + 1];

/// Chebyshev coefficients of the exact density in each table cell.
fn density_table() -> &'static [Cell] {
    use std::sync::OnceLock;
    static TABLE: OnceLock<Vec<Cell>> = OnceLock::new();
    TABLE.get_or_init(|| {
        const N: usize = CHEBYSHEV_DEGREE + 1;
        let cells = ((TABLE_TOP - TABLE_BOTTOM) / TABLE_CELL).round() as usize;
        (0..cells)
            .map(|i| {
                let lo = TABLE_BOTTOM + i as f64 * TABLE_CELL;
                // Values at the Chebyshev points x_j = cos(pi (j + 1/2)/N), then the discrete
                // cosine transform c_k = (2/N) sum_j f(x_j) cos(pi k (j + 1/2)/N), c_0 halved.
                let theta = |j: usize| std::f64::consts::PI * (j as f64 + 0.5) / N as f64;
                let f: Vec<f64> = (0..N)
                    .map(|j| exact_density(lo + 0.5 * TABLE_CELL * (theta(j).cos() + 1.0)))
                    .collect();
                std::array::from_fn(|k| {
                    let sum: f64 = (0..N).map(|j| f[j] * (k as f64 * theta(j)).cos()).sum();
                    sum * if k == 0 { 1.0 } else { 2.0 } / N as f64
                })
            })
            .collect()
    })
}

/// Temperature [degR] and pressure [lbf/ft^2] at geometric altitude [ft].
fn temperature_pressure(altitude: f64) -> (f64, f64) {
    let h = R0 * altitude / (R0 + altitude);
    let table = layers();
    let idx = table.iter().rposition(|l| h >= l.0).unwrap_or(0);
    let (hb, lapse, tb, pb) = table[idx];
    layer_state(hb, lapse, tb, pb, h)
}

/// The handout's density at the 5,000 ft launch site [slug/ft^3].
pub const HANDOUT_DENSITY_5000FT: f64 = 0.0020482;

/// How a flight evaluates air density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    /// 1976 standard atmosphere at the current altitude.
    Standard,
    /// A fixed density [slug/ft^3].
    Constant(f64),
}

impl Atmosphere {
    /// Density at geometric altitude [ft] [slug/ft^3].
    #[inline]
    pub fn density(&self, altitude: f64) -> f64 {
        match *self {
            Atmosphere::Standard => standard_density(altitude),
            Atmosphere::Constant(rho) => rho,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_values_are_the_standard_ones() {
        let a = standard(0.0);
        // 1.225 kg/m^3 = 0.0023769 slug/ft^3 (1976 standard table value).
        assert!((a.density - 0.002_376_9).abs() < 1e-7, "{}", a.density);
        assert!((a.temperature - 518.67).abs() < 1e-9);
        // 340.294 m/s = 1116.45 ft/s.
        assert!((a.speed_of_sound - 1116.45).abs() < 0.01);
    }

    #[test]
    fn handout_density_at_5000_ft() {
        // Handout Section I.D.3 gives 0.0020482 slug/ft^3 at 5,000 ft (5 significant figures).
        let rho = standard_density(5000.0);
        assert!((rho - HANDOUT_DENSITY_5000FT).abs() < 5e-8, "{rho}");
    }

    #[test]
    fn density_table_is_the_formula_to_rounding() {
        // Every 7.3 ft across the table (not aligned with its cells), and both sides of
        // every cell edge: the interpolant against the layer formula.
        let mut worst: f64 = 0.0;
        let mut z = TABLE_BOTTOM;
        while z < TABLE_TOP {
            let rel = (standard_density(z) - exact_density(z)).abs() / exact_density(z);
            worst = worst.max(rel);
            z += 7.3;
        }
        for k in 1..164 {
            let edge = TABLE_BOTTOM + k as f64 * TABLE_CELL;
            for z in [edge.next_down(), edge, edge.next_up()] {
                let rel = (standard_density(z) - exact_density(z)).abs() / exact_density(z);
                worst = worst.max(rel);
            }
        }
        // A few ulps: the interpolation error is below 1e-16 and Clenshaw adds rounding.
        assert!(worst < 1e-14, "worst relative error {worst:e}");
        // Outside the table the formula itself.
        for z in [TABLE_BOTTOM - 1.0, TABLE_TOP, 50_000.0] {
            assert_eq!(standard_density(z), exact_density(z));
        }
    }

    #[test]
    fn layers_are_continuous() {
        for &(h_km, _) in &LAYERS_KM[1..] {
            let h_geo = h_km * 1000.0 / 0.3048;
            let z = R0 * h_geo / (R0 - h_geo);
            let below = standard(z - 1e-6).density;
            let above = standard(z + 1e-6).density;
            assert!((below - above).abs() / below < 1e-9);
        }
    }
}
