//! Work split over threads where it pays: the same result whatever the
//! number of threads (each part is computed as it would be alone and parts
//! are put together in order), and no thread for small inputs.

use std::ops::Range;

/// Below this many items a part is not worth a thread.
const MIN_PER_PART: usize = 1 << 17;
/// More threads than this gain little on memory-bound passes.
const MAX_PARTS: usize = 4;

// Unit tests only: a number of parts forced on every split made on this
// thread, so that small test meshes go through the split paths.
#[cfg(test)]
thread_local! {
    static FORCED_PARTS: std::cell::Cell<Option<usize>> = const { std::cell::Cell::new(None) };
}

/// Runs `f` with every split made on this thread in `n` parts.
#[cfg(test)]
pub fn with_parts<R>(n: usize, f: impl FnOnce() -> R) -> R {
    FORCED_PARTS.with(|c| c.set(Some(n)));
    let r = f();
    FORCED_PARTS.with(|c| c.set(None));
    r
}

/// How many parts to split `items` units of work into.
pub fn parts(items: usize) -> usize {
    #[cfg(test)]
    if let Some(n) = FORCED_PARTS.with(|c| c.get()) {
        return n;
    }
    if items < 2 * MIN_PER_PART {
        return 1;
    }
    // Asked once: the answer reads the process's affinity and cgroup
    // limits, tens of microseconds, which a pass over a small batch (a
    // restart of a long strip) would pay each time.
    static THREADS: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    let threads =
        *THREADS.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    threads.min(MAX_PARTS).min(items / MIN_PER_PART).max(1)
}

/// `f(0), …, f(n - 1)`, in order, each on its own thread (the first on the
/// calling one; a part whose thread cannot be started runs there too). A
/// panic in any part is resumed on the calling thread.
pub fn map<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    if n <= 1 {
        return (0..n).map(&f).collect();
    }
    std::thread::scope(|s| {
        let f = &f;
        let others: Vec<_> = (1..n)
            .map(|i| {
                std::thread::Builder::new()
                    .spawn_scoped(s, move || f(i))
                    .ok()
            })
            .collect();
        let mut out = vec![f(0)];
        for (i, h) in (1..n).zip(others) {
            out.push(match h {
                Some(h) => h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
                None => f(i),
            });
        }
        out
    })
}

/// `f(i, part)` for each of `parts` (e.g. disjoint pieces of arrays), each
/// on its own thread, the results in order.
pub fn map_parts<P: Send, T: Send>(parts: Vec<P>, f: impl Fn(usize, P) -> T + Sync) -> Vec<T> {
    let parts: Vec<std::sync::Mutex<Option<P>>> = parts
        .into_iter()
        .map(|p| std::sync::Mutex::new(Some(p)))
        .collect();
    map(parts.len(), |i| {
        let part = parts[i]
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .expect("each part is taken once");
        f(i, part)
    })
}

/// `s` cut into consecutive pieces of the sizes `lengths` (summing to at
/// most its length; the rest is left out).
pub fn split_lengths<T>(
    mut s: &mut [T],
    lengths: impl IntoIterator<Item = usize>,
) -> Vec<&mut [T]> {
    let mut pieces = Vec::new();
    for n in lengths {
        let (piece, rest) = std::mem::take(&mut s).split_at_mut(n);
        pieces.push(piece);
        s = rest;
    }
    pieces
}

/// `(a(), b())`, on two threads when `split` (and a thread can be started):
/// `a` always on the calling thread.
pub fn join<A, B: Send>(
    split: bool,
    a: impl FnOnce() -> A,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    if !split {
        return (a(), b());
    }
    // Taken by its thread, or here if that thread cannot be started.
    let b = std::sync::Mutex::new(Some(b));
    std::thread::scope(|s| {
        let spawned = std::thread::Builder::new()
            .spawn_scoped(s, || {
                let b = b.lock().unwrap_or_else(|e| e.into_inner()).take();
                b.map(|b| b())
            })
            .ok();
        let ra = a();
        let rb = spawned
            .and_then(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .unwrap_or_else(|| {
                let b = b.lock().unwrap_or_else(|e| e.into_inner()).take();
                b.expect("b runs once")()
            });
        (ra, rb)
    })
}

/// `f(i, part)` for each part `i` of `data` cut at `ends` (the end of
/// every part but the last, increasing), each part on its own thread.
pub fn for_each_part<T: Send>(data: &mut [T], ends: &[usize], f: impl Fn(usize, &mut [T]) + Sync) {
    let mut lengths = Vec::with_capacity(ends.len() + 1);
    let mut at = 0;
    for &e in ends {
        lengths.push(e - at);
        at = e;
    }
    lengths.push(data.len() - at);
    map_parts(split_lengths(data, lengths), f);
}

/// For a CSR layout (`offsets`: where each row starts in `data`, and one
/// more), `f(rows, base, part)` for row ranges of about equal numbers of
/// entries, each on its own thread where that pays: `part` is
/// `data[base..]` up to the range's end, so entry `k` of those rows is
/// `part[k - base]`.
pub fn for_each_rows<T: Send>(
    offsets: &[u32],
    data: &mut [T],
    f: impl Fn(Range<usize>, usize, &mut [T]) + Sync,
) {
    let ranges = balanced_ranges(offsets.len() - 1, parts(data.len()), |v| offsets[v] as u64);
    let ends: Vec<usize> = ranges[1..]
        .iter()
        .map(|r| offsets[r.start] as usize)
        .collect();
    for_each_part(data, &ends, |i, part| {
        let rows = ranges[i].clone();
        f(rows.clone(), offsets[rows.start] as usize, part)
    });
}

/// `0..len` cut into `n` consecutive ranges of about equal `weight`, where
/// `cumulative(i)` is the weight of `0..i` (non-decreasing, from 0).
pub fn balanced_ranges(
    len: usize,
    n: usize,
    cumulative: impl Fn(usize) -> u64,
) -> Vec<Range<usize>> {
    let total = cumulative(len);
    let mut cuts = vec![0usize];
    for k in 1..n {
        let want = total * k as u64 / n as u64;
        // First index whose prefix weight reaches `want`.
        let (mut lo, mut hi) = (*cuts.last().expect("non-empty"), len);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if cumulative(mid) < want {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        cuts.push(lo);
    }
    cuts.push(len);
    cuts.windows(2).map(|w| w[0]..w[1]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_cover_in_order_and_balance() {
        let w: Vec<u64> = (0..1000u64).map(|i| i % 7).collect();
        let mut cum = vec![0u64];
        for x in &w {
            cum.push(cum.last().unwrap() + x);
        }
        for n in 1..6 {
            let r = balanced_ranges(w.len(), n, |i| cum[i]);
            assert_eq!(r.len(), n);
            assert_eq!(r[0].start, 0);
            assert_eq!(r[n - 1].end, w.len());
            for p in r.windows(2) {
                assert_eq!(p[0].end, p[1].start);
            }
            for x in &r {
                let part = cum[x.end] - cum[x.start];
                assert!(part.abs_diff(cum[w.len()] / n as u64) <= 7, "{n}: {r:?}");
            }
        }
        assert_eq!(balanced_ranges(0, 3, |_| 0), vec![0..0, 0..0, 0..0]);
    }

    #[test]
    fn map_keeps_order_and_resumes_panics() {
        assert_eq!(map(4, |i| i * 10), vec![0, 10, 20, 30]);
        assert!(map(0, |i| i).is_empty());
        let r = std::panic::catch_unwind(|| map(3, |i| assert!(i != 2, "part {i}")));
        assert!(r.is_err());
    }

    #[test]
    fn join_runs_both_either_way() {
        assert_eq!(join(true, || 1, || "b"), (1, "b"));
        assert_eq!(join(false, || 1, || "b"), (1, "b"));
        let r = std::panic::catch_unwind(|| join(true, || 1, || panic!("b")));
        assert!(r.is_err());
    }
}
