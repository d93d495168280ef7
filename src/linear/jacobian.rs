//! Numerical linearization of the nonlinear equations of motion at a trim, in the
//! wind-axis/Euler-angle state (V, alpha, beta, p, q, r, phi, theta, psi), reduced to the
//! longitudinal (V, alpha, q, theta) and lateral (beta, p, r, phi) blocks.

use faer::Mat;
use nalgebra::{SMatrix, SVector};
use num_complex::Complex64;

use crate::sim::dynamics::{
    body_state, idx, quaternion_to_euler, unit_quaternion, RigidBody, State,
};

/// (V, alpha, beta, p, q, r, phi, theta, psi).
pub type WindState = SVector<f64, 9>;

/// Indices of the longitudinal block in [`WindState`]: V, alpha, q, theta.
pub const LONGITUDINAL: [usize; 4] = [0, 1, 4, 7];
/// Indices of the lateral block: beta, p, r, phi.
pub const LATERAL: [usize; 4] = [2, 3, 5, 6];

/// The 13-state of a wind-axis state at `altitude` [ft].
pub fn to_body(s: &WindState, altitude: f64) -> State {
    body_state(
        s[0],
        s[1],
        s[2],
        [s[3], s[4], s[5]],
        altitude,
        [s[6], s[7], s[8]],
    )
}

/// The wind-axis state of a 13-state (calm air).
pub fn from_body(y: &State) -> WindState {
    let (u, v, w) = (y[idx::U], y[idx::V], y[idx::W]);
    let vt = (u * u + v * v + w * w).sqrt();
    let e = quaternion_to_euler(unit_quaternion(y));
    WindState::from_column_slice(&[
        vt,
        w.atan2(u),
        (v / vt).asin(),
        y[idx::P],
        y[idx::Q],
        y[idx::R],
        e[0],
        e[1],
        e[2],
    ])
}

/// Time derivative of the wind-axis state:
/// V' = (u u' + v v' + w w')/V, alpha' = (u w' - w u')/(u^2 + w^2),
/// beta' = (v' V - v V')/(V^2 cos beta), and the Euler kinematics
/// phi' = p + tan(theta)(q sin(phi) + r cos(phi)), theta' = q cos(phi) - r sin(phi),
/// psi' = (q sin(phi) + r cos(phi))/cos(theta).
pub fn wind_derivative(body: &RigidBody, s: &WindState, altitude: f64) -> WindState {
    let y = to_body(s, altitude);
    let d = body.derivative(0.0, &y);
    let (u, v, w) = (y[idx::U], y[idx::V], y[idx::W]);
    let (ud, vd, wd) = (d[idx::U], d[idx::V], d[idx::W]);
    let vt = s[0];
    let v_dot = (u * ud + v * vd + w * wd) / vt;
    let (p, q, r) = (s[3], s[4], s[5]);
    let (sp, cp) = s[6].sin_cos();
    let (st, ct) = s[7].sin_cos();
    WindState::from_column_slice(&[
        v_dot,
        (u * wd - w * ud) / (u * u + w * w),
        (vd * vt - v * v_dot) / (vt * vt * s[2].cos()),
        d[idx::P],
        d[idx::Q],
        d[idx::R],
        p + st / ct * (q * sp + r * cp),
        q * cp - r * sp,
        (q * sp + r * cp) / ct,
    ])
}

/// Central-difference Jacobian with per-state steps `h` (V relative to the trim speed,
/// angles in rad, rates in rad/s).
pub fn jacobian(
    body: &RigidBody,
    trim: &WindState,
    altitude: f64,
    h: &[f64; 9],
) -> SMatrix<f64, 9, 9> {
    let mut j = SMatrix::<f64, 9, 9>::zeros();
    for k in 0..9 {
        let (mut sp, mut sm) = (*trim, *trim);
        sp[k] += h[k];
        sm[k] -= h[k];
        let col = (wind_derivative(body, &sp, altitude) - wind_derivative(body, &sm, altitude))
            / (2.0 * h[k]);
        j.set_column(k, &col);
    }
    j
}

/// Default step sizes: 1e-6 relative in V, 1e-6 rad in angles, 1e-6 rad/s in rates, scaled by
/// `factor` (the cross-check compares factor 1 with factor 2).
pub fn default_steps(airspeed: f64, factor: f64) -> [f64; 9] {
    let mut h = [1e-6 * factor; 9];
    h[0] = 1e-6 * factor * airspeed;
    h
}

/// Eigenvalues and right eigenvectors (columns, in block coordinates) of a 4x4 block.
pub fn block_eigen(j: &SMatrix<f64, 9, 9>, block: &[usize; 4]) -> Vec<(Complex64, [Complex64; 4])> {
    let m = Mat::<f64>::from_fn(4, 4, |a, b| j[(block[a], block[b])]);
    let e = m.eigen().expect("4x4 eigendecomposition");
    let (u, s) = (e.U(), e.S());
    (0..4)
        .map(|k| (s[k], std::array::from_fn(|i| u[(i, k)])))
        .collect()
}
