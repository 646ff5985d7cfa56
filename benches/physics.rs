//! Speed of the propagator: one evaluation of the equations of motion, the Aerobee flight, one day
//! of a 400 km orbit, the Aerobee as `ascent simulate` flies it. Run with `cargo bench --bench physics`.

use ascent::dynamics::spherical::SphericalState;
use ascent::flight::{self, FlyOptions, Model};
use ascent::problem;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn load(name: &str) -> problem::Problem {
    match problem::load(Path::new(&format!("problems/{name}")), &[]) {
        Ok((p, _)) => p,
        Err(e) => panic!("{e}"),
    }
}

fn equations_of_motion(c: &mut Criterion) {
    let p = load("aerobee150a.json");
    let (model, mut cfg, _) = Model::new(&p).expect("model");
    cfg.on_rail = false;
    cfg.lowest = 1;
    cfg.ignited_at = vec![None, Some(0.0)];
    let delta = 37.6_f64.to_radians();
    let y = SphericalState::from([
        model.env.shape.radius_m(delta) + 25_000.0,
        delta,
        -1.3,
        1_200.0,
        1.2,
        1.5,
        500.0,
        30_000.0,
        0.0,
        0.0,
        0.0,
    ]);
    c.bench_function(
        "eom: spherical rhs, J2-J4, us76-hybrid, thrust and drag",
        |b| {
            b.iter(|| {
                model
                    .spherical_rhs(black_box(&cfg), black_box(20.0), black_box(&y))
                    .0
            })
        },
    );
}

fn flights(c: &mut Criterion) {
    let mut aerobee = load("aerobee150a.json");
    aerobee.integrator.rtol = 1e-8;
    // The vehicle's own flight; the spent stages' falls are measured apart.
    let quiet = FlyOptions {
        record: false,
        drops: false,
        ..Default::default()
    };
    let with_drops = FlyOptions {
        record: false,
        ..Default::default()
    };
    let mut g = c.benchmark_group("flights");
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("aerobee 150A lift-off to impact, dopri5 rtol 1e-8", |b| {
        b.iter(|| flight::fly_with(black_box(&aerobee), &quiet).expect("flies"))
    });
    g.bench_function("aerobee 150A with the booster flown to the ground", |b| {
        b.iter(|| flight::fly_with(black_box(&aerobee), &with_drops).expect("flies"))
    });
    // What `ascent simulate` (and the Python package's `ascent.simulate`) does with the file
    // as it is: the flight recorded, the bodies flown down, the study section checked.
    let file = Path::new("problems/aerobee150a.json");
    let source = problem::Source::file(file);
    let (typed, value) = problem::load_from(&source, file, &[]).expect("loads");
    let warnings = ascent::commands::plausibility_warnings(&typed);
    g.bench_function("aerobee 150A as ascent simulate flies it", |b| {
        b.iter(|| {
            ascent::commands::fly_problem(&source, black_box(&typed), &value, &[], warnings.clone())
                .expect("flies")
        })
    });
    let mut orbit = load("orbit_leo.json");
    orbit.integrator.rtol = 1e-10;
    g.sample_size(20);
    g.bench_function("one day of a 400 km orbit, dopri5 rtol 1e-10", |b| {
        b.iter(|| flight::fly_with(black_box(&orbit), &quiet).expect("flies"))
    });
    g.finish();
}

criterion_group!(benches, equations_of_motion, flights);
criterion_main!(benches);
