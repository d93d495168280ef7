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

/// Standard-atmosphere density [slug/ft^3] at geometric altitude [ft] (the equations of
/// motion call this at every evaluation, so it skips the speed of sound).
pub fn standard_density(altitude: f64) -> f64 {
    let (t, p) = temperature_pressure(altitude);
    p / (R_AIR * t)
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
