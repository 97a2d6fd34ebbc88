//! Short lists per tile in one pool: the cuts of a tile, its base triangles.
//! One allocation for all of them (a tile's own `Vec` would cost an
//! allocation per tile, millions on a triangle soup), unordered, O(length)
//! removal: the lists are a tile's neighbours, a handful.

const END: u32 = u32::MAX;

/// Per tile, a list of `T`, linked through one pool.
#[derive(Clone, Debug)]
pub struct TileLists<T> {
    head: Vec<u32>,
    next: Vec<u32>,
    item: Vec<T>,
    free: Vec<u32>,
}

impl<T> Default for TileLists<T> {
    fn default() -> Self {
        TileLists {
            head: Vec::new(),
            next: Vec::new(),
            item: Vec::new(),
            free: Vec::new(),
        }
    }
}

impl<T: Copy + PartialEq> TileLists<T> {
    /// Room for `n` tiles (lists of new tiles are empty).
    pub fn grow(&mut self, n: usize) {
        if n > self.head.len() {
            self.head.resize(n, END);
        }
    }

    /// Adds `x` to tile `t`'s list.
    pub fn push(&mut self, t: usize, x: T) {
        let i = match self.free.pop() {
            Some(i) => {
                self.item[i as usize] = x;
                i
            }
            None => {
                self.item.push(x);
                self.next.push(END);
                (self.item.len() - 1) as u32
            }
        };
        self.next[i as usize] = self.head[t];
        self.head[t] = i;
    }

    /// Removes one `x` from tile `t`'s list, which holds it.
    pub fn remove(&mut self, t: usize, x: &T) {
        let mut prev = END;
        let mut i = self.head[t];
        while i != END && self.item[i as usize] != *x {
            prev = i;
            i = self.next[i as usize];
        }
        assert!(i != END, "an element filed at its tile");
        let after = self.next[i as usize];
        if prev == END {
            self.head[t] = after;
        } else {
            self.next[prev as usize] = after;
        }
        self.free.push(i);
    }

    /// Empties tile `t`'s list.
    pub fn clear(&mut self, t: usize) {
        let mut i = self.head[t];
        while i != END {
            self.free.push(i);
            i = self.next[i as usize];
        }
        self.head[t] = END;
    }

    /// Whether tile `t`'s list is empty.
    pub fn is_empty(&self, t: usize) -> bool {
        self.head[t] == END
    }

    /// Tile `t`'s list, newest first.
    pub fn iter(&self, t: usize) -> impl Iterator<Item = T> + '_ {
        let mut i = self.head[t];
        std::iter::from_fn(move || {
            (i != END).then(|| {
                let x = self.item[i as usize];
                i = self.next[i as usize];
                x
            })
        })
    }
}
