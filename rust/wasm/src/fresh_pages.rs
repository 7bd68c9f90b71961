//! The global allocator: the standard one (dlmalloc), except that zeroed memory is cleared only
//! where it was not fresh. Memory that `memory.grow` has just added is zero (the WebAssembly
//! specification says so) and untouched: a browser maps its pages as they are first written.
//! dlmalloc-rs clears every zeroed allocation all the same, so a new 1856×1520 framebuffer
//! (28 MB of colour, depth and surface planes) was written whole before its first frame, which
//! then clears only the rows it reaches (see the core's `framebuffer` module).

use std::alloc::{GlobalAlloc, Layout, System};

/// The standard allocator, clearing only the part of a zeroed allocation that lies below the
/// memory's end before it was made.
pub struct FreshPages;

/// Where the linear memory ends, in bytes.
fn memory_end() -> usize {
    const PAGE: usize = 65536;
    core::arch::wasm32::memory_size(0) * PAGE
}

// SAFETY: every call is passed to `System` as it came; `alloc_zeroed` returns memory whose
// every byte is zero: those below the old end of memory are cleared here, and those above it
// were added by the `memory.grow` that `System.alloc` made (there is one thread, so nothing
// else grew or wrote it since), which the WebAssembly specification fills with zeros, and
// dlmalloc writes its own bookkeeping outside the block it returns.
unsafe impl GlobalAlloc for FreshPages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let end = memory_end();
        let ptr = unsafe { System.alloc(layout) };
        if !ptr.is_null() {
            let used = layout.size().min(end.saturating_sub(ptr as usize));
            unsafe { ptr.write_bytes(0, used) };
        }
        ptr
    }
}
