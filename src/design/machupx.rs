//! MachUpX interoperability: a design as a MachUpX 2.7 airplane and scene file, and a MachUpX
//! airplane file (of the subset the rules allow) read back as a design.
//!
//! Mapping (MachUpX's input conventions, `usuaero/MachUpX` docs "Airplane Object"):
//! - every surface is a wing `connect_to` the origin (`ID` 0) at `dx, dy, dz` = its root quarter
//!   chord; each further section is a segment `connect_to` the previous one at its `tip`, so that
//!   MachUpX puts them on one lifting line (blended across the break as glidersim does);
//! - `side` `both` / `right` (a fin: one side, dihedral 90 deg); `semispan` is the section's
//!   `span` (projected on the body y-z plane, as in both codes); `sweep` and `dihedral` in deg with
//!   the same signs (sweep aft, tip up); `chord` and `twist` as linear `[[0, root], [1, tip]]`
//!   arrays, the twist including the surface's mounting angle;
//! - airfoils `type: linear` with the handout's section data (`aL0`, `CLa`, `CmL0`, `Cma`,
//!   `CD0`, `CD1`, `CD2`, `CL_max`);
//! - `CG`, `weight` and the `reference` (area, `longitudinal_length` c = S/b,
//!   `lateral_length` b) from glidersim; the scene's state is the design point (alpha = 0).
//!
//! MachUpX ignores keys it does not know; the airplane file carries the rest of the design
//! (tube, ballast, design point, atmosphere) under `glidersim`, which the reader needs.

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};

use crate::design::derive::mass_properties;
use crate::design::file::{design_from_value, Design, DesignPoint};
use crate::design::geometry::{Airfoil, AirfoilData, Side, Surface};
use crate::error::{Error, Result};
use crate::model::{steady_airspeed, G_STANDARD};

/// MachUpX version the files are written for (its input format; tested against 2.7.2).
pub const MACHUPX_VERSION: &str = "2.7.2";

fn airfoil_key(a: Airfoil) -> &'static str {
    match a {
        Airfoil::Naca2412 => "NACA_2412",
        Airfoil::Naca0012 => "NACA_0012",
    }
}

fn airfoil_json(d: &AirfoilData) -> Value {
    json!({ "type": "linear", "aL0": d.alpha_l0, "CLa": d.cl_alpha, "CmL0": d.cm_l0,
            "Cma": d.cm_alpha, "CD0": d.cd0, "CD1": d.cd1, "CD2": d.cd2, "CL_max": d.cl_max })
}

/// Elements of each section for `n` per semispan (as glidersim's lifting line shares them).
fn section_elements(s: &Surface, n: usize) -> Vec<usize> {
    let total: f64 = s.sections.iter().map(|x| x.span).sum();
    if s.sections.len() == 1 {
        return vec![n];
    }
    s.sections
        .iter()
        .map(|x| ((n as f64 * x.span / total).round() as usize).max(2))
        .collect()
}

/// The MachUpX wings of the surfaces: one segment per section, `n` elements per semispan.
pub fn machupx_wings(surfaces: &[Surface], n: usize) -> Map<String, Value> {
    let mut wings = Map::new();
    let mut id = 0;
    for s in surfaces {
        let counts = section_elements(s, n);
        let mut parent = 0;
        for (k, sec) in s.sections.iter().enumerate() {
            id += 1;
            let name = if k == 0 {
                s.name.clone()
            } else {
                format!("{} section {}", s.name, k + 1)
            };
            let connect = if k == 0 {
                let r = s.root_quarter_chord;
                json!({ "ID": 0, "dx": r[0], "dy": r[1], "dz": r[2] })
            } else {
                json!({ "ID": parent, "location": "tip" })
            };
            let twist0 = (sec.root_twist + s.mounting_angle).to_degrees();
            let twist1 = (sec.tip_twist + s.mounting_angle).to_degrees();
            wings.insert(
                name,
                json!({
                    "ID": id,
                    "side": if s.side == Side::Both { "both" } else { "right" },
                    "is_main": s.is_main && k == 0,
                    "connect_to": connect,
                    "semispan": sec.span,
                    "sweep": sec.sweep.to_degrees(),
                    "dihedral": sec.dihedral.to_degrees(),
                    "chord": [[0.0, sec.root_chord], [1.0, sec.tip_chord]],
                    "twist": [[0.0, twist0], [1.0, twist1]],
                    "airfoil": airfoil_key(sec.airfoil),
                    "grid": { "N": counts[k] },
                }),
            );
            parent = id;
        }
    }
    wings
}

/// The design's own fields besides the surfaces, in the design-file schema.
fn glidersim_block(d: &Design) -> Value {
    let mut m = Map::new();
    m.insert("name".into(), json!(d.name));
    m.insert(
        "tube".into(),
        json!({ "length[ft]": d.tube.length, "aft_end_x[ft]": d.tube.aft_end_x }),
    );
    m.insert(
        "ballast".into(),
        json!({ "outer_diameter[ft]": d.ballast.outer_diameter,
        "thickness[ft]": d.ballast.thickness, "aft_face_x[ft]": d.ballast.aft_face_x }),
    );
    m.insert(
        "design".into(),
        match d.design_point {
            DesignPoint::Airspeed(v) => json!({ "airspeed[ft/s]": v }),
            DesignPoint::LiftCoefficient(cl) => json!({ "CL": cl }),
        },
    );
    m.insert("density[slugs/ft^3]".into(), json!(d.density));
    m.insert("viscosity[slugs/ft/s]".into(), json!(d.viscosity));
    m.insert("ground_altitude[ft]".into(), json!(d.ground_altitude));
    if let Some(e) = d.launch_energy {
        m.insert("launch_kinetic_energy[ft-lbf]".into(), json!(e));
    }
    Value::Object(m)
}

/// The MachUpX airplane object of a design: geometry, airfoils, CG and weight from the mass
/// properties, the reference of the main wing; `n` elements per semispan.
pub fn machupx_airplane(d: &Design, n: usize) -> Result<Value> {
    let mass = mass_properties(d)?;
    let reference =
        crate::design::Reference::from_main_wing(&d.surfaces).map_err(|e| Error::Field {
            file: d.file.clone(),
            path: "surfaces".into(),
            reason: e.to_string(),
        })?;
    let mut airfoils = Map::new();
    for a in [Airfoil::Naca2412, Airfoil::Naca0012] {
        airfoils.insert(airfoil_key(a).into(), airfoil_json(&a.data()));
    }
    let cg = mass.total.cg;
    Ok(json!({
        "CG": [cg.x, cg.y, cg.z],
        "weight": mass.total.weight(G_STANDARD),
        "units": "English",
        "reference": { "area": reference.area, "longitudinal_length": reference.chord,
                       "lateral_length": reference.span },
        "airfoils": airfoils,
        "wings": machupx_wings(&d.surfaces, n),
        "glidersim": glidersim_block(d),
    }))
}

/// The design point's airspeed [ft/s].
pub fn design_airspeed(d: &Design) -> Result<f64> {
    Ok(match d.design_point {
        DesignPoint::Airspeed(v) => v,
        DesignPoint::LiftCoefficient(cl) => {
            let w = mass_properties(d)?.total.weight(G_STANDARD);
            let s = crate::design::Reference::from_main_wing(&d.surfaces)
                .map_err(|e| Error::Field {
                    file: d.file.clone(),
                    path: "surfaces".into(),
                    reason: e.to_string(),
                })?
                .area;
            steady_airspeed(w, d.density, s, cl)
        }
    })
}

/// The MachUpX scene: the airplane file `airplane_file` (relative to the scene) at the design
/// point (alpha = beta = 0, no rates), the design's density, the nonlinear solver.
pub fn machupx_scene(d: &Design, airplane_file: &str) -> Result<Value> {
    let v = design_airspeed(d)?;
    let mut aircraft = Map::new();
    aircraft.insert(
        d.name.clone(),
        json!({ "file": airplane_file,
        "state": { "velocity": [v, 0.0, 0.0], "angular_rates": [0.0, 0.0, 0.0] } }),
    );
    Ok(json!({
        "tag": format!("glidersim design `{}` (MachUpX {})", d.name, MACHUPX_VERSION),
        "units": "English",
        "solver": { "type": "nonlinear", "convergence": 1e-12, "max_iterations": 100 },
        "scene": { "atmosphere": { "rho": d.density }, "aircraft": aircraft },
    }))
}

/// Files written by [`export_machupx`].
#[derive(Debug, Clone, PartialEq)]
pub struct MachUpXFiles {
    pub airplane: PathBuf,
    pub scene: PathBuf,
}

/// Writes `DIR/airplane.json` and `DIR/scene.json` (creating DIR): run them with
/// `python -c "import machupX as mx; s = mx.Scene('scene.json'); print(s.solve_forces())"`.
pub fn export_machupx(d: &Design, dir: &Path, n: usize) -> Result<MachUpXFiles> {
    let io = |file: PathBuf| move |source| Error::Io { file, source };
    std::fs::create_dir_all(dir).map_err(io(dir.to_path_buf()))?;
    let airplane = dir.join("airplane.json");
    let scene = dir.join("scene.json");
    let text = |v: &Value| serde_json::to_string_pretty(v).unwrap_or_default() + "\n";
    std::fs::write(&airplane, text(&machupx_airplane(d, n)?)).map_err(io(airplane.clone()))?;
    std::fs::write(&scene, text(&machupx_scene(d, "airplane.json")?)).map_err(io(scene.clone()))?;
    Ok(MachUpXFiles { airplane, scene })
}

fn bad(file: &Path, path: &str, reason: impl Into<String>) -> Error {
    Error::Field {
        file: file.to_path_buf(),
        path: path.into(),
        reason: reason.into(),
    }
}

/// A number, or a linear `[[0, root], [1, tip]]` distribution: `(root, tip)`.
fn linear(v: Option<&Value>, default: f64, file: &Path, at: &str) -> Result<(f64, f64)> {
    match v {
        None => Ok((default, default)),
        Some(Value::Number(x)) => {
            let x = x.as_f64().unwrap_or(f64::NAN);
            Ok((x, x))
        }
        Some(Value::Array(rows)) => {
            let pt = |r: &Value| -> Option<(f64, f64)> {
                Some((r.get(0)?.as_f64()?, r.get(1)?.as_f64()?))
            };
            let pts: Option<Vec<(f64, f64)>> = rows.iter().map(pt).collect();
            match pts.as_deref() {
                Some([(0.0, a), (s1, b)]) if *s1 == 1.0 => Ok((*a, *b)),
                _ => Err(bad(
                    file,
                    at,
                    "only a number or [[0, root], [1, tip]] is supported",
                )),
            }
        }
        Some(_) => Err(bad(
            file,
            at,
            "must be a number (plain English units) or a linear array",
        )),
    }
}

fn number(w: &Value, key: &str, default: Option<f64>, file: &Path, at: &str) -> Result<f64> {
    match (w.get(key), default) {
        (None, Some(d)) => Ok(d),
        (Some(v), _) => v
            .as_f64()
            .ok_or_else(|| bad(file, &format!("{at}.{key}"), "must be a plain number")),
        (None, None) => Err(bad(file, &format!("{at}.{key}"), "is required")),
    }
}

/// One MachUpX wing segment as a design-file section (twist without the mounting `mount`).
fn section_json(w: &Value, airfoil: &str, mount: f64, file: &Path, at: &str) -> Result<Value> {
    let (c0, c1) = linear(w.get("chord"), 1.0, file, &format!("{at}.chord"))?;
    let (t0, t1) = linear(w.get("twist"), 0.0, file, &format!("{at}.twist"))?;
    Ok(json!({
        "span[ft]": number(w, "semispan", None, file, at)?,
        "root_chord[ft]": c0, "tip_chord[ft]": c1,
        "sweep[deg]": number(w, "sweep", Some(0.0), file, at)?,
        "dihedral[deg]": number(w, "dihedral", Some(0.0), file, at)?,
        "root_twist[deg]": t0 - mount, "tip_twist[deg]": t1 - mount,
        "airfoil": airfoil,
    }))
}

/// The airfoil of a segment, mapped back to the two the rules allow by its name.
fn rules_airfoil(w: &Value, file: &Path, at: &str) -> Result<&'static str> {
    let name = w.get("airfoil").and_then(Value::as_str).unwrap_or("");
    match name
        .to_ascii_uppercase()
        .replace([' ', '-', '_'], "")
        .as_str()
    {
        "NACA2412" => Ok("NACA 2412"),
        "NACA0012" => Ok("NACA 0012"),
        _ => Err(bad(
            file,
            &format!("{at}.airfoil"),
            format!("`{name}`: the rules allow NACA 2412 and NACA 0012 only (name the airfoil so)"),
        )),
    }
}

/// Reads a MachUpX airplane file (the subset [`machupx_airplane`] writes: linear chord and
/// twist, constant sweep and dihedral per segment, segments chained at their tips) back as a
/// design; the tube, ballast and design point come from its `glidersim` block.
pub fn design_from_machupx(text: &str, file: &Path) -> Result<Design> {
    let v: Value = serde_json::from_str(text.trim_start_matches('\u{feff}'))
        .map_err(|e| bad(file, ".", e.to_string()))?;
    let wings = v
        .get("wings")
        .and_then(Value::as_object)
        .ok_or_else(|| bad(file, "wings", "a MachUpX airplane needs a `wings` object"))?;
    let mut block = v
        .get("glidersim")
        .and_then(Value::as_object)
        .cloned()
        .ok_or_else(|| {
            bad(
                file,
                "glidersim",
                "the tube, ballast and design point are needed: a file written by \
            `glidersim design --export-machupx` has them in a `glidersim` object",
            )
        })?;
    // Surfaces in file order; a segment continues the surface of its parent's ID.
    let mut surfaces: Vec<Map<String, Value>> = Vec::new();
    let mut surface_of_id: Vec<(i64, usize, f64)> = Vec::new();
    // By ID: the export numbers the segments in surface order, parents first (JSON objects
    // need not keep their key order).
    let mut by_id = Vec::new();
    for (name, w) in wings {
        let id = w.get("ID").and_then(Value::as_i64);
        by_id.push((
            id.ok_or_else(|| bad(file, &format!("wings.{name}.ID"), "is required"))?,
            name,
            w,
        ));
    }
    by_id.sort_by_key(|x| x.0);
    for (id, name, w) in by_id {
        let at = format!("wings.{name}");
        let connect = w.get("connect_to").cloned().unwrap_or(json!({}));
        let parent = connect.get("ID").and_then(Value::as_i64).unwrap_or(0);
        let airfoil = rules_airfoil(w, file, &at)?;
        if parent == 0 {
            let (t0, _) = linear(w.get("twist"), 0.0, file, &format!("{at}.twist"))?;
            let side = match w.get("side").and_then(Value::as_str) {
                Some("both") => "both",
                Some("right") => "one",
                other => {
                    return Err(bad(
                        file,
                        &format!("{at}.side"),
                        format!("{other:?}: `both`, or `right` for a one-sided surface"),
                    ))
                }
            };
            let d = |k: &str| connect.get(k).and_then(Value::as_f64).unwrap_or(0.0);
            let mut s = Map::new();
            s.insert("name".into(), json!(name));
            s.insert(
                "main".into(),
                json!(w.get("is_main").and_then(Value::as_bool).unwrap_or(false)),
            );
            s.insert("side".into(), json!(side));
            s.insert(
                "root_quarter_chord[ft]".into(),
                json!([d("dx"), d("dy"), d("dz")]),
            );
            s.insert("mounting_angle[deg]".into(), json!(t0));
            s.insert(
                "sections".into(),
                json!([section_json(w, airfoil, t0, file, &at)?]),
            );
            surface_of_id.push((id, surfaces.len(), t0));
            surfaces.push(s);
        } else {
            let &(_, si, mount) =
                surface_of_id
                    .iter()
                    .find(|x| x.0 == parent)
                    .ok_or_else(|| {
                        bad(
                            file,
                            &format!("{at}.connect_to.ID"),
                            "must name an earlier segment",
                        )
                    })?;
            if connect
                .get("location")
                .and_then(Value::as_str)
                .unwrap_or("tip")
                != "tip"
            {
                return Err(bad(
                    file,
                    &format!("{at}.connect_to.location"),
                    "only `tip` continues a surface",
                ));
            }
            let sec = section_json(w, airfoil, mount, file, &at)?;
            if let Some(Value::Array(list)) = surfaces[si].get_mut("sections") {
                list.push(sec);
            }
            surface_of_id.push((id, si, mount));
        }
    }
    block.insert(
        "surfaces".into(),
        Value::Array(surfaces.into_iter().map(Value::Object).collect()),
    );
    design_from_value(Value::Object(block), file)
}
