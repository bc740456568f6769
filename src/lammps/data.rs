//! LAMMPS data files (`atom_style bond`): writing the native network, and
//! reading a user's own 2D network of atoms and harmonic bonds.
//!
//! Written files hold the present atoms (ids 1.. in native index order), the
//! intact bonds (ids 1.. in slot order), 4 atom types (see
//! [`super::atom_type`]) and one bond type, or two when the network has grip
//! bonds (type 2: never broken, outside `fix bond/break`); their `Bond
//! Coeffs` give the rest length 1, or are left out where the rest lengths
//! are others (then the initial distances, as a random network's are); or,
//! for timing LAMMPS on such a network, one bond type per bond with its rest
//! length ([`write_string_with`]). The title line starts with
//! `fracnet` and carries `periodic_x` when x is periodic.
//!
//! Read files need an `Atoms` section (`id mol type x y [z ...]`, types 1-4 as
//! above) and a `Bonds` section (`id type i j`); `Masses`, `Velocities` and
//! other sections are skipped, and `Bond Coeffs` (`type K r0`) sets the rest
//! lengths (otherwise the initial distances); bonds of type 2 are grips,
//! bonds that never break. A bond that is longer than half
//! the box in x is taken across the periodic boundary when the title says
//! `periodic_x`.

use super::atom_type;
use crate::error::{Error, Result};
use crate::integrate::State;
use crate::lattice::{role, BondState, Network};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// LAMMPS atom type of a native atom.
pub fn atom_type_of(flags: u8) -> u32 {
    if flags & role::CLAMP_BOTTOM != 0 {
        atom_type::BOTTOM
    } else if flags & role::CLAMP_TOP != 0 {
        atom_type::TOP
    } else if flags & role::DAMPED != 0 {
        atom_type::DAMPED
    } else {
        atom_type::MOBILE
    }
}

/// Native index -> LAMMPS id (0 for removed atoms).
pub fn atom_ids(net: &Network) -> Vec<u32> {
    let mut next = 0;
    net.flags
        .iter()
        .map(|&f| {
            if f & role::REMOVED != 0 {
                0
            } else {
                next += 1;
                next
            }
        })
        .collect()
}

/// The data file text of `net` at the positions of `state`.
pub fn write_string(net: &Network, state: &State, title: &str) -> String {
    write_string_with(net, state, title, None)
}

/// [`write_string`], or with `per_bond = Some(K)` one bond type per bond
/// (type = bond id), its `Bond Coeffs` line `K` and its rest length: how
/// LAMMPS's harmonic bonds hold a network of many rest lengths (a random
/// network's), for which `fix bond/break` can then test one bond alone.
/// Such a file is for LAMMPS: read back here, its bond of type 2 would be a grip.
pub fn write_string_with(net: &Network, state: &State, title: &str, per_bond: Option<f64>) -> String {
    let ids = atom_ids(net);
    let atoms = ids.iter().filter(|&&i| i > 0).count();
    let bonds = net.count(BondState::Intact);
    let grips = !net.unbreakable.is_empty();
    let xs = (0..net.atoms())
        .filter(|&a| ids[a] > 0)
        .map(|a| net.ref_x[a] + state.ux[a]);
    let ys = (0..net.atoms())
        .filter(|&a| ids[a] > 0)
        .map(|a| net.ref_y[a] + state.uy[a]);
    let (xmin, xmax) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    let (ymin, ymax) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
    let (xlo, xhi) = match net.periodic_x {
        Some(l) => (
            -0.5 * crate::units::COLUMN_SPACING,
            l - 0.5 * crate::units::COLUMN_SPACING,
        ),
        None => (xmin - 1.0, xmax + 1.0),
    };
    let mut s = String::with_capacity(64 * (atoms + bonds) + 512);
    let periodic = if net.periodic_x.is_some() { " periodic_x" } else { "" };
    let _ = writeln!(s, "fracnet {title}{periodic}\n");
    let bond_types = match per_bond {
        Some(_) => bonds,
        None if grips => 2,
        None => 1,
    };
    let _ = writeln!(
        s,
        "{atoms} atoms\n{bonds} bonds\n4 atom types\n{bond_types} bond types\n"
    );
    let _ = writeln!(s, "{xlo:.17e} {xhi:.17e} xlo xhi");
    let _ = writeln!(s, "{:.17e} {:.17e} ylo yhi", ymin - 1.0, ymax + 1.0);
    let _ = writeln!(s, "-0.5 0.5 zlo zhi\n");
    let _ = writeln!(s, "Masses\n\n1 1.0\n2 1.0\n3 1.0\n4 1.0\n");
    // Unit rest lengths (the lattice's) as coefficients; other rest lengths
    // (a random network's) are the initial distances, which a file without
    // coefficients gives (`read`).
    let unit = (0..net.slots()).all(|b| net.bond_state[b] != BondState::Intact || net.rest_length[b] == 1.0);
    if let Some(k) = per_bond {
        let _ = writeln!(s, "Bond Coeffs # harmonic\n");
        let intact = (0..net.slots()).filter(|&b| net.bond_state[b] == BondState::Intact);
        for (id, b) in intact.enumerate() {
            let _ = writeln!(s, "{} {k:?} {:?}", id + 1, net.rest_length[b]);
        }
        let _ = writeln!(s);
    } else if unit {
        let _ = writeln!(s, "Bond Coeffs # harmonic\n");
        let _ = writeln!(s, "1 0.5 1.0");
        if grips {
            let _ = writeln!(s, "2 0.5 1.0");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "Atoms # bond\n");
    for a in 0..net.atoms() {
        if ids[a] == 0 {
            continue;
        }
        let _ = writeln!(
            s,
            "{} 1 {} {:.17e} {:.17e} 0.0",
            ids[a],
            atom_type_of(net.flags[a]),
            net.ref_x[a] + state.ux[a],
            net.ref_y[a] + state.uy[a]
        );
    }
    let _ = writeln!(s, "\nBonds\n");
    let mut id = 0;
    for b in 0..net.slots() {
        if net.bond_state[b] != BondState::Intact {
            continue;
        }
        id += 1;
        let _ = writeln!(
            s,
            "{id} {} {} {}",
            match per_bond {
                Some(_) => id,
                None if net.breakable(b) => 1,
                None => 2,
            },
            ids[net.bond_i[b] as usize],
            ids[net.bond_j[b] as usize]
        );
    }
    s
}

/// Writes the data file of `net` at `state` to `path`.
pub fn write(path: &Path, net: &Network, state: &State, title: &str) -> Result<()> {
    std::fs::write(path, write_string(net, state, title)).map_err(|e| Error::io(path, e))
}

/// Reads a data file into a general network (no lattice structure).
pub fn read(path: &Path) -> Result<Network> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(&text, path)
}

fn err(path: &Path, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// The header keywords of a LAMMPS data file (after the count), but the
/// box's: those fracnet reads (`atoms`, `bonds`) and those it has no use for.
const HEADER_KEYWORDS: [&str; 24] = [
    "atoms",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "atom types",
    "bond types",
    "angle types",
    "dihedral types",
    "improper types",
    "extra bond per atom",
    "extra angle per atom",
    "extra dihedral per atom",
    "extra improper per atom",
    "extra special per atom",
    "ellipsoids",
    "lines",
    "triangles",
    "bodies",
    "crossterms",
    "cmap types",
    "CMAP crossterms",
    "atom type labels",
    "bond type labels",
];

/// The section keywords of a LAMMPS data file: fracnet reads `Atoms`,
/// `Bonds` and `Bond Coeffs` and passes over the others.
const SECTIONS: [&str; 24] = [
    "Atoms",
    "Velocities",
    "Masses",
    "Bonds",
    "Angles",
    "Dihedrals",
    "Impropers",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bond Coeffs",
    "Angle Coeffs",
    "Dihedral Coeffs",
    "Improper Coeffs",
    "BondBond Coeffs",
    "BondAngle Coeffs",
    "MiddleBondTorsion Coeffs",
    "EndBondTorsion Coeffs",
    "AngleTorsion Coeffs",
    "AngleAngleTorsion Coeffs",
    "BondBond13 Coeffs",
    "AngleAngle Coeffs",
    "Ellipsoids",
    "Lines",
    "Triangles",
];

/// Parses data file text; `path` names it in errors, with the line that is
/// wrong: a header line or a section keyword that is not LAMMPS's is refused.
pub fn parse(text: &str, path: &Path) -> Result<Network> {
    let lines: Vec<&str> = text.lines().collect();
    let title = lines.first().copied().unwrap_or("");
    let periodic = title.contains("periodic_x");
    let strip = |l: &str| l.split('#').next().unwrap_or("").trim().to_string();
    let (mut n_atoms, mut n_bonds) = (None, None);
    let (mut xlo, mut xhi) = (0.0, 0.0);
    let mut k = 1;
    // Header: counts and box, up to the first section keyword.
    while k < lines.len() {
        let l = strip(lines[k]);
        let words: Vec<&str> = l.split_whitespace().collect();
        if words.is_empty() {
            k += 1;
            continue;
        }
        if words[0].chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            break;
        }
        let num = |w: &str| {
            w.parse::<f64>()
                .map_err(|_| err(path, k + 1, format!("`{w}` is not a number")))
        };
        // Counts are integers, and no larger than the file could hold (one line each).
        let count = |w: &str| match w.parse::<usize>() {
            Ok(n) if n <= lines.len() => Ok(n),
            Ok(n) => Err(err(
                path,
                k + 1,
                format!(
                    "the header announces {n} but the file has only {} lines: it looks truncated",
                    lines.len()
                ),
            )),
            Err(_) => Err(err(path, k + 1, format!("`{w}` is not a count (a whole number)"))),
        };
        match &words[1..] {
            ["atoms"] => n_atoms = Some(count(words[0])?),
            ["bonds"] => n_bonds = Some(count(words[0])?),
            [_, "xlo", "xhi"] => {
                xlo = num(words[0])?;
                xhi = num(words[1])?;
            }
            rest if HEADER_KEYWORDS.contains(&rest.join(" ").as_str()) => {}
            [_, "ylo", "yhi"] | [_, "zlo", "zhi"] | [_, _, "xy", "xz", "yz"] => {}
            _ => {
                return Err(err(
                    path,
                    k + 1,
                    format!("`{l}` is not a header line of a LAMMPS data file (`N atoms`, `N bonds`, `xlo xhi`, ...)"),
                ))
            }
        }
        k += 1;
    }
    let n_atoms = n_atoms.ok_or_else(|| err(path, k + 1, "the header has no `N atoms` line"))?;
    let n_bonds = n_bonds.unwrap_or(0);
    let mut atoms: Vec<(u64, u32, f64, f64, usize)> = Vec::with_capacity(n_atoms);
    let mut bonds: Vec<(u64, u64, usize)> = Vec::with_capacity(n_bonds);
    let mut grip = Vec::with_capacity(n_bonds);
    let mut rest_of_type: HashMap<u64, f64> = HashMap::new();
    let mut section = String::new();
    while k < lines.len() {
        let raw = lines[k];
        let l = strip(raw);
        let line_no = k + 1;
        k += 1;
        if l.is_empty() {
            continue;
        }
        if l.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            if !SECTIONS.contains(&l.as_str()) {
                return Err(err(
                    path,
                    line_no,
                    format!("`{l}` is neither data nor a section keyword of a LAMMPS data file (Atoms, Bonds, ...)"),
                ));
            }
            section = l.clone();
            continue;
        }
        let w: Vec<&str> = l.split_whitespace().collect();
        let int = |s: &str| {
            s.parse::<u64>()
                .map_err(|_| err(path, line_no, format!("`{s}` is not a positive integer")))
        };
        let real = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(path, line_no, format!("`{s}` is not a finite number")))
        };
        match section.as_str() {
            "Atoms" => {
                if w.len() < 5 {
                    return Err(err(
                        path,
                        line_no,
                        "an atom line of atom_style bond needs `id mol type x y z`",
                    ));
                }
                let t = int(w[2])? as u32;
                if !(1..=4).contains(&t) {
                    return Err(err(
                        path,
                        line_no,
                        format!("atom type {t} is not 1 (mobile), 2 (damped), 3 (bottom clamp) or 4 (top clamp)"),
                    ));
                }
                atoms.push((int(w[0])?, t, real(w[3])?, real(w[4])?, line_no));
            }
            "Bonds" => {
                if w.len() < 4 {
                    return Err(err(path, line_no, "a bond line needs `id type atom1 atom2`"));
                }
                bonds.push((int(w[2])?, int(w[3])?, line_no));
                grip.push(int(w[1])? == 2);
            }
            "Bond Coeffs" => {
                if w.len() < 3 {
                    return Err(err(path, line_no, "a harmonic bond coefficient line needs `type K r0`"));
                }
                rest_of_type.insert(int(w[0])?, real(w[2])?);
            }
            "" => return Err(err(path, line_no, "data before any section keyword")),
            _ => {}
        }
    }
    if atoms.len() != n_atoms {
        return Err(err(
            path,
            lines.len(),
            format!(
                "the header announces {n_atoms} atoms but the Atoms section holds {}",
                atoms.len()
            ),
        ));
    }
    if bonds.len() != n_bonds {
        return Err(err(
            path,
            lines.len(),
            format!(
                "the header announces {n_bonds} bonds but the Bonds section holds {}",
                bonds.len()
            ),
        ));
    }
    atoms.sort_by_key(|a| a.0);
    let mut index: HashMap<u64, usize> = HashMap::with_capacity(n_atoms);
    for (i, a) in atoms.iter().enumerate() {
        if index.insert(a.0, i).is_some() {
            return Err(err(path, a.4, format!("atom id {} appears twice", a.0)));
        }
    }
    let flags: Vec<u8> = atoms
        .iter()
        .map(|a| match a.1 {
            atom_type::DAMPED => role::DAMPED,
            atom_type::BOTTOM => role::CLAMP_BOTTOM,
            atom_type::TOP => role::CLAMP_TOP,
            _ => 0,
        })
        .collect();
    let ref_x: Vec<f64> = atoms.iter().map(|a| a.2).collect();
    let ref_y: Vec<f64> = atoms.iter().map(|a| a.3).collect();
    let box_x = xhi - xlo;
    let default_rest = rest_of_type.get(&1).copied();
    let mut net = Network {
        ref_x,
        ref_y,
        flags,
        bond_i: Vec::with_capacity(n_bonds),
        bond_j: Vec::with_capacity(n_bonds),
        bond_rest: Vec::with_capacity(n_bonds),
        rest_length: Vec::with_capacity(n_bonds),
        bond_state: vec![BondState::Intact; n_bonds],
        unbreakable: if grip.contains(&true) { grip } else { Vec::new() },
        lattice: None,
        length: 0.0,
        height: 0.0,
        periodic_x: (periodic && box_x > 0.0).then_some(box_x),
    };
    for &(i, j, line) in &bonds {
        let find = |id: u64| {
            index.get(&id).copied().ok_or_else(|| {
                err(
                    path,
                    line,
                    format!("bond names atom {id}, which the Atoms section does not hold"),
                )
            })
        };
        let (a, b) = (find(i)?, find(j)?);
        if a == b {
            return Err(err(path, line, "a bond joins an atom to itself"));
        }
        let mut dx = net.ref_x[b] - net.ref_x[a];
        let dy = net.ref_y[b] - net.ref_y[a];
        if let Some(l) = net.periodic_x {
            dx -= l * (dx / l).round();
        }
        let len = (dx * dx + dy * dy).sqrt();
        if len == 0.0 {
            return Err(err(path, line, "a bond joins two atoms at the same place"));
        }
        net.bond_i.push(a as u32);
        net.bond_j.push(b as u32);
        net.bond_rest.push([dx, dy]);
        net.rest_length.push(default_rest.unwrap_or(len));
    }
    let clamp_y = |bit: u8| {
        let ys: Vec<f64> = net
            .ref_y
            .iter()
            .zip(&net.flags)
            .filter(|(_, &f)| f & bit != 0)
            .map(|(y, _)| *y)
            .collect();
        (!ys.is_empty()).then(|| ys.iter().sum::<f64>() / ys.len() as f64)
    };
    let (Some(bottom), Some(top)) = (clamp_y(role::CLAMP_BOTTOM), clamp_y(role::CLAMP_TOP)) else {
        return Err(err(
            path,
            1,
            "the network needs atoms of type 3 (bottom clamp) and 4 (top clamp)",
        ));
    };
    if top <= bottom {
        return Err(err(
            path,
            1,
            "the top clamps (type 4) must lie above the bottom clamps (type 3)",
        ));
    }
    net.height = top - bottom;
    let (xmin, xmax) = net
        .ref_x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    net.length = net.periodic_x.unwrap_or(xmax - xmin);
    Ok(net)
}
