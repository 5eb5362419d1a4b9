//! The energy ledger and momentum.

use nalgebra::Vector3;
use serde::Serialize;

use crate::integrate::Engine;

/// Where every joule is at one step (reduced units: ε, m σ/τ).
///
/// `total = kinetic + contact + bond + broken` is conserved up to velocity Verlet's
/// bounded O(dt²) error; `broken` is the sum of `φ_b(r)` of every bond at the moment it
/// broke (LAMMPS tallies no such term).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ledger {
    pub step: u64,
    pub time: f64,
    pub kinetic: f64,
    pub contact: f64,
    pub bond: f64,
    pub broken: f64,
    pub total: f64,
    pub momentum: [f64; 3],
    pub bonds: usize,
    pub breaks: usize,
}

impl Ledger {
    /// The ledger of `engine` now. Its last force evaluation must have tallied energies.
    pub fn of(engine: &Engine) -> Ledger {
        debug_assert_eq!(
            engine.potential_step, engine.step,
            "energies not tallied at this step"
        );
        let s = &engine.sys;
        let kinetic = 0.5 * s.mass * s.vel.iter().map(|v| v.norm_squared()).sum::<f64>();
        let momentum: Vector3<f64> = s.vel.iter().sum::<Vector3<f64>>() * s.mass;
        let broken = s.broken.iter().map(|b| b.energy).sum::<f64>();
        let (contact, bond) = (engine.potential.contact, engine.potential.bond);
        Ledger {
            step: engine.step,
            time: engine.step as f64 * engine.dt,
            kinetic,
            contact,
            bond,
            broken,
            total: kinetic + contact + bond + broken,
            momentum: momentum.into(),
            bonds: s.bonds.len(),
            breaks: s.broken.len(),
        }
    }

    /// Relative error of the total against a reference ledger: `|E − E₀| / |E₀|`.
    pub fn relative_error(&self, reference: &Ledger) -> f64 {
        (self.total - reference.total).abs() / reference.total.abs().max(f64::MIN_POSITIVE)
    }
}
