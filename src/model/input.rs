//! Reading the course JSON layout (as MachUp 6 exports it) into a typed [`Glider`].
//!
//! The raw structs mirror the file key for key (units in brackets); they are parsed
//! once with `serde_path_to_error` so that every error names the JSON path of the
//! offending field, then validated and converted to radians and typed values.
//! A file holds exactly one JSON object (a UTF-8 byte-order mark is skipped). Missing
//! optional keys default to zero, so a misspelt one would silently be zero: unknown keys
//! inside the known blocks are reported as [`Glider::warnings`] with the closest known key.
//! Unknown top-level blocks (MachUp's `tag`) and the keys the course files carry but the
//! model does not use (control deflections of `initial.state`) are accepted silently.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::model::aerodynamics::{
    AeroModel, DragCoefficients, GroundEffect, LiftCoefficients, PitchCoefficients,
    RollCoefficients, SideCoefficients, Stall, YawCoefficients,
};
use crate::model::aircraft::{
    Glider, GliderSource, InitialState, MassProperties, SimulationSettings,
};
use crate::model::course_file::{Aerodynamics, CourseFile};
use crate::model::PLATFORM_HEIGHT;

use crate::model::atmosphere::{ATMOSPHERE_BOTTOM, ATMOSPHERE_TOP, CLIMB_ALLOWANCE};

/// Largest input file read [bytes]: a course or design file is a few kB; 16 MiB bounds the
/// memory of a mistaken path (a log, an image) while leaving room for any real glider.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The text of an input file, read with a bound. Only a regular file is read: a FIFO, a
/// device or a folder is refused by name (opened without blocking, so a FIFO with no writer
/// cannot hang the run, and checked on the opened descriptor, so nothing is swapped in
/// between). The one reader of every input file kind.
pub fn read_input(path: &Path) -> Result<String> {
    use std::io::Read;
    let io = |source| Error::Io {
        file: path.to_path_buf(),
        source,
    };
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a FIFO, device or socket)"
        };
        return Err(Error::Field {
            file: path.to_path_buf(),
            path: ".".into(),
            reason: format!("is {what}; give a glider or design JSON file"),
        });
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(Error::Field {
            file: path.to_path_buf(),
            path: ".".into(),
            reason: format!(
                "is {} bytes; a glider or design file is at most {MAX_INPUT_BYTES} bytes",
                meta.len()
            ),
        });
    }
    let mut text = String::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    Ok(text)
}

/// Read and validate a glider file.
pub fn load(path: &Path) -> Result<Glider> {
    parse(&read_input(path)?, path)
}

/// Parse and validate a glider from JSON text; `file` is used in error messages.
pub fn parse(text: &str, file: &Path) -> Result<Glider> {
    // Editors on Windows write a byte-order mark; it is not part of the JSON.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let field = |path: &str, reason: String| Error::Field {
        file: file.to_path_buf(),
        path: path.to_string(),
        reason,
    };
    // The first value alone, to refuse a non-object before the struct parse would accept an
    // array by position. A syntax error is left to the struct parse, which names its path.
    let first = serde_json::Deserializer::from_str(text)
        .into_iter::<serde_json::Value>()
        .next();
    let tree = match first {
        Some(Ok(serde_json::Value::Object(map))) => Some(map),
        Some(Ok(other)) => {
            return Err(field(
                ".",
                format!(
                    "the file must hold one JSON object (the course layout), got {}",
                    json_kind(&other)
                ),
            ))
        }
        _ => None,
    };
    let mut de = serde_json::Deserializer::from_str(text);
    let raw: CourseFile = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| field(&e.path().to_string(), e.into_inner().to_string()))?;
    de.end().map_err(|e| {
        field(
            ".",
            format!("data after the end of the top-level JSON object ({e}): a file holds exactly one object"),
        )
    })?;
    let mut glider = Validator {
        file: file.to_path_buf(),
    }
    .build(&raw, GliderSource::Text(text.to_string()))?;
    if let Some(tree) = tree {
        glider.warnings = unknown_keys(&tree)
            .into_iter()
            .map(|w| format!("{}: {w}", file.display()))
            .collect();
    }
    Ok(glider)
}

/// Validate a course file already in typed form (a designed glider's): the same checks as
/// [`parse`] without the JSON text; `file` names it in errors and logs, and the glider keeps
/// `course` as its source.
pub fn from_course(course: &CourseFile, file: &Path) -> Result<Glider> {
    let validator = Validator {
        file: file.to_path_buf(),
    };
    validator.build(course, GliderSource::Course(Box::new(course.clone())))
}

/// "an array", "a number", ...: what a JSON value is, for messages.
fn json_kind(v: &serde_json::Value) -> &'static str {
    use serde_json::Value;
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// The keys glidersim reads or knowingly ignores, by block (the dotted JSON path). A key
/// outside its block's list is reported; the first spelling of a key is the one suggested.
/// Control derivatives (`de`, `da`, `dr`, ...) are read for the rule checks; `initial.type`
/// and the control deflections of `initial.state` are MachUp fields the model has no use for.
const KNOWN_KEYS: &[(&str, &[&str])] = &[
    (
        "simulation",
        &[
            "time_step[sec]",
            "total_time[sec]",
            "constant_density",
            "ground_altitude[ft]",
        ],
    ),
    (
        "aircraft",
        &[
            "name",
            "wing_area[ft^2]",
            "wing_span[ft]",
            "weight[lbf]",
            "Ixx[slug-ft^2]",
            "Iyy[slug-ft^2]",
            "Izz[slug-ft^2]",
            "Ixy[slug-ft^2]",
            "Ixz[slug-ft^2]",
            "Iyz[slug-ft^2]",
            "hx[slug-ft^2/s]",
            "hy[slug-ft^2/s]",
            "hz[slug-ft^2/s]",
            "Ixx[slugs*ft^2]",
            "Iyy[slugs*ft^2]",
            "Izz[slugs*ft^2]",
            "Ixy[slugs*ft^2]",
            "Ixz[slugs*ft^2]",
            "Iyz[slugs*ft^2]",
            "hx[slugs*ft^2/s]",
            "hy[slugs*ft^2/s]",
            "hz[slugs*ft^2/s]",
            "launch_kinetic_energy[ft-lbf]",
        ],
    ),
    (
        "initial",
        &[
            "airspeed[ft/s]",
            "altitude[ft]",
            "heading[deg]",
            "type",
            "state",
        ],
    ),
    (
        "initial.state",
        &[
            "elevation_angle[deg]",
            "bank_angle[deg]",
            "alpha[deg]",
            "beta[deg]",
            "p[deg/s]",
            "q[deg/s]",
            "r[deg/s]",
            "aileron[deg]",
            "elevator[deg]",
            "rudder[deg]",
            "throttle",
        ],
    ),
    ("analysis", &["density[slugs/ft^3]"]),
    (
        "aerodynamics",
        &[
            "ground_effect",
            "gust_magnitude[ft/s]",
            "stall",
            "CL",
            "CS",
            "CD",
            "Cl",
            "Cm",
            "Cn",
            "CY",
        ],
    ),
    (
        "aerodynamics.ground_effect",
        &["use_ground_effect", "taper_ratio"],
    ),
    (
        "aerodynamics.stall",
        &["use_stall_model", "alpha_blend[deg]", "blending_factor"],
    ),
    (
        "aerodynamics.CL",
        &["0", "alpha", "alpha_hat", "qbar", "de"],
    ),
    (
        "aerodynamics.CS",
        &["beta", "pbar", "Lpbar", "rbar", "da", "dr"],
    ),
    (
        "aerodynamics.CY",
        &["beta", "pbar", "Lpbar", "rbar", "da", "dr"],
    ),
    (
        "aerodynamics.CD",
        &[
            "L0", "L", "L2", "S2", "qbar", "Lqbar", "L2qbar", "de", "Lde", "de2",
        ],
    ),
    (
        "aerodynamics.Cl",
        &["beta", "pbar", "rbar", "Lrbar", "da", "dr"],
    ),
    (
        "aerodynamics.Cm",
        &["0", "alpha", "alpha_hat", "qbar", "de"],
    ),
    (
        "aerodynamics.Cn",
        &["beta", "pbar", "Lpbar", "rbar", "da", "Lda", "dr"],
    ),
];

/// The top-level blocks glidersim reads.
const KNOWN_BLOCKS: [&str; 5] = [
    "simulation",
    "aircraft",
    "initial",
    "analysis",
    "aerodynamics",
];

/// Warnings for the keys of the known blocks that glidersim does not know, each naming the
/// full path and the closest known key. Other top-level blocks are the file's own business,
/// except one spelt within 2 edits of a known block that is absent (`simulaton`: the whole
/// block would silently default).
fn unknown_keys(tree: &serde_json::Map<String, serde_json::Value>) -> Vec<String> {
    let mut out = Vec::new();
    for key in tree.keys() {
        if KNOWN_BLOCKS.contains(&key.as_str()) {
            continue;
        }
        let lower = key.to_lowercase();
        if let Some(block) = KNOWN_BLOCKS
            .iter()
            .filter(|b| !tree.contains_key(**b))
            .find(|b| edit_distance(&lower, b) <= 2)
        {
            out.push(format!(
                "top-level block `{key}` is not one glidersim reads and is ignored; did you mean `{block}`?"
            ));
        }
    }
    for (block, known) in KNOWN_KEYS {
        let mut map = Some(tree);
        for part in block.split('.') {
            map = map.and_then(|m| m.get(part)).and_then(|v| v.as_object());
        }
        let Some(map) = map else { continue };
        for key in map.keys() {
            if known.contains(&key.as_str()) {
                continue;
            }
            // Closest first by truncation (`gust` is `gust_magnitude`, not `CS`), then by
            // edit distance ignoring case (`lqbar` is `Lqbar`, not `qbar`), then with case.
            let bare = strip_units(key);
            let lower = bare.to_lowercase();
            let (best, contained, d, _) = known
                .iter()
                .map(|k| {
                    let k_bare = strip_units(k);
                    let k_lower = k_bare.to_lowercase();
                    let contained = lower.chars().count() >= 2 && k_lower.contains(&lower);
                    let d = edit_distance(&lower, &k_lower);
                    (*k, contained, d, edit_distance(bare, k_bare))
                })
                .min_by_key(|&(_, contained, d, dc)| (!contained, d, dc))
                .expect("every block knows some keys");
            let hint = if contained || d <= (bare.chars().count() / 3).max(2) {
                format!("did you mean `{best}`?")
            } else {
                format!("the closest known key is `{best}`")
            };
            out.push(format!(
                "key `{block}.{key}` is not one glidersim reads and is ignored; {hint}"
            ));
        }
    }
    out
}

/// A key without its bracketed units: `ground_altitude[ft]` -> `ground_altitude`.
fn strip_units(key: &str) -> &str {
    key.split('[').next().unwrap_or(key).trim_end()
}

/// Levenshtein distance (insertions, deletions, substitutions) between two strings, by chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

struct Validator {
    file: PathBuf,
}

impl Validator {
    fn err(&self, path: &str, reason: impl Into<String>) -> Error {
        Error::Field {
            file: self.file.clone(),
            path: path.to_string(),
            reason: reason.into(),
        }
    }

    fn finite(&self, path: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(path, format!("must be a finite number, got {v}")))
        }
    }

    fn positive(&self, path: &str, v: f64) -> Result<f64> {
        let v = self.finite(path, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(path, format!("must be positive, got {v}")))
        }
    }

    /// An altitude [ft] from which a flight climbing `headroom` ft stays inside the altitudes
    /// the 1976 standard atmosphere defines (above them its last layer reaches 0 K, and the
    /// density becomes NaN).
    fn within_atmosphere(&self, path: &str, h: f64, headroom: f64, what: &str) -> Result<f64> {
        let h = self.finite(path, h)?;
        let top = ATMOSPHERE_TOP - headroom;
        if (ATMOSPHERE_BOTTOM..=top).contains(&h) {
            Ok(h)
        } else {
            Err(self.err(
                path,
                format!(
                    "must be within [{ATMOSPHERE_BOTTOM:.1}, {top:.1}] ft, got {h}: the 1976 standard \
                     atmosphere covers -5 km to 86 km ({ATMOSPHERE_BOTTOM:.1} to {ATMOSPHERE_TOP:.1} ft) \
                     and {what} must stay inside it"
                ),
            ))
        }
    }

    fn build(&self, raw: &CourseFile, source: GliderSource) -> Result<Glider> {
        let a = &raw.aircraft;
        let wing_area = self.positive("aircraft.wing_area[ft^2]", a.wing_area)?;
        let wing_span = self.positive("aircraft.wing_span[ft]", a.wing_span)?;
        // Aspect ratios of real wings lie between about 0.5 and 50; far outside, the
        // reference lengths make every dimensionless quantity absurd.
        let aspect = wing_span * wing_span / wing_area;
        if !(1e-2..=1e4).contains(&aspect) {
            return Err(self.err(
                "aircraft.wing_area[ft^2]",
                format!(
                    "with wing_span[ft] {wing_span:e} it gives an aspect ratio b^2/S of {aspect:e}, outside 1e-2..1e4"
                ),
            ));
        }
        let weight = self.positive("aircraft.weight[lbf]", a.weight)?;
        let names = [
            ("aircraft.Ixx[slug-ft^2]", a.ixx),
            ("aircraft.Iyy[slug-ft^2]", a.iyy),
            ("aircraft.Izz[slug-ft^2]", a.izz),
            ("aircraft.Ixy[slug-ft^2]", a.ixy),
            ("aircraft.Ixz[slug-ft^2]", a.ixz),
            ("aircraft.Iyz[slug-ft^2]", a.iyz),
            ("aircraft.hx[slug-ft^2/s]", a.hx),
            ("aircraft.hy[slug-ft^2/s]", a.hy),
            ("aircraft.hz[slug-ft^2/s]", a.hz),
        ];
        for (p, v) in names {
            self.finite(p, v)?;
        }
        let mass = MassProperties {
            weight,
            ixx: a.ixx,
            iyy: a.iyy,
            izz: a.izz,
            ixy: a.ixy,
            ixz: a.ixz,
            iyz: a.iyz,
            h: [a.hx, a.hy, a.hz],
        };
        if let Err(reason) = mass.check_positive_definite() {
            return Err(self.err("aircraft.Ixx/Iyy/Izz/Ixy/Ixz/Iyz[slug-ft^2]", reason));
        }
        let launch_energy = match a.launch_kinetic_energy {
            Some(e) => Some(self.finite("aircraft.launch_kinetic_energy[ft-lbf]", e)?),
            None => None,
        };

        let s = &raw.simulation;
        let time_step = match s.time_step {
            Some(dt) => Some(self.positive("simulation.time_step[sec]", dt)?),
            None => None,
        };
        let total_time = match s.total_time {
            Some(t) => Some(self.positive("simulation.total_time[sec]", t)?),
            None => None,
        };
        let ground_altitude = match s.ground_altitude {
            Some(h) => self.within_atmosphere(
                "simulation.ground_altitude[ft]",
                h,
                PLATFORM_HEIGHT + CLIMB_ALLOWANCE,
                &format!(
                    "the launch {PLATFORM_HEIGHT} ft above the ground and a climb of up to \
                     {CLIMB_ALLOWANCE} ft"
                ),
            )?,
            None => 0.0,
        };

        let initial = match &raw.initial {
            None => None,
            Some(i) => {
                let st = &i.state;
                let checks = [
                    ("initial.airspeed[ft/s]", i.airspeed),
                    ("initial.altitude[ft]", i.altitude),
                    ("initial.heading[deg]", i.heading),
                    ("initial.state.elevation_angle[deg]", st.elevation_angle),
                    ("initial.state.bank_angle[deg]", st.bank_angle),
                    ("initial.state.alpha[deg]", st.alpha),
                    ("initial.state.beta[deg]", st.beta),
                    ("initial.state.p[deg/s]", st.p),
                    ("initial.state.q[deg/s]", st.q),
                    ("initial.state.r[deg/s]", st.r),
                ];
                for (p, v) in checks {
                    self.finite(p, v)?;
                }
                self.positive("initial.airspeed[ft/s]", i.airspeed)?;
                self.within_atmosphere(
                    "initial.altitude[ft]",
                    i.altitude,
                    CLIMB_ALLOWANCE,
                    &format!("a climb of up to {CLIMB_ALLOWANCE} ft"),
                )?;
                Some(InitialState {
                    airspeed: i.airspeed,
                    altitude: i.altitude,
                    heading: i.heading.to_radians(),
                    elevation: st.elevation_angle.to_radians(),
                    bank: st.bank_angle.to_radians(),
                    alpha: st.alpha.to_radians(),
                    beta: st.beta.to_radians(),
                    p: st.p.to_radians(),
                    q: st.q.to_radians(),
                    r: st.r.to_radians(),
                })
            }
        };

        let analysis_density = match raw.analysis.as_ref().and_then(|a| a.density) {
            Some(rho) => Some(self.positive("analysis.density[slugs/ft^3]", rho)?),
            None => None,
        };

        let aero = self.aero(&raw.aerodynamics, wing_span, wing_area)?;
        let r = &raw.aerodynamics;
        let control_derivatives: Vec<(String, f64)> = [
            ("aerodynamics.CL.de", r.cl.de),
            ("aerodynamics.CD.de", r.cd.de),
            ("aerodynamics.CD.Lde", r.cd.lde),
            ("aerodynamics.CD.de2", r.cd.de2),
            ("aerodynamics.Cm.de", r.cm.de),
            ("aerodynamics.CS.da", r.cs.da),
            ("aerodynamics.CS.dr", r.cs.dr),
            ("aerodynamics.Cl.da", r.roll.da),
            ("aerodynamics.Cl.dr", r.roll.dr),
            ("aerodynamics.Cn.da", r.cn.da),
            ("aerodynamics.Cn.Lda", r.cn.lda),
            ("aerodynamics.Cn.dr", r.cn.dr),
        ]
        .into_iter()
        // Absent is zero: the rules ask whether a control derivative is nonzero.
        .map(|(p, v)| self.finite(p, v.unwrap_or(0.0)).map(|v| (p.to_string(), v)))
        .collect::<Result<_>>()?;
        Ok(Glider {
            name: a.name.clone().unwrap_or_else(|| {
                self.file
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "glider".into())
            }),
            file: self.file.clone(),
            source,
            wing_area,
            wing_span,
            mass,
            aero,
            simulation: SimulationSettings {
                time_step,
                total_time,
                constant_density: s.constant_density,
                ground_altitude,
                ground_altitude_given: s.ground_altitude.is_some(),
            },
            initial,
            analysis_density,
            launch_energy,
            control_derivatives,
            warnings: Vec::new(),
        })
    }

    fn aero(&self, r: &Aerodynamics, span: f64, area: f64) -> Result<AeroModel> {
        // Every coefficient must be finite; list them with their JSON paths.
        let list: [(&str, f64); 31] = [
            ("aerodynamics.gust_magnitude[ft/s]", r.gust_magnitude),
            ("aerodynamics.CL.0", r.cl.zero),
            ("aerodynamics.CL.alpha", r.cl.alpha),
            ("aerodynamics.CL.alpha_hat", r.cl.alpha_hat),
            ("aerodynamics.CL.qbar", r.cl.qbar),
            ("aerodynamics.CS.beta", r.cs.beta),
            ("aerodynamics.CS.pbar", r.cs.pbar),
            ("aerodynamics.CS.Lpbar", r.cs.lpbar),
            ("aerodynamics.CS.rbar", r.cs.rbar),
            ("aerodynamics.CD.L0", r.cd.l0),
            ("aerodynamics.CD.L", r.cd.l),
            ("aerodynamics.CD.L2", r.cd.l2),
            ("aerodynamics.CD.S2", r.cd.s2),
            ("aerodynamics.CD.qbar", r.cd.qbar),
            ("aerodynamics.CD.Lqbar", r.cd.lqbar),
            ("aerodynamics.CD.L2qbar", r.cd.l2qbar),
            ("aerodynamics.Cl.beta", r.roll.beta),
            ("aerodynamics.Cl.pbar", r.roll.pbar),
            ("aerodynamics.Cl.rbar", r.roll.rbar),
            ("aerodynamics.Cl.Lrbar", r.roll.lrbar),
            ("aerodynamics.Cm.0", r.cm.zero),
            ("aerodynamics.Cm.alpha", r.cm.alpha),
            ("aerodynamics.Cm.alpha_hat", r.cm.alpha_hat),
            ("aerodynamics.Cm.qbar", r.cm.qbar),
            ("aerodynamics.Cn.beta", r.cn.beta),
            ("aerodynamics.Cn.pbar", r.cn.pbar),
            ("aerodynamics.Cn.Lpbar", r.cn.lpbar),
            ("aerodynamics.Cn.rbar", r.cn.rbar),
            (
                "aerodynamics.stall.alpha_blend[deg]",
                r.stall.alpha_blend.unwrap_or(0.0),
            ),
            (
                "aerodynamics.stall.blending_factor",
                r.stall.blending_factor.unwrap_or(0.0),
            ),
            (
                "aerodynamics.ground_effect.taper_ratio",
                r.ground_effect.taper_ratio.unwrap_or(1.0),
            ),
        ];
        for (p, v) in list {
            self.finite(p, v)?;
        }
        if r.gust_magnitude < 0.0 {
            return Err(self.err(
                "aerodynamics.gust_magnitude[ft/s]",
                format!("must not be negative, got {}", r.gust_magnitude),
            ));
        }
        // Checked whenever given: `--no-stall` aside, polar reads CLmax at the blend angle.
        // In floating point the open bound at 0 is the resolution of an angle of attack
        // near 1 rad: alpha +- alpha_blend with a smaller alpha_blend is alpha itself.
        let min_blend = f64::EPSILON.to_degrees();
        if let Some(ab) = r.stall.alpha_blend {
            if !(min_blend..=90.0).contains(&ab) {
                return Err(self.err(
                    "aerodynamics.stall.alpha_blend[deg]",
                    format!(
                        "must be in (0, 90] deg (at least {min_blend:.1e} deg, the double-precision \
                         resolution of an angle near 1 rad), got {ab}"
                    ),
                ));
            }
        }
        if let Some(m) = r.stall.blending_factor {
            self.positive("aerodynamics.stall.blending_factor", m)?;
        }
        let stall = match (r.stall.alpha_blend, r.stall.blending_factor) {
            (Some(ab), Some(m)) => Some(Stall::new(ab.to_radians(), m)),
            (None, _) if r.stall.use_stall_model => {
                return Err(self.err(
                    "aerodynamics.stall.alpha_blend[deg]",
                    "missing: required when use_stall_model is true",
                ))
            }
            (_, None) if r.stall.use_stall_model => {
                return Err(self.err(
                    "aerodynamics.stall.blending_factor",
                    "missing: required when use_stall_model is true",
                ))
            }
            _ => None,
        };
        let ground_effect = if r.ground_effect.use_ground_effect {
            let taper = r.ground_effect.taper_ratio.unwrap_or(1.0);
            if taper < 0.0 {
                return Err(self.err(
                    "aerodynamics.ground_effect.taper_ratio",
                    format!("must not be negative, got {taper}"),
                ));
            }
            // Tabulated when a flight first uses it, not here: runs without the lifting-line
            // model (--no-ground-effect, McCormick's) never do.
            Some(GroundEffect::new(span * span / area, taper))
        } else {
            None
        };
        Ok(AeroModel {
            lift: LiftCoefficients {
                cl0: r.cl.zero,
                alpha: r.cl.alpha,
                alpha_hat: r.cl.alpha_hat,
                qbar: r.cl.qbar,
            },
            side: SideCoefficients {
                beta: r.cs.beta,
                pbar: r.cs.pbar,
                lpbar: r.cs.lpbar,
                rbar: r.cs.rbar,
            },
            drag: DragCoefficients {
                l0: r.cd.l0,
                l: r.cd.l,
                l2: r.cd.l2,
                s2: r.cd.s2,
                qbar: r.cd.qbar,
                lqbar: r.cd.lqbar,
                l2qbar: r.cd.l2qbar,
            },
            roll: RollCoefficients {
                beta: r.roll.beta,
                pbar: r.roll.pbar,
                rbar: r.roll.rbar,
                lrbar: r.roll.lrbar,
            },
            pitch: PitchCoefficients {
                cm0: r.cm.zero,
                alpha: r.cm.alpha,
                alpha_hat: r.cm.alpha_hat,
                qbar: r.cm.qbar,
            },
            yaw: YawCoefficients {
                beta: r.cn.beta,
                pbar: r.cn.pbar,
                lpbar: r.cn.lpbar,
                rbar: r.cn.rbar,
            },
            stall,
            use_stall: r.stall.use_stall_model,
            ground_effect,
            gust_magnitude: r.gust_magnitude,
        })
    }
}
