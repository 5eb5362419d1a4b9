//! Material parameters, with units and defaults.

use serde::{Deserialize, Serialize};

use super::{Bond, Contact};

/// The material: three model parameters (ε, κ, r_cut) and the particle's σ and mass.
/// Reduced Lennard-Jones units: lengths in σ, energies in ε, masses in m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Contact strength ε (energy unit); resistance to compression. Default 1.
    pub epsilon: f64,
    /// Particle diameter σ (length unit). Default 1.
    pub sigma: f64,
    /// Particle mass m (mass unit). Default 1.
    pub mass: f64,
    /// Bond stiffness κ (ε/σ²); cohesion. 0 means no bonds at all. Default 100.
    pub kappa: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            epsilon: 1.0,
            sigma: 1.0,
            mass: 1.0,
            kappa: 100.0,
        }
    }
}

impl Material {
    /// Lattice spacing and bond rest length `r_eq = 2^(1/6) σ`.
    pub fn r_eq(&self) -> f64 {
        super::contact::r_eq(self.sigma)
    }

    /// The contact term of this material.
    pub fn contact(&self) -> Contact {
        Contact::new(self.epsilon, self.sigma)
    }

    /// The bond term of this material.
    pub fn bond(&self) -> Bond {
        Bond::new(self.kappa, self.r_eq())
    }
}
