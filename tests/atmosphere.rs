//! Atmosphere models against published tables and the paper's regression values.

use ascent::atmosphere::{Atmosphere, TewariAtmosphere, Us76Hybrid};
use proptest::prelude::*;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I, geometric altitude:
/// (altitude m, kinetic temperature K, pressure Pa, density kg/m^3).
const US76_TABLE: [(f64, f64, f64, f64); 14] = [
    (0.0, 288.150, 1.01325e5, 1.2250),
    (1_000.0, 281.651, 8.98763e4, 1.11166),
    (2_000.0, 275.154, 7.95014e4, 1.00655),
    (5_000.0, 255.676, 5.40482e4, 7.36429e-1),
    (10_000.0, 223.252, 2.64999e4, 4.13510e-1),
    (15_000.0, 216.650, 1.21111e4, 1.94755e-1),
    (20_000.0, 216.650, 5.52929e3, 8.89097e-2),
    (25_000.0, 221.552, 2.54921e3, 4.00837e-2),
    (30_000.0, 226.509, 1.19703e3, 1.84101e-2),
    (40_000.0, 250.350, 2.87143e2, 3.99566e-3),
    (50_000.0, 270.650, 7.97790e1, 1.02687e-3),
    (60_000.0, 247.021, 2.19586e1, 3.09676e-4),
    (70_000.0, 219.585, 5.22092, 8.28283e-5),
    (86_000.0, 186.870, 3.73384e-1, 6.95788e-6),
];

#[test]
fn us76_matches_the_published_table_to_1e_4() {
    let a = Us76Hybrid::new();
    for &(h, t, p, rho) in &US76_TABLE {
        let s = a.at(h);
        assert!(
            rel(s.temperature_k, t) < 1e-4,
            "T at {h} m: {} vs {t}",
            s.temperature_k
        );
        assert!(
            rel(s.pressure_pa, p) < 1e-4,
            "P at {h} m: {} vs {p}",
            s.pressure_pa
        );
        assert!(
            rel(s.density_kg_m3, rho) < 1e-4,
            "rho at {h} m: {} vs {rho}",
            s.density_kg_m3
        );
    }
}

#[test]
fn us76_speed_of_sound_at_sea_level() {
    // US 1976 Table I: 340.294 m/s at 0 m, 295.069 m/s at 11 km geopotential plateau (20 km).
    let a = Us76Hybrid::new();
    assert!((a.at(0.0).speed_of_sound_m_s - 340.294).abs() < 2e-3);
    assert!((a.at(20_000.0).speed_of_sound_m_s - 295.069).abs() < 2e-3);
    // Sutherland viscosity at sea level: 1.7894e-5 Pa s.
    assert!(rel(a.at(0.0).viscosity_pa_s, 1.7894e-5) < 1e-4);
}

#[test]
fn hybrid_is_continuous_at_86_km_and_matches_the_1962_shape_above() {
    let a = Us76Hybrid::new();
    let below = a.at(86_000.0 - 1e-6);
    let above = a.at(86_000.0 + 1e-6);
    assert!(rel(below.pressure_pa, above.pressure_pa) < 1e-9);
    assert!(rel(below.density_kg_m3, above.density_kg_m3) < 1e-9);
    assert!((below.temperature_k - above.temperature_k).abs() < 1e-6);
    // Above 86 km the 1976-based hybrid sits below Tewari's (which is 16.6 % dense at 86 km,
    // docs/sources/model_derivations.md §4.4) by about that offset, inherited upward: check the ratio stays 1.1-1.4 to 150 km.
    let t = TewariAtmosphere::new();
    for h in [100e3, 120e3, 150e3] {
        let ratio = t.at(h).density_kg_m3 / a.at(h).density_kg_m3;
        assert!((1.05..1.4).contains(&ratio), "ratio {ratio} at {h}");
    }
}

#[test]
fn tewari_base_values_match_the_regression_table() {
    // docs/sources/model_derivations.md §4.3: base pressure and density of every layer, to the 6 figures given.
    let expected: [(f64, f64); 22] = [
        (1.01325e+05, 1.22523e+00),
        (2.26887e+04, 3.64896e-01),
        (5.48773e+03, 8.82576e-02),
        (8.83965e+02, 1.34704e-02),
        (1.15911e+02, 1.49223e-03),
        (6.99598e+01, 9.00655e-04),
        (4.36000e+00, 7.07739e-05),
        (4.35285e-01, 8.11290e-06),
        (4.19685e-02, 6.94193e-07),
        (1.02714e-02, 1.37306e-07),
        (3.52461e-03, 3.40521e-08),
        (7.08694e-04, 2.57047e-09),
        (5.17539e-04, 1.62369e-09),
        (3.91351e-04, 1.12633e-09),
        (2.36417e-04, 6.09894e-10),
        (9.79032e-05, 2.19989e-10),
        (2.66678e-05, 5.07575e-11),
        (5.78370e-06, 9.32694e-12),
        (1.60336e-06, 2.30790e-12),
        (5.18399e-07, 6.97226e-13),
        (1.87508e-07, 2.41978e-13),
        (1.42206e-11, 1.83515e-17),
    ];
    let t = TewariAtmosphere::new();
    for (i, &(p, rho)) in expected.iter().enumerate() {
        let (pi, ri) = t.base_values(i).expect("layer exists");
        assert!(rel(pi, p) < 1e-5, "layer {i} pressure {pi} vs {p}");
        assert!(rel(ri, rho) < 1e-5, "layer {i} density {ri} vs {rho}");
    }
}

#[test]
fn tewari_in_layer_values_join_the_base_values() {
    // The isothermal in-layer formula with Z_i reduces to the base propagation at the top.
    let t = TewariAtmosphere::new();
    let (p2, _) = t.base_values(2).expect("layer 2");
    let just_below = t.at(20_063.1 - 1e-6).pressure_pa;
    assert!(rel(just_below, p2) < 1e-8);
}

#[test]
fn out_of_range_behaviour() {
    for a in [
        &Us76Hybrid::new() as &dyn Atmosphere,
        &TewariAtmosphere::new(),
    ] {
        let top = a.at(2_500_000.0);
        assert_eq!(top.density_kg_m3, 0.0);
        assert_eq!(top.pressure_pa, 0.0);
        assert!(top.speed_of_sound_m_s > 0.0);
        let deep = a.at(-50_000.0);
        let floor = a.at(-5_000.0);
        assert_eq!(deep, floor);
        assert!(a.at(-1_000.0).density_kg_m3 > a.at(0.0).density_kg_m3);
    }
}

/// Where the paper's 21-layer routine steps its pressure and density up (its layers' base values
/// are rounded table entries, not continued from the layer below): the routine is reproduced as
/// published, so these are kept, and found exactly here by a 10 m scan.
const TEWARI_STEPS_M: [f64; 6] = [11_019.0, 32_162.0, 47_350.0, 71_802.0, 86_000.0, 700_000.0];

/// Whether [lo, hi] holds one of the routine's steps (each given to within 10 m).
fn straddles_a_step(lo: f64, hi: f64) -> bool {
    TEWARI_STEPS_M
        .iter()
        .any(|s| lo <= s + 10.0 && hi >= s - 10.0)
}

#[test]
fn the_paper_routine_steps_up_only_at_its_six_rounded_layer_bases() {
    let a = TewariAtmosphere::new();
    let mut steps = Vec::new();
    let mut prev = a.at(-4_900.0);
    let mut h = -4_900.0;
    while h < 2_000_000.0 {
        let next = h + 10.0;
        let s = a.at(next);
        if s.density_kg_m3 >= prev.density_kg_m3 || s.pressure_pa >= prev.pressure_pa {
            steps.push(next);
        }
        prev = s;
        h = next;
    }
    assert_eq!(steps.len(), TEWARI_STEPS_M.len(), "{steps:?}");
    for (found, known) in steps.iter().zip(TEWARI_STEPS_M) {
        assert!((found - known).abs() <= 10.0, "{steps:?}");
    }
}

proptest! {
    #[test]
    fn density_and_pressure_fall_with_altitude(h in -4_900.0..1_999_000.0f64, dh in 1.0..5_000.0f64) {
        let top = (h + dh).min(2_000_000.0);
        let (us76, tewari) = (Us76Hybrid::new(), TewariAtmosphere::new());
        let models: Vec<&dyn Atmosphere> = if straddles_a_step(h, top) {
            vec![&us76]
        } else {
            vec![&us76, &tewari]
        };
        for a in models {
            let lo = a.at(h);
            let hi = a.at(top);
            prop_assert!(hi.density_kg_m3 < lo.density_kg_m3);
            prop_assert!(hi.pressure_pa < lo.pressure_pa);
            prop_assert!(lo.temperature_k > 150.0 && lo.temperature_k < 3000.0);
        }
    }
}

fn locked_layers_stay_near<A: Atmosphere>(m: &A) {
    let locked = m.layer(80_000.0);
    for h in [150_000.0, 300_000.0, 1_500_000.0] {
        let (a, b) = (m.air(h, Some(locked)), m.air(h, None));
        assert_eq!(a.speed_of_sound_m_s, b.speed_of_sound_m_s, "{h} m");
        assert_eq!(a.density_kg_m3, b.density_kg_m3, "{h} m");
        assert_eq!(m.at_layer(h, locked), m.at(h), "{h} m");
    }
    // Just past the corner the locked layer's own formulas go on: close to the next layer's.
    let h = 87_500.0;
    assert_eq!(m.layer(h), locked + 1);
    let (a, b) = (m.air(h, Some(locked)), m.air(h, None));
    assert!(a.speed_of_sound_m_s != b.speed_of_sound_m_s);
    // (1.5 % apart at 87.5 km in the hybrid model, whose 1962 layers above 86 km scale the
    // molecular weight.)
    assert!(rel(a.speed_of_sound_m_s, b.speed_of_sound_m_s) < 0.02);
}

#[test]
fn a_layer_locked_far_from_its_altitude_gives_that_altitude_s_air() {
    // A phase locks the layer of its start; where a corner's event was stepped over (an orbit
    // grazing 84 km steps over the 86 km corner twice), the 71-86 km layer's -2 K/km continued
    // to 300 km went to 1 K (clamped): Mach 391 in orbit. Beyond a neighbour layer the air is
    // the altitude's own; inside the neighbours the locked formulas go on (smooth across a
    // corner).
    locked_layers_stay_near(&Us76Hybrid::new());
    locked_layers_stay_near(&TewariAtmosphere::new());
}
