//! What several test binaries share: the vector path the kernels run on, and
//! how a check of a path this CPU lacks is reported. Each binary uses a part
//! of it.
#![allow(dead_code)]

use fracnet::integrate::Simd;

/// A check of path `path` on a CPU without it: said, not passed in silence;
/// and a failure where `FRACNET_REQUIRE_SIMD` names the path (`.ci/run` names
/// the paths that /proc/cpuinfo says this CPU has), which must then have been
/// checked.
pub fn skipped(path: Simd, what: &str) {
    let required = std::env::var("FRACNET_REQUIRE_SIMD").unwrap_or_default();
    assert!(
        !required.split(',').any(|p| p.trim() == path.name()),
        "FRACNET_REQUIRE_SIMD={required} but this CPU has no {}: {what} went unchecked",
        path.name()
    );
    eprintln!("SKIPPED on this CPU (no {}): {what}", path.name());
}

/// The kernels' vector path: this CPU's fastest, or `FRACNET_SIMD`'s.
pub fn simd() -> fracnet::integrate::SimdPath {
    fracnet::build::simd(fracnet::integrate::Simd::Auto).expect("FRACNET_SIMD names a path this CPU has")
}
