//! Identification of modal eigenvalues from sampled responses: the matrix pencil method
//! (Hua & Sarkar, IEEE Trans. ASSP 38(5), 1990), several channels sharing their poles.

use nalgebra::DMatrix;
use num_complex::Complex64;

/// Fit `order` poles lambda [1/s] to channels sampled every `dt` [s]: each channel is
/// modelled as sum_i c_i e^(lambda_i t). The Hankel matrices of all channels are stacked,
/// their SVD truncated to `order` singular vectors V, and the poles are the eigenvalues of
/// pinv(V_1) V_2 (V without its last / first row), z_i = e^(lambda_i dt).
pub fn matrix_pencil(channels: &[Vec<f64>], dt: f64, order: usize) -> Vec<Complex64> {
    let n = channels.iter().map(|c| c.len()).min().unwrap_or(0);
    assert!(
        n >= 3 * order + 3,
        "too few samples for a matrix pencil of order {order}"
    );
    // Pencil parameter between n/3 and n/2 is least sensitive to noise.
    let l = n / 3;
    let rows_per = n - l;
    let mut y = DMatrix::<f64>::zeros(rows_per * channels.len(), l + 1);
    for (c, ch) in channels.iter().enumerate() {
        for i in 0..rows_per {
            for j in 0..=l {
                y[(c * rows_per + i, j)] = ch[i + j];
            }
        }
    }
    let svd = y.svd(false, true);
    let vt = svd.v_t.expect("right singular vectors requested");
    // nalgebra sorts singular values in decreasing order: the first `order` rows of V^T.
    let v = vt.rows(0, order).transpose(); // (l + 1) x order
    let v1 = v.rows(0, l).into_owned();
    let v2 = v.rows(1, l).into_owned();
    let pinv = v1.pseudo_inverse(1e-14).expect("pseudo-inverse");
    let a = pinv * v2; // order x order
    a.complex_eigenvalues()
        .iter()
        .map(|z| z.ln() / dt)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_damped_oscillation_from_noisy_channels() {
        // Two channels of the same mode, sigma = 0.8 1/s, omega = 3 rad/s, with 0.2% noise.
        let (sigma, omega, dt) = (0.8, 3.0, 0.01);
        let mut rng = crate::model::wind::SplitMix64::new(5);
        let mut noise = || 2e-3 * (rng.uniform() - 0.5) * 12f64.sqrt(); // std 2e-3
        let t: Vec<f64> = (0..600).map(|k| k as f64 * dt).collect();
        let a: Vec<f64> = t
            .iter()
            .map(|&t| (-sigma * t).exp() * (omega * t).cos() + noise())
            .collect();
        let b: Vec<f64> = t
            .iter()
            .map(|&t| 0.5 * (-sigma * t).exp() * (omega * t + 1.0).sin() + noise())
            .collect();
        let poles = matrix_pencil(&[a, b], dt, 2);
        let p = poles.iter().find(|p| p.im > 0.0).unwrap();
        assert!((-p.re - sigma).abs() / sigma < 1e-3, "sigma {}", -p.re);
        assert!((p.im - omega).abs() / omega < 1e-3, "omega {}", p.im);
    }

    #[test]
    fn recovers_real_poles_exactly_without_noise() {
        let dt = 0.02;
        let s: Vec<f64> = (0..200)
            .map(|k| (0.3 * k as f64 * dt).exp() + 2.0 * (-5.0 * k as f64 * dt).exp())
            .collect();
        let mut poles: Vec<f64> = matrix_pencil(&[s], dt, 2).iter().map(|p| p.re).collect();
        poles.sort_by(f64::total_cmp);
        assert!(
            (poles[0] + 5.0).abs() < 1e-9 && (poles[1] - 0.3).abs() < 1e-9,
            "{poles:?}"
        );
    }
}
