//! The hot loop allocates nothing per step: a longer run makes no more allocations than a
//! shorter one (a counting global allocator). Only this thread's allocations are counted: the
//! plan made before the runs leaves rayon's workers alive, and they allocate when they wake or
//! go to sleep, at times the test does not control (a process-wide count was off by 2 in about
//! one run in ten on a loaded machine).

use nalgebra::Vector2;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_planner::{Request, plan};
use shapeplan_sim::{LoopSettings, PlanReference, PlantFriction, PlantOptions, Push, simulate};
use shapeplan_trajectory::Trajectory;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // `const` initialisation and a type without `Drop`: reading it never allocates, so the
    // allocator may use it.
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far by the calling thread.
fn count_here() -> usize {
    COUNT.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: during thread teardown the slot may be gone; such allocations are not
        // the simulation's.
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn simulation_steps_do_not_allocate() {
    let sys = BallbotArms::default();
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(0.5, 0.0), 3.0).unwrap();
    let p = plan(&sys, &line, &Request::default()).unwrap();
    let reference = PlanReference::<2, 6, 8>::from_plan(&p).unwrap();
    let plant = PlantOptions {
        friction: PlantFriction::Own,
        push: Some(Push {
            force: [10.0, 0.0],
            start: 0.5,
            duration: 0.5,
        }),
        noise: Some(shapeplan_sim::Noise {
            seed: 3,
            angle_std: 1e-4,
            rate_std: 1e-3,
        }),
        initial_offset: [0.01, 0.0],
    };
    let count = |tail: f64| {
        let s = LoopSettings {
            tail,
            ..Default::default()
        };
        let before = count_here();
        let r = simulate(&sys, &sys, &reference, &plant, &s).unwrap();
        let n = count_here() - before;
        assert_eq!(r.status.as_str(), "completed");
        (n, r.samples.len())
    };
    let (short, n1) = count(0.0);
    let (long, n2) = count(1.0);
    assert_eq!(n2 - n1, 500, "1 s more at 500 Hz");
    assert_eq!(
        short, long,
        "allocations must not grow with the number of steps"
    );
}
