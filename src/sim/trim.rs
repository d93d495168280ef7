//! Trim of the nonlinear model: the steady, symmetric, non-rotating flight states the linear
//! analysis linearizes about, solved by Newton's method on the force and moment equations.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::aircraft::InitialState;
use crate::sim::dynamics::{idx, initial_state, RigidBody, State};

/// Which steady flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimKind {
    /// Level flight (gamma = 0) with a constant body-axis thrust equal to the drag: the
    /// equilibrium the course's linear model assumes.
    LevelWithThrust,
    /// Steady glide without thrust; the flight path angle comes out of the trim.
    Glide,
}

/// A trimmed state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trim {
    pub kind: TrimKind,
    /// Angle of attack [rad].
    pub alpha: f64,
    /// Airspeed [ft/s].
    pub airspeed: f64,
    /// Flight path angle (negative descending) [rad].
    pub gamma: f64,
    /// Pitch attitude theta = alpha + gamma [rad].
    pub theta: f64,
    /// Body-axis thrust [lbf].
    pub thrust: f64,
    /// Lift coefficient at trim.
    pub cl: f64,
    /// Drag coefficient at trim.
    pub cd: f64,
    /// Residuals m u'/(qS), m w'/(qS), Cm at the solution.
    pub residuals: [f64; 3],
    pub iterations: usize,
    /// Altitude of the trim [ft] (matters only with the standard atmosphere).
    pub altitude: f64,
}

impl Trim {
    /// The full 13-state of the trim at its altitude.
    pub fn state(&self) -> State {
        initial_state(&self.start())
    }

    /// The trim as a start condition.
    pub fn start(&self) -> InitialState {
        InitialState::symmetric(self.airspeed, self.altitude, self.alpha, self.theta)
    }
}

/// Residuals of the unknowns x = (alpha, V, thrust or gamma).
fn residuals(body: &RigidBody, kind: TrimKind, x: [f64; 3], altitude: f64) -> ([f64; 3], f64, f64) {
    let (alpha, v, third) = (x[0], x[1], x[2]);
    let (gamma, thrust) = match kind {
        TrimKind::LevelWithThrust => (0.0, third),
        TrimKind::Glide => (third, 0.0),
    };
    let mut b = body.clone();
    b.thrust = thrust;
    let y = initial_state(&InitialState::symmetric(v, altitude, alpha, alpha + gamma));
    let e = b.evaluate(0.0, &y);
    let q_s = 0.5 * e.density * v * v * b.area;
    let m = b.weight / b.gravity;
    let d = &e.derivative;
    (
        [m * d[idx::U] / q_s, m * d[idx::W] / q_s, e.coefficients.cm],
        e.coefficients.cl,
        e.coefficients.cd,
    )
}

/// Solve the trim by Newton's method with a central-difference Jacobian. The start is the
/// linear-model guess: alpha from Cm0 + Cm_alpha alpha = 0, V from lift = weight.
pub fn trim(body: &RigidBody, kind: TrimKind, altitude: f64) -> Result<Trim> {
    let a = &body.aero;
    if a.pitch.alpha >= 0.0 {
        return Err(Error::Invalid(format!(
            "no trim: Cm_alpha = {} is not negative, the glider is not statically stable",
            a.pitch.alpha
        )));
    }
    let alpha0 = a.pitch.trim_alpha().unwrap_or(0.0);
    let cl = a.lift.cl0 + a.lift.alpha * alpha0;
    if !(cl > 0.0) {
        return Err(Error::Invalid(format!(
            "no trim: at the Cm = 0 angle of attack {:.3} deg the lift coefficient {cl:.4} is not positive",
            alpha0.to_degrees()
        )));
    }
    let rho = body.atmosphere.density(altitude);
    let v0 = crate::model::steady::steady_airspeed(body.weight, rho, body.area, cl);
    let cd = a.drag.at_lift(cl);
    let third0 = match kind {
        TrimKind::LevelWithThrust => 0.5 * rho * v0 * v0 * body.area * cd,
        TrimKind::Glide => -(cd / cl).atan(),
    };
    let mut x = [alpha0, v0, third0];
    let scale = [1e-7, 1e-7 * v0, 1e-7 * third0.abs().max(1e-3)];
    let mut iterations = 0;
    loop {
        let (r, cl_t, cd_t) = residuals(body, kind, x, altitude);
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if norm < 1e-14 || iterations >= 60 {
            if norm > 1e-10 || !x.iter().all(|v| v.is_finite()) {
                return Err(Error::Invalid(format!(
                    "no trim found: Newton stopped after {iterations} iterations with residual {norm:.3e}"
                )));
            }
            let (gamma, thrust) = match kind {
                TrimKind::LevelWithThrust => (0.0, x[2]),
                TrimKind::Glide => (x[2], 0.0),
            };
            if let (true, Some(st)) = (body.switches.stall && a.use_stall, a.stall) {
                if x[0].abs() > st.alpha_blend - 3.0 / st.blending_factor {
                    return Err(Error::Invalid(format!(
                        "no trim in the blend-free range: Cm = 0 only at alpha = {:.3} deg, inside the stall blend (alpha_blend {:.2} deg)",
                        x[0].to_degrees(),
                        st.alpha_blend.to_degrees()
                    )));
                }
            }
            return Ok(Trim {
                kind,
                alpha: x[0],
                airspeed: x[1],
                gamma,
                theta: x[0] + gamma,
                thrust,
                cl: cl_t,
                cd: cd_t,
                residuals: r,
                iterations,
                altitude,
            });
        }
        let mut j = nalgebra::Matrix3::<f64>::zeros();
        for k in 0..3 {
            let (mut xp, mut xm) = (x, x);
            xp[k] += scale[k];
            xm[k] -= scale[k];
            let (rp, _, _) = residuals(body, kind, xp, altitude);
            let (rm, _, _) = residuals(body, kind, xm, altitude);
            for i in 0..3 {
                j[(i, k)] = (rp[i] - rm[i]) / (2.0 * scale[k]);
            }
        }
        let dx = j
            .lu()
            .solve(&-nalgebra::Vector3::from(r))
            .ok_or_else(|| Error::Invalid("no trim: singular trim Jacobian".into()))?;
        for k in 0..3 {
            x[k] += dx[k];
        }
        iterations += 1;
    }
}
