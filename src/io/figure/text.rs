//! Text: widths from DejaVu Sans metrics, word wrapping, XML escapes and `<text>` elements.

use std::fmt::Write;

/// Advance widths of DejaVu Sans (the widest of the common sans-serif faces) for ASCII 32 to
/// 126, in its units of 1/2048 em, read from its hmtx table: text measured with them is
/// never narrower than drawn.
const ADVANCE: [u16; 95] = [
    651, 821, 942, 1716, 1303, 1946, 1597, 563, 799, 799, 1024, 1716, 651, 739, 651, 690, 1303,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690, 690, 1716, 1716, 1716, 1087, 2048,
    1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604, 604, 1343, 1141, 1767, 1532, 1612, 1235,
    1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799, 690, 799, 1716, 1024, 1024,
    1255, 1300, 1126, 1300, 1260, 721, 1300, 1298, 569, 569, 1186, 569, 1995, 1298, 1253, 1300,
    1300, 842, 1067, 803, 1298, 1212, 1675, 1212, 1212, 1075, 1303, 690, 1303, 1716,
];

/// Width of `s` drawn at `size` px [px]: DejaVu Sans advances; the minus and multiplication
/// signs 1716/2048 em, Greek letters 1351, the degree sign 1024, anything else 1640 (0.8 em).
pub(crate) fn text_width(s: &str, size: f64) -> f64 {
    s.chars()
        .map(|c| match c as u32 {
            32..=126 => ADVANCE[c as usize - 32],
            0x2212 | 0xD7 => 1716,
            0x391..=0x3C9 => 1351,
            0xB0 | 0x2013 => 1024,
            _ => 1640,
        } as f64)
        .sum::<f64>()
        * size
        / 2048.0
}

/// `s` with the XML special characters escaped.
pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `<text>` with the content on its own line (whitespace outside the content is dropped by
/// SVG rendering).
// Position, size, anchor, colour and content: one SVG element's attributes.
#[allow(clippy::too_many_arguments)]
pub(super) fn text(
    out: &mut String,
    class: &str,
    x: f64,
    y: f64,
    size: f64,
    anchor: &str,
    fill: &str,
    s: &str,
) {
    let _ = write!(
        out,
        "<text class=\"{class}\" x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"{size}\" text-anchor=\"{anchor}\" fill=\"{fill}\">\n{}\n</text>\n",
        esc(s)
    );
}

/// Words of `s` in lines no wider than `width` at `size`.
pub(crate) fn wrap(s: &str, size: f64, width: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for w in s.split_whitespace() {
        let cand = if cur.is_empty() {
            w.to_string()
        } else {
            format!("{cur} {w}")
        };
        if text_width(&cand, size) > width && !cur.is_empty() {
            lines.push(std::mem::replace(&mut cur, w.to_string()));
        } else {
            cur = cand;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}
