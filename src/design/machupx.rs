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
use crate::design::domains::{MAX_SECTIONS, MAX_SURFACES};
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
    let name = match w.get("airfoil") {
        Some(Value::String(x)) => x.as_str(),
        None => {
            return Err(bad(
                file,
                &format!("{at}.airfoil"),
                "is required: NACA 2412 or NACA 0012 (MachUpX's default, the first of `airfoils`, is not read)",
            ))
        }
        Some(other) => {
            return Err(bad(
                file,
                &format!("{at}.airfoil"),
                format!(
                    "{other}: must name one airfoil (NACA 2412 or NACA 0012) for the whole segment"
                ),
            ))
        }
    };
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

/// Keys of a MachUpX wing segment the reader accepts: those it reads, and those that cannot
/// change the lifting line at the design state (the grid, which glidersim sets itself; CAD
/// export options; a control surface, undeflected here). `quarter_chord_locs`, `ll_offset` and
/// any other key would change the geometry or the model without glidersim reading it.
const SEGMENT_KEYS: [&str; 14] = [
    "ID",
    "is_main",
    "side",
    "connect_to",
    "semispan",
    "twist",
    "dihedral",
    "sweep",
    "chord",
    "airfoil",
    "grid",
    "CAD_options",
    "shear_dihedral",
    "control_surface",
];

/// Keys of a segment's `grid` that only place MachUpX's nodes (glidersim places its own).
const GRID_KEYS: [&str; 4] = ["N", "distribution", "flap_edge_cluster", "cluster_points"];

/// The model settings of a segment's `grid` glidersim shares with MachUpX's defaults: a file
/// that sets one to another value asks for a model glidersim does not run.
const GRID_MODEL: [(&str, f64); 2] = [("joint_length", 0.15), ("blending_distance", 1.0)];

/// Refuses a top-level `units` other than English (glidersim reads ft, slugs and lbf).
fn check_units(v: &Value, file: &Path) -> Result<()> {
    match v.get("units") {
        None => Ok(()),
        Some(Value::String(u)) if u == "English" => Ok(()),
        Some(u) => Err(bad(
            file,
            "units",
            format!(
                "{u}: glidersim reads MachUpX files in \"English\" units only (ft, slugs, lbf)"
            ),
        )),
    }
}

/// Refuses the keys of segment `w` (at `at`) that glidersim does not read and that would
/// change the lifting line ([`SEGMENT_KEYS`], [`GRID_KEYS`], [`GRID_MODEL`]).
fn check_segment_keys(w: &Value, file: &Path, at: &str) -> Result<()> {
    let obj = w
        .as_object()
        .ok_or_else(|| bad(file, at, "a wing segment must be an object"))?;
    if let Some(k) = obj.keys().find(|k| !SEGMENT_KEYS.contains(&k.as_str())) {
        return Err(bad(
            file,
            &format!("{at}.{k}"),
            format!(
                "is not read by glidersim and would change the geometry or the model; a segment may have {}",
                SEGMENT_KEYS.join(", ")
            ),
        ));
    }
    let Some(grid) = w.get("grid") else {
        return Ok(());
    };
    let grid = grid
        .as_object()
        .ok_or_else(|| bad(file, &format!("{at}.grid"), "must be an object"))?;
    for (k, x) in grid {
        let model = GRID_MODEL.iter().find(|(m, _)| m == k);
        let fine = match (k.as_str(), model) {
            (_, Some((_, d))) => x.as_f64() == Some(*d),
            ("reid_corrections", _) => x.as_bool() == Some(true),
            (k, _) => GRID_KEYS.contains(&k),
        };
        if !fine {
            let allowed = match (k.as_str(), model) {
                (_, Some((_, d))) => {
                    format!("glidersim's lifting line uses {d} (MachUpX's default)")
                }
                ("reid_corrections", _) => {
                    "glidersim always applies Reid's corrections (true)".into()
                }
                _ => format!(
                    "a grid may have {}, reid_corrections, joint_length, blending_distance",
                    GRID_KEYS.join(", ")
                ),
            };
            return Err(bad(
                file,
                &format!("{at}.grid.{k}"),
                format!("{x} is not supported: {allowed}"),
            ));
        }
    }
    Ok(())
}

/// Refuses a `connect_to` that glidersim's surfaces cannot represent: unknown keys, a
/// `y_offset` (it would part the halves of a two-sided surface), and for a segment that
/// continues another (`child`) any offset from the parent's tip.
fn check_connect(connect: &Value, child: bool, file: &Path, at: &str) -> Result<()> {
    let obj = connect
        .as_object()
        .ok_or_else(|| bad(file, &format!("{at}.connect_to"), "must be an object"))?;
    for (k, x) in obj {
        let at = format!("{at}.connect_to.{k}");
        let zero = x.as_f64() == Some(0.0);
        match k.as_str() {
            "ID" | "location" => {}
            "dx" | "dy" | "dz" if !child => {
                if x.as_f64().is_none() {
                    return Err(bad(file, &at, format!("{x}: must be a plain number [ft]")));
                }
            }
            "dx" | "dy" | "dz" | "y_offset" if zero => {}
            "dx" | "dy" | "dz" => {
                return Err(bad(
                    file,
                    &at,
                    format!("{x}: a segment continuing another joins it at its tip without an offset in glidersim (0 only)"),
                ))
            }
            "y_offset" => {
                return Err(bad(
                    file,
                    &at,
                    format!("{x}: glidersim's surfaces start at their root quarter chord (0 only)"),
                ))
            }
            _ => {
                return Err(bad(
                    file,
                    &at,
                    "is not a MachUpX connect_to key (ID, location, dx, dy, dz, y_offset)",
                ))
            }
        }
    }
    Ok(())
}

/// The segments of `wings` by ID (positive integers, each once, as MachUpX requires), sorted.
fn segments_by_id<'a>(
    wings: &'a Map<String, Value>,
    file: &Path,
) -> Result<Vec<(u64, &'a String, &'a Value)>> {
    // Bounded before the pairing (quadratic in the count): no design has more segments.
    let most = MAX_SURFACES * MAX_SECTIONS;
    if wings.len() > most {
        return Err(bad(
            file,
            "wings",
            format!(
                "{} segments; a design has at most {most} ({MAX_SURFACES} surfaces of {MAX_SECTIONS} sections)",
                wings.len()
            ),
        ));
    }
    let mut by_id = Vec::new();
    for (name, w) in wings {
        let at = format!("wings.{name}");
        check_segment_keys(w, file, &at)?;
        let id = match w.get("ID") {
            None => return Err(bad(file, &format!("{at}.ID"), "is required")),
            Some(x) => x.as_u64().filter(|&i| i > 0).ok_or_else(|| {
                bad(
                    file,
                    &format!("{at}.ID"),
                    format!("{x}: must be a positive integer (0 is the origin)"),
                )
            })?,
        };
        if let Some((_, other, _)) = by_id.iter().find(|(i, _, _)| *i == id) {
            return Err(bad(
                file,
                &format!("{at}.ID"),
                format!("{id} is also the ID of `{other}`: each segment needs its own"),
            ));
        }
        by_id.push((id, name, w));
    }
    by_id.sort_by_key(|x| x.0);
    Ok(by_id)
}

/// A segment's `side` as a design file's: `both` (MachUpX's default), `right` a one-sided
/// surface.
fn side_of(w: &Value, file: &Path, at: &str) -> Result<&'static str> {
    match w.get("side") {
        None => Ok("both"),
        Some(Value::String(x)) if x == "both" => Ok("both"),
        Some(Value::String(x)) if x == "right" => Ok("one"),
        Some(other) => Err(bad(
            file,
            &format!("{at}.side"),
            format!("{other}: `both`, or `right` for a one-sided surface"),
        )),
    }
}

/// The design-file surface that segment `w` (connected to the origin) starts, and its mounting
/// angle (the root twist) [deg].
fn root_surface(
    name: &str,
    w: &Value,
    connect: &Value,
    side: &str,
    airfoil: &str,
    file: &Path,
    at: &str,
) -> Result<(Map<String, Value>, f64)> {
    let (t0, _) = linear(w.get("twist"), 0.0, file, &format!("{at}.twist"))?;
    let d = |k: &str| connect.get(k).and_then(Value::as_f64).unwrap_or(0.0);
    let main = match w.get("is_main") {
        None => false,
        Some(x) => x.as_bool().ok_or_else(|| {
            bad(
                file,
                &format!("{at}.is_main"),
                format!("{x}: must be true or false"),
            )
        })?,
    };
    let mut s = Map::new();
    s.insert("name".into(), json!(name));
    s.insert("main".into(), json!(main));
    s.insert("side".into(), json!(side));
    s.insert(
        "root_quarter_chord[ft]".into(),
        json!([d("dx"), d("dy"), d("dz")]),
    );
    s.insert("mounting_angle[deg]".into(), json!(t0));
    s.insert(
        "sections".into(),
        json!([section_json(w, airfoil, t0, file, at)?]),
    );
    Ok((s, t0))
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
    check_units(&v, file)?;
    // Surfaces in file order; a segment continues the surface of its parent's ID.
    let mut surfaces: Vec<Map<String, Value>> = Vec::new();
    let mut surface_of_id: Vec<(u64, usize, f64)> = Vec::new();
    // By ID: the export numbers the segments in surface order, parents first (JSON objects
    // need not keep their key order).
    let by_id = segments_by_id(wings, file)?;
    for (id, name, w) in by_id {
        let at = format!("wings.{name}");
        let connect = w.get("connect_to").cloned().unwrap_or(json!({}));
        let parent = match connect.get("ID") {
            None => 0,
            Some(x) => x.as_u64().ok_or_else(|| {
                bad(
                    file,
                    &format!("{at}.connect_to.ID"),
                    format!("{x}: must be an ID (a non-negative integer)"),
                )
            })?,
        };
        check_connect(&connect, parent != 0, file, &at)?;
        let airfoil = rules_airfoil(w, file, &at)?;
        let side = side_of(w, file, &at)?;
        if parent == 0 {
            let (s, mount) = root_surface(name, w, &connect, side, airfoil, file, &at)?;
            surface_of_id.push((id, surfaces.len(), mount));
            surfaces.push(s);
            continue;
        }
        let &(_, si, mount) = surface_of_id
            .iter()
            .find(|x| x.0 == parent)
            .ok_or_else(|| {
                bad(
                    file,
                    &format!("{at}.connect_to.ID"),
                    format!("{parent}: must name a segment with a smaller ID that starts at the origin or continues one"),
                )
            })?;
        // A surface is a chain: a second segment at the same tip would branch it.
        if let Some(&(last, _, _)) = surface_of_id.iter().rev().find(|x| x.1 == si) {
            if last != parent {
                return Err(bad(
                    file,
                    &format!("{at}.connect_to.ID"),
                    format!("{parent}: segment {last} already continues it; a surface is one chain of segments, each at the tip of the one before"),
                ));
            }
        }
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
        if surfaces[si].get("side") != Some(&json!(side)) {
            return Err(bad(
                file,
                &format!("{at}.side"),
                "must be the side of the segment it continues",
            ));
        }
        let sec = section_json(w, airfoil, mount, file, &at)?;
        if let Some(Value::Array(list)) = surfaces[si].get_mut("sections") {
            list.push(sec);
        }
        surface_of_id.push((id, si, mount));
    }
    block.insert(
        "surfaces".into(),
        Value::Array(surfaces.into_iter().map(Value::Object).collect()),
    );
    design_from_value(Value::Object(block), file)
}
