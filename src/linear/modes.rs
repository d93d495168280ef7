//! Dynamic modes of the linear model: naming from eigenvalue magnitudes and eigenvector
//! content, mode properties, and the closed-form approximations of handout A9-A13.

use num_complex::Complex64;
use serde::Serialize;

use crate::error::Result;
use crate::linear::model::{generalized_eigen, Eigenpair, LinearModel};

/// Names of the modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeName {
    ShortPeriod,
    Phugoid,
    Roll,
    Spiral,
    DutchRoll,
    /// A coupled roll-spiral oscillation (the "lateral phugoid"), when roll and spiral merge.
    RollSpiral,
    /// The two zero roots of the longitudinal group (downrange xi_x and altitude xi_z).
    RigidBodyLongitudinal,
    /// The two zero roots of the lateral group (crossrange xi_y and heading psi).
    RigidBodyLateral,
}

impl ModeName {
    pub fn label(&self) -> &'static str {
        match self {
            ModeName::ShortPeriod => "short period",
            ModeName::Phugoid => "phugoid",
            ModeName::Roll => "roll",
            ModeName::Spiral => "spiral",
            ModeName::DutchRoll => "Dutch roll",
            ModeName::RollSpiral => "roll-spiral (lateral phugoid)",
            ModeName::RigidBodyLongitudinal => "rigid-body zero roots (downrange, altitude)",
            ModeName::RigidBodyLateral => "rigid-body zero roots (crossrange, heading)",
        }
    }
}

/// How a mode moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Character {
    /// A complex-conjugate pair.
    Oscillatory,
    /// Two real roots of a mode that is usually oscillatory.
    Overdamped,
    /// One real negative root.
    Convergent,
    /// One real positive root.
    Divergent,
    /// Zero roots: neutral positions and heading.
    Neutral,
}

/// Properties of one dimensional root lambda [1/s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootProperties {
    /// sigma = -Re(lambda) [1/s].
    pub damping_rate_per_s: f64,
    /// ln(100)/sigma for sigma > 0 [s].
    pub time_to_99_percent_s: Option<f64>,
    /// ln(2)/(-sigma) for sigma < 0 [s].
    pub doubling_time_s: Option<f64>,
    /// |Im(lambda)| where oscillatory [rad/s].
    pub damped_frequency_rad_s: Option<f64>,
    /// 2 pi/omega_d [s].
    pub period_s: Option<f64>,
}

/// Undamped natural frequency and damping ratio of a complex pair lambda1, lambda2 [1/s]:
/// omega_n = sqrt(lambda1 lambda2) [rad/s], zeta = -(lambda1 + lambda2) / (2 omega_n).
pub fn natural_frequency_and_damping(l1: Complex64, l2: Complex64) -> (f64, f64) {
    let wn = (l1 * l2).re.sqrt();
    (wn, -(l1 + l2).re / (2.0 * wn))
}

/// Threshold below which |Im lambda| / |lambda| counts as a real root.
pub(crate) const REAL_TOL: f64 = 1e-9;

impl RootProperties {
    pub fn of(lambda: Complex64) -> Self {
        let sigma = -lambda.re;
        let wd = lambda.im.abs();
        let oscillatory = wd > REAL_TOL * lambda.norm();
        RootProperties {
            damping_rate_per_s: sigma,
            time_to_99_percent_s: (sigma > 0.0).then(|| 100f64.ln() / sigma),
            doubling_time_s: (sigma < 0.0).then(|| 2f64.ln() / -sigma),
            damped_frequency_rad_s: oscillatory.then_some(wd),
            period_s: oscillatory.then(|| 2.0 * std::f64::consts::PI / wd),
        }
    }
}

/// One eigenvector component in polar form.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Component {
    pub state: &'static str,
    pub re: f64,
    pub im: f64,
    /// |v_i| / |v_ref|.
    pub amplitude: f64,
    /// arg(v_i / v_ref) [deg].
    pub phase_deg: f64,
}

/// One root of a mode (its eigenvector is the matching entry of [`Mode::eigenvectors`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Root {
    /// Dimensionless eigenvalue.
    pub eigenvalue: Cplx,
    /// Dimensional eigenvalue [1/s].
    pub eigenvalue_per_s: Cplx,
    #[serde(flatten)]
    pub properties: RootProperties,
    /// Name of the component its eigenvector is normalized by (the largest).
    pub reference_component: &'static str,
}

/// A complex number for output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cplx {
    pub re: f64,
    pub im: f64,
}

impl From<Complex64> for Cplx {
    fn from(c: Complex64) -> Self {
        Cplx { re: c.re, im: c.im }
    }
}

/// A named dynamic mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    pub name: ModeName,
    pub label: &'static str,
    pub character: Character,
    /// Scalar properties: of the pair for an oscillatory mode, of the slower (dominant) root
    /// for an overdamped one, of the root for a real mode.
    #[serde(flatten)]
    pub properties: RootProperties,
    /// sqrt(lambda1 lambda2) for a complex pair [rad/s]; none otherwise.
    pub natural_frequency_rad_s: Option<f64>,
    /// -(lambda1 + lambda2)/(2 sqrt(lambda1 lambda2)) for a complex pair; none otherwise.
    pub damping_ratio: Option<f64>,
    /// Dimensionless eigenvalues.
    pub eigenvalues: Vec<Cplx>,
    /// Dimensional eigenvalues [1/s].
    pub eigenvalues_per_s: Vec<Cplx>,
    /// Eigenvectors, one per eigenvalue, each scaled by its largest component.
    pub eigenvectors: Vec<Vec<Component>>,
    /// Per-root properties (both roots of a pair).
    pub roots: Vec<Root>,
    /// Why the mode got its name.
    pub identified_by: String,
}

impl Mode {
    /// Dimensional roots [1/s].
    pub fn lambdas(&self) -> Vec<Complex64> {
        self.roots
            .iter()
            .map(|r| Complex64::new(r.eigenvalue_per_s.re, r.eigenvalue_per_s.im))
            .collect()
    }
}

pub const LONGITUDINAL_STATES: [&str; 6] = ["mu", "alpha", "qbar", "xi_x", "xi_z", "theta"];
pub const LATERAL_STATES: [&str; 6] = ["beta", "pbar", "rbar", "xi_y", "phi", "psi"];

/// A root and its eigenvector scaled so its largest component is 1 + 0i.
fn root(p: &Eigenpair, scale: f64, names: &[&'static str; 6]) -> (Root, Vec<Component>) {
    let (iref, _) = p.vector.iter().enumerate().fold((0, -1.0), |best, (i, v)| {
        if v.norm() > best.1 {
            (i, v.norm())
        } else {
            best
        }
    });
    let vref = p.vector[iref];
    let eigenvector = p
        .vector
        .iter()
        .zip(names)
        .map(|(v, name)| {
            let z = v / vref;
            Component {
                state: name,
                re: z.re,
                im: z.im,
                amplitude: z.norm(),
                phase_deg: z.arg().to_degrees(),
            }
        })
        .collect();
    let dim = p.value * scale;
    let root = Root {
        eigenvalue: p.value.into(),
        eigenvalue_per_s: dim.into(),
        properties: RootProperties::of(dim),
        reference_component: names[iref],
    };
    (root, eigenvector)
}

/// A set of roots that belong together: a conjugate pair or a single real root.
#[derive(Debug, Clone)]
struct Unit {
    pairs: Vec<Eigenpair>,
}

impl Unit {
    fn magnitude(&self) -> f64 {
        self.pairs
            .iter()
            .map(|p| p.value.norm())
            .fold(0.0, f64::max)
    }
    fn is_pair(&self) -> bool {
        self.pairs.len() == 2
    }
    /// Mean over the roots of |v_i| / sum_{j in set} |v_j|.
    fn content(&self, i: usize, set: &[usize]) -> f64 {
        let s: f64 = self
            .pairs
            .iter()
            .map(|p| p.vector[i].norm() / set.iter().map(|&j| p.vector[j].norm()).sum::<f64>())
            .sum();
        s / self.pairs.len() as f64
    }
}

/// Split the eigenpairs into the two zero roots and units of the rest. Every complex root is
/// first paired with the remaining root nearest its conjugate (a real problem's roots come in
/// exact conjugates; only a complex root popped last, with nothing left, stays a unit of its
/// own); the zero roots are then the smallest unit if it is a pair, else the two smallest real
/// units. So a slow conjugate pair smaller than the second zero root stays a mode instead of
/// being split across the two sets (an optimizer candidate did that, and its other half found
/// no partner).
fn split(pairs: &[Eigenpair]) -> (Vec<Eigenpair>, Vec<Unit>) {
    let mut rest = pairs.to_vec();
    rest.sort_by(|a, b| a.value.norm().total_cmp(&b.value.norm()));
    let mut units = Vec::new();
    while let Some(mut p) = rest.pop() {
        let complex = p.value.im.abs() > REAL_TOL * p.value.norm();
        let partner = if complex {
            rest.iter()
                .enumerate()
                .map(|(k, q)| (k, (q.value - p.value.conj()).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(k, _)| k)
        } else {
            None
        };
        match partner {
            Some(k) => {
                let q = rest.remove(k);
                let (up, down) = if p.value.im > 0.0 { (p, q) } else { (q, p) };
                units.push(Unit {
                    pairs: vec![up, down],
                });
            }
            None => {
                if !complex {
                    p.value.im = 0.0;
                }
                units.push(Unit { pairs: vec![p] });
            }
        }
    }
    units.sort_by(|a, b| a.magnitude().total_cmp(&b.magnitude()));
    if units.is_empty() {
        return (Vec::new(), units);
    }
    let first = units.remove(0);
    let zeros = if first.is_pair() {
        first.pairs
    } else {
        let mut zeros = first.pairs;
        if let Some(k) = units.iter().position(|u| !u.is_pair()) {
            zeros.extend(units.remove(k).pairs);
        }
        zeros
    };
    (zeros, units)
}

fn make_mode(
    name: ModeName,
    pairs: &[Eigenpair],
    scale: f64,
    names: &[&'static str; 6],
    why: String,
) -> Mode {
    let mut with_vectors: Vec<(Root, Vec<Component>)> =
        pairs.iter().map(|p| root(p, scale, names)).collect();
    let lambdas: Vec<Complex64> = pairs.iter().map(|p| p.value * scale).collect();
    let oscillatory = lambdas.len() == 2 && lambdas[0].im.abs() > REAL_TOL * lambdas[0].norm();
    let character = match (name, lambdas.len(), oscillatory) {
        (ModeName::RigidBodyLongitudinal | ModeName::RigidBodyLateral, _, _) => Character::Neutral,
        (_, 2, true) => Character::Oscillatory,
        (_, 2, false) => Character::Overdamped,
        _ if lambdas[0].re > 0.0 => Character::Divergent,
        _ => Character::Convergent,
    };
    // For two real roots the slower one (smallest damping rate) dominates the response.
    if character == Character::Overdamped {
        with_vectors.sort_by(|a, b| {
            a.0.properties
                .damping_rate_per_s
                .total_cmp(&b.0.properties.damping_rate_per_s)
        });
    }
    let (roots, eigenvectors): (Vec<Root>, Vec<Vec<Component>>) = with_vectors.into_iter().unzip();
    let properties = match character {
        Character::Neutral => RootProperties {
            damping_rate_per_s: 0.0,
            time_to_99_percent_s: None,
            doubling_time_s: None,
            damped_frequency_rad_s: None,
            period_s: None,
        },
        _ => roots[0].properties,
    };
    let (wn, zeta) = if character == Character::Oscillatory {
        let (wn, zeta) = natural_frequency_and_damping(lambdas[0], lambdas[1]);
        (Some(wn), Some(zeta))
    } else {
        (None, None)
    };
    Mode {
        name,
        label: name.label(),
        character,
        properties,
        natural_frequency_rad_s: wn,
        damping_ratio: zeta,
        eigenvalues: roots.iter().map(|r| r.eigenvalue).collect(),
        eigenvalues_per_s: roots.iter().map(|r| r.eigenvalue_per_s).collect(),
        eigenvectors,
        roots,
        identified_by: why,
    }
}

/// The modes of one group with the matrices they come from; `M` is [`Mode`], or a mode with
/// later findings attached (`crate::linear::ModeReport`).
#[derive(Debug, Clone, Serialize)]
pub struct GroupModes<M = Mode> {
    /// Dimensionless [A] (rows).
    #[serde(rename = "A")]
    pub a: [[f64; 6]; 6],
    /// Dimensionless [B] (rows).
    #[serde(rename = "B")]
    pub b: [[f64; 6]; 6],
    pub states: [&'static str; 6],
    /// Dimensional eigenvalue = dimensionless x this [1/s].
    pub time_scale_per_s: f64,
    pub modes: Vec<M>,
    /// Largest relative residual |Av - lambda Bv| / (|v|(|A| + |lambda||B|)).
    pub max_residual: f64,
}

impl<M: std::ops::Deref<Target = Mode>> GroupModes<M> {
    /// The mode of this name, if the group has it.
    pub fn mode(&self, name: ModeName) -> Option<&M> {
        self.modes.iter().find(|m| m.name == name)
    }
}

impl GroupModes<Mode> {
    /// The mode of this name, if the group has it.
    pub fn mode(&self, name: ModeName) -> Option<&Mode> {
        self.modes.iter().find(|m| m.name == name)
    }
}

fn rows(m: &nalgebra::Matrix6<f64>) -> [[f64; 6]; 6] {
    let mut r = [[0.0; 6]; 6];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = m[(i, j)];
        }
    }
    r
}

/// Solve and name the longitudinal modes.
///
/// Besides the two zero roots there are four: the phugoid is the conjugate pair or pair of
/// real roots whose eigenvectors carry the most airspeed (|mu| against |alpha|), the short
/// period the rest; magnitudes confirm it (the phugoid is the slower mode).
pub fn longitudinal(model: &LinearModel) -> Result<GroupModes> {
    let (a, b) = model.longitudinal();
    let pairs = generalized_eigen(&a, &b, "longitudinal")?;
    let max_residual = pairs
        .iter()
        .map(|p| crate::linear::model::relative_residual(&a, &b, p))
        .fold(0.0, f64::max);
    let scale = model.reference.longitudinal_time_scale();
    let names = &LONGITUDINAL_STATES;
    let (zeros, units) = split(&pairs);
    // Choose the phugoid: two roots, not splitting a pair, with the largest speed content.
    let speed = |u: &Unit| u.content(0, &[0, 1]);
    let mut best: Option<(f64, Vec<usize>)> = None;
    for i in 0..units.len() {
        let mut candidates = vec![];
        if units[i].is_pair() {
            candidates.push(vec![i]);
        } else {
            for j in (i + 1)..units.len() {
                if !units[j].is_pair() {
                    candidates.push(vec![i, j]);
                }
            }
        }
        for c in candidates {
            let s: f64 = c.iter().map(|&k| speed(&units[k])).sum::<f64>() / c.len() as f64;
            if best.as_ref().is_none_or(|b| s > b.0) {
                best = Some((s, c));
            }
        }
    }
    let (phugoid_speed, phugoid_units) = best.expect("four non-zero longitudinal roots");
    let collect = |sel: &dyn Fn(usize) -> bool| -> Vec<Eigenpair> {
        units
            .iter()
            .enumerate()
            .filter(|(k, _)| sel(*k))
            .flat_map(|(_, u)| u.pairs.clone())
            .collect()
    };
    let ph = collect(&|k| phugoid_units.contains(&k));
    let sp = collect(&|k| !phugoid_units.contains(&k));
    let ph_mag = ph.iter().map(|p| p.value.norm()).fold(0.0, f64::max);
    let sp_mag = sp
        .iter()
        .map(|p| p.value.norm())
        .fold(f64::INFINITY, f64::min);
    let sp_speed = sp
        .iter()
        .map(|p| p.vector[0].norm() / (p.vector[0].norm() + p.vector[1].norm()))
        .sum::<f64>()
        / sp.len() as f64;
    let agree = if ph_mag <= sp_mag {
        "and is the slower mode"
    } else {
        "though it is not the slower mode (unusual: check the derivatives)"
    };
    let modes = vec![
        make_mode(
            ModeName::ShortPeriod,
            &sp,
            scale,
            names,
            format!("angle-of-attack dominated (|mu|/(|mu|+|alpha|) = {sp_speed:.3}), the faster pair of roots"),
        ),
        make_mode(
            ModeName::Phugoid,
            &ph,
            scale,
            names,
            format!("airspeed dominated (|mu|/(|mu|+|alpha|) = {phugoid_speed:.3}) {agree}"),
        ),
        make_mode(
            ModeName::RigidBodyLongitudinal,
            &zeros,
            scale,
            names,
            "the two zero roots (xi_x and xi_z do not feed back)".into(),
        ),
    ];
    Ok(GroupModes {
        a: rows(&a),
        b: rows(&b),
        states: LONGITUDINAL_STATES,
        time_scale_per_s: scale,
        modes,
        max_residual,
    })
}

/// Solve and name the lateral modes.
///
/// Usually a conjugate pair (Dutch roll) and two real roots: the larger in magnitude is the
/// roll mode, the smaller the spiral. With four real roots the middle two are an
/// overdamped Dutch roll; with two pairs, the pair with more sideslip content
/// (|beta|/(|beta|+|phi|)) is the Dutch roll and the other a coupled roll-spiral mode.
pub fn lateral(model: &LinearModel) -> Result<GroupModes> {
    let (a, b) = model.lateral();
    let pairs = generalized_eigen(&a, &b, "lateral")?;
    let max_residual = pairs
        .iter()
        .map(|p| crate::linear::model::relative_residual(&a, &b, p))
        .fold(0.0, f64::max);
    let scale = model.reference.lateral_time_scale();
    let names = &LATERAL_STATES;
    let (zeros, units) = split(&pairs);
    let sideslip = |u: &Unit| u.content(0, &[0, 4]);
    let mut modes = Vec::new();
    let reals: Vec<&Unit> = units.iter().filter(|u| !u.is_pair()).collect();
    let cpairs: Vec<&Unit> = units.iter().filter(|u| u.is_pair()).collect();
    match (cpairs.len(), reals.len()) {
        (1, 2) => {
            modes.push(make_mode(
                ModeName::Roll,
                &reals[1].pairs,
                scale,
                names,
                "the larger real root".into(),
            ));
            modes.push(make_mode(
                ModeName::Spiral,
                &reals[0].pairs,
                scale,
                names,
                "the smaller real root".into(),
            ));
            modes.push(make_mode(
                ModeName::DutchRoll,
                &cpairs[0].pairs,
                scale,
                names,
                format!(
                    "the complex pair (sideslip content {:.3})",
                    sideslip(cpairs[0])
                ),
            ));
        }
        (0, 4) => {
            modes.push(make_mode(
                ModeName::Roll,
                &reals[3].pairs,
                scale,
                names,
                "the largest real root".into(),
            ));
            modes.push(make_mode(
                ModeName::Spiral,
                &reals[0].pairs,
                scale,
                names,
                "the smallest real root".into(),
            ));
            let dr: Vec<Eigenpair> = reals[1]
                .pairs
                .iter()
                .chain(&reals[2].pairs)
                .copied()
                .collect();
            modes.push(make_mode(
                ModeName::DutchRoll,
                &dr,
                scale,
                names,
                "the two middle real roots (overdamped Dutch roll)".into(),
            ));
        }
        _ => {
            let (dr, rs) = if sideslip(cpairs[0]) >= sideslip(cpairs[1]) {
                (cpairs[0], cpairs[1])
            } else {
                (cpairs[1], cpairs[0])
            };
            modes.push(make_mode(
                ModeName::DutchRoll,
                &dr.pairs,
                scale,
                names,
                format!("the pair with more sideslip content ({:.3})", sideslip(dr)),
            ));
            modes.push(make_mode(
                ModeName::RollSpiral,
                &rs.pairs,
                scale,
                names,
                format!(
                    "roll and spiral coupled into a pair (sideslip content {:.3})",
                    sideslip(rs)
                ),
            ));
        }
    }
    modes.push(make_mode(
        ModeName::RigidBodyLateral,
        &zeros,
        scale,
        names,
        "the two zero roots (xi_y and psi do not feed back)".into(),
    ));
    Ok(GroupModes {
        a: rows(&a),
        b: rows(&b),
        states: LATERAL_STATES,
        time_scale_per_s: scale,
        modes,
        max_residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(re: f64, im: f64) -> Eigenpair {
        Eigenpair {
            value: Complex64::new(re, im),
            vector: [Complex64::new(1.0, 0.0); 6],
        }
    }

    /// A slow conjugate pair smaller than the second zero root (the case an optimizer candidate
    /// met, where the pair was split between the zeros and the rest and the search panicked):
    /// the zeros are the two real roots, every complex root is paired with its own conjugate.
    #[test]
    fn a_slow_pair_below_the_second_zero_root_stays_a_pair() {
        let roots = [
            root(1e-16, 0.0),
            root(-2e-4, 3e-4),
            root(-2e-4, -3e-4),
            root(1e-3, 0.0),
            root(-5.0, 2.0),
            root(-5.0, -2.0),
            root(-10.0, 0.0),
        ];
        let (zeros, units) = split(&roots);
        let mut z: Vec<f64> = zeros.iter().map(|p| p.value.re).collect();
        z.sort_by(f64::total_cmp);
        assert_eq!(z, [1e-16, 1e-3]);
        assert!(zeros.iter().all(|p| p.value.im == 0.0));
        assert_eq!(units.len(), 3);
        for u in &units {
            if u.is_pair() {
                assert_eq!(u.pairs[0].value, u.pairs[1].value.conj());
                assert!(u.pairs[0].value.im > 0.0);
            } else {
                assert_eq!(u.pairs[0].value, Complex64::new(-10.0, 0.0));
            }
        }
    }

    /// Zero roots that come out of the eigensolver as a tiny complex pair are the zeros (the old
    /// code did this too: it guards the new choice of zeros, it is not a regression test).
    #[test]
    fn zero_roots_as_a_tiny_pair_are_the_zeros() {
        let roots = [
            root(1e-17, 2e-17),
            root(1e-17, -2e-17),
            root(-0.1, 0.5),
            root(-0.1, -0.5),
            root(-3.0, 0.0),
            root(-7.0, 0.0),
        ];
        let (zeros, units) = split(&roots);
        assert!(zeros.iter().all(|p| p.value.norm() < 1e-15));
        assert_eq!(zeros.len(), 2);
        assert_eq!(units.len(), 3);
    }
}
