//! The time step: velocity Verlet in LAMMPS's stage order.

use std::time::Instant;

use nalgebra::Vector3;
use serde::Serialize;

use crate::forces::{apply_bond, bond_forces, contact_forces, Potential};
use crate::model::{bond_rsq, Bond, BreakRule, Contact, Material, Nominations};
use crate::neighbor::NeighborList;
use crate::system::{BrokenBond, System};

/// Wall-clock seconds spent in each stage of the step, summed over the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Half kicks and drift (with the rebuild test).
    pub integrate: f64,
    /// Neighbour-list builds.
    pub neighbor: f64,
    /// Contact pair loop.
    pub contact: f64,
    /// Bond loop, with the fused over-stretch test.
    pub bonds: f64,
    /// Break rule and bond removal.
    pub breaking: f64,
}

/// Seconds since `t`, and reset `t` to now.
fn lap(t: &mut Instant) -> f64 {
    let now = Instant::now();
    let s = (now - *t).as_secs_f64();
    *t = now;
    s
}

/// Bond failure settings: bonds longer than `r_cut` (σ) break under `rule`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breaking {
    pub r_cut: f64,
    pub rule: BreakRule,
}

/// The state and everything one step needs. The engine does only the work the scene
/// asks for: without bonds there is no bond loop, without breaking no break check.
#[derive(Debug, Clone)]
pub struct Engine {
    pub sys: System,
    pub nl: NeighborList,
    contact: Contact,
    bond: Option<Bond>,
    breaking: Option<Breaking>,
    /// Time step (τ).
    pub dt: f64,
    /// Steps taken.
    pub step: u64,
    /// Potential energy of the last force evaluation that tallied it, and its step.
    pub potential: Potential,
    pub potential_step: u64,
    /// Time spent per stage.
    pub times: StageTimes,
    nominations: Nominations,
    candidates: Vec<(u32, f64)>,
    breaking_now: Vec<u32>,
}

impl Engine {
    /// An engine at step 0: neighbour list built and forces (with energies) evaluated.
    pub fn new(
        sys: System,
        material: &Material,
        breaking: Option<Breaking>,
        dt: f64,
        skin: f64,
    ) -> Self {
        let mut engine = Engine::assemble(sys, material, breaking, dt, skin);
        engine.start(None);
        engine
    }

    /// An engine continuing a run at `step`: the neighbour list is rebuilt from the
    /// positions of its last build (`at_build`, see
    /// [`NeighborList::positions_at_build`]) and forces are evaluated at `sys.pos`, so the
    /// continued run is bit-identical to one that never stopped. `builds` restores the
    /// rebuild counter.
    #[allow(clippy::too_many_arguments)]
    pub fn resume(
        sys: System,
        material: &Material,
        breaking: Option<Breaking>,
        dt: f64,
        skin: f64,
        step: u64,
        at_build: &[Vector3<f64>],
        builds: u64,
    ) -> Self {
        let mut engine = Engine::assemble(sys, material, breaking, dt, skin);
        engine.step = step;
        engine.start(Some(at_build));
        engine.nl.builds = builds;
        engine
    }

    /// The engine's parts, before any neighbour list or force exists. Only the terms the
    /// scene needs are set up: no bonds, no bond term; no bond term, no breaking.
    fn assemble(
        sys: System,
        material: &Material,
        breaking: Option<Breaking>,
        dt: f64,
        skin: f64,
    ) -> Self {
        let contact = material.contact();
        let bond = (!sys.bonds.is_empty() && material.kappa > 0.0).then(|| material.bond());
        let breaking = if bond.is_some() { breaking } else { None };
        Engine {
            sys,
            nl: NeighborList::new(contact.cutoff(), skin),
            contact,
            bond,
            breaking,
            dt,
            step: 0,
            potential: Potential::default(),
            potential_step: 0,
            times: StageTimes::default(),
            nominations: Nominations::default(),
            candidates: Vec::new(),
            breaking_now: Vec::new(),
        }
    }

    /// Build the neighbour list from `at_build` (the current positions when `None`) and
    /// evaluate forces and energies at the current positions, with no break check
    /// (LAMMPS's setup does none either).
    fn start(&mut self, at_build: Option<&[Vector3<f64>]>) {
        self.nl.build(at_build.unwrap_or(&self.sys.pos));
        self.sys
            .force
            .iter_mut()
            .for_each(|f| *f = Vector3::zeros());
        self.compute_forces(true, false);
    }

    /// One velocity-Verlet step, stage by stage as LAMMPS's `Verlet::run` orders them:
    ///
    /// 1. half kick `v += ½ dt F/m`;
    /// 2. drift `x += dt v`;
    /// 3. break check on the new positions;
    /// 4. neighbour rebuild if needed;
    /// 5. forces at the new positions (broken bonds already gone);
    /// 6. half kick.
    ///
    /// Energies are tallied when `tally`. Returns the number of bonds broken at this step.
    pub fn step(&mut self, tally: bool) -> usize {
        let mut clock = Instant::now();
        let dtfm = 0.5 * self.dt / self.sys.mass;
        let dt = self.dt;
        let mut moved = false;
        let sys = &mut self.sys;
        for (i, ((x, v), f)) in sys
            .pos
            .iter_mut()
            .zip(sys.vel.iter_mut())
            .zip(sys.force.iter_mut())
            .enumerate()
        {
            *v += *f * dtfm;
            // F is spent: clear it here, for stage 5 to accumulate into, saving a pass.
            *f = Vector3::zeros();
            *x += *v * dt;
            moved |= self.nl.moved_too_far(i, x);
        }
        self.step += 1;
        self.times.integrate += lap(&mut clock);
        if moved {
            self.nl.build(&self.sys.pos);
            self.times.neighbor += lap(&mut clock);
        }
        let breaks = self.compute_forces(tally, true);
        clock = Instant::now();
        for (v, f) in self.sys.vel.iter_mut().zip(&self.sys.force) {
            *v += f * dtfm;
        }
        self.times.integrate += lap(&mut clock);
        breaks
    }

    /// Stages 3 and 5: forces, accumulated into the cleared force array, at the current positions (energies when `tally`), and, when
    /// `check_breaks`, the break check fused into the bond loop: over-stretched bonds are
    /// set aside, the rule decides which break, the survivors' forces are applied and the
    /// broken ones removed, each booking its energy `φ_b(r)` at its current length. No
    /// force depends on a bond that breaks now, so this equals LAMMPS's break-then-force
    /// order. Returns the number of bonds broken.
    fn compute_forces(&mut self, tally: bool, check_breaks: bool) -> usize {
        let mut clock = Instant::now();
        let sys = &mut self.sys;
        let contact = contact_forces(&self.contact, &self.nl, &sys.pos, &mut sys.force, tally);
        self.times.contact += lap(&mut clock);
        let mut bond_energy = 0.0;
        let mut breaks = 0;
        if let Some(bond) = self.bond {
            let defer_sq = match (check_breaks, self.breaking) {
                (true, Some(b)) => b.r_cut * b.r_cut,
                _ => f64::INFINITY,
            };
            self.candidates.clear();
            bond_energy = bond_forces(
                &bond,
                &sys.bonds,
                &sys.pos,
                &mut sys.force,
                tally,
                defer_sq,
                &mut self.candidates,
            );
            self.times.bonds += lap(&mut clock);
            if let (false, Some(breaking)) = (self.candidates.is_empty(), self.breaking) {
                breaking.rule.select(
                    &sys.bonds,
                    &self.candidates,
                    sys.pos.len(),
                    &mut self.nominations,
                    &mut self.breaking_now,
                );
                let mut gone = self.breaking_now.iter().peekable();
                for &(k, _) in &self.candidates {
                    if gone.next_if_eq(&&k).is_none() {
                        bond_energy += apply_bond(
                            &bond,
                            sys.bonds[k as usize],
                            &sys.pos,
                            &mut sys.force,
                            tally,
                        );
                    }
                }
                breaks = self.remove_broken(&bond);
                self.times.breaking += lap(&mut clock);
            }
        }
        if tally {
            self.potential = Potential {
                contact,
                bond: bond_energy,
            };
            self.potential_step = self.step;
        }
        breaks
    }

    /// Remove the bonds in `breaking_now` (ascending indices), keeping the order of the
    /// rest as LAMMPS's shift-down removal does, and book each one's energy.
    fn remove_broken(&mut self, bond: &Bond) -> usize {
        let sys = &mut self.sys;
        for &k in &self.breaking_now {
            let b = sys.bonds[k as usize];
            let (_, rsq) = bond_rsq(&sys.pos, b);
            let length = rsq.sqrt();
            sys.broken.push(BrokenBond {
                bond: b,
                step: self.step,
                length,
                energy: bond.energy(length),
            });
        }
        let mut gone = self.breaking_now.iter().peekable();
        let mut k = 0u32;
        sys.bonds.retain(|_| {
            let broken = gone.next_if_eq(&&k).is_some();
            k += 1;
            !broken
        });
        self.breaking_now.len()
    }

    /// The contact term in use.
    pub fn contact(&self) -> &Contact {
        &self.contact
    }

    /// The bond term, when the scene has bonds.
    pub fn bond(&self) -> Option<&Bond> {
        self.bond.as_ref()
    }

    /// The breaking settings, when bonds can break.
    pub fn breaking(&self) -> Option<Breaking> {
        self.breaking
    }

    /// First particle (0-based) with a non-finite position, velocity or force, and which.
    pub fn first_non_finite(&self) -> Option<(usize, &'static str)> {
        let s = &self.sys;
        (0..s.len()).find_map(|i| {
            if !s.pos[i].iter().all(|v| v.is_finite()) {
                Some((i, "position"))
            } else if !s.vel[i].iter().all(|v| v.is_finite()) {
                Some((i, "velocity"))
            } else if !s.force[i].iter().all(|v| v.is_finite()) {
                Some((i, "force"))
            } else {
                None
            }
        })
    }
}
