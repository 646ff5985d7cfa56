//! `ascent merge DIR [--out DIR]`: the shards of one batch run put together, written as the
//! whole run writes them (the same bytes).

use super::CommandError;
use super::SweepPlan;
use crate::batch::{self, ShardFile};
use crate::montecarlo::{Plan, Sample};
use crate::pareto::Point;
use serde_json::Value;
use std::path::Path;

/// Read every `shard-*-of-*.json` in `dir`: (file name, contents).
fn read_shard_files(dir: &Path) -> Result<Vec<(String, String)>, CommandError> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        CommandError::Input(format!(
            "{}: cannot be read as a folder of shards ({e})",
            dir.display()
        ))
    })?;
    let mut files: Vec<(String, String)> = Vec::new();
    for e in entries.filter_map(Result::ok) {
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with("shard-") && name.ends_with(".json") && name.contains("-of-") {
            let text = std::fs::read_to_string(e.path())
                .map_err(|err| CommandError::Io(format!("{name}: {err}")))?;
            files.push((name, text));
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(CommandError::Input(format!(
            "{}: no shard files (shard-KKKKK-of-NNNNN.json, written by --shard K/N)",
            dir.display()
        )));
    }
    Ok(files)
}

/// `ascent merge`: the summary and exit code (2 when the shards do not make one whole run,
/// naming what is missing or wrong).
pub fn merge(dir: &Path, out: Option<&Path>) -> Result<(String, i32), CommandError> {
    let files = read_shard_files(dir)?;
    let kind = |text: &str| -> Option<String> {
        let v: Value = serde_json::from_str(text).ok()?;
        v.pointer("/run/kind")?.as_str().map(String::from)
    };
    let kinds: Vec<(String, Option<String>)> =
        files.iter().map(|(n, t)| (n.clone(), kind(t))).collect();
    let first = kinds[0].1.clone();
    if let Some((name, k)) = kinds.iter().find(|(_, k)| {
        k.is_none() || *k != first || !matches!(k.as_deref(), Some("montecarlo" | "pareto"))
    }) {
        return Err(CommandError::Input(match k {
            Some(k) if Some(k) != first.as_ref() => format!(
                "{name} is a {k} shard among {} shards",
                first.as_deref().unwrap_or("other")
            ),
            _ => format!(
                "{name}: not a shard file (allowed: files written by `ascent montecarlo --shard K/N` or `ascent pareto --shard K/N`)"
            ),
        }));
    }
    let out = out.unwrap_or(dir);
    if first.as_deref() == Some("pareto") {
        return merge_sweep(&files, out);
    }
    let shards: Vec<(String, ShardFile<Plan, Sample>)> = parse(&files)?;
    let plan = shards[0].1.plan.clone();
    let sha = shards[0].1.run.problem_sha256.clone();
    let samples =
        batch::merge(shards, |s: &Sample| s.index).map_err(|e| CommandError::Input(e.message))?;
    let out = super::prepare_out(out)?;
    let text = super::montecarlo::write_run(&plan, &samples, &sha, &out)?;
    Ok((text, 0))
}

/// Parse every file as a shard of type `T`.
fn parse<T: serde::de::DeserializeOwned>(
    files: &[(String, String)],
) -> Result<Vec<(String, T)>, CommandError> {
    files
        .iter()
        .map(|(name, text)| {
            serde_json::from_str(text)
                .map(|s| (name.clone(), s))
                .map_err(|e| {
                    CommandError::Input(format!("{name}: not a readable shard file ({e})"))
                })
        })
        .collect()
}

/// A sweep's shard file: its points with their indices.
type SweepShard = ShardFile<SweepPlan, (usize, Point)>;

/// Merge the shards of an independent-mode sweep.
fn merge_sweep(files: &[(String, String)], out: &Path) -> Result<(String, i32), CommandError> {
    let shards: Vec<(String, SweepShard)> = parse(files)?;
    let plan = shards[0].1.plan.clone();
    let indexed = batch::merge(shards, |r: &(usize, Point)| r.0)
        .map_err(|e| CommandError::Input(e.message))?;
    let mut points: Vec<Point> = indexed.into_iter().map(|(_, p)| p).collect();
    crate::pareto::mark_front(&mut points, plan.sweep.prefer);
    let out = super::prepare_out(out)?;
    super::pareto::write_sweep(&plan, &points, &out)?;
    let ok = points.iter().filter(|p| p.ok()).count();
    Ok((
        format!(
            "{}: {} points merged from shards, {ok} converged and verified; outputs in {}",
            plan.name,
            points.len(),
            out.display()
        ),
        0,
    ))
}
