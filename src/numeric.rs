//! Generic numerics without physics: golden-section search, percent error.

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_vertex_of_a_parabola() {
        let x = golden_max(|x| -(x - 0.3).powi(2), -2.0, 5.0, 1e-10);
        assert!((x - 0.3).abs() < 1e-9);
    }
}
