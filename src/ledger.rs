//! The energy ledger and momentum.

use nalgebra::Vector3;
use serde::Serialize;

use crate::engine::Engine;
use crate::forces::Potential;
use crate::system::System;

/// Kinetic energy `½ m Σ |v_i|²` and momentum `m Σ v_i` of `s`, each summed over the
/// particles in id order (left to right, per component), so that no storage order enters
/// them.
pub fn kinetic_and_momentum(s: &System) -> (f64, Vector3<f64>) {
    let (mut v2, mut p) = (0.0, Vector3::zeros());
    for k in s.slots_by_id() {
        let v = s.vel[k as usize];
        v2 += v.norm_squared();
        p += v;
    }
    (0.5 * s.mass * v2, p * s.mass)
}

/// Where every joule is at one step (reduced units: ε, m σ/τ).
///
/// `total = kinetic + contact + bond + broken`, where `broken` is the sum of `φ_b(r)` of
/// every bond at the moment it broke (LAMMPS tallies no such term). Without breaking the
/// total is conserved up to velocity Verlet's bounded O(dt²) error. Each break adds a
/// first-order error, the breaking defect (docs/model.md derives it); `defect` sums it
/// over the breaks so far, and `total − defect` is conserved to O(dt²) with breaking on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ledger {
    pub step: u64,
    pub time: f64,
    pub kinetic: f64,
    pub contact: f64,
    pub bond: f64,
    pub broken: f64,
    pub total: f64,
    /// `Σ ½ κ (r_n − r_eq) |r_n − r_{n−1}|` over the bonds broken so far (ε).
    pub defect: f64,
    pub momentum: [f64; 3],
    pub bonds: usize,
    pub breaks: usize,
}

impl Ledger {
    /// The ledger of `engine` now, with `potential` the energies its last step (or its
    /// setup) tallied.
    pub fn of(engine: &Engine, potential: Potential) -> Ledger {
        let s = engine.state();
        let (kinetic, momentum) = kinetic_and_momentum(s);
        let broken = s.broken.iter().map(|b| b.energy).sum::<f64>();
        let defect = s.broken.iter().map(|b| b.defect).sum::<f64>();
        let (contact, bond) = (potential.contact, potential.bond);
        Ledger {
            step: engine.steps_taken(),
            time: engine.steps_taken() as f64 * engine.dt(),
            kinetic,
            contact,
            bond,
            broken,
            total: kinetic + contact + bond + broken,
            defect,
            momentum: momentum.into(),
            bonds: s.bonds.len(),
            breaks: s.broken.len(),
        }
    }

    /// Relative error of the total against a reference ledger: `|E − E₀| / |E₀|`.
    pub fn relative_error(&self, reference: &Ledger) -> f64 {
        (self.total - reference.total).abs() / reference.total.abs().max(f64::MIN_POSITIVE)
    }

    /// Relative error of `total − defect` against a reference ledger: what is left of
    /// the error once the breaking defect is accounted for, O(dt²).
    pub fn relative_error_less_defect(&self, reference: &Ledger) -> f64 {
        let (e, e0) = (self.total - self.defect, reference.total - reference.defect);
        (e - e0).abs() / e0.abs().max(f64::MIN_POSITIVE)
    }
}
