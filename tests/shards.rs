//! Sharded batch runs: any split gives the whole run's bytes once merged; merge refuses what does
//! not belong together and names what is missing; a re-run shard replaces its file.

mod common;
use common::*;
use std::path::Path;

const SAMPLES: &str = "120";

fn whole(out: &Path) {
    ascent_expecting(
        &[
            "montecarlo",
            "problems/aerobee150a.json",
            "--samples",
            SAMPLES,
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
}

fn shard(k: usize, n: usize, dir: &Path, extra: &[&str]) -> std::process::Output {
    let spec = format!("{k}/{n}");
    let mut args = vec![
        "montecarlo",
        "problems/aerobee150a.json",
        "--samples",
        SAMPLES,
        "--shard",
        &spec,
        "--out",
        dir.to_str().expect("p"),
    ];
    args.extend(extra);
    ascent_expecting(&args, 0)
}

fn merge(dir: &Path, out: &Path, code: i32) -> String {
    let o = ascent_expecting(
        &[
            "merge",
            dir.to_str().expect("p"),
            "--out",
            out.to_str().expect("p"),
        ],
        code,
    );
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn merged_shards_are_the_whole_run_byte_for_byte() {
    let tmp = tempfile::tempdir().expect("tmp");
    let w = tmp.path().join("whole");
    whole(&w);
    for n in [1, 4, 7] {
        let shards = tmp.path().join(format!("shards{n}"));
        for k in 0..n {
            // Thread counts differ between shards too.
            shard(
                k,
                n,
                &shards,
                &["--threads", if k % 2 == 0 { "1" } else { "2" }],
            );
        }
        let m = tmp.path().join(format!("merged{n}"));
        merge(&shards, &m, 0);
        for f in [
            "samples.csv",
            "statistics.json",
            "footprint.kml",
            "impacts.svg",
            "impacts.png",
            "distributions.svg",
            "report.html",
        ] {
            assert_eq!(
                std::fs::read(w.join(f)).expect("whole"),
                std::fs::read(m.join(f)).expect("merged"),
                "{f} with {n} shards"
            );
        }
    }
}

#[test]
fn merge_names_missing_shards_and_refuses_mixed_runs() {
    let tmp = tempfile::tempdir().expect("tmp");
    let shards = tmp.path().join("s");
    for k in [0, 2] {
        shard(k, 4, &shards, &[]);
    }
    let err = merge(&shards, &tmp.path().join("m"), 2);
    assert!(err.contains("2 of 4 shards missing: 1/4, 3/4"), "{err}");
    assert!(!tmp.path().join("m").exists());
    // A shard of another seed in the same folder.
    let spec = "1/4";
    ascent_expecting(
        &[
            "montecarlo",
            "problems/aerobee150a.json",
            "--samples",
            SAMPLES,
            "--seed",
            "9",
            "--shard",
            spec,
            "--out",
            shards.to_str().expect("p"),
        ],
        0,
    );
    let err = merge(&shards, &tmp.path().join("m"), 2);
    assert!(err.contains("another run"), "{err}");
    // Re-running the shard with the right seed replaces its file; then only 3/4 is missing.
    shard(1, 4, &shards, &[]);
    let err = merge(&shards, &tmp.path().join("m"), 2);
    assert!(err.contains("1 of 4 shards missing: 3/4"), "{err}");
    // A folder with no shards.
    let err = merge(tmp.path(), &tmp.path().join("m"), 2);
    assert!(err.contains("no shard files"), "{err}");
}

#[test]
fn an_interrupted_or_killed_shard_leaves_no_file() {
    let tmp = tempfile::tempdir().expect("tmp");
    let shards = tmp.path().join("s");
    for interrupt_it in [true, false] {
        // Stopped with its flights under way: 1 % of the shard's million done.
        let child = spawn_progressed(
            &[
                "montecarlo",
                "problems/aerobee150a.json",
                "--samples",
                "2000000",
                "--shard",
                "0/2",
                "--out",
                shards.to_str().expect("p"),
            ],
            10_000,
        );
        if interrupt_it {
            assert_eq!(interrupt(child).code(), Some(130));
        } else {
            let mut child = child;
            child.kill().expect("killed");
            let _ = child.wait();
        }
        // (The folder itself may be gone: a run removes the folders it made and left empty.)
        let files: Vec<_> = std::fs::read_dir(&shards)
            .map(|d| d.filter_map(Result::ok).map(|e| e.file_name()).collect())
            .unwrap_or_default();
        assert!(files.is_empty(), "{files:?}");
    }
}

#[test]
fn bad_shard_specifications_are_refused() {
    for spec in ["3/3", "1", "a/4", "0/0"] {
        let o = ascent_expecting(
            &["montecarlo", "problems/aerobee150a.json", "--shard", spec],
            2,
        );
        assert!(String::from_utf8_lossy(&o.stderr).contains("--shard"));
    }
}

#[test]
fn an_independent_sweep_merged_from_shards_is_the_whole_sweep_byte_for_byte() {
    let tmp = tempfile::tempdir().expect("tmp");
    let sweep = "launch.elevation_deg=76:79:4";
    let run = |extra: &[&str], out: &Path| {
        let mut args = vec![
            "pareto",
            "problems/leo_cubesat.json",
            "--sweep",
            sweep,
            "--out",
        ];
        args.push(out.to_str().expect("p"));
        args.extend(extra);
        ascent_expecting(&args, 0);
    };
    let whole = tmp.path().join("whole");
    run(&["--independent"], &whole);
    let shards = tmp.path().join("shards");
    for k in ["0/3", "1/3", "2/3"] {
        run(&["--shard", k, "--threads", "1"], &shards);
    }
    let merged = tmp.path().join("merged");
    merge(&shards, &merged, 0);
    for f in ["pareto.csv", "pareto.md", "pareto.svg", "pareto.png"] {
        assert_eq!(
            std::fs::read(whole.join(f)).expect("whole"),
            std::fs::read(merged.join(f)).expect("merged"),
            "{f}"
        );
    }
    let md = std::fs::read_to_string(merged.join("pareto.md")).expect("md");
    assert!(md.contains("independent mode"));
    // Monte Carlo shards and sweep shards do not mix.
    shard(0, 3, &shards, &[]);
    let err = merge(&shards, &tmp.path().join("m2"), 2);
    assert!(err.contains("shard among"), "{err}");
}
