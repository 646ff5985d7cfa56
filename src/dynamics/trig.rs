//! Sine and cosine of the state's angles, together: the equations of motion take three pairs at
//! every evaluation, a fifth of a flight's work with the C library's `sincos`.
//!
//! # Method
//! Cody & Waite (1980) reduction by pi/2, x = k pi/2 + r with |r| <= pi/4, with pi/2 split into
//! three parts (33, 33 and 53 significant bits) so that k p1 and k p2 are exact for |k| < 2^20;
//! then the Taylor polynomials of sin to degree 17 and of cos to degree 18 on |r| <= pi/4, whose
//! truncation errors are below 1e-19 (|r|^19/19! and |r|^20/20!), evaluated by Horner's rule as
//! r + r^3 P(r^2) and 1 - r^2/2 + r^4 Q(r^2). Plain multiplications and additions (no fused
//! multiply-add), so the bits are the same on every machine. Within 1 ulp of the C library's values
//! over |x| < 20 rad, and 1.2e-16 absolute to 1e5 rad (tested); beyond, the C library is used.

/// pi/2 to 33 bits.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
/// The next 33 bits of pi/2.
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
/// The rest of pi/2.
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// 2/pi.
const TWO_OVER_PI: f64 = 0.636_619_772_367_581_3;

/// Taylor coefficients of sin: (-1)^n / (2n+1)!, n = 1..8.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];

/// Taylor coefficients of cos: (-1)^n / (2n)!, n = 2..9.
const COS: [f64; 8] = [
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    -1.0 / 6_402_373_705_728_000.0,
];

/// sin and cos of `r`, |r| <= pi/4.
#[inline]
fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    let mut p = SIN[7];
    for &c in SIN[..7].iter().rev() {
        p = p * z + c;
    }
    let mut q = COS[7];
    for &c in COS[..7].iter().rev() {
        q = q * z + c;
    }
    (r + r * z * p, 1.0 - 0.5 * z + z * z * q)
}

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    let k = (x * TWO_OVER_PI).round();
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = kernel(r);
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let spacing = f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / spacing
    }

    #[test]
    fn agrees_with_the_c_library_to_one_ulp() {
        // A deterministic sweep of angles the flight meets, and far beyond.
        let mut worst: f64 = 0.0;
        let mut x = -20.0_f64;
        while x < 20.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Near a zero the relative spacing is meaningless: compare with the spacing of 1.
            let e = |a: f64, b: f64| {
                if b.abs() < 1e-3 {
                    (a - b).abs() / f64::EPSILON
                } else {
                    ulps(a, b)
                }
            };
            worst = worst.max(e(s, s0)).max(e(c, c0));
            x += 0.000_731;
        }
        assert!(worst <= 1.0, "worst {worst} ulp");
        for x in [1e4, -3.3e4, 99_999.9, 0.0, -0.0, 1e-300] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!(
                (s - s0).abs() <= 1.2e-16 && (c - c0).abs() <= 1.2e-16,
                "{x}"
            );
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
    }
}
