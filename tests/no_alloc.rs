//! Zero heap allocations in every generated kernel (a counting global allocator).
//!
//! Only the test's own thread is counted while it calls the kernels: the test harness's main
//! thread allocates at times of its own (it made this test flaky when every thread counted).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Set on the thread whose allocations are counted (const-initialised: reading it does not
    /// allocate).
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTED.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn arm_kernels_do_not_allocate() {
    // Buffers sized for the largest arm, allocated before counting starts.
    let mut q = [0.3f64; 32];
    let qd = [0.2f64; 32];
    let qdd = [0.1f64; 32];
    let mut out = [0.0f64; 32 * 32];
    let mut p = [0.0; 3];
    let mut r = [0.0; 9];
    let pairs = coopdyn_generated::PAIRS;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTED.with(|c| c.set(true));
    let mut calls = 0;
    for pair in pairs {
        let kernels = pair.kernels();
        for i in 0..pair.model().arms.len() {
            let arm = kernels.arm(i).expect("every arm of the model has kernels");
            let n = arm.dof();
            for k in 0..100 {
                q[k % n] += 0.01;
                arm.tip_pose(&q[..n], &mut p, &mut r).unwrap();
                arm.jacobian(&q[..n], &mut out[..6 * n]).unwrap();
                arm.jacobian_dot_qd(&q[..n], &qd[..n], &mut out[..6])
                    .unwrap();
                arm.mass_matrix(&q[..n], &mut out[..n * n]).unwrap();
                arm.bias(&q[..n], &qd[..n], &mut out[..n]).unwrap();
                arm.inverse_dynamics(&q[..n], &qd[..n], &qdd[..n], &mut out[..n])
                    .unwrap();
                calls += 6;
            }
        }
    }
    COUNTED.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(calls > 0);
    assert_eq!(
        after - before,
        0,
        "{} heap allocations in {calls} kernel calls",
        after - before
    );
}
