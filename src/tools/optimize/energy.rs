//! The launch energy of a design: the stall cliff and the best energy below it.

use serde::Serialize;

use super::check_backoff;
use crate::error::Result;
use crate::model::Glider;
use crate::sim::{competition_flight, FlightOptions, MAX_LAUNCH_ENERGY};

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
/// best of them). About 15 flights instead of a 60-flight sweep.
pub fn energy_search(
    glider: &Glider,
    backoff: f64,
    tol: f64,
    opts: &FlightOptions,
) -> Result<EnergyChoice> {
    check_backoff(backoff)?;
    let mut flights = 0;
    let mut seen: Vec<(f64, f64, bool)> = Vec::new();
    let mut fly = |e: f64, seen: &mut Vec<(f64, f64, bool)>| -> Result<(f64, bool)> {
        let (_, s) = competition_flight(glider, e, opts)?;
        flights += 1;
        seen.push((e, s.range_ft, s.stalled));
        Ok((s.range_ft, s.stalled))
    };
    let (_, stall_hi) = fly(MAX_LAUNCH_ENERGY, &mut seen)?;
    let mut hi = MAX_LAUNCH_ENERGY;
    let mut flying = MAX_LAUNCH_ENERGY;
    if stall_hi {
        // Slow launches can stall too (alpha rises as the glider sinks), so step down from
        // the top in 2 ft-lbf steps to the first energy that flies, then bisect the cliff.
        flying = f64::NAN;
        // The last step is the lowest energy searched itself, so a glider whose whole clean
        // band lies below the last 2 ft-lbf step (a light one: 1.0-1.68 ft-lbf) is found.
        let mut e = MAX_LAUNCH_ENERGY - 2.0;
        loop {
            let at = e.max(MIN_SEARCH_ENERGY);
            if !fly(at, &mut seen)?.1 {
                flying = at;
                break;
            }
            hi = at;
            if at <= MIN_SEARCH_ENERGY {
                break;
            }
            e -= 2.0;
        }
        if flying.is_finite() {
            let mut lo = flying;
            while hi - lo > tol {
                let mid = 0.5 * (lo + hi);
                if fly(mid, &mut seen)?.1 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            flying = lo;
        }
    }
    if flying.is_finite() {
        let top = (flying - backoff).max(MIN_SEARCH_ENERGY);
        if !seen.iter().any(|p| p.0 == top) {
            fly(top, &mut seen)?;
        }
        let a = (0.5 * top).max(MIN_SEARCH_ENERGY);
        if top - a > 0.25 {
            crate::numeric::golden_section_max(
                |e| fly(e, &mut seen).map(|(r, s)| if s { 0.0 } else { r }),
                a,
                top,
                0.25,
            )?;
        }
        let best = seen
            .iter()
            .filter(|p| !p.2 && p.0 <= top + 1e-12)
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.total_cmp(&a.0)));
        if let Some(&(e, r, s)) = best {
            return Ok(EnergyChoice {
                energy_ft_lbf: e,
                range_ft: r,
                stalled: s,
                cliff_ft_lbf: if stall_hi { hi } else { MAX_LAUNCH_ENERGY },
                flights,
            });
        }
    }
    let &(e, r, s) = seen
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("flown");
    Ok(EnergyChoice {
        energy_ft_lbf: e,
        range_ft: r,
        stalled: s,
        cliff_ft_lbf: MIN_SEARCH_ENERGY,
        flights,
    })
}
