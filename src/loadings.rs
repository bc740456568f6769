//! The loadings a scene can be built from: the candidates of the break study
//! (`docs/break_study.md`), each a set of `--set` overrides of the `paper`
//! scene and the reading of the paper's strain it is compared under. Data
//! below both the scenes (`config/scenes.rs`, which builds the `paper*`
//! scenes from two of them) and the study (`break_study.rs`, which runs and
//! scores them): it imports neither.

use crate::error::{Error, Result};
use crate::protocol::Convention;

/// A loading to try.
pub struct Candidate {
    /// Short name (the run directories' prefix).
    pub name: &'static str,
    /// What it does and why it is tried.
    pub why: &'static str,
    /// The reading of the paper's strain and stress it is compared under.
    pub convention: Convention,
    /// Its `--set` overrides of the `paper` scene (the convention's strain
    /// step included).
    pub sets: &'static [&'static str],
}

const STEP2: &str = "strain.increment=0.00145";

/// The candidates, in the order of the study.
pub const CANDIDATES: [Candidate; 14] = [
    Candidate {
        name: "jumprows1",
        why: "the clamps jump apart by de H/2 per step, the rows next to them damped: the `paper-literal` scenes",
        convention: Convention::Separation,
        // It tears along its clamps well before 0.06 (the full-scale
        // reproduction); 0.06 halves its cost and cannot change rule (a).
        sets: &["lattice.damped_rows=1", "strain.max_strain=0.06"],
    },
    Candidate {
        name: "grip1jump1",
        why: "the jump, no damped rows, the row next to each clamp a grip (bonds unbreakable, no porosity)",
        convention: Convention::Separation,
        sets: &["lattice.damped_rows=0", "lattice.grip_rows=1"],
    },
    Candidate {
        name: "grip2jump1",
        why: "the jump with grips two rows deep",
        convention: Convention::Separation,
        sets: &["lattice.damped_rows=0", "lattice.grip_rows=2"],
    },
    Candidate {
        name: "grip3jump1",
        why: "the jump with grips three rows deep",
        convention: Convention::Separation,
        sets: &["lattice.damped_rows=0", "lattice.grip_rows=3"],
    },
    Candidate {
        name: "affine1",
        why: "every atom follows the affine strain at each step ('a deformation of each spring, hence into atoms motion'), no damped rows",
        convention: Convention::Separation,
        sets: &["strain.mode=affine", "lattice.damped_rows=0"],
    },
    Candidate {
        name: "affinerows1",
        why: "affine steps with the rows next to the clamps damped",
        convention: Convention::Separation,
        sets: &["strain.mode=affine", "lattice.damped_rows=1"],
    },
    Candidate {
        name: "ramp1",
        why: "the clamps move at constant speed over each interval, no damped rows",
        convention: Convention::Separation,
        sets: &["strain.ramp=true", "lattice.damped_rows=0"],
    },
    Candidate {
        name: "ramprows1",
        why: "the ramp with the rows next to the clamps damped",
        convention: Convention::Separation,
        sets: &["strain.ramp=true", "lattice.damped_rows=1"],
    },
    Candidate {
        name: "affine2",
        why: "affine steps, read per clamp: the paper's de is a real step of 0.00145 (a jump of that size would break the clamp bonds outright)",
        convention: Convention::PerClamp,
        sets: &["strain.mode=affine", "lattice.damped_rows=0", STEP2],
    },
    Candidate {
        name: "affinerows2",
        why: "affine steps of 0.00145 with the rows next to the clamps damped",
        convention: Convention::PerClamp,
        sets: &["strain.mode=affine", "lattice.damped_rows=1", STEP2],
    },
    Candidate {
        name: "ramp2",
        why: "the ramp, read per clamp (0.00145 per interval)",
        convention: Convention::PerClamp,
        sets: &["strain.ramp=true", "lattice.damped_rows=0", STEP2],
    },
    Candidate {
        name: "ramprows2",
        why: "the ramp of 0.00145 per interval with the rows next to the clamps damped",
        convention: Convention::PerClamp,
        sets: &["strain.ramp=true", "lattice.damped_rows=1", STEP2],
    },
    Candidate {
        name: "pores5affinerows2",
        why: "affinerows2 with the porosity read as discs of missing bonds of radius 5 (the reading whose MD stiffness is the paper's 0.70)",
        convention: Convention::PerClamp,
        sets: &[
            "strain.mode=affine",
            "lattice.damped_rows=1",
            STEP2,
            "lattice.porosity_kind=pores",
            "lattice.pore_radius=5",
        ],
    },
    Candidate {
        name: "pores5affinerows1",
        why: "affinerows1 with the porosity read as discs of missing bonds of radius 5",
        convention: Convention::Separation,
        sets: &[
            "strain.mode=affine",
            "lattice.damped_rows=1",
            "lattice.porosity_kind=pores",
            "lattice.pore_radius=5",
        ],
    },
];

/// The candidate called `name`.
pub fn candidate(name: &str) -> Result<&'static Candidate> {
    CANDIDATES.iter().find(|c| c.name == name).ok_or_else(|| {
        let names: Vec<&str> = CANDIDATES.iter().map(|c| c.name).collect();
        Error::invalid(
            "candidate",
            name,
            &format!("is not a candidate of the study; they are {}", names.join(", ")),
        )
    })
}
