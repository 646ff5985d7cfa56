//! The one batch layer: indices to results, in parallel, deterministic and shardable. A
//! result may depend only on its index (and what the closure captures), never on the thread
//! that ran it, the order they finished in, or the shard; the results come back in index order.

use indicatif::ProgressBar;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};

/// Which of the indices a run takes: those `i` with `i mod count == index` (`K/N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, from 0.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

impl Shard {
    /// `K/N` as typed on a command line.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || {
            format!("--shard: found \"{text}\"; allowed: K/N with 0 <= K < N, N from 1 to 100,000")
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if n == 0 || n > 100_000 || k >= n {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }

    /// The file a shard writes.
    pub fn file_name(&self) -> String {
        format!("shard-{:05}-of-{:05}.json", self.index, self.count)
    }

    /// The whole run.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// This shard's indices of `0..total`.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.index..total).step_by(self.count.max(1)).collect()
    }
}

/// What identifies a batch: every shard of one run has the same.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunId {
    /// The command (`montecarlo`).
    pub kind: String,
    /// SHA-256 of the problem as run (overrides applied).
    pub problem_sha256: String,
    /// The program's version.
    pub ascent_version: String,
    /// The seed.
    pub seed: u64,
    /// Indices in the whole run.
    pub total: usize,
    /// N.
    pub shard_count: usize,
}

/// A shard's file: the run it belongs to, which shard it is, what its command needs to write the
/// run's outputs (`plan`), and its results in index order.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShardFile<P, R> {
    /// The run.
    pub run: RunId,
    /// K.
    pub shard_index: usize,
    /// What the outputs are written from.
    pub plan: P,
    /// The results of its indices.
    pub results: Vec<R>,
}

/// Why shards cannot be merged.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeError {
    /// What is wrong, in words.
    pub message: String,
    /// The shards (K) that are missing, if that is what is wrong.
    pub missing: Vec<usize>,
}

/// Check that `shards` (with the file each came from) make one whole run: one run id and plan,
/// no shard twice, none missing, each complete. The results of the whole run in index order.
pub fn merge<P: PartialEq, R>(
    mut shards: Vec<(String, ShardFile<P, R>)>,
    index_of: impl Fn(&R) -> usize,
) -> Result<Vec<R>, MergeError> {
    let fail = |message: String| MergeError {
        message,
        missing: Vec::new(),
    };
    let Some((first_name, first)) = shards.first() else {
        return Err(fail("no shard files".into()));
    };
    for (name, s) in &shards[1..] {
        if s.run != first.run {
            return Err(fail(format!(
                "{name} is of another run than {first_name}: {:?} against {:?}",
                s.run, first.run
            )));
        }
        if s.plan != first.plan {
            return Err(fail(format!(
                "{name} and {first_name} describe different runs"
            )));
        }
    }
    let n = first.run.shard_count;
    let total = first.run.total;
    let mut seen: Vec<Option<&str>> = vec![None; n];
    for (name, s) in &shards {
        match seen.get(s.shard_index) {
            None => {
                return Err(fail(format!(
                    "{name}: shard {} of {n} does not exist",
                    s.shard_index
                )))
            }
            Some(Some(other)) => {
                return Err(fail(format!(
                    "shard {}/{n} twice: {other} and {name}",
                    s.shard_index
                )))
            }
            Some(None) => seen[s.shard_index] = Some(name.as_str()),
        }
        let expected = Shard {
            index: s.shard_index,
            count: n,
        }
        .indices(total);
        let got: Vec<usize> = s.results.iter().map(&index_of).collect();
        if got != expected {
            return Err(fail(format!(
                "{name} is incomplete: {} of its {} results",
                got.len(),
                expected.len()
            )));
        }
    }
    let missing: Vec<usize> = (0..n).filter(|&k| seen[k].is_none()).collect();
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().map(|k| format!("{k}/{n}")).collect();
        return Err(MergeError {
            message: format!(
                "{} of {n} shards missing: {} (run them again with --shard {})",
                missing.len(),
                list.join(", "),
                list.join(", --shard ")
            ),
            missing,
        });
    }
    shards.sort_by_key(|(_, s)| s.shard_index);
    let mut all: Vec<R> = shards.into_iter().flat_map(|(_, s)| s.results).collect();
    all.sort_by_key(|r| index_of(r));
    Ok(all)
}

/// Run `f` on every index in parallel (on the current rayon pool), ticking `bar` per result;
/// once `stop` is set no new index starts. The finished results in index order.
pub fn run<T: Send>(
    indices: &[usize],
    stop: Option<&AtomicBool>,
    bar: Option<&ProgressBar>,
    f: impl Fn(usize) -> T + Sync + Send,
) -> Vec<(usize, T)> {
    indices
        .par_iter()
        .filter_map(|&i| {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return None;
            }
            let out = f(i);
            if let Some(b) = bar {
                b.inc(1);
            }
            Some((i, out))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_indices() {
        let mut all: Vec<usize> = (0..4)
            .flat_map(|k| Shard { index: k, count: 4 }.indices(10))
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        assert_eq!(Shard { index: 1, count: 4 }.indices(10), vec![1, 5, 9]);
    }

    #[test]
    fn results_come_back_in_index_order_on_any_pool() {
        let idx: Vec<usize> = (0..1000).collect();
        for threads in [1, 2, 4] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            let out = pool.install(|| run(&idx, None, None, |i| i * i));
            assert!(out
                .iter()
                .enumerate()
                .all(|(k, &(i, v))| k == i && v == i * i));
        }
    }

    #[test]
    fn a_stop_starts_nothing_new() {
        let stop = AtomicBool::new(true);
        assert!(run(&[1, 2, 3], Some(&stop), None, |i| i).is_empty());
    }
}
