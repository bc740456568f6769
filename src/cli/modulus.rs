//! `fracnet modulus`: the exact static modulus of a scene's network.

use super::SceneArgs;
use anyhow::Result;
use fracnet::lattice::BondState;
use std::process::ExitCode;

/// Arguments of `fracnet modulus`.
#[derive(clap::Args, Debug)]
pub struct ModulusArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
}

pub fn run(a: ModulusArgs) -> Result<ExitCode> {
    let cfg = a.scene.resolve()?;
    let net = fracnet::build::network(&cfg)?;
    let loaded = net.loaded_bonds();
    let porous = net.count(BondState::Porous);
    let t = std::time::Instant::now();
    let joined = fracnet::connectivity::spans(&net);
    println!(
        "{}: {} atoms, {} bonds ({} removed by the porosity, {:.4} of the lattice's), porosity kind {}",
        cfg.name,
        net.present_atoms(),
        loaded,
        porous,
        porous as f64 / (loaded + porous) as f64,
        cfg.lattice.porosity_kind.name()
    );
    if !joined {
        // No path of intact bonds between the clamps: nothing carries a load.
        println!("static modulus: 0 (the clamps are not joined by intact bonds: the network carries no load)");
        return Ok(ExitCode::SUCCESS);
    }
    let m = fracnet::static_modulus::static_modulus(&net, cfg.strain.mode, cfg.dynamics.alpha)?;
    // A floppy network's modulus is zero; the solve (residual ~1e-12) leaves
    // rounding of ~1e-10. 1e-6 is far above that and far below the modulus
    // of any rigid network measured (0.25 at c = 0.3, 2.5 intact).
    if m.modulus.abs() < 1e-6 {
        println!(
            "static modulus: 0 (stress_sum / strain = {:.1e}, rounding: the clamps are joined, but by no rigid path of \
             intact bonds: the network is floppy, past rigidity percolation; {} CG iterations, {:.1} s)",
            m.modulus,
            m.iterations,
            t.elapsed().as_secs_f64()
        );
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "static modulus (stress_sum / strain): {:.4}  (top {:.4}, bottom {:.4}; {} CG iterations, residual {:.1e}, {:.1} s)",
        m.modulus,
        m.top,
        m.bottom,
        m.iterations,
        m.residual,
        t.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
