//! The one batch layer: indices to results, in parallel, deterministic and shardable. A
//! result may depend only on its index (and what the closure captures), never on the thread
//! that ran it, the order they finished in, or the shard; the results come back in index order.

use indicatif::ProgressBar;
use rayon::prelude::*;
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
    /// The whole run.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// This shard's indices of `0..total`.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.index..total).step_by(self.count.max(1)).collect()
    }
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
