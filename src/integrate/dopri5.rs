//! Dormand-Prince 5(4) with FSAL, PI step-size control, dense output and events.
//!
//! # Source
//! Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6;
//! Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I* (HNW I), §II.4 (error norm,
//! PI controller with beta = 0.04, safety 0.9, factor limits 0.2 and 10, initial step `hinit`) and
//! §II.6 (the continuous extension of order 4, `contd5` of dopri5.f).
//!
//! Error norm: err = sqrt(mean((e_i / (atol_i + rtol w_i max(|y0_i - o_i|, |y1_i - o_i|)))^2)),
//! over the components whose atol is finite (an infinite atol marks a component the caller does
//! not use: it is carried, not measured),
//! with per-component offsets o_i and relative weights w_i (see [`super::Settings`]); a step is
//! accepted when err <= 1.

use super::events::event_values;
use super::events::{first_crossing, Event};
use super::{
    all_finite, Dense, IntegrationError, Outcome, Settings, Stats, StepObserver, Truncated,
    MAX_EVENTS,
};
use nalgebra::SVector;

/// The Dormand-Prince tableau as exact rationals; c_i = sum_j a_ij.
struct Tableau;
impl Tableau {
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A21: f64 = 1.0 / 5.0;
    const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
    const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
    const A5: [f64; 4] = [
        19_372.0 / 6_561.0,
        -25_360.0 / 2_187.0,
        64_448.0 / 6_561.0,
        -212.0 / 729.0,
    ];
    const A6: [f64; 5] = [
        9_017.0 / 3_168.0,
        -355.0 / 33.0,
        46_732.0 / 5_247.0,
        49.0 / 176.0,
        -5_103.0 / 18_656.0,
    ];
    /// Fifth-order weights (also row 7 of A: FSAL); b2 = 0.
    const B: [f64; 6] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1_113.0,
        125.0 / 192.0,
        -2_187.0 / 6_784.0,
        11.0 / 84.0,
    ];
    /// b - b_hat, the error weights, for k1..k7 (e2 = 0).
    const E: [f64; 7] = [
        71.0 / 57_600.0,
        0.0,
        -71.0 / 16_695.0,
        71.0 / 1_920.0,
        -17_253.0 / 339_200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    /// Dense-output weights d_i (dopri5.f, `contd5`), for k1..k7 (d2 = 0).
    const D: [f64; 7] = [
        -12_715_105_075.0 / 11_282_082_432.0,
        0.0,
        87_487_479_700.0 / 32_700_410_799.0,
        -10_690_763_975.0 / 1_880_347_072.0,
        701_980_252_875.0 / 199_316_789_632.0,
        -1_453_857_185.0 / 822_651_844.0,
        69_997_945.0 / 29_380_423.0,
    ];
}

/// The order-4 continuous extension over one step (HNW I §II.6):
/// y(t0 + theta h) = r1 + theta (r2 + (1 - theta)(r3 + theta (r4 + (1 - theta) r5))).
pub struct Dense5<const N: usize> {
    t0: f64,
    t1: f64,
    h: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> Dense<N> for Dense5<N> {
    fn t_start(&self) -> f64 {
        self.t0
    }
    fn t_end(&self) -> f64 {
        self.t1
    }
    #[inline]
    fn eval(&self, t: f64) -> SVector<f64, N> {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        self.r[0] + (self.r[1] + (self.r[2] + (self.r[3] + self.r[4] * th1) * th) * th1) * th
    }
}

#[inline]
fn error_norm<const N: usize>(
    err: &SVector<f64, N>,
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    s: &Settings<N>,
) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for i in (0..N).filter(|&i| s.atol[i].is_finite()) {
        let o = s.offset[i];
        let sk = s.atol[i] + s.rtol * s.relative[i] * (y0[i] - o).abs().max((y1[i] - o).abs());
        let q = err[i] / sk;
        sum += q * q;
        n += 1;
    }
    (sum / n.max(1) as f64).sqrt()
}

/// Hairer's initial step (HNW I §II.4, `hinit`), order 5.
fn initial_step<const N: usize, F>(
    f: &F,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    dir: f64,
    s: &Settings<N>,
    stats: &mut Stats,
) -> f64
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let scale = |i: usize| s.atol[i] + s.rtol * s.relative[i] * (y0[i] - s.offset[i]).abs();
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in (0..N).filter(|&i| s.atol[i].is_finite()) {
        dnf += (f0[i] / scale(i)).powi(2);
        dny += (y0[i] / scale(i)).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(s.max_step_s);
    let y1 = y0 + f0 * (h * dir);
    let f1 = f(t0 + h * dir, &y1);
    stats.rhs_evaluations += 1;
    let mut der2 = 0.0;
    for i in (0..N).filter(|&i| s.atol[i].is_finite()) {
        der2 += ((f1[i] - f0[i]) / scale(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(0.2)
    };
    (100.0 * h).min(h1).min(s.max_step_s)
}

/// Integrate dy/dt = f(t, y) from `t0` to `t_end` (which may be below `t0`), stopping at the first
/// event crossed.
#[allow(clippy::too_many_arguments)]
pub fn dopri5<const N: usize, F, O>(
    f: &F,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    events: &[Event<'_, N>],
    settings: &Settings<N>,
    observer: &mut O,
    stats: &mut Stats,
) -> Result<Outcome<N>, IntegrationError>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    O: StepObserver<N>,
{
    let mut t = t0;
    let mut y = y0;
    if t_end == t0 {
        return Ok(Outcome {
            t,
            y,
            event: None,
            last_step_s: settings.step_s,
        });
    }
    let dir = (t_end - t0).signum();
    let mut g_store = [0.0_f64; MAX_EVENTS];
    let g_before = event_values(events, t, &y, &mut g_store)?;
    let mut k1 = f(t, &y);
    stats.rhs_evaluations += 1;
    if !all_finite(&k1) || !all_finite(&y) {
        return Err(IntegrationError::NonFinite { t_s: t });
    }
    // A given first step (the last phase's) is never below the smallest step: a phase that ended
    // a rounding error after its last step's end hands on a step of an ulp or two.
    let mut h = if settings.step_s > 0.0 {
        settings
            .step_s
            .max(settings.min_step_s)
            .min(settings.max_step_s)
    } else {
        initial_step(f, t, &y, &k1, dir, settings, stats)
    };
    let mut control = StepControl::new(settings.step_s <= 0.0);
    for _ in 0..settings.max_steps {
        let remaining = (t_end - t) * dir;
        let last = h >= remaining;
        // The step the control chose, handed on (not the last step cut to the end).
        let chosen = h;
        if last {
            h = remaining;
        }
        if h < settings.min_step_s && !last {
            return Err(IntegrationError::StepSizeUnderflow { t_s: t, h_s: h });
        }
        let hd = h * dir;
        let t_new = if last { t_end } else { t + hd };
        let trial = try_step(f, t, &y, k1, hd, t_new, stats);
        let finite = all_finite(&trial.y_new) && all_finite(&trial.k[6]);
        let err = if finite {
            error_norm(&trial.error(hd), &y, &trial.y_new, settings)
        } else {
            f64::INFINITY
        };
        if err > 1.0 {
            stats.rejected_steps += 1;
            if !finite && h <= settings.min_step_s {
                return Err(IntegrationError::NonFinite { t_s: t });
            }
            h = control.rejected(err, finite, h);
            continue;
        }
        stats.steps += 1;
        let dense = trial.dense((t, t_new), hd, &y);
        if let Some((idx, t_ev)) = first_crossing(events, g_before, &dense, &trial.y_new) {
            let y_ev = dense.eval(t_ev);
            observer.on_step(&Truncated {
                inner: &dense,
                t_end: t_ev,
            });
            return Ok(Outcome {
                t: t_ev,
                y: y_ev,
                event: Some(idx),
                last_step_s: h,
            });
        }
        observer.on_step(&dense);
        t = t_new;
        y = trial.y_new;
        k1 = trial.k[6];
        if last {
            return Ok(Outcome {
                t,
                y,
                event: None,
                last_step_s: chosen.max(h),
            });
        }
        h = control.accepted(err, h).min(settings.max_step_s);
    }
    Err(IntegrationError::MaxSteps { t_s: t })
}

/// One Dormand-Prince trial step: its seven stages (the last the derivative at the new point,
/// first-same-as-last) and the new state.
struct Trial<const N: usize> {
    k: [SVector<f64, N>; 7],
    y_new: SVector<f64, N>,
}

impl<const N: usize> Trial<N> {
    /// The embedded error estimate of a step of signed size `hd`.
    #[inline]
    fn error(&self, hd: f64) -> SVector<f64, N> {
        let e = Tableau::E;
        let k = &self.k;
        (k[0] * e[0] + k[2] * e[2] + k[3] * e[3] + k[4] * e[4] + k[5] * e[5] + k[6] * e[6]) * hd
    }

    /// The continuous extension over the step `(t, t_new)` from `y`.
    #[inline]
    fn dense(&self, (t, t_new): (f64, f64), hd: f64, y: &SVector<f64, N>) -> Dense5<N> {
        let d = Tableau::D;
        let k = &self.k;
        let ydiff = self.y_new - y;
        let bspl = k[0] * hd - ydiff;
        Dense5 {
            t0: t,
            t1: t_new,
            h: hd,
            r: [
                *y,
                ydiff,
                bspl,
                ydiff - k[6] * hd - bspl,
                (k[0] * d[0] + k[2] * d[2] + k[3] * d[3] + k[4] * d[4] + k[5] * d[5] + k[6] * d[6])
                    * hd,
            ],
        }
    }
}

/// The stages of a step of signed size `hd` from (`t`, `y`), whose derivative is `k1`, to `t_new`.
#[inline]
fn try_step<const N: usize, F>(
    f: &F,
    t: f64,
    y: &SVector<f64, N>,
    k1: SVector<f64, N>,
    hd: f64,
    t_new: f64,
    stats: &mut Stats,
) -> Trial<N>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let y = *y;
    let c = Tableau::C;
    let y2 = y + k1 * (hd * Tableau::A21);
    let k2 = f(t + c[1] * hd, &y2);
    let y3 = y + (k1 * Tableau::A3[0] + k2 * Tableau::A3[1]) * hd;
    let k3 = f(t + c[2] * hd, &y3);
    let y4 = y + (k1 * Tableau::A4[0] + k2 * Tableau::A4[1] + k3 * Tableau::A4[2]) * hd;
    let k4 = f(t + c[3] * hd, &y4);
    let y5 = y
        + (k1 * Tableau::A5[0] + k2 * Tableau::A5[1] + k3 * Tableau::A5[2] + k4 * Tableau::A5[3])
            * hd;
    let k5 = f(t + c[4] * hd, &y5);
    let y6 = y
        + (k1 * Tableau::A6[0]
            + k2 * Tableau::A6[1]
            + k3 * Tableau::A6[2]
            + k4 * Tableau::A6[3]
            + k5 * Tableau::A6[4])
            * hd;
    let k6 = f(t + hd, &y6);
    let b = Tableau::B;
    let y_new = y + (k1 * b[0] + k3 * b[2] + k4 * b[3] + k5 * b[4] + k6 * b[5]) * hd;
    let k7 = f(t_new, &y_new);
    stats.rhs_evaluations += 6;
    Trial {
        k: [k1, k2, k3, k4, k5, k6, k7],
        y_new,
    }
}

/// Hairer's step-size control with a PI (Lund) stabilisation.
struct StepControl {
    fac_old: f64,
    /// The step came from the initial-step estimate (it may grow further).
    from_estimate: bool,
    last_rejected: bool,
}

impl StepControl {
    const SAFETY: f64 = 0.9;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 10.0;
    const BETA: f64 = 0.04;
    const EXPO: f64 = 0.2 - Self::BETA * 0.75;
    /// After Hairer's initial-step estimate, which is conservative by design (on the Aerobee's
    /// launch its first step errs by 6e-12 of the tolerance), the first accepted step may grow
    /// by up to this factor rather than FAC_MAX.
    const FIRST_FAC_MAX: f64 = 100.0;

    fn new(from_estimate: bool) -> Self {
        StepControl {
            fac_old: 1e-4,
            from_estimate,
            last_rejected: false,
        }
    }

    /// The next step after an accepted step `h` of scaled error `err`.
    #[inline]
    fn accepted(&mut self, err: f64, h: f64) -> f64 {
        let fac11 = err.powf(Self::EXPO);
        let growth = if self.from_estimate {
            Self::FIRST_FAC_MAX
        } else {
            Self::FAC_MAX
        };
        self.from_estimate = false;
        let fac = (fac11 / self.fac_old.powf(Self::BETA) / Self::SAFETY)
            .clamp(1.0 / growth, 1.0 / Self::FAC_MIN);
        let mut h_new = h / fac;
        if self.last_rejected {
            h_new = h_new.min(h);
        }
        self.fac_old = err.max(1e-4);
        self.last_rejected = false;
        h_new
    }

    /// The retry after a rejected step `h` of scaled error `err` (infinite: not finite).
    #[inline]
    fn rejected(&mut self, err: f64, finite: bool, h: f64) -> f64 {
        let shrink = if finite {
            (err.powf(Self::EXPO) / Self::SAFETY).min(1.0 / Self::FAC_MIN)
        } else {
            10.0
        };
        self.last_rejected = true;
        h / shrink
    }
}

#[cfg(test)]
mod tests {
    use super::Tableau;

    #[test]
    fn tableau_rows_sum_to_their_nodes_and_weights_to_one() {
        let rows: [&[f64]; 5] = [
            &[Tableau::A21],
            &Tableau::A3,
            &Tableau::A4,
            &Tableau::A5,
            &Tableau::A6,
        ];
        for (i, row) in rows.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert!(
                (sum - Tableau::C[i + 1]).abs() < 1e-14,
                "row {}: {sum}",
                i + 2
            );
        }
        assert!((Tableau::B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        // b - b_hat sums to zero (both are consistent), and the dense weights sum to zero too.
        assert!(Tableau::E.iter().sum::<f64>().abs() < 1e-14);
        assert!(Tableau::D.iter().sum::<f64>().abs() < 1e-12);
    }
}
