//! Statistics of a Monte Carlo: moments and percentiles of each output, probabilities with
//! Wilson score intervals, and impact footprints as ellipses of the sample covariance.
//!
//! # Ellipses
//! In two dimensions the k-sigma ellipse of a normal distribution contains 1 - exp(-k^2/2) of
//! it, so the ellipse meant to contain a share p has k = sqrt(-2 ln(1 - p)): 1.177, 2.146 and
//! 3.035 for 50, 90 and 99 % (not the one-dimensional 1, 2, 3 sigma, which contain 39, 86 and
//! 99 %). Each ellipse reports the share of the samples it actually contains.

use crate::earth;
use serde::Serialize;

/// z of the two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The shares the footprint ellipses are meant to contain.
pub const ELLIPSE_SHARES: [f64; 3] = [0.5, 0.9, 0.99];

/// Moments and percentiles of one output over the samples that have it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Moments {
    /// Samples with a value.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (n - 1).
    pub standard_deviation: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Percentiles 1, 5, 50, 95 and 99 (linear between order statistics).
    pub p1: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// The `q`-th percentile (0-100) of sorted values, linear between order statistics (type 7).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * q / 100.0;
    let (lo, f) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + f * (sorted[hi] - sorted[lo])
}

/// The Harrell-Davis estimate of the `q`-th percentile (0-100) of sorted values: a weighted
/// mean of every order statistic, the weights those of a beta distribution (a = p (n + 1),
/// b = (1 - p)(n + 1)) over the intervals ((i - 1)/n, i/n]. Under common random numbers it is
/// far smoother in the design than the two-point interpolation of [`percentile`] (whose slope
/// jumps whenever two samples cross), which is what finite differences need.
pub fn harrell_davis(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let p = (q / 100.0).clamp(0.0, 1.0);
    let (a, b) = (p * (n + 1) as f64, (1.0 - p) * (n + 1) as f64);
    let cdf = |x: f64| statrs::function::beta::beta_reg(a, b, x.clamp(0.0, 1.0));
    let mut previous = 0.0;
    let mut sum = 0.0;
    for (i, &x) in sorted.iter().enumerate() {
        let c = cdf((i + 1) as f64 / n as f64);
        sum += (c - previous) * x;
        previous = c;
    }
    sum
}

/// The share of a distribution above `threshold`, as the Harrell-Davis quantile sees it: 1 - a
/// where the estimate of the a-quantile equals `threshold` (the estimate rises with a, so this
/// is one root, found by bisection to 1e-13). It is the inverse of [`harrell_davis`], smooth in
/// the values under common random numbers where the count of values above `threshold` is a step
/// function; the chance constraint `harrell_davis(m, 100 (1 - p)) >= 0` holds exactly where
/// `harrell_davis_share(m, 0) >= p`. Searched over a in [1e-9, 1 - 1e-9]: 1 - 1e-9 when even the
/// lowest quantile is above `threshold`, 1e-9 when even the highest is below; NaN for no values.
pub fn harrell_davis_share(sorted: &[f64], threshold: f64) -> f64 {
    const EDGE: f64 = 1e-9;
    if sorted.is_empty() {
        return f64::NAN;
    }
    let q = |a: f64| harrell_davis(sorted, 100.0 * a) - threshold;
    let (mut lo, mut hi) = (EDGE, 1.0 - EDGE);
    if q(lo) >= 0.0 {
        return 1.0 - lo;
    }
    if q(hi) < 0.0 {
        return 1.0 - hi;
    }
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if q(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    1.0 - 0.5 * (lo + hi)
}

/// The moments of the finite values; `None` if there are none.
pub fn moments(values: &[f64]) -> Option<Moments> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    Some(Moments {
        count: n,
        mean,
        standard_deviation: var.sqrt(),
        min: v[0],
        max: v[n - 1],
        p1: percentile(&v, 1.0),
        p5: percentile(&v, 5.0),
        p50: percentile(&v, 50.0),
        p95: percentile(&v, 95.0),
        p99: percentile(&v, 99.0),
    })
}

/// A probability estimated from `successes` of `n`, with its 95 % Wilson score interval.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct Probability {
    /// Successes.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
    /// successes / trials.
    pub estimate: f64,
    /// Lower end of the 95 % Wilson interval.
    pub wilson_low_95: f64,
    /// Upper end.
    pub wilson_high_95: f64,
}

/// The estimate and 95 % Wilson interval of `successes` in `n` trials.
pub fn probability(successes: usize, n: usize) -> Probability {
    let (lo, hi) = wilson(successes, n, Z95);
    Probability {
        successes,
        trials: n,
        estimate: if n > 0 {
            successes as f64 / n as f64
        } else {
            f64::NAN
        },
        wilson_low_95: lo,
        wilson_high_95: hi,
    }
}

/// The Wilson score interval of `k` successes in `n` at normal quantile `z`.
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (nf, p) = (n as f64, k as f64 / n as f64);
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * nf)) / (1.0 + z2 / nf);
    let half = z / (1.0 + z2 / nf) * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// One ellipse of a footprint.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Ellipse {
    /// The share it is meant to contain (0.5, 0.9, 0.99).
    pub share: f64,
    /// Its size in standard deviations, sqrt(-2 ln(1 - share)).
    pub k: f64,
    /// Semi-major axis, m.
    pub semi_major_m: f64,
    /// Semi-minor axis, m.
    pub semi_minor_m: f64,
    /// Azimuth of the major axis, deg clockwise from north (0-180).
    pub major_axis_azimuth_deg: f64,
    /// The share of the samples inside it.
    pub contains: f64,
}

/// Where one body's impacts fall.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Footprint {
    /// The body.
    pub body: String,
    /// Impacts in it.
    pub impacts: usize,
    /// Mean impact point: geodetic latitude, deg.
    pub mean_geodetic_latitude_deg: f64,
    /// Mean impact point: longitude, deg.
    pub mean_longitude_deg: f64,
    /// Standard deviation east of the mean, m.
    pub sigma_east_m: f64,
    /// Standard deviation north of the mean, m.
    pub sigma_north_m: f64,
    /// Correlation of east and north.
    pub correlation: f64,
    /// The 50, 90 and 99 % ellipses.
    pub ellipses: Vec<Ellipse>,
}

/// Offsets (east, north) in m of geodetic points from (`lat0`, `lon0`) deg, in the local
/// tangent plane of the WGS84 ellipsoid there.
pub fn east_north(points: &[(f64, f64)], lat0: f64, lon0: f64) -> Vec<(f64, f64)> {
    let ecef = |lat: f64, lon: f64| {
        let (sp, cp) = lat.to_radians().sin_cos();
        let (sl, cl) = lon.to_radians().sin_cos();
        let n = earth::EQUATORIAL_RADIUS_M / (1.0 - earth::ECCENTRICITY_SQUARED * sp * sp).sqrt();
        [
            n * cp * cl,
            n * cp * sl,
            n * (1.0 - earth::ECCENTRICITY_SQUARED) * sp,
        ]
    };
    let o = ecef(lat0, lon0);
    let (sp, cp) = lat0.to_radians().sin_cos();
    let (sl, cl) = lon0.to_radians().sin_cos();
    points
        .iter()
        .map(|&(lat, lon)| {
            let p = ecef(lat, lon);
            let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
            (
                -sl * d[0] + cl * d[1],
                -sp * cl * d[0] - sp * sl * d[1] + cp * d[2],
            )
        })
        .collect()
}

/// The point (geodetic latitude, longitude, deg) at (`east`, `north`) m from (`lat0`, `lon0`):
/// the inverse of [`east_north`] to well under a metre over a few hundred kilometres (two
/// Newton corrections of the local radii).
pub fn from_east_north(east: f64, north: f64, lat0: f64, lon0: f64) -> (f64, f64) {
    let (sp, _) = lat0.to_radians().sin_cos();
    let w = (1.0 - earth::ECCENTRICITY_SQUARED * sp * sp).sqrt();
    let m = earth::EQUATORIAL_RADIUS_M * (1.0 - earth::ECCENTRICITY_SQUARED) / (w * w * w);
    let n = earth::EQUATORIAL_RADIUS_M / w;
    let mut p = (
        lat0 + (north / m).to_degrees(),
        lon0 + (east / (n * lat0.to_radians().cos())).to_degrees(),
    );
    for _ in 0..2 {
        let (e, nn) = east_north(&[p], lat0, lon0)[0];
        p.0 += ((north - nn) / m).to_degrees();
        p.1 += ((east - e) / (n * p.0.to_radians().cos())).to_degrees();
    }
    p
}

/// The footprint of `body` from its impact points (geodetic latitude, longitude, deg); `None`
/// with fewer than 3.
pub fn footprint(body: &str, points: &[(f64, f64)]) -> Option<Footprint> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    // Longitudes unwrapped about the first, so a footprint across the antimeridian stays whole.
    let lon_ref = points[0].1;
    let unwrap = |lon: f64| lon_ref + (lon - lon_ref + 540.0).rem_euclid(360.0) - 180.0;
    let lat0 = points.iter().map(|p| p.0).sum::<f64>() / n as f64;
    let lon0 = points.iter().map(|p| unwrap(p.1)).sum::<f64>() / n as f64;
    let en = east_north(points, lat0, lon0);
    let (me, mn) = (
        en.iter().map(|p| p.0).sum::<f64>() / n as f64,
        en.iter().map(|p| p.1).sum::<f64>() / n as f64,
    );
    let nf = (n - 1) as f64;
    let see = en.iter().map(|p| (p.0 - me).powi(2)).sum::<f64>() / nf;
    let snn = en.iter().map(|p| (p.1 - mn).powi(2)).sum::<f64>() / nf;
    let sen = en.iter().map(|p| (p.0 - me) * (p.1 - mn)).sum::<f64>() / nf;
    // Eigen-decomposition of the 2x2 covariance.
    let tr = see + snn;
    let det = see * snn - sen * sen;
    let disc = ((tr * tr / 4.0) - det).max(0.0).sqrt();
    let (l1, l2) = (tr / 2.0 + disc, (tr / 2.0 - disc).max(0.0));
    // Major-axis direction (east, north) and its azimuth from north.
    let (ve, vn) = if sen.abs() > 1e-12 * tr.max(1e-300) {
        (l1 - snn, sen)
    } else if see >= snn {
        (1.0, 0.0)
    } else {
        (0.0, 1.0)
    };
    let azimuth = ve.atan2(vn).to_degrees().rem_euclid(180.0);
    // Mahalanobis distances for the contained shares.
    let d2: Vec<f64> = if det > 0.0 {
        en.iter()
            .map(|p| {
                let (x, y) = (p.0 - me, p.1 - mn);
                (snn * x * x - 2.0 * sen * x * y + see * y * y) / det
            })
            .collect()
    } else {
        vec![f64::INFINITY; n]
    };
    let ellipses = ELLIPSE_SHARES
        .iter()
        .map(|&share| {
            let k = (-2.0 * (1.0 - share).ln()).sqrt();
            Ellipse {
                share,
                k,
                semi_major_m: k * l1.sqrt(),
                semi_minor_m: k * l2.sqrt(),
                major_axis_azimuth_deg: azimuth,
                contains: d2.iter().filter(|&&d| d <= k * k).count() as f64 / n as f64,
            }
        })
        .collect();
    let (mean_lat, mean_lon) = from_east_north(me, mn, lat0, lon0);
    Some(Footprint {
        body: body.to_string(),
        impacts: n,
        mean_geodetic_latitude_deg: mean_lat,
        mean_longitude_deg: earth::wrap_longitude_deg(mean_lon),
        sigma_east_m: see.sqrt(),
        sigma_north_m: snn.sqrt(),
        correlation: if see > 0.0 && snn > 0.0 {
            sen / (see * snn).sqrt()
        } else {
            0.0
        },
        ellipses,
    })
}

/// The outline of an ellipse of `f` as geodetic (latitude, longitude) points, `vertices` of them
/// (closed: the first repeated).
pub fn outline(f: &Footprint, e: &Ellipse, vertices: usize) -> Vec<(f64, f64)> {
    let az = e.major_axis_azimuth_deg.to_radians();
    let (sa, ca) = az.sin_cos();
    (0..=vertices)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / vertices as f64;
            let (a, b) = (e.semi_major_m * t.cos(), e.semi_minor_m * t.sin());
            // Major axis along (sin az, cos az) in (east, north); minor perpendicular.
            let east = a * sa + b * ca;
            let north = a * ca - b * sa;
            let (lat, lon) = from_east_north(
                east,
                north,
                f.mean_geodetic_latitude_deg,
                f.mean_longitude_deg,
            );
            (lat, earth::wrap_longitude_deg(lon))
        })
        .collect()
}

/// How much of an output's variance each dispersed input explains, to first order: the
/// standardised regression coefficients of a linear least-squares fit of the output on the
/// inputs (Saltelli et al. 2008, "Global Sensitivity Analysis: The Primer", §1.2.6). For
/// independent inputs the squared coefficients share out the fit's R^2; 1 - R^2 is what no
/// linear term explains (interactions, nonlinearity, an angle's wrap-around).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakdown {
    /// Samples fitted (those with the output and every input finite).
    pub samples: usize,
    /// R^2 of the linear fit.
    pub r2_linear: f64,
    /// Per input (in the order given): (standardised coefficient, its square: the share of
    /// variance, Pearson correlation); zeros for an input that does not vary.
    pub inputs: Vec<(f64, f64, f64)>,
    /// Per input, its first-order (main-effect) share Var(E[y | x_i]) / Var(y), any shape:
    /// the correlation ratio over equal-count bins of the input, less its bias under no effect,
    /// (B - 1) / (n - 1) for B bins (a wind direction's effect is a sine, which no linear term
    /// holds); what the main effects leave, 1 - their sum, is interactions.
    pub first_order: Vec<f64>,
}

/// The breakdown of output `y` over `inputs` (one row per sample); `None` with fewer samples
/// than inputs + 2 or an output that does not vary.
pub fn variance_breakdown(inputs: &[Vec<f64>], y: &[f64]) -> Option<Breakdown> {
    let k = inputs.first().map_or(0, Vec::len);
    let rows: Vec<usize> = (0..y.len().min(inputs.len()))
        .filter(|&i| y[i].is_finite() && inputs[i].iter().all(|x| x.is_finite()))
        .collect();
    let n = rows.len();
    if n < k + 2 {
        return None;
    }
    let mean = |f: &dyn Fn(usize) -> f64| rows.iter().map(|&i| f(i)).sum::<f64>() / n as f64;
    let (my, sy) = {
        let m = mean(&|i| y[i]);
        (m, mean(&|i| (y[i] - m).powi(2)).sqrt())
    };
    if sy.is_nan() || sy <= 0.0 {
        return None;
    }
    // Standardised inputs that vary.
    let stats: Vec<(f64, f64)> = (0..k)
        .map(|j| {
            let m = mean(&|i| inputs[i][j]);
            (m, mean(&|i| (inputs[i][j] - m).powi(2)).sqrt())
        })
        .collect();
    let varying: Vec<usize> = (0..k).filter(|&j| stats[j].1 > 0.0).collect();
    let x = nalgebra::DMatrix::from_fn(n, varying.len(), |r, c| {
        let j = varying[c];
        (inputs[rows[r]][j] - stats[j].0) / stats[j].1
    });
    let z = nalgebra::DVector::from_fn(n, |r, _| (y[rows[r]] - my) / sy);
    let beta = x.clone().svd(true, true).solve(&z, 1e-12).ok()?;
    let residual = &z - &x * &beta;
    let r2 = 1.0 - residual.norm_squared() / z.norm_squared();
    let mut out = vec![(0.0, 0.0, 0.0); k];
    for (c, &j) in varying.iter().enumerate() {
        let r = x.column(c).dot(&z) / n as f64;
        out[j] = (beta[c], beta[c] * beta[c], r);
    }
    let first_order = (0..k)
        .map(|j| {
            if stats[j].1 > 0.0 {
                main_effect(&rows, &|i| inputs[i][j], &|i| (y[i] - my) / sy)
            } else {
                0.0
            }
        })
        .collect();
    Some(Breakdown {
        samples: n,
        r2_linear: r2,
        inputs: out,
        first_order,
    })
}

/// The bias-corrected correlation ratio of standardised `z` on `x` over `rows` (see
/// [`Breakdown::first_order`]): sqrt(n) equal-count bins (5 to 50), ties kept together.
fn main_effect(rows: &[usize], x: &dyn Fn(usize) -> f64, z: &dyn Fn(usize) -> f64) -> f64 {
    let n = rows.len();
    let mut order: Vec<usize> = rows.to_vec();
    order.sort_by(|&a, &b| x(a).total_cmp(&x(b)).then(a.cmp(&b)));
    let bins = ((n as f64).sqrt().round() as usize).clamp(5, 50).min(n);
    let (mut between, mut used, mut start) = (0.0, 0usize, 0usize);
    for b in 0..bins {
        let mut end = ((b + 1) * n / bins).max(start + 1).min(n);
        // Equal inputs share a bin.
        while end < n && x(order[end]) == x(order[end - 1]) {
            end += 1;
        }
        if start >= end {
            continue;
        }
        let m: f64 = order[start..end].iter().map(|&i| z(i)).sum::<f64>() / (end - start) as f64;
        between += (end - start) as f64 * m * m;
        used += 1;
        start = end;
        if start >= n {
            break;
        }
    }
    // z has mean 0 and variance 1 over the rows.
    let eta2 = between / n as f64;
    let bias = (used.max(1) - 1) as f64 / (n - 1).max(1) as f64;
    ((eta2 - bias) / (1.0 - bias)).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_its_closed_form_at_known_points() {
        // 0 of 10: (0, z^2/(n+z^2)) = (0, 0.2775); 5 of 10: 0.5 -+ 0.2634 (Wilson 1927).
        let (lo, hi) = wilson(0, 10, Z95);
        assert!(lo == 0.0 && (hi - 0.277_532).abs() < 1e-5, "{hi}");
        let (lo, hi) = wilson(5, 10, Z95);
        assert!((lo - 0.236_593).abs() < 1e-5 && (hi - 0.763_407).abs() < 1e-5);
    }

    /// n evenly spaced quantiles of the standard normal, i / (n + 1) for i = 1..n.
    fn normal_quantiles(n: usize) -> Vec<f64> {
        (1..=n)
            .map(|i| {
                let u = i as f64 / (n + 1) as f64;
                statrs::function::erf::erf_inv(2.0 * u - 1.0) * std::f64::consts::SQRT_2
            })
            .collect()
    }

    #[test]
    fn harrell_davis_is_the_median_of_a_symmetric_sample_and_near_a_normal_quantile() {
        let v: Vec<f64> = (1..=9).map(f64::from).collect();
        assert!((harrell_davis(&v, 50.0) - 5.0).abs() < 1e-12);
        // 2,001 evenly spaced normal quantiles: the 5th percentile is -1.645.
        let z = normal_quantiles(2001);
        assert!(
            (harrell_davis(&z, 5.0) + 1.644_854).abs() < 5e-3,
            "{}",
            harrell_davis(&z, 5.0)
        );
    }

    #[test]
    fn harrell_davis_share_inverts_the_quantile_and_matches_the_normal_tail() {
        // 2,001 evenly spaced normal quantiles: the share above 1.281552 (the 90th percentile
        // of the standard normal, Abramowitz & Stegun 26.2) is 0.1, above 0 one half.
        let z = normal_quantiles(2001);
        let tail = harrell_davis_share(&z, 1.281_552);
        assert!((tail - 0.1).abs() < 5e-4, "{tail}");
        assert!((harrell_davis_share(&z, 0.0) - 0.5).abs() < 1e-9);
        // The inverse of the quantile, to the bisection's tolerance.
        let v: Vec<f64> = [-3.0, -1.0, -0.5, 0.2, 0.4, 1.0, 2.5].to_vec();
        let share = harrell_davis_share(&v, 0.1);
        let back = harrell_davis(&v, 100.0 * (1.0 - share));
        assert!((back - 0.1).abs() < 1e-11, "{back}");
        // Every value above or below: the ends of the search.
        assert!(harrell_davis_share(&v, -10.0) > 1.0 - 2e-9);
        assert!(harrell_davis_share(&v, 10.0) < 2e-9);
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let v: Vec<f64> = (1..=5).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 3.0);
        assert_eq!(percentile(&v, 25.0), 2.0);
        assert!((percentile(&v, 95.0) - 4.8).abs() < 1e-12);
    }

    #[test]
    fn east_north_inverts_and_is_metric() {
        let (lat0, lon0) = (31.25, 131.08);
        for (e, n) in [(10_000.0, -5_000.0), (-150_000.0, 80_000.0)] {
            let (lat, lon) = from_east_north(e, n, lat0, lon0);
            let back = east_north(&[(lat, lon)], lat0, lon0)[0];
            assert!(
                (back.0 - e).abs() < 0.5 && (back.1 - n).abs() < 0.5,
                "{back:?}"
            );
        }
        // One arc-minute of latitude is about 1,852 m.
        let d = east_north(&[(lat0 + 1.0 / 60.0, lon0)], lat0, lon0)[0];
        assert!((d.1 - 1_848.0).abs() < 5.0 && d.0.abs() < 1e-6, "{d:?}");
    }

    #[test]
    fn variance_breakdown_of_an_exact_linear_output() {
        // Orthogonal, zero-mean inputs of equal spread: y = 3 x1 + x2 has standardised
        // coefficients 3 / sqrt(10) and 1 / sqrt(10), shares 0.9 and 0.1, R^2 = 1; a constant
        // input gets zeros.
        let x1 = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
        let x2 = [1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, -1.0];
        let inputs: Vec<Vec<f64>> = (0..8).map(|i| vec![x1[i], x2[i], 5.0]).collect();
        let y: Vec<f64> = (0..8).map(|i| 3.0 * x1[i] + x2[i] + 7.0).collect();
        let b = variance_breakdown(&inputs, &y).expect("a breakdown");
        assert!((b.r2_linear - 1.0).abs() < 1e-14, "{}", b.r2_linear);
        assert!((b.inputs[0].0 - 3.0 / 10f64.sqrt()).abs() < 1e-14);
        assert!((b.inputs[1].1 - 0.1).abs() < 1e-14);
        assert!((b.inputs[0].2 - 3.0 / 10f64.sqrt()).abs() < 1e-14);
        assert_eq!(b.inputs[2], (0.0, 0.0, 0.0));
    }

    #[test]
    fn a_sine_effect_is_a_main_effect_that_no_linear_term_holds() {
        // y = sin(theta) over theta uniform on a full turn, another input unused: the linear
        // fit on theta explains 6 / pi^2 = 0.608 of the variance (a sine's correlation with
        // its angle over a period); the main effect all of it (to the bins' resolution,
        // 1 - sinc(pi / B)^2 for B bins: 0.0016 at 40); the unused input none.
        let n = 1600;
        let inputs: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let th = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
                vec![th, ((i * 7919) % n) as f64]
            })
            .collect();
        let y: Vec<f64> = inputs.iter().map(|x| x[0].sin()).collect();
        let b = variance_breakdown(&inputs, &y).expect("a breakdown");
        let lin = 6.0 / (std::f64::consts::PI * std::f64::consts::PI);
        assert!((b.inputs[0].1 - lin).abs() < 2e-3, "{}", b.inputs[0].1);
        assert!(
            b.first_order[0] > 0.997 && b.first_order[0] <= 1.0,
            "{}",
            b.first_order[0]
        );
        assert!(b.first_order[1] < 0.01, "{}", b.first_order[1]);
    }
}
