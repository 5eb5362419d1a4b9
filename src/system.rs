//! Particle state, struct of arrays, and the bond list.

use nalgebra::Vector3;

use crate::model::BondPair;

/// A bond that broke: its ends (0-based), the step it broke at, the energy `φ_b(r)` it
/// carried off at its length `r` then, and its breaking defect (see
/// [`crate::ledger::Ledger::defect`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrokenBond {
    pub bond: BondPair,
    pub step: u64,
    pub length: f64,
    pub energy: f64,
    pub defect: f64,
}

/// Everything the integrator advances. Particle `k` (0-based) has id `k + 1`.
#[derive(Debug, Clone, Default)]
pub struct System {
    /// Positions (σ).
    pub pos: Vec<Vector3<f64>>,
    /// Velocities (σ/τ).
    pub vel: Vec<Vector3<f64>>,
    /// Forces at the current positions (ε/σ).
    pub force: Vec<Vector3<f64>>,
    /// Body index of each particle (0-based; the LAMMPS atom type is `body + 1`).
    pub body: Vec<u32>,
    /// Mass of every particle (m): the model is mono-disperse.
    pub mass: f64,
    /// Intact bonds, in LAMMPS storage order: by owner, then in the order read.
    pub bonds: Vec<BondPair>,
    /// Bonds broken so far, in the order they broke.
    pub broken: Vec<BrokenBond>,
    /// Body names, indexed by body.
    pub body_names: Vec<String>,
}

impl System {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Sort bonds into LAMMPS storage order (by owner, keeping the given order within an
    /// owner) so that bond-order tie breaks match `fix bond/break`.
    pub fn sort_bonds(&mut self) {
        self.bonds.sort_by_key(|b| b.i);
    }
}
