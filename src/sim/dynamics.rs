//! Rigid-body equations of motion in Phillips' flat-earth quaternion form
//! (*Mechanics of Flight*, 2nd ed., as written out in reference `model.md` section 3).
//!
//! State layout (13 values): body velocity u, v, w [ft/s]; body rates p, q, r [rad/s];
//! earth position x (north), y (east), z (down) [ft]; attitude quaternion e0, ex, ey, ez.

use std::sync::Arc;

use nalgebra::{Matrix3, SVector, Vector3};

use crate::model::aerodynamics::{
    loads, AeroModel, AeroSwitches, Coefficients, Flow, FlowDirection, Loads,
};
use crate::model::aircraft::{Glider, InitialState};
use crate::model::atmosphere::Atmosphere;
use crate::model::wind::Wind;

/// The 13-element state vector.
pub type State = SVector<f64, 13>;

/// Index of each state component.
pub mod idx {
    pub const U: usize = 0;
    pub const V: usize = 1;
    pub const W: usize = 2;
    pub const P: usize = 3;
    pub const Q: usize = 4;
    pub const R: usize = 5;
    pub const X: usize = 6;
    pub const Y: usize = 7;
    pub const Z: usize = 8;
    pub const E0: usize = 9;
    pub const EX: usize = 10;
    pub const EY: usize = 11;
    pub const EZ: usize = 12;
}

/// Quaternion from Euler angles (bank phi, elevation theta, heading psi), Phillips' half-angle form.
pub fn euler_to_quaternion(phi: f64, theta: f64, psi: f64) -> [f64; 4] {
    let (sp, cp) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (ss, cs) = (0.5 * psi).sin_cos();
    [
        cp * ct * cs + sp * st * ss,
        sp * ct * cs - cp * st * ss,
        cp * st * cs + sp * ct * ss,
        cp * ct * ss - sp * st * cs,
    ]
}

/// Euler angles (bank, elevation, heading) [rad] of a unit quaternion.
pub fn quaternion_to_euler(e: [f64; 4]) -> [f64; 3] {
    let [e0, ex, ey, ez] = e;
    let s = 2.0 * (e0 * ey - ex * ez);
    [
        (2.0 * (e0 * ex + ey * ez)).atan2(e0 * e0 + ez * ez - ex * ex - ey * ey),
        s.clamp(-1.0, 1.0).asin(),
        (2.0 * (e0 * ez + ex * ey)).atan2(e0 * e0 + ex * ex - ey * ey - ez * ez),
    ]
}

/// Body-to-earth rotation matrix of a unit quaternion (columns are the body axes in earth axes).
pub fn body_to_earth(e: [f64; 4]) -> Matrix3<f64> {
    let [e0, ex, ey, ez] = e;
    Matrix3::new(
        ex * ex + e0 * e0 - ey * ey - ez * ez,
        2.0 * (ex * ey - ez * e0),
        2.0 * (ex * ez + ey * e0),
        2.0 * (ex * ey + ez * e0),
        ey * ey + e0 * e0 - ex * ex - ez * ez,
        2.0 * (ey * ez - ex * e0),
        2.0 * (ex * ez - ey * e0),
        2.0 * (ey * ez + ex * e0),
        ez * ez + e0 * e0 - ex * ex - ey * ey,
    )
}

/// The normalized quaternion of a state.
#[inline]
pub fn unit_quaternion(y: &State) -> [f64; 4] {
    let n = (y[idx::E0] * y[idx::E0]
        + y[idx::EX] * y[idx::EX]
        + y[idx::EY] * y[idx::EY]
        + y[idx::EZ] * y[idx::EZ])
        .sqrt();
    [
        y[idx::E0] / n,
        y[idx::EX] / n,
        y[idx::EY] / n,
        y[idx::EZ] / n,
    ]
}

/// Rescale the quaternion part of a state to unit length.
#[inline]
pub fn normalize_quaternion(y: &mut State) {
    let e = unit_quaternion(y);
    y[idx::E0] = e[0];
    y[idx::EX] = e[1];
    y[idx::EY] = e[2];
    y[idx::EZ] = e[3];
}

/// State vector from airspeed V [ft/s], alpha, beta [rad], body rates (p, q, r) [rad/s],
/// altitude [ft] and Euler angles (bank, elevation, heading) [rad], in calm air:
/// u = V cos(a) cos(b), v = V sin(b), w = V sin(a) cos(b), position (0, 0, -altitude).
pub fn body_state(
    airspeed: f64,
    alpha: f64,
    beta: f64,
    rates: [f64; 3],
    altitude: f64,
    euler: [f64; 3],
) -> State {
    let mut y = State::zeros();
    y[idx::U] = airspeed * alpha.cos() * beta.cos();
    y[idx::V] = airspeed * beta.sin();
    y[idx::W] = airspeed * alpha.sin() * beta.cos();
    y[idx::P] = rates[0];
    y[idx::Q] = rates[1];
    y[idx::R] = rates[2];
    y[idx::Z] = -altitude;
    let e = euler_to_quaternion(euler[0], euler[1], euler[2]);
    y[idx::E0] = e[0];
    y[idx::EX] = e[1];
    y[idx::EY] = e[2];
    y[idx::EZ] = e[3];
    y
}

/// State vector of a start condition ([`body_state`]).
pub fn initial_state(s: &InitialState) -> State {
    body_state(
        s.airspeed,
        s.alpha,
        s.beta,
        [s.p, s.q, s.r],
        s.altitude,
        [s.bank, s.elevation, s.heading],
    )
}

/// Everything one evaluation of the equations of motion computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Time derivative of the state.
    pub derivative: State,
    /// Airspeed V [ft/s].
    pub airspeed: f64,
    /// Air density [slug/ft^3].
    pub density: f64,
    /// Flow angles and dimensionless rates.
    pub flow: Flow,
    /// alpha_hat = alpha_dot c/(2V), solved exactly.
    pub alpha_hat: f64,
    /// Final coefficients (alpha_hat included).
    pub coefficients: Coefficients,
    /// Body-axis aerodynamic loads.
    pub loads: Loads,
}

/// A glider ready to fly: constants precomputed from the file and the run options.
#[derive(Debug, Clone)]
pub struct RigidBody {
    /// Reference area S [ft^2].
    pub area: f64,
    /// Span b [ft].
    pub span: f64,
    /// Mean chord c [ft].
    pub chord: f64,
    /// Weight W [lbf].
    pub weight: f64,
    /// Gravity g [ft/s^2].
    pub gravity: f64,
    pub inertia: Matrix3<f64>,
    pub inertia_inv: Matrix3<f64>,
    /// Rotor angular momentum [slug ft^2/s].
    pub rotor: Vector3<f64>,
    pub aero: AeroModel,
    pub switches: AeroSwitches,
    pub atmosphere: Atmosphere,
    /// Ground altitude above sea level [ft] (for ground effect).
    pub ground_altitude: f64,
    /// Wind field, if any (earth axes).
    pub wind: Option<Arc<dyn Wind>>,
    /// Constant thrust along the body x axis [lbf] (zero for a glider; trim reference (a) of
    /// the cross-check uses thrust equal to drag).
    pub thrust: f64,
}

impl RigidBody {
    /// Build from a glider file and the run options.
    pub fn new(g: &Glider, gravity: f64, atmosphere: Atmosphere, switches: AeroSwitches) -> Self {
        let inertia = g.mass.inertia_matrix();
        RigidBody {
            area: g.wing_area,
            span: g.wing_span,
            chord: g.mean_chord(),
            weight: g.mass.weight,
            gravity,
            inertia,
            inertia_inv: inertia
                .try_inverse()
                .expect("inertia was checked positive definite on input"),
            rotor: g.mass.rotor_momentum(),
            aero: g.aero.clone(),
            switches,
            atmosphere,
            ground_altitude: g.simulation.ground_altitude,
            wind: None,
            thrust: 0.0,
        }
    }

    /// The same body in a wind field.
    pub fn with_wind(mut self, wind: Option<Arc<dyn Wind>>) -> Self {
        self.wind = wind;
        self
    }

    /// State derivative at time t [s] (the integrators' right-hand side).
    #[inline]
    pub fn derivative(&self, t: f64, y: &State) -> State {
        self.evaluate(t, y).derivative
    }

    /// Evaluate the equations of motion.
    ///
    /// Translational (g F/W + gravity in body axes + rotation terms):
    /// u' = g Fx/W + 2g(ex ez - ey e0) + r v - q w,
    /// v' = g Fy/W + 2g(ey ez + ex e0) + p w - r u,
    /// w' = g Fz/W + g(ez^2 + e0^2 - ex^2 - ey^2) + q u - p v.
    /// Rotational: [I] w' = M + [h] w + gyroscopic terms (model.md section 3).
    /// The state's (u, v, w) is the body velocity relative to the earth; the aerodynamics see
    /// the air-relative (ua, va, wa) = (u, v, w) - R^T W, whose rate is (u', v', w') - c with
    /// c = R^T W' - omega x (R^T W).
    /// alpha_hat: alpha' = (ua wa' - wa ua')/(ua^2 + wa^2) is linear in alpha_hat through CL,
    /// so alpha_hat = (c/2V) alpha'_0 / (1 + (c/2V) g qS CL_alphahat/(W sqrt(ua^2 + wa^2)))
    /// exactly, where alpha'_0 is alpha' evaluated with alpha_hat = 0.
    #[inline]
    pub fn evaluate(&self, t: f64, y: &State) -> Evaluation {
        let (p, q, r) = (y[idx::P], y[idx::Q], y[idx::R]);
        let e = unit_quaternion(y);
        let [e0, ex, ey, ez] = e;
        let g = self.gravity;
        let g_over_w = g / self.weight;
        let rot = body_to_earth(e);
        let vel_earth = rot * Vector3::new(y[idx::U], y[idx::V], y[idx::W]);

        // Air-relative body velocity and the wind term of its rate.
        let (air, wind_rate) = match &self.wind {
            None => (
                Vector3::new(y[idx::U], y[idx::V], y[idx::W]),
                Vector3::zeros(),
            ),
            Some(wf) => {
                let pos = [y[idx::X], y[idx::Y], y[idx::Z]];
                let (w_earth, w_rate) =
                    wf.velocity_and_rate(t, pos, [vel_earth.x, vel_earth.y, vel_earth.z]);
                let wb = rot.transpose() * Vector3::from(w_earth);
                let wdot = Vector3::from(w_rate);
                let omega = Vector3::new(p, q, r);
                (
                    Vector3::new(y[idx::U], y[idx::V], y[idx::W]) - wb,
                    rot.transpose() * wdot - omega.cross(&wb),
                )
            }
        };
        let (u, v, w) = (air.x, air.y, air.z);

        let altitude = -y[idx::Z];
        let density = self.atmosphere.density(altitude);
        let v2 = u * u + v * v + w * w;
        let airspeed = v2.sqrt();
        let uw2 = u * u + w * w;

        // Gravity and rotation terms of the translational equations (earth-relative velocity).
        let (ue, ve, we) = (y[idx::U], y[idx::V], y[idx::W]);
        let gu = 2.0 * g * (ex * ez - ey * e0) + r * ve - q * we;
        let gv = 2.0 * g * (ey * ez + ex * e0) + p * we - r * ue;
        let gw = g * (ez * ez + e0 * e0 - ex * ex - ey * ey) + q * ue - p * ve;

        let (flow, alpha_hat, coefficients, ld) = if airspeed > 1e-9 && uw2 > 0.0 {
            let inv_2v = 0.5 / airspeed;
            let flow = Flow {
                // atan(w/u) is atan2(w, u) for u > 0 at half the cost.
                alpha: if u > 0.0 { (w / u).atan() } else { w.atan2(u) },
                beta: (v / airspeed).clamp(-1.0, 1.0).asin(),
                pbar: p * self.span * inv_2v,
                qbar: q * self.chord * inv_2v,
                rbar: r * self.span * inv_2v,
                height_over_span: (altitude - self.ground_altitude) / self.span,
            };
            let vxz = uw2.sqrt();
            let split = self
                .aero
                .coefficients_of(&flow, (w / vxz, u / vxz), self.switches);
            let q_s = 0.5 * density * v2 * self.area;
            let dir = FlowDirection {
                sin_alpha: w / vxz,
                cos_alpha: u / vxz,
                sin_beta: v / airspeed,
                cos_beta: vxz / airspeed,
            };
            let base = loads(&split.base, &dir, q_s, self.span, self.chord);
            let u_dot0 = g_over_w * (base.force[0] + self.thrust) + gu - wind_rate.x;
            let w_dot0 = g_over_w * base.force[2] + gw - wind_rate.z;
            let alpha_dot0 = (u * w_dot0 - w * u_dot0) / uw2;
            let k = self.chord * inv_2v;
            let denom = 1.0 + k * g_over_w * q_s * split.dcl_dalpha_hat / vxz;
            let alpha_hat = k * alpha_dot0 / denom;
            let c = split.at(alpha_hat);
            let ld = loads(&c, &dir, q_s, self.span, self.chord);
            (flow, alpha_hat, c, ld)
        } else {
            (
                Flow::default(),
                0.0,
                Coefficients::default(),
                Loads::default(),
            )
        };

        let mut dy = State::zeros();
        dy[idx::U] = g_over_w * (ld.force[0] + self.thrust) + gu;
        dy[idx::V] = g_over_w * ld.force[1] + gv;
        dy[idx::W] = g_over_w * ld.force[2] + gw;

        let i = &self.inertia;
        let (ixx, iyy, izz) = (i[(0, 0)], i[(1, 1)], i[(2, 2)]);
        let (ixy, ixz, iyz) = (-i[(0, 1)], -i[(0, 2)], -i[(1, 2)]);
        let h = &self.rotor;
        let gyro = Vector3::new(
            (iyy - izz) * q * r + iyz * (q * q - r * r) + ixz * p * q - ixy * p * r,
            (izz - ixx) * p * r + ixz * (r * r - p * p) + ixy * q * r - iyz * p * q,
            (ixx - iyy) * p * q + ixy * (p * p - q * q) + iyz * p * r - ixz * q * r,
        );
        let h_omega = Vector3::new(-h.z * q + h.y * r, h.z * p - h.x * r, -h.y * p + h.x * q);
        let torque = Vector3::from(ld.moment) + h_omega + gyro;
        let omega_dot = self.inertia_inv * torque;
        dy[idx::P] = omega_dot.x;
        dy[idx::Q] = omega_dot.y;
        dy[idx::R] = omega_dot.z;

        dy[idx::X] = vel_earth.x;
        dy[idx::Y] = vel_earth.y;
        dy[idx::Z] = vel_earth.z;

        // Kinematics on the raw quaternion: this form keeps |e| constant analytically.
        let (q0, qx, qy, qz) = (y[idx::E0], y[idx::EX], y[idx::EY], y[idx::EZ]);
        dy[idx::E0] = 0.5 * (-qx * p - qy * q - qz * r);
        dy[idx::EX] = 0.5 * (q0 * p - qz * q + qy * r);
        dy[idx::EY] = 0.5 * (qz * p + q0 * q - qx * r);
        dy[idx::EZ] = 0.5 * (-qy * p + qx * q + q0 * r);

        Evaluation {
            derivative: dy,
            airspeed,
            density,
            flow,
            alpha_hat,
            coefficients,
            loads: ld,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip() {
        for &(phi, th, psi) in &[(0.1, -0.4, 2.0), (-2.5, 1.2, -0.3), (0.0, 0.0, 3.0)] {
            let e = euler_to_quaternion(phi, th, psi);
            let back = quaternion_to_euler(e);
            assert!((back[0] - phi).abs() < 1e-12);
            assert!((back[1] - th).abs() < 1e-12);
            assert!((back[2] - psi).abs() < 1e-12);
        }
    }

    #[test]
    fn rotation_matrix_is_orthonormal_and_matches_elementary_rotations() {
        let e = euler_to_quaternion(0.3, -0.2, 1.1);
        let r = body_to_earth(e);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
        // R = Rz(psi) Ry(theta) Rx(phi) for a 3-2-1 sequence.
        let rx = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
        let ry = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), -0.2);
        let rz = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1);
        let expect = (rz * ry * rx).into_inner();
        assert!((r - expect).norm() < 1e-14);
    }
}
