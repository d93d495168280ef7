//! The launch energy of a design: the stall cliff and the best energy below it.

use serde::Serialize;

use super::check_backoff;
use crate::error::Result;
use crate::model::Glider;
use crate::sim::{competition_flight, launch_probe, FlightOptions, MAX_LAUNCH_ENERGY};

/// Lowest energy the energy search considers [ft-lbf].
pub const MIN_SEARCH_ENERGY: f64 = 1.0;

/// The energy a search chose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyChoice {
    /// Chosen launch energy [ft-lbf] and its range [ft].
    pub energy_ft_lbf: f64,
    pub range_ft: f64,
    pub stalled: bool,
    /// Lowest energy known to stall above the flying side (20 when nothing stalls) [ft-lbf].
    pub cliff_ft_lbf: f64,
    /// Flights flown.
    pub flights: usize,
}

/// The best launch energy below the stall cliff, backed off by `backoff` [ft-lbf]: the cliff by
/// stepping down from 20 ft-lbf by 2 (and last to the lowest searched energy) to the first
/// energy that flies and bisecting on "stalled or not" above it (to `tol`), then a golden-section
/// search for the longest range on [top/2, top], top = (highest energy that flies) - backoff.
/// The best non-stalling flight flown at or below top is returned (all flights stalled: the
/// best of them).
///
/// "Stalled or not" on the cliff is asked of a launch probe (the flight's first
/// [`PROBE_HORIZON_S`] s, as [`highest_clean_energy`] does), the ranges of whole flights; if the
/// whole flight at top stalls after all (a stall after the probe's horizon), or none at or below
/// it flies clean, the search is repeated with whole flights for the cliff too, so the result
/// never rests on a probe that a whole flight contradicts.
pub fn energy_search(
    glider: &Glider,
    backoff: f64,
    tol: f64,
    opts: &FlightOptions,
) -> Result<EnergyChoice> {
    check_backoff(backoff)?;
    check_tolerance(tol)?;
    search_below_cliff(&mut GliderLaunches { glider, opts }, backoff, tol)
}

/// What the energy searches ask of a glider: does a launch probe at an energy [ft-lbf] stall,
/// and the whole competition flight's (range [ft], stalled).
trait Launches {
    fn probe_stalls(&mut self, energy: f64) -> Result<bool>;
    fn flight(&mut self, energy: f64) -> Result<(f64, bool)>;
}

/// [`Launches`] of a glider: [`launch_probe`]s of [`PROBE_HORIZON_S`] and
/// [`competition_flight`]s.
struct GliderLaunches<'a> {
    glider: &'a Glider,
    opts: &'a FlightOptions,
}

impl Launches for GliderLaunches<'_> {
    fn probe_stalls(&mut self, energy: f64) -> Result<bool> {
        Ok(launch_probe(self.glider, energy, PROBE_HORIZON_S, self.opts)?.stalled)
    }
    fn flight(&mut self, energy: f64) -> Result<(f64, bool)> {
        let (_, s) = competition_flight(self.glider, energy, self.opts)?;
        Ok((s.range_ft, s.stalled))
    }
}

/// [`energy_search`] on any [`Launches`] (`backoff` already checked by the caller).
fn search_below_cliff(
    launches: &mut impl Launches,
    backoff: f64,
    tol: f64,
) -> Result<EnergyChoice> {
    let top = |flying: f64| (flying - backoff).max(MIN_SEARCH_ENERGY);
    let choice = |(e, r): (f64, f64), hi: f64, flights: usize| EnergyChoice {
        energy_ft_lbf: e,
        range_ft: r,
        stalled: false,
        cliff_ft_lbf: hi,
        flights,
    };
    let (flying, hi, probes) = probed_cliff(launches, tol, None)?;
    let mut seen = Seen::new();
    if flying.is_finite() {
        if let Some(best) = best_below(launches, top(flying), true, &mut seen)? {
            return Ok(choice(best, hi, probes + seen.len()));
        }
    }
    let whole = probes + seen.len();
    let mut seen = Seen::new();
    let (flying, hi) = cliff(&mut |e| Ok(fly(launches, e, &mut seen)?.1), tol)?;
    if flying.is_finite() {
        if let Some(best) = best_below(launches, top(flying), false, &mut seen)? {
            return Ok(choice(best, hi, whole + seen.len()));
        }
    }
    let mut c = longest_stalled(&seen);
    c.flights += whole;
    Ok(c)
}

/// [`cliff`] (or [`cliff_near`] a finite `near`) asked of launch probes ([`PROBE_HORIZON_S`]):
/// the highest energy that flies, the lowest that stalls above it, and the probes flown.
fn probed_cliff(
    launches: &mut impl Launches,
    tol: f64,
    near: Option<f64>,
) -> Result<(f64, f64, usize)> {
    let mut probes = 0;
    let mut stalls = |e| {
        probes += 1;
        launches.probe_stalls(e)
    };
    let (flying, hi) = match near.filter(|e| e.is_finite()) {
        Some(e) => cliff_near(&mut stalls, tol, e)?,
        None => cliff(&mut stalls, tol)?,
    };
    Ok((flying, hi, probes))
}

/// The golden-section part of [`energy_search`] on [top/2, top], with whole flights recorded
/// in `seen` (which may hold the cliff's own): the best clean flight at or below top as
/// (energy, range), `None` when none is clean, or when `clean_top` asks the flight at top to be
/// clean (a cliff found by probes) and it stalled.
fn best_below(
    launches: &mut impl Launches,
    top: f64,
    clean_top: bool,
    seen: &mut Seen,
) -> Result<Option<(f64, f64)>> {
    let top_stalled = match seen.iter().find(|p| p.0 == top) {
        Some(p) => p.2,
        None => fly(launches, top, seen)?.1,
    };
    if clean_top && top_stalled {
        return Ok(None);
    }
    let a = (0.5 * top).max(MIN_SEARCH_ENERGY);
    if top - a > 0.25 {
        crate::numeric::golden_section_max(
            |e| fly(launches, e, seen).map(|(r, s)| if s { 0.0 } else { r }),
            a,
            top,
            0.25,
        )?;
    }
    Ok(seen
        .iter()
        .filter(|p| !p.2 && p.0 <= top + 1e-12)
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.total_cmp(&a.0)))
        .map(|&(e, r, _)| (e, r)))
}

/// The flights of a search: (energy [ft-lbf], range [ft], stalled).
type Seen = Vec<(f64, f64, bool)>;
/// Does the launch at an energy stall.
type Stalls<'a> = dyn FnMut(f64) -> Result<bool> + 'a;

/// The whole flight at an energy, recorded in a search's [`Seen`].
fn fly(launches: &mut impl Launches, e: f64, seen: &mut Seen) -> Result<(f64, bool)> {
    let (range, stalled) = launches.flight(e)?;
    seen.push((e, range, stalled));
    Ok((range, stalled))
}

/// The longest of flights that all stalled (no clean energy was found).
fn longest_stalled(seen: &[(f64, f64, bool)]) -> EnergyChoice {
    let &(e, r, s) = seen
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("flown");
    EnergyChoice {
        energy_ft_lbf: e,
        range_ft: r,
        stalled: s,
        cliff_ft_lbf: MIN_SEARCH_ENERGY,
        flights: seen.len(),
    }
}

/// The stall cliff below 20 ft-lbf: `(highest energy found that flies clean, lowest that
/// stalls above it)`; `(20, 20)` when 20 ft-lbf flies, a NaN first when no energy down to
/// [`MIN_SEARCH_ENERGY`] does. Slow launches can stall too (alpha rises as the glider sinks),
/// so it steps down from the top in 2 ft-lbf steps to the first energy that flies (the last
/// step the lowest energy itself, so a light glider's clean band of 1.0-1.68 ft-lbf is found;
/// stalled flights end in seconds, so the steps are cheap), then bisects to `tol`
/// ([`bisect_on_grid`]).
fn cliff(stalls: &mut Stalls<'_>, tol: f64) -> Result<(f64, f64)> {
    let mut hi = MAX_LAUNCH_ENERGY;
    if !stalls(MAX_LAUNCH_ENERGY)? {
        return Ok((MAX_LAUNCH_ENERGY, hi));
    }
    let mut e = MAX_LAUNCH_ENERGY - 2.0;
    loop {
        let at = e.max(MIN_SEARCH_ENERGY);
        if !stalls(at)? {
            return bisect_on_grid(stalls, at, hi, cliff_grid(tol));
        }
        hi = at;
        if at <= MIN_SEARCH_ENERGY {
            return Ok((f64::NAN, hi));
        }
        e -= 2.0;
    }
}

/// The step of the energies [`cliff`] probes to `tol`: 2 / 2^k, the first not above `tol`
/// (every energy it probes, from 20 down by 2, then 1, and their bisections, is a multiple of
/// it; at most 2^-29 for a `tol` at or below zero).
fn cliff_grid(tol: f64) -> f64 {
    let mut q = 2.0;
    for _ in 0..30 {
        if q <= tol {
            break;
        }
        q *= 0.5;
    }
    q
}

/// [`cliff`] started at `near` [ft-lbf] (floored onto [`cliff_grid`] within [1, 20]): from a
/// clean start up in steps of q, 2q, 4q ... to the first that stalls (20 flying: `(20, 20)`),
/// from a stalled one down the same way to the first that flies (none down to
/// [`MIN_SEARCH_ENERGY`]: a NaN first), then bisection on the grid to adjacent points. Where the
/// clean energies are one band `[a, cliff)` with `a` at or below `near`'s floor, this is the
/// largest grid point that flies, as [`cliff`] finds.
fn cliff_near(stalls: &mut Stalls<'_>, tol: f64, near: f64) -> Result<(f64, f64)> {
    let q = cliff_grid(tol);
    let (lo_e, hi_e) = (MIN_SEARCH_ENERGY, MAX_LAUNCH_ENERGY);
    let start = ((near / q).floor() * q).clamp(lo_e, hi_e);
    let (mut lo, mut hi);
    let mut step = q;
    if !stalls(start)? {
        lo = start;
        loop {
            if lo >= hi_e {
                return Ok((hi_e, hi_e));
            }
            let e = (lo + step).min(hi_e);
            if stalls(e)? {
                hi = e;
                break;
            }
            lo = e;
            step *= 2.0;
        }
    } else {
        hi = start;
        loop {
            if hi <= lo_e {
                return Ok((f64::NAN, hi));
            }
            let e = (hi - step).max(lo_e);
            if !stalls(e)? {
                lo = e;
                break;
            }
            hi = e;
            step *= 2.0;
        }
    }
    bisect_on_grid(stalls, lo, hi, q)
}

/// Bisection of the bracket `[lo, hi]` (`lo` flies, `hi` stalls, both on the grid of step `q`
/// from `lo`) to adjacent grid points: each midpoint floored onto the grid. On [`cliff`]'s
/// brackets (widths 2 or 1, powers of two times `q`) the midpoints are the halves, so it
/// stops at width `q`, the first power-of-two width not above `tol`.
fn bisect_on_grid(stalls: &mut Stalls<'_>, mut lo: f64, mut hi: f64, q: f64) -> Result<(f64, f64)> {
    while hi - lo > 1.5 * q {
        let mid = lo + ((hi - lo) / (2.0 * q)).floor() * q;
        if stalls(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok((lo, hi))
}

/// Tolerance of [`highest_clean_energy`] in the `range` objective [ft-lbf]: near 20 ft-lbf
/// range grows by 32-37 ft per ft-lbf (the former best known design's sweep), so the objective
/// is within about 4 ft (0.1%) of the range at the cliff's edge.
pub const CLIFF_TOLERANCE: f64 = 0.1;

/// How long a launch probe of [`highest_clean_energy`] flies [s]. Stalls come in the
/// launch's first pull-up: over 1,203 stalled flights of 150 random feasible candidates at
/// nine energies from 1 to 20 ft-lbf, the first stall came at a median 0.11 s, a 99th
/// percentile of 2.42 s and at most 3.37 s (on three optima of the search, 2.1-2.7 s), so
/// this is 2.4 times the latest. A later stall is still caught: the chosen energy is flown
/// whole, and a stall there repeats the search with whole flights.
pub const PROBE_HORIZON_S: f64 = 8.0;

/// The highest launch energy that flies without stalling and its flight: 20 ft-lbf when it
/// flies (its probe and one whole flight), else the clean side of the stall cliff to `tol` (the search of
/// [`energy_search`] without its golden section: below the cliff, range grows with the
/// energy for the designs it was measured on). All stalled: the longest of those flights.
///
/// The cliff's "does it stall" questions are asked of [`launch_probe`]s of
/// [`PROBE_HORIZON_S`] (a clean glide of 300-500 s is not flown whole to answer them), and
/// only the chosen energy is flown whole. Where that whole flight stalls after all (a stall
/// later than the horizon), or nothing flies clean, the search is made again with whole
/// flights.
pub fn highest_clean_energy(
    glider: &Glider,
    tol: f64,
    opts: &FlightOptions,
) -> Result<EnergyChoice> {
    check_tolerance(tol)?;
    highest_clean_on(&mut GliderLaunches { glider, opts }, tol, None)
}

/// The cliff's tolerance [ft-lbf]: in [1e-6, 1] (the searches bisect to it from 2 ft-lbf steps;
/// at or below zero they would not end, above 1 the grid of [`cliff_near`] leaves the steps').
fn check_tolerance(tol: f64) -> Result<()> {
    if tol.is_finite() && (1e-6..=1.0).contains(&tol) {
        Ok(())
    } else {
        Err(crate::error::Error::Invalid(format!(
            "the stall cliff's tolerance must be in [1e-6, 1] ft-lbf, got {tol}"
        )))
    }
}

/// [`highest_clean_energy`] with the cliff's probes started at `near` [ft-lbf] (a parent's
/// clean energy: a child's cliff is close to it), walking up or down from it in doubling steps
/// and bisecting, on the grid the search from the top probes (multiples of 2 / 2^k, the first
/// not above `tol`). Where the clean energies form one band below the cliff the answer is the
/// search from the top's, in 2-4 probes where that one takes 7-15 ([`cliff_near`]). Where
/// there are several bands it is the top of one near `near` (the walk up can step over a
/// stalled gap into a band above; from a stalled start it is the next band below), which can
/// be lower than the search from the top's: a child with a higher band than its parent's is
/// then rated at its parent's band. (The search from the top misses a band that holds none of
/// its 2 ft-lbf steps.) Over two whole default searches (6,641 flown candidates scored both
/// ways) the two differed on 2, this one higher both times (README).
pub fn highest_clean_energy_near(
    glider: &Glider,
    tol: f64,
    opts: &FlightOptions,
    near: f64,
) -> Result<EnergyChoice> {
    check_tolerance(tol)?;
    highest_clean_on(&mut GliderLaunches { glider, opts }, tol, Some(near))
}

/// [`highest_clean_energy`] on any [`Launches`], from the top or `near` an energy.
fn highest_clean_on(
    launches: &mut impl Launches,
    tol: f64,
    near: Option<f64>,
) -> Result<EnergyChoice> {
    let (flying, hi, mut probes) = probed_cliff(launches, tol, near)?;
    if flying.is_finite() {
        let (range, stalled) = launches.flight(flying)?;
        if !stalled {
            return Ok(EnergyChoice {
                energy_ft_lbf: flying,
                range_ft: range,
                stalled: false,
                cliff_ft_lbf: hi,
                flights: probes + 1,
            });
        }
        probes += 1;
    }
    let mut c = clean_energy_by_whole_flights(launches, tol)?;
    c.flights += probes;
    Ok(c)
}

/// [`highest_clean_energy`] with every question asked of a whole flight.
fn clean_energy_by_whole_flights(launches: &mut impl Launches, tol: f64) -> Result<EnergyChoice> {
    let mut seen = Seen::new();
    let (flying, hi) = cliff(&mut |e| Ok(fly(launches, e, &mut seen)?.1), tol)?;
    if !flying.is_finite() {
        return Ok(longest_stalled(&seen));
    }
    let &(e, r, s) = seen
        .iter()
        .find(|p| p.0 == flying)
        .expect("the clean energy was flown");
    Ok(EnergyChoice {
        energy_ft_lbf: e,
        range_ft: r,
        stalled: s,
        cliff_ft_lbf: hi,
        flights: seen.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic glider: its launch probe stalls above `probe_cliff`, its whole flight above
    /// `flight_cliff` [ft-lbf] (below `probe_cliff`: a stall after the probe's horizon), range
    /// `1000 + 50 e - 2 e^2` ft (largest at 12.5 ft-lbf); the questions asked are counted.
    struct Synthetic {
        probe_cliff: f64,
        flight_cliff: f64,
        asked: usize,
    }

    fn range(e: f64) -> f64 {
        1000.0 + 50.0 * e - 2.0 * e * e
    }

    impl Launches for Synthetic {
        fn probe_stalls(&mut self, e: f64) -> Result<bool> {
            self.asked += 1;
            Ok(e > self.probe_cliff)
        }
        fn flight(&mut self, e: f64) -> Result<(f64, bool)> {
            self.asked += 1;
            Ok((range(e), e > self.flight_cliff))
        }
    }

    fn glider(probe_cliff: f64, flight_cliff: f64) -> Synthetic {
        Synthetic {
            probe_cliff,
            flight_cliff,
            asked: 0,
        }
    }

    /// The whole flight stalls from 8 ft-lbf, the probe only from 12: the probes' cliff is
    /// contradicted at its top, and both searches must end on the whole flights' cliff. Range
    /// grows below 8, so the best clean energy is the cliff's clean edge (within the tolerance
    /// 0.01) less the backoff, flown clean, with its own range; every question is counted.
    #[test]
    fn a_stall_after_the_probe_horizon_sends_the_search_to_whole_flights() {
        for backoff in [0.0, 1.0] {
            let mut g = glider(12.0, 8.0);
            let c = search_below_cliff(&mut g, backoff, 0.01).unwrap();
            let edge = 8.0 - backoff;
            assert!(!c.stalled, "{c:?}");
            assert!(
                c.energy_ft_lbf <= edge && c.energy_ft_lbf >= edge - 0.01,
                "{c:?}"
            );
            assert_eq!(c.range_ft, range(c.energy_ft_lbf));
            assert!(c.cliff_ft_lbf > 8.0 && c.cliff_ft_lbf <= 8.01, "{c:?}");
            assert_eq!(c.flights, g.asked);
        }
        let mut g = glider(12.0, 8.0);
        let c = highest_clean_on(&mut g, 0.01, None).unwrap();
        assert!(
            !c.stalled && c.energy_ft_lbf <= 8.0 && c.energy_ft_lbf >= 7.99,
            "{c:?}"
        );
        assert!(c.cliff_ft_lbf > 8.0 && c.cliff_ft_lbf <= 8.01, "{c:?}");
        assert_eq!((c.range_ft, c.flights), (range(c.energy_ft_lbf), g.asked));
    }

    /// Probes and flights agree (cliff 16): the golden section on [8, 16] finds the range's
    /// maximum at 12.5 ft-lbf within its tolerance 0.25; `highest_clean_energy` takes the
    /// cliff's edge.
    #[test]
    fn with_agreeing_probes_the_golden_section_finds_the_best_energy() {
        let mut g = glider(16.0, 16.0);
        let c = search_below_cliff(&mut g, 0.0, 0.01).unwrap();
        assert!(
            !c.stalled && (c.energy_ft_lbf - 12.5).abs() <= 0.25,
            "{c:?}"
        );
        assert_eq!((c.range_ft, c.flights), (range(c.energy_ft_lbf), g.asked));
        let mut g = glider(16.0, 16.0);
        let c = highest_clean_on(&mut g, 0.01, None).unwrap();
        assert!(c.energy_ft_lbf <= 16.0 && c.energy_ft_lbf >= 15.99, "{c:?}");
        assert_eq!(c.flights, g.asked);
    }

    /// Nothing flies clean down to the lowest energy: the longest stalled flight, marked
    /// stalled, its cliff the lowest searched energy.
    #[test]
    fn when_every_launch_stalls_the_longest_stalled_flight_is_returned() {
        for probe_cliff in [0.5, 12.0] {
            let mut g = glider(probe_cliff, 0.5);
            let c = search_below_cliff(&mut g, 0.0, 0.01).unwrap();
            assert!(c.stalled, "{c:?}");
            assert_eq!(c.range_ft, range(c.energy_ft_lbf));
            assert_eq!(c.cliff_ft_lbf, MIN_SEARCH_ENERGY);
            assert!((MIN_SEARCH_ENERGY..=MAX_LAUNCH_ENERGY).contains(&c.energy_ft_lbf));
            assert_eq!(c.flights, g.asked);
        }
    }

    /// A "does it stall" question that counts how often it is asked.
    fn counted<'a>(
        asked: &'a mut usize,
        stalls: impl Fn(f64) -> bool + 'a,
    ) -> impl FnMut(f64) -> Result<bool> + 'a {
        move |e| {
            *asked += 1;
            Ok(stalls(e))
        }
    }

    /// From any start, clean energies that are all those below the cliff give the cliff of
    /// the search from the top (the second method) exactly, on cliffs at and between grid
    /// points and at the ends, for both tolerances the optimizer uses; a start a grid step
    /// from the cliff takes 2-3 probes, fewer than the search from the top (7-15 on these
    /// cliffs). A band that stalls below 1.3 ft-lbf too: started inside it, the band's top (the
    /// largest grid point below its cliff), which the search from the top misses where the
    /// band holds none of its 2 ft-lbf steps.
    #[test]
    fn the_cliff_from_a_start_is_the_cliff_from_the_top() {
        for tol in [0.1, 0.05] {
            let q = cliff_grid(tol);
            assert!(q <= tol && 2.0 * q > tol);
            for k in 0..=200 {
                let edge = 0.9 + 0.1 * k as f64;
                let mut top = 0;
                let want = cliff(&mut counted(&mut top, |e| e > edge), tol).unwrap();
                let starts = [
                    1.0,
                    2.0,
                    edge - 3.0,
                    edge - 0.07,
                    edge,
                    edge + 0.05,
                    edge + 4.0,
                ];
                for near in starts.map(|e| e.clamp(1.0, 20.0)) {
                    let mut asked = 0;
                    let got =
                        cliff_near(&mut counted(&mut asked, |e| e > edge), tol, near).unwrap();
                    let same =
                        (got.0 == want.0 || (got.0.is_nan() && want.0.is_nan())) && got.1 == want.1;
                    assert!(
                        same,
                        "tol {tol}, cliff {edge}, from {near}: {got:?} against {want:?}"
                    );
                    if (near - edge).abs() <= q && edge > 1.0 && edge < 20.0 {
                        assert!(asked <= 3 && asked < top, "{asked} against {top} probes");
                    }
                }
                if edge > 1.4 && edge < 20.0 {
                    let band = |e: f64| e > edge || e < 1.3;
                    let got = cliff_near(&mut |e| Ok(band(e)), tol, 1.35).unwrap();
                    let want = (edge / q).floor() * q;
                    assert_eq!(got, (want, want + q), "band [1.3, {edge}], tol {tol}");
                }
            }
        }
    }
}
