//! The binary's allocator: blocks under 2 MiB come from the system allocator; on Linux,
//! larger ones — in a large run the particle arrays, the neighbour list and the bond
//! list — are mapped on their own, aligned to 2 MiB and advised to be backed by
//! transparent huge pages.
//!
//! Each stage of the step streams through its arrays. With 4 KiB pages a run of 10^6
//! particles, whose arrays span a few hundred MB, takes a TLB miss at every page it
//! enters; with 2 MiB pages the TLB covers them. Where the kernel's THP setting is
//! `madvise` (a common default) only advised memory gets huge pages, so the advice is
//! what turns them on; under `always` it changes little, under `never` the kernel ignores
//! it. The memory's contents are never touched: which pages back a block changes, not
//! what it holds.

use std::alloc::{GlobalAlloc, Layout, System};

/// [`System`], with large blocks mapped on huge pages (Linux).
pub struct HugePages;

/// The huge page size, and the least block size mapped on its own.
fn huge_page() -> usize {
    2 << 20
}

/// `size` rounded up to whole huge pages: the length of a mapped block's mapping.
fn rounded(size: usize) -> usize {
    size.next_multiple_of(huge_page())
}

/// Whether a block of `layout` is mapped on its own.
fn mapped(layout: Layout) -> bool {
    cfg!(target_os = "linux") && layout.size() >= huge_page() && layout.align() <= huge_page()
}

// SAFETY: small blocks are `System`'s; a large block is a private anonymous mapping of
// its size rounded up to whole huge pages, owned by the block until `dealloc` unmaps it.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if mapped(layout) {
            map(layout.size())
        } else {
            // SAFETY: the caller's contract for `alloc` is passed on.
            unsafe { System.alloc(layout) }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if mapped(layout) {
            // A fresh anonymous mapping reads as zeros.
            map(layout.size())
        } else {
            // SAFETY: as `alloc`.
            unsafe { System.alloc_zeroed(layout) }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if mapped(layout) {
            unmap(ptr, layout.size());
        } else {
            // SAFETY: the caller's contract for `dealloc` is passed on.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `realloc`'s contract makes this a valid layout.
        let new = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        match (mapped(layout), mapped(new)) {
            // SAFETY: the caller's contract for `realloc` is passed on.
            (false, false) => return unsafe { System.realloc(ptr, layout, new_size) },
            // The same whole huge pages hold the new size: the block stays where it is.
            (true, true) if rounded(layout.size()) == rounded(new_size) => return ptr,
            _ => {}
        }
        // SAFETY: a fresh block of `new`, the old one read within both sizes, then freed.
        unsafe {
            let p = self.alloc(new);
            if !p.is_null() {
                std::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
            p
        }
    }
}

/// A private anonymous mapping of `size` bytes rounded up to whole huge pages, aligned
/// to a huge page and advised to be backed by them; null when the system refuses.
#[cfg(target_os = "linux")]
fn map(size: usize) -> *mut u8 {
    let (huge, len) = (huge_page(), rounded(size));
    // Map one huge page more than needed, then trim to an aligned `len`.
    // SAFETY: a new anonymous mapping, owned here; only its own parts are unmapped.
    unsafe {
        let raw = libc::mmap(
            std::ptr::null_mut(),
            len + huge,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
            -1,
            0,
        );
        if raw == libc::MAP_FAILED {
            return std::ptr::null_mut();
        }
        let start = (raw as usize).next_multiple_of(huge);
        let head = start - raw as usize;
        if head > 0 {
            libc::munmap(raw, head);
        }
        let tail = huge - head;
        if tail > 0 {
            libc::munmap((start + len) as *mut libc::c_void, tail);
        }
        // A refusal leaves ordinary pages, so the answer is not checked.
        libc::madvise(start as *mut libc::c_void, len, libc::MADV_HUGEPAGE);
        start as *mut u8
    }
}

/// Unmap a block from [`map`] of `size` bytes.
#[cfg(target_os = "linux")]
fn unmap(p: *mut u8, size: usize) {
    // SAFETY: `p` and the rounded size are exactly the mapping `map` returned.
    unsafe {
        libc::munmap(p as *mut libc::c_void, rounded(size));
    }
}

#[cfg(not(target_os = "linux"))]
fn map(_: usize) -> *mut u8 {
    unreachable!("blocks are mapped on their own only on Linux")
}

#[cfg(not(target_os = "linux"))]
fn unmap(_: *mut u8, _: usize) {
    unreachable!("blocks are mapped on their own only on Linux")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks keep their contents through growth and shrinking across the 2 MiB line, and
    /// zeroed blocks read as zeros.
    #[test]
    fn blocks_keep_their_contents_across_the_mapped_size() {
        let big = 3 << 20;
        for (from, to) in [
            (24, 48),
            (24, big),
            (big, 2 * big),
            (big, 100),
            (big + 1, big),
            (big, big + 1000),
        ] {
            let layout = Layout::from_size_align(from, 8).unwrap();
            // SAFETY: non-zero layouts; each block is used within its size and freed once.
            unsafe {
                let p = HugePages.alloc_zeroed(layout);
                assert!(!p.is_null());
                assert!((0..from).all(|k| *p.add(k) == 0));
                for k in 0..from {
                    *p.add(k) = (k % 251) as u8;
                }
                let q = HugePages.realloc(p, layout, to);
                assert!(!q.is_null());
                assert!((0..from.min(to)).all(|k| *q.add(k) == (k % 251) as u8));
                if mapped(Layout::from_size_align(to, 8).unwrap()) {
                    assert_eq!(q as usize % huge_page(), 0, "a mapped block is aligned");
                    if mapped(layout) && rounded(from) == rounded(to) {
                        assert_eq!(q, p, "a block that fits its pages stays put");
                    }
                }
                HugePages.dealloc(q, Layout::from_size_align(to, 8).unwrap());
            }
        }
    }
}
