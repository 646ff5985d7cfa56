//! Gravity against the gradient of its own potential; the Earth's shape against docs/sources/model_derivations.md §3.

use ascent::earth::{self, EarthShape};
use ascent::gravity::{Gravity, GravityConstants, GravityModel};
use proptest::prelude::*;

/// Five-point central difference.
fn derivative(f: &dyn Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h)
}

#[test]
fn gravity_is_the_gradient_of_the_zonal_potential() {
    let g = Gravity::new(GravityModel::J2J4, GravityConstants::Wgs84);
    let points = [
        (200e3, 31.3),
        (50e3, -60.0),
        (1000e3, 75.0),
        (400e3, 0.0),
        (10e3, 89.5),
        (300e3, -89.5),
        (36_000e3, 12.0),
        (0.0, -45.0),
    ];
    for (alt, lat_deg) in points {
        let r = earth::EQUATORIAL_RADIUS_M + alt;
        let d = f64::to_radians(lat_deg);
        let (g_c, g_d) = g.components(r, d);
        let du_dr = derivative(&|x| g.potential(x, d), r, 1000.0);
        let du_dd = derivative(&|x| g.potential(r, x), d, 1e-4);
        let scale = g_c.hypot(g_d);
        // g_c = -dU/dr (positive toward the centre), g_delta = (1/r) dU/d(delta).
        assert!(
            (g_c + du_dr).abs() < 1e-9 * scale,
            "g_c at {alt}, {lat_deg}: {g_c} vs {}",
            -du_dr
        );
        assert!(
            (g_d - du_dd / r).abs() < 1e-9 * scale,
            "g_delta at {alt}, {lat_deg}: {g_d} vs {}",
            du_dd / r
        );
    }
}

#[test]
fn gravity_signs_and_magnitudes() {
    let g = Gravity::new(GravityModel::J2J4, GravityConstants::Wgs84);
    let (g_c, g_d) = g.components(earth::EQUATORIAL_RADIUS_M, 0.0);
    // Equatorial surface attraction (no centrifugal term): about 9.814 m/s^2.
    assert!((g_c - 9.8144).abs() < 2e-3, "{g_c}");
    // North of the equator the latitudinal component pulls toward it (negative, docs/sources/model_derivations.md §1.1).
    let (_, g_north) = g.components(earth::EQUATORIAL_RADIUS_M, 0.5);
    assert!(g_north < 0.0);
    assert!(g_d.abs() < 1e-4, "J3 only at the equator: {g_d}");
    // Spherical gravity is mu/r^2 exactly.
    let s = Gravity::new(GravityModel::Spherical, GravityConstants::Wgs84);
    let r = 7.0e6;
    assert_eq!(s.components(r, 0.3), (s.mu_m3_s2 / (r * r), 0.0));
    // Tewari's book values differ from WGS84 by about 6.3e-5 m/s^2 at 200 km, 31.25 deg (docs/sources/model_derivations.md §2.2).
    let t = Gravity::new(GravityModel::J2J4, GravityConstants::Tewari);
    let (a, _) = g.components(earth::EQUATORIAL_RADIUS_M + 200e3, 31.25_f64.to_radians());
    let (b, _) = t.components(earth::EQUATORIAL_RADIUS_M + 200e3, 31.25_f64.to_radians());
    assert!(((a - b).abs() - 6.3e-5).abs() < 0.5e-5, "{}", (a - b).abs());
}

proptest! {
    /// Even zonal terms (J2, J4) are symmetric about the equator in g_c and antisymmetric in g_delta;
    /// the odd J3 term the other way round.
    #[test]
    fn zonal_terms_have_their_parity(r in 6.4e6..4.0e7f64, d in 0.0..1.5f64) {
        let full = Gravity::new(GravityModel::J2J4, GravityConstants::Wgs84);
        let even = Gravity { j: [full.j[0], 0.0, full.j[2]], ..full };
        let odd = Gravity { j: [0.0, full.j[1], 0.0], ..full };
        let tol = 1e-14 * full.mu_m3_s2 / (r * r);
        let (ec_n, ed_n) = even.components(r, d);
        let (ec_s, ed_s) = even.components(r, -d);
        prop_assert!((ec_n - ec_s).abs() <= tol);
        prop_assert!((ed_n + ed_s).abs() <= tol);
        let mu_r2 = odd.mu_m3_s2 / (r * r);
        let (oc_n, od_n) = odd.components(r, d);
        let (oc_s, od_s) = odd.components(r, -d);
        // Subtract the monopole, which is even.
        prop_assert!(((oc_n - mu_r2) + (oc_s - mu_r2)).abs() <= tol);
        prop_assert!((od_n - od_s).abs() <= tol);
    }
}

#[test]
fn geodetic_to_geocentric_matches_the_site_table() {
    // docs/sources/model_derivations.md §3.2.
    let u = earth::geodetic_to_geocentric(
        31.251944_f64.to_radians(),
        131.081944_f64.to_radians(),
        276.0,
    );
    assert!((u.latitude_rad.to_degrees() - 31.0815).abs() < 1e-4);
    assert!((u.radius_m - 6_372_692.0).abs() < 1.0);
    let w = earth::geodetic_to_geocentric(37.8333_f64.to_radians(), -75.4833_f64.to_radians(), 0.0);
    assert!((w.latitude_rad.to_degrees() - 37.6470).abs() < 1e-4);
    assert!((w.radius_m - 6_370_134.0).abs() < 1.0);
    // h = 0: tan(delta) = (1 - e^2) tan(phi).
    for deg in [-80.0_f64, -30.0, 10.0, 45.0, 89.0] {
        let p = deg.to_radians();
        let g = earth::geodetic_to_geocentric(p, 0.0, 0.0);
        let expect = ((1.0 - earth::ECCENTRICITY_SQUARED) * p.tan()).atan();
        assert!((g.latitude_rad - expect).abs() < 1e-13);
        // The surface point's radius is the ellipsoid radius at its geocentric latitude.
        assert!((g.radius_m - EarthShape::Wgs84.radius_m(g.latitude_rad)).abs() < 1e-6);
    }
}

#[test]
fn geocentric_to_geodetic_inverts() {
    for (deg, h) in [
        (0.0_f64, 0.0),
        (31.25, 276.0),
        (-60.0, 150e3),
        (89.9, 2000e3),
        (45.0, -50.0),
    ] {
        let g = earth::geodetic_to_geocentric(deg.to_radians(), 0.0, h);
        let (lat, h2) = earth::geocentric_to_geodetic(g.radius_m, g.latitude_rad);
        assert!((lat - deg.to_radians()).abs() < 1e-12, "{deg}");
        assert!((h2 - h).abs() < 1e-6, "{deg}: {h2} vs {h}");
    }
}

#[test]
fn seed_approximation_error_is_26_9_m_at_45_deg() {
    // docs/sources/model_derivations.md §3.1: high by at most (3/8) f^2 a = 26.9 m, near 45 deg.
    let mut worst = (0.0, 0.0);
    for i in 0..=9000 {
        let d = (i as f64 * 0.01).to_radians();
        let e = EarthShape::SeedApproximation.radius_m(d) - EarthShape::Wgs84.radius_m(d);
        if e > worst.0 {
            worst = (e, d.to_degrees());
        }
    }
    assert!((worst.0 - 26.93).abs() < 0.02, "{worst:?}");
    assert!((worst.1 - 44.96).abs() < 0.1, "{worst:?}");
    // Exact at the equator and the pole.
    assert!((EarthShape::Wgs84.radius_m(0.0) - earth::EQUATORIAL_RADIUS_M).abs() < 1e-6);
    assert!(
        (EarthShape::Wgs84.radius_m(std::f64::consts::FRAC_PI_2) - earth::POLAR_RADIUS_M).abs()
            < 1e-6
    );
}

#[test]
fn radius_slope_matches_a_difference() {
    for shape in [EarthShape::Wgs84, EarthShape::SeedApproximation] {
        for d in [-1.2, -0.3, 0.0, 0.7, 1.4] {
            let num = derivative(&|x| shape.radius_m(x), d, 1e-4);
            assert!(
                (shape.radius_slope_m_per_rad(d) - num).abs() < 1e-4,
                "{shape:?} {d}"
            );
        }
    }
}
