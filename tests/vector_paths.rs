//! The one-pass column step of each vector path (AVX-512, AVX2) against the
//! four sweeps of the same instruction set, to the bit: every tail of the
//! registers, damping, both breaking rules, jumps and ramps, a periodic
//! lattice and time tiles.

use approx::assert_relative_eq;
use fracnet::config::{Config, KernelChoice};
use fracnet::integrate::Simd;
use fracnet::measure::Row;

mod common;
use common::skipped;

#[test]
fn the_one_pass_column_step_keeps_every_bit_of_the_four_sweeps() {
    // The one pass is vector code, AVX-512 and AVX2; where the CPU lacks an
    // instruction set neither of its paths exists and asking for its sweeps
    // is the one clear error.
    for (one, sweeps) in [(Simd::Avx512, Simd::Avx512Sweeps), (Simd::Avx2, Simd::Avx2Sweeps)] {
        match sweeps.resolve(None) {
            Ok(_) => one_pass_keeps_the_bits_of_the_sweeps(one, sweeps),
            Err(e) => {
                assert!(e.to_string().contains("dynamics.simd"), "{e}");
                skipped(one, "the one pass keeps the four sweeps' bits");
            }
        }
    }
}

/// The one pass `one` against the sweeps `sweeps` of the same instruction set.
fn one_pass_keeps_the_bits_of_the_sweeps(one: Simd, sweeps: Simd) {
    use fracnet::breaking::BreakRule;
    use fracnet::integrate::Precision;
    use fracnet::protocol::StrainMode;
    let mut broke = 0;
    // Columns of 16 k - 1, 16 k, 16 k + 1 atoms and short ones (every tail of
    // the 8- and 16-lane registers, the extra register of partner rows),
    // damped rows 0 to 3, one and three damped side columns, all precisions,
    // both breaking rules, jumps and ramps, a periodic lattice (its last
    // column's partners are column 0's) and time tiles (a column at a time).
    for (i, &(ny, rows, cols, precision)) in [
        (31, 1, 1, Precision::F32),
        (32, 1, 1, Precision::F32),
        (33, 2, 3, Precision::F32),
        (47, 0, 1, Precision::F64),
        (48, 1, 3, Precision::F64),
        (49, 3, 1, Precision::Mixed),
        (8, 1, 1, Precision::F64),
        (17, 1, 2, Precision::F32),
    ]
    .iter()
    .enumerate()
    {
        let mut cfg = Config::scene("quick").unwrap();
        cfg.lattice.nx = 40;
        cfg.lattice.ny = ny;
        cfg.lattice.notch = ny / 4;
        cfg.lattice.porosity = 0.1;
        cfg.lattice.damped_rows = rows;
        cfg.lattice.damped_columns = cols;
        cfg.seed = i as u64;
        // Jumps of 0.045 (both clamps) or 0.09 (the top one), under d* - d.
        cfg.strain.increment = 0.09 / (ny - 1) as f64;
        cfg.strain.steps_between = 300;
        cfg.strain.ramp = i % 3 == 2;
        cfg.strain.mode = if i % 4 == 3 {
            StrainMode::Top
        } else {
            StrainMode::Boundary
        };
        cfg.dynamics.breaking = if i % 2 == 1 { BreakRule::Lammps } else { BreakRule::All };
        cfg.dynamics.precision = precision;
        cfg.dynamics.kernel = KernelChoice::Lattice;
        cfg.dynamics.threads = 1;
        cfg.lattice.periodic_x = i == 4;
        cfg.dynamics.time_tile = if i == 2 { 8 } else { 1 };
        let run = |simd: Simd| {
            let mut cfg = cfg.clone();
            cfg.dynamics.simd = simd;
            let mut s = fracnet::build::simulation(&cfg).unwrap();
            let rows: Vec<Row> = (0..12).map(|_| s.strain_step().unwrap()).collect();
            (s.state().clone(), rows)
        };
        let (one_state, one_rows) = run(one);
        let (sweeps_state, sweep_rows) = run(sweeps);
        let case = format!(
            "{}: ny {ny}, damped rows {rows}, columns {cols}, {precision:?}, case {i}",
            one.name()
        );
        assert!(
            one_state == sweeps_state,
            "{case}: the one pass moved the atoms differently"
        );
        for (a, b) in one_rows.iter().zip(&sweep_rows) {
            // The sampled v^2 is summed in another order (one sum per column
            // instead of one per damping band): a few ulps of the mean.
            assert_relative_eq!(a.kinetic_energy_mean, b.kinetic_energy_mean, max_relative = 1e-14);
            let same = |r: &Row| {
                let mut r = r.clone();
                (r.kinetic_energy_mean, r.t_star_mean) = (0.0, 0.0);
                format!("{r:?}")
            };
            assert_eq!(same(a), same(b), "{case}");
        }
        broke += one_rows.last().unwrap().broken_total;
    }
    assert!(
        broke > 0,
        "{}: no bond broke: the breaking check inside the pass was not met",
        one.name()
    );
}
