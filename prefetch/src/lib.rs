//! A cache hint for vtile's passes: a tiler pass knows its next vertices
//! before it reads them (the next entries of its heap, the rest of its
//! list), and asking for their memory ahead lets those misses overlap the
//! work on the current one. A hint changes no result, only when memory
//! arrives. The core crate forbids unsafe code; the one intrinsic call this
//! needs is here, behind a safe function.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

/// Asks the CPU to bring the cache line of `s[i]` in; nothing when `i` is
/// out of range, or on targets without a prefetch hint.
#[inline(always)]
pub fn prefetch<T>(s: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    if let Some(x) = s.get(i) {
        // SAFETY: a prefetch only hints the cache: it never faults, reads
        // into a register or writes, and the address is of an element in
        // bounds. SSE, which provides it, is part of every x86_64 CPU.
        unsafe {
            std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                (x as *const T).cast(),
            )
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (s, i);
}

#[cfg(test)]
mod tests {
    use super::prefetch;

    /// In range or not, a hint neither panics nor changes the data.
    #[test]
    fn a_hint_changes_nothing() {
        let v: Vec<u32> = (0..100).collect();
        for i in [0, 50, 99, 100, usize::MAX] {
            prefetch(&v, i);
        }
        prefetch::<u8>(&[], 0);
        assert_eq!(v, (0..100).collect::<Vec<u32>>());
    }
}
