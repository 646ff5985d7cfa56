//! Every file of the bad-problem corpus is refused with exit code 2, a message that names the field,
//! no panic and nothing written.

use std::process::Command;

#[test]
fn every_bad_problem_is_refused_clearly() {
    let manifest = std::fs::read_to_string("tests/bad_problems/expected.tsv").expect("manifest");
    let dir = tempfile::tempdir().expect("tmp");
    let mut n = 0;
    for line in manifest
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let (file, needle) = line.split_once('\t').expect("file<TAB>needle");
        let out = dir.path().join(file);
        let o = Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args(["simulate", &format!("tests/bad_problems/{file}"), "--out"])
            .arg(&out)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{file}: exit {:?}, {err}",
            o.status.code()
        );
        assert!(
            err.contains(needle),
            "{file}: expected `{needle}` in: {err}"
        );
        assert!(!err.contains("panicked"), "{file}: {err}");
        assert!(!out.exists(), "{file}: wrote {}", out.display());
        n += 1;
    }
    assert!(n >= 25, "only {n} bad problems");
}

#[test]
fn all_problems_in_a_file_are_reported_together() {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("problems/aerobee150a.json").expect("file"))
            .expect("json");
    v["launch"]["latitude_deg"] = 100.into();
    v["vehicle"]["stages"][0]["dry_mass_kg"] = (-1).into();
    v["integrator"]["rtol"] = 1.0.into();
    let e = ascent::problem::from_value(&v, "x.json").expect_err("invalid");
    let text = e.to_string();
    for path in [
        "launch.latitude_deg",
        "vehicle.stages.0.dry_mass_kg",
        "integrator.rtol",
    ] {
        assert!(text.contains(path), "{path} missing from: {text}");
    }
    assert!(text.contains("3 problem(s)"), "{text}");
    // Each issue says what was found and what is allowed.
    assert!(text.contains("found 100; allowed: -90 to 90 deg"), "{text}");
}
