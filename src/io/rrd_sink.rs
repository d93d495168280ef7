//! rerun `.rrd` output: the world (ground plane at ground altitude, launch platform), the
//! trajectory, the glider drawn to scale from its span and chord moving on the `sim_time`
//! timeline with body-axis arrows, scalar plots, and a touchdown marker with the range.
//!
//! The world is NED-like (`RIGHT_HAND_Z_DOWN`) with its origin on the ground below the
//! launch point; lengths in feet. rerun stores f32 positions and xyzw quaternions.

use std::path::Path;

use crate::error::{Error, Result};
use crate::model::aircraft::Glider;
use crate::sim::dynamics::{idx, unit_quaternion};
use crate::sim::flight::FlightSummary;
use crate::sim::sampling::{FlightEvent, Sample};

/// A plotted quantity: its entity path and its value at a sample.
type Series = (&'static str, Box<dyn Fn(&Sample) -> f64>);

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

fn write_to(
    tmp: &Path,
    path: &Path,
    glider: &Glider,
    samples: &[Sample],
    events: &[FlightEvent],
    summary: &FlightSummary,
) -> Result<()> {
    let err = rr_err(path);
    let rec = rerun::RecordingStreamBuilder::new("glidersim")
        .save(tmp)
        .map_err(|e| err(e.to_string()))?;
    let e =
        |r: std::result::Result<(), rerun::RecordingStreamError>| r.map_err(|e| err(e.to_string()));
    let ground = glider.simulation.ground_altitude;
    let (b, c) = (glider.wing_span as f32, glider.mean_chord() as f32);
    let extent = (summary.range_ft.abs().max(100.0) * 1.2) as f32;

    e(rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_DOWN()))?;
    // Ground plane at ground altitude (world z = 0) and the 50 ft launch platform.
    e(rec.log_static(
        "world/ground",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [(extent / 2.0, 0.0, 0.05)],
            [(extent * 0.6, extent * 0.3, 0.05)],
        )
        .with_colors([rerun::Color::from_rgb(110, 160, 90)])
        .with_fill_mode(rerun::FillMode::Solid),
    ))?;
    let h = crate::sim::launch::PLATFORM_HEIGHT as f32;
    e(rec.log_static(
        "world/platform",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [(-2.0, 0.0, -h / 2.0)],
            [(2.0, 2.0, h / 2.0)],
        )
        .with_colors([rerun::Color::from_rgb(150, 120, 90)])
        .with_labels(["launch platform (50 ft)"]),
    ))?;
    // The glider to scale: wing b x c, tail 0.3 b at 0.5 b behind, fuselage 0.65 b, fin.
    e(rec.log_static(
        "world/glider/body",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [
                (0.0, 0.0, 0.0),
                (-0.5 * b, 0.0, 0.0),
                (-0.2 * b, 0.0, 0.0),
                (-0.5 * b, 0.0, -0.1 * b),
            ],
            [
                (c / 2.0, b / 2.0, 0.02 * c),
                (c / 2.0, 0.15 * b, 0.02 * c),
                (0.325 * b, 0.03, 0.03),
                (c / 2.0, 0.02 * c, 0.1 * b),
            ],
        )
        .with_colors([rerun::Color::from_rgb(230, 230, 240)])
        .with_fill_mode(rerun::FillMode::Solid),
    ))?;
    e(rec.log_static(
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
        ])
        .with_labels(["x body", "y body", "z body"]),
    ))?;

    let world = |s: &Sample| {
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
        e(rec.log(
            "world/glider",
            &rerun::Transform3D::from_translation_rotation(
                world(s),
                rerun::Quaternion::from_xyzw([q[1] as f32, q[2] as f32, q[3] as f32, q[0] as f32]),
            ),
        ))?;
    }
    // The whole trajectory once (logging a growing strip each sample is O(n^2) in size).
    let points: Vec<[f32; 3]> = samples.iter().map(world).collect();
    e(rec.log_static(
        "world/trajectory",
        &rerun::LineStrips3D::new([points.clone()]),
    ))?;
    let last = points.last().copied().unwrap_or([0.0; 3]);
    e(rec.log_static(
        "world/touchdown",
        &rerun::Points3D::new([last])
            .with_radii([0.6])
            .with_colors([rerun::Color::from_rgb(220, 30, 30)])
            .with_labels([format!(
                "touchdown: range {:.2} ft at {:.2} s",
                summary.range_ft, summary.flight_time_s
            )]),
    ))?;
    for ev in events {
        rec.set_duration_secs("sim_time", ev.time_s);
        e(rec.log(
            "events",
            &rerun::TextLog::new(format!("{:?}: {}", ev.kind, ev.detail)),
        ))?;
    }

    let times: Vec<f64> = samples.iter().map(|s| s.time).collect();
    let series: Vec<Series> = vec![
        ("plots/airspeed_ft_s", Box::new(|s| s.eval.airspeed)),
        (
            "plots/alpha_deg",
            Box::new(|s| s.eval.flow.alpha.to_degrees()),
        ),
        (
            "plots/beta_deg",
            Box::new(|s| s.eval.flow.beta.to_degrees()),
        ),
        (
            "plots/height_agl_ft",
            Box::new(move |s| s.height_agl(ground)),
        ),
        (
            "plots/lift_to_drag",
            Box::new(|s| {
                let c = &s.eval.coefficients;
                if c.cd != 0.0 {
                    c.cl / c.cd
                } else {
                    0.0
                }
            }),
        ),
        ("plots/rates/pbar", Box::new(|s| s.eval.flow.pbar)),
        ("plots/rates/qbar", Box::new(|s| s.eval.flow.qbar)),
        ("plots/rates/rbar", Box::new(|s| s.eval.flow.rbar)),
        (
            "plots/coefficients/CL",
            Box::new(|s| s.eval.coefficients.cl),
        ),
        (
            "plots/coefficients/CD",
            Box::new(|s| s.eval.coefficients.cd),
        ),
        (
            "plots/coefficients/CS",
            Box::new(|s| s.eval.coefficients.cs),
        ),
        (
            "plots/coefficients/Cl",
            Box::new(|s| s.eval.coefficients.croll),
        ),
        (
            "plots/coefficients/Cm",
            Box::new(|s| s.eval.coefficients.cm),
        ),
        (
            "plots/coefficients/Cn",
            Box::new(|s| s.eval.coefficients.cn),
        ),
    ];
    for (entity, f) in &series {
        let values: Vec<f64> = samples.iter().map(f).collect();
        let cols = rerun::Scalars::new(values)
            .columns_of_unit_batches()
            .map_err(|e| err(e.to_string()))?;
        e(rec.send_columns(
            *entity,
            [rerun::TimeColumn::new_duration_secs(
                "sim_time",
                times.iter().copied(),
            )],
            cols,
        ))?;
    }
    rec.flush_blocking().map_err(|e| err(e.to_string()))?;
    drop(rec);
    Ok(())
}
