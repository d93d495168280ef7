//! rerun `.rrd` output: the world (ground at ground altitude, launch platform), the
//! trajectory, the glider to scale moving on the `sim_time` timeline with body-axis arrows and
//! a marker of constant screen size, a side view (height against downrange, the height drawn
//! exaggerated with tick labels in true feet), time plots grouped by quantity with units in the
//! series names, the events, and a blueprint that lays these out.
//!
//! The recording's application id is the glider's name, its name says glider, energy, range
//! and flight time, and range, flight time, energy and the file are recording properties.
//!
//! The 3D world is NED-like (`RIGHT_HAND_Z_DOWN`) with its origin on the ground below the
//! launch point; lengths in feet. rerun stores f32 positions and xyzw quaternions.
//!
//! The blueprint is written with rerun's blueprint archetypes (not the SDK's `Blueprint`
//! builder, whose views in 0.36 take no view properties): it is what lets the 3D view follow
//! the glider (`EyeControls3D::tracking_entity`) and the side view open on the flight
//! (`VisualBounds2D`).

use std::path::Path;

use rerun::external::re_log_types::{BlueprintActivationCommand, RecordingId};
use rerun::external::re_sdk_types::blueprint::archetypes as bp;
use rerun::external::re_sdk_types::blueprint::components as bpc;
use rerun::external::re_sdk_types::blueprint::datatypes as bpd;

use crate::error::{Error, Result};
use crate::model::aircraft::Glider;
use crate::sim::dynamics::{idx, unit_quaternion};
use crate::sim::flight::FlightSummary;
use crate::sim::sampling::{FlightEvent, Sample};

/// Channels whose every sample is within this of zero are "flat" (the lateral channels of a
/// symmetric flight): logged, but left out of the plots.
const FLAT: f64 = 1e-9;

/// A plotted series: its entity path under `plots/<group>/`, its name with units, its colour
/// and its value at a sample.
struct Series {
    key: &'static str,
    name: &'static str,
    color: [u8; 3],
    value: Box<dyn Fn(&Sample) -> f64>,
}

/// Time plots of one quantity.
struct Group {
    key: &'static str,
    title: &'static str,
    series: Vec<Series>,
}

fn series(
    key: &'static str,
    name: &'static str,
    color: [u8; 3],
    value: impl Fn(&Sample) -> f64 + 'static,
) -> Series {
    Series {
        key,
        name,
        color,
        value: Box::new(value),
    }
}

const RED: [u8; 3] = [230, 80, 70];
const GREEN: [u8; 3] = [90, 190, 90];
const BLUE: [u8; 3] = [80, 140, 240];
const ORANGE: [u8; 3] = [240, 160, 40];
const VIOLET: [u8; 3] = [180, 110, 230];
const CYAN: [u8; 3] = [70, 200, 210];

fn groups(ground: f64) -> Vec<Group> {
    let euler = |k: usize| move |s: &Sample| s.euler()[k].to_degrees();
    vec![
        Group {
            key: "speed",
            title: "airspeed [ft/s]",
            series: vec![series("airspeed", "airspeed [ft/s]", BLUE, |s| {
                s.eval.airspeed
            })],
        },
        Group {
            key: "height",
            title: "height above ground [ft]",
            series: vec![series("height_agl", "height AGL [ft]", GREEN, move |s| {
                s.height_agl(ground)
            })],
        },
        Group {
            key: "angles",
            title: "angles [deg]",
            series: vec![
                series("alpha", "alpha [deg]", RED, |s| {
                    s.eval.flow.alpha.to_degrees()
                }),
                series("theta", "theta (elevation) [deg]", BLUE, euler(1)),
                series("beta", "beta [deg]", ORANGE, |s| {
                    s.eval.flow.beta.to_degrees()
                }),
                series("phi", "phi (bank) [deg]", VIOLET, euler(0)),
            ],
        },
        Group {
            key: "rates",
            title: "body rates [deg/s]",
            series: vec![
                series("p", "p (roll) [deg/s]", RED, |s| {
                    s.state[idx::P].to_degrees()
                }),
                series("q", "q (pitch) [deg/s]", GREEN, |s| {
                    s.state[idx::Q].to_degrees()
                }),
                series("r", "r (yaw) [deg/s]", BLUE, |s| {
                    s.state[idx::R].to_degrees()
                }),
            ],
        },
        Group {
            key: "coefficients",
            title: "coefficients [-]",
            series: vec![
                series("CL", "CL [-]", BLUE, |s| s.eval.coefficients.cl),
                series("CD", "CD [-]", RED, |s| s.eval.coefficients.cd),
                series("Cm", "Cm [-]", GREEN, |s| s.eval.coefficients.cm),
                series("CS", "CS [-]", ORANGE, |s| s.eval.coefficients.cs),
                series("Cl", "Cl (roll) [-]", VIOLET, |s| s.eval.coefficients.croll),
                series("Cn", "Cn (yaw) [-]", CYAN, |s| s.eval.coefficients.cn),
            ],
        },
        Group {
            key: "lift_to_drag",
            title: "L/D [-]",
            series: vec![series("L_D", "L/D [-]", ORANGE, |s| {
                let c = &s.eval.coefficients;
                if c.cd != 0.0 {
                    c.cl / c.cd
                } else {
                    0.0
                }
            })],
        },
    ]
}

fn rr_err(path: &Path) -> impl Fn(String) -> Error + '_ {
    move |e| Error::Write {
        file: path.to_path_buf(),
        reason: e,
    }
}

/// Write the `.rrd` file of a flight into `batch`.
pub fn write(
    batch: &mut crate::io::output::OutputBatch,
    path: &Path,
    glider: &Glider,
    samples: &[Sample],
    events: &[FlightEvent],
    summary: &FlightSummary,
) -> Result<()> {
    batch.write(path, |tmp| {
        write_to(tmp, path, glider, samples, events, summary)
    })
}

/// The glider's name as a rerun application id, whose characters are limited: others
/// (dots included) become '-' here rather than a hash suffix in rerun.
fn application_id(name: &str) -> rerun::ApplicationId {
    let id: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "_- ".contains(c) {
                c
            } else {
                '-'
            }
        })
        .take(120)
        .collect();
    rerun::ApplicationId::try_new(if id.trim().is_empty() {
        "glider".to_string()
    } else {
        id
    })
    .unwrap_or_else(|_| rerun::ApplicationId::unknown())
}

fn color([r, g, b]: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(r, g, b)
}

/// The largest of 1, 2, 5 times a power of ten not above `x` (x > 0).
fn nice_floor(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|v| *v <= x)
        .unwrap_or(p)
}

/// A tick spacing of 1, 2 or 5 times a power of ten giving at most about `n` ticks over `span`.
fn tick_step(span: f64, n: f64) -> f64 {
    let raw = span.max(1e-9) / n;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|v| *v >= raw)
        .unwrap_or(10.0 * p)
}

fn write_to(
    tmp: &Path,
    path: &Path,
    glider: &Glider,
    samples: &[Sample],
    events: &[FlightEvent],
    summary: &FlightSummary,
) -> Result<()> {
    let err = rr_err(path);
    let e = |r: std::result::Result<(), rerun::RecordingStreamError>| {
        r.map_err(|e| err(crate::io::output::error_reason(&e)))
    };
    let energy = summary
        .launch_energy_ft_lbf
        .map(|e| format!(" at {e:.2} ft-lbf"))
        .unwrap_or_default();
    let rec = rerun::RecordingStreamBuilder::new(application_id(&glider.name))
        .recording_name(format!(
            "{}{energy}: range {:.2} ft, {:.2} s",
            glider.name, summary.range_ft, summary.flight_time_s
        ))
        .save(tmp)
        .map_err(|e| err(crate::io::output::error_reason(&e)))?;
    let ground = glider.simulation.ground_altitude;
    let groups = groups(ground);
    let flat = |s: &Series| samples.iter().all(|x| (s.value)(x).abs() <= FLAT);
    let flat_names: Vec<&str> = groups
        .iter()
        .flat_map(|g| g.series.iter().filter(|s| flat(s)).map(|s| s.name))
        .collect();
    let side = SideView::new(samples, ground);

    // The blueprint first, so that a viewer opening the file lays it out from the start.
    let layout = Layout {
        glider: glider.name.clone(),
        range_ft: summary.range_ft,
        field: super::log_scene::field(samples),
        launch_height: crate::sim::launch::PLATFORM_HEIGHT,
        body_box: {
            let parts = super::log_scene::glider_parts(glider.wing_span, glider.mean_chord());
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for p in &parts {
                for k in 0..3 {
                    lo[k] = lo[k].min(p.center[k] - p.half_size[k]);
                    hi[k] = hi[k].max(p.center[k] + p.half_size[k]);
                }
            }
            (lo, hi)
        },
        plots: groups
            .iter()
            .filter_map(|g| {
                let shown: Vec<String> = g
                    .series
                    .iter()
                    .filter(|s| !flat(s))
                    .map(|s| format!("/plots/{}/{}", g.key, s.key))
                    .collect();
                (!shown.is_empty()).then(|| (g.title.to_string(), shown))
            })
            .collect(),
        side_bounds: side.bounds(),
        side_title: side.title(),
        t_end: summary.flight_time_s,
    };
    send_blueprint(&rec, &layout).map_err(|e| err(crate::io::output::error_reason(&e)))?;

    e(rec.send_property(
        "flight",
        &rerun::AnyValues::default()
            .with_component::<rerun::components::Scalar>("range_ft", [summary.range_ft])
            .with_component::<rerun::components::Scalar>("flight_time_s", [summary.flight_time_s])
            .with_component::<rerun::components::Scalar>(
                "launch_energy_ft_lbf",
                [summary.launch_energy_ft_lbf.unwrap_or(f64::NAN)],
            )
            .with_component::<rerun::components::Text>("glider", [glider.name.as_str()])
            .with_component::<rerun::components::Text>(
                "input_file",
                [glider.file.display().to_string()],
            ),
    ))?;

    world(&rec, glider, samples, summary, ground)
        .map_err(|e| err(crate::io::output::error_reason(&e)))?;
    side.log(&rec, samples, ground)
        .map_err(|e| err(crate::io::output::error_reason(&e)))?;

    rec.set_duration_secs("sim_time", samples.first().map(|s| s.time).unwrap_or(0.0));
    if !flat_names.is_empty() {
        e(rec.log(
            "events",
            &rerun::TextLog::new(format!(
                "not plotted, zero throughout this flight: {}",
                flat_names.join(", ")
            ))
            .with_level(rerun::TextLogLevel::DEBUG),
        ))?;
    }
    for ev in events {
        rec.set_duration_secs("sim_time", ev.time_s);
        let kind = serde_json::to_value(ev.kind).expect("event kind serializes");
        let level = if ev.kind == crate::sim::sampling::EventKind::StallOnset {
            rerun::TextLogLevel::WARN
        } else {
            rerun::TextLogLevel::INFO
        };
        e(rec.log(
            "events",
            &rerun::TextLog::new(format!(
                "{}: {}",
                kind.as_str().unwrap_or("event"),
                ev.detail
            ))
            .with_level(level),
        ))?;
    }

    let times: Vec<f64> = samples.iter().map(|s| s.time).collect();
    for g in &groups {
        for s in &g.series {
            let entity = format!("plots/{}/{}", g.key, s.key);
            e(rec.log_static(
                entity.as_str(),
                &rerun::SeriesLines::new()
                    .with_names([s.name])
                    .with_colors([color(s.color)])
                    .with_widths([1.5]),
            ))?;
            let values: Vec<f64> = samples.iter().map(&s.value).collect();
            let cols = rerun::Scalars::new(values)
                .columns_of_unit_batches()
                .map_err(|e| err(crate::io::output::error_reason(&e)))?;
            e(rec.send_columns(
                entity.as_str(),
                [rerun::TimeColumn::new_duration_secs(
                    "sim_time",
                    times.iter().copied(),
                )],
                cols,
            ))?;
        }
    }
    rec.flush_blocking()
        .map_err(|e| err(crate::io::output::error_reason(&e)))?;
    drop(rec);
    Ok(())
}

/// The 3D world: ground, platform, glider, trajectory, touchdown.
fn world(
    rec: &rerun::RecordingStream,
    glider: &Glider,
    samples: &[Sample],
    summary: &FlightSummary,
    ground: f64,
) -> std::result::Result<(), rerun::RecordingStreamError> {
    let b = glider.wing_span as f32;
    let f = super::log_scene::field(samples);
    rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_DOWN())?;
    // Ground at ground altitude (world z = 0), under the whole flight.
    rec.log_static(
        "world/ground",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [(
                (0.5 * (f.north.0 + f.north.1)) as f32,
                (0.5 * (f.east.0 + f.east.1)) as f32,
                0.05,
            )],
            [(
                (0.5 * (f.north.1 - f.north.0)) as f32,
                (0.5 * (f.east.1 - f.east.0)) as f32,
                0.05,
            )],
        )
        .with_colors([rerun::Color::from_rgb(110, 160, 90)])
        .with_fill_mode(rerun::FillMode::Solid),
    )?;
    let h = crate::sim::launch::PLATFORM_HEIGHT as f32;
    rec.log_static(
        "world/platform",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [(-2.0, 0.0, -h / 2.0)],
            [(2.0, 2.0, h / 2.0)],
        )
        .with_colors([rerun::Color::from_rgb(150, 120, 90)])
        .with_fill_mode(rerun::FillMode::Solid),
    )?;
    // The label at the platform's foot, away from the glider on top of it.
    rec.log_static(
        "world/platform/label",
        &rerun::Points3D::new([(-2.0, 0.0, -2.0)])
            .with_radii([rerun::Radius::new_ui_points(0.1)])
            .with_labels([format!("launch platform ({h} ft)")]),
    )?;
    let parts = super::log_scene::glider_parts(glider.wing_span, glider.mean_chord());
    rec.log_static(
        "world/glider/body",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            parts
                .iter()
                .map(|p| p.center.map(|v| v as f32))
                .collect::<Vec<_>>(),
            parts
                .iter()
                .map(|p| p.half_size.map(|v| v as f32))
                .collect::<Vec<_>>(),
        )
        .with_colors([rerun::Color::from_rgb(235, 235, 245)])
        .with_fill_mode(rerun::FillMode::Solid),
    )?;
    // Body axes x (red), y (green), z (blue), unlabelled: labels on a 9 ft glider pile up.
    rec.log_static(
        "world/glider/axes",
        &rerun::Arrows3D::from_vectors([
            (0.4 * b, 0.0, 0.0),
            (0.0, 0.4 * b, 0.0),
            (0.0, 0.0, 0.4 * b),
        ])
        .with_colors([
            rerun::Color::from_rgb(230, 40, 40),
            rerun::Color::from_rgb(40, 200, 40),
            rerun::Color::from_rgb(40, 80, 230),
        ]),
    )?;
    // A marker of constant screen size: the glider stays visible in a field of 1,000 ft.
    rec.log_static(
        "world/glider/marker",
        &rerun::Points3D::new([(0.0, 0.0, 0.0)])
            .with_radii([rerun::Radius::new_ui_points(5.0)])
            .with_colors([rerun::Color::from_rgb(255, 140, 0)]),
    )?;

    let position = |s: &Sample| {
        let y = &s.state;
        [
            y[idx::X] as f32,
            y[idx::Y] as f32,
            (y[idx::Z] + ground) as f32,
        ]
    };
    for s in samples {
        rec.set_duration_secs("sim_time", s.time);
        let q = unit_quaternion(&s.state);
        rec.log(
            "world/glider",
            &rerun::Transform3D::from_translation_rotation(
                position(s),
                rerun::Quaternion::from_xyzw([q[1] as f32, q[2] as f32, q[3] as f32, q[0] as f32]),
            ),
        )?;
    }
    // The whole trajectory once (logging a growing strip each sample is O(n^2) in size).
    let points: Vec<[f32; 3]> = samples.iter().map(position).collect();
    let last = points.last().copied().unwrap_or([0.0; 3]);
    rec.log_static(
        "world/trajectory",
        &rerun::LineStrips3D::new([points])
            .with_radii([rerun::Radius::new_ui_points(1.0)])
            .with_colors([rerun::Color::from_rgb(255, 170, 40)]),
    )?;
    rec.log_static(
        "world/touchdown",
        &rerun::Points3D::new([last])
            .with_radii([rerun::Radius::new_ui_points(4.0)])
            .with_colors([rerun::Color::from_rgb(220, 30, 30)])
            .with_labels([format!(
                "touchdown: range {:.2} ft at {:.2} s",
                summary.range_ft, summary.flight_time_s
            )]),
    )?;
    Ok(())
}

/// The side view: height against downrange in a 2D view, the height drawn `scale` times
/// larger so that 50 ft of height is readable against 1,400 ft of range; grid lines and
/// tick labels are in true feet. 2D views have y down: a height h is drawn at y = -scale h.
struct SideView {
    scale: f64,
    x: (f64, f64),
    top: f64,
    x_step: f64,
    h_step: f64,
}

impl SideView {
    /// The view cell is about three times as wide as high.
    const ASPECT: f64 = 3.0;

    fn new(samples: &[Sample], ground: f64) -> Self {
        // The platform stands 4 ft behind the launch point.
        let mut x = (-4.0f64, 0.0f64);
        let mut top = crate::sim::launch::PLATFORM_HEIGHT;
        for s in samples {
            x = (x.0.min(s.state[idx::X]), x.1.max(s.state[idx::X]));
            top = top.max(s.height_agl(ground));
        }
        let h_step = tick_step(top, 5.0);
        let top = (top / h_step).ceil() * h_step;
        let scale = nice_floor(((x.1 - x.0) / (Self::ASPECT * top)).max(1.0));
        // Eight downrange labels across the full width; fewer when the drawing is narrower.
        let width = ((x.1 - x.0) / (Self::ASPECT * scale * top)).min(1.0);
        let x_step = tick_step(x.1 - x.0, (8.0 * width).max(2.0));
        let x = (x.0, (x.1 / x_step).ceil() * x_step);
        SideView {
            scale,
            x,
            top,
            x_step,
            h_step,
        }
    }

    fn y(&self, h: f64) -> f32 {
        (-self.scale * h) as f32
    }

    fn title(&self) -> String {
        if self.scale > 1.0 {
            format!(
                "side view: height [ft] against downrange [ft], height drawn x{}",
                self.scale
            )
        } else {
            "side view: height [ft] against downrange [ft]".to_string()
        }
    }

    /// Visible range: the flight, the tick labels left of and below it.
    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let w = self.x.1 - self.x.0;
        let hy = self.scale * self.top;
        (
            [self.x.0 - 0.1 * w, self.x.1 + 0.04 * w],
            [-hy - 0.1 * hy, 0.22 * hy],
        )
    }

    fn log(
        &self,
        rec: &rerun::RecordingStream,
        samples: &[Sample],
        ground: f64,
    ) -> std::result::Result<(), rerun::RecordingStreamError> {
        let (x0, x1) = (self.x.0 as f32, self.x.1 as f32);
        let gray = rerun::Color::from_rgb(90, 90, 100);
        let text = rerun::Color::from_rgb(210, 210, 215);
        let heights: Vec<f64> = (0..=(self.top / self.h_step).round() as i64)
            .map(|k| k as f64 * self.h_step)
            .collect();
        let downranges: Vec<f64> = ((self.x.0 / self.x_step).ceil() as i64
            ..=(self.x.1 / self.x_step).floor() as i64)
            .map(|k| k as f64 * self.x_step)
            .collect();
        rec.log_static(
            "side/grid",
            &rerun::LineStrips2D::new(
                heights
                    .iter()
                    .map(|h| vec![[x0, self.y(*h)], [x1, self.y(*h)]])
                    .chain(
                        downranges
                            .iter()
                            .map(|x| vec![[*x as f32, self.y(0.0)], [*x as f32, self.y(self.top)]]),
                    ),
            )
            .with_radii([rerun::Radius::new_ui_points(0.5)])
            .with_colors([gray]),
        )?;
        let dx = (0.05 * (self.x.1 - self.x.0)) as f32;
        rec.log_static(
            "side/height_ticks",
            &rerun::Points2D::new(heights.iter().map(|h| [x0 - dx, self.y(*h)]))
                .with_radii([rerun::Radius::new_ui_points(0.1)])
                .with_colors([text])
                .with_labels(heights.iter().map(|h| format!("{h} ft"))),
        )?;
        let dy = (0.08 * self.scale * self.top) as f32;
        rec.log_static(
            "side/downrange_ticks",
            &rerun::Points2D::new(downranges.iter().map(|x| [*x as f32, dy]))
                .with_radii([rerun::Radius::new_ui_points(0.1)])
                .with_colors([text])
                .with_labels(downranges.iter().map(|x| format!("{x} ft"))),
        )?;
        rec.log_static(
            "side/ground",
            &rerun::LineStrips2D::new([[[x0, 0.0], [x1, 0.0]]])
                .with_radii([rerun::Radius::new_ui_points(1.5)])
                .with_colors([rerun::Color::from_rgb(110, 160, 90)]),
        )?;
        let h = crate::sim::launch::PLATFORM_HEIGHT;
        rec.log_static(
            "side/platform",
            &rerun::Boxes2D::from_mins_and_sizes([(-4.0, self.y(h))], [(4.0, -self.y(h))])
                .with_colors([rerun::Color::from_rgb(150, 120, 90)]),
        )?;
        let point = |s: &Sample| [s.state[idx::X] as f32, self.y(s.height_agl(ground))];
        rec.log_static(
            "side/trajectory",
            &rerun::LineStrips2D::new([samples.iter().map(point).collect::<Vec<_>>()])
                .with_radii([rerun::Radius::new_ui_points(1.0)])
                .with_colors([rerun::Color::from_rgb(255, 170, 40)]),
        )?;
        let positions: Vec<[f32; 2]> = samples.iter().map(point).collect();
        rec.send_columns(
            "side/glider",
            [rerun::TimeColumn::new_duration_secs(
                "sim_time",
                samples.iter().map(|s| s.time),
            )],
            rerun::Points2D::update_fields()
                .with_positions(positions)
                .columns_of_unit_batches()?,
        )?;
        rec.log_static(
            "side/glider",
            &rerun::Points2D::update_fields()
                .with_radii([rerun::Radius::new_ui_points(5.0)])
                .with_colors([rerun::Color::from_rgb(255, 140, 0)]),
        )?;
        Ok(())
    }
}

/// What the blueprint needs to know about the flight.
struct Layout {
    glider: String,
    range_ft: f64,
    field: super::log_scene::Field,
    launch_height: f64,
    /// Bounding box of the glider drawing in body axes [ft].
    body_box: ([f64; 3], [f64; 3]),
    /// (title, entity paths) of each time plot.
    plots: Vec<(String, Vec<String>)>,
    side_bounds: ([f64; 2], [f64; 2]),
    side_title: String,
    /// Flight time [s]: the plots' time axis.
    t_end: f64,
}

/// A blueprint id from a name (SplitMix64 of its bytes): the same flight gives the same file.
fn blueprint_id(name: &str) -> rerun::datatypes::Uuid {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = |x: u64| {
        h = h.wrapping_add(x).wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = h;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for b in name.bytes() {
        next(b as u64);
    }
    let (a, b) = (next(1), next(2));
    let mut bytes = [0u8; 16];
    bytes[..8].copy_from_slice(&a.to_le_bytes());
    bytes[8..].copy_from_slice(&b.to_le_bytes());
    bytes.into()
}

/// The blueprint store of a recording under construction.
struct Blueprint {
    rec: rerun::RecordingStream,
}

impl Blueprint {
    /// A view (class "3D", "2D", "TimeSeries", "TextLog") showing `contents` (query
    /// expressions) under `origin`, with view properties; returns its blueprint path.
    fn view(
        &self,
        name: &str,
        class: &str,
        origin: &str,
        contents: &[String],
        properties: &[(&str, &dyn rerun::AsComponents)],
    ) -> std::result::Result<String, rerun::RecordingStreamError> {
        let path = format!("view/{}", blueprint_id(&format!("view {name}")));
        self.rec.log(
            format!("{path}/ViewContents"),
            &bp::ViewContents::new(
                contents
                    .iter()
                    .map(|q| bpc::QueryExpression(q.as_str().into())),
            ),
        )?;
        self.rec.log(
            path.as_str(),
            &bp::ViewBlueprint::new(bpc::ViewClass(class.into()))
                .with_display_name(name)
                .with_space_origin(origin),
        )?;
        for (archetype, value) in properties {
            self.rec.log(format!("{path}/{archetype}"), *value)?;
        }
        Ok(path)
    }

    /// A container of `kind` holding `children` (blueprint paths) with relative sizes.
    fn container(
        &self,
        name: &str,
        kind: bpc::ContainerKind,
        children: &[String],
        shares: &[f32],
    ) -> std::result::Result<(String, rerun::datatypes::Uuid), rerun::RecordingStreamError> {
        let id = blueprint_id(&format!("container {name}"));
        let mut c = bp::ContainerBlueprint::new(kind)
            .with_display_name(name)
            .with_contents(
                children
                    .iter()
                    .map(|p| bpc::IncludedContent(p.as_str().into())),
            );
        let shares = shares.iter().copied();
        c = match kind {
            bpc::ContainerKind::Vertical => c.with_row_shares(shares.map(bpc::RowShare::from)),
            _ => c.with_col_shares(shares.map(bpc::ColumnShare::from)),
        };
        let path = format!("container/{id}");
        self.rec.log(path.as_str(), &c)?;
        Ok((path, id))
    }
}

/// Lay the viewer out: a large 3D view following the glider, beside it the whole field from
/// the side, the side view and the events; below, one time plot per quantity on `sim_time`.
/// Sent as the active and default blueprint of the glider's application id.
fn send_blueprint(
    rec: &rerun::RecordingStream,
    layout: &Layout,
) -> std::result::Result<(), rerun::RecordingStreamError> {
    let (store, storage) = rerun::RecordingStreamBuilder::new(application_id(&layout.glider))
        .recording_id(RecordingId::random())
        .blueprint()
        .memory()?;
    store.set_time_sequence("blueprint", 0);
    let bp = Blueprint { rec: store };
    let everything = ["$origin/**".to_string()];

    // Follow: orbit the glider from behind, to its right and above. The viewer tracks an
    // entity by its own bounding box (the body boxes, not the transform above them), and when
    // tracking starts before the data are in, it moves the eye to 1.5 times the box's
    // bounding-sphere radius: the eye is put at that distance so that both starts agree.
    let h = -layout.launch_height;
    let (lo, hi) = layout.body_box;
    let center: Vec<f64> = (0..3).map(|k| 0.5 * (lo[k] + hi[k])).collect();
    let radius = 0.5 * (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
    let direction = [-1.6f64, 1.1, -0.55];
    let norm = direction.iter().map(|v| v * v).sum::<f64>().sqrt();
    let eye: Vec<f32> = (0..3)
        .map(|k| {
            let target = center[k] + if k == 2 { h } else { 0.0 };
            (target + 1.5 * radius * direction[k] / norm) as f32
        })
        .collect();
    let follow = bp::EyeControls3D::new()
        .with_kind(bpc::Eye3DKind::Orbital)
        .with_tracking_entity("/world/glider/body")
        .with_look_target([center[0] as f32, center[1] as f32, (center[2] + h) as f32])
        .with_position([eye[0], eye[1], eye[2]]);
    let follow_view = bp.view(
        &format!("{}: following the glider", layout.glider),
        "3D",
        "/world",
        &everything,
        &[("EyeControls3D", &follow)],
    )?;
    // The whole field seen from the side (east), a little above.
    let f = &layout.field;
    let (cx, cy) = (0.5 * (f.north.0 + f.north.1), 0.5 * (f.east.0 + f.east.1));
    let w = (f.north.1 - f.north.0).max(f.east.1 - f.east.0);
    let overview = bp::EyeControls3D::new()
        .with_kind(bpc::Eye3DKind::Orbital)
        .with_look_target([cx as f32, cy as f32, (0.5 * h) as f32])
        .with_position([cx as f32, (cy + 0.55 * w) as f32, (-0.12 * w) as f32]);
    let overview_view = bp.view(
        &format!("field: range {:.2} ft", layout.range_ft),
        "3D",
        "/world",
        &everything,
        &[("EyeControls3D", &overview)],
    )?;
    let ([x0, x1], [y0, y1]) = layout.side_bounds;
    let bounds = bp::VisualBounds2D::new(rerun::datatypes::Range2D {
        x_range: [x0, x1].into(),
        y_range: [y0, y1].into(),
    });
    let side_view = bp.view(
        &layout.side_title,
        "2D",
        "/side",
        &everything,
        &[("VisualBounds2D", &bounds)],
    )?;
    // Time, level and text: the entity path is always `/events`.
    let column = |kind, visible: bool| {
        bpc::TextLogColumn(bpd::TextLogColumn {
            visible: visible.into(),
            kind,
        })
    };
    let columns = bp::TextLogColumns::new().with_text_log_columns([
        column(bpd::TextLogColumnKind::EntityPath, false),
        column(bpd::TextLogColumnKind::LogLevel, true),
        column(bpd::TextLogColumnKind::Body, true),
    ]);
    let events_view = bp.view(
        "events",
        "TextLog",
        "/events",
        &everything,
        &[("TextLogColumns", &columns)],
    )?;
    let legend = bp::PlotLegend::new().with_corner(bpc::Corner2D::RightBottom);
    // The whole flight on the time axis (the viewer's default is a window about the cursor).
    let ns = |t: f64| rerun::datatypes::TimeInt((t * 1e9).round() as i64);
    let time_axis = bp::TimeAxis::new()
        .with_link(bpc::LinkAxis::Independent)
        .with_view_range(bpc::TimeRange(rerun::datatypes::TimeRange {
            start: rerun::datatypes::TimeRangeBoundary::Absolute(ns(0.0)),
            end: rerun::datatypes::TimeRangeBoundary::Absolute(ns(layout.t_end)),
        }));
    let mut plots = Vec::new();
    for (title, entities) in &layout.plots {
        let origin = entities
            .first()
            .and_then(|e| e.rsplit_once('/'))
            .map(|(parent, _)| parent.to_string())
            .unwrap_or_else(|| "/plots".into());
        plots.push(bp.view(
            title,
            "TimeSeries",
            &origin,
            entities,
            &[("PlotLegend", &legend), ("TimeAxis", &time_axis)],
        )?);
    }

    let (right, _) = bp.container(
        "field, side view, events",
        bpc::ContainerKind::Vertical,
        &[overview_view, side_view, events_view],
        &[0.42, 0.36, 0.22],
    )?;
    let (top, _) = bp.container(
        "3D",
        bpc::ContainerKind::Horizontal,
        &[follow_view, right],
        &[0.56, 0.44],
    )?;
    let n = plots.len().max(1) as f32;
    let (bottom, _) = bp.container(
        "time plots",
        bpc::ContainerKind::Horizontal,
        &plots,
        &vec![1.0 / n; plots.len()],
    )?;
    let (_, root) = bp.container(
        &layout.glider,
        bpc::ContainerKind::Vertical,
        &[top, bottom],
        &[0.62, 0.38],
    )?;
    bp.rec.log(
        "viewport",
        &bp::ViewportBlueprint::new()
            .with_root_container(bpc::RootContainer(root))
            .with_auto_layout(false)
            .with_auto_views(false),
    )?;
    bp.rec.log(
        "blueprint_panel",
        &bp::PanelBlueprint::new().with_state(bpc::PanelState::Collapsed),
    )?;
    bp.rec.log(
        "selection_panel",
        &bp::PanelBlueprint::new().with_state(bpc::PanelState::Collapsed),
    )?;
    bp.rec.log(
        "time_panel",
        &bp::TimePanelBlueprint::new()
            .with_state(bpc::PanelState::Collapsed)
            .with_timeline("sim_time")
            .with_play_state(bpc::PlayState::Paused),
    )?;
    let msgs = storage.take();
    let Some(id) = msgs.first().map(|m| m.store_id().clone()) else {
        return Ok(());
    };
    rec.send_blueprint(
        msgs,
        BlueprintActivationCommand {
            blueprint_id: id,
            make_active: true,
            make_default: true,
        },
    );
    Ok(())
}
