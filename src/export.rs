//! A run's saved states as a trajectory that OVITO (or LAMMPS `read_dump`)
//! opens: its snapshots in order, then `final.state`.
//!
//! * `lammps-dump`: `topology.data` (a LAMMPS data file of the network as
//!   loaded, every bond that broke during the run included, at the first
//!   frame's positions), `trajectory.lammpstrj` (`ITEM: ATOMS id type x y z
//!   vx vy` per frame, atom ids those of the data file) and `bonds.local`
//!   (the intact bonds of each frame, as `dump local`: `index type atom1
//!   atom2`), so that the crack shows as the bonds that go. In LAMMPS:
//!   `atom_style bond`, `bond_style harmonic`, `read_data topology.data`,
//!   `read_dump trajectory.lammpstrj STEP x y box no`.
//! * `extxyz`: `trajectory.extxyz`, one frame per state, with per-atom
//!   `broken` (bonds this atom has lost) and the strain in the comment line.

use crate::error::{Error, Result};
use crate::lammps::data::{atom_ids, atom_type_of};
use crate::lattice::{BondState, Network};
use crate::output::state::{self, Snapshot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// LAMMPS data file + text dump + `dump local` of the bonds.
    LammpsDump,
    /// Extended XYZ.
    Extxyz,
}

/// The states of run directory `run` in order: its snapshots, then `final.state`.
pub fn frames(run: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = match std::fs::read_dir(run.join("snapshots")) {
        Ok(d) => d
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "state"))
            .collect(),
        Err(_) => Vec::new(),
    };
    files.sort();
    let fin = run.join("final.state");
    if fin.is_file() {
        files.push(fin);
    }
    if files.is_empty() {
        return Err(Error::Analysis(format!(
            "{} has no snapshots and no final.state to export",
            run.display()
        )));
    }
    Ok(files)
}

/// Box bounds of a frame: the atoms' extent plus one spacing (x periodic when the network is).
fn bounds(net: &Network, snap: &Snapshot, ids: &[u32]) -> [(f64, f64); 2] {
    let mut b = [(f64::INFINITY, f64::NEG_INFINITY); 2];
    for a in (0..net.atoms()).filter(|&a| ids[a] > 0) {
        for (k, v) in [net.ref_x[a] + snap.state.ux[a], net.ref_y[a] + snap.state.uy[a]]
            .into_iter()
            .enumerate()
        {
            if v.is_finite() {
                b[k] = (b[k].0.min(v - 1.0), b[k].1.max(v + 1.0));
            }
        }
    }
    b
}

/// Writes the trajectory of `run` in `format` into `out`; returns the files written.
pub fn export(run: &Path, format: Format, out: &Path) -> Result<Vec<PathBuf>> {
    let files = frames(run)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let snaps: Vec<Snapshot> = files.iter().map(|f| state::read(f)).collect::<Result<_>>()?;
    let first = &snaps[0];
    if snaps
        .iter()
        .any(|s| s.net.flags != first.net.flags || s.net.bond_i != first.net.bond_i)
    {
        return Err(Error::Analysis(format!(
            "the states of {} are not of one network",
            run.display()
        )));
    }
    let net = &first.net;
    let ids = atom_ids(net);
    let loaded = |st: BondState| st == BondState::Intact || st == BondState::Broken;
    let mut written = Vec::new();
    let mut put = |name: &str, text: String| -> Result<()> {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| Error::io(&p, e))?;
        written.push(p);
        Ok(())
    };
    match format {
        Format::LammpsDump => {
            // The network as loaded: every bond that broke was intact at the start.
            let mut topo = net.clone();
            for (k, st) in topo.bond_state.iter_mut().enumerate() {
                if loaded(snaps.last().expect("a frame").net.bond_state[k]) {
                    *st = BondState::Intact;
                }
            }
            put(
                "topology.data",
                crate::lammps::data::write_string(&topo, &first.state, "exported trajectory"),
            )?;
            let (mut traj, mut bonds) = (String::new(), String::new());
            let pbc = if net.periodic_x.is_some() { "pp" } else { "ff" };
            // Bond ids as in the data file: the loaded bonds in slot order.
            let mut bond_id = vec![0usize; net.slots()];
            let mut next = 0;
            for (k, id) in bond_id.iter_mut().enumerate() {
                if topo.bond_state[k] == BondState::Intact {
                    next += 1;
                    *id = next;
                }
            }
            for s in &snaps {
                let [(xlo, xhi), (ylo, yhi)] = bounds(net, s, &ids);
                let header = |what: &str, n: usize| {
                    format!(
                        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF {what}\n{n}\nITEM: BOX BOUNDS {pbc} ff pp\n{xlo:.10e} {xhi:.10e}\n{ylo:.10e} {yhi:.10e}\n-0.5 0.5\n",
                        s.state.step
                    )
                };
                let atoms = ids.iter().filter(|&&i| i > 0).count();
                traj.push_str(&header("ATOMS", atoms));
                traj.push_str("ITEM: ATOMS id type x y z vx vy\n");
                for a in (0..net.atoms()).filter(|&a| ids[a] > 0) {
                    let _ = writeln!(
                        traj,
                        "{} {} {:.10e} {:.10e} 0 {:.6e} {:.6e}",
                        ids[a],
                        atom_type_of(net.flags[a]),
                        net.ref_x[a] + s.state.ux[a],
                        net.ref_y[a] + s.state.uy[a],
                        s.state.vx[a],
                        s.state.vy[a]
                    );
                }
                let intact: Vec<usize> = (0..net.slots())
                    .filter(|&b| s.net.bond_state[b] == BondState::Intact)
                    .collect();
                bonds.push_str(&header("ENTRIES", intact.len()));
                bonds.push_str("ITEM: ENTRIES index type atom1 atom2\n");
                for b in intact {
                    let _ = writeln!(
                        bonds,
                        "{} 1 {} {}",
                        bond_id[b], ids[net.bond_i[b] as usize], ids[net.bond_j[b] as usize]
                    );
                }
            }
            put("trajectory.lammpstrj", traj)?;
            put("bonds.local", bonds)?;
        }
        Format::Extxyz => {
            let species = ["", "M", "D", "B", "T"];
            let mut text = String::new();
            for s in &snaps {
                let mut lost = vec![0u32; net.atoms()];
                for b in 0..net.slots() {
                    if s.net.bond_state[b] == BondState::Broken {
                        lost[net.bond_i[b] as usize] += 1;
                        lost[net.bond_j[b] as usize] += 1;
                    }
                }
                let [(xlo, xhi), (ylo, yhi)] = bounds(net, s, &ids);
                let atoms = ids.iter().filter(|&&i| i > 0).count();
                let pbc = if net.periodic_x.is_some() { "T" } else { "F" };
                let _ = writeln!(
                    text,
                    "{atoms}\nLattice=\"{:.6} 0 0 0 {:.6} 0 0 0 1\" Origin=\"{xlo:.6} {ylo:.6} -0.5\" Properties=species:S:1:pos:R:3:id:I:1:broken:I:1 strain={} md_step={} pbc=\"{pbc} F F\"",
                    xhi - xlo,
                    yhi - ylo,
                    s.strain,
                    s.state.step
                );
                for a in (0..net.atoms()).filter(|&a| ids[a] > 0) {
                    let _ = writeln!(
                        text,
                        "{} {:.10e} {:.10e} 0 {} {}",
                        species[atom_type_of(net.flags[a]) as usize],
                        net.ref_x[a] + s.state.ux[a],
                        net.ref_y[a] + s.state.uy[a],
                        ids[a],
                        lost[a]
                    );
                }
            }
            put("trajectory.extxyz", text)?;
        }
    }
    Ok(written)
}
