//! Steady flight relations used by several analyses, written once.

/// Airspeed at which lift equals weight: V = sqrt(2 W / (rho S CL)) [ft/s], for weight W [lbf],
/// density rho [slug/ft^3], reference area S [ft^2] and lift coefficient CL (positive).
#[inline]
pub fn steady_airspeed(weight: f64, density: f64, area: f64, cl: f64) -> f64 {
    (2.0 * weight / (density * area * cl)).sqrt()
}
