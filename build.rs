//! Sets `cfg(avx512)` when the build targets an x86-64 CPU with AVX-512
//! F, BW and VL (the lattice kernel's eight-wide path; see
//! `src/integrate/lattice_kernel/bond_forces.rs`).

fn main() {
    println!("cargo::rustc-check-cfg=cfg(avx512)");
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let features = std::env::var("CARGO_CFG_TARGET_FEATURE").unwrap_or_default();
    let has = |f: &str| features.split(',').any(|x| x == f);
    if arch == "x86_64" && has("avx512f") && has("avx512bw") && has("avx512vl") {
        println!("cargo::rustc-cfg=avx512");
    }
}
