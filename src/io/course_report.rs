//! The course report (handout IV.B, items 2-13) of a baseline and a new glider, rendered from
//! [`crate::tools::Report`] as one Markdown file, one self-contained HTML page (the figures
//! inlined) and the SVG figures beside them.
//!
//! Both documents are rendered from the same list of blocks (headings, paragraphs, tables,
//! figures), so they carry the same sections, tables and numbers. Every file written carries
//! [`REPORT_MARKER`]: an existing file in the output folder is replaced only when it is a
//! regular file with that marker (a previous report), never anything else.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::output::{check_outputs, create_dir, OutputBatch};
use crate::io::plot;
use crate::linear::{ModalAnalysis, ModeName, ModeReport};
use crate::tools::{GliderData, Report, Role};

/// The comment every file of a report carries (first line of the Markdown and the HTML, just
/// inside the root element of each SVG).
pub const REPORT_MARKER: &str = "<!-- written by glidersim report -->";

/// How far into an existing file the marker is looked for [bytes].
const MARKER_WINDOW: usize = 4096;

/// The Markdown and HTML file names in the report folder.
pub const REPORT_MARKDOWN: &str = "report.md";
pub const REPORT_HTML: &str = "report.html";

/// A rendered report: the two documents and the figures as (file name, SVG text).
#[derive(Debug, Clone)]
pub struct RenderedReport {
    pub markdown: String,
    pub html: String,
    pub figures: Vec<(String, String)>,
}

/// One table: caption, header and rows of already formatted cells.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    caption: String,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq)]
enum Block {
    Title(String),
    Section(String),
    Subsection(String),
    Paragraph(String),
    Table(Table),
    /// A figure file of the report and its caption.
    Figure {
        file: String,
        caption: String,
    },
}

/// Formatting of numbers: fixed decimals without a negative zero.
fn fixed(x: f64, decimals: usize) -> String {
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
fn sig(x: f64, digits: usize) -> String {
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
fn inertia(x: f64) -> String {
    if x.abs() < INERTIA_ROUNDOFF {
        "0".into()
    } else {
        sig(x, 5)
    }
}

/// Below this an inertia is round-off [slug ft^2]: the smallest physical product of the
/// shipped designs is 2.6e-8 (a fin's Ixz), the round-off of symmetric ones about 1e-21.
const INERTIA_ROUNDOFF: f64 = 1e-15;

fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map(f).unwrap_or_else(|| "n/a".into())
}

fn yes_no(b: bool) -> String {
    if b { "yes" } else { "no" }.into()
}

fn level_text(level: Option<u8>) -> String {
    match level {
        Some(l) if l <= 3 => format!("Level {l}"),
        Some(_) => "worse than Level 3".into(),
        None => "not assessed".into(),
    }
}

/// The legend name of a glider on the shared figures.
fn legend(g: &GliderData) -> String {
    g.role.label().to_string()
}

fn file_key(role: Role) -> &'static str {
    match role {
        Role::Baseline => "baseline",
        Role::NewGlider => "new_glider",
    }
}

/// Markdown text: characters that would start markup inside a line are escaped (`|` of a
/// table cell, emphasis, code, an HTML tag); brackets without a link target stay literal.
fn md_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        let tag = c == '<'
            && chars
                .peek()
                .is_some_and(|n| n.is_ascii_alphabetic() || matches!(n, '/' | '!' | '?'));
        if matches!(c, '\\' | '|' | '*' | '`') || tag {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// The SVG with the report marker just inside its root element.
fn mark_svg(svg: &str) -> String {
    match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
    {
        Some(k) => format!("{}\n{REPORT_MARKER}{}", &svg[..k], &svg[k..]),
        None => svg.to_string(),
    }
}

/// The SVG element alone, for inlining in HTML (no XML declaration or doctype).
fn inline_svg(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..])
}

struct Doc {
    blocks: Vec<Block>,
    figures: Vec<(String, String)>,
}

impl Doc {
    fn section(&mut self, title: &str) {
        self.blocks.push(Block::Section(title.into()));
    }
    fn subsection(&mut self, title: &str) {
        self.blocks.push(Block::Subsection(title.into()));
    }
    fn para(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Paragraph(text.into()));
    }
    fn table(&mut self, caption: &str, header: &[&str], rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table(Table {
            caption: caption.into(),
            header: header.iter().map(|h| h.to_string()).collect(),
            rows,
        }));
    }
    fn figure(&mut self, file: &str, svg: String, caption: &str) {
        self.figures.push((file.to_string(), mark_svg(&svg)));
        self.blocks.push(Block::Figure {
            file: file.to_string(),
            caption: caption.into(),
        });
    }
}

/// One row of a two-glider table: its label and how to print a glider's cell.
type Row<'a> = (&'a str, &'a dyn Fn(&GliderData) -> String);

/// Two-glider table rows: a label and one cell per glider.
fn rows2(r: &Report, items: &[Row]) -> Vec<Vec<String>> {
    items
        .iter()
        .map(|(label, f)| {
            let mut row = vec![label.to_string()];
            row.extend(r.gliders().iter().map(|g| f(g)));
            row
        })
        .collect()
}

fn header2<'a>(first: &'a str, r: &'a Report) -> Vec<&'a str> {
    let mut h = vec![first];
    h.extend(r.gliders().iter().map(|g| g.role.label()));
    h
}

/// Render the report.
pub fn render_report(r: &Report) -> Result<RenderedReport> {
    let mut doc = Doc {
        blocks: Vec::new(),
        figures: Vec::new(),
    };
    doc.blocks.push(Block::Title(format!(
        "Glider report: {} against {}",
        r.baseline.glider.name, r.new_glider.glider.name
    )));
    doc.para(format!(
        "Written by glidersim {} (`glidersim report`) from {} (baseline) and {} (new glider), for the course report of handout IV.B, items 2 to 13. Each section below is one report item; an item the files do not support says so.",
        env!("CARGO_PKG_VERSION"),
        r.baseline.file.display(),
        r.new_glider.file.display()
    ));
    overview(&mut doc, r);
    geometry(&mut doc, r);
    mass(&mut doc, r);
    planform(&mut doc, r);
    structure(&mut doc, r);
    trim(&mut doc, r);
    doc.section("7. Design process");
    doc.para("Not in the files: describe the design process in the text (for example the design steps A4-A13 and the optimization that produced the design).");
    performance(&mut doc, r)?;
    aero_center(&mut doc, r)?;
    speeds(&mut doc, r);
    eigenvalues(&mut doc, r)?;
    cap(&mut doc, r);
    handling(&mut doc, r);
    flights(&mut doc, r)?;
    sweeps(&mut doc, r)?;
    Ok(RenderedReport {
        markdown: markdown(&doc.blocks),
        html: html(&doc.blocks, &doc.figures),
        figures: doc.figures,
    })
}

fn kind(g: &GliderData) -> &'static str {
    if g.design.is_some() {
        "design file (geometry and materials; derivatives by the lifting line)"
    } else {
        "course JSON (derivatives only)"
    }
}

fn overview(doc: &mut Doc, r: &Report) {
    doc.section("Gliders compared");
    let rows = rows2(
        r,
        &[
            ("name", &|g| g.glider.name.clone()),
            ("file", &|g| g.file.display().to_string()),
            ("kind", &|g| kind(g).to_string()),
            ("analysis density [slug/ft^3]", &|g| {
                sig(g.density.density, 6)
            }),
            ("density source", &|g| g.density.source.clone()),
            ("ground altitude [ft]", &|g| {
                fixed(g.glider.simulation.ground_altitude, 1)
            }),
        ],
    );
    doc.table("The two gliders", &header2("", r), rows);
    for g in r.gliders() {
        for w in &g.glider.warnings {
            doc.para(format!("{} warning: {w}", g.role.label()));
        }
    }
}

fn deg(x: f64) -> String {
    fixed(x.to_degrees(), 3)
}

fn geometry(doc: &mut Doc, r: &Report) {
    doc.section("2. Geometry");
    let rows = rows2(
        r,
        &[
            ("reference area S [ft^2]", &|g| sig(g.glider.wing_area, 6)),
            ("reference span b [ft]", &|g| sig(g.glider.wing_span, 6)),
            ("mean chord c = S/b [ft]", &|g| {
                sig(g.glider.mean_chord(), 6)
            }),
            ("aspect ratio b^2/S", &|g| sig(g.glider.aspect_ratio(), 5)),
        ],
    );
    doc.table("Reference geometry", &header2("quantity", r), rows);
    for g in r.gliders() {
        let Some(d) = &g.design else {
            doc.para(format!(
                "{} ({}): a course JSON carries no geometry beyond the reference area and span.",
                g.role.label(),
                g.glider.name
            ));
            continue;
        };
        doc.subsection(&format!("{}: {}", g.role.label(), d.design.name));
        let surfaces = d
            .design
            .surfaces
            .iter()
            .map(|s| {
                vec![
                    s.name.clone(),
                    if s.side == crate::design::Side::Both {
                        "both".into()
                    } else {
                        "one (fin)".into()
                    },
                    yes_no(s.is_main),
                    fixed(s.root_quarter_chord[0], 4),
                    fixed(s.root_quarter_chord[1], 4),
                    fixed(s.root_quarter_chord[2], 4),
                    deg(s.mounting_angle),
                ]
            })
            .collect();
        doc.table(
            &format!("{}: lifting surfaces", g.role.label()),
            &[
                "surface",
                "sides",
                "main wing",
                "root quarter chord x [ft]",
                "y [ft]",
                "z [ft]",
                "mounting angle [deg]",
            ],
            surfaces,
        );
        let mut sections = Vec::new();
        for s in &d.design.surfaces {
            for (k, x) in s.sections.iter().enumerate() {
                sections.push(vec![
                    s.name.clone(),
                    (k + 1).to_string(),
                    fixed(x.span, 4),
                    fixed(x.root_chord, 4),
                    fixed(x.tip_chord, 4),
                    deg(x.sweep),
                    deg(x.dihedral),
                    deg(x.root_twist),
                    deg(x.tip_twist),
                    match x.airfoil {
                        crate::design::Airfoil::Naca2412 => "NACA 2412".into(),
                        crate::design::Airfoil::Naca0012 => "NACA 0012".into(),
                    },
                ]);
            }
        }
        doc.table(
            &format!(
                "{}: hot-wire sections, root to tip (span of one side)",
                g.role.label()
            ),
            &[
                "surface",
                "section",
                "span [ft]",
                "root chord [ft]",
                "tip chord [ft]",
                "sweep [deg]",
                "dihedral [deg]",
                "root twist [deg]",
                "tip twist [deg]",
                "airfoil",
            ],
            sections,
        );
        let t = &d.design.tube;
        let b = &d.design.ballast;
        doc.table(
            &format!("{}: fuselage tube and ballast washer", g.role.label()),
            &[
                "part",
                "length or thickness [ft]",
                "aft end x [ft]",
                "fore end x [ft]",
                "outer diameter [in]",
                "inner diameter [in]",
            ],
            vec![
                vec![
                    "carbon tube".into(),
                    fixed(t.length, 4),
                    fixed(t.aft_end_x, 4),
                    fixed(t.aft_end_x + t.length, 4),
                    fixed(12.0 * crate::design::mass::TUBE_OUTER_DIAMETER, 4),
                    fixed(12.0 * crate::design::mass::TUBE_INNER_DIAMETER, 4),
                ],
                vec![
                    "tungsten ballast".into(),
                    fixed(b.thickness, 4),
                    fixed(b.aft_face_x, 4),
                    fixed(b.aft_face_x + b.thickness, 4),
                    fixed(12.0 * b.outer_diameter, 4),
                    fixed(12.0 * crate::design::mass::BALLAST_INNER_DIAMETER, 4),
                ],
            ],
        );
    }
}

/// Weight, CG and inertia of a glider: the design's total, else the course file's.
struct MassRow {
    weight: f64,
    cg: Option<[f64; 3]>,
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz (course sign convention).
    inertia: [f64; 6],
}

fn mass_of(g: &GliderData) -> MassRow {
    match &g.design {
        Some(d) => {
            let t = &d.derived.total;
            MassRow {
                weight: t.weight_lbf,
                cg: Some(t.cg_ft),
                inertia: [
                    t.ixx_slug_ft2,
                    t.iyy_slug_ft2,
                    t.izz_slug_ft2,
                    t.ixy_slug_ft2,
                    t.ixz_slug_ft2,
                    t.iyz_slug_ft2,
                ],
            }
        }
        None => {
            let m = &g.glider.mass;
            MassRow {
                weight: m.weight,
                cg: None,
                inertia: [m.ixx, m.iyy, m.izz, m.ixy, m.ixz, m.iyz],
            }
        }
    }
}

fn mass(doc: &mut Doc, r: &Report) {
    doc.section("3. Mass properties");
    doc.para("Body axes x forward, y right, z down; inertias about the CG; products Ixy = integral of x y dm (the course sign convention, so -Ixy sits in the tensor). A course JSON gives the totals about its CG without the CG position or the parts.");
    let w = |f: fn(&MassRow) -> String| move |g: &GliderData| f(&mass_of(g));
    let rows = rows2(
        r,
        &[
            ("weight W [lbf]", &w(|m| fixed(m.weight, 6))),
            ("fuselage weight, tube + ballast [lbf]", &|g| {
                opt(g.design.as_ref().map(|d| d.fuselage_weight_lbf), |x| {
                    fixed(x, 6)
                })
            }),
            (
                "CG x [ft]",
                &w(|m| opt(m.cg.map(|c| c[0]), |x| fixed(x, 5))),
            ),
            (
                "CG y [ft]",
                &w(|m| opt(m.cg.map(|c| c[1]), |x| fixed(x, 5))),
            ),
            (
                "CG z [ft]",
                &w(|m| opt(m.cg.map(|c| c[2]), |x| fixed(x, 5))),
            ),
            ("Ixx [slug ft^2]", &w(|m| inertia(m.inertia[0]))),
            ("Iyy [slug ft^2]", &w(|m| inertia(m.inertia[1]))),
            ("Izz [slug ft^2]", &w(|m| inertia(m.inertia[2]))),
            ("Ixy [slug ft^2]", &w(|m| inertia(m.inertia[3]))),
            ("Ixz [slug ft^2]", &w(|m| inertia(m.inertia[4]))),
            ("Iyz [slug ft^2]", &w(|m| inertia(m.inertia[5]))),
        ],
    );
    doc.table("Total mass properties", &header2("quantity", r), rows);
    for g in r.gliders() {
        let m = mass_of(g);
        let [ixx, iyy, izz, ixy, ixz, iyz] = m.inertia;
        let row = |name: &str, a: f64, b: f64, c: f64| {
            vec![name.to_string(), inertia(a), inertia(b), inertia(c)]
        };
        doc.table(
            &format!(
                "{}: inertia tensor about the CG [slug ft^2]",
                g.role.label()
            ),
            &["", "x", "y", "z"],
            vec![
                row("x", ixx, -ixy, -ixz),
                row("y", -ixy, iyy, -iyz),
                row("z", -ixz, -iyz, izz),
            ],
        );
    }
    for g in r.gliders() {
        let Some(d) = &g.design else {
            doc.para(format!(
                "{}: per-part mass properties need a design file; the course JSON has the totals only.",
                g.role.label()
            ));
            continue;
        };
        let part = |p: &crate::design::PartReport| {
            vec![
                p.name.clone(),
                fixed(p.weight_lbf, 6),
                fixed(p.cg_ft[0], 5),
                fixed(p.cg_ft[1], 5),
                fixed(p.cg_ft[2], 5),
                inertia(p.ixx_slug_ft2),
                inertia(p.iyy_slug_ft2),
                inertia(p.izz_slug_ft2),
                inertia(p.ixy_slug_ft2),
                inertia(p.ixz_slug_ft2),
                inertia(p.iyz_slug_ft2),
            ]
        };
        let mut rows: Vec<Vec<String>> = d.derived.parts.iter().map(part).collect();
        rows.push(part(&d.derived.total));
        doc.table(
            &format!(
                "{}: mass properties per part, each about its own CG (total about the glider's CG)",
                g.role.label()
            ),
            &[
                "part",
                "weight [lbf]",
                "CG x [ft]",
                "CG y [ft]",
                "CG z [ft]",
                "Ixx [slug ft^2]",
                "Iyy [slug ft^2]",
                "Izz [slug ft^2]",
                "Ixy [slug ft^2]",
                "Ixz [slug ft^2]",
                "Iyz [slug ft^2]",
            ],
            rows,
        );
    }
}

fn planform(doc: &mut Doc, r: &Report) {
    doc.section("4. Planform areas");
    for g in r.gliders() {
        let Some(d) = &g.design else {
            doc.para(format!(
                "{}: a course JSON gives only the main wing's reference area ({} ft^2), not the other surfaces.",
                g.role.label(),
                sig(g.glider.wing_area, 6)
            ));
            continue;
        };
        let mut rows: Vec<Vec<String>> = d
            .planform
            .iter()
            .map(|p| {
                vec![
                    p.surface.clone(),
                    if p.both_sides { "both" } else { "one" }.into(),
                    fixed(p.span_ft, 4),
                    fixed(p.area_ft2, 4),
                ]
            })
            .collect();
        let limit = crate::design::FOAM_SHEET_AREA;
        rows.push(vec![
            "total".into(),
            String::new(),
            String::new(),
            fixed(d.total_area_ft2, 4),
        ]);
        rows.push(vec![
            "foam sheet (rule I.A)".into(),
            String::new(),
            String::new(),
            fixed(limit, 4),
        ]);
        doc.table(
            &format!(
                "{}: planform area of each lifting surface (margin {} ft^2: {})",
                g.role.label(),
                fixed(limit - d.total_area_ft2, 4),
                if d.total_area_ft2 <= limit {
                    "within the 9 ft^2 sheet"
                } else {
                    "over the 9 ft^2 sheet"
                }
            ),
            &["surface", "sides", "span [ft]", "area [ft^2]"],
            rows,
        );
    }
}

fn structure(doc: &mut Doc, r: &Report) {
    doc.section("5. Structural check (Eq. 1)");
    doc.para("Handout Eq. 1 for the main wing and the horizontal tails: R_A <= 16 (t/c) sigma_max W_w / (21 W_f b gamma), with W_w the surface's weight, W_f the fuselage (tube and ballast) weight, sigma_max and gamma the EPS foam's maximum stress and specific weight.");
    for g in r.gliders() {
        let Some(d) = &g.design else {
            doc.para(format!(
                "{}: a course JSON has no surface weights or airfoils; Eq. 1 needs a design file.",
                g.role.label()
            ));
            continue;
        };
        let rows = d
            .structural
            .iter()
            .map(|s| {
                vec![
                    s.surface.clone(),
                    fixed(s.thickness, 3),
                    fixed(s.max_stress_lbf_ft2, 1),
                    fixed(s.specific_weight_lbf_ft3, 3),
                    fixed(s.surface_weight_lbf, 6),
                    fixed(s.fuselage_weight_lbf, 6),
                    fixed(s.span_ft, 4),
                    fixed(s.aspect_ratio, 3),
                    fixed(s.limit, 3),
                    fixed(s.margin(), 3),
                    if s.margin() >= 0.0 {
                        "sound"
                    } else {
                        "too slender"
                    }
                    .into(),
                ]
            })
            .collect();
        doc.table(
            &format!("{}: Eq. 1 per surface", g.role.label()),
            &[
                "surface",
                "t/c",
                "sigma_max [lbf/ft^2]",
                "gamma [lbf/ft^3]",
                "W_w [lbf]",
                "W_f [lbf]",
                "b [ft]",
                "R_A",
                "limit",
                "margin",
                "result",
            ],
            rows,
        );
    }
}

fn trim(doc: &mut Doc, r: &Report) {
    doc.section("6. Trim state");
    doc.para("The steady glide of the nonlinear model (Newton on the force and moment equations, no thrust) at the launch altitude and the analysis density, out of ground effect; for design files also the design's trim of the linear model (Cm = 0, lift = weight); and the course linear model's reference condition (alpha = 0, CL = CL0) that the modes and Table 1 use.");
    let t = |f: fn(&crate::sim::Trim) -> String| {
        move |g: &GliderData| match &g.trim {
            Ok(t) => f(t),
            Err(_) => "n/a".into(),
        }
    };
    let dt = |f: fn(&crate::design::DesignReport) -> Option<f64>, p: usize| {
        move |g: &GliderData| {
            opt(g.design.as_ref().and_then(|d| f(&d.derived)), |x| {
                fixed(x, p)
            })
        }
    };
    let rows = rows2(
        r,
        &[
            ("glide trim: angle of attack [deg]", &t(|t| deg(t.alpha))),
            ("glide trim: CL", &t(|t| fixed(t.cl, 4))),
            ("glide trim: CD", &t(|t| fixed(t.cd, 5))),
            ("glide trim: airspeed [ft/s]", &t(|t| fixed(t.airspeed, 3))),
            ("glide trim: flight path angle [deg]", &t(|t| deg(t.gamma))),
            ("glide trim: pitch attitude [deg]", &t(|t| deg(t.theta))),
            ("glide trim: L/D", &t(|t| fixed(t.cl / t.cd, 3))),
            ("glide trim: altitude [ft]", &t(|t| fixed(t.altitude, 1))),
            (
                "design trim (Cm = 0): angle of attack [deg]",
                &dt(|d| d.trim_alpha_deg, 3),
            ),
            ("design trim (Cm = 0): CL", &dt(|d| d.trim_cl, 4)),
            (
                "design trim (Cm = 0): airspeed [ft/s]",
                &dt(|d| d.trim_airspeed_ft_s, 3),
            ),
            ("linear-model reference: CL0", &|g| {
                fixed(g.glider.aero.lift.cl0, 4)
            }),
            ("linear-model reference: V0 [ft/s]", &|g| match &g.modes {
                Ok(m) => fixed(m.v0_ft_s, 3),
                Err(_) => "n/a".into(),
            }),
        ],
    );
    doc.table("Trim state", &header2("quantity", r), rows);
    for g in r.gliders() {
        if let Err(e) = &g.trim {
            doc.para(format!("{}: no glide trim: {e}", g.role.label()));
        }
    }
}

/// The polar reports with the role as the name, for the figures' legends.
fn named_polars(r: &Report) -> Vec<crate::tools::PolarReport> {
    r.gliders()
        .iter()
        .map(|g| crate::tools::PolarReport {
            name: legend(g),
            ..g.polar.clone()
        })
        .collect()
}

fn performance(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("8. Performance against velocity");
    let (a0, a1, da) = r.options.alpha_deg;
    doc.para(format!(
        "Steady flight with lift equal to weight at angles of attack from {} to {} deg in steps of {} deg, at each glider's analysis density, stall blend included, out of ground effect. The lift, drag and moment curves come first (handout A17), then the report item 8 quantities against the velocity for lift = weight, sqrt(2 W / (rho S CL)), which points with CL <= 0 do not have.",
        fixed(a0, 1), fixed(a1, 1), fixed(da, 1)
    ));
    let polars = named_polars(r);
    for q in plot::polar_quantities() {
        let svg = plot::polar_plot_svg(&polars, &q)?;
        let against = match q.x {
            plot::PolarAxis::Velocity => "against velocity",
            plot::PolarAxis::Alpha => "against angle of attack",
            plot::PolarAxis::Lift => "against lift coefficient (the drag polar)",
        };
        doc.figure(
            &format!("polar_{}.svg", q.key),
            svg,
            &format!("{} {against}, both gliders", q.label),
        );
    }
    // The course model's roll and yaw stability derivatives do not change with alpha: a
    // figure of them would be a flat line, so they are tabulated.
    let first = |g: &GliderData, f: fn(&crate::tools::polar::PolarPoint) -> f64| {
        opt(g.polar.points.first().map(f), |x| sig(x, 5))
    };
    let rows = rows2(
        r,
        &[
            ("roll stability Cl_beta [1/rad]", &|g| {
                first(g, |p| p.cl_beta)
            }),
            ("yaw stability Cn_beta [1/rad]", &|g| {
                first(g, |p| p.cn_beta)
            }),
        ],
    );
    doc.table(
        "Roll and yaw stability derivatives (the same at every angle of attack in the course model)",
        &header2("quantity", r),
        rows,
    );
    Ok(())
}

fn aero_center(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("9. Locus of aerodynamic centers");
    let has = |g: &GliderData| {
        g.polar
            .points
            .iter()
            .any(|p| p.aerodynamic_center.is_some())
    };
    if !r.gliders().iter().any(|g| has(g)) {
        doc.para("Not available: the polar of these files has no aerodynamic center.");
        return Ok(());
    }
    doc.para("The point of the body x-z plane about which the pitching moment does not change with angle of attack, from the CG (x forward, z down) [ft].");
    let svg = plot::aero_center_plot_svg(&named_polars(r))?;
    doc.figure(
        "aero_center.svg",
        svg,
        "Aerodynamic center x and z from the CG against angle of attack, both gliders",
    );
    let mut rows = Vec::new();
    for (i, p) in r.baseline.polar.points.iter().enumerate() {
        let mut row = vec![fixed(p.alpha_deg, 2)];
        for g in r.gliders() {
            let ac = g.polar.points.get(i).and_then(|q| q.aerodynamic_center);
            row.push(opt(ac.map(|a| a.x_ft), |x| fixed(x, 5)));
            row.push(opt(ac.map(|a| a.z_ft), |x| fixed(x, 5)));
        }
        rows.push(row);
    }
    let [b, n] = r.gliders().map(|g| g.role.label());
    let hb = [format!("{b} x_ac [ft]"), format!("{b} z_ac [ft]")];
    let hn = [format!("{n} x_ac [ft]"), format!("{n} z_ac [ft]")];
    doc.table(
        "Aerodynamic center from the CG against angle of attack",
        &["alpha [deg]", &hb[0], &hb[1], &hn[0], &hn[1]],
        rows,
    );
    Ok(())
}

fn speeds(doc: &mut Doc, r: &Report) {
    doc.section("10. Stall, minimum-drag and minimum-power speeds");
    doc.para("V_min = sqrt(2 W / (rho S CLmax)); the fitted drag polar CD = CD0 + CD1 CL + CD2 CL^2 gives V_MD at CL_MD = sqrt(CD0/CD2) and V_MDV at CL_MDV = 1/x with 3 CD0 x^2 + CD1 x - CD2 = 0 (CL_MDV = sqrt(3 CD0/CD2) when CD1 = 0); each speed is sqrt(2 W / (rho S CL)).");
    let p = |f: fn(&crate::tools::PolarReport) -> Option<f64>, digits: usize| {
        move |g: &GliderData| opt(f(&g.polar), |x| sig(x, digits))
    };
    let rows = rows2(
        r,
        &[
            ("weight W [lbf]", &|g| fixed(g.glider.mass.weight, 6)),
            ("reference area S [ft^2]", &|g| sig(g.glider.wing_area, 6)),
            ("density rho [slug/ft^3]", &|g| {
                sig(g.polar.density_slug_ft3, 6)
            }),
            ("CLmax", &p(|p| p.stall_speed.as_ref().map(|s| s.cl_max), 5)),
            ("CD0", &p(|p| p.drag_polar.as_ref().map(|d| d.cd0), 5)),
            ("CD1", &p(|p| p.drag_polar.as_ref().map(|d| d.cd1), 5)),
            ("CD2", &p(|p| p.drag_polar.as_ref().map(|d| d.cd2), 5)),
            (
                "Oswald efficiency e",
                &p(|p| p.drag_polar.as_ref().map(|d| d.oswald_efficiency), 4),
            ),
            (
                "stall speed V_min [ft/s]",
                &p(|p| p.stall_speed.as_ref().map(|s| s.velocity_ft_s), 5),
            ),
            ("CL_MD", &p(|p| p.min_drag.map(|s| s.cl), 5)),
            (
                "minimum-drag speed V_MD [ft/s]",
                &p(|p| p.min_drag.map(|s| s.velocity_ft_s), 5),
            ),
            ("CL_MDV", &p(|p| p.min_power.map(|s| s.cl), 5)),
            (
                "minimum-power speed V_MDV [ft/s]",
                &p(|p| p.min_power.map(|s| s.velocity_ft_s), 5),
            ),
            (
                "best glide ratio L/D",
                &p(|p| p.best_glide.map(|o| o.value), 5),
            ),
            (
                "speed of best glide [ft/s]",
                &p(|p| p.best_glide.map(|o| o.velocity_ft_s), 5),
            ),
            (
                "minimum sink rate [ft/s]",
                &p(|p| p.min_sink.map(|o| o.value), 5),
            ),
            (
                "speed of minimum sink [ft/s]",
                &p(|p| p.min_sink.map(|o| o.velocity_ft_s), 5),
            ),
        ],
    );
    doc.table(
        "Characteristic speeds and the parameters they use",
        &header2("quantity", r),
        rows,
    );
    for g in r.gliders() {
        if let Some(s) = &g.polar.stall_speed {
            doc.para(format!("{}: CLmax is {}.", g.role.label(), s.source));
        }
        if let Some(d) = &g.polar.drag_polar {
            doc.para(format!(
                "{}: drag polar fitted over the {} (CL {} to {}, largest residual {}).",
                g.role.label(),
                d.fitted,
                fixed(d.cl_min, 3),
                fixed(d.cl_max, 3),
                sig(d.max_residual, 2)
            ));
        }
    }
}

/// The five modes of the handout, in its order, and the name of each row.
const HANDOUT_MODES: [(&str, ModeName); 5] = [
    ("Short-Period", ModeName::ShortPeriod),
    ("Phugoid", ModeName::Phugoid),
    ("Roll", ModeName::Roll),
    ("Spiral", ModeName::Spiral),
    ("Dutch Roll", ModeName::DutchRoll),
];

/// The mode of that name, or the coupled roll-spiral mode standing in for roll or spiral.
fn find_mode(a: &ModalAnalysis, name: ModeName) -> Option<&ModeReport> {
    let all = || a.longitudinal.modes.iter().chain(&a.lateral.modes);
    all().find(|m| m.name == name).or_else(|| {
        matches!(name, ModeName::Roll | ModeName::Spiral)
            .then(|| all().find(|m| m.name == ModeName::RollSpiral))
            .flatten()
    })
}

fn complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        sig(re, 5)
    } else {
        format!(
            "{} {} {}i",
            sig(re, 5),
            if im < 0.0 { "-" } else { "+" },
            sig(im.abs(), 5)
        )
    }
}

fn named_modes(r: &Report) -> Vec<ModalAnalysis> {
    r.gliders()
        .iter()
        .filter_map(|g| {
            g.modes.as_ref().ok().map(|m| ModalAnalysis {
                name: legend(g),
                ..m.clone()
            })
        })
        .collect()
}

fn eigenvalues(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("11. Dimensional eigenvalues");
    for g in r.gliders() {
        if let Err(e) = &g.modes {
            doc.para(format!("{}: no modal analysis: {e}", g.role.label()));
        }
    }
    let analyses = named_modes(r);
    if analyses.is_empty() {
        return Ok(());
    }
    doc.para("The course's linearized model about its reference condition (level flight at CL0, V0 = sqrt(2 W / (rho S CL0)), the file's Cm0), solved as the generalized eigenproblem A x = lambda B x; dimensional eigenvalues [1/s].");
    doc.figure(
        "eigenvalues.svg",
        plot::eigenvalue_plot_svg(&analyses)?,
        "Dimensional eigenvalues of the short period, phugoid, roll, spiral and Dutch roll, both gliders",
    );
    let mut rows = Vec::new();
    for (row_name, name) in HANDOUT_MODES {
        for g in r.gliders() {
            let Ok(a) = &g.modes else { continue };
            let Some(m) = find_mode(a, name) else {
                rows.push(vec![
                    row_name.into(),
                    g.role.label().into(),
                    "not found".into(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                ]);
                continue;
            };
            let p = &m.properties;
            let lambdas = m
                .eigenvalues_per_s
                .iter()
                .filter(|l| l.im >= 0.0)
                .map(|l| {
                    if l.im > 0.0 {
                        format!("{} +/- {}i", sig(l.re, 5), sig(l.im, 5))
                    } else {
                        complex(l.re, 0.0)
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            let time = match (p.time_to_99_percent_s, p.doubling_time_s) {
                (Some(t), _) => format!("{} (99% damping)", sig(t, 4)),
                (None, Some(t)) => format!("{} (doubling)", sig(t, 4)),
                _ => "n/a".into(),
            };
            rows.push(vec![
                if m.name == name {
                    row_name.to_string()
                } else {
                    format!("{row_name} ({})", m.label)
                },
                g.role.label().into(),
                lambdas,
                sig(p.damping_rate_per_s, 5),
                time,
                opt(p.damped_frequency_rad_s, |x| sig(x, 5)),
                opt(p.period_s, |x| sig(x, 5)),
                opt(m.damping_ratio, |x| sig(x, 4)),
                opt(m.natural_frequency_rad_s, |x| sig(x, 5)),
            ]);
        }
    }
    doc.table(
        "Modes of both gliders (damping rate sigma = -Re lambda of the pair, or of the slower root of an overdamped mode)",
        &[
            "mode",
            "glider",
            "eigenvalues [1/s]",
            "damping rate [1/s]",
            "time [s]",
            "damped frequency [rad/s]",
            "period [s]",
            "damping ratio",
            "natural frequency [rad/s]",
        ],
        rows,
    );
    Ok(())
}

fn cap(doc: &mut Doc, r: &Report) {
    doc.section("12. Control anticipation parameter");
    doc.para("CAP = omega_n,sp^2 / (n/alpha), n/alpha = CL_alpha / CL0 [g/rad] (handout A15); MIL-F-8785C Category B: Level 1 from 0.085 to 3.6 1/s^2, Level 2 from 0.038 to 10.");
    let c = |f: fn(&crate::linear::Cap) -> String| {
        move |g: &GliderData| match g.modes.as_ref().ok().and_then(|m| m.cap.as_ref()) {
            Some(c) => f(c),
            None => "n/a".into(),
        }
    };
    let cap_level = |g: &GliderData| {
        let hq = g.modes.as_ref().ok().and_then(|a| {
            find_mode(a, ModeName::ShortPeriod).and_then(|m| m.handling_quality.clone())
        });
        match hq.and_then(|h| {
            h.criteria
                .into_iter()
                .find(|c| c.criterion.starts_with("CAP"))
        }) {
            Some(c) => level_text(c.level),
            None => "n/a".into(),
        }
    };
    let rows = rows2(
        r,
        &[
            (
                "short-period natural frequency omega_n [rad/s]",
                &c(|c| sig(c.natural_frequency_rad_s, 5)),
            ),
            ("n/alpha [g/rad]", &c(|c| sig(c.n_alpha, 5))),
            ("CAP [1/s^2]", &c(|c| sig(c.cap_per_s2, 5))),
            ("CAP level", &cap_level),
        ],
    );
    doc.table(
        "Control anticipation parameter",
        &header2("quantity", r),
        rows,
    );
    for g in r.gliders() {
        if let Some(c) = g.modes.as_ref().ok().and_then(|m| m.cap.as_ref()) {
            doc.para(format!("{}: {}.", g.role.label(), c.note));
        }
    }
}

fn handling(doc: &mut Doc, r: &Report) {
    doc.section("13. Handling qualities (Table 1)");
    let head = |g: &GliderData| {
        let who = match g.role {
            Role::Baseline => "Baseline Glider",
            Role::NewGlider => "New Glider",
        };
        match &g.modes {
            Ok(m) => format!("{who} at Trim (V = {} ft/s)", fixed(m.v0_ft_s, 2)),
            Err(_) => format!("{who} at Trim (no modal analysis)"),
        }
    };
    let [hb, hn] = r.gliders().map(head);
    let quality = |g: &GliderData, name: ModeName| {
        g.modes
            .as_ref()
            .ok()
            .and_then(|a| find_mode(a, name))
            .map(|m| m.handling_quality.clone())
    };
    let rows = HANDOUT_MODES
        .iter()
        .map(|(row_name, name)| {
            let mut row = vec![row_name.to_string()];
            for g in r.gliders() {
                row.push(match quality(g, *name) {
                    Some(Some(h)) => level_text(h.level),
                    Some(None) => "not assessed".into(),
                    None => "mode not found".into(),
                });
            }
            row
        })
        .collect();
    doc.table(
        "Table 1 Handling qualities of both gliders for Category B flight phases (MIL-F-8785C, Class I)",
        &["Mode", &hb, &hn],
        rows,
    );
    let mut rows = Vec::new();
    for (row_name, name) in HANDOUT_MODES {
        for g in r.gliders() {
            let Some(Some(h)) = quality(g, name) else {
                continue;
            };
            for c in &h.criteria {
                rows.push(vec![
                    row_name.to_string(),
                    g.role.label().to_string(),
                    c.criterion.clone(),
                    c.note.clone(),
                    match c.level {
                        Some(_) => level_text(c.level),
                        None => "does not apply".into(),
                    },
                ]);
            }
        }
    }
    doc.table(
        "The criteria behind Table 1: each mode's level is the worst of its criteria",
        &["mode", "glider", "criterion", "value", "level"],
        rows,
    );
}

fn flights(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("Competition flights");
    doc.para("The competition launch (50 ft platform, 0 deg angle of attack and elevation) at each file's launch energy (else the 20 ft-lbf rule maximum), flown by the 6-DOF model to ground contact in calm air.");
    let f = |x: fn(&crate::tools::CompetitionRun) -> String| {
        move |g: &GliderData| match &g.flight {
            Ok(run) => x(run),
            Err(_) => "n/a".into(),
        }
    };
    let rows = rows2(
        r,
        &[
            ("launch energy [ft-lbf]", &f(|c| fixed(c.energy.energy, 4))),
            (
                "energy from",
                &f(|c| match c.energy.source {
                    crate::sim::EnergySource::File => "the file".into(),
                    crate::sim::EnergySource::RuleMaximum => "the 20 ft-lbf rule maximum".into(),
                    crate::sim::EnergySource::Given => "given".into(),
                }),
            ),
            (
                "launch airspeed [ft/s]",
                &f(|c| fixed(c.summary.launch_airspeed_ft_s, 3)),
            ),
            ("range [ft]", &f(|c| fixed(c.summary.range_ft, 2))),
            ("downrange [ft]", &f(|c| fixed(c.summary.downrange_ft, 2))),
            ("crossrange [ft]", &f(|c| fixed(c.summary.crossrange_ft, 2))),
            ("flight time [s]", &f(|c| fixed(c.summary.flight_time_s, 2))),
            (
                "highest point above ground [ft]",
                &f(|c| fixed(c.summary.max_height_agl_ft, 2)),
            ),
            (
                "lowest airspeed [ft/s]",
                &f(|c| fixed(c.summary.min_airspeed_ft_s, 3)),
            ),
            (
                "largest angle of attack [deg]",
                &f(|c| fixed(c.summary.max_alpha_deg, 2)),
            ),
            ("stalled", &f(|c| yes_no(c.summary.stalled))),
            ("looped (flew backwards)", &f(|c| yes_no(c.looped))),
        ],
    );
    doc.table("Competition flights", &header2("quantity", r), rows);
    let mut runs = Vec::new();
    for g in r.gliders() {
        match &g.flight {
            Ok(c) => {
                if c.summary.stalled || c.looped {
                    doc.para(format!(
                        "{}: the flight at {} ft-lbf stalls or loops; the energy sweep below finds the energy of the longest clean flight.",
                        g.role.label(),
                        fixed(c.energy.energy, 3)
                    ));
                }
                runs.push(plot::TrajectoryRun {
                    label: format!("{} ({} ft-lbf)", legend(g), fixed(c.energy.energy, 2)),
                    samples: &c.samples,
                    ground_altitude_ft: g.glider.simulation.ground_altitude,
                });
                match &g.robust_flight {
                    Some(Ok(rc)) => {
                        doc.para(format!(
                            "{}: at the sweep's robust energy {} ft-lbf it flies {} ft in {} s{} (drawn in the figures below too).",
                            g.role.label(),
                            fixed(rc.energy.energy, 3),
                            fixed(rc.summary.range_ft, 2),
                            fixed(rc.summary.flight_time_s, 2),
                            if rc.summary.stalled || rc.looped {
                                ", stalling or looping"
                            } else {
                                " without stalling"
                            }
                        ));
                        runs.push(plot::TrajectoryRun {
                            label: format!(
                                "{} (robust {} ft-lbf)",
                                legend(g),
                                fixed(rc.energy.energy, 2)
                            ),
                            samples: &rc.samples,
                            ground_altitude_ft: g.glider.simulation.ground_altitude,
                        });
                    }
                    Some(Err(e)) => doc.para(format!(
                        "{}: the flight at the sweep's robust energy failed: {e}",
                        g.role.label()
                    )),
                    None => {
                        if matches!(&g.sweep, Ok(sw) if sw.robust.is_none()) {
                            doc.para(format!(
                                "{}: no energy of the sweep flies clean (every one stalls or loops), so no robust energy is recommended.",
                                g.role.label()
                            ));
                        }
                    }
                }
            }
            Err(e) => doc.para(format!(
                "{}: the competition flight failed: {e}",
                g.role.label()
            )),
        }
    }
    if runs.is_empty() {
        return Ok(());
    }
    for (file, svg) in plot::trajectory_plots_svg(&runs)? {
        let what = match file.trim_end_matches(".svg") {
            "height_downrange" => "Height above ground against downrange".to_string(),
            "top_view" => "Top view: crossrange against downrange".to_string(),
            other => format!("{} against time", other.replace('_', " ")),
        };
        doc.figure(&file, svg, &format!("{what}, the competition flights"));
    }
    Ok(())
}

fn sweeps(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("Energy sweep");
    let s = r.options.sweep;
    doc.para(format!(
        "Range against launch energy on the grid {} to {} ft-lbf by {}, the best energy refined by golden section to {} ft-lbf; the cliff is where the flight starts to stall or loop, and the robust energy keeps the margin below it.",
        fixed(s.grid.0, 2), fixed(s.grid.1, 2), fixed(s.grid.2, 2), sig(s.tol, 2)
    ));
    let w = |x: fn(&crate::tools::Sweep) -> String| {
        move |g: &GliderData| match &g.sweep {
            Ok(s) => x(s),
            Err(_) => "n/a".into(),
        }
    };
    let rows = rows2(
        r,
        &[
            (
                "best energy [ft-lbf]",
                &w(|s| fixed(s.best.energy_ft_lbf, 4)),
            ),
            ("best range [ft]", &w(|s| fixed(s.best.range_ft, 2))),
            (
                "flight time at best [s]",
                &w(|s| fixed(s.best.flight_time_s, 2)),
            ),
            (
                "cliff: first stalling energy [ft-lbf]",
                &w(|s| opt(s.cliff.map(|c| c.energy_ft_lbf), |x| fixed(x, 4))),
            ),
            (
                "cliff: last clean energy [ft-lbf]",
                &w(|s| opt(s.cliff.map(|c| c.last_clean_ft_lbf), |x| fixed(x, 4))),
            ),
            (
                "robust energy [ft-lbf]",
                &w(|s| match s.robust {
                    Some(p) => fixed(p.energy_ft_lbf, 4),
                    None => "none: no energy flies clean".into(),
                }),
            ),
            (
                "robust range [ft]",
                &w(|s| opt(s.robust.map(|p| p.range_ft), |x| fixed(x, 2))),
            ),
            ("flights flown", &w(|s| s.flights.to_string())),
            ("failed flights", &w(|s| s.failures.len().to_string())),
        ],
    );
    doc.table("Energy sweep", &header2("quantity", r), rows);
    for g in r.gliders() {
        match &g.sweep {
            Ok(sw) => {
                if let Some(w) = &sw.warning {
                    doc.para(format!("{}: {w}", g.role.label()));
                }
                let named = crate::tools::Sweep {
                    name: format!("{}: {}", g.role.label(), sw.name),
                    ..sw.clone()
                };
                doc.figure(
                    &format!("sweep_{}.svg", file_key(g.role)),
                    plot::sweep_plot_svg(&named)?,
                    &format!(
                        "{}: range and flight time against launch energy",
                        g.role.label()
                    ),
                );
            }
            Err(e) => doc.para(format!("{}: the sweep failed: {e}", g.role.label())),
        }
    }
    Ok(())
}

fn markdown(blocks: &[Block]) -> String {
    let mut s = format!("{REPORT_MARKER}\n\n");
    for b in blocks {
        match b {
            Block::Title(t) => s += &format!("# {}\n\n", md_escape(t)),
            Block::Section(t) => s += &format!("## {}\n\n", md_escape(t)),
            Block::Subsection(t) => s += &format!("### {}\n\n", md_escape(t)),
            Block::Paragraph(t) => s += &format!("{}\n\n", md_paragraph(t)),
            Block::Table(t) => {
                s += &format!("*{}*\n\n", md_escape(&t.caption));
                let row = |cells: &[String]| {
                    let c: Vec<String> = cells.iter().map(|c| md_escape(c)).collect();
                    format!("| {} |\n", c.join(" | "))
                };
                s += &row(&t.header);
                s += &format!("|{}\n", "---|".repeat(t.header.len()));
                for r in &t.rows {
                    s += &row(r);
                }
                s += "\n";
            }
            Block::Figure { file, caption } => {
                s += &format!(
                    "![{}]({file})\n\n*{}*\n\n",
                    // Brackets in the alt text would end it.
                    md_escape(caption).replace('[', "\\[").replace(']', "\\]"),
                    md_escape(caption)
                );
            }
        }
    }
    s
}

/// A paragraph's text with `code` spans kept as code.
fn md_paragraph(t: &str) -> String {
    t.split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                format!("`{part}`")
            } else {
                md_escape(part)
            }
        })
        .collect()
}

fn html_paragraph(t: &str) -> String {
    t.split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                format!("<code>{}</code>", html_escape(part))
            } else {
                html_escape(part)
            }
        })
        .collect()
}

const CSS: &str = "body{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em;color:#222;line-height:1.4}\
h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:1px solid #ccc;margin-top:2em}h3{font-size:1.1em}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}caption{text-align:left;font-style:italic;padding:0.3em 0}\
th,td{border:1px solid #bbb;padding:0.25em 0.6em;vertical-align:top}th{background:#f0f0f0}\
td.num{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:1em 0 2em}figure svg{max-width:100%;height:auto}figcaption{font-style:italic}";

fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok()
}

fn html(blocks: &[Block], figures: &[(String, String)]) -> String {
    let title = blocks
        .iter()
        .find_map(|b| match b {
            Block::Title(t) => Some(t.as_str()),
            _ => None,
        })
        .unwrap_or("glidersim report");
    let mut s = format!(
        "<!DOCTYPE html>\n{REPORT_MARKER}\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n",
        html_escape(title)
    );
    for b in blocks {
        match b {
            Block::Title(t) => s += &format!("<h1>{}</h1>\n", html_escape(t)),
            Block::Section(t) => s += &format!("<h2>{}</h2>\n", html_escape(t)),
            Block::Subsection(t) => s += &format!("<h3>{}</h3>\n", html_escape(t)),
            Block::Paragraph(t) => s += &format!("<p>{}</p>\n", html_paragraph(t)),
            Block::Table(t) => {
                s += &format!(
                    "<table>\n<caption>{}</caption>\n<thead><tr>",
                    html_escape(&t.caption)
                );
                for h in &t.header {
                    s += &format!("<th>{}</th>", html_escape(h));
                }
                s += "</tr></thead>\n<tbody>\n";
                for r in &t.rows {
                    s += "<tr>";
                    for c in r {
                        if is_number(c) {
                            s += &format!("<td class=\"num\">{}</td>", html_escape(c));
                        } else {
                            s += &format!("<td>{}</td>", html_escape(c));
                        }
                    }
                    s += "</tr>\n";
                }
                s += "</tbody>\n</table>\n";
            }
            Block::Figure { file, caption } => {
                let svg = figures
                    .iter()
                    .find(|(f, _)| f == file)
                    .map(|(_, svg)| inline_svg(svg))
                    .unwrap_or("");
                s += &format!(
                    "<figure data-file=\"{}\">\n{svg}\n<figcaption>{}</figcaption>\n</figure>\n",
                    html_escape(file),
                    html_escape(caption)
                );
            }
        }
    }
    s += "</body>\n</html>\n";
    s
}

/// Whether an existing file was written by a report: a regular file whose first bytes hold
/// [`REPORT_MARKER`]. A missing file counts as ours (nothing to lose).
fn ours(path: &Path) -> bool {
    use std::io::Read;
    match std::fs::symlink_metadata(path) {
        Err(_) => true,
        Ok(m) if !m.is_file() => false,
        Ok(_) => {
            let mut head = Vec::new();
            std::fs::File::open(path)
                .and_then(|f| f.take(MARKER_WINDOW as u64).read_to_end(&mut head))
                .is_ok()
                && String::from_utf8_lossy(&head).contains(REPORT_MARKER)
        }
    }
}

/// Check the report's files before writing: [`check_outputs`] (no device, folder, link,
/// input file or duplicate; the folder accepts files), and no existing file that a report
/// did not write.
pub fn check_report_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<()> {
    check_outputs(inputs, outputs)?;
    for p in outputs {
        if !ours(p) {
            return Err(Error::Write {
                file: p.to_path_buf(),
                reason: "exists and was not written by glidersim report; refusing to replace it (remove it or give another folder)".into(),
            });
        }
    }
    Ok(())
}

/// The Markdown and HTML paths of a report folder.
pub fn report_documents(dir: &Path) -> [PathBuf; 2] {
    [dir.join(REPORT_MARKDOWN), dir.join(REPORT_HTML)]
}

/// Render the report and write `dir/report.md`, `dir/report.html` and the figures, all or
/// none (the folder is created). Returns the files written, documents first.
pub fn write_report(r: &Report, dir: &Path, inputs: &[&Path]) -> Result<Vec<PathBuf>> {
    create_dir(dir)?;
    let rendered = render_report(r)?;
    let [md, html] = report_documents(dir);
    let mut files: Vec<(PathBuf, &[u8])> = vec![
        (md, rendered.markdown.as_bytes()),
        (html, rendered.html.as_bytes()),
    ];
    for (name, svg) in &rendered.figures {
        files.push((dir.join(name), svg.as_bytes()));
    }
    let paths: Vec<&Path> = files.iter().map(|(p, _)| p.as_path()).collect();
    check_report_outputs(inputs, &paths)?;
    let mut batch = OutputBatch::new();
    for (p, bytes) in &files {
        batch.write_bytes(p, bytes)?;
    }
    batch.commit()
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
