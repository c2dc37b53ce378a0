//! The integrator's inner loop does not allocate: a run with a no-op observer makes no heap
//! allocation at all, however many steps and events it takes (counted by a global
//! allocator wrapper in this test binary, per thread: the test harness and the other tests
//! run on other threads and allocate meanwhile).

use nalgebra::SVector;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the allocator also runs while a thread's locals are torn down.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce() -> Stats) -> (usize, Stats) {
    let before = allocations();
    let stats = f();
    (allocations() - before, stats)
}

#[test]
fn integration_with_events_fundamental_matrix_and_sensitivities_does_not_allocate() {
    let p = Params::leine2002();
    let ss = Filippov::exact(StickSlip {
        params: p,
        omega: 1.0,
    });
    let (n, stats) = allocations_during(|| {
        integrate(
            &ss,
            0.0,
            SVector::from([0.0, 0.5]),
            200.0,
            &Options::default(),
            &mut NoObserver,
        )
        .unwrap()
        .stats
    });
    assert!(stats.steps > 1000 && stats.events > 10, "{stats:?}");
    assert_eq!(n, 0, "{n} allocations in {stats:?}");

    let full = Filippov::exact(FullStationary {
        params: p,
        omega: 5.0,
    });
    let z0 = SVector::from([0.9, 0.0, 0.0, -2.0, 0.0, 0.0]);
    let (n, stats) = allocations_during(|| {
        integrate(&full, 0.0, z0, 20.0, &Options::default(), &mut NoObserver)
            .unwrap()
            .stats
    });
    assert!(stats.events > 0, "{stats:?}");
    assert_eq!(n, 0, "{n} allocations in {stats:?}");

    // With parameter sensitivities carried too (their columns live in fixed arrays): one
    // column (the stepper sized for it, as for the ω column of shooting) and three (the
    // stepper with room for eight).
    for list in ["omega", "omega,mu_b,T0"] {
        let set = ParamSet::parse(list).unwrap();
        let (n, stats) = allocations_during(|| {
            integrate_with_sensitivity(
                &full,
                0.0,
                z0,
                20.0,
                &Options::default(),
                &set,
                &mut NoObserver,
            )
            .unwrap()
            .stats
        });
        assert!(stats.events > 0, "{stats:?}");
        assert_eq!(
            n, 0,
            "{n} allocations with sensitivities {list} in {stats:?}"
        );
    }
}
