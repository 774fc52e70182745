//! No heap allocation per evaluation on the search path: a counting global
//! allocator (this binary's own) around `FrequencyModel::evaluate_with`
//! (what `optimize`'s problem calls) and `evaluate`, for the paper design
//! and random designs, many of them with P < 1 points.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use suspension::frequency::fast::Needs;
use suspension::samples::random_designs;
use suspension::{Blend, Design, FrequencyGrid, FrequencyModel, Road, Vehicle};

struct Counting;

thread_local! {
    /// Whether this thread counts, and its count.
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // try_with: the thread's locals may be gone while it exits.
    let _ = ARMED.try_with(|a| {
        if a.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    COUNT.with(|c| c.get())
}

#[test]
fn the_counter_counts() {
    // The test would pass vacuously if the allocator were not in use.
    let n = allocations(|| {
        std::hint::black_box(vec![1.0f64; 10]);
    });
    assert_eq!(n, 1);
}

#[test]
fn evaluations_do_not_allocate() {
    let search = Needs {
        means: false,
        blend: true,
        traditional: false,
        comfort: false,
    };
    let mut designs = random_designs(60, 29);
    designs.push(Design::paper());
    for blend in [Blend::Velocity, Blend::Displacement, Blend::None] {
        let model = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        // Warm-up outside the count (the CPU feature detection's cache).
        model.evaluate(&Design::paper()).unwrap();
        let mut blended = 0;
        let n = allocations(|| {
            for d in &designs {
                for needs in [search, Needs::ALL] {
                    let m = model.evaluate_with(d, needs).unwrap();
                    blended += usize::from(m.hvrs != m.hvrs_linear);
                }
            }
        });
        assert_eq!(n, 0, "{blend:?}: {n} allocations");
        if blend != Blend::None {
            // The count covers the blend's blocks, not only P = 1 designs.
            assert!(blended > 20, "{blend:?}: {blended}");
        }
    }
}

#[test]
fn the_generic_path_does_allocate() {
    // What the test guards against: the previous path allocated per design.
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    model.evaluate(&d).unwrap();
    let n = allocations(|| {
        model.evaluate_with_sets(&d, Needs::ALL).unwrap();
    });
    assert!(n > 0);
}
