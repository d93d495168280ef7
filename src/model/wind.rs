//! Wind and gust fields in earth axes (north, east, down) [ft/s].
//!
//! The equations of motion keep the body velocity relative to the earth; the aerodynamics
//! see the air-relative velocity (u, v, w) - R^T W, and alpha_hat includes the rate of change
//! of the wind along the path, so any field supplies its velocity and its total time rate.

use std::fmt::Debug;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A wind field: velocity of the air relative to the earth, in earth axes [ft/s].
pub trait Wind: Send + Sync + Debug {
    /// Wind velocity W at time t [s] and earth position p [ft] (z down).
    fn velocity(&self, t: f64, position: [f64; 3]) -> [f64; 3];
    /// Total rate dW/dt = dW/dt|_p + (dW/dp) p_dot along a path with velocity `p_dot`.
    fn rate(&self, t: f64, position: [f64; 3], p_dot: [f64; 3]) -> [f64; 3];
    /// Velocity and total rate together: the equations of motion need both at every
    /// evaluation, and a field that computes them from the same terms (the gusts' exponential
    /// and sine) overrides this to do it once.
    fn velocity_and_rate(
        &self,
        t: f64,
        position: [f64; 3],
        p_dot: [f64; 3],
    ) -> ([f64; 3], [f64; 3]) {
        (self.velocity(t, position), self.rate(t, position, p_dot))
    }
    /// Times [s] where the field or its rate jumps (integrators restart there).
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// A wind that is the same everywhere and at all times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyWind(pub [f64; 3]);

impl Wind for SteadyWind {
    fn velocity(&self, _t: f64, _p: [f64; 3]) -> [f64; 3] {
        self.0
    }
    fn rate(&self, _t: f64, _p: [f64; 3], _v: [f64; 3]) -> [f64; 3] {
        [0.0; 3]
    }
}

/// A horizontal wind varying linearly with altitude h = -z: W = (base + gradient h) along
/// `direction` (a unit horizontal vector in earth axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearShear {
    /// Speed at sea level [ft/s].
    pub base: f64,
    /// d(speed)/d(altitude) [1/s].
    pub gradient: f64,
    pub direction: [f64; 3],
}

impl Wind for LinearShear {
    fn velocity(&self, _t: f64, p: [f64; 3]) -> [f64; 3] {
        let s = self.base + self.gradient * -p[2];
        self.direction.map(|d| d * s)
    }
    fn rate(&self, _t: f64, _p: [f64; 3], v: [f64; 3]) -> [f64; 3] {
        let s_dot = self.gradient * -v[2];
        self.direction.map(|d| d * s_dot)
    }
}

/// SplitMix64: a small, fast, portable generator, so that a seed gives the same gusts on
/// every machine and thread count.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

/// One decaying-sine gust event on one axis:
/// w(t) = A e^(-d (t - t0)) sin(2 pi (t - t0)/T) for t0 <= t <= t0 + ln(100)/d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustEvent {
    /// Start t0 [s].
    pub start: f64,
    /// Amplitude A [ft/s].
    pub amplitude: f64,
    /// Period T [s].
    pub period: f64,
    /// Decay rate d [1/s].
    pub decay: f64,
}

impl GustEvent {
    /// End of the event, when the envelope has fallen to 1% [s].
    pub fn end(&self) -> f64 {
        self.start + 100f64.ln() / self.decay
    }
    /// Velocity and its time derivative at t.
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64) {
        if t < self.start || t > self.end() {
            return (0.0, 0.0);
        }
        let s = t - self.start;
        let w = 2.0 * std::f64::consts::PI / self.period;
        let env = self.amplitude * (-self.decay * s).exp();
        let (sn, cs) = (w * s).sin_cos();
        (env * sn, env * (w * cs - self.decay * sn))
    }
}

/// The course-family gust model (reference `model.md` section 2): on each earth axis a
/// sequence of decaying-sine events, amplitude uniform in [-G, G], period uniform in 1-5 s,
/// decay rate ln 2/U(0.05, 0.5) s, each lasting ln(100)/decay, the next starting 1-3 s after
/// the previous one ends, the first at 1-10 s. Seeded and reproducible.
///
/// Each axis draws from its own SplitMix64 stream (seeded from the field's seed), so the
/// events of an axis do not depend on how far the others were drawn: a field drawn to a longer
/// duration starts with exactly the events of a shorter one ([`GustField::extended`]), and a
/// flight can draw its gusts as far as it flies instead of for the whole time limit.
#[derive(Debug)]
pub struct GustField {
    magnitude: f64,
    seed: u64,
    /// Events are drawn while their start is before this time [s].
    horizon: f64,
    /// Events per axis (north, east, down), in time order, not overlapping.
    axes: [Vec<GustEvent>; 3],
    /// The same events with their end and angular frequency computed once (the hot path).
    compiled: [Vec<Compiled>; 3],
    /// Index of the event found last on each axis: a hint that saves the search when the
    /// integrator asks for nearby times, as it does; any value gives the same answer.
    hint: [AtomicUsize; 3],
}

/// A gust event ready for evaluation: w = A e^(-d s) sin(omega s), s = t - start, active on
/// [start, end].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Compiled {
    start: f64,
    end: f64,
    amplitude: f64,
    omega: f64,
    decay: f64,
}

impl Compiled {
    fn of(e: &GustEvent) -> Self {
        Compiled {
            start: e.start,
            end: e.end(),
            amplitude: e.amplitude,
            omega: 2.0 * std::f64::consts::PI / e.period,
            decay: e.decay,
        }
    }
}

impl Clone for GustField {
    fn clone(&self) -> Self {
        GustField {
            magnitude: self.magnitude,
            seed: self.seed,
            horizon: self.horizon,
            axes: self.axes.clone(),
            compiled: self.compiled.clone(),
            hint: Default::default(),
        }
    }
}

impl PartialEq for GustField {
    fn eq(&self, other: &Self) -> bool {
        self.axes == other.axes
    }
}

/// The seed of each axis' stream: three SplitMix64 outputs of the field's seed.
fn axis_streams(seed: u64) -> [SplitMix64; 3] {
    let mut root = SplitMix64::new(seed);
    std::array::from_fn(|_| SplitMix64::new(root.next_u64()))
}

impl GustField {
    /// Draw the events that start before `duration` [s] for magnitude G [ft/s] from `seed`.
    pub fn generate(magnitude: f64, duration: f64, seed: u64) -> Self {
        let mut streams = axis_streams(seed);
        let axes: [Vec<GustEvent>; 3] = std::array::from_fn(|k| {
            let rng = &mut streams[k];
            let mut events = Vec::new();
            let mut t = rng.range(1.0, 10.0);
            while t < duration {
                let e = GustEvent {
                    start: t,
                    amplitude: rng.range(-magnitude, magnitude),
                    period: rng.range(1.0, 5.0),
                    decay: 2f64.ln() / rng.range(0.05, 0.5),
                };
                t = e.end() + rng.range(1.0, 3.0);
                events.push(e);
            }
            events
        });
        let compiled = std::array::from_fn(|k| axes[k].iter().map(Compiled::of).collect());
        GustField {
            magnitude,
            seed,
            horizon: duration,
            axes,
            compiled,
            hint: Default::default(),
        }
    }

    /// The same field drawn to `duration` [s]: its events up to the old horizon are the same.
    pub fn extended(&self, duration: f64) -> Self {
        GustField::generate(self.magnitude, duration.max(self.horizon), self.seed)
    }

    /// Events are drawn for starts before this time [s]; the field is calm after the last
    /// event drawn ends, which is at or after it.
    pub fn horizon(&self) -> f64 {
        self.horizon
    }

    /// The seed the field was drawn from.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The gust magnitude G [ft/s].
    pub fn magnitude(&self) -> f64 {
        self.magnitude
    }

    /// The events of axis k (0 north, 1 east, 2 down), in time order.
    pub fn events(&self, k: usize) -> &[GustEvent] {
        &self.axes[k]
    }

    /// The event of axis k active at t, if any: the one that started last at or before t.
    #[inline]
    fn active(&self, k: usize, t: f64) -> Option<&Compiled> {
        let ev = &self.compiled[k];
        let h = self.hint[k].load(Ordering::Relaxed);
        let hinted = h < ev.len() && ev[h].start <= t && ev.get(h + 1).is_none_or(|n| t < n.start);
        let i = if hinted {
            h
        } else {
            let i = ev.partition_point(|e| e.start <= t).checked_sub(1)?;
            self.hint[k].store(i, Ordering::Relaxed);
            i
        };
        let e = &ev[i];
        (t <= e.end).then_some(e)
    }
}

impl GustField {
    /// Velocity and rate of the field at t: w = env sin(omega s) and
    /// w' = env (omega cos(omega s) - d sin(omega s)), env = A e^(-d s).
    #[inline]
    fn at(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let mut w = [0.0; 3];
        let mut r = [0.0; 3];
        for k in 0..3 {
            if let Some(e) = self.active(k, t) {
                let s = t - e.start;
                let env = e.amplitude * (-e.decay * s).exp();
                let (sn, cs) = crate::numeric::sin_cos(e.omega * s);
                w[k] = env * sn;
                r[k] = env * (e.omega * cs - e.decay * sn);
            }
        }
        (w, r)
    }
}

impl Wind for GustField {
    fn velocity(&self, t: f64, _p: [f64; 3]) -> [f64; 3] {
        self.at(t).0
    }
    fn rate(&self, t: f64, _p: [f64; 3], _v: [f64; 3]) -> [f64; 3] {
        self.at(t).1
    }
    fn velocity_and_rate(&self, t: f64, _p: [f64; 3], _v: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        self.at(t)
    }
    /// Every event start (the rate jumps from 0 to A 2 pi/T) and end; an event of zero
    /// amplitude has no jump.
    fn breakpoints(&self) -> Vec<f64> {
        let mut b: Vec<f64> = self
            .compiled
            .iter()
            .flatten()
            .filter(|e| e.amplitude != 0.0)
            .flat_map(|e| [e.start, e.end])
            .collect();
        b.sort_by(f64::total_cmp);
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gust_rate_is_the_derivative_of_its_velocity() {
        let g = GustField::generate(2.0, 60.0, 7);
        let h = 1e-6;
        for k in 0..6000 {
            let t = k as f64 * 0.01 + 0.003;
            let (w0, w1) = (g.velocity(t - h, [0.0; 3]), g.velocity(t + h, [0.0; 3]));
            let r = g.rate(t, [0.0; 3], [0.0; 3]);
            for i in 0..3 {
                let fd = (w1[i] - w0[i]) / (2.0 * h);
                // Skip the instants where an event starts or ends (a kink).
                if g.events(i)
                    .iter()
                    .any(|e| (t - e.start).abs() < 2.0 * h || (t - e.end()).abs() < 2.0 * h)
                {
                    continue;
                }
                assert!(
                    (fd - r[i]).abs() < 1e-5 * (1.0 + r[i].abs()),
                    "axis {i} t {t}: {fd} vs {}",
                    r[i]
                );
            }
        }
    }

    #[test]
    fn gust_events_obey_the_model_ranges() {
        let g = GustField::generate(3.0, 500.0, 42);
        for axis in (0..3).map(|k| g.events(k)) {
            assert!(axis[0].start >= 1.0 && axis[0].start < 10.0);
            for w in axis.windows(2) {
                let gap = w[1].start - w[0].end();
                assert!((1.0..3.0).contains(&gap));
            }
            for e in axis {
                assert!(e.amplitude.abs() <= 3.0);
                assert!((1.0..5.0).contains(&e.period));
                let half_life = 2f64.ln() / e.decay;
                assert!((0.05..0.5).contains(&half_life));
            }
        }
    }
}
