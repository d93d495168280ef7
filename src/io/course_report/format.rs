//! Numbers and names in the report's cells and text.

use crate::tools::GliderData;

/// Formatting of numbers: fixed decimals without a negative zero.
pub(super) fn fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// `digits` significant digits, in fixed notation from 1e-4 to 1e7, else scientific.
pub(super) fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    // The decimal exponent after rounding to `digits` (9.9996 at 4 digits is 10.00, not
    // 10.000): Rust's exponent format rounds first.
    let rounded = format!("{:.*e}", digits.saturating_sub(1), x.abs());
    let e: i32 = rounded
        .rsplit('e')
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or(0);
    if !(-4..7).contains(&e) {
        return format!("{x:.prec$e}", prec = digits.saturating_sub(1));
    }
    fixed(x, (digits as i32 - 1 - e).max(0) as usize)
}

/// An inertia or product [slug ft^2]: round-off of a symmetric glider's products (1e-21) is
/// printed as the zero it is.
pub(super) fn inertia(x: f64) -> String {
    if x.abs() < INERTIA_ROUNDOFF {
        "0".into()
    } else {
        sig(x, 5)
    }
}

/// Below this an inertia is round-off [slug ft^2]: the smallest physical product of the
/// shipped designs is 2.6e-8 (a fin's Ixz), the round-off of symmetric ones about 1e-21.
const INERTIA_ROUNDOFF: f64 = 1e-15;

pub(super) fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map(f).unwrap_or_else(|| "n/a".into())
}

pub(super) fn yes_no(b: bool) -> String {
    if b { "yes" } else { "no" }.into()
}

pub(super) fn deg(x: f64) -> String {
    fixed(x.to_degrees(), 3)
}

/// The legend name of a glider on the shared figures.
pub(super) fn legend(g: &GliderData) -> String {
    g.role.label().to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn significant_digits_count_after_rounding() {
        // Rounding up across a power of ten keeps the digit count.
        assert_eq!(super::sig(9.9996, 4), "10.00");
        assert_eq!(super::sig(0.012345, 3), "0.0123");
        assert_eq!(super::sig(-0.99999, 3), "-1.00");
        assert_eq!(super::sig(123.456, 4), "123.5");
    }
}
