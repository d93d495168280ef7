//! Handling qualities, MIL-F-8785C (5 Nov 1980), Category B flight phases, Class I airplane:
//! phugoid 3.2.1.2, short-period frequency (CAP, Fig. 2) 3.2.2.1.1 and damping (Table IV)
//! 3.2.2.1.2, Dutch roll (Table VI) 3.3.1.1, roll mode (Table VII) 3.3.1.2, spiral
//! (Table VIII) 3.3.1.3, as tabulated in `model.md`.

use serde::Serialize;

use crate::linear::model::LinearModel;
use crate::linear::modes::{Character, GroupModes, Mode, ModeName};

/// One criterion of a mode and the level it gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criterion {
    pub criterion: String,
    /// 1, 2, 3, or 4 for "worse than Level 3"; none when it does not apply.
    pub level: Option<u8>,
    pub note: String,
}

/// The level of one mode: the worst of its criteria.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HandlingQuality {
    pub mode: ModeName,
    pub level: Option<u8>,
    pub criteria: Vec<Criterion>,
}

/// Control anticipation parameter CAP = omega_n_sp^2 / (n/alpha), n/alpha = CL_alpha/CL0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cap {
    /// [1/s^2].
    pub cap_per_s2: f64,
    /// omega_n of the short period [rad/s].
    pub natural_frequency_rad_s: f64,
    /// n/alpha = CL_alpha / CL0 [g/rad].
    pub n_alpha: f64,
    pub note: String,
}

/// Level from thresholds on a value where larger is better (`l1 >= l2 >= l3`).
fn at_least(x: f64, l1: f64, l2: f64, l3: f64) -> u8 {
    if x >= l1 {
        1
    } else if x >= l2 {
        2
    } else if x >= l3 {
        3
    } else {
        4
    }
}

/// "Level 1" .. "Level 3", or "worse than Level 3".
pub fn level_name(l: u8) -> String {
    if l <= 3 {
        format!("Level {l}")
    } else {
        "worse than Level 3".into()
    }
}

/// Short-period CAP; for an overdamped short period omega_n^2 is the product of its two
/// real roots (the constant term of its characteristic quadratic), and the note says so.
pub fn cap(model: &LinearModel, sp: &Mode) -> Cap {
    let l = sp.lambdas();
    let wn2 = (l[0] * l[1]).re;
    let n_alpha = model.derivatives.cl_alpha / model.derivatives.cl0;
    let note = match sp.character {
        Character::Oscillatory => "omega_n from the short-period complex pair".to_string(),
        _ => "the short period is overdamped (two real roots): omega_n^2 is taken as the product of the two roots, the constant term of its characteristic quadratic".to_string(),
    };
    Cap {
        cap_per_s2: wn2 / n_alpha,
        natural_frequency_rad_s: wn2.max(0.0).sqrt(),
        n_alpha,
        note,
    }
}

fn worst(criteria: &[Criterion]) -> Option<u8> {
    criteria.iter().filter_map(|c| c.level).max()
}

/// Levels of every mode.
pub fn assess(
    model: &LinearModel,
    long: &GroupModes,
    lat: &GroupModes,
) -> (Option<Cap>, Vec<HandlingQuality>) {
    let mut out = Vec::new();
    let mut cap_out = None;
    if let Some(sp) = long.mode(ModeName::ShortPeriod) {
        let c = cap(model, sp);
        let cap_level = if (0.085..=3.6).contains(&c.cap_per_s2) {
            1
        } else if (0.038..=10.0).contains(&c.cap_per_s2) {
            2
        } else {
            3
        };
        let mut criteria = vec![Criterion {
            criterion: "CAP (3.2.2.1.1): Level 1 0.085-3.6, Level 2 0.038-10 1/s^2".into(),
            level: Some(cap_level),
            note: format!("CAP = {:.4} 1/s^2: {}", c.cap_per_s2, level_name(cap_level)),
        }];
        criteria.push(match sp.damping_ratio {
            Some(z) => {
                let l = if (0.30..=2.0).contains(&z) {
                    1
                } else if (0.20..=2.0).contains(&z) {
                    2
                } else if z >= 0.15 {
                    3
                } else {
                    4
                };
                Criterion {
                    criterion: "damping ratio (3.2.2.1.2): Level 1 0.30-2.00, Level 2 0.20-2.00, Level 3 >= 0.15".into(),
                    level: Some(l),
                    note: format!("zeta = {z:.4}: {}", level_name(l)),
                }
            }
            None => Criterion {
                criterion: "damping ratio (3.2.2.1.2)".into(),
                level: None,
                note: "does not apply: the short period is overdamped (two real roots), it has no damping ratio".into(),
            },
        });
        out.push(HandlingQuality {
            mode: ModeName::ShortPeriod,
            level: worst(&criteria),
            criteria,
        });
        cap_out = Some(c);
    }
    if let Some(ph) = long.mode(ModeName::Phugoid) {
        let criterion = match (ph.damping_ratio, ph.character) {
            (Some(z), _) if z >= 0.0 => {
                let l = if z >= 0.04 { 1 } else { 2 };
                Criterion {
                    criterion: "phugoid (3.2.1.2): Level 1 zeta >= 0.04, Level 2 zeta >= 0, Level 3 T2 >= 55 s".into(),
                    level: Some(l),
                    note: format!("zeta = {z:.4}: {}", level_name(l)),
                }
            }
            _ => match ph.properties.doubling_time_s {
                Some(t2) => {
                    let l = if t2 >= 55.0 { 3 } else { 4 };
                    Criterion {
                        criterion: "phugoid (3.2.1.2): Level 3 time to double >= 55 s".into(),
                        level: Some(l),
                        note: format!("divergent, time to double {t2:.2} s: {}", level_name(l)),
                    }
                }
                None => Criterion {
                    criterion: "phugoid (3.2.1.2): Level 1 zeta >= 0.04".into(),
                    level: Some(1),
                    note: "non-oscillatory and convergent: no oscillation to damp, Level 1".into(),
                },
            },
        };
        out.push(HandlingQuality {
            mode: ModeName::Phugoid,
            level: criterion.level,
            criteria: vec![criterion],
        });
    }
    if let Some(roll) = lat.mode(ModeName::Roll) {
        let sigma = roll.properties.damping_rate_per_s;
        let criterion = if sigma > 0.0 {
            let tau = 1.0 / sigma;
            let l = if tau <= 1.4 {
                1
            } else if tau <= 3.0 {
                2
            } else if tau <= 10.0 {
                3
            } else {
                4
            };
            Criterion {
                criterion: "roll-mode time constant (3.3.1.2): Level 1 <= 1.4 s, Level 2 <= 3.0 s, Level 3 <= 10 s".into(),
                level: Some(l),
                note: format!("tau_R = {tau:.4} s: {}", level_name(l)),
            }
        } else {
            Criterion {
                criterion: "roll-mode time constant (3.3.1.2)".into(),
                level: Some(4),
                note: "the roll mode is divergent: worse than Level 3".into(),
            }
        };
        out.push(HandlingQuality {
            mode: ModeName::Roll,
            level: criterion.level,
            criteria: vec![criterion],
        });
    }
    if let Some(sp) = lat.mode(ModeName::Spiral) {
        let criterion = match sp.properties.doubling_time_s {
            Some(t2) => {
                let l = at_least(t2, 20.0, 12.0, 4.0);
                Criterion {
                    criterion: "spiral time to double (3.3.1.3): Level 1 >= 20 s, Level 2 >= 12 s, Level 3 >= 4 s".into(),
                    level: Some(l),
                    note: format!("divergent, time to double {t2:.2} s: {}", level_name(l)),
                }
            }
            None => Criterion {
                criterion: "spiral time to double (3.3.1.3)".into(),
                level: Some(1),
                note: "convergent spiral: Level 1".into(),
            },
        };
        out.push(HandlingQuality {
            mode: ModeName::Spiral,
            level: criterion.level,
            criteria: vec![criterion],
        });
    }
    if let Some(dr) = lat.mode(ModeName::DutchRoll) {
        let criteria = match (dr.damping_ratio, dr.natural_frequency_rad_s) {
            (Some(z), Some(wn)) => {
                let zw = z * wn;
                let lz = at_least(z, 0.08, 0.02, 0.0);
                let lzw = at_least(zw, 0.15, 0.05, f64::NEG_INFINITY);
                let lw = if wn >= 0.4 { 1 } else { 4 };
                vec![
                    Criterion {
                        criterion:
                            "zeta_d (3.3.1.1): Level 1 >= 0.08, Level 2 >= 0.02, Level 3 >= 0"
                                .into(),
                        level: Some(lz),
                        note: format!("zeta_d = {z:.4}: {}", level_name(lz)),
                    },
                    Criterion {
                        criterion:
                            "zeta_d omega_nd (3.3.1.1): Level 1 >= 0.15, Level 2 >= 0.05 rad/s"
                                .into(),
                        level: Some(lzw),
                        note: format!("zeta_d omega_nd = {zw:.4} rad/s: {}", level_name(lzw)),
                    },
                    Criterion {
                        criterion: "omega_nd (3.3.1.1): >= 0.4 rad/s at every level".into(),
                        level: Some(lw),
                        note: format!("omega_nd = {wn:.4} rad/s: {}", level_name(lw)),
                    },
                ]
            }
            _ => vec![Criterion {
                criterion: "Dutch roll (3.3.1.1)".into(),
                level: None,
                note: "does not apply: the Dutch roll is non-oscillatory (two real roots)".into(),
            }],
        };
        out.push(HandlingQuality {
            mode: ModeName::DutchRoll,
            level: worst(&criteria),
            criteria,
        });
    }
    (cap_out, out)
}
