//! Closed-form approximations of the modes (handout A9-A13) beside the exact roots.

use num_complex::Complex64;
use serde::Serialize;

use crate::linear::model::{LinearModel, Ratios};
use crate::linear::modes::{
    natural_frequency_and_damping, Cplx, GroupModes, Mode, ModeName, RootProperties, REAL_TOL,
};

/// A closed-form approximation of one mode beside the exact result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Approximation {
    pub mode: ModeName,
    /// Which formula.
    pub formula: &'static str,
    /// Approximate dimensional roots [1/s].
    pub eigenvalues_per_s: Vec<Cplx>,
    #[serde(flatten)]
    pub properties: RootProperties,
    pub natural_frequency_rad_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    /// 100 (approximate - exact)/|exact| of each property both have.
    pub percent_error: PercentError,
}

/// Percent errors of an approximation against the matching exact mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PercentError {
    pub damping_rate: Option<f64>,
    pub damped_frequency: Option<f64>,
    pub natural_frequency: Option<f64>,
    pub damping_ratio: Option<f64>,
}

fn pct(approx: Option<f64>, exact: Option<f64>) -> Option<f64> {
    match (approx, exact) {
        (Some(a), Some(e)) if e != 0.0 => Some(crate::numeric::percent_error(a, e)),
        _ => None,
    }
}

/// Roots of a x^2 + b x + c = 0.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> [Complex64; 2] {
    let disc = Complex64::new(b * b - 4.0 * a * c, 0.0).sqrt();
    [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)]
}

/// Build an approximation from its dimensional roots, compared with `exact`.
pub fn approximation(
    mode: ModeName,
    formula: &'static str,
    roots: &[Complex64],
    exact: &Mode,
) -> Approximation {
    let mut sorted: Vec<Complex64> = roots.to_vec();
    // Same ordering as the exact mode: the slower root first.
    sorted.sort_by(|a, b| (-a.re).total_cmp(&(-b.re)));
    if sorted.len() == 2 && sorted[0].im < sorted[1].im {
        sorted.swap(0, 1);
    }
    let properties = RootProperties::of(sorted[0]);
    let oscillatory = sorted.len() == 2 && sorted[0].im.abs() > REAL_TOL * sorted[0].norm();
    let (wn, zeta) = if oscillatory {
        let (wn, zeta) = natural_frequency_and_damping(sorted[0], sorted[1]);
        (Some(wn), Some(zeta))
    } else {
        (None, None)
    };
    Approximation {
        mode,
        formula,
        eigenvalues_per_s: sorted.iter().map(|&c| c.into()).collect(),
        properties,
        natural_frequency_rad_s: wn,
        damping_ratio: zeta,
        percent_error: PercentError {
            damping_rate: pct(
                Some(properties.damping_rate_per_s),
                Some(exact.properties.damping_rate_per_s),
            ),
            damped_frequency: pct(
                properties.damped_frequency_rad_s,
                exact.properties.damped_frequency_rad_s,
            ),
            natural_frequency: pct(wn, exact.natural_frequency_rad_s),
            damping_ratio: pct(zeta, exact.damping_ratio),
        },
    }
}

/// Short-period approximation (the alpha-qbar subsystem of the longitudinal matrices with
/// mu = theta = 0; Phillips' quadratic), dimensionless:
/// A lambda^2 + B lambda + C = 0 with A = R_yy (R_rho_x + CL_alphahat),
/// B = R_yy (CL_alpha + CD0) - Cm_qbar (R_rho_x + CL_alphahat) - Cm_alphahat (R_rho_x - CL_qbar),
/// C = -Cm_qbar (CL_alpha + CD0) - Cm_alpha (R_rho_x - CL_qbar).
pub fn short_period_roots(model: &LinearModel) -> [Complex64; 2] {
    let d = &model.derivatives;
    let r = model.reference.ratios();
    let a = r.r_yy * (r.r_rho_x + d.cl_alpha_hat);
    let b = r.r_yy * (d.cl_alpha + d.cd0)
        - d.cm_qbar * (r.r_rho_x + d.cl_alpha_hat)
        - d.cm_alpha_hat * (r.r_rho_x - d.cl_qbar);
    let c = -d.cm_qbar * (d.cl_alpha + d.cd0) - d.cm_alpha * (r.r_rho_x - d.cl_qbar);
    let s = model.reference.longitudinal_time_scale();
    quadratic_roots(a, b, c).map(|x| x * s)
}

/// Phugoid approximation in Phillips' structure (dimensional):
/// lambda = -sigma +- i sqrt(omega_n^2 - sigma^2), omega_n = (g/V0) sqrt(2 R_s),
/// sigma = sigma_D + sigma_q + sigma_Dq with
/// sigma_D = (g/V0) CD0/CL0, sigma_q = (g/V0) (CL0 - CD_alpha) Cm_qbar / D,
/// sigma_Dq = (g/V0) CD_qbar Cm_alpha / D, R_s = R_rho_x Cm_alpha / D,
/// D = R_rho_x Cm_alpha + (CD0 + CL_alpha) Cm_qbar.
///
/// These follow from the longitudinal matrices by letting the short period settle
/// (alpha' = qbar' = 0, CL_qbar << R_rho_x, Cm0 = 0). Phillips' improved form adds a pitch
/// phase term sigma_phi, whose expression could not be checked against the text here, so
/// it is left out (see the README).
pub fn phugoid_roots(model: &LinearModel) -> [Complex64; 2] {
    let d = &model.derivatives;
    let r: Ratios = model.reference.ratios();
    let g_v = model.reference.gravity / model.reference.airspeed;
    let den = r.r_rho_x * d.cm_alpha + (d.cd0 + d.cl_alpha) * d.cm_qbar;
    let r_s = r.r_rho_x * d.cm_alpha / den;
    let sigma = g_v
        * (d.cd0 / d.cl0 + (d.cl0 - d.cd_alpha) * d.cm_qbar / den + d.cd_qbar * d.cm_alpha / den);
    let wn2 = g_v * g_v * 2.0 * r_s;
    let wd = Complex64::new(wn2 - sigma * sigma, 0.0).sqrt();
    [
        Complex64::new(-sigma, 0.0) + Complex64::i() * wd,
        Complex64::new(-sigma, 0.0) - Complex64::i() * wd,
    ]
}

/// Roll approximation: lambda = Cl_pbar / R_xx (dimensionless).
pub fn roll_root(model: &LinearModel) -> Complex64 {
    let r = model.reference.ratios();
    Complex64::new(
        model.derivatives.cl_pbar / r.r_xx * model.reference.lateral_time_scale(),
        0.0,
    )
}

/// Spiral approximation:
/// lambda = -R_gy (Cl_beta Cn_rbar - Cl_rbar Cn_beta)/(Cl_beta Cn_pbar - Cl_pbar Cn_beta)
/// (dimensionless).
pub fn spiral_root(model: &LinearModel) -> Complex64 {
    let d = &model.derivatives;
    let r = model.reference.ratios();
    let lam = -r.r_gy * (d.cl_beta * d.cn_rbar - d.cl_rbar * d.cn_beta)
        / (d.cl_beta * d.cn_pbar - d.cl_pbar * d.cn_beta);
    Complex64::new(lam * model.reference.lateral_time_scale(), 0.0)
}

/// Dutch-roll approximation: the sideslip-yaw subsystem of the lateral matrices (roll,
/// bank and the Ixz coupling neglected), dimensionless:
/// R_rho_y R_zz lambda^2 - (R_rho_y Cn_rbar + R_zz CY_beta) lambda +
/// CY_beta Cn_rbar + (R_rho_y - CY_rbar) Cn_beta = 0.
/// This is the classical two-degree-of-freedom form, not Phillips' improved Dutch-roll
/// approximation (2nd ed. Eqs. 11.47-11.49 as cited), which could not be checked here.
pub fn dutch_roll_roots(model: &LinearModel) -> [Complex64; 2] {
    let d = &model.derivatives;
    let r = model.reference.ratios();
    let a = r.r_rho_y * r.r_zz;
    let b = -(r.r_rho_y * d.cn_rbar + r.r_zz * d.cy_beta);
    let c = d.cy_beta * d.cn_rbar + (r.r_rho_y - d.cy_rbar) * d.cn_beta;
    let s = model.reference.lateral_time_scale();
    quadratic_roots(a, b, c).map(|x| x * s)
}

/// Every approximation beside its exact mode (modes missing from `exact` are skipped).
pub fn approximations(
    model: &LinearModel,
    long: &GroupModes,
    lat: &GroupModes,
) -> Vec<Approximation> {
    let mut out = Vec::new();
    if let Some(m) = long.mode(ModeName::ShortPeriod) {
        out.push(approximation(
            ModeName::ShortPeriod,
            "alpha-qbar quadratic (Phillips short-period approximation)",
            &short_period_roots(model),
            m,
        ));
    }
    if let Some(m) = long.mode(ModeName::Phugoid) {
        out.push(approximation(
            ModeName::Phugoid,
            "sigma_D + sigma_q + sigma_Dq with R_s (Phillips' structure, without sigma_phi)",
            &phugoid_roots(model),
            m,
        ));
    }
    if let Some(m) = lat.mode(ModeName::Roll) {
        out.push(approximation(
            ModeName::Roll,
            "Cl_pbar / R_xx",
            &[roll_root(model)],
            m,
        ));
    }
    if let Some(m) = lat.mode(ModeName::Spiral) {
        out.push(approximation(
            ModeName::Spiral,
            "-R_gy (Cl_b Cn_r - Cl_r Cn_b)/(Cl_b Cn_p - Cl_p Cn_b)",
            &[spiral_root(model)],
            m,
        ));
    }
    if let Some(m) = lat.mode(ModeName::DutchRoll) {
        out.push(approximation(
            ModeName::DutchRoll,
            "sideslip-yaw quadratic (classical two-degree-of-freedom approximation)",
            &dutch_roll_roots(model),
            m,
        ));
    }
    out
}
