//! The four cells of Table 1 and the paper's values for them, and the two
//! quasi-static rows (T* -> 0) that fracnet adds to it.

use super::*;

/// A value of the paper, with its stated spread when it gives one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperValue {
    /// The value.
    pub value: f64,
    /// Its "+-", if stated.
    pub spread: Option<f64>,
}

pub(super) const fn paper(value: f64) -> Option<PaperValue> {
    Some(PaperValue { value, spread: None })
}

const fn paper_pm(value: f64, spread: f64) -> Option<PaperValue> {
    Some(PaperValue {
        value,
        spread: Some(spread),
    })
}

/// One cell of Table 1 and what the paper reports for it.
#[derive(Clone, Copy, Debug)]
pub struct Cell {
    /// The scene that runs it at full scale.
    pub scene: &'static str,
    /// Porosity c.
    pub c: f64,
    /// MD steps per strain step at full scale (0: the quasi-static solver).
    pub n: u64,
    /// The paper's T*.
    pub t_star: f64,
    /// Strain at sigma_max.
    pub eps_at_sigma_max: Option<PaperValue>,
    /// sigma_max.
    pub sigma_max: Option<PaperValue>,
    /// Strain at complete failure.
    pub eps_max: Option<PaperValue>,
    /// Stiffness after eps = 0.005.
    pub stiffness: Option<PaperValue>,
    /// Intercept of the stiffness fit.
    pub stress_offset: Option<PaperValue>,
    /// Bonds broken at the end.
    pub broken_bonds: Option<PaperValue>,
    /// AWC roughness exponent.
    pub zeta_awc: Option<PaperValue>,
    /// Min-max roughness exponent.
    pub zeta_minmax: Option<PaperValue>,
    /// Crossover length of the crack profiles, spacings (the paper: ~100 at
    /// T* = 8, "larger" at T* = 80: no number).
    pub crossover: Option<PaperValue>,
}

/// A row of the static limit: the paper has no number for it.
const fn quasi_static(scene: &'static str, c: f64) -> Cell {
    Cell {
        scene,
        c,
        n: 0,
        t_star: 0.0,
        eps_at_sigma_max: None,
        sigma_max: None,
        eps_max: None,
        stiffness: None,
        stress_offset: None,
        broken_bonds: None,
        zeta_awc: None,
        zeta_minmax: None,
        crossover: None,
    }
}

/// The four cells, with the values of `SPEC.md` section 2 (the paper's
/// Table 1 and text), then the two quasi-static rows. Each value is compared
/// only on the samples the paper states it for (`CLAIMS.md`): the broken
/// bonds, the roughness exponents and the crossover on the porous cells
/// (its profiles and cavities are of c = 0.3), the stress offset, which it
/// calls independent of the disorder, on all four by their T*.
pub const CELLS: [Cell; 6] = [
    Cell {
        scene: "paper-intact",
        c: 0.0,
        n: 100_000,
        t_star: 80.0,
        eps_at_sigma_max: paper(0.014),
        sigma_max: paper(0.029),
        eps_max: paper(0.024),
        stiffness: paper_pm(2.5, 0.2),
        // "Independent of the disorder": the porous cells' offset at this T*.
        stress_offset: paper(2e-3),
        broken_bonds: None,
        // The paper's profiles and cavities are of the porous samples only.
        zeta_awc: None,
        zeta_minmax: None,
        crossover: None,
    },
    Cell {
        scene: "paper-intact-cold",
        c: 0.0,
        n: 1_000_000,
        t_star: 8.0,
        eps_at_sigma_max: paper(0.0096),
        sigma_max: paper(0.024),
        eps_max: paper(0.012),
        stiffness: paper_pm(2.5, 0.2),
        stress_offset: paper(2e-4),
        broken_bonds: None,
        zeta_awc: None,
        zeta_minmax: None,
        crossover: None,
    },
    Cell {
        scene: "paper",
        c: 0.3,
        n: 100_000,
        t_star: 80.0,
        eps_at_sigma_max: paper(0.023),
        sigma_max: paper(0.017),
        eps_max: paper(0.029),
        stiffness: paper_pm(0.70, 0.04),
        stress_offset: paper(2e-3),
        broken_bonds: paper(241.0),
        zeta_awc: paper_pm(0.60, 0.07),
        zeta_minmax: paper_pm(0.65, 0.1),
        crossover: None,
    },
    Cell {
        scene: "paper-cold",
        c: 0.3,
        n: 1_000_000,
        t_star: 8.0,
        eps_at_sigma_max: paper(0.022),
        sigma_max: paper(0.013),
        eps_max: paper(0.026),
        stiffness: paper_pm(0.70, 0.04),
        stress_offset: paper(2e-4),
        broken_bonds: paper(209.0),
        zeta_awc: paper_pm(0.55, 0.1),
        zeta_minmax: paper_pm(0.55, 0.02),
        crossover: paper(100.0),
    },
    quasi_static("paper-intact-quasi-static", 0.0),
    quasi_static("paper-quasi-static", 0.3),
];

impl Cell {
    /// Whether the cell is a row of the static limit (the quasi-static solver).
    pub const fn is_quasi_static(&self) -> bool {
        self.n == 0
    }

    /// The paper's values in fracnet's units under `convention`: strains
    /// and stresses (the stress offset too) times its factor; the stiffness,
    /// counts, exponents and lengths unchanged.
    pub fn in_convention(&self, convention: crate::protocol::Convention) -> Cell {
        let k = convention.paper_factor();
        let scale = |v: Option<PaperValue>| {
            v.map(|p| PaperValue {
                value: p.value * k,
                spread: p.spread.map(|s| s * k),
            })
        };
        Cell {
            eps_at_sigma_max: scale(self.eps_at_sigma_max),
            sigma_max: scale(self.sigma_max),
            eps_max: scale(self.eps_max),
            stress_offset: scale(self.stress_offset),
            ..*self
        }
    }
}
