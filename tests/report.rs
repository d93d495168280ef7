//! `glidersim report`: the course report (handout IV.B, items 2-13) of the course baseline
//! (`scenarios/baseline.json`, a course JSON) against the shipped optimized design
//! (`scenarios/optimized-design.json`, a design file).
//!
//! - Structure: every section heading in order, every table non-empty with numbers in it,
//!   every figure linked from the Markdown present and well-formed SVG, and the HTML with the
//!   same sections, tables (cell for cell) and figures (inlined).
//! - Values: the report's numbers against the library's own results computed here directly
//!   (the competition flights, the design's mass properties and rules, the modes, the polar,
//!   the trim, the sweep), and against closed forms of the printed parameters (Eq. 1, the
//!   characteristic speeds, the sum of the parts), each to the printed precision.
//! - Files: the CLI run, a second run over its own files, and refusals to replace a file a
//!   report did not write, a folder or a symbolic link, with nothing written then.

mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use glidersim::tools::{self, Report, ReportOptions};

const BASELINE: &str = "scenarios/baseline.json";
const DESIGN: &str = "scenarios/optimized-design.json";

/// The section headings, in order (one per report item 2-13, then flights and the sweep).
const SECTIONS: [&str; 15] = [
    "Gliders compared",
    "2. Geometry",
    "3. Mass properties",
    "4. Planform areas",
    "5. Structural check (Eq. 1)",
    "6. Trim state",
    "7. Design process",
    "8. Performance against velocity",
    "9. Locus of aerodynamic centers",
    "10. Stall, minimum-drag and minimum-power speeds",
    "11. Dimensional eigenvalues",
    "12. Control anticipation parameter",
    "13. Handling qualities (Table 1)",
    "Competition flights",
    "Energy sweep",
];

/// The report of the shipped pair, gathered and written once for the tests of this file.
fn shared() -> &'static (Report, PathBuf) {
    static CELL: OnceLock<(Report, PathBuf)> = OnceLock::new();
    CELL.get_or_init(|| {
        let repo = common::repo();
        let (b, d) = (repo.join(BASELINE), repo.join(DESIGN));
        let r = tools::build_report(&b, &d, &ReportOptions::default()).unwrap();
        let dir = common::temp_dir("library").join("out");
        let written = glidersim::io::write_report(&r, &dir, &[&b, &d]).unwrap();
        assert_eq!(written[0], dir.join("report.md"));
        assert_eq!(written[1], dir.join("report.html"));
        (r, dir)
    })
}

/// A Markdown table: its caption (the `*...*` line before it), header and rows, unescaped.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    caption: String,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

/// Remove Markdown backslash escapes.
fn md_unescape(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(n) = chars.next() {
                out.push(n);
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Cells of a `| a | b |` line, split at unescaped pipes.
fn md_cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut cells = Vec::new();
    let mut cur = String::new();
    let mut escaped = false;
    for c in inner.chars() {
        if escaped {
            cur.push('\\');
            cur.push(c);
            escaped = false;
        } else if c == '\\' {
            escaped = true;
        } else if c == '|' {
            cells.push(md_unescape(cur.trim()));
            cur.clear();
        } else {
            cur.push(c);
        }
    }
    cells.push(md_unescape(cur.trim()));
    cells
}

struct Markdown {
    sections: Vec<String>,
    tables: Vec<Table>,
    /// Image links (alt text, file).
    figures: Vec<(String, String)>,
}

fn parse_markdown(text: &str) -> Markdown {
    let lines: Vec<&str> = text.lines().collect();
    let (mut sections, mut tables, mut figures) = (Vec::new(), Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i];
        if let Some(h) = l.strip_prefix("## ") {
            sections.push(md_unescape(h));
        } else if let Some(rest) = l.strip_prefix("![") {
            let (alt, link) = rest.split_once("](").expect("image link");
            figures.push((md_unescape(alt), link.trim_end_matches(')').to_string()));
        } else if l.starts_with('|') {
            let caption = (1..=2)
                .filter_map(|k| i.checked_sub(k).map(|j| lines[j]))
                .find(|p| p.starts_with('*'))
                .map(|p| md_unescape(p.trim_matches('*')))
                .unwrap_or_default();
            let header = md_cells(l);
            assert!(
                lines[i + 1].starts_with("|---"),
                "table without separator: {l}"
            );
            let mut rows = Vec::new();
            i += 2;
            while i < lines.len() && lines[i].starts_with('|') {
                rows.push(md_cells(lines[i]));
                i += 1;
            }
            tables.push(Table {
                caption,
                header,
                rows,
            });
            continue;
        }
        i += 1;
    }
    Markdown {
        sections,
        tables,
        figures,
    }
}

fn html_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The text between each `<tag ...>` and `</tag>` (not nested).
fn html_elements<'a>(text: &'a str, tag: &str) -> Vec<&'a str> {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(&open) {
        let after = &rest[i + open.len()..];
        // `<th` must not match `<thead`.
        if !after.starts_with('>') && !after.starts_with(' ') {
            rest = after;
            continue;
        }
        let start = after.find('>').unwrap() + 1;
        let end = after.find(&close).expect("closed element");
        out.push(&after[start..end]);
        rest = &after[end + close.len()..];
    }
    out
}

fn parse_html_tables(text: &str) -> Vec<Table> {
    html_elements(text, "table")
        .into_iter()
        .map(|t| {
            let caption = html_unescape(html_elements(t, "caption")[0]);
            let header = html_elements(t, "th")
                .into_iter()
                .map(html_unescape)
                .collect();
            let rows = html_elements(t, "tr")
                .into_iter()
                .skip(1)
                .map(|r| {
                    html_elements(r, "td")
                        .into_iter()
                        .map(html_unescape)
                        .collect()
                })
                .collect();
            Table {
                caption,
                header,
                rows,
            }
        })
        .collect()
}

/// An SVG document: well-formed XML (roxmltree) whose root is an `svg` element in the SVG
/// namespace.
fn check_svg(text: &str) -> Result<(), String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| e.to_string())?;
    let root = doc.root_element().tag_name();
    match (root.name(), root.namespace()) {
        ("svg", Some("http://www.w3.org/2000/svg")) => Ok(()),
        other => Err(format!("root element {other:?}, not an SVG")),
    }
}

/// A numeric cell: a number, a number followed by a note or unit ("0.56 (99% damping)",
/// "-0.05 +/- 1.4i"), or a handling-quality level.
fn numeric(cell: &str) -> bool {
    let first = cell.split_whitespace().next().unwrap_or("");
    first.trim_end_matches(',').parse::<f64>().is_ok()
        || cell.starts_with("Level ")
        || cell == "worse than Level 3"
}

fn table<'a>(md: &'a Markdown, caption: &str) -> &'a Table {
    md.tables
        .iter()
        .find(|t| t.caption.starts_with(caption))
        .unwrap_or_else(|| panic!("no table `{caption}`"))
}

/// The cells of the row named `label` (its first cell), without the label.
fn row<'a>(t: &'a Table, label: &str) -> &'a [String] {
    &t.rows
        .iter()
        .find(|r| r[0] == label)
        .unwrap_or_else(|| panic!("no row `{label}` in `{}`", t.caption))[1..]
}

/// Decimals printed in a number cell.
fn decimals(cell: &str) -> i32 {
    cell.split_once('.').map_or(0, |(_, f)| {
        f.chars().take_while(|c| c.is_ascii_digit()).count() as i32
    })
}

/// A printed number equals `value` to its printed precision: within half a unit of the last
/// digit (plus 1e-12 relative for the decimal conversion).
fn assert_printed(cell: &str, value: f64, what: &str) {
    let x: f64 = cell
        .parse()
        .unwrap_or_else(|_| panic!("{what}: `{cell}` is not a number"));
    let tol = if cell.contains('e') {
        let (m, e) = cell.split_once('e').unwrap();
        0.5 * 10f64.powi(e.parse::<i32>().unwrap() - decimals(m))
    } else {
        0.5 * 10f64.powi(-decimals(cell))
    };
    assert!(
        (x - value).abs() <= tol * (1.0 + 1e-9) + 1e-12 * value.abs(),
        "{what}: printed {cell}, library {value}"
    );
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn every_section_table_and_figure_is_there_in_both_documents() {
    let (_, dir) = shared();
    let md_text = read(dir, "report.md");
    let html_text = read(dir, "report.html");
    let md = parse_markdown(&md_text);
    assert_eq!(md.sections, SECTIONS, "Markdown sections");
    // The HTML has the same sections in the same order.
    let h2: Vec<String> = html_elements(&html_text, "h2")
        .into_iter()
        .map(html_unescape)
        .collect();
    assert_eq!(h2, SECTIONS, "HTML sections");

    // Every table has rows as wide as its header and numbers in it.
    assert!(md.tables.len() >= 20, "{} tables", md.tables.len());
    for t in &md.tables {
        assert!(!t.rows.is_empty(), "empty table `{}`", t.caption);
        assert!(
            !t.caption.is_empty(),
            "table without a caption: {:?}",
            t.header
        );
        for r in &t.rows {
            assert_eq!(r.len(), t.header.len(), "`{}`: row {r:?}", t.caption);
        }
        let numbers = t.rows.iter().flatten().filter(|c| numeric(c)).count();
        assert!(numbers > 0, "no number in `{}`", t.caption);
    }
    // Numbers are printed without a negative zero.
    for c in md.tables.iter().flat_map(|t| t.rows.iter().flatten()) {
        let neg_zero = c
            .strip_prefix('-')
            .is_some_and(|r| r.parse::<f64>().is_ok_and(|x| x == 0.0));
        assert!(!neg_zero, "negative zero `{c}`");
    }
    // The HTML tables are the Markdown tables, cell for cell.
    assert_eq!(parse_html_tables(&html_text), md.tables);

    // Every figure the Markdown links exists, carries the report marker and is an SVG; the
    // HTML inlines the same figures in the same order; no other file is in the folder.
    assert!(md.figures.len() >= 15, "{} figures", md.figures.len());
    let mut expected: Vec<String> = vec!["report.html".into(), "report.md".into()];
    for (alt, file) in &md.figures {
        assert!(!alt.is_empty(), "{file}: no caption");
        let svg = read(dir, file);
        check_svg(&svg).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(svg.contains(glidersim::io::REPORT_MARKER), "{file}");
        expected.push(file.clone());
    }
    let html_figures: Vec<&str> = html_text
        .split("<figure data-file=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    let md_files: Vec<&str> = md.figures.iter().map(|(_, f)| f.as_str()).collect();
    assert_eq!(html_figures, md_files);
    for f in html_elements(&html_text, "figure") {
        check_svg(f.split("<figcaption>").next().unwrap().trim())
            .unwrap_or_else(|e| panic!("inline figure: {e}"));
    }
    // Inlined figures share one page: an element id may occur once.
    let ids: Vec<&str> = html_text
        .split(" id=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), ids.len(), "duplicate element ids in the HTML");
    let mut present: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    present.sort();
    expected.sort();
    assert_eq!(present, expected);
    // The figures of each item are there (names as the plot writers give them).
    assert!(md_files.iter().filter(|f| f.starts_with("polar_")).count() >= 9);
    for f in [
        "eigenvalues.svg",
        "aero_center.svg",
        "height_downrange.svg",
        "sweep_baseline.svg",
        "sweep_new_glider.svg",
    ] {
        assert!(md_files.contains(&f), "{f} missing from {md_files:?}");
    }
    // Both documents name both files.
    for text in [&md_text, &html_text] {
        assert!(text.contains(BASELINE) && text.contains(DESIGN));
    }
}

#[test]
fn the_report_prints_the_librarys_results() {
    use glidersim::design;
    let (_, dir) = shared();
    let md = parse_markdown(&read(dir, "report.md"));
    let repo = common::repo();
    let gliders: Vec<glidersim::Glider> = [BASELINE, DESIGN]
        .iter()
        .map(|f| design::load_any(&repo.join(f)).unwrap())
        .collect();

    // Competition flights at each file's energy: the range to the printed 0.01 ft, the flight
    // time, the stall flag.
    let flights = table(&md, "Competition flights");
    for (k, g) in gliders.iter().enumerate() {
        let e = glidersim::sim::resolve_energy(None, g).unwrap();
        let (_, s) =
            glidersim::competition_flight(g, e, &glidersim::FlightOptions::default()).unwrap();
        assert_eq!(row(flights, "range [ft]")[k], format!("{:.2}", s.range_ft));
        assert_printed(&row(flights, "flight time [s]")[k], s.flight_time_s, "time");
        assert_printed(
            &row(flights, "launch energy [ft-lbf]")[k],
            e.energy,
            "energy",
        );
        let stalled = if s.stalled { "yes" } else { "no" };
        assert_eq!(row(flights, "stalled")[k], stalled);
    }
    // The baseline loops at the 20 ft-lbf rule maximum (README), the design does not.
    assert_eq!(row(flights, "stalled"), ["yes", "no"]);
    // So the baseline is also flown at its sweep's robust energy: the range printed there is
    // the library's flight at that energy, and it flies clean.
    let opts = glidersim::FlightOptions::default();
    let sw = glidersim::tools::sweep_with(
        &gliders[0],
        &glidersim::tools::SweepOptions::default(),
        &opts,
    )
    .unwrap();
    let e = sw
        .robust
        .expect("the baseline has a robust energy")
        .energy_ft_lbf;
    let (_, s) = glidersim::competition_flight(
        &gliders[0],
        glidersim::sim::resolve_energy(Some(e), &gliders[0]).unwrap(),
        &opts,
    )
    .unwrap();
    let text = read(dir, "report.md");
    let sentence = format!(
        "at the sweep's robust energy {e:.3} ft-lbf it flies {:.2} ft in {:.2} s without stalling",
        s.range_ft, s.flight_time_s
    );
    assert!(!s.stalled && text.contains(&sentence), "{sentence}");

    // Mass properties of the design: the total against design::mass_properties, the parts
    // adding up to it (mass conservation, each weight printed to 1e-6 lbf); the course file's
    // weight and inertias as read.
    let d = design::load_design(&repo.join(DESIGN)).unwrap();
    let mass = design::mass_properties(&d).unwrap();
    let g0 = glidersim::model::G_STANDARD;
    let totals = table(&md, "Total mass properties");
    assert_printed(
        &row(totals, "weight W [lbf]")[0],
        gliders[0].mass.weight,
        "W",
    );
    assert_printed(
        &row(totals, "Ixx [slug ft^2]")[0],
        gliders[0].mass.ixx,
        "Ixx",
    );
    assert_printed(
        &row(totals, "Ixz [slug ft^2]")[0],
        gliders[0].mass.ixz,
        "Ixz",
    );
    assert_eq!(
        row(totals, "CG x [ft]")[0],
        "n/a",
        "a course file has no CG"
    );
    assert_printed(
        &row(totals, "weight W [lbf]")[1],
        mass.total.weight(g0),
        "W",
    );
    assert_printed(&row(totals, "CG x [ft]")[1], mass.total.cg.x, "CG x");
    assert_printed(&row(totals, "CG z [ft]")[1], mass.total.cg.z, "CG z");
    assert_printed(&row(totals, "Iyy [slug ft^2]")[1], mass.total.iyy(), "Iyy");
    assert_printed(&row(totals, "Ixz [slug ft^2]")[1], mass.total.ixz(), "Ixz");
    let parts = table(&md, "New glider: mass properties per part");
    let n = mass.parts.len();
    assert_eq!(parts.rows.len(), n + 1);
    let mut sum = 0.0;
    for (r, p) in parts.rows.iter().zip(&mass.parts) {
        assert_eq!(r[0], p.name);
        assert_printed(&r[1], p.props.weight(g0), &p.name);
        sum += r[1].parse::<f64>().unwrap();
    }
    let total: f64 = parts.rows[n][1].parse().unwrap();
    assert!(
        (sum - total).abs() <= 0.5e-6 * (n + 1) as f64,
        "{sum} vs {total}"
    );
    // The inertia tensor: Ixz off the diagonal with the minus sign of the course convention.
    let tensor = table(&md, "New glider: inertia tensor");
    assert_printed(&row(tensor, "x")[2], -mass.total.ixz(), "-Ixz");
    assert_printed(&row(tensor, "z")[0], -mass.total.ixz(), "-Ixz");

    // Planform areas: the rows add up to the total, and the total is the foam rule's.
    let areas = table(&md, "New glider: planform area");
    let sum: f64 = areas.rows[..d.surfaces.len()]
        .iter()
        .map(|r| r[3].parse::<f64>().unwrap())
        .sum();
    let total: f64 = row(areas, "total")[2].parse().unwrap();
    assert!((sum - total).abs() <= 0.5e-4 * 4.0, "{sum} vs {total}");
    let rules = design::check_rules(&d, &mass);
    let foam = rules
        .iter()
        .find(|r| r.rule.contains("foam sheet"))
        .unwrap();
    assert_printed(
        &row(areas, "total")[2],
        design::FOAM_SHEET_AREA - foam.margin,
        "area",
    );
    assert_eq!(row(areas, "foam sheet (rule I.A)")[2], "9.0000");

    // Eq. 1 from the printed inputs (handout: R_A <= 16 (t/c) sigma W_w / (21 W_f b gamma),
    // sigma 7200 lbf/ft^2, gamma 0.804 lbf/ft^3): the limit to its 3 printed decimals, with
    // the inputs' own rounding (6 significant digits, below 1e-5 relative) allowed for.
    let eq1 = table(&md, "New glider: Eq. 1");
    assert_eq!(eq1.rows.len(), 2, "main wing and horizontal tail");
    for r in &eq1.rows {
        let v = |k: usize| r[k].parse::<f64>().unwrap();
        assert_eq!((v(2), v(3)), (7200.0, 0.804));
        let limit = 16.0 * v(1) * v(2) * v(4) / (21.0 * v(5) * v(6) * v(3));
        assert!(
            (limit - v(8)).abs() <= 5e-4 + 2e-5 * limit,
            "{}: {limit} vs {}",
            r[0],
            r[8]
        );
        let part = mass.parts.iter().find(|p| p.name == r[0]).unwrap();
        assert_printed(&r[4], part.props.weight(g0), "W_w");
        let rule = rules
            .iter()
            .find(|x| x.rule.starts_with(&r[0]) && x.rule.contains("Eq. 1"))
            .unwrap();
        assert_printed(&r[9], rule.margin, "margin");
        assert_eq!(r[10], if rule.passed { "sound" } else { "too slender" });
    }

    // Trim: the simulator's glide trim at the launch altitude and the analysis density.
    let trim = table(&md, "Trim state");
    for (k, g) in gliders.iter().enumerate() {
        let rho = glidersim::linear::analysis_density(g, None)
            .unwrap()
            .density;
        let opts = glidersim::FlightOptions {
            density: glidersim::sim::DensityChoice::Given(rho),
            ground_effect: false,
            ..Default::default()
        };
        let t = glidersim::sim::trim(
            &glidersim::sim::rigid_body(g, &opts),
            glidersim::sim::TrimKind::Glide,
            g.simulation.ground_altitude + 50.0,
        )
        .unwrap();
        let cell = |label: &str| row(trim, label)[k].clone();
        assert_printed(
            &cell("glide trim: angle of attack [deg]"),
            t.alpha.to_degrees(),
            "alpha",
        );
        assert_printed(&cell("glide trim: CL"), t.cl, "CL");
        assert_printed(&cell("glide trim: airspeed [ft/s]"), t.airspeed, "V");
    }
    let dr = design::derive(&d).unwrap();
    assert_printed(
        &row(trim, "design trim (Cm = 0): CL")[1],
        dr.trim_cl.unwrap(),
        "CL",
    );
    assert_eq!(row(trim, "design trim (Cm = 0): CL")[0], "n/a");

    // Modes: Table 1's speeds and levels, and the CAP, against linear::analyze.
    let hq = table(&md, "Table 1");
    let modes = [
        ("Short-Period", glidersim::linear::ModeName::ShortPeriod),
        ("Phugoid", glidersim::linear::ModeName::Phugoid),
        ("Roll", glidersim::linear::ModeName::Roll),
        ("Spiral", glidersim::linear::ModeName::Spiral),
        ("Dutch Roll", glidersim::linear::ModeName::DutchRoll),
    ];
    assert_eq!(hq.header[0], "Mode");
    let rows: Vec<&str> = hq.rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(rows, modes.map(|m| m.0));
    let cap = table(&md, "Control anticipation parameter");
    for (k, g) in gliders.iter().enumerate() {
        let a = glidersim::linear::analyze(g, &Default::default()).unwrap();
        let who = ["Baseline Glider", "New Glider"][k];
        assert_eq!(
            hq.header[k + 1],
            format!("{who} at Trim (V = {:.2} ft/s)", a.v0_ft_s)
        );
        for (label, name) in modes {
            let m = a
                .longitudinal
                .modes
                .iter()
                .chain(&a.lateral.modes)
                .find(|m| m.name == name)
                .unwrap();
            // A mode the criteria do not apply to (an overdamped Dutch roll: MIL-F-8785C
            // 3.3.1.1 rates the oscillation) has no level, and the table says so.
            let text = match m.handling_quality.as_ref().and_then(|h| h.level) {
                Some(level) if level <= 3 => format!("Level {level}"),
                Some(_) => "worse than Level 3".into(),
                None => {
                    assert!(
                        m.damping_ratio.is_none(),
                        "{who} {label}: unrated but oscillatory"
                    );
                    "not assessed".into()
                }
            };
            assert_eq!(row(hq, label)[k], text, "{who} {label}");
        }
        assert_printed(
            &row(cap, "CAP [1/s^2]")[k],
            a.cap.as_ref().unwrap().cap_per_s2,
            "CAP",
        );
    }
    // The baseline's divergent spiral (README: 0.297 1/s) is worse than Level 3.
    assert_eq!(row(hq, "Spiral")[0], "worse than Level 3");

    // Characteristic speeds: against the polar, and the closed forms of the printed
    // parameters, V = sqrt(2 W / (rho S CL)) with CL_MD = sqrt(CD0/CD2): each printed with 5
    // or 6 significant digits, so within 1e-4 relative.
    let speeds = table(&md, "Characteristic speeds");
    for (k, g) in gliders.iter().enumerate() {
        let rho = glidersim::linear::analysis_density(g, None)
            .unwrap()
            .density;
        let p = tools::polar(
            g,
            &tools::PolarOptions {
                alpha_deg: (-10.0, 10.0, 1.0),
                density: rho,
                stall: true,
                cl_max: None,
                fit_cl: None,
            },
        )
        .unwrap();
        let v = |label: &str| row(speeds, label)[k].parse::<f64>().unwrap();
        assert_printed(
            &row(speeds, "minimum-drag speed V_MD [ft/s]")[k],
            p.min_drag.unwrap().velocity_ft_s,
            "V_MD",
        );
        assert_printed(
            &row(speeds, "stall speed V_min [ft/s]")[k],
            p.stall_speed.as_ref().unwrap().velocity_ft_s,
            "V_min",
        );
        let speed = |cl: f64| {
            (2.0 * v("weight W [lbf]")
                / (v("density rho [slug/ft^3]") * v("reference area S [ft^2]") * cl))
                .sqrt()
        };
        let close = |a: f64, b: f64| ((a - b) / b).abs() < 1e-4;
        assert!(close(speed(v("CLmax")), v("stall speed V_min [ft/s]")));
        assert!(close((v("CD0") / v("CD2")).sqrt(), v("CL_MD")));
        assert!(close(
            speed(v("CL_MD")),
            v("minimum-drag speed V_MD [ft/s]")
        ));
        assert!(close(
            speed(v("CL_MDV")),
            v("minimum-power speed V_MDV [ft/s]")
        ));
        // 3 CD0 x^2 + CD1 x - CD2 = 0 at x = 1/CL_MDV.
        let x = 1.0 / v("CL_MDV");
        let r = 3.0 * v("CD0") * x * x + v("CD1") * x - v("CD2");
        assert!(r.abs() < 1e-4 * v("CD2"), "V_MDV condition {r}");
        // The aerodynamic-center table is the polar's.
        let ac = table(&md, "Aerodynamic center from the CG");
        for (rw, pt) in ac.rows.iter().zip(&p.points) {
            assert_printed(&rw[0], pt.alpha_deg, "alpha");
            if let Some(c) = pt.aerodynamic_center {
                assert_printed(&rw[1 + 2 * k], c.x_ft, "x_ac");
                assert_printed(&rw[2 + 2 * k], c.z_ft, "z_ac");
            }
        }
    }

    // The energy sweep on the default grid.
    let sweep = table(&md, "Energy sweep");
    for (k, g) in gliders.iter().enumerate() {
        let s = tools::sweep_with(g, &Default::default(), &Default::default()).unwrap();
        assert_printed(
            &row(sweep, "best energy [ft-lbf]")[k],
            s.best.energy_ft_lbf,
            "best E",
        );
        assert_eq!(
            row(sweep, "best range [ft]")[k],
            format!("{:.2}", s.best.range_ft)
        );
        assert_printed(
            &row(sweep, "robust energy [ft-lbf]")[k],
            s.robust.expect("a robust energy").energy_ft_lbf,
            "robust E",
        );
    }
}

#[test]
fn the_command_writes_the_report_and_replaces_only_its_own_files() {
    let repo = common::repo();
    let base = repo.join(BASELINE);
    let new = repo.join(DESIGN);
    let run = |dir: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_glidersim"))
            .args(["report"])
            .arg(&base)
            .arg(&new)
            .arg("-o")
            .arg(dir)
            .output()
            .unwrap()
    };
    let root = common::temp_dir("cli");

    // A new folder (created), then the same folder again: the second run replaces the first
    // run's files, byte for byte the same (the analyses are deterministic).
    let dir = root.join("a").join("report");
    let out = run(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("report written to"), "{stdout}");
    let first = read(&dir, "report.md");
    let (library, _) = shared();
    let lib_md = glidersim::io::render_report(library).unwrap().markdown;
    // The CLI writes the library's report.
    assert_eq!(first, lib_md);
    let out = run(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(read(&dir, "report.md"), first);

    // A file the report did not write is kept, and the run fails naming it, before any work.
    let foreign = root.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("report.md"), "my notes\n").unwrap();
    let out = run(&foreign);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("report.md") && err.contains("not written by glidersim report"),
        "{err}"
    );
    assert_eq!(read(&foreign, "report.md"), "my notes\n");
    assert_eq!(
        std::fs::read_dir(&foreign).unwrap().count(),
        1,
        "nothing else written"
    );

    // A folder or a symbolic link in place of a figure: refused, and nothing written (all or
    // none), so the documents do not link a figure that is not there.
    for (tag, make) in [
        (
            "folder",
            (|p: &Path| std::fs::create_dir(p).unwrap()) as fn(&Path),
        ),
        ("link", |p: &Path| {
            std::os::unix::fs::symlink("/dev/null", p).unwrap()
        }),
    ] {
        let d = root.join(tag);
        std::fs::create_dir_all(&d).unwrap();
        make(&d.join("eigenvalues.svg"));
        let out = run(&d);
        assert!(!out.status.success(), "{tag}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("eigenvalues.svg"), "{tag}: {err}");
        assert!(std::fs::read_dir(&d).unwrap().count() == 1, "{tag}");
    }
    // An input file is never an output: a glider saved as `report.md` in the output folder.
    let d = root.join("input");
    std::fs::create_dir_all(&d).unwrap();
    let input = d.join("report.md");
    std::fs::copy(&base, &input).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .args(["report"])
        .arg(&input)
        .arg(&new)
        .arg("-o")
        .arg(&d)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("input file"), "{err}");
    assert_eq!(
        std::fs::read(&input).unwrap(),
        std::fs::read(&base).unwrap()
    );
    let _ = std::fs::remove_dir_all(&root);
}
