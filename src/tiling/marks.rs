//! Marks on elements for one pass, cleared all at once by starting the next
//! pass: "seen in this pass" without clearing an array per pass, so that a
//! pass costs what it visits, not the mesh.

/// One mark per element, valid for the current pass.
#[derive(Clone, Debug)]
pub struct Marks {
    stamp: Vec<u32>,
    pass: u32,
}

impl Marks {
    /// Marks for `n` elements, none marked.
    pub fn new(n: usize) -> Self {
        Marks {
            stamp: vec![0; n],
            pass: 0,
        }
    }

    /// Starts a new pass: every mark is cleared (in constant time but once
    /// every 2^32 passes, when the stamps wrap).
    pub fn new_pass(&mut self) {
        self.pass = self.pass.wrapping_add(1);
        if self.pass == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.pass = 1;
        }
    }

    /// Marks `i`; whether it was not marked yet in this pass.
    #[inline]
    pub fn mark(&mut self, i: usize) -> bool {
        let fresh = self.stamp[i] != self.pass;
        self.stamp[i] = self.pass;
        fresh
    }
}

/// A bit per element, a word per 64 (small enough to stay in cache where a
/// flag per element would not); the next set bit is found a word at a time.
#[derive(Clone, Debug, Default)]
pub struct Bits(Vec<u64>);

impl Bits {
    /// `n` bits, all clear.
    pub fn new(n: usize) -> Self {
        Bits(vec![0; n.div_ceil(64)])
    }

    /// Whether bit `i` is set.
    #[inline]
    pub fn get(&self, i: usize) -> bool {
        self.0[i / 64] >> (i % 64) & 1 != 0
    }

    /// Sets bit `i` (`on`) or clears it.
    #[inline]
    pub fn set(&mut self, i: usize, on: bool) {
        let bit = 1u64 << (i % 64);
        if on {
            self.0[i / 64] |= bit;
        } else {
            self.0[i / 64] &= !bit;
        }
    }

    /// The number of set bits.
    pub fn count(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The first set bit in `from..to`.
    pub fn next(&self, from: usize, to: usize) -> Option<usize> {
        let mut p = from;
        while p < to {
            let w = self.0[p / 64] >> (p % 64);
            if w != 0 {
                let q = p + w.trailing_zeros() as usize;
                return (q < to).then_some(q);
            }
            p = (p / 64 + 1) * 64;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::Bits;

    #[test]
    fn bits_set_clear_and_find_the_next_across_words() {
        let mut b = Bits::new(200);
        for i in [0, 63, 64, 130, 199] {
            b.set(i, true);
        }
        b.set(130, false);
        assert!(b.get(63) && b.get(64) && !b.get(130) && !b.get(1));
        assert_eq!(b.next(0, 200), Some(0));
        assert_eq!(b.next(1, 200), Some(63));
        assert_eq!(b.next(65, 200), Some(199));
        assert_eq!(b.next(65, 199), None);
        assert_eq!(b.next(200, 200), None);
        assert_eq!(b.count(), 4);
    }
}
