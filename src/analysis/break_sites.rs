//! Where the bonds broke: along the clamps, or in the sample.
//!
//! A sample pulled by its clamps can tear along one of them instead of
//! cracking from the notch (the first bonds carry the whole jump of each
//! strain step, and porosity leaves some carrying more than their share).
//! Such a tear gives Table 1 numbers that are not the paper's crack's, so the
//! report counts, from a run's `breaks.csv` (in the order the bonds broke),
//! the broken bonds that join an atom of a clamp row or of the row next to
//! it, over all of them and over the first tenth to break (where the damage
//! started), and how far from the notch tip that first tenth lies.

use crate::error::{Error, Result};
use crate::lattice::notch;
use crate::lattice::triangular::Triangular;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The broken bonds of a run by place.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct BreakSites {
    /// Broken bonds.
    pub total: usize,
    /// Of them, those with an atom on a clamp row or the row next to it.
    pub at_clamps: usize,
    /// The first tenth to break (at least one, when any broke).
    pub first: usize,
    /// Of those, the ones at the clamps.
    pub first_at_clamps: usize,
}

impl BreakSites {
    /// The sites of the bonds `pairs` (atom indices, in the order they broke) on `lat`.
    pub fn of(lat: &Triangular, pairs: &[(usize, usize)]) -> BreakSites {
        BreakSites::with_grips(lat, pairs, 0)
    }

    /// As [`BreakSites::of`] on a lattice with grips `grip_rows` deep: the
    /// grip band is part of the clamp, so "at the clamps" is an atom of a
    /// clamp row, of its grip rows, or of the row next to them (a tear along
    /// a grip's edge is a tear at the clamps).
    pub fn with_grips(lat: &Triangular, pairs: &[(usize, usize)], grip_rows: usize) -> BreakSites {
        let near_clamp = |a: usize| {
            let r = lat.column_row(a).1;
            r <= 1 + grip_rows || r + 2 + grip_rows >= lat.ny
        };
        let at = |p: &[(usize, usize)]| p.iter().filter(|&&(i, j)| near_clamp(i) || near_clamp(j)).count();
        let first = pairs.len().div_ceil(10);
        BreakSites {
            total: pairs.len(),
            at_clamps: at(pairs),
            first,
            first_at_clamps: at(&pairs[..first]),
        }
    }

    /// Share of the broken bonds at the clamps (NaN when none broke).
    pub fn clamp_share(&self) -> f64 {
        share(self.at_clamps, self.total)
    }

    /// Share of the first tenth at the clamps (NaN when none broke).
    pub fn first_clamp_share(&self) -> f64 {
        share(self.first_at_clamps, self.first)
    }
}

/// The atoms of the broken bonds in `breaks.csv` of a run on `lat`, in the order they broke.
pub fn read_pairs(path: &Path, lat: &Triangular) -> Result<Vec<(usize, usize)>> {
    #[derive(Deserialize)]
    struct Row {
        atom_i: usize,
        atom_j: usize,
    }
    let bad = |e: csv::Error| Error::Analysis(format!("{}: {e}", path.display()));
    let mut r = csv::Reader::from_path(path).map_err(bad)?;
    let atoms = lat.nx * lat.ny;
    let mut pairs = Vec::new();
    for row in r.deserialize::<Row>() {
        let row = row.map_err(bad)?;
        if row.atom_i >= atoms || row.atom_j >= atoms {
            return Err(Error::Analysis(format!(
                "{}: bond {}-{} names an atom past the lattice's {atoms}",
                path.display(),
                row.atom_i,
                row.atom_j
            )));
        }
        pairs.push((row.atom_i, row.atom_j));
    }
    Ok(pairs)
}

/// The median distance (spacings) from the notch tip of a notch `notch`
/// columns long on `lat` to the midpoints (reference positions) of the
/// first `first` bonds of `pairs` (the upper of the two middle ones for an
/// even count); NaN when there are none.
pub fn median_tip_distance(lat: &Triangular, pairs: &[(usize, usize)], first: usize, notch: usize) -> f64 {
    let site = |a: usize| {
        let (c, r) = lat.column_row(a);
        lat.site(c, r)
    };
    let tip = [notch as f64 * crate::units::COLUMN_SPACING, notch::centre(lat)];
    let mut d: Vec<f64> = pairs[..first.min(pairs.len())]
        .iter()
        .map(|&(i, j)| {
            let (pi, pj) = (site(i), site(j));
            let (x, y) = (0.5 * (pi[0] + pj[0]), 0.5 * (pi[1] + pj[1]));
            ((x - tip[0]).powi(2) + (y - tip[1]).powi(2)).sqrt()
        })
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
}

fn share(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        f64::NAN
    } else {
        part as f64 / whole as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_bonds_median_distance_to_the_notch_tip() {
        // 11 rows: the notch's axis at y = 5.25; a notch of 2 columns ends at x = 2 sqrt(3)/2.
        let lat = Triangular {
            nx: 10,
            ny: 11,
            periodic_x: false,
        };
        let a = |c, r| lat.index(c, r);
        // Chain bonds of column 2 (x = the tip's): midpoints at y = 5.5, 0.5 and 9.5,
        // 0.25, 4.75 and 4.25 from the tip; then one far away.
        let pairs = [
            (a(2, 5), a(2, 6)),
            (a(2, 0), a(2, 1)),
            (a(2, 9), a(2, 10)),
            (a(9, 0), a(9, 1)),
        ];
        // Exact in binary: x - tip = 0 and the differences in y are multiples of 1/4.
        assert_eq!(median_tip_distance(&lat, &pairs, 3, 2), 4.25);
        assert_eq!(median_tip_distance(&lat, &pairs, 1, 2), 0.25);
        assert_eq!(median_tip_distance(&lat, &pairs, 2, 2), 4.75);
        assert!(median_tip_distance(&lat, &pairs, 0, 2).is_nan());
        assert!(median_tip_distance(&lat, &[], 1, 2).is_nan());
    }

    #[test]
    fn bonds_touching_a_clamp_row_or_its_neighbour_are_at_the_clamps() {
        // 4 columns of 10 rows: rows 0, 1, 8, 9 are at the clamps.
        let lat = Triangular {
            nx: 4,
            ny: 10,
            periodic_x: false,
        };
        let a = |c, r| lat.index(c, r);
        let pairs = [
            (a(0, 0), a(0, 1)), // bottom clamp row
            (a(1, 1), a(1, 2)), // the row next to it
            (a(1, 2), a(1, 3)), // interior
            (a(2, 5), a(3, 5)), // interior
            (a(2, 7), a(3, 8)), // next to the top clamp
            (a(3, 8), a(3, 9)), // top clamp row
            (a(0, 4), a(0, 5)),
            (a(0, 5), a(0, 6)),
            (a(1, 6), a(1, 7)),
            (a(1, 3), a(1, 4)),
            (a(1, 4), a(1, 5)), // the eleventh: the first tenth is two bonds
        ];
        let s = BreakSites::of(&lat, &pairs);
        assert_eq!(
            s,
            BreakSites {
                total: 11,
                at_clamps: 4,
                first: 2,
                first_at_clamps: 2
            }
        );
        assert_eq!(s.first_clamp_share(), 1.0);
        assert!(BreakSites::of(&lat, &[]).clamp_share().is_nan());
    }

    #[test]
    fn breaks_csv_is_read_and_a_foreign_atom_refused() {
        let lat = Triangular {
            nx: 4,
            ny: 10,
            periodic_x: false,
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("breaks.csv");
        std::fs::write(
            &p,
            "bond,atom_i,atom_j,md_step,strain\n0,0,1,10,0.001\n42,14,15,12,0.001\n",
        )
        .unwrap();
        let pairs = read_pairs(&p, &lat).unwrap();
        assert_eq!(pairs, [(0, 1), (14, 15)]);
        let s = BreakSites::of(&lat, &pairs);
        assert_eq!((s.total, s.at_clamps, s.first), (2, 1, 1));
        std::fs::write(&p, "bond,atom_i,atom_j,md_step,strain\n0,0,40,10,0.001\n").unwrap();
        let e = read_pairs(&p, &lat).unwrap_err().to_string();
        assert!(e.contains("past the lattice's 40"), "{e}");
    }
}
