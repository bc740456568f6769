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
