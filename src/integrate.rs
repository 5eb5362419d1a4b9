//! The time step: velocity Verlet as LAMMPS's stage list.
//!
//! [`Engine::step`] is the specification others port from. It calls one function per
//! stage, in the order LAMMPS's `Verlet::run` calls them (src/verlet.cpp), and nothing
//! else:
//!
//! | stage | LAMMPS | here |
//! |---|---|---|
//! | 1. initial integrate | `fix nve` `initial_integrate` | `Engine::initial_integrate`: `v += ½ dt F/m`, then `x += dt v`, particle by particle |
//! | 2. post-integrate | `fix bond/break` `post_integrate` | `Engine::post_integrate`: break check, rule, removal, booking |
//! | 3. neighbour decision | `neighbor->decide()`, `atom->sort()`, `neighbor->build()` | `Engine::neighbor_decide`: when a particle moved more than skin/2, rebuild the list, every `sort_every`-th build moving the particles to a renewed storage order |
//! | 4. force clear | `force_clear()` | `Engine::force_clear`: `F_i = 0` |
//! | 5. contact | `pair->compute()` | `Engine::contact`: pairs in neighbour-list order |
//! | 6. bonds | `bond->compute()` | `Engine::bonds`: bonds in bond-list order |
//! | 7. final integrate | `fix nve` `final_integrate` | `Engine::final_integrate`: `v += ½ dt F/m` |
//!
//! **The summation contract.** Each force `F_i` is summed in exactly this order, which a
//! port must follow to reproduce hvi-dem bit for bit:
//!
//! 1. `F_i = 0`;
//! 2. the contact rows of the neighbour list ([`crate::neighbor::NeighborList::rows`]), row
//!    by row in the list's order. In the row of particle `i`, each listed partner `j` in
//!    order contributes `fpair·d` (with `d = x_i − x_j`, `fpair = F(r)/r`) to a row sum
//!    `s_i` (starting from 0) and `−fpair·d` directly to `F_j`; at the end of the row
//!    `F_i += s_i`. Pairs at or beyond the cutoff contribute an exact `±0`;
//! 3. the bonds in bond-list order ([`crate::system::System::bonds`]): each adds
//!    `fbond·d` to `F_i` and `−fbond·d` to `F_j` (`i` the owner, `d = x_i − x_j`,
//!    `fbond = F(r)/r`, an exact `±0` when compressed).
//!
//! Every vector operation is per component (x, y, z), and `rsq = dx·dx + dy·dy + dz·dz`
//! summed left to right. The neighbour list's row order is hvi-dem's own (the cell order at
//! the build: neighbour cells in row-major order, by id within a cell, see
//! [`crate::neighbor`]), and so is the bond order (by the owner's slot in the storage
//! order, each owner's bonds in the order read); LAMMPS sums
//! in its own orders (bonds by owner id, with atom sorting off in the deck), so the sums
//! agree with LAMMPS to round-off, not in every bit. Which bonds break is decided in
//! LAMMPS's order, so ties go as in `fix bond/break`.
//!
//! Energies are tallied on request only, in the same loops, and returned by the step that
//! tallied them ([`Tally`]).
//!
//! **Two kernels, one result.** [`Kernel::Stages`] runs the stage list exactly as written.
//! [`Kernel::Fused`], the default, makes fewer passes over memory: stages 1, 3's
//! displacement test and 4 run in one pass over the particles (the test left out while the
//! steps' largest drifts since the build bound every displacement below skin/2, see
//! [`crate::neighbor`]), and the break check
//! measures only the bonds the previous bond stage listed as possibly over-stretched by
//! now ([`crate::watch`]), which finds exactly the bonds the full check finds. Between
//! the steps of one [`Engine::advance`] it also leaves stage 7 to the next step's pass,
//! which adds `½ dt F/m` twice, stage 7's kick then stage 1's, with the same forces as
//! the stage list adds them; the last step of the call runs stage 7 itself, so the state
//! a caller sees is always complete. It gives the same bits, which `tests/engine.rs`
//! checks on the canonical scenes. [`Setup::kernel`] is the one place the kernel is
//! chosen.

use std::time::Instant;

use nalgebra::Vector3;
use serde::Serialize;

use crate::forces::{bond_forces, contact_forces, Potential};
use crate::model::{bond_rsq, Bond, BondPair, Breaking, Contact, Material, Nominations};
use crate::neighbor::{displaced, NeighborList};
use crate::system::{BrokenBond, Scratch, System};
use crate::watch::BreakWatch;

/// Wall-clock seconds spent in each stage of the step, summed over the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Initial and final integrate, and the force clear.
    pub integrate: f64,
    /// Post-integrate: break check, rule, removal and booking.
    pub breaking: f64,
    /// Neighbour decision and rebuilds.
    pub neighbor: f64,
    /// Contact pair loop.
    pub contact: f64,
    /// Bond loop.
    pub bonds: f64,
}

/// How the engine carries out a step; both kernels give the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kernel {
    /// The stage list as written, one pass per stage: the specification.
    Stages,
    /// Stages 1, 3's test and 4 in one pass (with the previous step's stage 7 when the
    /// step is not the first of an [`Engine::advance`]), and a break check over the
    /// watched bonds only (one pass over the bonds per step instead of two).
    #[default]
    Fused,
}

/// What an engine integrates with, beyond the state: the material, the failure settings,
/// the time step, the neighbour-list skin and the kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// ε, σ, m, κ.
    pub material: Material,
    /// Bond failure; `None`: bonds never break and no break check runs.
    pub breaking: Option<Breaking>,
    /// Time step (τ).
    pub dt: f64,
    /// Neighbour-list skin (σ).
    pub skin: f64,
    /// Stage list or fused kernel (the same bits; fused is faster).
    pub kernel: Kernel,
}

/// Where a resumed run continues: its step, the positions of its last neighbour build
/// (see [`NeighborList::positions_at_build`]), its rebuild counter and its storage order.
#[derive(Debug, Clone, Copy)]
pub struct Resume<'a> {
    pub step: u64,
    /// One position per slot of the state given to [`Engine::resume`].
    pub at_build: &'a [Vector3<f64>],
    pub builds: u64,
    /// The id in each slot of the run's storage order, which the particles move to
    /// before the list is built at `at_build` (a permutation of the ids); `None` renews
    /// the order at that build instead.
    pub storage: Option<&'a [u32]>,
}

/// What one step did: the bonds it broke and, when asked, the potential energy at its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tally {
    pub breaks: usize,
    pub potential: Option<Potential>,
}

/// Scratch of the break check, kept between steps so a check allocates nothing.
#[derive(Debug, Clone, Default)]
struct BreakScratch {
    nominations: Nominations,
    /// `(bond index, rsq)` of every over-stretched bond, in bond order.
    candidates: Vec<(u32, f64)>,
    /// Indices of the bonds breaking now, ascending.
    breaking_now: Vec<u32>,
    /// The bonds the next check measures, for the fused kernel.
    watch: BreakWatch,
}

impl BreakScratch {
    /// The rule's choice among the candidates, into `breaking_now`. `fix bond/break` walks
    /// the bonds by owner id, each owner's in the order read; the bond list holds them by
    /// owner slot, each owner's in the order read, so the candidates are put in LAMMPS's
    /// order first and equally stretched bonds are decided as LAMMPS decides them.
    fn select(&mut self, breaking: Breaking, bonds: &[BondPair], id: &[u32]) {
        let n = id.len();
        self.candidates
            .sort_unstable_by_key(|&(k, _)| (id[bonds[k as usize].i as usize], k));
        breaking.rule.select(
            bonds,
            &self.candidates,
            n,
            &mut self.nominations,
            &mut self.breaking_now,
        );
    }
}

/// The state and everything one step needs. The engine does only the work the scene
/// asks for: without bonds there is no bond stage, without breaking no break check.
///
/// Invariant: `sys.force` holds the forces at `sys.pos` with the current bond list, the
/// particles are in the storage order of the last build that renewed it, and the neighbour list
/// is valid for `sys.pos`; only [`Engine::step`] moves the state on.
#[derive(Debug, Clone)]
pub struct Engine {
    sys: System,
    nl: NeighborList,
    contact: Contact,
    bond: Option<Bond>,
    breaking: Option<Breaking>,
    dt: f64,
    kernel: Kernel,
    step: u64,
    times: StageTimes,
    scratch: BreakScratch,
    moving: Scratch,
    /// Inside [`Engine::advance`] with the fused kernel: the velocities still lack the
    /// last step's stage 7, which the next step's pass adds first. Never true between calls.
    lagging: bool,
}

impl Engine {
    /// An engine at step 0, with the particles in storage order, the neighbour list built
    /// and forces evaluated; the potential energy at step 0 beside it. `sys` may hold its
    /// particles in any slot order.
    pub fn new(sys: System, setup: &Setup) -> (Self, Potential) {
        let mut engine = Engine::assemble(sys, setup);
        let potential = engine.setup(None, true);
        (engine, potential)
    }

    /// An engine continuing a run: the particles move to the run's storage order, the
    /// neighbour list is rebuilt from the positions of its last build (one per slot of
    /// `sys`, in any slot order) and forces are evaluated at `sys.pos`, so the continued
    /// run is bit-identical to one that never stopped. The potential energy now beside it.
    pub fn resume(mut sys: System, setup: &Setup, at: Resume) -> (Self, Potential) {
        let moved: Vec<Vector3<f64>>;
        let at_build = match at.storage {
            Some(storage) => {
                let slot = sys.slots_by_id();
                let order: Vec<u32> = storage.iter().map(|&id| slot[id as usize - 1]).collect();
                sys.sort_bonds();
                sys.permute(&order, &mut Scratch::default());
                moved = order.iter().map(|&k| at.at_build[k as usize]).collect();
                &moved[..]
            }
            None => at.at_build,
        };
        let mut engine = Engine::assemble(sys, setup);
        engine.step = at.step;
        let potential = engine.setup(Some(at_build), at.storage.is_none());
        engine.nl.builds = at.builds;
        (engine, potential)
    }

    /// The engine's parts, before any neighbour list or force exists. Only the terms the
    /// scene needs are set up: no bonds, no bond term; no bond term, no breaking.
    fn assemble(mut sys: System, setup: &Setup) -> Self {
        // The bonds of a state given in any slot order, grouped by owner (see System::bonds).
        sys.sort_bonds();
        let contact = setup.material.contact();
        let bond =
            (!sys.bonds.is_empty() && setup.material.kappa > 0.0).then(|| setup.material.bond());
        Engine {
            nl: NeighborList::new(contact.cutoff(), setup.skin),
            sys,
            contact,
            breaking: setup.breaking.filter(|_| bond.is_some()),
            bond,
            dt: setup.dt,
            kernel: setup.kernel,
            step: 0,
            times: StageTimes::default(),
            scratch: BreakScratch::default(),
            moving: Scratch::default(),
            lagging: false,
        }
    }

    /// LAMMPS's `Verlet::setup`: build the neighbour list (at `at_build`, or the current
    /// positions), renewing the storage order when `renew`, clear and evaluate forces with
    /// energies. No break check, as in LAMMPS.
    fn setup(&mut self, at_build: Option<&[Vector3<f64>]>, renew: bool) -> Potential {
        self.rebuild(at_build, renew);
        self.force_clear();
        Potential {
            contact: self.contact(true),
            bond: self.bonds(true, None),
        }
    }

    /// One velocity-Verlet step, by the kernel the setup chose. Energies are tallied when
    /// `tally`.
    pub fn step(&mut self, tally: bool) -> Tally {
        self.advance(1, tally)
    }

    /// `steps` velocity-Verlet steps, by the kernel the setup chose, for a caller that
    /// reads the state only after the last: the fused kernel then folds each step's stage
    /// 7 into the next step's pass. Energies are tallied at the last step when `tally`;
    /// the breaks are those of all the steps. The same bits as `steps` calls of
    /// [`Engine::step`]; no step, no energies.
    pub fn advance(&mut self, steps: u64, tally: bool) -> Tally {
        if steps == 0 {
            return Tally {
                breaks: 0,
                potential: None,
            };
        }
        let mut breaks = 0;
        for _ in 1..steps {
            breaks += self.one_step(false, false).breaks;
        }
        let done = self.one_step(tally, true);
        Tally {
            breaks: breaks + done.breaks,
            ..done
        }
    }

    /// One step by the setup's kernel; `last` of its call, or the next step's pass adds
    /// its stage 7 (fused kernel).
    fn one_step(&mut self, tally: bool, last: bool) -> Tally {
        match self.kernel {
            Kernel::Stages => self.step_by_stages(tally),
            Kernel::Fused => self.step_fused(tally, last),
        }
    }

    /// The step as the stage list of LAMMPS's `Verlet::run`: the specification.
    fn step_by_stages(&mut self, tally: bool) -> Tally {
        self.initial_integrate();
        self.step += 1;
        let breaks = self.post_integrate(None);
        self.neighbor_decide();
        self.force_clear();
        let contact = self.contact(tally);
        let bond = self.bonds(tally, None);
        self.final_integrate();
        Tally {
            breaks,
            potential: tally.then_some(Potential { contact, bond }),
        }
    }

    /// The step with stages 1, 3's test and 4 in one pass, and the break check over the
    /// watched bonds; stage 7 runs when the step is the `last` of its call and is left to
    /// the next step's pass otherwise. The stages run in the stage list's order on the
    /// same values, so the bits are the stage list's.
    fn step_fused(&mut self, tally: bool, last: bool) -> Tally {
        let (moved, drift) = self.integrate_test_clear();
        self.step += 1;
        let breaks = self.post_integrate(Some(drift));
        if moved {
            let clock = Instant::now();
            self.rebuild(None, self.nl.renews_next());
            self.times.neighbor += clock.elapsed().as_secs_f64();
        }
        let contact = self.contact(tally);
        let bond = self.bonds(tally, Some(drift));
        if last {
            self.final_integrate();
        } else {
            self.lagging = true;
        }
        Tally {
            breaks,
            potential: tally.then_some(Potential { contact, bond }),
        }
    }

    /// Stage 1: half kick `v += ½ dt F/m`, then drift `x += dt v`, particle by particle.
    fn initial_integrate(&mut self) {
        let clock = Instant::now();
        let (dtf, dt) = (0.5 * self.dt / self.sys.mass, self.dt);
        let s = &mut self.sys;
        for ((x, v), f) in s.pos.iter_mut().zip(s.vel.iter_mut()).zip(&s.force) {
            *v += f * dtf;
            *x += *v * dt;
        }
        self.times.integrate += clock.elapsed().as_secs_f64();
    }

    /// Stages 1, 3 and 4 in one pass over the particles, for the fused kernel: the
    /// previous step's stage 7 when it was left to this pass (`lagging`), half kick and
    /// drift as in stage 1, then the displacement test of stage 3 and the force clear of
    /// stage 4, particle by particle. Returns whether the neighbour list must be rebuilt,
    /// and the largest drift `|dt v|` (σ) for the break watch. The operations and
    /// comparisons are those of the stages, so the bits are too.
    ///
    /// The test reads the positions at the build, so the pass leaves it out while the
    /// neighbour list's drift bound shows it cannot find a particle moved, even if this
    /// step's largest drift were twice the last one's ([`crate::neighbor`]). When the drift
    /// outgrows that forecast and the bound no longer holds, the test runs after the pass
    /// on its own. Either way it decides as the stage list's test does.
    fn integrate_test_clear(&mut self) -> (bool, f64) {
        let clock = Instant::now();
        let (dtf, dt) = (0.5 * self.dt / self.sys.mass, self.dt);
        let lagging = std::mem::take(&mut self.lagging);
        let nl = &mut self.nl;
        let test_in_pass = !nl.surely_valid_after(2.0 * nl.last_drift());
        let s = &mut self.sys;
        // One particle's kicks, drift and force clear; its drift squared.
        let advance = |x: &mut Vector3<f64>, v: &mut Vector3<f64>, f: &mut Vector3<f64>| {
            if lagging {
                *v += *f * dtf;
            }
            *v += *f * dtf;
            let dx = *v * dt;
            *x += dx;
            *f = Vector3::zeros();
            dx.x * dx.x + dx.y * dx.y + dx.z * dx.z
        };
        let (mut moved, mut drift_sq) = (false, 0.0f64);
        let n = s.pos.len();
        let particles = s
            .pos
            .iter_mut()
            .zip(s.vel.iter_mut())
            .zip(s.force.iter_mut());
        if test_in_pass {
            let (limit, at_build) = (nl.displacement_limit_sq(), nl.positions_at_build());
            assert_eq!(at_build.len(), n, "the list is built for the state");
            for (((x, v), f), x0) in particles.zip(at_build) {
                drift_sq = drift_sq.max(advance(x, v, f));
                moved |= displaced(x, x0, limit);
            }
        } else {
            for ((x, v), f) in particles {
                drift_sq = drift_sq.max(advance(x, v, f));
            }
        }
        let drift = drift_sq.sqrt();
        nl.add_drift(drift);
        if !test_in_pass && !nl.surely_valid_after(0.0) {
            moved = nl.needs_rebuild(&s.pos);
        }
        self.times.integrate += clock.elapsed().as_secs_f64();
        (moved, drift)
    }

    /// Stage 2, `fix bond/break`: every bond with `rsq > r_cut²` at the new positions is a
    /// candidate; the rule picks which break; those are removed from the bond list (the
    /// rest keep their order) and booked with their energy and breaking defect. Returns
    /// the number broken. Given the step's largest drift (the fused kernel), only the
    /// watched bonds are measured when the watch covers that drift: the same candidates.
    fn post_integrate(&mut self, drift: Option<f64>) -> usize {
        let (Some(breaking), Some(bond)) = (self.breaking, self.bond) else {
            return 0;
        };
        let clock = Instant::now();
        let cutsq = breaking.r_cut * breaking.r_cut;
        let (s, scratch) = (&mut self.sys, &mut self.scratch);
        scratch.candidates.clear();
        let mut check = |k: u32| {
            let (_, rsq) = bond_rsq(&s.pos, s.bonds[k as usize]);
            if rsq > cutsq {
                scratch.candidates.push((k, rsq));
            }
        };
        match drift.and_then(|m| scratch.watch.covering(m)) {
            Some(watched) => watched.iter().for_each(|&k| check(k)),
            None => (0..s.bonds.len() as u32).for_each(check),
        }
        let mut breaks = 0;
        if !scratch.candidates.is_empty() {
            scratch.select(breaking, &s.bonds, &s.id);
            breaks = self.remove_broken(&bond);
        }
        self.times.breaking += clock.elapsed().as_secs_f64();
        breaks
    }

    /// Book the bonds in `breaking_now` (in LAMMPS's order, as the rule chose them) and
    /// remove them, keeping the order of the rest as LAMMPS's shift-down removal does. Each
    /// is booked with its length `r_n` now,
    /// its energy `φ_b(r_n)`, and its breaking defect `½ κ (r_n − r_eq) |r_n − r_{n−1}|`.
    ///
    /// The defect is the energy the break adds to the ledger total beyond the O(dt²) of
    /// velocity Verlet: the bond pulled in this step's first half kick but not in its
    /// second, so half of the trapezoidal work `½(F(r_{n−1}) + F(r_n))·Δr` is unmatched
    /// (docs/model.md). `r_{n−1}` is the length before this step's drift,
    /// `|d − dt (v_i − v_j)|`, recomputed from the drift (to round-off).
    fn remove_broken(&mut self, bond: &Bond) -> usize {
        let s = &mut self.sys;
        for &k in &self.scratch.breaking_now {
            let b = s.bonds[k as usize];
            let (d, rsq) = bond_rsq(&s.pos, b);
            let length = rsq.sqrt();
            let before = (d - (s.vel[b.i as usize] - s.vel[b.j as usize]) * self.dt).norm();
            s.broken.push(BrokenBond {
                bond: BondPair {
                    i: s.number(b.i as usize),
                    j: s.number(b.j as usize),
                },
                step: self.step,
                length,
                energy: bond.energy(length),
                defect: 0.5
                    * bond.kappa()
                    * (length - bond.rest_length())
                    * (length - before).abs(),
            });
        }
        // LAMMPS's shift-down: the bonds between two broken ones move down in one copy, and
        // those before the first broken one stay where they are.
        let gone = &mut self.scratch.breaking_now;
        gone.sort_unstable();
        let Some(&first) = gone.first() else {
            return 0;
        };
        let mut to = first as usize;
        for (w, &k) in gone.iter().enumerate() {
            let end = gone.get(w + 1).map_or(s.bonds.len(), |&next| next as usize);
            s.bonds.copy_within(k as usize + 1..end, to);
            to += end - (k as usize + 1);
        }
        s.bonds.truncate(to);
        gone.len()
    }

    /// Stage 3: when some particle has moved more than skin/2 since the last build, rebuild
    /// the neighbour list, moving the particles to a renewed storage order when the build
    /// is due to renew it ([`NeighborList::renews_next`]). A break needs
    /// no rebuild: bonded pairs are ordinary pairs for the contact term.
    fn neighbor_decide(&mut self) {
        let clock = Instant::now();
        if self.nl.needs_rebuild(&self.sys.pos) {
            self.rebuild(None, self.nl.renews_next());
        }
        self.times.neighbor += clock.elapsed().as_secs_f64();
    }

    /// LAMMPS's `atom->sort()` and `neighbor->build()`: the list is built at `at` (one
    /// position per slot; the current positions when `None`); when `renew`, every particle
    /// array moves to the storage order the build chose, the forces cleared instead, as
    /// they are recomputed next. A renewed order depends on the positions at the build and
    /// the ids only.
    fn rebuild(&mut self, at: Option<&[Vector3<f64>]>, renew: bool) {
        let x = at.unwrap_or(&self.sys.pos);
        if renew {
            let order = self.nl.build(x, &self.sys.id);
            self.sys.permute_clearing_forces(order, &mut self.moving);
        } else {
            self.nl.build_keeping_order(x, &self.sys.id);
        }
        if at.is_some() {
            self.nl.forget_drift();
        }
    }

    /// Stage 4: `F_i = 0` for every particle.
    fn force_clear(&mut self) {
        let clock = Instant::now();
        self.sys.force.fill(Vector3::zeros());
        self.times.integrate += clock.elapsed().as_secs_f64();
    }

    /// Stage 5: contact forces over the neighbour list; the contact energy when `tally`
    /// (0 otherwise).
    fn contact(&mut self, tally: bool) -> f64 {
        let clock = Instant::now();
        let s = &mut self.sys;
        let e = contact_forces(&self.contact, &self.nl, &s.pos, &mut s.force, tally);
        self.times.contact += clock.elapsed().as_secs_f64();
        e
    }

    /// Stage 6: bond forces in bond-list order; the bond energy when `tally` (0 otherwise,
    /// and 0 without a bond term). Given the step's largest drift (the fused kernel) and
    /// breaking on, it lists the bonds the next break check must measure; otherwise the
    /// watch is forgotten and the next check measures every bond.
    fn bonds(&mut self, tally: bool, drift: Option<f64>) -> f64 {
        let Some(bond) = self.bond else {
            return 0.0;
        };
        let clock = Instant::now();
        let (s, watch) = (&mut self.sys, &mut self.scratch.watch);
        let listing = match (self.breaking, drift) {
            (Some(breaking), Some(m)) => Some(watch.start(breaking.r_cut, m)),
            _ => {
                watch.forget();
                None
            }
        };
        let e = bond_forces(&bond, &s.bonds, &s.pos, &mut s.force, tally, listing);
        self.times.bonds += clock.elapsed().as_secs_f64();
        e
    }

    /// Stage 7: half kick `v += ½ dt F/m` with the new forces.
    fn final_integrate(&mut self) {
        let clock = Instant::now();
        let dtf = 0.5 * self.dt / self.sys.mass;
        for (v, f) in self.sys.vel.iter_mut().zip(&self.sys.force) {
            *v += f * dtf;
        }
        self.times.integrate += clock.elapsed().as_secs_f64();
    }

    /// The state, in storage order: slot `k` holds particle `id[k]`. For anything that
    /// reads particles by id, use [`System::slots_by_id`] or [`Engine::into_sys`].
    pub fn state(&self) -> &System {
        &self.sys
    }

    /// Reverse every velocity (`v → −v`), which keeps forces and lists valid: the
    /// time-reversal check of velocity Verlet.
    pub fn reverse_velocities(&mut self) {
        self.sys.vel.iter_mut().for_each(|v| *v = -*v);
    }

    /// Change each particle's velocity in place by `f(id − 1, &mut v)`, particle by particle
    /// in id order. Forces depend on positions only, so the engine's invariant holds. The conformance kit injects
    /// round-off this way: its bound runs scale every velocity component by `1 + u·ξ`
    /// after each step (see [`crate::conformance::levels`]).
    pub fn perturb_velocities(&mut self, mut f: impl FnMut(usize, &mut Vector3<f64>)) {
        for (p, k) in self.sys.slots_by_id().into_iter().enumerate() {
            f(p, &mut self.sys.vel[k as usize]);
        }
    }

    /// The state, given up, in id order (`id[k] = k + 1`). The neighbour list and the
    /// break scratch are freed first and the move reuses the rebuilds' scratch, so giving
    /// up the state takes no memory beyond the engine's.
    pub fn into_sys(self) -> System {
        let Engine {
            mut sys,
            nl,
            scratch,
            mut moving,
            ..
        } = self;
        drop((nl, scratch));
        sys.sort_by_id(&mut moving);
        sys
    }

    /// Steps taken.
    pub fn steps_taken(&self) -> u64 {
        self.step
    }

    /// Time step (τ).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The neighbour list.
    pub fn neighbors(&self) -> &NeighborList {
        &self.nl
    }

    /// Time spent per stage so far.
    pub fn times(&self) -> StageTimes {
        self.times
    }

    /// The contact term in use.
    pub fn contact_term(&self) -> &Contact {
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

    /// The lowest id with a non-finite position, velocity or force, and which.
    pub fn first_non_finite(&self) -> Option<(u32, &'static str)> {
        let s = &self.sys;
        let bad = |i: usize| {
            if !s.pos[i].iter().all(|v| v.is_finite()) {
                Some("position")
            } else if !s.vel[i].iter().all(|v| v.is_finite()) {
                Some("velocity")
            } else if !s.force[i].iter().all(|v| v.is_finite()) {
                Some("force")
            } else {
                None
            }
        };
        (0..s.len())
            .filter_map(|i| bad(i).map(|what| (s.id[i], what)))
            .min()
    }
}
