//! Every SVG figure, built from the shipped scenarios through the library, parsed as XML and
//! checked for what a report needs: text legible at a 3.5 in column, one marker shape and
//! dash pattern per series (the legend showing the same), legends clear of the data, units on
//! the axes and clean tick labels. The checks are also run on figures made wrong on purpose,
//! so each of them is seen to fail.
//!
//! `GLIDERSIM_FIGURE_DIR=DIR cargo test --release --test figures` also writes the figures
//! to DIR, to look at.

mod common;

use std::collections::BTreeMap;
use std::sync::OnceLock;

use glidersim::io;
use glidersim::linear::{self, CrosscheckOptions, ModesOptions};
use glidersim::tools::{self, PolarOptions};
use glidersim::{FlightOptions, Glider};
use roxmltree::{Document, Node};

/// A report column: 3.5 in = 252 pt.
const COLUMN_PT: f64 = 252.0;
/// Smallest legible text in print [pt].
const MIN_PT: f64 = 9.0;

/// Axis labels without a bracketed unit: these quantities are dimensionless (coefficients,
/// ratios, counts, normalized deviations).
const DIMENSIONLESS: &[&str] = &[
    "lift coefficient CL",
    "drag coefficient CD",
    "pitching moment coefficient Cm",
    "L/D (= no-wind glide ratio)",
    "number of flights",
    "generation",
    "deviation / largest deviation",
];

fn load(name: &str) -> Glider {
    glidersim::load(&common::repo().join("scenarios").join(name)).unwrap()
}

fn polar_of(g: &Glider) -> tools::PolarReport {
    let opts = PolarOptions {
        alpha_deg: (-10.0, 10.0, 1.0),
        density: g.analysis_density.unwrap_or(0.0020482),
        stall: true,
        cl_max: None,
        fit_cl: None,
    };
    tools::polar(g, &opts).unwrap()
}

/// Every figure the library writes, from the baseline and the optimized design (name, SVG).
fn figures() -> &'static Vec<(String, String)> {
    static FIGURES: OnceLock<Vec<(String, String)>> = OnceLock::new();
    FIGURES.get_or_init(|| {
        let base = load("baseline.json");
        let opt = load("optimized.json");
        let mut out = Vec::new();
        // Eigenvalues of both.
        let modes: Vec<_> = [&base, &opt]
            .iter()
            .map(|g| linear::analyze(g, &ModesOptions::default()).unwrap())
            .collect();
        out.push((
            "eigenvalues.svg".into(),
            io::eigenvalue_plot_svg(&modes).unwrap(),
        ));
        // Polar of both, every figure, and the aerodynamic-center locus.
        let polars = vec![polar_of(&base), polar_of(&opt)];
        for q in io::polar_quantities() {
            out.push((
                format!("polar_{}.svg", q.key),
                io::polar_plot_svg(&polars, &q).unwrap(),
            ));
        }
        out.push((
            "aero_center.svg".into(),
            io::aero_center_plot_svg(&polars).unwrap(),
        ));
        // The baseline's energy sweep (1 ft-lbf grid: it stalls at the low end and past the
        // cliff near 10 ft-lbf, so both kinds of point are drawn).
        let fo = FlightOptions::default();
        let sw = tools::sweep(&base, (0.5, 20.0, 1.0), 1e-3, &fo).unwrap();
        assert!(sw.points.iter().any(|p| !p.clean()) && sw.points.iter().any(|p| p.clean()));
        out.push(("sweep.svg".into(), io::sweep_plot_svg(&sw).unwrap()));
        // Monte Carlo ranges through gusts.
        let g10 = load("baseline-10ftlbf.json");
        let mc = tools::montecarlo(&g10, 9.0, 40, 7, &fo, &|| {}).unwrap();
        let ranges: Vec<f64> = mc.runs.iter().map(|r| r.range_ft).collect();
        out.push((
            "histogram.svg".into(),
            io::histogram_svg("baseline: range through gusts", "range [ft]", &ranges, 20).unwrap(),
        ));
        // Cross-check responses of the baseline (longitudinal and lateral modes).
        let (_, flights) = linear::crosscheck(&base, &CrosscheckOptions::default()).unwrap();
        assert!(flights.len() >= 3);
        for (label, p) in &flights {
            out.push((
                format!("crosscheck_{}.svg", label.replace(' ', "_")),
                io::response_plot_svg(label, p).unwrap(),
            ));
        }
        // An optimizer history (synthetic: a real search takes minutes).
        let hist: Vec<(f64, f64, f64)> = (0..40)
            .map(|k| {
                let k = k as f64;
                (
                    k,
                    1500.0 - 300.0 * (-k / 8.0).exp(),
                    if k < 3.0 {
                        f64::NAN
                    } else {
                        1300.0 - 400.0 * (-k / 10.0).exp()
                    },
                )
            })
            .collect();
        out.push((
            "history.svg".into(),
            io::history_plot_svg("optimizer history", &hist).unwrap(),
        ));
        // Trajectories: the baseline at 8 ft-lbf and the optimized design at its file's energy.
        let (fb, _) = glidersim::competition_flight(&base, 8.0, &fo).unwrap();
        let e_opt = opt.launch_energy.unwrap();
        let (fop, _) = glidersim::competition_flight(&opt, e_opt, &fo).unwrap();
        // And the baseline at 20 ft-lbf, which loops (Euler angles wrap, the track folds back).
        let (fl, _) = glidersim::competition_flight(&base, 20.0, &fo).unwrap();
        let sb = glidersim::sim::sample(&fb, 20.0).unwrap();
        let so = glidersim::sim::sample(&fop, 20.0).unwrap();
        let sl = glidersim::sim::sample(&fl, 20.0).unwrap();
        let runs = [
            io::TrajectoryRun {
                label: "baseline (8 ft-lbf)".into(),
                samples: &sb,
                ground_altitude_ft: base.simulation.ground_altitude,
            },
            io::TrajectoryRun {
                label: format!("optimized ({e_opt:.2} ft-lbf)"),
                samples: &so,
                ground_altitude_ft: opt.simulation.ground_altitude,
            },
            io::TrajectoryRun {
                label: "baseline (20 ft-lbf)".into(),
                samples: &sl,
                ground_altitude_ft: base.simulation.ground_altitude,
            },
        ];
        out.extend(io::trajectory_plots_svg(&runs).unwrap());
        if let Some(dir) = std::env::var_os("GLIDERSIM_FIGURE_DIR") {
            std::fs::create_dir_all(&dir).unwrap();
            for (name, svg) in &out {
                std::fs::write(std::path::Path::new(&dir).join(name), svg).unwrap();
            }
        }
        out
    })
}

// ---------------------------------------------------------------------------------------
// The checks: each returns what is wrong with one SVG document (empty when it passes).

fn attr_f(n: Node, name: &str) -> Option<f64> {
    n.attribute(name)?
        .trim()
        .trim_end_matches("px")
        .parse()
        .ok()
}

/// A font size of the element or of its nearest ancestor that sets one [px].
fn font_size(n: Node) -> Option<f64> {
    n.ancestors().find_map(|a| {
        attr_f(a, "font-size").or_else(|| {
            a.attribute("style")?.split(';').find_map(|d| {
                let (k, v) = d.split_once(':')?;
                (k.trim() == "font-size")
                    .then(|| v.trim().trim_end_matches("px").parse().ok())
                    .flatten()
            })
        })
    })
}

/// The text of an element, its lines (tspans) joined by single spaces.
fn text_of(n: Node) -> String {
    n.descendants()
        .filter(|d| d.is_text())
        .filter_map(|d| d.text())
        .collect::<Vec<_>>()
        .join(" ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn has_class(n: Node, c: &str) -> bool {
    n.attribute("class")
        .is_some_and(|v| v.split_whitespace().any(|x| x == c))
}

fn width_px(doc: &Document) -> f64 {
    attr_f(doc.root_element(), "width").expect("svg width")
}

/// Every <text> at `MIN_PT` or more when the figure is printed `COLUMN_PT` wide.
fn check_fonts(doc: &Document) -> Vec<String> {
    let scale = COLUMN_PT / width_px(doc);
    let mut bad = Vec::new();
    let texts: Vec<Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .collect();
    if texts.is_empty() {
        bad.push("no text at all".into());
    }
    for t in texts {
        match font_size(t) {
            Some(px) if px * scale >= MIN_PT => {}
            Some(px) => bad.push(format!(
                "\"{}\" at {px} px = {:.2} pt",
                text_of(t),
                px * scale
            )),
            None => bad.push(format!("\"{}\" has no font size", text_of(t))),
        }
    }
    bad
}

/// Style of a series: the marker shape (path data of its markers, all alike) and the dash of
/// its line (None without a line).
#[derive(Debug, Clone, PartialEq)]
struct SeriesStyle {
    marker: Option<String>,
    dash: Option<String>,
}

fn style_of(g: Node) -> SeriesStyle {
    let markers: Vec<&str> = g
        .descendants()
        .filter(|n| has_class(*n, "marker"))
        .filter_map(|n| n.attribute("d"))
        .collect();
    let line = g.descendants().find(|n| has_class(*n, "line"));
    SeriesStyle {
        marker: markers.first().map(|s| s.to_string()),
        dash: line.map(|l| {
            l.attribute("stroke-dasharray")
                .unwrap_or("solid")
                .to_string()
        }),
    }
}

/// Each series group has one marker shape, no two series of a panel share a marker shape or
/// a dash pattern, and each legend entry shows its series' marker and dash.
fn check_series(doc: &Document) -> Vec<String> {
    let mut bad = Vec::new();
    let panels: Vec<Node> = doc
        .descendants()
        .filter(|n| has_class(*n, "panel"))
        .collect();
    if panels.is_empty() {
        return vec!["no panel".into()];
    }
    let mut any = false;
    let mut legend: BTreeMap<String, SeriesStyle> = BTreeMap::new();
    for e in doc.descendants().filter(|n| has_class(*n, "legend-entry")) {
        legend.insert(e.attribute("data-label").unwrap_or("").into(), style_of(e));
    }
    for p in panels {
        let series: Vec<Node> = p.children().filter(|n| has_class(*n, "series")).collect();
        let styles: Vec<(String, SeriesStyle)> = series
            .iter()
            .map(|g| {
                (
                    g.attribute("data-label").unwrap_or("").to_string(),
                    style_of(*g),
                )
            })
            .collect();
        for g in &series {
            any = true;
            let shapes: std::collections::BTreeSet<&str> = g
                .descendants()
                .filter(|n| has_class(*n, "marker"))
                .filter_map(|n| n.attribute("d"))
                .collect();
            if shapes.len() > 1 {
                bad.push(format!(
                    "series {:?} mixes marker shapes",
                    g.attribute("data-label")
                ));
            }
        }
        for (i, (a, sa)) in styles.iter().enumerate() {
            for (b, sb) in &styles[i + 1..] {
                if sa.marker.is_some() && sa.marker == sb.marker {
                    bad.push(format!("{a:?} and {b:?} share a marker shape"));
                }
                if sa.dash.is_some() && sa.dash == sb.dash {
                    bad.push(format!("{a:?} and {b:?} share a dash pattern"));
                }
            }
            if sa.marker.is_none() && sa.dash.is_none() {
                bad.push(format!("{a:?} draws neither marker nor line"));
            }
            if styles.len() > 1 {
                match legend.get(a) {
                    None => bad.push(format!("{a:?} has no legend entry")),
                    Some(l) if l != sa => bad.push(format!(
                        "legend entry of {a:?} shows {l:?}, the series {sa:?}"
                    )),
                    _ => {}
                }
            }
        }
    }
    if !any && !doc.descendants().any(|n| has_class(n, "bars")) {
        bad.push("no data series".into());
    }
    bad
}

fn translate(n: Node) -> Option<(f64, f64)> {
    let t = n.attribute("transform")?;
    let inner = t.strip_prefix("translate(")?.split(')').next()?;
    let mut it = inner
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>());
    Some((it.next()?.ok()?, it.next()?.ok()?))
}

/// Polylines of absolute M/L path data (what the figures write).
fn polyline(d: &str) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cmd = ' ';
    let mut nums: Vec<f64> = Vec::new();
    let flush = |cmd: char, nums: &mut Vec<f64>, out: &mut Vec<Vec<(f64, f64)>>| {
        for (k, xy) in nums.chunks(2).enumerate() {
            if xy.len() == 2 {
                if cmd == 'M' && k == 0 || out.is_empty() {
                    out.push(Vec::new());
                }
                out.last_mut().unwrap().push((xy[0], xy[1]));
            }
        }
        nums.clear();
    };
    let mut num = String::new();
    for c in d.chars().chain(std::iter::once(' ')) {
        if c.is_ascii_digit() || c == '.' || (c == '-' && num.is_empty()) || c == 'e' {
            num.push(c);
            continue;
        }
        if !num.is_empty() {
            nums.push(num.parse().unwrap());
            num.clear();
        }
        if c.is_ascii_alphabetic() {
            flush(cmd, &mut nums, &mut out);
            cmd = c;
        } else if c == '-' {
            num.push(c);
        }
    }
    flush(cmd, &mut nums, &mut out);
    out
}

fn segment_hits_rect(a: (f64, f64), b: (f64, f64), r: [f64; 4]) -> bool {
    // Sampled every 0.5 px: exact enough for boxes tens of pixels wide.
    let n = (((b.0 - a.0).hypot(b.1 - a.1)) / 0.5).ceil().max(1.0) as usize;
    (0..=n).any(|i| {
        let t = i as f64 / n as f64;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        x > r[0] && x < r[2] && y > r[1] && y < r[3]
    })
}

/// No legend box contains a data marker, a line vertex or a piece of a data line, or
/// overlaps a bar.
fn check_legend(doc: &Document) -> Vec<String> {
    let mut bad = Vec::new();
    let boxes: Vec<[f64; 4]> = doc
        .descendants()
        .filter(|n| has_class(*n, "legend-box"))
        .map(|n| {
            let (x, y) = (attr_f(n, "x").unwrap(), attr_f(n, "y").unwrap());
            [
                x,
                y,
                x + attr_f(n, "width").unwrap(),
                y + attr_f(n, "height").unwrap(),
            ]
        })
        .collect();
    let series: Vec<Node> = doc
        .descendants()
        .filter(|n| has_class(*n, "series"))
        .collect();
    let bars = doc.descendants().any(|n| has_class(n, "bars"));
    if series.is_empty() && !bars {
        bad.push("no data series to check the legend against".into());
    }
    for g in series {
        let label = g.attribute("data-label").unwrap_or("");
        for m in g.descendants().filter(|n| has_class(*n, "marker")) {
            let p = translate(m).expect("marker position");
            for r in &boxes {
                if p.0 > r[0] && p.0 < r[2] && p.1 > r[1] && p.1 < r[3] {
                    bad.push(format!("legend covers a marker of {label:?} at {p:?}"));
                }
            }
        }
        for l in g.descendants().filter(|n| has_class(*n, "line")) {
            for pl in polyline(l.attribute("d").unwrap_or("")) {
                for w in pl.windows(2) {
                    for r in &boxes {
                        if segment_hits_rect(w[0], w[1], *r) {
                            bad.push(format!(
                                "legend covers the line of {label:?} near {:?}",
                                w[0]
                            ));
                        }
                    }
                }
            }
        }
    }
    for b in doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.parent().is_some_and(|p| has_class(p, "bars")))
    {
        let (x, y) = (attr_f(b, "x").unwrap(), attr_f(b, "y").unwrap());
        let q = [
            x,
            y,
            x + attr_f(b, "width").unwrap(),
            y + attr_f(b, "height").unwrap(),
        ];
        for r in &boxes {
            if q[0] < r[2] && r[0] < q[2] && q[1] < r[3] && r[1] < q[3] {
                bad.push(format!("legend covers a bar at {q:?}"));
            }
        }
    }
    bad
}

/// Every axis label has a unit in brackets, or is a dimensionless quantity listed above.
fn check_units(doc: &Document) -> Vec<String> {
    let labels: Vec<String> = doc
        .descendants()
        .filter(|n| has_class(*n, "axis-label"))
        .map(text_of)
        .collect();
    if labels.is_empty() {
        return vec!["no axis labels".into()];
    }
    labels
        .into_iter()
        .filter(|l| {
            let bracketed = l
                .split_once('[')
                .and_then(|(_, r)| r.split_once(']'))
                .is_some_and(|(u, _)| !u.trim().is_empty());
            !bracketed && !DIMENSIONLESS.contains(&l.as_str())
        })
        .map(|l| format!("axis label {l:?} has no unit"))
        .collect()
}

/// No text that is a number reads "-0" (any sign of zero) or ends in ".0" / "." (trailing
/// zeros), and a figure has tick labels at all.
fn check_ticks(doc: &Document) -> Vec<String> {
    let mut bad = Vec::new();
    let mut numbers = 0;
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let s = text_of(t).replace('\u{2212}', "-");
        if s.parse::<f64>().is_err() {
            continue;
        }
        numbers += 1;
        let v: f64 = s.parse().unwrap();
        if v == 0.0 && s.starts_with('-') {
            bad.push(format!("tick {s:?} is a signed zero"));
        }
        if s.contains('.') && (s.ends_with('0') || s.ends_with('.')) {
            bad.push(format!("tick {s:?} has trailing zeros"));
        }
    }
    if numbers < 4 {
        bad.push(format!("only {numbers} numeric tick labels"));
    }
    bad
}

/// Width of a line in em with Helvetica's (Arial's) advance widths, rounded down: the
/// narrowest of the common sans-serif faces, so text flagged by it overflows in any of them.
fn narrow_width_em(s: &str) -> f64 {
    s.chars()
        .map(|c| match c {
            ' ' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | 'i' | 'j' | 'l' | 'f' | 't' | 'r'
            | '(' | ')' | '[' | ']' | '-' | '/' => 0.27,
            'm' | 'w' | 'M' | 'W' => 0.75,
            '0'..='9' => 0.55,
            c if c.is_ascii_uppercase() => 0.6,
            _ => 0.5,
        })
        .sum()
}

/// Every text line lies inside the canvas, its width taken from [`narrow_width_em`].
fn check_inside(doc: &Document) -> Vec<String> {
    let root = doc.root_element();
    let (w, h) = (
        attr_f(root, "width").unwrap(),
        attr_f(root, "height").unwrap(),
    );
    let mut bad = Vec::new();
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let size = font_size(t).unwrap_or(0.0);
        let anchor = t
            .ancestors()
            .find_map(|a| a.attribute("text-anchor"))
            .unwrap_or("start");
        let (mut x, mut y) = (attr_f(t, "x").unwrap_or(0.0), attr_f(t, "y").unwrap_or(0.0));
        let rotated = t
            .attribute("transform")
            .is_some_and(|v| v.contains("rotate(-90)"));
        if let Some((tx, ty)) = translate(t) {
            (x, y) = (tx, ty);
        }
        let lines: Vec<String> = {
            let spans: Vec<String> = t
                .children()
                .filter(|c| c.has_tag_name("tspan"))
                .map(text_of)
                .collect();
            if spans.is_empty() {
                vec![text_of(t)]
            } else {
                spans
            }
        };
        for l in lines {
            let len = size * narrow_width_em(&l);
            let (a, b) = match anchor {
                "middle" => (-len / 2.0, len / 2.0),
                "end" => (-len, 0.0),
                _ => (0.0, len),
            };
            let ok = if rotated {
                // Along the rotated baseline: upward on the page.
                y - b >= 0.0 && y - a <= h && x - size >= 0.0 && x <= w
            } else {
                x + a >= 0.0 && x + b <= w && y - 0.75 * size >= 0.0 && y + 0.25 * size <= h
            };
            if !ok {
                bad.push(format!(
                    "\"{l}\" at ({x:.0}, {y:.0}) runs off the {w}x{h} canvas"
                ));
            }
        }
    }
    bad
}

type Check = fn(&Document) -> Vec<String>;

fn run(check: Check) {
    let mut failures = Vec::new();
    for (name, svg) in figures() {
        let doc = Document::parse(svg).unwrap_or_else(|e| panic!("{name}: not XML: {e}"));
        for b in check(&doc) {
            failures.push(format!("{name}: {b}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_figure_set_is_complete() {
    let names: Vec<&str> = figures().iter().map(|(n, _)| n.as_str()).collect();
    for want in [
        "eigenvalues.svg",
        "polar_cl_alpha.svg",
        "polar_cd_cl.svg",
        "polar_cm_alpha.svg",
        "polar_lift_to_drag.svg",
        "polar_sink_rate.svg",
        "aero_center.svg",
        "sweep.svg",
        "histogram.svg",
        "history.svg",
        "height_downrange.svg",
        "top_view.svg",
        "airspeed.svg",
        "alpha.svg",
        "theta.svg",
        "phi.svg",
    ] {
        assert!(names.contains(&want), "missing {want} in {names:?}");
    }
    // Dropped: the glide ratio repeats L/D; Cl_beta and Cn_beta are constant in the model.
    for gone in [
        "polar_glide_ratio.svg",
        "polar_cl_beta.svg",
        "polar_cn_beta.svg",
    ] {
        assert!(!names.contains(&gone), "{gone} is drawn");
    }
    assert!(
        names
            .iter()
            .filter(|n| n.starts_with("crosscheck_"))
            .count()
            >= 3
    );
}

#[test]
fn text_is_at_least_9_pt_in_a_3_5_in_column() {
    run(check_fonts);
}

#[test]
fn text_stays_on_the_canvas() {
    run(check_inside);
}

#[test]
fn each_series_has_its_own_marker_and_dash() {
    run(check_series);
}

#[test]
fn legends_cover_no_data() {
    run(check_legend);
}

#[test]
fn axis_labels_carry_units() {
    run(check_units);
}

#[test]
fn tick_labels_have_no_signed_zero_or_trailing_zeros() {
    run(check_ticks);
}

#[test]
fn the_figures_mark_what_the_report_needs() {
    let get = |n: &str| {
        &figures()
            .iter()
            .find(|(name, _)| name == n)
            .unwrap_or_else(|| panic!("{n}"))
            .1
    };
    let texts = |n: &str| -> Vec<String> {
        let doc = Document::parse(get(n)).unwrap();
        doc.descendants()
            .filter(|t| t.has_tag_name("text"))
            .map(text_of)
            .collect()
    };
    let has = |n: &str, s: &str| texts(n).iter().any(|t| t.contains(s));
    // Legend entries (their text may wrap onto several lines).
    let entries = |n: &str| -> Vec<String> {
        let doc = Document::parse(get(n)).unwrap();
        doc.descendants()
            .filter(|e| has_class(*e, "legend-entry"))
            .filter_map(|e| e.attribute("data-label").map(String::from))
            .collect()
    };
    // Best L/D, minimum sink and V_stall, for both gliders.
    assert_eq!(
        texts("polar_lift_to_drag.svg")
            .iter()
            .filter(|t| t.starts_with("best L/D"))
            .count(),
        2
    );
    assert_eq!(
        texts("polar_sink_rate.svg")
            .iter()
            .filter(|t| t.starts_with("min sink"))
            .count(),
        2
    );
    assert_eq!(
        texts("polar_cl.svg")
            .iter()
            .filter(|t| t.starts_with("V_stall"))
            .count(),
        2
    );
    // The fitted polar is drawn with the model points.
    assert!(entries("polar_cd_cl.svg").contains(&"baseline fit".to_string()));
    // The eigenvalue plot labels every mode, zooms on the slow ones, names both gliders.
    for m in ["SP", "Ph", "Roll", "Spiral", "DR"] {
        assert!(texts("eigenvalues.svg").iter().any(|t| t == m), "{m}");
    }
    assert!(has("eigenvalues.svg", "Slow modes"));
    assert_eq!(
        Document::parse(get("eigenvalues.svg"))
            .unwrap()
            .descendants()
            .filter(|n| has_class(*n, "panel"))
            .count(),
        2
    );
    // Cross-check legends name the channels.
    let (name, _) = figures()
        .iter()
        .find(|(n, _)| n.contains("phugoid"))
        .unwrap();
    assert_eq!(
        entries(name),
        [
            "airspeed V",
            "angle of attack α",
            "pitch rate q",
            "elevation θ",
            "linear prediction"
        ]
    );
    let (name, _) = figures().iter().find(|(n, _)| n.contains("Dutch")).unwrap();
    assert_eq!(
        entries(name),
        [
            "sideslip β",
            "roll rate p",
            "yaw rate r",
            "bank angle φ",
            "linear prediction"
        ]
    );
    // The sweep shows computed and stalled flights apart, the best energy and the cliff.
    assert_eq!(entries("sweep.svg"), ["clean flight", "stalls or loops"]);
    assert!(has("sweep.svg", "best ") && has("sweep.svg", "cliff "));
}

/// DejaVu Sans advance widths (units of 1/2048 em) of the mode labels' letters (SP, Ph, Roll,
/// Spiral, DR), from the font's hmtx table; any other character at 0.64 em, wider than most.
fn label_width(s: &str, size: f64) -> f64 {
    s.chars()
        .map(|c| match c {
            'S' | 'p' => 1300.0,
            'P' => 1235.0,
            'h' => 1298.0,
            'R' => 1423.0,
            'o' => 1253.0,
            'l' | 'i' => 569.0,
            'r' => 842.0,
            'a' => 1255.0,
            'D' => 1577.0,
            ' ' => 651.0,
            _ => 0.64 * 2048.0,
        })
        .sum::<f64>()
        * size
        / 2048.0
}

/// Labels placed greedily do not overlap one another (their widths in the widest common sans
/// face, DejaVu Sans, letter by letter: an average of 0.64 em a character made "Roll" 38 px
/// wide at 15 px, where its glyphs take 28, and saw an overlap that is not on the page).
#[test]
fn eigenvalue_mode_labels_do_not_collide() {
    let (_, svg) = figures()
        .iter()
        .find(|(n, _)| n == "eigenvalues.svg")
        .unwrap();
    let doc = Document::parse(svg).unwrap();
    let panels: Vec<Node> = doc
        .descendants()
        .filter(|n| has_class(*n, "panel"))
        .collect();
    assert_eq!(
        panels.len(),
        2,
        "the complex plane and the zoom on the slow modes"
    );
    for p in panels {
        let boxes: Vec<(String, [f64; 4])> = p
            .descendants()
            .filter(|n| has_class(*n, "annotation"))
            .map(|t| {
                let s = text_of(t);
                let (x, y) = (attr_f(t, "x").unwrap(), attr_f(t, "y").unwrap());
                let size = font_size(t).unwrap();
                let w = label_width(&s, size);
                (s, [x, y - 0.75 * size, x + w, y + 0.2 * size])
            })
            .collect();
        assert!(!boxes.is_empty());
        for (i, (a, ra)) in boxes.iter().enumerate() {
            for (b, rb) in &boxes[i + 1..] {
                let overlap = ra[0] < rb[2] && rb[0] < ra[2] && ra[1] < rb[3] && rb[1] < ra[3];
                assert!(!overlap, "{a} {ra:?} overlaps {b} {rb:?}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// The checks fail where they should: on figures made wrong on purpose.

fn svg(body: &str) -> String {
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"600\">{body}</svg>")
}

#[test]
fn the_checks_fail_on_bad_figures() {
    // 14 px in a 900 px figure prints at 3.9 pt.
    let d = svg("<text font-size=\"14\">1400.0</text><text font-size=\"40\">-0.0</text>");
    let doc = Document::parse(&d).unwrap();
    assert_eq!(check_fonts(&doc).len(), 1);
    assert_eq!(check_ticks(&doc).len(), 4, "{:?}", check_ticks(&doc));
    // Text past the right edge, and a rotated label longer than the figure is high.
    let d = svg(concat!(
        "<text font-size=\"20\" x=\"850\" y=\"100\">range against energy</text>",
        "<text font-size=\"20\" transform=\"translate(30,300) rotate(-90)\" text-anchor=\"middle\">",
        "a label that is much longer than six hundred pixels are high, surely, for it goes on and on</text>"
    ));
    assert_eq!(check_inside(&Document::parse(&d).unwrap()).len(), 2);
    // Two series with the same marker and dash, a legend over a marker, a unitless label.
    let d = svg(concat!(
        "<g class=\"panel\">",
        "<g class=\"series\" data-label=\"a\"><path class=\"line\" d=\"M0,0L100,100\"/>",
        "<path class=\"marker\" transform=\"translate(50,50)\" d=\"M1,0Z\"/></g>",
        "<g class=\"series\" data-label=\"b\"><path class=\"line\" d=\"M0,10L100,10\"/>",
        "<path class=\"marker\" transform=\"translate(300,300)\" d=\"M1,0Z\"/></g>",
        "<text class=\"axis-label\" font-size=\"40\">height</text>",
        "<rect class=\"legend-box\" x=\"290\" y=\"290\" width=\"20\" height=\"20\"/>",
        "</g>"
    ));
    let doc = Document::parse(&d).unwrap();
    let s = check_series(&doc);
    assert!(s.iter().any(|e| e.contains("marker shape")), "{s:?}");
    assert!(s.iter().any(|e| e.contains("dash pattern")), "{s:?}");
    assert!(s.iter().any(|e| e.contains("no legend entry")), "{s:?}");
    let l = check_legend(&doc);
    assert!(l.iter().any(|e| e.contains("marker of \"b\"")), "{l:?}");
    assert_eq!(check_units(&doc), ["axis label \"height\" has no unit"]);
    // A line crossing the legend box, with no vertex inside it.
    let d = svg(concat!(
        "<g class=\"panel\"><g class=\"series\" data-label=\"a\"><path class=\"line\" d=\"M0,300L600,300\"/></g>",
        "<rect class=\"legend-box\" x=\"290\" y=\"290\" width=\"20\" height=\"20\"/></g>"
    ));
    assert_eq!(check_legend(&Document::parse(&d).unwrap()).len(), 1);
}
