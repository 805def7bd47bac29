//! The engine allocates nothing while acting: a counting global allocator watches every fetch
//! scenario run from the first step to the empty agenda.
// A global allocator is `unsafe impl` by definition; it only counts and defers to the system's.
#![allow(unsafe_code)]

use domains::fetch::sim::{FetchWorld, SCENARIOS};
use domains::fetch::Domain as Fetch;
use rae_core::acting::sim::Sim;
use rae_core::Rae;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static WATCHING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    WATCHING.with(|w| w.set(true));
    f();
    WATCHING.with(|w| w.set(false));
    COUNT.with(Cell::get)
}

#[test]
fn the_counter_sees_an_allocation() {
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);
}

#[test]
fn acting_on_every_fetch_scenario_allocates_nothing() {
    for s in SCENARIOS {
        let mut rae: Rae<Fetch, 4, 16> = Rae::new(s.initial_state());
        let mut sim: Sim<'_, Fetch, FetchWorld> = Sim::new(s.world(), s.script()).unwrap();
        let mut ticks = 0;
        let n = allocations(|| ticks = sim.run(&mut rae, &mut (), 200));
        assert!(ticks > 0 || s.name == "unaddressed", "{} ran", s.name);
        assert!(rae.is_idle(), "{} finished", s.name);
        assert_eq!(n, 0, "scenario {} allocated {n} times while acting", s.name);
    }
}

#[test]
fn acting_on_every_door_scenario_allocates_nothing() {
    use domains::door::sim::{DoorWorld, SCENARIOS};
    use domains::door::Domain as Door;
    for s in SCENARIOS {
        let mut rae: Rae<Door, 4, 16> = Rae::new(Default::default());
        let mut sim: Sim<'_, Door, DoorWorld> = Sim::new(s.world(), s.script()).unwrap();
        let n = allocations(|| {
            sim.run(&mut rae, &mut (), 200);
        });
        assert!(rae.is_idle(), "{} finished", s.name);
        assert_eq!(n, 0, "scenario {} allocated {n} times while acting", s.name);
    }
}
