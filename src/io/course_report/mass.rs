//! Mass properties (item 3) and the structural check of Eq. 1 (item 5).

use super::doc::{header2, rows2, Doc};
use super::format::{fixed, inertia, opt, sig};
use crate::tools::{GliderData, Report};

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

pub(super) fn mass(doc: &mut Doc, r: &Report) {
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
    inertia_tensors(doc, r);
    parts(doc, r);
}

/// Each glider's inertia tensor about its CG, the products entering with a minus sign.
fn inertia_tensors(doc: &mut Doc, r: &Report) {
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
}

/// Each design's mass properties part by part (a course JSON has the totals only).
fn parts(doc: &mut Doc, r: &Report) {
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

pub(super) fn structure(doc: &mut Doc, r: &Report) {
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
                    // Significant digits: a small tail's weight (0.001 lbf) in fixed
                    // notation would keep four, too few to recompute its limit from.
                    sig(s.surface_weight_lbf, 6),
                    sig(s.fuselage_weight_lbf, 6),
                    sig(s.span_ft, 6),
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
