//! Time tiling: several leap-frog steps in one sweep of memory, and threads
//! that share a sweep by steps.
//!
//! A step sweeps the columns from left to right, and the update of column c
//! reads only columns c and c + 1 (its forward bonds) and the forces its
//! left neighbour's bonds left behind (see the parent module). So step k + 1
//! may sweep column c as soon as step k has moved column c + 1: the `depth`
//! steps of a tile run as a wavefront, step k at column p - k at stage p,
//! and each column meets all of them while it is in cache. The state
//! streams through memory once per tile instead of once per step.
//!
//! **Threads** take consecutive runs of the tile's steps (a group each): a
//! group works at column c once the group before it has finished column
//! c + 1 with its last step (a counter per group, spun on), so the threads
//! follow each other through the lattice a column or two apart, touching
//! disjoint columns. Each thread keeps its own copy of the alive masks;
//! bonds it breaks are passed down to the groups after it, which apply them
//! before they reach those columns.
//!
//! Every step does the same operations in the same order as in a plain
//! sweep, so the results are the same to the bit for any tile depth and
//! thread count (tested). A bond that step k breaks (rule `all`: found in
//! its force pass) is dead by the next stage, before step k + 1 reaches it.
//!
//! Used for rule `all` on lattices that are not periodic in x; the other
//! cases step one sweep at a time.

use super::dispatch::Real;
use super::float::Arrays;
use super::{apply_breaks, fuses_check, report, Cols, ColumnStep, Lattice, Tables, Worker};
use crate::breaking::BreakRule;
use crate::integrate::sync::{wait_for, Abandon};
use crate::integrate::{Dynamics, StepReport};
use crate::lattice::Network;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// One step of a tile.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    /// Kick of the step (dt, or dt/2 after a measurement).
    pub kick: f64,
    /// Whether the step reports its kinetic energy.
    pub want_sample: bool,
}

/// What a group of steps tells the groups after it.
#[derive(Debug, Default)]
struct Link {
    /// Columns its last step has finished (they are 0..done).
    done: AtomicUsize,
    /// Bonds broken so far in this tile by it and the groups before it.
    breaks: Mutex<Vec<u32>>,
    /// Length of `breaks`, readable without the lock.
    count: AtomicUsize,
    /// Nanoseconds its group worked and waited (when timed).
    work_ns: AtomicU64,
    wait_ns: AtomicU64,
}

/// The state arrays, shared by the groups of a tile. Each group touches only
/// the columns the wavefront order gives it (see the module header).
struct Shared<T> {
    ux: *mut T,
    uy: *mut T,
    vx: *mut T,
    vy: *mut T,
    nx: usize,
    ny: usize,
    /// Values between two columns' starts.
    stride: usize,
}

impl<T> Clone for Shared<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Shared<T> {}

// SAFETY: the pointers stay valid for the whole tile (the state outlives the
// scoped threads) and the wavefront order keeps the groups on disjoint columns.
unsafe impl<T: Send> Send for Shared<T> {}
// SAFETY: as for `Send`: no two groups hold references to the same column.
unsafe impl<T: Sync> Sync for Shared<T> {}

impl<T> Shared<T> {
    /// Columns c and c + 1 (when it exists).
    ///
    /// # Safety
    /// No other live reference may cover these columns.
    unsafe fn cols(&self, c: usize) -> Cols<'_, T> {
        let c1 = (c + 2).min(self.nx);
        let (o, n) = (c * self.stride, (c1 - c) * self.stride);
        // SAFETY: columns c..c1 lie in the arrays (c1 <= nx, each array holds
        // nx columns of `stride` values), the pointers are valid for the tile
        // (see `Send`), and the caller vouches that no other reference covers
        // these columns while the slices live.
        let [ux, uy, vx, vy] =
            [self.ux, self.uy, self.vx, self.vy].map(|p| unsafe { std::slice::from_raw_parts_mut(p.add(o), n) });
        Cols {
            c0: c,
            c1,
            ny: self.ny,
            stride: self.stride,
            ux,
            uy,
            vx,
            vy,
            left: None,
            right: None,
        }
    }
}

/// One group's part of a tile.
struct Group<'a, T> {
    /// Global index of its first step in the tile.
    first: usize,
    plans: &'a [Plan],
    workers: &'a mut [Worker<T>],
    level_sample: &'a mut [Vec<ColumnStep>],
    t: &'a mut Tables,
    /// The link of the group before it, and its own.
    before: Option<&'a Link>,
    mine: &'a Link,
    /// Whether to time its work and waits (into `mine`).
    timed: bool,
}

impl<T: Real> Group<'_, T> {
    fn run(self, s: Shared<T>, d: &Dynamics, step0: u64) {
        // If the group unwinds, the groups after it stop waiting for it
        // (and fail too) instead of spinning.
        let _abandon = Abandon(&self.mine.done);
        let (nx, n) = (s.nx, self.plans.len());
        let mut seen = 0;
        let mut found = vec![0; n];
        let start = self.timed.then(Instant::now);
        let mut waited = 0u64;
        for p in 0..nx + n - 1 {
            if let Some(before) = self.before {
                // Our first step moves column p: the group before must have
                // finished p and p + 1 (it reads p + 1 while it moves p).
                let need = (p + 2).min(nx);
                // The clock is read only when there is a wait to time.
                let wait_start = (self.timed && before.done.load(Ordering::Acquire) < need).then(Instant::now);
                wait_for(&before.done, need, "the thread before this one in the tile failed");
                if let Some(t) = wait_start {
                    waited += t.elapsed().as_nanos() as u64;
                }
                if before.count.load(Ordering::Acquire) > seen {
                    let theirs = before.breaks.lock().expect("no group panics");
                    let new = &theirs[seen..];
                    for &b in new {
                        self.t.alive[b as usize % 3][b as usize / 3] = 0;
                    }
                    // Passed on: the groups after ours read only our link.
                    let mut ours = self.mine.breaks.lock().expect("no group panics");
                    ours.extend_from_slice(new);
                    self.mine.count.store(ours.len(), Ordering::Release);
                    seen = theirs.len();
                }
            }
            for (k, (w, plan)) in self.workers.iter_mut().zip(self.plans).enumerate().take(p + 1) {
                let c = p - k;
                if c >= nx {
                    continue;
                }
                let ctx = self.t.ctx(
                    d,
                    plan.kick,
                    plan.want_sample,
                    step0 + (self.first + k) as u64,
                    fuses_check(d, plan.kick),
                    false,
                );
                // SAFETY: the wavefront keeps every other group off columns c and c + 1 now.
                let mut cols = unsafe { s.cols(c) };
                w.column_step(&ctx, &mut cols, c, &mut self.level_sample[k][c]);
            }
            // Bonds broken at this stage: dead before the next step meets them.
            let mut ours = None;
            for (w, done) in self.workers.iter().zip(found.iter_mut()) {
                for cand in &w.candidates[*done..] {
                    self.t.alive[cand.bond as usize % 3][cand.bond as usize / 3] = 0;
                    ours.get_or_insert_with(|| self.mine.breaks.lock().expect("no group panics"))
                        .push(cand.bond);
                }
                *done = w.candidates.len();
            }
            if let Some(list) = ours {
                self.mine.count.store(list.len(), Ordering::Release);
            }
            if p + 1 >= n {
                self.mine.done.store(p + 2 - n, Ordering::Release);
            }
        }
        if let Some(t) = start {
            let total = t.elapsed().as_nanos() as u64;
            self.mine.wait_ns.store(waited, Ordering::Relaxed);
            self.mine.work_ns.store(total.saturating_sub(waited), Ordering::Relaxed);
        }
    }
}

impl<T: Real> Lattice<T> {
    /// Whether [`Self::tile`] applies to runs under `d`.
    pub(super) fn tiles(&self, d: &Dynamics) -> bool {
        self.depth > 1 && d.rule == BreakRule::All && !self.t.lat.periodic_x
    }

    /// Runs the steps `plans` (at most a few dozen) in one wavefront sweep,
    /// on as many threads as the kernel has strips; one report per step.
    pub(super) fn tile(
        &mut self,
        net: &mut Network,
        a: Arrays<T>,
        step0: u64,
        d: &Dynamics,
        plans: &[Plan],
    ) -> Vec<StepReport> {
        let clock = self.phases.is_some().then(Instant::now);
        let (nx, ny, stride) = (self.t.lat.nx, self.t.lat.ny, self.t.stride);
        let depth = plans.len();
        let groups = self.workers.len().min(depth);
        while self.levels.len() < depth {
            self.levels.push(Worker::new(ny));
        }
        self.level_sample.resize(depth, Vec::new());
        for (w, ke) in self.levels.iter_mut().zip(&mut self.level_sample).take(depth) {
            for v in w.fnext.iter_mut() {
                v.fill(T::ZERO);
            }
            w.candidates.clear();
            ke.resize(nx, ColumnStep::default());
        }
        self.group_tables.truncate(groups - 1);
        while self.group_tables.len() < groups - 1 {
            self.group_tables.push(self.t.clone());
        }
        for t in &mut self.group_tables {
            for (a, b) in t.alive.iter_mut().zip(&self.t.alive) {
                a.copy_from_slice(b);
            }
        }
        let links: Vec<Link> = (0..groups).map(|_| Link::default()).collect();
        let [ux, uy, vx, vy] = a;
        // The groups build slices of nx * stride values from these pointers:
        // a state of another size must stop here, not be read out of bounds.
        assert!(
            [ux.len(), uy.len(), vx.len(), vy.len()]
                .iter()
                .all(|&l| l == nx * stride),
            "a state of {} atoms handed to the kernel of a {nx} x {ny} lattice",
            ux.len()
        );
        let shared = Shared {
            ux: ux.as_mut_ptr(),
            uy: uy.as_mut_ptr(),
            vx: vx.as_mut_ptr(),
            vy: vy.as_mut_ptr(),
            nx,
            ny,
            stride,
        };
        let setup_end = {
            // Steps split as evenly as they go, earlier groups taking the extra ones.
            let mut parts = Vec::with_capacity(groups);
            let (mut workers, mut kes) = (&mut self.levels[..depth], &mut self.level_sample[..depth]);
            let mut tables = std::iter::once(&mut self.t).chain(self.group_tables.iter_mut());
            let mut first = 0;
            for g in 0..groups {
                let n = depth / groups + usize::from(g < depth % groups);
                let (w, rest) = std::mem::take(&mut workers).split_at_mut(n);
                workers = rest;
                let (k, rest) = std::mem::take(&mut kes).split_at_mut(n);
                kes = rest;
                parts.push(Group {
                    first,
                    plans: &plans[first..first + n],
                    workers: w,
                    level_sample: k,
                    t: tables.next().expect("a table per group"),
                    before: g.checked_sub(1).map(|b| &links[b]),
                    mine: &links[g],
                    timed: clock.is_some(),
                });
                first += n;
            }
            let mut parts = parts.into_iter();
            let lead = parts.next().expect("at least one group");
            // When timed: the end of the set-up.
            let setup_end = clock.map(|t| t.elapsed());
            if groups == 1 {
                lead.run(shared, d, step0);
            } else {
                std::thread::scope(|scope| {
                    for part in parts {
                        scope.spawn(move || part.run(shared, d, step0));
                    }
                    lead.run(shared, d, step0);
                });
            }
            setup_end
        };
        let parallel_end = clock.map(|t| t.elapsed());
        let mut reports = Vec::with_capacity(depth);
        for (k, plan) in plans.iter().enumerate() {
            self.candidates.append(&mut self.levels[k].candidates);
            let (broken, energy) = apply_breaks(&mut self.t.alive, net, &mut self.candidates, d, &mut self.scratch);
            reports.push(report(broken, energy, plan.want_sample, &self.level_sample[k]));
        }
        if let (Some(t), Some(ph), Some(a), Some(b)) = (clock, self.phases.as_mut(), setup_end, parallel_end) {
            let end = t.elapsed();
            ph.tiles += 1;
            ph.setup += a.as_secs_f64();
            ph.parallel += (b - a).as_secs_f64();
            ph.serial += (end - b).as_secs_f64();
            ph.work.resize(groups.max(ph.work.len()), 0.0);
            ph.wait.resize(groups.max(ph.wait.len()), 0.0);
            for (g, l) in links.iter().enumerate() {
                ph.work[g] += l.work_ns.load(Ordering::Relaxed) as f64 * 1e-9;
                ph.wait[g] += l.wait_ns.load(Ordering::Relaxed) as f64 * 1e-9;
            }
        }
        reports
    }
}
