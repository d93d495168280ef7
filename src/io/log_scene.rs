//! What both flight logs draw: log times, the z-up world, the glider to scale and the field
//! under the flight. Shared by the MCAP and rerun sinks; depends on neither.

/// Nanoseconds of a time in seconds.
pub fn nanos(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

/// Earth NED position and body-to-NED quaternion (w, x, y, z) converted to a z-up world
/// (x north, y west, z up) and a forward-left-up body: both frames turn by 180 deg about x,
/// so (x, y, z) -> (x, -y, -z) and the quaternion (w, x, y, z) -> (w, x, -y, -z).
pub fn z_up(position_ned: [f64; 3], q_ned: [f64; 4]) -> ([f64; 3], [f64; 4]) {
    (
        [position_ned[0], -position_ned[1], -position_ned[2]],
        [q_ned[0], q_ned[1], -q_ned[2], -q_ned[3]],
    )
}

/// One box of the glider drawing: centre and half sizes in body axes from the CG
/// (x forward, y right, z down) [ft].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GliderPart {
    pub name: &'static str,
    pub center: [f64; 3],
    pub half_size: [f64; 3],
}

/// The glider to scale from what the course file gives, its reference span b and mean chord
/// c = S/b [ft]: the wing b x c at the CG; a horizontal tail 0.3 b x c and a fin 0.2 b tall,
/// both 0.5 b behind the CG; a fuselage 0.65 b long. Plates are 0.04 c thick. The file has no
/// tail geometry, so tail, fin and fuselage are proportions, not the design.
pub(crate) fn glider_parts(span: f64, chord: f64) -> [GliderPart; 4] {
    let (b, c, t) = (span, chord, 0.02 * chord);
    [
        GliderPart {
            name: "wing",
            center: [0.0, 0.0, 0.0],
            half_size: [c / 2.0, b / 2.0, t],
        },
        GliderPart {
            name: "horizontal tail",
            center: [-0.5 * b, 0.0, 0.0],
            half_size: [c / 2.0, 0.15 * b, t],
        },
        GliderPart {
            name: "fuselage",
            center: [-0.2 * b, 0.0, 0.0],
            half_size: [0.325 * b, 0.015 * b, 0.015 * b],
        },
        GliderPart {
            name: "fin",
            center: [-0.5 * b, 0.0, -0.1 * b],
            half_size: [c / 2.0, t, 0.1 * b],
        },
    ]
}

/// The ground drawn under a flight: world north and east bounds [ft] of the trajectory and
/// the launch platform (4 ft behind the launch point), plus a margin of 10% of the longer
/// side, at least 20 ft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Field {
    pub north: (f64, f64),
    pub east: (f64, f64),
}

pub(crate) fn field(samples: &[crate::sim::sampling::Sample]) -> Field {
    use crate::sim::dynamics::idx;
    let (mut n, mut e) = ((-4.0f64, 0.0f64), (-2.0f64, 2.0f64));
    for s in samples {
        n = (n.0.min(s.state[idx::X]), n.1.max(s.state[idx::X]));
        e = (e.0.min(s.state[idx::Y]), e.1.max(s.state[idx::Y]));
    }
    let m = (0.1 * (n.1 - n.0).max(e.1 - e.0)).max(20.0);
    Field {
        north: (n.0 - m, n.1 + m),
        east: (e.0 - m, e.1 + m),
    }
}
