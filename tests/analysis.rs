//! The crack analysis estimators on data of known exponent, and their input checks.

use approx::assert_abs_diff_eq;
use fracnet::analysis::{awc, input, mass, minmax, synthetic, wavelet};
use std::path::Path;

#[derive(serde::Deserialize)]
struct Case {
    signal: String,
    wavelet: String,
    level: usize,
    x: Vec<f64>,
    coeffs: Vec<Vec<f64>>,
}

#[derive(serde::Deserialize)]
struct Fixture {
    cases: Vec<Case>,
    filters: std::collections::HashMap<String, Vec<f64>>,
}

fn fixture() -> Fixture {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/dwt_fixture.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn which(name: &str) -> wavelet::Daubechies {
    match name {
        "db4" => wavelet::Daubechies::Db4,
        "db12" => wavelet::Daubechies::Db12,
        other => panic!("unexpected wavelet {other}"),
    }
}

#[test]
fn the_dwt_matches_pywavelets_to_1e_12() {
    let f = fixture();
    assert_eq!(f.cases.len(), 4);
    for (name, h) in &f.filters {
        assert_eq!(which(name).low_pass(), h.as_slice(), "{name} filter");
        // Orthonormal filters sum to sqrt(2): 1e-15 is rounding over 24 taps.
        assert_abs_diff_eq!(h.iter().sum::<f64>(), 2f64.sqrt(), epsilon = 1e-15);
    }
    for c in &f.cases {
        let ours = wavelet::wavedec(&c.x, which(&c.wavelet), c.level);
        assert_eq!(ours.len(), c.coeffs.len());
        let mut worst: f64 = 0.0;
        for (a, b) in ours.iter().zip(&c.coeffs) {
            assert_eq!(a.len(), b.len());
            for (p, q) in a.iter().zip(b) {
                worst = worst.max((p - q).abs());
            }
        }
        // 1e-12 on coefficients of size ~30 (the random walk): a few ulps of
        // the 24-term sums, accumulated over 5 levels.
        assert!(worst < 1e-12, "{} {}: {worst}", c.signal, c.wavelet);
    }
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt(),
    )
}

#[test]
fn awc_recovers_the_hurst_exponent_of_fbm() {
    for h in [0.4, 0.6, 0.8] {
        for w in [wavelet::Daubechies::Db4, wavelet::Daubechies::Db12] {
            let est: Vec<f64> = (0..20)
                .map(|k| {
                    let z = synthetic::fbm(1024, h, 1000 + k);
                    let opts = awc::Awc {
                        wavelet: w,
                        ..awc::Awc::default()
                    };
                    awc::estimate(&z, 1.0, &opts).unwrap().zeta
                })
                .collect();
            let (m, _) = mean_std(&est);
            // SPEC section 3: the mean over 20 realisations within 0.05 of H.
            assert!((m - h).abs() < 0.05, "H = {h}, {w:?}: mean {m}");
        }
    }
}

#[test]
fn minmax_reads_high_but_follows_h() {
    let mut previous = 0.0;
    for h in [0.4, 0.6, 0.8] {
        let est: Vec<f64> = (0..20)
            .map(|k| {
                minmax::estimate(&synthetic::fbm(1024, h, 2000 + k), 1.0, None, None)
                    .unwrap()
                    .zeta
            })
            .collect();
        let (m, _) = mean_std(&est);
        // Known bias (SPEC: +0.05 to +0.12 at 1024 points): it must not read
        // low by more than 0.05, nor high by more than 0.15, and must grow with H.
        assert!(m - h > -0.05 && m - h < 0.15, "H = {h}: min-max mean {m}");
        assert!(m > previous);
        previous = m;
    }
}

#[test]
fn average_mass_finds_the_dimension_of_known_curves() {
    let koch = synthetic::koch(7);
    let d = mass::estimate(&koch, None, None).unwrap().dimension;
    // SPEC: within 0.02 of ln 4 / ln 3.
    assert_abs_diff_eq!(d, 4f64.ln() / 3f64.ln(), epsilon = 0.02);
    let line: Vec<[f64; 2]> = (0..2000).map(|i| [i as f64 * 0.01, 0.5 * i as f64 * 0.01]).collect();
    let d = mass::estimate(&line, None, None).unwrap().dimension;
    // A straight line: N(r) = 2 r / spacing + 1, slope just under 1 at small r.
    assert_abs_diff_eq!(d, 1.0, epsilon = 0.03);
    let circle: Vec<[f64; 2]> = (0..4000)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 4000.0;
            [10.0 * t.cos(), 10.0 * t.sin()]
        })
        .collect();
    let d = mass::estimate(&circle, None, None).unwrap().dimension;
    // A circle of radius 10 probed up to r = 4: curvature bends N(r) by O((r/R)^2).
    assert_abs_diff_eq!(d, 1.0, epsilon = 0.03);
}

#[test]
fn bad_profiles_get_clear_errors() {
    let p = Path::new("p.csv");
    let err = |text: &str| {
        input::parse_pairs(text, p)
            .and_then(|pairs| input::profile(&pairs, p, 8))
            .unwrap_err()
            .to_string()
    };
    assert!(err("x,z\n0,1\n1,nan\n").contains("p.csv:3"));
    assert!(err("x,z\n").contains("no data"));
    assert!(err("").contains("no data"));
    assert!(err("0,1\n1,2\n2,3\n").contains("fewer than the 8"));
    assert!(err("0,1\n1,2\n1,3\n2,1\n3,1\n4,1\n5,1\n6,1\n").contains("does not increase"));
    // A length that is not a power of two: the centred 512 points of 700 are used.
    let z = synthetic::fbm(700, 0.6, 1);
    let r = awc::estimate(&z, 1.0, &awc::Awc::default()).unwrap();
    assert_eq!((r.points_used, r.points_dropped), (512, 188));
}
