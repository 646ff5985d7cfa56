//! Speed of the optimiser: one finite-difference gradient of the Aerobee case on 1 and 2 threads,
//! and the whole Aerobee reconstruction. Run with `cargo bench --bench optimise`.

use ascent::optimise::design::DesignProblem;
use ascent::optimise::gradient::{differences, Scheme};
use ascent::optimise::nlp::{Nlp, Scaling};
use ascent::optimise::run;
use ascent::optimise::spec::OptimiseSpec;
use criterion::{criterion_group, criterion_main, Criterion};
use serde_json::Value;
use std::hint::black_box;
use std::time::Duration;

fn aerobee() -> (Value, OptimiseSpec) {
    load("problems/aerobee150a.json")
}

fn load(file: &str) -> (Value, OptimiseSpec) {
    let text = std::fs::read_to_string(file).expect("problem file");
    let v: Value = serde_json::from_str(&text).expect("json");
    let spec: OptimiseSpec =
        serde_json::from_value(v["optimise"].clone()).expect("optimise section");
    (v, spec)
}

fn gradient(c: &mut Criterion) {
    let (v, spec) = aerobee();
    let design =
        DesignProblem::new(v, ascent::problem::Source::named("aerobee"), &spec).expect("design");
    let scaling = Scaling::of(&design);
    let x = [81.0];
    let z = scaling.to_z(&x);
    let at = design.evaluate(&x).expect("flies");
    let mut g = c.benchmark_group("gradient");
    g.measurement_time(Duration::from_secs(5));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        g.bench_function(
            format!("aerobee central difference, {threads} thread(s)"),
            |b| {
                b.iter(|| {
                    pool.install(|| {
                        differences(
                            &design,
                            &scaling,
                            black_box(&z),
                            &at,
                            &[1e-4],
                            Scheme::Central,
                        )
                    })
                })
            },
        );
    }
    g.finish();
}

/// Bench a whole `optimise` run of a problem file on 2 threads (it must converge and verify).
fn whole_run(c: &mut Criterion, file: &str, label: &str, samples: usize, seconds: u64) {
    let (v, spec) = load(file);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    let mut g = c.benchmark_group("optimise");
    g.sample_size(samples);
    g.measurement_time(Duration::from_secs(seconds));
    g.bench_function(label, |b| {
        b.iter(|| {
            let mut design =
                DesignProblem::new(v.clone(), ascent::problem::Source::named(file), &spec)
                    .expect("design");
            let out = pool.install(|| {
                run::run(
                    &mut design,
                    &spec,
                    spec.method,
                    spec.seed,
                    spec.max_evaluations,
                    None,
                )
            });
            assert!(out.success);
            out.optimum.evaluations
        })
    });
    g.finish();
}

fn reconstruction(c: &mut Criterion) {
    whole_run(
        c,
        "problems/aerobee150a.json",
        "aerobee reconstruction (auto), 2 threads",
        20,
        5,
    );
}

fn leo_cubesat(c: &mut Criterion) {
    whole_run(
        c,
        "problems/leo_cubesat.json",
        "leo_cubesat from the committed file (auto), 2 threads",
        10,
        15,
    );
}

fn delta3(c: &mut Criterion) {
    whole_run(
        c,
        "problems/delta3.json",
        "Betts' Delta III from the committed file (sqp), 2 threads",
        10,
        15,
    );
}

fn pareto_sweep(c: &mut Criterion) {
    use ascent::pareto::{self, SweepSpec};
    let (v, spec) = load("problems/leo_cubesat.json");
    // The file's own sweep: launch elevation 70 to 85 deg, 16 points.
    let sweep: SweepSpec = serde_json::from_value(v["pareto"].clone()).expect("sweep");
    let mut g = c.benchmark_group("pareto");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(100));
    g.bench_function("leo_cubesat 16-point elevation sweep, 2 threads", |b| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("pool");
        b.iter(|| {
            pool.install(|| {
                pareto::sweep(
                    &v,
                    &ascent::problem::Source::named("leo"),
                    &spec,
                    &sweep,
                    &|| {},
                    None,
                )
                .expect("sweep")
                .len()
            })
        })
    });
    g.finish();
}

/// What one optimiser evaluation costs beyond its flight: the design written into the problem,
/// typed and validated, flown, summarised and read, against the bare flight of the same problem.
fn evaluation_overhead(c: &mut Criterion) {
    let (v, spec) = load("problems/leo_cubesat.json");
    let design = DesignProblem::new(v.clone(), ascent::problem::Source::named("leo"), &spec)
        .expect("design");
    let x = design.file_values();
    let (problem, _) = design.problem_at(&x).expect("problem");
    // As the optimiser flies it: no trajectory kept, stopped at insertion (nothing read needs
    // the coast).
    let options = ascent::flight::FlyOptions {
        record: false,
        coast: false,
        ..Default::default()
    };
    let mut g = c.benchmark_group("evaluation");
    g.measurement_time(Duration::from_secs(8));
    g.bench_function("leo_cubesat flight alone", |b| {
        b.iter(|| ascent::flight::fly_with(black_box(&problem), &options).expect("flies"))
    });
    g.bench_function("leo_cubesat optimiser evaluation", |b| {
        b.iter(|| design.evaluate(black_box(&x)).expect("evaluates"))
    });
    g.finish();
}

criterion_group!(
    benches,
    gradient,
    evaluation_overhead,
    reconstruction,
    leo_cubesat,
    delta3,
    pareto_sweep
);
criterion_main!(benches);
