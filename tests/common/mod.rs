//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Run the `ascent` binary with `args`.
pub fn ascent(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .output()
        .expect("runs")
}

/// Read a JSON file.
pub fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(p).expect("file")).expect("json")
}

/// Run `ascent` and require exit code `code`, showing its output otherwise.
pub fn ascent_expecting(args: &[&str], code: i32) -> Output {
    let o = ascent(args);
    assert_eq!(
        o.status.code(),
        Some(code),
        "ascent {args:?}\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Start `ascent` in the background and return once it says on stderr that its work has begun
/// (a line containing `started`); the rest of its stderr is drained behind it.
pub fn spawn_started(args: &[&str], started: &str) -> std::process::Child {
    spawn_when(args, std::process::Stdio::null(), &|line| {
        line.contains(started)
    })
}

/// Start `ascent` in the background and return once its progress lines on stderr (`progress:
/// N/LEN what`, printed where stderr is not a terminal) say that at least `done` of its flights
/// or points are done.
pub fn spawn_progressed(args: &[&str], done: u64) -> std::process::Child {
    spawn_when(args, std::process::Stdio::null(), &|line| {
        progressed(line, done)
    })
}

/// Whether `line` is a progress line of at least `done`.
fn progressed(line: &str, done: u64) -> bool {
    line.strip_prefix("progress: ")
        .and_then(|rest| rest.split_once('/'))
        .and_then(|(n, _)| n.parse::<u64>().ok())
        .is_some_and(|n| n >= done)
}

/// Start `ascent` with its stdout sent to `stdout`, and return once a line of its stderr
/// satisfies `ready` (the rest drained behind it).
fn spawn_when(
    args: &[&str],
    stdout: std::process::Stdio,
    ready: &dyn Fn(&str) -> bool,
) -> std::process::Child {
    use std::io::BufRead;
    let mut child = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .stdout(stdout)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    let mut lines = std::io::BufReader::new(child.stderr.take().expect("stderr"));
    let mut seen = Vec::new();
    loop {
        let mut line = String::new();
        let n = lines.read_line(&mut line).expect("reads stderr");
        assert!(n > 0, "ended before it was ready: {seen:?}");
        if ready(&line) {
            break;
        }
        seen.push(line);
    }
    std::thread::spawn(move || std::io::copy(&mut lines, &mut std::io::sink()));
    child
}

/// Run `ascent` with `args`, press Ctrl-C once its progress lines say `done` flights or points
/// are done, and return its exit status and what it printed on stdout.
pub fn interrupted_run(args: &[&str], done: u64) -> (std::process::ExitStatus, String) {
    let child = spawn_when(args, std::process::Stdio::piped(), &|line| {
        progressed(line, done)
    });
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(sent.success());
    let out = child.wait_with_output().expect("ends");
    (
        out.status,
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

/// Send SIGINT (Ctrl-C) to a child and wait for it; its exit status.
pub fn interrupt(mut child: std::process::Child) -> std::process::ExitStatus {
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(sent.success());
    child.wait().expect("ends")
}

/// Require that no temporary file is left in `dir`.
pub fn assert_no_temp_files(dir: &Path) {
    let stray: Vec<_> = std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
}

/// A scratch directory (unique to `name` and this process) holding `problem` as `p.json` and
/// the files `extra` names, with their texts.
pub fn scratch(
    name: &str,
    problem: &serde_json::Value,
    extra: &[(&str, &str)],
) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ascent_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("p.json"), problem.to_string()).unwrap();
    for (f, text) in extra {
        std::fs::write(dir.join(f), text).unwrap();
    }
    dir
}

/// A problem from JSON, loaded and checked as a file is.
pub fn from_json(name: &str, v: &serde_json::Value) -> ascent::problem::Problem {
    let dir = scratch(name, v, &[]);
    let p = ascent::problem::load(&dir.join("p.json"), &[])
        .expect("valid")
        .0;
    std::fs::remove_dir_all(&dir).ok();
    p
}
