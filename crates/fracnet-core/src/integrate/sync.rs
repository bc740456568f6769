//! How the kernels' threads wait for one another: a counter each thread
//! raises as it finishes a step (or a tile's step), waited for by spinning
//! and then yielding, and set to "failed" when a thread panics so that the
//! others stop waiting and fail too.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Marks its counter as failed (`usize::MAX`) if its thread unwinds, so
/// that the threads waiting on it fail too instead of spinning.
pub(super) struct Abandon<'a>(pub(super) &'a AtomicUsize);

impl Drop for Abandon<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.store(usize::MAX, Ordering::Release);
        }
    }
}

/// Waits until `a` reaches `need`: spinning first (a step is a fraction of
/// a millisecond), then yielding the core.
pub(super) fn wait_for(a: &AtomicUsize, need: usize, failed: &str) {
    let mut spins = 0u32;
    loop {
        let v = a.load(Ordering::Acquire);
        assert!(v != usize::MAX, "{failed}");
        if v >= need {
            return;
        }
        spins += 1;
        if spins < 1 << 12 {
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
    }
}
