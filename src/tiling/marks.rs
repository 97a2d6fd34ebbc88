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

    /// Whether `i` is marked in this pass.
    #[inline]
    pub fn is_marked(&self, i: usize) -> bool {
        self.stamp[i] == self.pass
    }
}
