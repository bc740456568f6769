//! The state file format (`.state`): a whole network and its positions,
//! compact and easy to read from any language.
//!
//! A state file is one line of JSON (the header), a newline, then the arrays
//! named in the header, back to back, little-endian, in the header's order:
//!
//! ```text
//! {"format":"fracnet-state","version":1,"atoms":N,"slots":M,"strain":..,"md_step":..,
//!  "length":..,"height":..,"periodic_x":null|L,"lattice":null|{"nx":..,"ny":..,"periodic_x":..},
//!  "arrays":[{"name":"x","type":"f64","count":N}, ...]}
//! ```
//!
//! | array | type | count | meaning |
//! |-------|------|-------|---------|
//! | `ux`, `uy` | f64 | N | displacements from the reference sites (position = `ref + u`) |
//! | `vx`, `vy` | f64 | N | velocities |
//! | `ref_x`, `ref_y` | f64 | N | reference sites |
//! | `flags` | u8 | N | roles (1 bottom clamp, 2 top clamp, 4 damped, 8 removed) |
//! | `bond_i`, `bond_j` | u32 | M | atoms of each bond slot (0-based native indices) |
//! | `bond_state` | u8 | M | 0 absent, 1 intact, 2 porous, 3 notch, 4 broken |
//! | `rest_length` | f64 | M | only for networks that are not the lattice |
//!
//! In Python: `h = json.loads(f.readline())`, then `numpy.frombuffer` over
//! the rest with the header's counts.

use crate::error::{Error, Result};
use crate::integrate::State;
use crate::lattice::{BondState, Network, Triangular};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Read, Write};
use std::path::Path;

#[derive(Serialize, Deserialize)]
struct LatticeHeader {
    nx: usize,
    ny: usize,
    periodic_x: bool,
}

#[derive(Serialize, Deserialize)]
struct ArrayHeader {
    name: String,
    #[serde(rename = "type")]
    kind: String,
    count: usize,
}

#[derive(Serialize, Deserialize)]
struct Header {
    format: String,
    version: u32,
    atoms: usize,
    slots: usize,
    strain: f64,
    md_step: u64,
    length: f64,
    height: f64,
    periodic_x: Option<f64>,
    lattice: Option<LatticeHeader>,
    arrays: Vec<ArrayHeader>,
    /// Where the run stood (checkpoints only, see [`super::checkpoint`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    progress: Option<serde_json::Value>,
}

/// A state read back from a file.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The network with its bond states.
    pub net: Network,
    /// Positions (as displacements) and velocities.
    pub state: State,
    /// Strain at the time of the snapshot.
    pub strain: f64,
    /// The run's progress, in a checkpoint.
    pub progress: Option<serde_json::Value>,
}

fn f64s(v: &[f64], out: &mut Vec<u8>) {
    for x in v {
        out.extend_from_slice(&x.to_le_bytes());
    }
}

/// Writes `net` and `state` at `strain` to `path` (atomically: see [`write_atomic`]).
pub fn write(path: &Path, net: &Network, state: &State, strain: f64) -> Result<()> {
    write_with(path, net, state, strain, None)
}

/// [`write()`] with a progress record in the header.
pub fn write_with(
    path: &Path,
    net: &Network,
    state: &State,
    strain: f64,
    progress: Option<serde_json::Value>,
) -> Result<()> {
    let n = net.atoms();
    let m = net.slots();
    let general = net.lattice.is_none();
    let mut arrays: Vec<(&str, &str, usize)> = vec![
        ("ux", "f64", n),
        ("uy", "f64", n),
        ("vx", "f64", n),
        ("vy", "f64", n),
        ("ref_x", "f64", n),
        ("ref_y", "f64", n),
        ("flags", "u8", n),
        ("bond_i", "u32", m),
        ("bond_j", "u32", m),
        ("bond_state", "u8", m),
    ];
    if general {
        arrays.push(("rest_length", "f64", m));
    }
    let header = Header {
        format: "fracnet-state".into(),
        version: 1,
        atoms: n,
        slots: m,
        strain,
        md_step: state.step,
        length: net.length,
        height: net.height,
        periodic_x: net.periodic_x,
        lattice: net.lattice.map(|l| LatticeHeader {
            nx: l.nx,
            ny: l.ny,
            periodic_x: l.periodic_x,
        }),
        arrays: arrays
            .iter()
            .map(|(a, t, c)| ArrayHeader {
                name: a.to_string(),
                kind: t.to_string(),
                count: *c,
            })
            .collect(),
        progress,
    };
    let mut out = serde_json::to_vec(&header).expect("a header always serialises");
    out.push(b'\n');
    out.reserve(n * 49 + m * 17);
    for v in [&state.ux, &state.uy, &state.vx, &state.vy, &net.ref_x, &net.ref_y] {
        f64s(v, &mut out);
    }
    out.extend_from_slice(&net.flags);
    for v in [&net.bond_i, &net.bond_j] {
        for i in v.iter() {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    out.extend(net.bond_state.iter().map(|s| *s as u8));
    if general {
        f64s(&net.rest_length, &mut out);
    }
    write_atomic(path, &out)
}

/// Writes `bytes` to `path` so that a crash leaves either the old file or
/// the new one whole: a temporary file beside it, flushed to disk, renamed
/// over it, and the directory flushed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    // A temporary file of a known name beside the target (same file system,
    // so the rename is atomic; one name, so a crash leaves at most one
    // behind, replaced by the next write), owned by tempfile's `TempPath`: it
    // is removed if anything below fails, and `persist` renames it.
    let tmp_path = path.with_file_name(format!(".{name}.tmp"));
    let file = std::fs::File::create(&tmp_path).map_err(|e| Error::io(&tmp_path, e))?;
    let owned = tempfile::TempPath::try_from_path(&tmp_path).map_err(|e| Error::io(&tmp_path, e))?;
    let mut tmp = tempfile::NamedTempFile::from_parts(file, owned);
    tmp.write_all(bytes)
        .and_then(|_| tmp.as_file().sync_all())
        .map_err(|e| Error::io(&tmp_path, e))?;
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    // Best effort: some file systems cannot open a directory to flush it.
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Reads a state file.
pub fn read(path: &Path) -> Result<Snapshot> {
    let bad = |line: usize, m: &str| Error::Parse {
        path: path.to_path_buf(),
        line,
        message: m.to_string(),
    };
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut r = std::io::BufReader::new(file);
    let mut line = String::new();
    r.read_line(&mut line).map_err(|e| Error::io(path, e))?;
    let h: Header = serde_json::from_str(&line).map_err(|e| bad(1, &format!("not a fracnet state header ({e})")))?;
    if h.format != "fracnet-state" || h.version != 1 {
        return Err(bad(1, "not a fracnet state file of version 1"));
    }
    let mut body = Vec::new();
    r.read_to_end(&mut body).map_err(|e| Error::io(path, e))?;
    let mut at = 0usize;
    let mut take = |bytes: usize| -> Result<&[u8]> {
        let s = body
            .get(at..at + bytes)
            .ok_or_else(|| bad(2, "the file is shorter than its header says"))?;
        at += bytes;
        Ok(s)
    };
    let (n, m) = (h.atoms, h.slots);
    // The arrays the header announces must be what the file holds: no count
    // is trusted before it is checked against the bytes there.
    let general = h.lattice.is_none();
    let need = n.checked_mul(6 * 8 + 1).and_then(|a| {
        m.checked_mul(4 + 4 + 1 + if general { 8 } else { 0 })
            .and_then(|b| a.checked_add(b))
    });
    if need != Some(body.len()) {
        return Err(bad(
            2,
            &format!(
                "the header announces {n} atoms and {m} bond slots, which do not fit the {} bytes that follow it",
                body.len()
            ),
        ));
    }
    let mut f = |count: usize| -> Result<Vec<f64>> {
        Ok(take(8 * count)?
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect())
    };
    let (ux, uy, vx, vy, ref_x, ref_y) = (f(n)?, f(n)?, f(n)?, f(n)?, f(n)?, f(n)?);
    let flags = take(n)?.to_vec();
    let mut u = |count: usize| -> Result<Vec<u32>> {
        Ok(take(4 * count)?
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect())
    };
    let (bond_i, bond_j) = (u(m)?, u(m)?);
    let bond_state = take(m)?
        .iter()
        .map(|&c| BondState::from_code(c).ok_or_else(|| bad(2, &format!("bond state code {c} is not 0-4"))))
        .collect::<Result<Vec<_>>>()?;
    let rest_length = if general {
        take(8 * m)?
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect()
    } else {
        vec![1.0; m]
    };
    if bond_i.iter().chain(&bond_j).any(|&a| a as usize >= n) {
        return Err(bad(2, "a bond names an atom beyond the atom count"));
    }
    if let Some(l) = &h.lattice {
        if l.nx.checked_mul(l.ny) != Some(n) || n.checked_mul(3) != Some(m) {
            return Err(bad(
                1,
                &format!(
                    "a {} x {} lattice does not have {n} atoms and {m} bond slots",
                    l.nx, l.ny
                ),
            ));
        }
    }
    let lattice = h.lattice.map(|l| Triangular {
        nx: l.nx,
        ny: l.ny,
        periodic_x: l.periodic_x,
    });
    let bond_rest = (0..m)
        .map(|b| {
            let (i, j) = (bond_i[b] as usize, bond_j[b] as usize);
            if lattice.is_some() {
                crate::lattice::triangular::DIRECTIONS[b % 3]
            } else {
                let mut dx = ref_x[j] - ref_x[i];
                if let Some(l) = h.periodic_x {
                    dx -= l * (dx / l).round();
                }
                [dx, ref_y[j] - ref_y[i]]
            }
        })
        .collect();
    let state = State {
        ux,
        uy,
        vx,
        vy,
        step: h.md_step,
    };
    let net = Network {
        ref_x,
        ref_y,
        flags,
        bond_i,
        bond_j,
        bond_rest,
        rest_length,
        bond_state,
        unbreakable: Vec::new(),
        lattice,
        length: h.length,
        height: h.height,
        periodic_x: h.periodic_x,
    };
    Ok(Snapshot {
        net,
        state,
        strain: h.strain,
        progress: h.progress,
    })
}
