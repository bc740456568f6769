//! What a column's pass is given and gives back (its constants, its strip
//! of columns, its results), and the lane masks of a column's end registers
//! (the clamp rows, the damped rows and the rows past the column), worked
//! out once per shape of column.

use super::registers::lanes_of;

/// Which rows the damping acts on.
#[derive(Clone, Copy, Debug)]
pub(in crate::integrate::lattice_kernel) enum Damped {
    /// Every mobile row (a damped column).
    All,
    /// The `n` mobile rows next to each clamp.
    Rows(usize),
}

/// The step's constants.
#[derive(Clone, Copy, Debug)]
pub(in crate::integrate::lattice_kernel) struct Params {
    pub alpha: f64,
    /// Squared breaking length when the breaking check is fused in the pass.
    pub lim2: Option<f64>,
    pub gamma: f64,
    pub damped: Damped,
    pub kick: f64,
    pub dt: f64,
    /// Whether to sum the full-step v^2.
    pub sample: bool,
}

impl Params {
    /// These constants for a column damped on every row (`Damped::All`)
    /// when `damped_column`, else as they are.
    pub(in crate::integrate::lattice_kernel) fn for_column(&self, damped_column: bool) -> Params {
        Params {
            damped: if damped_column { Damped::All } else { self.damped },
            ..*self
        }
    }
}

/// What a column's step measured.
#[derive(Clone, Copy, Debug, Default)]
pub(in crate::integrate::lattice_kernel) struct Out {
    /// Sum of the full-step |v|^2 of the mobile rows (when sampled).
    pub v2: f64,
    /// Energy the damping took, as `EnergyFlows::damping` counts it.
    pub damping: f64,
    /// The y forces on rows 0 and ny - 1 (the clamps).
    pub clamp_fy: [f64; 2],
}

/// Columns `c0..c0 + n` of a lattice of `nx` for [`sweep`](super::column_pass::sweep), with the
/// column after the last when the lattice has one.
pub(in crate::integrate::lattice_kernel) struct Strip<'a, T> {
    /// Global index of the strip's first column.
    pub c0: usize,
    /// Columns of the lattice.
    pub nx: usize,
    /// Rows per column.
    pub ny: usize,
    /// Values between two columns' starts in `u` and `v`.
    pub stride: usize,
    /// Displacements (x, y) of every column, moved by the step:
    /// `(n - 1) stride + ny` values from the first's row 0.
    pub u: [&'a mut [T]; 2],
    /// Velocities (x, y), kicked by the step, as `u`.
    pub v: [&'a mut [T]; 2],
    /// Displacements (x, y) of the column after the last, when the lattice
    /// has one (column c0 + n, or column 0 after the last of a periodic one).
    pub right: Option<[&'a [T]; 2]>,
    /// Alive masks of the three directions, `ny` per column of the lattice.
    pub alive: [&'a [u8]; 3],
    /// Whether each column of the lattice is damped on every row.
    pub damped_column: &'a [bool],
    /// The two force buffers a column's step passes on (`ny` each): the first
    /// holds the strip's first column's incoming forces.
    pub f: [[&'a mut [T]; 2]; 2],
}

/// The lane masks of one register of rows `k..k + N`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Masks {
    /// Rows of the column.
    pub(super) rows: u32,
    /// Owners of a bond within the column (rows < ny - 1).
    pub(super) chain: u32,
    /// Owners of a +30 deg bond (rows < ny - s1).
    pub(super) up: u32,
    /// Owners of a -30 deg bond (rows >= s2).
    pub(super) down: u32,
    /// Partner rows (k - s2 + lane) that get a +30 deg bond: owner k - 1 + lane valid.
    pub(super) up_partner: u32,
    /// Partner rows in the column: the lanes of `fnext` stored.
    pub(super) partner: u32,
    /// Mobile rows (not the clamps).
    pub(super) mobile: u32,
    /// Damped mobile rows.
    pub(super) damped: u32,
}

impl Masks {
    /// The masks of the register of `n_lanes` lanes at row `k`.
    pub(super) fn at(n_lanes: usize, k: usize, ny: usize, s1: usize, damped: [(usize, usize); 2]) -> Masks {
        let lo = |n: usize| lanes_of(n_lanes, n, k);
        let s2 = 1 - s1;
        let between = |a: usize, b: usize| lo(b) & !lo(a);
        Masks {
            rows: lo(ny),
            chain: lo(ny - 1),
            up: lo(ny - s1),
            down: between(s2, ny),
            up_partner: between(1, ny - s1 + 1),
            partner: between(s2, ny + s2),
            mobile: between(1, ny - 1),
            damped: between(damped[0].0, damped[0].1) | between(damped[1].0, damped[1].1),
        }
    }
}

/// The registers of a column that are not interior ones (a clamp row, a
/// damped row, or rows past the column in them), with their masks, in the
/// order of their rows: each column's share of the lane masks, worked out
/// once per shape instead of at every column.
#[derive(Clone, Debug, PartialEq)]
pub(in crate::integrate::lattice_kernel) struct Ends {
    /// Lanes per register.
    pub(super) n_lanes: usize,
    /// Rows, `s1`, damped row ranges: what the masks depend on.
    pub(super) key: (usize, usize, [(usize, usize); 2]),
    /// First row of each end register, and its masks.
    pub(super) regs: Vec<(usize, Masks)>,
}

impl Ends {
    pub(super) fn new(n_lanes: usize, ny: usize, s1: usize, damped: [(usize, usize); 2]) -> Ends {
        // Registers with every row in the column and mobile, none damped.
        let interior = |k: usize| {
            let clear = |(a, b): (usize, usize)| a == b || k + n_lanes <= a || k >= b;
            k >= 1 && k + n_lanes < ny && clear(damped[0]) && clear(damped[1])
        };
        // The partner rows run one past the owners' when s2 = 1.
        let regs = (0..ny + 1 - s1)
            .step_by(n_lanes)
            .filter(|&k| !interior(k))
            .map(|k| (k, Masks::at(n_lanes, k, ny, s1, damped)))
            .collect();
        Ends {
            n_lanes,
            key: (ny, s1, damped),
            regs,
        }
    }
}

/// The [`Ends`] of the column shapes a worker meets: one slot per parity of
/// the column (`s1`) and kind of damping (none, all rows, rows next to the
/// clamps), each kept while its shape stays.
#[derive(Clone, Debug, Default)]
pub(in crate::integrate::lattice_kernel) struct EndRegisters([Option<Ends>; 6]);

impl EndRegisters {
    /// The end registers of a column of `ny` rows, offset `s1`, damped as
    /// `p` says, in registers of `n_lanes` lanes.
    #[inline(always)]
    pub(in crate::integrate::lattice_kernel) fn of(
        &mut self,
        n_lanes: usize,
        ny: usize,
        s1: usize,
        p: &Params,
    ) -> &Ends {
        let damped = damped_rows(p, ny);
        let kind = match p.damped {
            _ if p.gamma == 0.0 => 0,
            Damped::All => 1,
            Damped::Rows(_) => 2,
        };
        let slot = &mut self.0[2 * kind + s1.min(1)];
        let key = (ny, s1, damped);
        match slot {
            Some(e) if e.n_lanes == n_lanes && e.key == key => {}
            _ => *slot = Some(Ends::new(n_lanes, ny, s1, damped)),
        }
        slot.as_ref().expect("just filled")
    }
}

/// Damped row ranges of a column, as `move_column` bands them (none without damping).
pub(super) fn damped_rows(p: &Params, ny: usize) -> [(usize, usize); 2] {
    match p.damped {
        _ if p.gamma == 0.0 => [(0, 0), (0, 0)],
        Damped::All => [(1, ny - 1), (0, 0)],
        Damped::Rows(n) => {
            let n = n.min((ny - 2) / 2);
            [(1, 1 + n), (ny - 1 - n, ny - 1)]
        }
    }
}
