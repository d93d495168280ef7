//! The gliders compared, their geometry (item 2) and planform areas (item 4).

use super::doc::{header2, rows2, Doc};
use super::format::{deg, fixed, sig, yes_no};
use crate::tools::{DesignData, GliderData, Report};

fn kind(g: &GliderData) -> &'static str {
    if g.design.is_some() {
        "design file (geometry and materials; derivatives by the lifting line)"
    } else {
        "course JSON (derivatives only)"
    }
}

pub(super) fn overview(doc: &mut Doc, r: &Report) {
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

pub(super) fn geometry(doc: &mut Doc, r: &Report) {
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
        surfaces(doc, g, d);
        sections(doc, g, d);
        tube_and_ballast(doc, g, d);
    }
}

/// The lifting surfaces of a design: sides, root quarter chord and mounting angle.
fn surfaces(doc: &mut Doc, g: &GliderData, d: &DesignData) {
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
}

/// The hot-wire sections of every surface, root to tip.
fn sections(doc: &mut Doc, g: &GliderData, d: &DesignData) {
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
}

/// The fuselage tube and the ballast washer: lengths, positions and diameters.
fn tube_and_ballast(doc: &mut Doc, g: &GliderData, d: &DesignData) {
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

pub(super) fn planform(doc: &mut Doc, r: &Report) {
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
