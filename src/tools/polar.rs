//! Static performance and stability tables (handout A15-A21, report item 8): steady flight
//! at each angle of attack, the fitted drag polar, characteristic speeds and the no-wind
//! glide from the launch platform.

use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::model::aerodynamics::{AeroSwitches, Flow};
use crate::model::aircraft::Glider;
use crate::model::steady::steady_airspeed;

/// Options of `glidersim polar`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarOptions {
    /// Angle-of-attack grid: first, last, step [deg].
    pub alpha_deg: (f64, f64, f64),
    /// Density [slug/ft^3].
    pub density: f64,
    /// Include the stall blend (when the file has one).
    pub stall: bool,
    /// Override of the aircraft CLmax.
    pub cl_max: Option<f64>,
    /// CL range of the drag-polar fit; none fits the attached-flow points (stall blend
    /// weight of the flat plate below 1%).
    pub fit_cl: Option<(f64, f64)>,
}

/// One row of the table: steady flight with lift equal to weight at angle of attack alpha
/// (qbar = alpha_hat = beta = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PolarPoint {
    pub alpha_deg: f64,
    pub cl: f64,
    pub cd: f64,
    pub cm: f64,
    /// L/D = CL/CD, also the no-wind glide ratio.
    pub lift_to_drag: f64,
    /// V = sqrt(2 W/(rho S CL)) [ft/s]; none where CL <= 0.
    pub velocity_ft_s: Option<f64>,
    /// D = (rho V^2/2) S CD [lbf].
    pub drag_lbf: Option<f64>,
    /// P = D V [ft lbf/s].
    pub power_ft_lbf_s: Option<f64>,
    /// Static margin -(dCm/dalpha)/(dCL/dalpha), fraction of the mean chord.
    pub static_margin: f64,
    /// No-wind glide ratio CL/CD.
    pub glide_ratio: f64,
    /// Sink rate V sin(gamma), gamma = atan(CD/CL) [ft/s].
    pub sink_rate_ft_s: Option<f64>,
    /// Pitch stability derivative dCm/dalpha [1/rad].
    pub cm_alpha: f64,
    /// Roll stability derivative Cl_beta [1/rad].
    pub cl_beta: f64,
    /// Yaw stability derivative Cn_beta [1/rad].
    pub cn_beta: f64,
    /// Aerodynamic center at this alpha (handout A21, [`SteadyFlight::aerodynamic_center`]);
    /// none where it is not defined.
    pub aerodynamic_center: Option<AerodynamicCenter>,
}

/// Location of the aerodynamic center relative to the CG, body axes [ft]: x forward, z down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AerodynamicCenter {
    pub x_ft: f64,
    pub z_ft: f64,
}

/// CD = CD0 + CD1 CL + CD2 CL^2, least squares over the table's points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DragPolar {
    pub cd0: f64,
    pub cd1: f64,
    pub cd2: f64,
    /// Oswald efficiency e = 1/(pi R_A CD2).
    pub oswald_efficiency: f64,
    /// Range of CL fitted.
    pub cl_min: f64,
    pub cl_max: f64,
    /// Largest |CD_model - CD_fit| over the fitted points.
    pub max_residual: f64,
    /// Which points were fitted.
    pub fitted: String,
}

/// A characteristic speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Speed {
    pub cl: f64,
    pub velocity_ft_s: f64,
}

/// Where the CLmax of the stall speed came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StallSpeed {
    pub cl_max: f64,
    pub velocity_ft_s: f64,
    pub source: String,
}

/// A steady glide at one angle of attack from the 50 ft platform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Glide {
    pub alpha_deg: f64,
    pub glide_ratio: f64,
    /// 50 ft x L/D [ft].
    pub distance_ft: f64,
    pub velocity_ft_s: f64,
    pub sink_rate_ft_s: f64,
}

/// Best glide ratio or minimum sink, at the angle of attack found by a golden-section search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimum {
    pub alpha_deg: f64,
    pub value: f64,
    pub velocity_ft_s: f64,
}

/// Everything `glidersim polar` reports for one file.
#[derive(Debug, Clone, Serialize)]
pub struct PolarReport {
    pub name: String,
    pub density_slug_ft3: f64,
    pub points: Vec<PolarPoint>,
    pub drag_polar: Option<DragPolar>,
    pub stall_speed: Option<StallSpeed>,
    /// Minimum-drag speed V_MD of the fitted polar (CL = sqrt(CD0/CD2)).
    pub min_drag: Option<Speed>,
    /// Minimum-power speed V_MDV of the fitted polar.
    pub min_power: Option<Speed>,
    pub best_glide: Option<Optimum>,
    pub min_sink: Option<Optimum>,
    /// Handout A16: steady glide at alpha = 0 and at the trim alpha (Cm = 0).
    pub glide_at_zero_alpha: Option<Glide>,
    pub glide_at_trim: Option<Glide>,
}

/// Steady-flight aerodynamics of a glider at one angle of attack.
pub struct SteadyFlight<'a> {
    pub glider: &'a Glider,
    pub density: f64,
    pub switches: AeroSwitches,
}

impl SteadyFlight<'_> {
    /// (CL, CD, Cm) at alpha [rad], qbar = alpha_hat = beta = 0, out of ground effect.
    pub fn coefficients(&self, alpha: f64) -> (f64, f64, f64) {
        let f = Flow {
            alpha,
            height_over_span: f64::INFINITY,
            ..Default::default()
        };
        let c = self.glider.aero.coefficients(&f, self.switches).base;
        (c.cl, c.cd, c.cm)
    }

    /// Lift-equals-weight speed sqrt(2 W/(rho S CL)) [ft/s].
    pub fn velocity(&self, cl: f64) -> Option<f64> {
        (cl > 0.0).then(|| {
            steady_airspeed(
                self.glider.mass.weight,
                self.density,
                self.glider.wing_area,
                cl,
            )
        })
    }

    /// One table row.
    pub fn point(&self, alpha: f64) -> PolarPoint {
        let (cl, cd, cm) = self.coefficients(alpha);
        let h = 1e-6;
        let (clp, _, cmp) = self.coefficients(alpha + h);
        let (clm, _, cmm) = self.coefficients(alpha - h);
        let cl_a = (clp - clm) / (2.0 * h);
        let cm_a = (cmp - cmm) / (2.0 * h);
        let v = self.velocity(cl);
        let q_s = v.map(|v| 0.5 * self.density * v * v * self.glider.wing_area);
        let drag = q_s.map(|q| q * cd);
        let gamma = (cd / cl).atan();
        PolarPoint {
            alpha_deg: alpha.to_degrees(),
            cl,
            cd,
            cm,
            lift_to_drag: cl / cd,
            velocity_ft_s: v,
            drag_lbf: drag,
            power_ft_lbf_s: drag.zip(v).map(|(d, v)| d * v),
            static_margin: -cm_a / cl_a,
            glide_ratio: cl / cd,
            sink_rate_ft_s: v.map(|v| v * gamma.sin()),
            cm_alpha: cm_a,
            cl_beta: self.glider.aero.roll.beta,
            cn_beta: self.glider.aero.yaw.beta,
            aerodynamic_center: self.aerodynamic_center(alpha),
        }
    }

    /// Aerodynamic center at alpha [rad]: the point of the body x-z plane about which the
    /// pitching moment does not change with alpha, to first and second order (Phillips,
    /// *Mechanics of Flight*, 2nd ed., Sec. 4.8, Eqs. 4.8.29-31; MachUpX `Scene.aero_center`).
    ///
    /// With the normal and axial force coefficients CN = CL cos(a) + CD sin(a) and
    /// CA = CD cos(a) - CL sin(a), the moment about a point (x, z) from the CG (body axes, x
    /// forward, z down, in mean chords c = S/b) is Cm_P = Cm - x CN + z CA, Cm about the CG.
    /// Setting its first and second alpha derivatives to zero,
    ///
    ///   x = (CA_a Cm_aa - Cm_a CA_aa) / D,  z = (CN_a Cm_aa - Cm_a CN_aa) / D,
    ///   D = CA_a CN_aa - CN_a CA_aa,
    ///
    /// returned in ft (x c, z c). The derivatives are five-point central differences with a
    /// step of [`AC_ALPHA_STEP`] (error about 1e-10 of the coefficients' scale). Undefined
    /// (`None`) where D vanishes against its two terms (within 1e-8 of |CA_a CN_aa| +
    /// |CN_a CA_aa|, the differences' noise: the forces then do not fix a point, as for a
    /// force that does not turn or grow with alpha) or a result is not finite.
    pub fn aerodynamic_center(&self, alpha: f64) -> Option<AerodynamicCenter> {
        let h = AC_ALPHA_STEP;
        let at = |k: f64| {
            let a = alpha + k * h;
            let (cl, cd, cm) = self.coefficients(a);
            let (s, c) = a.sin_cos();
            [cl * c + cd * s, cd * c - cl * s, cm]
        };
        let (m2, m1, z0, p1, p2) = (at(-2.0), at(-1.0), at(0.0), at(1.0), at(2.0));
        let d1 = |i: usize| (m2[i] - 8.0 * m1[i] + 8.0 * p1[i] - p2[i]) / (12.0 * h);
        let d2 = |i: usize| {
            (-m2[i] + 16.0 * m1[i] - 30.0 * z0[i] + 16.0 * p1[i] - p2[i]) / (12.0 * h * h)
        };
        let (cn_a, ca_a, cm_a) = (d1(0), d1(1), d1(2));
        let (cn_aa, ca_aa, cm_aa) = (d2(0), d2(1), d2(2));
        let (t1, t2) = (ca_a * cn_aa, cn_a * ca_aa);
        let det = t1 - t2;
        if det.is_nan() || det.abs() <= 1e-8 * (t1.abs() + t2.abs()) {
            return None;
        }
        let chord = self.glider.mean_chord();
        let x = (ca_a * cm_aa - cm_a * ca_aa) / det * chord;
        let z = (cn_a * cm_aa - cm_a * cn_aa) / det * chord;
        (x.is_finite() && z.is_finite()).then_some(AerodynamicCenter { x_ft: x, z_ft: z })
    }
}

/// Alpha step of the aerodynamic center's differences [rad]: five-point differences err by
/// about h^4 (1e-12) and lose about eps/h^2 (2e-10) to rounding, the balance near 1e-3.
pub const AC_ALPHA_STEP: f64 = 1e-3;

/// Least-squares fit CD = c0 + c1 CL + c2 CL^2 (normal equations, 3x3).
pub fn fit_drag_polar(points: &[(f64, f64)], aspect_ratio: f64) -> Option<DragPolar> {
    if points.len() < 3 {
        return None;
    }
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    for &(cl, cd) in points {
        let row = nalgebra::Vector3::new(1.0, cl, cl * cl);
        m += row * row.transpose();
        rhs += row * cd;
    }
    let c = m.lu().solve(&rhs)?;
    let max_residual = points
        .iter()
        .map(|&(cl, cd)| (cd - (c[0] + c[1] * cl + c[2] * cl * cl)).abs())
        .fold(0.0, f64::max);
    let (cl_min, cl_max) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    Some(DragPolar {
        cd0: c[0],
        cd1: c[1],
        cd2: c[2],
        oswald_efficiency: 1.0 / (std::f64::consts::PI * aspect_ratio * c[2]),
        cl_min,
        cl_max,
        max_residual,
        fitted: String::new(),
    })
}

/// Minimum-drag and minimum-power lift coefficients of a parabolic polar.
/// Drag D = qS CD0 + CD1 W + CD2 W^2/(qS) is least at qS = W sqrt(CD2/CD0), i.e.
/// CL_MD = sqrt(CD0/CD2); power D V is least where 3 CD0 (qS)^2 + CD1 W qS - CD2 W^2 = 0.
pub fn characteristic_cl(p: &DragPolar) -> Option<(f64, f64)> {
    if !(p.cd0 > 0.0 && p.cd2 > 0.0) {
        return None;
    }
    let cl_md = (p.cd0 / p.cd2).sqrt();
    // With x = qS/W: 3 CD0 x^2 + CD1 x - CD2 = 0, CL = 1/x.
    let x = (-p.cd1 + (p.cd1 * p.cd1 + 12.0 * p.cd0 * p.cd2).sqrt()) / (6.0 * p.cd0);
    Some((cl_md, 1.0 / x))
}

fn grid(first: f64, last: f64, step: f64) -> Result<Vec<f64>> {
    if !(step > 0.0 && step.is_finite() && first.is_finite() && last.is_finite() && last >= first) {
        return Err(Error::out_of_range(
            Parameter::AlphaGrid,
            format!("{first}:{last}:{step}"),
            "needs MIN <= MAX and a positive STEP",
        ));
    }
    let n = ((last - first) / step + 1e-9).floor() as usize;
    if n > 100_000 {
        return Err(Error::out_of_range(
            Parameter::AlphaGrid,
            format!("{first}:{last}:{step}"),
            "has more than 100,000 points",
        ));
    }
    Ok((0..=n).map(|i| first + i as f64 * step).collect())
}

/// Build the report.
pub fn polar(glider: &Glider, opts: &PolarOptions) -> Result<PolarReport> {
    let sf = SteadyFlight {
        glider,
        density: opts.density,
        switches: AeroSwitches {
            stall: opts.stall,
            ground_effect: false,
            ground_model: crate::model::aerodynamics::GroundEffectModel::LiftingLine,
        },
    };
    if !(opts.density.is_finite()
        && (crate::model::atmosphere::MIN_AIR_DENSITY..=crate::model::atmosphere::MAX_AIR_DENSITY)
            .contains(&opts.density))
    {
        return Err(Error::out_of_range(
            Parameter::Density,
            crate::design::domains::number(opts.density),
            format!(
                "must be within {}..={} slug/ft^3 (air a glider flies in: the standard atmosphere at 54,000 ft to twice its sea-level density)",
                crate::model::atmosphere::MIN_AIR_DENSITY,
                crate::model::atmosphere::MAX_AIR_DENSITY
            ),
        ));
    }
    if let Some(c) = opts.cl_max {
        if !(c.is_finite() && c > 0.0) {
            return Err(Error::out_of_range(Parameter::ClMax, c, "must be positive"));
        }
    }
    if let Some((lo, hi)) = opts.fit_cl {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(Error::out_of_range(
                Parameter::FitClRange,
                format!("{lo}:{hi}"),
                "needs finite MIN < MAX",
            ));
        }
    }
    let alphas = grid(opts.alpha_deg.0, opts.alpha_deg.1, opts.alpha_deg.2)?;
    let points: Vec<PolarPoint> = alphas.iter().map(|a| sf.point(a.to_radians())).collect();
    let attached = |alpha_deg: f64| match (opts.stall && glider.aero.use_stall, glider.aero.stall) {
        (true, Some(s)) => s.attached_weight(alpha_deg.to_radians()) >= 0.99,
        _ => true,
    };
    let (fit_points, fitted): (Vec<(f64, f64)>, String) = match opts.fit_cl {
        Some((lo, hi)) => (
            points
                .iter()
                .filter(|p| p.cl >= lo && p.cl <= hi)
                .map(|p| (p.cl, p.cd))
                .collect(),
            format!("points with {lo} <= CL <= {hi}"),
        ),
        None => (
            points
                .iter()
                .filter(|p| attached(p.alpha_deg))
                .map(|p| (p.cl, p.cd))
                .collect(),
            "attached-flow points (flat-plate blend weight below 1%)".into(),
        ),
    };
    if let Some((lo, hi)) = opts.fit_cl {
        // Three points determine the quadratic; fewer leave the polar undefined.
        if fit_points.len() < 3 {
            return Err(Error::out_of_range(
                Parameter::FitClRange,
                format!("{lo}:{hi}"),
                format!(
                    "holds {} point(s) of the table (CL from {:.4} to {:.4}); the quadratic polar needs 3",
                    fit_points.len(),
                    points.iter().map(|p| p.cl).fold(f64::INFINITY, f64::min),
                    points.iter().map(|p| p.cl).fold(f64::NEG_INFINITY, f64::max)
                ),
            ));
        }
    }
    let drag_polar =
        fit_drag_polar(&fit_points, glider.aspect_ratio()).map(|d| DragPolar { fitted, ..d });
    let (min_drag, min_power) = match drag_polar.as_ref().and_then(characteristic_cl) {
        Some((cl_md, cl_mdv)) => (
            sf.velocity(cl_md).map(|v| Speed {
                cl: cl_md,
                velocity_ft_s: v,
            }),
            sf.velocity(cl_mdv).map(|v| Speed {
                cl: cl_mdv,
                velocity_ft_s: v,
            }),
        ),
        None => (None, None),
    };
    let stall_speed = match (opts.cl_max, glider.aero.stall) {
        (Some(c), _) => Some((c, "as given".to_string())),
        (None, Some(s)) => Some((
            glider.aero.lift.cl0 + glider.aero.lift.alpha * s.alpha_blend,
            format!(
                "CL0 + CL_alpha alpha_blend at the stall model's blend angle {:.3} deg",
                s.alpha_blend.to_degrees()
            ),
        )),
        (None, None) => None,
    }
    .and_then(|(c, source)| {
        sf.velocity(c).map(|v| StallSpeed {
            cl_max: c,
            velocity_ft_s: v,
            source,
        })
    });
    // Optima over the positive-lift part of the grid, refined by golden section.
    let (lo, hi) = (opts.alpha_deg.0.to_radians(), opts.alpha_deg.1.to_radians());
    let lift_from = first_positive_lift(&sf, lo, hi);
    let optimum = |f: &dyn Fn(f64) -> f64| -> Option<Optimum> {
        let a0 = lift_from?;
        // Coarse scan for the bracket, then golden section inside it.
        let n = 400;
        let step = (hi - a0) / n as f64;
        let (k, _) = (1..=n)
            .map(|k| (k, f(a0 + k as f64 * step)))
            .max_by(|x, y| x.1.total_cmp(&y.1))?;
        let a = crate::numeric::golden_max(
            f,
            a0 + (k as f64 - 1.0) * step,
            (a0 + (k as f64 + 1.0) * step).min(hi),
            1e-12,
        );
        let (cl, _, _) = sf.coefficients(a);
        Some(Optimum {
            alpha_deg: a.to_degrees(),
            value: f(a),
            velocity_ft_s: sf.velocity(cl)?,
        })
    };
    let ld = |a: f64| {
        let (cl, cd, _) = sf.coefficients(a);
        cl / cd
    };
    let best_glide = optimum(&ld);
    let neg_sink = |a: f64| {
        let (cl, cd, _) = sf.coefficients(a);
        match sf.velocity(cl) {
            Some(v) => -v * (cd / cl).atan().sin(),
            None => f64::NEG_INFINITY,
        }
    };
    let min_sink = optimum(&neg_sink).map(|o| Optimum {
        value: -o.value,
        ..o
    });
    let glide = |a: f64| -> Option<Glide> {
        let p = sf.point(a);
        Some(Glide {
            alpha_deg: a.to_degrees(),
            glide_ratio: p.glide_ratio,
            distance_ft: crate::sim::launch::PLATFORM_HEIGHT * p.glide_ratio,
            velocity_ft_s: p.velocity_ft_s?,
            sink_rate_ft_s: p.sink_rate_ft_s?,
        })
    };
    let trim = glider.aero.pitch.trim_alpha();
    Ok(PolarReport {
        name: glider.name.clone(),
        density_slug_ft3: opts.density,
        points,
        drag_polar,
        stall_speed,
        min_drag,
        min_power,
        best_glide,
        min_sink,
        glide_at_zero_alpha: glide(0.0),
        glide_at_trim: trim.and_then(glide),
    })
}

/// The competition flight's simulated range [ft] beside the steady-glide estimate: the
/// launch at the file's energy (or the 20 ft-lbf rule maximum) with the default options.
pub fn simulated_range(glider: &Glider) -> Result<f64> {
    let e = crate::sim::launch::resolve_energy(None, glider)?;
    let opts = crate::sim::flight::FlightOptions::default();
    Ok(crate::sim::flight::competition_flight(glider, e, &opts)?
        .1
        .range_ft)
}

/// Smallest alpha in [lo, hi] with positive lift (bisection on CL), if any.
fn first_positive_lift(sf: &SteadyFlight, lo: f64, hi: f64) -> Option<f64> {
    let cl = |a: f64| sf.coefficients(a).0;
    if cl(hi) <= 0.0 {
        return None;
    }
    if cl(lo) > 0.0 {
        return Some(lo);
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if cl(m) > 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    // Start just inside the positive-lift side.
    Some(b + 1e-9)
}

/// The table as CSV (one header line, one line per alpha; empty cells where undefined).
pub fn to_csv(reports: &[PolarReport]) -> String {
    let mut s = String::from(
        "name,alpha_deg,CL,CD,Cm,L_over_D,velocity_ft_s,drag_lbf,power_ft_lbf_s,static_margin,glide_ratio,sink_rate_ft_s,Cm_alpha,Cl_beta,Cn_beta,x_ac_ft,z_ac_ft\n",
    );
    let o = |x: Option<f64>| x.map(|v| format!("{v:.10e}")).unwrap_or_default();
    for r in reports {
        for p in &r.points {
            s += &format!(
                "{},{},{:.10e},{:.10e},{:.10e},{:.10e},{},{},{},{:.10e},{:.10e},{},{:.10e},{:.10e},{:.10e},{},{}\n",
                r.name,
                p.alpha_deg,
                p.cl,
                p.cd,
                p.cm,
                p.lift_to_drag,
                o(p.velocity_ft_s),
                o(p.drag_lbf),
                o(p.power_ft_lbf_s),
                p.static_margin,
                p.glide_ratio,
                o(p.sink_rate_ft_s),
                p.cm_alpha,
                p.cl_beta,
                p.cn_beta,
                o(p.aerodynamic_center.map(|a| a.x_ft)),
                o(p.aerodynamic_center.map(|a| a.z_ft))
            );
        }
    }
    s
}

impl PolarReport {
    /// The human-readable table and summary.
    pub fn render_text(&self) -> String {
        let o = |x: Option<f64>, w: usize, p: usize| match x {
            Some(v) => format!("{v:>w$.p$}"),
            None => format!("{:>w$}", "-"),
        };
        let mut s = format!(
            "glidersim polar: {} (steady flight, lift = weight, density {} slug/ft^3)\n",
            self.name, self.density_slug_ft3
        );
        s += "  alpha      CL       CD        Cm     L/D   V[ft/s]  D[lbf]  P[ft-lbf/s]   SM    sink[ft/s]  Cm_a     Cl_b     Cn_b   x_ac[ft] z_ac[ft]\n";
        for p in &self.points {
            s += &format!(
                "{:7.2} {:8.4} {:8.5} {:8.4} {:7.2} {} {} {} {:7.4} {} {:8.4} {:8.4} {:8.4} {} {}\n",
                p.alpha_deg,
                p.cl,
                p.cd,
                p.cm,
                p.lift_to_drag,
                o(p.velocity_ft_s, 8, 3),
                o(p.drag_lbf, 7, 4),
                o(p.power_ft_lbf_s, 10, 4),
                p.static_margin,
                o(p.sink_rate_ft_s, 10, 4),
                p.cm_alpha,
                p.cl_beta,
                p.cn_beta,
                o(p.aerodynamic_center.map(|a| a.x_ft), 8, 4),
                o(p.aerodynamic_center.map(|a| a.z_ft), 8, 4)
            );
        }
        if let Some(d) = &self.drag_polar {
            s += &format!(
                "  drag polar CD = {:.6} + {:.6} CL + {:.6} CL^2 ({}: CL {:.3} to {:.3}, max residual {:.2e}); Oswald e = {:.4}\n",
                d.cd0, d.cd1, d.cd2, d.fitted, d.cl_min, d.cl_max, d.max_residual, d.oswald_efficiency
            );
        }
        if let Some(v) = &self.stall_speed {
            s += &format!(
                "  stall speed V_min = {:.4} ft/s (CLmax {:.4}, {})\n",
                v.velocity_ft_s, v.cl_max, v.source
            );
        } else {
            s += "  stall speed: no stall model in the file; give a CLmax\n";
        }
        if let (Some(md), Some(mp)) = (&self.min_drag, &self.min_power) {
            s += &format!(
                "  minimum-drag speed V_MD = {:.4} ft/s (CL {:.4}); minimum-power speed V_MDV = {:.4} ft/s (CL {:.4}), from the fitted polar\n",
                md.velocity_ft_s, md.cl, mp.velocity_ft_s, mp.cl
            );
        }
        if let Some(b) = &self.best_glide {
            s += &format!(
                "  best glide ratio {:.4} at alpha {:.4} deg, {:.4} ft/s\n",
                b.value, b.alpha_deg, b.velocity_ft_s
            );
        }
        if let Some(m) = &self.min_sink {
            s += &format!(
                "  minimum sink rate {:.4} ft/s at alpha {:.4} deg, {:.4} ft/s\n",
                m.value, m.alpha_deg, m.velocity_ft_s
            );
        }
        for (what, g) in [
            ("alpha = 0", &self.glide_at_zero_alpha),
            ("trim alpha (Cm = 0)", &self.glide_at_trim),
        ] {
            if let Some(g) = g {
                s += &format!(
                    "  steady glide from 50 ft at {what} ({:.4} deg): glide ratio {:.4}, distance {:.3} ft at {:.4} ft/s\n",
                    g.alpha_deg, g.glide_ratio, g.distance_ft, g.velocity_ft_s
                );
            }
        }
        s
    }
}
