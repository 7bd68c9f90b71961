//! A frame of the session allocates nothing once the session has drawn one: the page draws
//! dozens a second into wasm memory, which never shrinks, so every allocation is garbage that
//! stays. Counted by a global allocator, on this test's thread only.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use myomorph_core::{Session, ShadingParam, ViewParams};

mod common;

use common::view_params;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a plain
// thread-local cell with no destructor, so touching it allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        System.alloc(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        System.realloc(ptr, layout, size)
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

fn params(frame: u32, shading: ShadingParam, yaw: f32) -> ViewParams {
    ViewParams {
        frame,
        shading,
        aa: true,
        striation: true,
        wire: true,
        cam: [yaw, 10.0, 0.6, 0.0, 0.05, 0.0],
        rot: [0.0, 0.0, 5.0],
        ..view_params(8, 3)
    }
}

#[test]
fn drawing_a_frame_allocates_nothing_after_the_first() {
    let mut session = Session::new(160, 120);
    session
        .set_params(params(0, ShadingParam::Phong, 0.0))
        .unwrap();
    session.use_preset("arm").unwrap();
    for shading in [
        ShadingParam::Flat,
        ShadingParam::Gouraud,
        ShadingParam::Phong,
    ] {
        session.set_params(params(0, shading, 0.0)).unwrap();
        session.render();
    }
    for (frame, shading) in [
        (3, ShadingParam::Phong),
        (7, ShadingParam::Flat),
        (5, ShadingParam::Gouraud),
    ] {
        session
            .set_params(params(frame, shading, 20.0 * frame as f32))
            .unwrap();
        let full = allocations_during(|| session.render());
        let preview = allocations_during(|| session.render_preview());
        assert_eq!(
            (full, preview),
            (0, 0),
            "frame {frame} ({shading:?}): allocations while drawing it, full and preview"
        );
    }
}
