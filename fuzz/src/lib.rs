//! What every fuzz target shares: an allocator that holds the memory bound exactly.
//!
//! libFuzzer's own `-malloc_limit_mb` needs a sanitizer's allocator, and its `-rss_limit_mb` only
//! sees pages that were touched (a zeroed gigabyte from `calloc` stays virtual). So each target
//! installs [`Limited`]: the system allocator, which refuses any allocation that would take the
//! heap the Rust code holds past [`LIMIT_BYTES`]. A refused allocation aborts the process
//! ("memory allocation of N bytes failed"), which libFuzzer reports as a crash and keeps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// The campaign's out-of-memory bound (issue 16: 512 MB).
pub const LIMIT_BYTES: usize = 512 << 20;

static LIVE: AtomicUsize = AtomicUsize::new(0);

/// The system allocator within [`LIMIT_BYTES`] (install with `#[global_allocator]`).
pub struct Limited;

fn reserve(n: usize) -> bool {
    let before = LIVE.fetch_add(n, Relaxed);
    if before.saturating_add(n) > LIMIT_BYTES {
        LIVE.fetch_sub(n, Relaxed);
        false
    } else {
        true
    }
}

// SAFETY: every call is forwarded to `System` unchanged, or refused with a null pointer (which
// callers must handle, and Rust's collections turn into `handle_alloc_error`).
unsafe impl GlobalAlloc for Limited {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if !reserve(l.size()) {
            return std::ptr::null_mut();
        }
        let p = unsafe { System.alloc(l) };
        if p.is_null() {
            LIVE.fetch_sub(l.size(), Relaxed);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        if !reserve(l.size()) {
            return std::ptr::null_mut();
        }
        let p = unsafe { System.alloc_zeroed(l) };
        if p.is_null() {
            LIVE.fetch_sub(l.size(), Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        LIVE.fetch_sub(l.size(), Relaxed);
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        if new > l.size() && !reserve(new - l.size()) {
            return std::ptr::null_mut();
        }
        let q = unsafe { System.realloc(p, l, new) };
        if q.is_null() {
            if new > l.size() {
                LIVE.fetch_sub(new - l.size(), Relaxed);
            }
        } else if new < l.size() {
            LIVE.fetch_sub(l.size() - new, Relaxed);
        }
        q
    }
}

/// A fuzz target over `body`, with the [`Limited`] allocator.
#[macro_export]
macro_rules! target {
    ($body:path) => {
        #[global_allocator]
        static ALLOCATOR: $crate::Limited = $crate::Limited;
        libfuzzer_sys::fuzz_target!(|data: &[u8]| $body(data));
    };
}
