//! Speed of the Monte Carlo: 10,000 dispersed Aerobee flights on 1 and 2 threads (the scaling)
//! and 10,000 flights of the leo_cubesat optimum on 2. Run with `cargo bench --bench montecarlo`
//! (after `ascent optimise problems/leo_cubesat.json`, whose problem_optimised.json it flies).

use ascent::batch::Shard;
use ascent::montecarlo::MonteCarlo;
use ascent::problem::{self, Source};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn setup(file: &str, samples: usize) -> MonteCarlo {
    let source = Source::file(Path::new(file));
    let (typed, value) = problem::load_from(&source, Path::new(file), &[]).expect("loads");
    MonteCarlo::new(&value, &typed, source, Some(samples), None).expect("mc")
}

fn montecarlo(c: &mut Criterion) {
    let mut g = c.benchmark_group("montecarlo");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    let aerobee = setup("problems/aerobee150a.json", 10_000);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        g.bench_function(format!("aerobee_10000_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| black_box(aerobee.run(Shard::WHOLE, None, None))))
        });
    }
    let leo_file = "results/leo_cubesat/optimise/problem_optimised.json";
    if Path::new(leo_file).exists() {
        let leo = setup(leo_file, 10_000);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("pool");
        g.measurement_time(Duration::from_secs(90));
        g.bench_function("leo_optimum_10000_2_threads", |b| {
            b.iter(|| pool.install(|| black_box(leo.run(Shard::WHOLE, None, None))))
        });
    }
    g.finish();
}

criterion_group!(benches, montecarlo);
criterion_main!(benches);
