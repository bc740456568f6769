//! Steps of the whole lattice at one step per sweep: the strips swept side
//! by side, one thread each, on threads that stay for the whole run of
//! steps. Between two steps all threads meet: the first thread alone does
//! the step's serial part (the halos of the next step, the bonds across
//! strip edges, the breaks, the report summed in column order) while the
//! others wait, spinning, for the next step. So a step costs its work and two
//! hand-overs between cores, not a thread pool's wake-up and sleep; and the
//! bits do not depend on the thread count.

use super::time_tiling::Plan;
use super::*;
use crate::integrate::sync::{wait_for, Abandon};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, RwLock};
use std::time::Instant;

/// What one strip's thread works on: its columns of the state, its work
/// space, its columns' measurements and its halos.
struct StripState<'a, T> {
    w: &'a mut Worker<T>,
    /// Its columns `c0..c1`.
    c0: usize,
    c1: usize,
    /// ux, uy, vx, vy of its columns.
    a: [&'a mut [T]; 4],
    /// What each of its columns measured in the last step.
    ke: &'a mut [ColumnStep],
    /// x and y of the column left of it, then of the column right of it,
    /// before the step.
    halo: &'a mut [Vec<T>; 4],
}

impl<T: Real> StripState<'_, T> {
    /// One step of the strip.
    fn sweep(&mut self, ctx: &Ctx, stride: usize) {
        let (nx, ny) = (ctx.t.lat.nx, ctx.t.lat.ny);
        let StripState {
            w,
            c0,
            c1,
            a: [ux, uy, vx, vy],
            ke,
            halo,
        } = self;
        let cols = Cols {
            c0: *c0,
            c1: *c1,
            ny,
            stride,
            ux,
            uy,
            vx,
            vy,
            left: (*c0 > 0).then(|| [&halo[0][..], &halo[1][..]]),
            right: (*c1 < nx).then(|| [&halo[2][..], &halo[3][..]]),
        };
        w.sweep(ctx, cols, ke);
    }
}

/// How far the run has got: the steps the first thread has released, and
/// those each strip's thread has finished (`usize::MAX` once a thread has
/// failed, so that no other one waits for it forever).
struct Progress {
    released: AtomicUsize,
    finished: Vec<AtomicUsize>,
    /// Per strip's thread after the first, when timed: nanoseconds in its
    /// sweeps, and waiting for the steps to be released.
    work_ns: Vec<AtomicU64>,
    wait_ns: Vec<AtomicU64>,
}

/// Nanoseconds from `a` to `b`, when timed.
fn ns(a: Option<Instant>, b: Option<Instant>) -> u64 {
    a.zip(b).map_or(0, |(a, b)| (b - a).as_nanos() as u64)
}

impl<T: Real> Lattice<T> {
    /// One step of the arrays `a` (ux, uy, vx, vy) from integer time `step`.
    pub(super) fn step_arrays(
        &mut self,
        net: &mut Network,
        a: Arrays<T>,
        step: u64,
        d: &Dynamics,
        kick: f64,
        want_sample: bool,
    ) -> StepReport {
        let mut out = None;
        self.run_strips(net, a, step, d, &[Plan { kick, want_sample }], |r| out = Some(r));
        out.expect("one report per step")
    }

    /// The steps `plans` of the arrays `a` from integer time `step0`, one
    /// sweep each, the strips on threads of their own for all of them; each
    /// step's report to `emit`, in order.
    pub(super) fn run_strips(
        &mut self,
        net: &mut Network,
        a: Arrays<T>,
        step0: u64,
        d: &Dynamics,
        plans: &[Plan],
        mut emit: impl FnMut(StepReport),
    ) {
        let timed = self.phases.is_some();
        let now = || timed.then(Instant::now);
        let start = now();
        let (ny, stride) = (self.t.lat.ny, self.t.stride);
        let Lattice {
            t,
            bounds,
            workers,
            halos,
            column_sample,
            candidates,
            scratch,
            phases,
            ..
        } = self;
        let strips: Vec<Mutex<StripState<T>>> = {
            let mut a = a;
            let mut ke = &mut column_sample[..];
            let mut states = Vec::with_capacity(workers.len());
            for (k, (w, halo)) in workers.iter_mut().zip(halos.iter_mut()).enumerate() {
                let (c0, c1) = (bounds[k], bounds[k + 1]);
                let own = a.each_mut().map(|x| {
                    let (own, rest) = std::mem::take(x).split_at_mut((c1 - c0) * stride);
                    *x = rest;
                    own
                });
                let (kk, rest) = std::mem::take(&mut ke).split_at_mut(c1 - c0);
                ke = rest;
                states.push(StripState {
                    w,
                    c0,
                    c1,
                    a: own,
                    ke: kk,
                    halo,
                });
            }
            // The halos of the first step.
            take_halos(&mut states.iter_mut().collect::<Vec<_>>(), ny, stride);
            states.into_iter().map(Mutex::new).collect()
        };
        let tables = RwLock::new(t);
        let progress = Progress {
            released: AtomicUsize::new(0),
            finished: strips.iter().map(|_| AtomicUsize::new(0)).collect(),
            work_ns: strips.iter().map(|_| AtomicU64::new(0)).collect(),
            wait_ns: strips.iter().map(|_| AtomicU64::new(0)).collect(),
        };
        // The first thread's times, when timed (ns): set-up, the threads'
        // part and the serial part of every step, its work and its waits.
        let (mut setup, mut parallel, mut serial, mut work, mut wait) = (0, 0, 0, 0, 0);
        let sweep = |k: usize, j: usize| {
            let t = tables.read().expect("no strip's thread panics holding the tables");
            let ctx = step_ctx(&t, d, plans[j], step0 + j as u64);
            strips[k]
                .lock()
                .expect("no strip's thread panics in its sweep")
                .sweep(&ctx, stride);
        };
        std::thread::scope(|scope| {
            for k in 1..strips.len() {
                let (progress, sweep) = (&progress, &sweep);
                scope.spawn(move || {
                    let _abandon = Abandon(&progress.finished[k]);
                    let (mut work, mut wait) = (0, 0);
                    for j in 0..plans.len() {
                        let t0 = now();
                        wait_for(&progress.released, j + 1, "the run's first thread failed");
                        let t1 = now();
                        sweep(k, j);
                        (wait, work) = (wait + ns(t0, t1), work + ns(t1, now()));
                        progress.finished[k].store(j + 1, Ordering::Release);
                    }
                    progress.work_ns[k].store(work, Ordering::Relaxed);
                    progress.wait_ns[k].store(wait, Ordering::Relaxed);
                });
            }
            let _abandon = Abandon(&progress.released);
            setup = ns(start, now());
            for (j, p) in plans.iter().enumerate() {
                let t0 = now();
                progress.released.store(j + 1, Ordering::Release);
                sweep(0, j);
                let t1 = now();
                for f in &progress.finished[1..] {
                    wait_for(f, j + 1, "a strip's thread failed");
                }
                let t2 = now();
                // The tables first, then the strips, in the order each sweep takes them.
                let mut t = tables.write().expect("every strip's thread is waiting");
                let mut s: Vec<MutexGuard<StripState<T>>> = strips
                    .iter()
                    .map(|s| s.lock().expect("every strip's thread is waiting"))
                    .collect();
                // The next step's halos: both columns of each edge have moved now.
                take_halos(&mut s, ny, stride);
                // Bonds across strip edges, from those copies.
                let ctx = step_ctx(&t, d, *p, step0 + j as u64);
                for e in s.windows(2).filter(|_| ctx.lagged_check) {
                    let (l, r) = (&e[0], &e[1]);
                    let (own, next) = ([&r.halo[0][..], &r.halo[1][..]], [&l.halo[2][..], &l.halo[3][..]]);
                    check_column(&ctx, r.c0 - 1, own, Some(next), &[1, 2], candidates);
                }
                for st in s.iter_mut() {
                    candidates.append(&mut st.w.candidates);
                }
                let (broken, energy) = apply_breaks(&mut t.alive, net, candidates, d, scratch);
                emit(report(
                    broken,
                    energy,
                    p.want_sample,
                    s.iter().flat_map(|st| st.ke.iter()),
                ));
                (work, wait) = (work + ns(t0, t1), wait + ns(t1, t2));
                (parallel, serial) = (parallel + ns(t0, t2), serial + ns(t2, now()));
            }
        });
        if let Some(ph) = phases.as_mut() {
            let secs = |ns: u64| ns as f64 * 1e-9;
            ph.steps += plans.len() as u64;
            ph.setup += secs(setup);
            ph.parallel += secs(parallel);
            ph.serial += secs(serial);
            let n = strips.len();
            ph.work.resize(n.max(ph.work.len()), 0.0);
            ph.wait.resize(n.max(ph.wait.len()), 0.0);
            ph.work[0] += secs(work);
            ph.wait[0] += secs(wait);
            for k in 1..n {
                ph.work[k] += secs(progress.work_ns[k].load(Ordering::Relaxed));
                ph.wait[k] += secs(progress.wait_ns[k].load(Ordering::Relaxed));
            }
        }
    }
}

/// Each strip's halos from its neighbours' edge columns as they are now:
/// the left neighbour's last column, the right neighbour's first.
fn take_halos<'a, T: Copy + 'a, S>(s: &mut [S], ny: usize, stride: usize)
where
    S: std::ops::DerefMut<Target = StripState<'a, T>>,
{
    for k in 1..s.len() {
        let (before, after) = s.split_at_mut(k);
        let (l, r) = (&mut *before[k - 1], &mut *after[0]);
        let last = (l.c1 - l.c0 - 1) * stride;
        for x in 0..2 {
            r.halo[x].copy_from_slice(&l.a[x][last..last + ny]);
            l.halo[2 + x].copy_from_slice(&r.a[x][..ny]);
        }
    }
}

/// The inputs of a step of `plan` at integer time `step`.
fn step_ctx<'a>(t: &'a Tables, d: &'a Dynamics, plan: Plan, step: u64) -> Ctx<'a> {
    t.ctx(
        d,
        plan.kick,
        plan.want_sample,
        step,
        fuses_check(d, plan.kick),
        d.rule == BreakRule::Lammps,
    )
}

/// The report of a step from its bonds broken (and their `energy`) and its
/// columns' measurements, summed in column order whatever the thread count.
pub(super) fn report<'a>(
    broken: Vec<u32>,
    energy: f64,
    want_sample: bool,
    columns: impl IntoIterator<Item = &'a ColumnStep>,
) -> StepReport {
    let (mut sample, mut flows) = (Sample::default(), EnergyFlows::default());
    for c in columns {
        sample += c.sample;
        flows += c.flows;
    }
    sample.kinetic_energy *= 0.5;
    flows.breaking = energy;
    StepReport {
        broken,
        sample: want_sample.then_some(sample),
        flows,
    }
}

/// The arrays again, for a shorter borrow.
pub(super) fn reborrow<'b, T>(a: &'b mut Arrays<'_, T>) -> Arrays<'b, T> {
    let [u, v, w, x] = a;
    [&mut **u, &mut **v, &mut **w, &mut **x]
}
