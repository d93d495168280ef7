//! The linearized equations of motion (handout Section IV.A; Phillips, *Mechanics of Flight*,
//! Ch. 8-9; reference `model.md` section 5): the dimensionless [A] and [B] matrices of the
//! longitudinal and lateral groups and their generalized eigenproblem A x = lambda B x.

use faer::Mat;
use nalgebra::{Matrix6, SMatrix};
use num_complex::Complex64;
use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::model::aircraft::Glider;

/// Stability and damping derivatives at the reference condition (per rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Derivatives {
    /// Reference lift coefficient CL0.
    pub cl0: f64,
    /// Reference drag coefficient CD0 = CD_L0 + CD_L CL0 + CD_L2 CL0^2.
    pub cd0: f64,
    /// Reference pitching moment Cm0 (A31 = 2 Cm0).
    pub cm0: f64,
    pub cl_alpha: f64,
    /// CD_alpha = CD_L CL_alpha + 2 CD_L2 CL0 CL_alpha.
    pub cd_alpha: f64,
    pub cm_alpha: f64,
    pub cl_qbar: f64,
    /// CD_qbar = CD_L2qbar CL0^2 + CD_Lqbar CL0 + CD_qbar.
    pub cd_qbar: f64,
    pub cm_qbar: f64,
    pub cl_alpha_hat: f64,
    pub cm_alpha_hat: f64,
    pub cy_beta: f64,
    /// CY_pbar = CS_Lpbar CL0 + CS_pbar (handout Eq. 18).
    pub cy_pbar: f64,
    pub cy_rbar: f64,
    pub cl_beta: f64,
    pub cl_pbar: f64,
    /// Cl_rbar = Cl_Lrbar CL0 + Cl_rbar.
    pub cl_rbar: f64,
    pub cn_beta: f64,
    /// Cn_pbar = Cn_Lpbar CL0 + Cn_pbar.
    pub cn_pbar: f64,
    pub cn_rbar: f64,
}

/// Which pitching moment the course reference puts into A31.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cm0Convention {
    /// The file's `Cm.0` (the course codes' convention).
    File,
    /// Zero, as at a true trim.
    Zero,
}

/// Where the analysis density came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensitySource {
    /// Density [slug/ft^3].
    pub density: f64,
    pub source: String,
}

/// Choose the analysis density: the given one, else `analysis.density[slugs/ft^3]`, else the
/// 1976 standard atmosphere at the launch altitude (ground + 50 ft) when the file gives a
/// ground altitude; otherwise there is nothing to fall back on and it is an error.
pub fn analysis_density(glider: &Glider, cli: Option<f64>) -> Result<DensitySource> {
    if let Some(rho) = cli {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(Error::out_of_range(
                Parameter::Density,
                rho,
                "must be positive",
            ));
        }
        return Ok(DensitySource {
            density: rho,
            source: "as given".into(),
        });
    }
    if let Some(rho) = glider.analysis_density {
        return Ok(DensitySource {
            density: rho,
            source: "from analysis.density[slugs/ft^3]".into(),
        });
    }
    match glider.simulation.ground_altitude_given {
        true => {
            let h = glider.simulation.ground_altitude + crate::sim::launch::PLATFORM_HEIGHT;
            Ok(DensitySource {
                density: crate::model::atmosphere::standard_density(h),
                source: format!(
                    "the file has no analysis.density[slugs/ft^3]: 1976 standard atmosphere at the launch altitude {h} ft (simulation.ground_altitude[ft] + 50 ft)"
                ),
            })
        }
        false => Err(Error::Field {
            file: glider.file.clone(),
            path: "analysis.density[slugs/ft^3]".into(),
            reason: "missing, and there is no simulation.ground_altitude[ft] to take a standard-atmosphere density from; give a density".into(),
        }),
    }
}

/// The reference flight condition and the mass data the linear model needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reference {
    /// Reference airspeed V0 [ft/s].
    pub airspeed: f64,
    /// Density [slug/ft^3].
    pub density: f64,
    /// Gravity [ft/s^2].
    pub gravity: f64,
    /// Weight [lbf].
    pub weight: f64,
    /// Reference area, span, chord [ft^2, ft, ft].
    pub area: f64,
    pub span: f64,
    pub chord: f64,
    /// Moments and the xz product of inertia [slug ft^2] (Ixy and Iyz do not enter the
    /// decoupled linear groups).
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    pub ixz: f64,
    /// Reference elevation angle theta0 [rad].
    pub theta0: f64,
}

/// The dimensionless ratios of `model.md` section 5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ratios {
    /// R_rho_x = 4 (W/g)/(rho S c).
    pub r_rho_x: f64,
    /// R_rho_y = 4 (W/g)/(rho S b).
    pub r_rho_y: f64,
    /// R_gx = g c/(2 V0^2).
    pub r_gx: f64,
    /// R_gy = g b/(2 V0^2).
    pub r_gy: f64,
    /// R_yy = 8 Iyy/(rho S c^3).
    pub r_yy: f64,
    /// R_xx = 8 Ixx/(rho S b^3).
    pub r_xx: f64,
    /// R_zz = 8 Izz/(rho S b^3).
    pub r_zz: f64,
    /// R_xz = 8 Ixz/(rho S b^3).
    pub r_xz: f64,
}

impl Reference {
    pub fn ratios(&self) -> Ratios {
        let m = self.weight / self.gravity;
        let rs = self.density * self.area;
        let v2 = self.airspeed * self.airspeed;
        Ratios {
            r_rho_x: 4.0 * m / (rs * self.chord),
            r_rho_y: 4.0 * m / (rs * self.span),
            r_gx: self.gravity * self.chord / (2.0 * v2),
            r_gy: self.gravity * self.span / (2.0 * v2),
            r_yy: 8.0 * self.iyy / (rs * self.chord.powi(3)),
            r_xx: 8.0 * self.ixx / (rs * self.span.powi(3)),
            r_zz: 8.0 * self.izz / (rs * self.span.powi(3)),
            r_xz: 8.0 * self.ixz / (rs * self.span.powi(3)),
        }
    }

    /// Factor from dimensionless to dimensional eigenvalues: 2 V0/c (longitudinal).
    pub fn longitudinal_time_scale(&self) -> f64 {
        2.0 * self.airspeed / self.chord
    }

    /// Factor from dimensionless to dimensional eigenvalues: 2 V0/b (lateral).
    pub fn lateral_time_scale(&self) -> f64 {
        2.0 * self.airspeed / self.span
    }
}

/// A linear model: reference condition plus derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearModel {
    pub reference: Reference,
    pub derivatives: Derivatives,
}

impl LinearModel {
    /// The course reference: level flight at CL = CL0 (alpha = 0), theta0 = 0,
    /// V0 = sqrt(2 W/(rho S CL0)), derivatives from the file at CL1 = CL0 (handout Sec. V.A).
    pub fn course(glider: &Glider, density: f64, gravity: f64, cm0: Cm0Convention) -> Result<Self> {
        let a = &glider.aero;
        let cl0 = a.lift.cl0;
        if !(cl0 > 0.0) {
            return Err(Error::Field {
                file: glider.file.clone(),
                path: "aerodynamics.CL.0".into(),
                reason: format!(
                    "the linear analysis needs a positive reference lift coefficient (V0 = sqrt(2W/(rho S CL0))), got {cl0}"
                ),
            });
        }
        let d = &a.drag;
        let derivatives = Derivatives {
            cl0,
            cd0: d.at_lift(cl0),
            cm0: match cm0 {
                Cm0Convention::File => a.pitch.cm0,
                Cm0Convention::Zero => 0.0,
            },
            cl_alpha: a.lift.alpha,
            cd_alpha: d.l * a.lift.alpha + 2.0 * d.l2 * cl0 * a.lift.alpha,
            cm_alpha: a.pitch.alpha,
            cl_qbar: a.lift.qbar,
            cd_qbar: d.l2qbar * cl0 * cl0 + d.lqbar * cl0 + d.qbar,
            cm_qbar: a.pitch.qbar,
            cl_alpha_hat: a.lift.alpha_hat,
            cm_alpha_hat: a.pitch.alpha_hat,
            cy_beta: a.side.beta,
            cy_pbar: a.side.lpbar * cl0 + a.side.pbar,
            cy_rbar: a.side.rbar,
            cl_beta: a.roll.beta,
            cl_pbar: a.roll.pbar,
            cl_rbar: a.roll.lrbar * cl0 + a.roll.rbar,
            cn_beta: a.yaw.beta,
            cn_pbar: a.yaw.lpbar * cl0 + a.yaw.pbar,
            cn_rbar: a.yaw.rbar,
        };
        let m = &glider.mass;
        let reference = Reference {
            airspeed: crate::model::steady::steady_airspeed(
                m.weight,
                density,
                glider.wing_area,
                cl0,
            ),
            density,
            gravity,
            weight: m.weight,
            area: glider.wing_area,
            span: glider.wing_span,
            chord: glider.mean_chord(),
            ixx: m.ixx,
            iyy: m.iyy,
            izz: m.izz,
            ixz: m.ixz,
            theta0: 0.0,
        };
        Ok(LinearModel {
            reference,
            derivatives,
        })
    }

    /// Longitudinal [A] and [B], state (mu, alpha, qbar, xi_x, xi_z, theta), time 2 V0 t/c.
    pub fn longitudinal(&self) -> (Matrix6<f64>, Matrix6<f64>) {
        let d = &self.derivatives;
        let r = self.reference.ratios();
        let (st, ct) = self.reference.theta0.sin_cos();
        #[rustfmt::skip]
        let a = Matrix6::new(
            -2.0 * d.cd0, d.cl0 - d.cd_alpha, -d.cd_qbar, 0.0, 0.0, -r.r_rho_x * r.r_gx * ct,
            -2.0 * d.cl0, -d.cl_alpha - d.cd0, -d.cl_qbar + r.r_rho_x, 0.0, 0.0, -r.r_rho_x * r.r_gx * st,
            2.0 * d.cm0, d.cm_alpha, d.cm_qbar, 0.0, 0.0, 0.0,
            ct, st, 0.0, 0.0, 0.0, -st,
            -st, ct, 0.0, 0.0, 0.0, -ct,
            0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
        );
        let mut b = Matrix6::identity();
        b[(0, 0)] = r.r_rho_x;
        b[(1, 1)] = r.r_rho_x + d.cl_alpha_hat;
        b[(2, 1)] = -d.cm_alpha_hat;
        b[(2, 2)] = r.r_yy;
        (a, b)
    }

    /// Lateral [A] and [B], state (beta, pbar, rbar, xi_y, phi, psi), time 2 V0 t/b.
    pub fn lateral(&self) -> (Matrix6<f64>, Matrix6<f64>) {
        let d = &self.derivatives;
        let r = self.reference.ratios();
        let th = self.reference.theta0;
        let (ct, tt) = (th.cos(), th.tan());
        #[rustfmt::skip]
        let a = Matrix6::new(
            d.cy_beta, d.cy_pbar, d.cy_rbar - r.r_rho_y, 0.0, r.r_rho_y * r.r_gy * ct, 0.0,
            d.cl_beta, d.cl_pbar, d.cl_rbar, 0.0, 0.0, 0.0,
            d.cn_beta, d.cn_pbar, d.cn_rbar, 0.0, 0.0, 0.0,
            1.0, 0.0, 0.0, 0.0, 0.0, ct,
            0.0, 1.0, tt, 0.0, 0.0, 0.0,
            0.0, 0.0, 1.0 / ct, 0.0, 0.0, 0.0,
        );
        let mut b = Matrix6::identity();
        b[(0, 0)] = r.r_rho_y;
        b[(1, 1)] = r.r_xx;
        b[(1, 2)] = -r.r_xz;
        b[(2, 1)] = -r.r_xz;
        b[(2, 2)] = r.r_zz;
        (a, b)
    }
}

/// One eigenvalue with its right eigenvector (unit 2-norm, arbitrary phase).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eigenpair {
    pub value: Complex64,
    pub vector: [Complex64; 6],
}

/// Largest entry magnitude of [A] and [B] accepted: a glider made of the course's materials has
/// entries of order 1 to 1e3 (the baseline's largest is R_yy = 72); entries beyond this come
/// from absurd input (a wing area of 1e-300) and make the eigensolvers iterate without end.
pub const MAX_MATRIX_ENTRY: f64 = 1e8;

fn check_magnitudes(a: &Matrix6<f64>, b: &Matrix6<f64>, what: &str) -> Result<()> {
    for (name, m) in [("A", a), ("B", b)] {
        for i in 0..6 {
            for j in 0..6 {
                let x = m[(i, j)];
                if !(x.is_finite() && x.abs() <= MAX_MATRIX_ENTRY) {
                    return Err(Error::Invalid(format!(
                        "{what}: [{name}] entry ({}, {}) is {x:e}, not finite or beyond {MAX_MATRIX_ENTRY:e}: \
                         check wing_area[ft^2], wing_span[ft], weight[lbf] and the inertias, which set it through \
                         R_rho = 4(W/g)/(rho S l) and R_ii = 8 I/(rho S l^3)",
                        i + 1,
                        j + 1
                    )));
                }
            }
        }
    }
    Ok(())
}

/// Solve A x = lambda B x with faer's QZ-based generalized eigensolver.
/// A singular (or numerically singular) B is an error: it would give infinite eigenvalues.
pub fn generalized_eigen(a: &Matrix6<f64>, b: &Matrix6<f64>, what: &str) -> Result<Vec<Eigenpair>> {
    check_magnitudes(a, b, what)?;
    let sv = b.singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    if !(smin > 1e-12 * smax) {
        return Err(Error::Invalid(format!(
            "{what}: the [B] matrix is singular (smallest singular value {smin:.3e}, largest {smax:.3e}); \
             check the mass and alpha_hat derivatives (B22 = R_rho_x + CL_alphahat)"
        )));
    }
    let fa = Mat::<f64>::from_fn(6, 6, |i, j| a[(i, j)]);
    let fb = Mat::<f64>::from_fn(6, 6, |i, j| b[(i, j)]);
    let ge = fa
        .generalized_eigen(&fb)
        .map_err(|e| Error::Invalid(format!("{what}: generalized eigensolver failed: {e:?}")))?;
    let (u, sa, sb) = (ge.U(), ge.S_a(), ge.S_b());
    let mut out = Vec::with_capacity(6);
    for k in 0..6 {
        let (alpha, beta) = (sa[k], sb[k]);
        if beta.norm() <= 1e-14 * alpha.norm() {
            return Err(Error::Invalid(format!(
                "{what}: infinite eigenvalue (singular [B])"
            )));
        }
        let value = alpha / beta;
        let mut vector = [Complex64::new(0.0, 0.0); 6];
        let norm: f64 = (0..6).map(|i| u[(i, k)].norm_sqr()).sum::<f64>().sqrt();
        for (i, v) in vector.iter_mut().enumerate() {
            *v = u[(i, k)] / norm;
        }
        out.push(Eigenpair { value, vector });
    }
    Ok(out)
}

/// |A v - lambda B v| / (|v| (|A| + |lambda| |B|)), Frobenius norms: the backward error of
/// an eigenpair.
pub fn relative_residual(a: &Matrix6<f64>, b: &Matrix6<f64>, p: &Eigenpair) -> f64 {
    let v = SMatrix::<Complex64, 6, 1>::from_iterator(p.vector.iter().copied());
    let ac = a.map(|x| Complex64::new(x, 0.0));
    let bc = b.map(|x| Complex64::new(x, 0.0));
    let r = ac * v - bc * v * p.value;
    r.norm() / (v.norm() * (a.norm() + p.value.norm() * b.norm()))
}

/// Rotation by the trim angle of attack: body-axis vector -> trim stability axes.
fn to_stability(alpha: f64) -> nalgebra::Matrix3<f64> {
    let (s, c) = alpha.sin_cos();
    nalgebra::Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

impl LinearModel {
    /// The linear model about a trimmed state of the nonlinear model, in stability axes fixed
    /// to the body at the trim angle of attack: reference CL, CD and Cm of the trim (Cm = 0),
    /// V0 the trim airspeed, theta0 the flight path angle, inertias rotated into those axes,
    /// and every derivative taken from the aerodynamic model at the trim by central
    /// differences (stability-axis rates and moments), the stall blend included when on.
    pub fn at_trim(body: &crate::sim::dynamics::RigidBody, trim: &crate::sim::trim::Trim) -> Self {
        use crate::model::aerodynamics::Flow;
        let at = trim.alpha;
        let rot = to_stability(at);
        let aero = |alpha: f64, beta: f64, ps: f64, q: f64, rs: f64| {
            // Stability-axis rates back to body axes (rates scale alike: b/2V for p and r).
            let pb = rot.transpose() * nalgebra::Vector3::new(ps, 0.0, rs);
            let f = Flow {
                alpha,
                beta,
                pbar: pb.x,
                qbar: q,
                rbar: pb.z,
                height_over_span: f64::INFINITY,
            };
            let c = body.aero.coefficients(&f, body.switches);
            let m = rot * nalgebra::Vector3::new(c.base.croll, 0.0, c.base.cn);
            // The side force along the body y axis, CS cos(beta) - CD sin(beta): its beta
            // derivative is CS_beta - CD0 (the course model's CY_beta = CS_beta drops CD0).
            let cy = c.base.cs * beta.cos() - c.base.cd * beta.sin();
            (
                [c.base.cl, c.base.cd, cy, m.x, c.base.cm, m.z],
                c.dcl_dalpha_hat,
                c.dcm_dalpha_hat,
            )
        };
        let h = 1e-6;
        let d = |k: usize| -> [f64; 6] {
            let mut xp = [at, 0.0, 0.0, 0.0, 0.0];
            let mut xm = xp;
            xp[k] += h;
            xm[k] -= h;
            let (p, _, _) = aero(xp[0], xp[1], xp[2], xp[3], xp[4]);
            let (m, _, _) = aero(xm[0], xm[1], xm[2], xm[3], xm[4]);
            std::array::from_fn(|i| (p[i] - m[i]) / (2.0 * h))
        };
        let (c0, cl_ah, cm_ah) = aero(at, 0.0, 0.0, 0.0, 0.0);
        let (da, db, dp, dq, dr) = (d(0), d(1), d(2), d(3), d(4));
        // Indices into the coefficient array: CL, CD, CS, Cl, Cm, Cn.
        let derivatives = Derivatives {
            cl0: c0[0],
            cd0: c0[1],
            cm0: c0[4],
            cl_alpha: da[0],
            cd_alpha: da[1],
            cm_alpha: da[4],
            cl_qbar: dq[0],
            cd_qbar: dq[1],
            cm_qbar: dq[4],
            cl_alpha_hat: cl_ah,
            cm_alpha_hat: cm_ah,
            cy_beta: db[2],
            cy_pbar: dp[2],
            cy_rbar: dr[2],
            cl_beta: db[3],
            cl_pbar: dp[3],
            cl_rbar: dr[3],
            cn_beta: db[5],
            cn_pbar: dp[5],
            cn_rbar: dr[5],
        };
        let is = rot * body.inertia * rot.transpose();
        let reference = Reference {
            airspeed: trim.airspeed,
            density: body.atmosphere.density(trim.altitude),
            gravity: body.gravity,
            weight: body.weight,
            area: body.area,
            span: body.span,
            chord: body.chord,
            ixx: is[(0, 0)],
            iyy: is[(1, 1)],
            izz: is[(2, 2)],
            ixz: -is[(0, 2)],
            theta0: trim.gamma,
        };
        LinearModel {
            reference,
            derivatives,
        }
    }
}
