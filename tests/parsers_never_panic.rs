//! Property tests: no input makes the readers of configurations, LAMMPS
//! data files and state files panic. Each gets arbitrary text or bytes and,
//! more to the point, valid files with one part mangled (a value replaced,
//! a line cut, bytes flipped or dropped); each must answer with a value or
//! an error, and an accepted file must hold together.

use fracnet::config::Config;
use fracnet::integrate::State;
use fracnet::lattice::Triangular;
use fracnet::output::state;
use proptest::prelude::*;
use std::path::Path;

/// Tokens that have broken parsers: huge and negative counts, floats where
/// integers go, non-numbers, empty strings.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("1e20".to_string()),
        Just("-1".to_string()),
        Just("18446744073709551616".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("\"\"".to_string()),
        Just("0".to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| v.to_string()),
        "[a-z_\"\\[\\]{}=.,-]{0,12}",
    ]
}

fn small_lattice() -> (fracnet::lattice::Network, State) {
    let net = Triangular {
        nx: 4,
        ny: 5,
        periodic_x: false,
    }
    .build(1);
    let mut s = State::at_rest(net.atoms());
    s.ux[7] = 0.01;
    (net, s)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn the_config_loader_never_panics_on_text(text in "\\PC{0,200}") {
        if let Ok(c) = Config::from_toml(&text, "test") {
            let _ = c.validate();
        }
    }

    #[test]
    fn the_config_loader_never_panics_on_a_mangled_value(line in 0usize..200, value in token()) {
        let good = Config::scene("quick").unwrap().to_toml();
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        let k = line % lines.len();
        if let Some((key, _)) = lines[k].clone().split_once('=') {
            lines[k] = format!("{key}= {value}");
        }
        if let Ok(c) = Config::from_toml(&lines.join("\n"), "test") {
            let _ = c.validate();
        }
    }

    #[test]
    fn the_data_reader_never_panics(line in 0usize..200, field in 0usize..8, value in token(), cut in any::<bool>()) {
        let (net, s) = small_lattice();
        let good = fracnet::lammps::data::write_string(&net, &s, "test");
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        let k = line % lines.len();
        let mut words: Vec<String> = lines[k].split_whitespace().map(str::to_string).collect();
        if !words.is_empty() {
            let f = field % words.len();
            words[f] = value;
        }
        lines[k] = words.join(" ");
        if cut {
            lines.truncate(k + 1);
        }
        if let Ok(read) = fracnet::lammps::data::parse(&lines.join("\n"), Path::new("test.data")) {
            // Accepted: every bond names atoms that exist.
            prop_assert!(read.bond_i.iter().chain(&read.bond_j).all(|&a| (a as usize) < read.atoms()));
        }
    }

    #[test]
    fn the_data_reader_never_panics_on_text(text in "\\PC{0,300}") {
        let _ = fracnet::lammps::data::parse(&text, Path::new("test.data"));
    }

    #[test]
    fn the_state_reader_never_panics(flips in prop::collection::vec((any::<usize>(), any::<u8>()), 0..6), cut in any::<Option<usize>>(), header in any::<Option<(usize, usize)>>()) {
        let (net, s) = small_lattice();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.state");
        state::write(&p, &net, &s, 0.001).unwrap();
        let mut bytes = std::fs::read(&p).unwrap();
        let header_end = bytes.iter().position(|&b| b == b'\n').unwrap();
        if let Some((at, value)) = header {
            // A number of the header replaced by another.
            let text = String::from_utf8(bytes[..header_end].to_vec()).unwrap();
            let digits: Vec<usize> = text.match_indices(|c: char| c.is_ascii_digit()).map(|(i, _)| i).collect();
            let i = digits[at % digits.len()];
            let mut t = text.clone();
            t.replace_range(i..i + 1, &value.to_string());
            let mut b = t.into_bytes();
            b.extend_from_slice(&bytes[header_end..]);
            bytes = b;
        }
        for (at, v) in flips {
            let i = at % bytes.len();
            bytes[i] ^= v;
        }
        if let Some(c) = cut {
            bytes.truncate(c % (bytes.len() + 1));
        }
        std::fs::write(&p, &bytes).unwrap();
        if let Ok(snap) = state::read(&p) {
            let n = snap.net.atoms();
            prop_assert!(snap.state.ux.len() == n && snap.net.bond_i.iter().all(|&a| (a as usize) < n));
            if let Some(l) = snap.net.lattice {
                prop_assert_eq!(l.nx * l.ny, n);
            }
        }
    }
}
