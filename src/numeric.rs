//! Generic numerics without physics: golden-section search, percent error, a sine-cosine for
//! moderate arguments.

/// Golden-section search for the maximum of f on [a, b], to a bracket of width `tol`;
/// returns the midpoint of the final bracket. `f` may fail (a flight that does not land),
/// which ends the search with that error. On a function that rises to a jump and then falls,
/// the bracket closes on the jump from the side of the larger values.
pub fn golden_section_max<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    mut a: f64,
    mut b: f64,
    tol: f64,
) -> Result<f64, E> {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while (b - a).abs() > tol {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d)?;
        }
    }
    Ok(0.5 * (a + b))
}

/// [`golden_section_max`] of a function that cannot fail.
pub fn golden_max(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    match golden_section_max(|x| Ok::<f64, std::convert::Infallible>(f(x)), a, b, tol) {
        Ok(x) => x,
        Err(never) => match never {},
    }
}

/// Percent error of `value` against `reference`: 100 (value - reference) / |reference|.
#[inline]
pub fn percent_error(value: f64, reference: f64) -> f64 {
    100.0 * (value - reference) / reference.abs()
}

/// (sin x, cos x) for |x| up to about 1e6, within 2 ulp of the correctly rounded values.
///
/// The gust field evaluates a sine and cosine of the event phase at every evaluation of the
/// equations of motion, and the C library's general `sincos` cost 7% of a gusty flight. Here:
/// Cody-Waite reduction x = q pi/2 + r with pi/2 split in two parts, the first with its low 33
/// bits zero so that q (pi/2)_1 is exact for |q| < 2^20 (fdlibm's split), then the Taylor
/// series of sin r to r^15 and cos r to r^16 on |r| <= pi/4, whose remainders are below
/// 0.79^17/17! = 5e-16 r and 0.79^18/18! = 2e-18: rounding, not truncation, sets the error.
/// Beyond |x| = 1e6 it falls back to the library.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    const PIO2_1: f64 = 1.570_796_326_734_125_6; // first 33 bits of pi/2
    const PIO2_1T: f64 = 6.077_100_506_506_192e-11; // pi/2 - PIO2_1
    if x.abs() >= 1e6 || x.is_nan() {
        return x.sin_cos();
    }
    // Nearest quadrant by truncation (one instruction; `round` is a library call here).
    let qi = (x * std::f64::consts::FRAC_2_PI + 0.5_f64.copysign(x)) as i64;
    let q = qi as f64;
    let r = (x - q * PIO2_1) - q * PIO2_1T;
    let r2 = r * r;
    // Horner in r^2: sin r = r (1 - r^2/3! + r^4/5! - ...), cos r = 1 - r^2/2! + r^4/4! - ...
    const S: [f64; 8] = [
        1.0,
        1.0 / 6.0,
        1.0 / 120.0,
        1.0 / 5_040.0,
        1.0 / 362_880.0,
        1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        1.0 / 1_307_674_368_000.0,
    ];
    const C: [f64; 9] = [
        1.0,
        1.0 / 2.0,
        1.0 / 24.0,
        1.0 / 720.0,
        1.0 / 40_320.0,
        1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
    ];
    let mut sp = S[7];
    for &sk in S[..7].iter().rev() {
        sp = sk - r2 * sp;
    }
    let mut cp = C[8];
    for &ck in C[..8].iter().rev() {
        cp = ck - r2 * cp;
    }
    let (s, c) = (r * sp, cp);
    match qi & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn sin_cos_matches_the_library_to_rounding() {
        // Gust phases are 0..25 rad; also negative, tiny, quadrant edges and large values.
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (s, c) = super::sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        };
        let mut x = -30.0;
        while x < 30.0 {
            check(x);
            x += 0.000_731;
        }
        for k in -40..40 {
            let edge = k as f64 * std::f64::consts::FRAC_PI_4;
            for x in [edge.next_down(), edge, edge.next_up()] {
                check(x);
            }
        }
        for x in [1e-300, -1e-300, 0.0, 1234.5678, 99_999.9, 999_999.0] {
            check(x);
        }
        // 2 ulp of 1 (the library is within 1 ulp, so are we).
        assert!(worst <= 4.5e-16, "worst {worst:e}");
        for x in [1e7, f64::INFINITY, f64::NAN] {
            let (s, c) = super::sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits());
        }
    }

    use super::*;

    #[test]
    fn finds_the_vertex_of_a_parabola() {
        let x = golden_max(|x| -(x - 0.3).powi(2), -2.0, 5.0, 1e-10);
        assert!((x - 0.3).abs() < 1e-9);
    }
}
