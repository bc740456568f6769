//! `steps.csv`: one line per strain step, the columns of
//! [`Row`] and then `wall_seconds`, the wall clock of the
//! run when the line was written (seconds from its start, resumes included).
//! The wall clock is the run directory's, not the physics': rows compare bit
//! for bit, lines do not.

use crate::error::{Error, Result};
use crate::measure::Row;
use std::path::Path;

/// The name of the last column.
pub const WALL: &str = "wall_seconds";

/// The header line, with its newline.
pub fn header() -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(Row::default()).expect("a row serialises");
    let mut bytes = w.into_inner().expect("a buffer takes every byte");
    let end = bytes.iter().position(|&b| b == b'\n').expect("a header line");
    bytes.truncate(end);
    bytes.extend_from_slice(format!(",{WALL}\n").as_bytes());
    bytes
}

/// A writer of lines (no header of its own: see [`header`]).
pub fn writer<W: std::io::Write>(w: W) -> csv::Writer<W> {
    csv::WriterBuilder::new().has_headers(false).from_writer(w)
}

/// Writes the line of `row`, written `wall_seconds` into the run.
pub fn write_line<W: std::io::Write>(w: &mut csv::Writer<W>, row: &Row, wall_seconds: f64) -> csv::Result<()> {
    w.serialize((row, wall_seconds))
}

/// The rows of a run's `steps.csv`.
pub fn read_rows(dir: &Path) -> Result<Vec<Row>> {
    let p = dir.join("steps.csv");
    let mut r = csv::Reader::from_path(&p).map_err(|e| Error::io(&p, e.into()))?;
    r.deserialize()
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(|e| Error::Analysis(format!("{}: {e}", p.display())))
}

/// The wall clock of each line of a run's `steps.csv`, by strain step (NaN
/// where a line has none, or one that is not a number).
pub fn read_walls(dir: &Path) -> Result<Vec<(usize, f64)>> {
    let p = dir.join("steps.csv");
    let mut r = csv::Reader::from_path(&p).map_err(|e| Error::io(&p, e.into()))?;
    let h = r.headers().map_err(|e| Error::io(&p, e.into()))?.clone();
    let col = |name: &str| h.iter().position(|c| c == name);
    let (Some(step), wall) = (col("strain_step"), col(WALL)) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| Error::Analysis(format!("{}: {e}", p.display())))?;
        let Some(k) = rec.get(step).and_then(|s| s.parse().ok()) else {
            continue;
        };
        let w = wall
            .and_then(|i| rec.get(i))
            .and_then(|s| s.parse().ok())
            .unwrap_or(f64::NAN);
        out.push((k, w));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_the_rows_columns_then_the_wall_clock_and_reads_back() {
        let dir = tempfile::tempdir().unwrap();
        let row = Row {
            strain_step: 3,
            strain: 0.5,
            ..Default::default()
        };
        let mut bytes = header();
        let mut w = writer(Vec::new());
        write_line(&mut w, &row, 12.5).unwrap();
        bytes.extend(w.into_inner().unwrap());
        std::fs::write(dir.path().join("steps.csv"), &bytes).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let (head, line) = text.split_once('\n').unwrap();
        assert!(head.starts_with("strain_step,md_step,strain,") && head.ends_with(",wall_seconds"));
        assert_eq!(head.split(',').count(), line.trim_end().split(',').count());
        assert_eq!(read_rows(dir.path()).unwrap(), vec![row]);
        assert_eq!(read_walls(dir.path()).unwrap(), vec![(3, 12.5)]);
    }
}
