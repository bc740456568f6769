//! One step of the whole lattice: the strips swept side by side on the
//! thread pool (halos of their edge columns taken before the step), the
//! bonds across strip edges checked after, and the step's report summed in
//! column order, so the bits do not depend on the thread count.

use super::*;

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
        let (ny, stride) = (self.t.lat.ny, self.t.stride);
        // Column c's atoms in the arrays.
        let col = |c: usize| c * stride..c * stride + ny;
        let ctx = self.t.ctx(
            d,
            kick,
            want_sample,
            step,
            fuses_check(d, kick),
            d.rule == BreakRule::Lammps,
        );
        let [sux, suy, svx, svy] = a;
        let strips = self.workers.len();
        // Halos: the positions of each strip's neighbour columns before the step.
        for (k, h) in self.halos.iter_mut().enumerate() {
            let (c0, c1) = (self.bounds[k], self.bounds[k + 1]);
            if c0 > 0 {
                h[0].copy_from_slice(&sux[col(c0 - 1)]);
                h[1].copy_from_slice(&suy[col(c0 - 1)]);
            }
            if c1 < self.t.lat.nx {
                h[2].copy_from_slice(&sux[col(c1)]);
                h[3].copy_from_slice(&suy[col(c1)]);
            }
        }
        {
            let mut jobs = Vec::with_capacity(strips);
            let (mut ux, mut uy, mut vx, mut vy) = (&mut sux[..], &mut suy[..], &mut svx[..], &mut svy[..]);
            let mut ke = &mut self.column_sample[..];
            for (k, (w, h)) in self.workers.iter_mut().zip(&self.halos).enumerate() {
                let (c0, c1) = (self.bounds[k], self.bounds[k + 1]);
                let len = (c1 - c0) * stride;
                let (a, rest) = std::mem::take(&mut ux).split_at_mut(len);
                ux = rest;
                let (b, rest) = std::mem::take(&mut uy).split_at_mut(len);
                uy = rest;
                let (e, rest) = std::mem::take(&mut vx).split_at_mut(len);
                vx = rest;
                let (f, rest) = std::mem::take(&mut vy).split_at_mut(len);
                vy = rest;
                let (kk, rest) = std::mem::take(&mut ke).split_at_mut(c1 - c0);
                ke = rest;
                jobs.push((w, c0, c1, a, b, e, f, kk, h));
            }
            type Job<'a, T> = (
                &'a mut Worker<T>,
                usize,
                usize,
                &'a mut [T],
                &'a mut [T],
                &'a mut [T],
                &'a mut [T],
                &'a mut [ColumnStep],
                &'a [Vec<T>; 4],
            );
            let run = |(w, c0, c1, ux, uy, vx, vy, ke, h): Job<T>| {
                let cols = Cols {
                    c0,
                    c1,
                    ny,
                    stride,
                    ux,
                    uy,
                    vx,
                    vy,
                    left: (c0 > 0).then(|| [&h[0][..], &h[1][..]]),
                    right: (c1 < ctx.t.lat.nx).then(|| [&h[2][..], &h[3][..]]),
                };
                w.sweep(&ctx, cols, ke);
            };
            match &self.pool {
                Some(pool) => pool.install(|| jobs.into_par_iter().for_each(run)),
                None => jobs.into_iter().for_each(run),
            }
        }
        // Bonds across strip edges: both columns have moved now.
        for k in (1..strips).filter(|_| ctx.lagged_check) {
            let c = self.bounds[k];
            let (own, next) = ([&sux[col(c - 1)], &suy[col(c - 1)]], [&sux[col(c)], &suy[col(c)]]);
            check_column(&ctx, c - 1, own, Some(next), &[1, 2], &mut self.candidates);
        }
        for w in self.workers.iter_mut() {
            self.candidates.append(&mut w.candidates);
        }
        let (broken, energy) = apply_breaks(&mut self.t.alive, net, &mut self.candidates, d, &mut self.scratch);
        report(broken, energy, want_sample, &self.column_sample)
    }
}

/// The report of a step from its bonds broken (and their `energy`) and its
/// columns' measurements, summed in column order whatever the thread count.
pub(super) fn report(broken: Vec<u32>, energy: f64, want_sample: bool, columns: &[ColumnStep]) -> StepReport {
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
