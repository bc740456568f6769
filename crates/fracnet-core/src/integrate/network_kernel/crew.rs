//! The kernel's threads over a run of steps: started once, they each step
//! their own run of blocks whenever the calling thread hands out a step,
//! and say when they are done (the counters of `integrate/sync.rs`), so that
//! a step costs two waits instead of a thread's start and join.
//!
//! The calling thread does everything between two passes alone (the
//! breaks, the frozen atoms, the sums): while it does, the workers wait for
//! the next step and touch nothing. During a pass every thread reads the
//! same current positions and table, and writes only its own blocks' new
//! positions, velocities and sums, so the blocks' results, and every sum
//! made from them in block order, are the same on any number of threads.

use super::atom_pass::{self, Out, Pass, Sums};
use super::{Real, BLOCK};
use crate::breaking::Candidate;
use crate::integrate::sync::{wait_for, Abandon};
use crate::integrate::VectorIsa;
use std::cell::UnsafeCell;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// One step's pass, as the workers read it: the pass and where the blocks'
/// results go (each worker writes its own blocks of them).
pub(super) struct Job<T: 'static> {
    pub pass: *const Pass<'static, T>,
    pub ux: *mut T,
    pub uy: *mut T,
    pub vx: *mut T,
    pub vy: *mut T,
    pub sums: *mut Sums,
    pub isa: VectorIsa,
    pub mixed: bool,
}

impl<T: 'static> Clone for Job<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T: 'static> Copy for Job<T> {}

/// What the calling thread and the workers share over a run.
pub(super) struct Crew<T: 'static> {
    /// Steps handed out so far.
    go: AtomicUsize,
    /// The step handed out last (`None`: stop).
    job: UnsafeCell<Option<Job<T>>>,
    /// Per worker: steps it has finished.
    done: Vec<AtomicUsize>,
    /// Per worker: the bonds over d* its blocks found (fused test).
    over: Vec<Mutex<Vec<Candidate>>>,
    /// Per worker: its blocks.
    blocks: Vec<Range<usize>>,
}

// SAFETY: `job` is written by the calling thread only while every worker
// waits (before `go` rises, after every `done` has), and read by the workers
// only between the two; the pointers in it are used as `run_blocks` says.
unsafe impl<T: Send + Sync + 'static> Sync for Crew<T> {}

impl<T: Real> Crew<T> {
    /// A crew for the workers' runs of blocks `blocks` (the calling thread's
    /// own run is not among them).
    pub fn new(blocks: Vec<Range<usize>>) -> Self {
        Self {
            go: AtomicUsize::new(0),
            job: UnsafeCell::new(None),
            done: blocks.iter().map(|_| AtomicUsize::new(0)).collect(),
            over: blocks.iter().map(|_| Mutex::new(Vec::new())).collect(),
            blocks,
        }
    }

    /// The number of workers.
    pub fn workers(&self) -> usize {
        self.blocks.len()
    }

    /// Worker `w`'s loop: each step handed out, its blocks; until told to stop.
    pub fn work(&self, w: usize) {
        let _abandon = Abandon(&self.done[w]);
        let mut k = 0;
        loop {
            wait_for(&self.go, k + 1, "the network kernel's calling thread failed");
            // SAFETY: `go` reached k + 1 after `job` was written, and it is
            // not written again before this worker's `done` reaches k + 1.
            let Some(job) = (unsafe { *self.job.get() }) else {
                return;
            };
            let mut over = self.over[w].lock().unwrap_or_else(|e| e.into_inner());
            // SAFETY: the job's pointers are live for this step (`hand_out`),
            // and these blocks are this worker's alone.
            unsafe { run_blocks(&job, self.blocks[w].clone(), &mut over) };
            drop(over);
            k += 1;
            self.done[w].store(k, Ordering::Release);
        }
    }

    /// Hands out the next step's `job`, or the stop (`None`).
    ///
    /// # Safety
    /// The step before waited for ([`Crew::wait`]); the pointers of `job`
    /// live, and the workers' blocks of its arrays untouched by the caller,
    /// until [`Crew::wait`] returns.
    pub unsafe fn hand_out(&self, job: Option<Job<T>>) {
        // SAFETY: the workers wait for `go` to rise (the caller's contract).
        unsafe { *self.job.get() = job };
        self.go.fetch_add(1, Ordering::Release);
    }

    /// Waits for every worker to finish the step handed out last; their
    /// candidates into `to`, worker by worker.
    pub fn wait(&self, to: &mut Vec<Candidate>) {
        let k = self.go.load(Ordering::Relaxed);
        for (done, over) in self.done.iter().zip(&self.over) {
            wait_for(done, k, "a thread of the network kernel failed");
            to.append(&mut over.lock().unwrap_or_else(|e| e.into_inner()));
        }
    }
}

/// Runs `f` on `kernel` with a crew for the runs of blocks `runs` past the
/// first (none for one run), started once for all the steps `f` takes.
pub(super) fn with_crew<T: Real, K, R>(
    runs: &[Range<usize>],
    kernel: &mut K,
    f: impl FnOnce(&mut K, Option<&Crew<T>>) -> R,
) -> R {
    if runs.len() < 2 {
        return f(kernel, None);
    }
    let crew = Crew::new(runs[1..].to_vec());
    std::thread::scope(|scope| {
        for w in 0..crew.workers() {
            let crew = &crew;
            scope.spawn(move || crew.work(w));
        }
        // The workers fail instead of waiting on if `f` unwinds.
        let abandon = Abandon(&crew.go);
        let r = f(kernel, Some(&crew));
        // SAFETY: `f` waited for every step it handed out; the stop has no pointers.
        unsafe { crew.hand_out(None) };
        drop(abandon);
        r
    })
}

/// The blocks cut into `threads` runs of about equal work (a row, or a
/// block's kick and drift, counted as one), in order.
pub(super) fn runs_of(block_row: &[u32], threads: usize) -> Vec<Range<usize>> {
    let blocks = block_row.len() - 1;
    let work = |b: usize| (block_row[b] + b as u32) as usize;
    let total = work(blocks);
    let mut runs = Vec::with_capacity(threads);
    let mut start = 0;
    for t in 1..=threads {
        let goal = total * t / threads;
        let mut end = start;
        while end < blocks && (t == threads || work(end + 1) <= goal) {
            end += 1;
        }
        runs.push(start..end);
        start = end;
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Steps the blocks `blocks` of `job`.
///
/// # Safety
/// The job's pass and arrays live, no other thread touching these blocks of
/// the arrays meanwhile, the arrays holding every block.
pub(super) unsafe fn run_blocks<T: Real>(job: &Job<T>, blocks: Range<usize>, over: &mut Vec<Candidate>) {
    let (at, n) = (blocks.start * BLOCK, blocks.len() * BLOCK);
    // SAFETY: the caller's contract.
    let mut o = unsafe {
        Out {
            first_block: blocks.start,
            ux: std::slice::from_raw_parts_mut(job.ux.add(at), n),
            uy: std::slice::from_raw_parts_mut(job.uy.add(at), n),
            vx: std::slice::from_raw_parts_mut(job.vx.add(at), n),
            vy: std::slice::from_raw_parts_mut(job.vy.add(at), n),
            sums: std::slice::from_raw_parts_mut(job.sums.add(blocks.start), blocks.len()),
            over,
        }
    };
    // SAFETY: as above.
    atom_pass::run(job.isa, job.mixed, unsafe { &*job.pass }, &mut o);
}
