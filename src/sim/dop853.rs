//! Dormand-Prince 8(5,3), our own stepper on the 13-state vector.
//!
//! The method of Hairer, Norsett & Wanner (*Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, Section II.10, code DOP853): twelve stages, an 8th-order solution,
//! the error estimate blending the 5th- and 3rd-order embedded ones,
//! err = |h| E5 / sqrt(n (E5^2 + 0.01 E3^2)) in the scaled RMS norm
//! sc_i = atol + rtol max(|y_i|, |y1_i|), and the step factor err^(1/8)/0.9 bounded to
//! [1/6, 3] (beta = 0, as DOP853's default). It replaces ode_solvers' Dop853, whose generic
//! stage loop looked every coefficient up through a match and built nalgebra temporaries: 12%
//! of a gusty Monte Carlo flight; and whose 12th stage sits at c12 = 0 instead of 1, which we
//! had to work around by carrying time in the state. Same algorithm and controller, so the
//! same steps to rounding (the tableau's order is tested below; `integration.rs` tests event
//! location and time-dependent systems).

#![allow(clippy::excessive_precision)] // the tableau as published (Hairer), digits beyond f64 included

use crate::sim::dynamics::State;

/// Nodes c_i (c_12 = 1: the last stage is at the step end).
const C: [f64; 12] = [
    0.0,
    0.526001519587677318785587544488E-01,
    0.789002279381515978178381316732E-01,
    0.118350341907227396726757197510E+00,
    0.281649658092772603273242802490E+00,
    0.333333333333333333333333333333E+00,
    0.25E+00,
    0.307692307692307692307692307692E+00,
    0.651282051282051282051282051282E+00,
    0.6E+00,
    0.857142857142857142857142857142E+00,
    1.0,
];

/// Stage coefficients a_ij, row i (0-based stage) over the stages before it.
const A: [[f64; 11]; 12] = [
    [0.0; 11],
    [
        5.26001519587677318785587544488E-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        1.97250569845378994544595329183E-2,
        5.91751709536136983633785987549E-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.95875854768068491816892993775E-2,
        0.0,
        8.87627564304205475450678981324E-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.41365134159266685502369798665E-1,
        0.0,
        -8.84549479328286085344864962717E-1,
        9.24834003261792003115737966543E-1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.7037037037037037037037037037E-2,
        0.0,
        0.0,
        1.70828608729473871279604482173E-1,
        1.25467687566822425016691814123E-1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.7109375E-2,
        0.0,
        0.0,
        1.70252211019544039314978060272E-1,
        6.02165389804559606850219397283E-2,
        -1.7578125E-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.70920001185047927108779319836E-2,
        0.0,
        0.0,
        1.70383925712239993810214054705E-1,
        1.07262030446373284651809199168E-1,
        -1.53194377486244017527936158236E-2,
        8.27378916381402288758473766002E-3,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        6.24110958716075717114429577812E-1,
        0.0,
        0.0,
        -3.36089262944694129406857109825E0,
        -8.68219346841726006818189891453E-1,
        2.75920996994467083049415600797E1,
        2.01540675504778934086186788979E1,
        -4.34898841810699588477366255144E1,
        0.0,
        0.0,
        0.0,
    ],
    [
        4.77662536438264365890433908527E-1,
        0.0,
        0.0,
        -2.48811461997166764192642586468E0,
        -5.90290826836842996371446475743E-1,
        2.12300514481811942347288949897E1,
        1.52792336328824235832596922938E1,
        -3.32882109689848629194453265587E1,
        -2.03312017085086261358222928593E-2,
        0.0,
        0.0,
    ],
    [
        -9.3714243008598732571704021658E-1,
        0.0,
        0.0,
        5.18637242884406370830023853209E0,
        1.09143734899672957818500254654E0,
        -8.14978701074692612513997267357E0,
        -1.85200656599969598641566180701E1,
        2.27394870993505042818970056734E1,
        2.49360555267965238987089396762E0,
        -3.0467644718982195003823669022E0,
        0.0,
    ],
    [
        2.27331014751653820792359768449E0,
        0.0,
        0.0,
        -1.05344954667372501984066689879E1,
        -2.00087205822486249909675718444E0,
        -1.79589318631187989172765950534E1,
        2.79488845294199600508499808837E1,
        -2.85899827713502369474065508674E0,
        -8.87285693353062954433549289258E0,
        1.23605671757943030647266201528E1,
        6.43392746015763530355970484046E-1,
    ],
];

/// Weights b_i of the 8th-order solution.
const B: [f64; 12] = [
    5.42937341165687622380535766363E-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566E0,
    1.89151789931450038304281599044E0,
    -5.8012039600105847814672114227E0,
    3.1116436695781989440891606237E-1,
    -1.52160949662516078556178806805E-1,
    2.01365400804030348374776537501E-1,
    4.47106157277725905176885569043E-2,
];

/// The 3rd-order embedded estimate: b - (bhh1 k1 + bhh2 k9 + bhh3 k12).
const BHH: [f64; 3] = [
    0.244094488188976377952755905512E+00,
    0.733846688281611857341361741547E+00,
    0.220588235294117647058823529412E-01,
];

/// The 5th-order error weights e_i.
const E: [f64; 12] = [
    0.1312004499419488073250102996E-01,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753E+01,
    -0.4957589496572501915214079952E+00,
    0.1664377182454986536961530415E+01,
    -0.3503288487499736816886487290E+00,
    0.3341791187130174790297318841E+00,
    0.8192320648511571246570742613E-01,
    -0.2235530786388629525884427845E-01,
];

const SAFETY: f64 = 0.9;
/// Largest step growth 6 and shrink 1/3 per step (DOP853's fac2 and fac1).
const GROW: f64 = 6.0;
const SHRINK: f64 = 0.333;
const N: usize = 13;

/// Counts of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Stats {
    pub accepted: u64,
    pub rejected: u64,
    pub evaluations: u64,
}

/// Why a run stopped before its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Failure {
    /// More than the allowed steps; at time t [s].
    TooManySteps { t: f64, steps: u64 },
    /// The step fell below rounding of t.
    StepUnderflow { t: f64 },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::TooManySteps { t, steps } => {
                write!(f, "Stopped at x = {t}. Need more than {steps} steps.")
            }
            Failure::StepUnderflow { t } => write!(f, "Stopped at x = {t}. Step size underflow."),
        }
    }
}

/// Integrate y' = f(t, y) from (t0, y0) to t1 > t0 with the first step `h0` (0: Hairer's
/// initial-step estimate) and steps at most t1 - t0. `accepted(t, y)` is called at every
/// accepted step end; returning true stops the run there.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate(
    f: &mut impl FnMut(f64, &State) -> State,
    t0: f64,
    t1: f64,
    y0: State,
    rtol: f64,
    atol: f64,
    h0: f64,
    max_steps: u64,
    accepted: &mut impl FnMut(f64, &State) -> bool,
) -> Result<Stats, Failure> {
    let h_max = t1 - t0;
    let mut stats = Stats::default();
    let mut t = t0;
    // Plain arrays in the stage arithmetic: the compiler vectorizes these loops.
    let mut y: [f64; N] = y0.into();
    let mut k = [[0.0; N]; 12];
    k[0] = f(t, &y0).into();
    stats.evaluations += 1;
    let mut h = if h0 > 0.0 {
        h0.min(h_max)
    } else {
        stats.evaluations += 1;
        initial_step(f, t, &y0, &State::from(k[0]), rtol, atol, h_max)
    };
    let mut rejected_last = false;
    let mut steps = 0u64;
    let mut last = false;
    loop {
        if steps >= max_steps {
            return Err(Failure::TooManySteps { t, steps });
        }
        if 0.1 * h.abs() <= f64::EPSILON * t.abs() {
            return Err(Failure::StepUnderflow { t });
        }
        if t + 1.01 * h - t1 > 0.0 {
            h = t1 - t;
            last = true;
        }
        steps += 1;

        for s in 1..12 {
            let mut ys = y;
            for (j, kj) in k.iter().enumerate().take(s) {
                let c = h * A[s][j];
                if c != 0.0 {
                    for i in 0..N {
                        ys[i] += c * kj[i];
                    }
                }
            }
            k[s] = f(t + C[s] * h, &State::from(ys)).into();
        }
        stats.evaluations += 11;

        let mut sum = [0.0; N];
        let mut e5 = [0.0; N];
        for s in 0..12 {
            let (b, e) = (B[s], E[s]);
            if b != 0.0 || e != 0.0 {
                for i in 0..N {
                    sum[i] += b * k[s][i];
                    e5[i] += e * k[s][i];
                }
            }
        }
        let (mut err5, mut err3) = (0.0, 0.0);
        let mut y1 = y;
        for i in 0..N {
            y1[i] += h * sum[i];
            let e3 = sum[i] - BHH[0] * k[0][i] - BHH[1] * k[8][i] - BHH[2] * k[11][i];
            let sc = atol + y[i].abs().max(y1[i].abs()) * rtol;
            err5 += (e5[i] / sc) * (e5[i] / sc);
            err3 += (e3 / sc) * (e3 / sc);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (deno * N as f64)).sqrt();

        let fac11 = err.powf(0.125);
        let fac = (1.0 / GROW).max((1.0 / SHRINK).min(fac11 / SAFETY));
        let mut h_new = h / fac;
        if err <= 1.0 {
            stats.accepted += 1;
            if h_new > h_max {
                h_new = h_max;
            }
            if rejected_last {
                h_new = h_new.min(h);
            }
            rejected_last = false;
            let y1s = State::from(y1);
            // First same as last: the next step's first stage.
            k[0] = f(t + h, &y1s).into();
            stats.evaluations += 1;
            t += h;
            y = y1;
            if accepted(t, &y1s) || last {
                return Ok(stats);
            }
        } else {
            h_new = h / (1.0 / SHRINK).min(fac11 / SAFETY);
            rejected_last = true;
            last = false;
            if stats.accepted >= 1 {
                stats.rejected += 1;
            }
        }
        h = h_new;
    }
}

/// Hairer's initial step for order 8: h0 from the scaled norms of y0 and f0, one Euler
/// step to estimate the second derivative, then h = min(100 h0, (0.01/max(|f0|, |f'|))^(1/8)).
fn initial_step(
    f: &mut impl FnMut(f64, &State) -> State,
    t: f64,
    y: &State,
    f0: &State,
    rtol: f64,
    atol: f64,
    h_max: f64,
) -> f64 {
    let (mut d0, mut d1) = (0.0, 0.0);
    for i in 0..N {
        let sc = atol + y[i].abs() * rtol;
        d0 += (y[i] / sc) * (y[i] / sc);
        d1 += (f0[i] / sc) * (f0[i] / sc);
    }
    let h0 = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * (d0 / d1).sqrt()
    }
    .min(h_max);
    let y1 = y + f0 * h0;
    let f1 = f(t + h0, &y1);
    let mut d2 = 0.0;
    for i in 0..N {
        let sc = atol + y[i].abs() * rtol;
        d2 += ((f1[i] - f0[i]) / sc) * ((f1[i] - f0[i]) / sc);
    }
    let d2 = d2.sqrt() / h0;
    let h1 = if d1.sqrt().max(d2.abs()) <= 1e-15 {
        1e-6_f64.max(h0.abs() * 1e-3)
    } else {
        (0.01 / d1.sqrt().max(d2)).powf(0.125)
    };
    (100.0 * h0).min(h1.min(h_max))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One step of y' = (y, cos t) from t = 0.3 over h, accepted at a loose tolerance: the
    /// local errors of y = e^t and of sin t.
    fn one_step_errors(h: f64) -> (f64, f64) {
        let mut f = |t: f64, y: &State| {
            let mut d = State::zeros();
            d[0] = y[0];
            d[1] = t.cos();
            d
        };
        let t0: f64 = 0.3;
        let mut y0 = State::zeros();
        y0[0] = t0.exp();
        y0[1] = t0.sin();
        let mut end = (0.0, State::zeros());
        let stats = integrate(&mut f, t0, t0 + h, y0, 1.0, 1.0, h, 10, &mut |t, y| {
            end = (t, *y);
            false
        })
        .unwrap();
        assert_eq!(stats.accepted, 1);
        let (t, y) = end;
        ((y[0] - t.exp()).abs(), (y[1] - t.sin()).abs())
    }

    #[test]
    fn the_tableau_has_order_eight() {
        // Local error O(h^9): halving h divides it by 2^9 = 512 (the e^t and the explicit
        // time dependence through the stage times c_i).
        let (a1, b1) = one_step_errors(0.8);
        let (a2, b2) = one_step_errors(0.4);
        for (name, ratio) in [("exp", a1 / a2), ("sin", b1 / b2)] {
            assert!((350.0..800.0).contains(&ratio), "{name}: ratio {ratio}");
        }
    }
}
