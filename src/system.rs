//! Particle state, struct of arrays, and the bond list.

use nalgebra::Vector3;

use crate::model::BondPair;

/// A bond that broke: its ends as particle numbers (id − 1, whatever slots they occupy), the step it broke at, the energy `φ_b(r)` it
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

/// Everything the integrator advances, one slot per particle. Slot `k` holds the particle
/// with id `id[k]` (1-based, LAMMPS's atom id). Outside a running engine the slots are in id
/// order, `id[k] = k + 1`; a running engine keeps them in its storage order (see
/// [`crate::neighbor`]), and every output is written by id.
#[derive(Debug, Clone, Default)]
pub struct System {
    /// Id of the particle in each slot.
    pub id: Vec<u32>,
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
    /// Intact bonds between slots, in LAMMPS storage order: by owner id, then in the order
    /// read. Moving the particles between slots relabels the ends, never the order.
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

    /// Sort bonds into LAMMPS storage order (by owner id, keeping the given order within an
    /// owner) so that bond-order tie breaks match `fix bond/break`.
    pub fn sort_bonds(&mut self) {
        let id = &self.id;
        self.bonds.sort_by_key(|b| id[b.i as usize]);
    }

    /// Ids `1..=N` in slot order: the labelling of a freshly built state.
    pub fn assign_ids(&mut self) {
        self.id = (1..=self.pos.len() as u32).collect();
    }

    /// The slot of each id: `slots_by_id()[id − 1]`.
    pub fn slots_by_id(&self) -> Vec<u32> {
        let mut slot = vec![0; self.id.len()];
        for (k, &id) in self.id.iter().enumerate() {
            slot[id as usize - 1] = k as u32;
        }
        slot
    }

    /// The values of a per-particle array `a` of this system, in id order.
    pub fn in_id_order<T: Copy>(&self, a: &[T]) -> Vec<T> {
        self.slots_by_id().iter().map(|&k| a[k as usize]).collect()
    }

    /// The particle number (id − 1) in slot `k`.
    pub fn number(&self, k: usize) -> u32 {
        self.id[k] - 1
    }

    /// Move the particles between slots: the particle in slot `order[s]` goes to slot `s`.
    /// Every per-particle array moves alike and the bonds' ends are relabelled; the bond
    /// order is kept.
    pub fn permute(&mut self, order: &[u32], scratch: &mut Scratch) {
        fn apply<T: Copy>(a: &mut Vec<T>, order: &[u32], spare: &mut Vec<T>) {
            spare.clear();
            spare.extend(order.iter().map(|&i| a[i as usize]));
            std::mem::swap(a, spare);
        }
        for a in [&mut self.pos, &mut self.vel, &mut self.force] {
            apply(a, order, &mut scratch.vectors);
        }
        for a in [&mut self.body, &mut self.id] {
            apply(a, order, &mut scratch.numbers);
        }
        let new_slot = &mut scratch.numbers;
        new_slot.clear();
        new_slot.resize(order.len(), 0);
        for (s, &i) in order.iter().enumerate() {
            new_slot[i as usize] = s as u32;
        }
        for b in &mut self.bonds {
            b.i = new_slot[b.i as usize];
            b.j = new_slot[b.j as usize];
        }
    }

    /// Put the slots in id order, `id[k] = k + 1`.
    pub fn sort_by_id(&mut self) {
        let order = self.slots_by_id();
        self.permute(&order, &mut Scratch::default());
    }
}

/// Buffers that [`System::permute`] reuses, so that moving particles allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    vectors: Vec<Vector3<f64>>,
    numbers: Vec<u32>,
}
