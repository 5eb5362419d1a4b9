//! The cases of the suite: two-body physics, ties between bond lengths, a thermal block,
//! a stiff bond, a small impact and the default impact, each a scene with its schedule.
//!
//! Ensemble cases hold members that differ only in the seed of the thermal velocities:
//! member K of the suite has seed `base + K`; hvi-dem's own ensemble, which the check
//! compares a port's members with, uses seeds `base + REFERENCE_SEEDS + K`, so the two
//! ensembles are independent draws of the same distribution.

use crate::scene::Scene;

/// Offset of the seeds of hvi-dem's reference ensemble from the suite's member seeds.
pub const REFERENCE_SEEDS: u64 = 1_000_000;

/// One case: its name and description, its scene, its member count (0: a single run)
/// and the levels that apply.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: &'static str,
    pub description: &'static str,
    pub scene: Scene,
    pub members: usize,
    pub levels: &'static [&'static str],
}

impl Case {
    /// The scene of member `k` (the case's scene for a single-run case), with its seed
    /// offset by `offset` (0 for the suite, [`REFERENCE_SEEDS`] for the reference).
    pub fn member_scene(&self, k: usize, offset: u64) -> Scene {
        let mut s = self.scene.clone();
        if self.members > 0 {
            s.seed = self.scene.seed + offset + k as u64;
        }
        s
    }
}

/// A scene of explicit particles, from TOML text (the cases are written here, so a
/// failure to parse is a bug).
fn scene(name: &str, text: &str) -> Scene {
    Scene::from_toml(&format!("name = \"{name}\"\n{text}"), name)
        .unwrap_or_else(|e| panic!("case {name}: {e}"))
}

/// Two particles approaching head-on at relative speed `2v` from 1.3 σ apart (just out
/// of contact range), slightly off axis, contact only.
fn headon(name: &str, v: f64, dt: f64) -> Scene {
    scene(
        name,
        &format!(
            "[material]\nkappa = 0.0\n[run]\ndt = {dt}\nsteps = 1000\nthermo_every = 10\ndump_every = 10\n[[body]]\nname = \"pair\"\nshape = {{ kind = \"points\", positions = [[-0.65, 0.0, 0.0], [0.65, 0.01, 0.0]], velocities = [[{v}, 0.0, 0.0], [{}, 0.0, 0.0]] }}\n",
            -v
        ),
    )
}

const TRAJECTORY: &[&str] = &["L1", "L2"];
const ENSEMBLE: &[&str] = &["L1", "L2", "L3"];

/// Every case of the full suite, in order.
pub fn all() -> Vec<Case> {
    let single = |name, description, scene| Case {
        name,
        description,
        scene,
        members: 0,
        levels: TRAJECTORY,
    };
    vec![
        single(
            "headon-1",
            "two particles head-on at 1 σ/τ, contact only",
            headon("headon-1", 0.5, 0.001),
        ),
        single(
            "headon-10",
            "two particles head-on at 10 σ/τ, contact only",
            headon("headon-10", 5.0, 0.0002),
        ),
        single(
            "headon-100",
            "two particles head-on at 100 σ/τ, contact only (closest approach 0.58 σ)",
            headon("headon-100", 50.0, 0.00002),
        ),
        single(
            "bonded-pair",
            "a bonded pair released at 1.3 σ, oscillating across r_eq through both branches",
            scene(
                "bonded-pair",
                "[material]\nkappa = 100.0\n[run]\ndt = 0.001\nsteps = 4000\nthermo_every = 10\ndump_every = 20\n[[body]]\nname = \"pair\"\nshape = { kind = \"points\", positions = [[-0.65, 0.0, 0.0], [0.65, 0.0, 0.02]], velocities = [[0.0, 0.1, 0.0], [0.0, -0.1, 0.0]], bonds = [[0, 1]] }\n",
            ),
        ),
        single(
            "bond-break",
            "a bond pulled apart at 8 σ/τ: one break",
            scene(
                "bond-break",
                "[material]\nkappa = 100.0\n[breaking]\nr_cut = 1.5\nrule = \"lammps\"\n[run]\ndt = 0.001\nsteps = 1000\nthermo_every = 10\ndump_every = 10\n[[body]]\nname = \"pair\"\nshape = { kind = \"points\", positions = [[-0.5612310241546865, 0.0, 0.0], [0.5612310241546865, 0.0, 0.0]], velocities = [[-4.0, 0.0, 0.0], [4.0, 0.0, 0.0]], bonds = [[0, 1]] }\n",
            ),
        ),
        single(
            "chain3",
            "a 3-particle chain pulled apart symmetrically: two bonds of equal length pass r_cut on one step, the lammps rule breaks them on successive steps",
            scene(
                "chain3",
                "[material]\nkappa = 100.0\n[breaking]\nr_cut = 1.5\nrule = \"lammps\"\n[run]\ndt = 0.001\nsteps = 600\nthermo_every = 5\ndump_every = 5\n[[body]]\nname = \"chain\"\nshape = { kind = \"points\", positions = [[-1.122462048309373, 0.0, 0.0], [0.0, 0.0, 0.0], [1.122462048309373, 0.0, 0.0]], velocities = [[-4.0, 0.0, 0.0], [0.0, 0.0, 0.0], [4.0, 0.0, 0.0]], bonds = [[0, 1], [1, 2]] }\n",
            ),
        ),
        single(
            "star",
            "a star of four bonds, two over-stretched at step 0: the lammps rule lets one survive a step",
            scene(
                "star",
                "[material]\nkappa = 100.0\n[breaking]\nr_cut = 1.5\nrule = \"lammps\"\n[run]\ndt = 0.001\nsteps = 150\nthermo_every = 5\ndump_every = 5\n[[body]]\nname = \"star\"\nshape = { kind = \"points\", positions = [[0.0, 0.0, 0.0], [1.6, 0.0, 0.0], [0.0, 1.7, 0.0], [-1.2, 0.0, 0.0], [0.0, -1.2, 0.0]], velocities = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [-6.0, 0.1, 0.0], [0.2, -7.0, 0.0]], bonds = [[0, 1], [0, 2], [0, 3], [0, 4]] }\n",
            ),
        ),
        single(
            "thermal-block",
            "a thermal 6×6×6 block (216 particles, 540 bonds) at T = 0.05, no breaking",
            scene(
                "thermal-block",
                "seed = 6\n[material]\nkappa = 100.0\n[run]\ndt = 0.002\nsteps = 2000\nthermo_every = 50\ndump_every = 50\n[[body]]\nname = \"block\"\nshape = { kind = \"block\", nx = 6, ny = 6, nz = 6 }\ntemperature = 0.05\n",
            ),
        ),
        single(
            "stiff",
            "a thermal 4×4×4 block with stiff bonds, κ = 1e4 (ω_bond = 200/τ)",
            scene(
                "stiff",
                "seed = 4\n[material]\nkappa = 10000.0\n[run]\ndt = 0.001\nsteps = 2000\nthermo_every = 50\ndump_every = 50\n[[body]]\nname = \"block\"\nshape = { kind = \"block\", nx = 4, ny = 4, nz = 4 }\ntemperature = 0.05\n",
            ),
        ),
        Case {
            name: "small-impact",
            description: "a sphere of 5 lattice spacings into a 12×12×3 plate at 8 σ/τ with breaking; members differ in the thermal seed",
            scene: scene(
                "small-impact",
                "seed = 7\n[material]\nkappa = 100.0\n[breaking]\nr_cut = 1.5\nrule = \"lammps\"\n[run]\ndt = 0.002\nsteps = 1500\nthermo_every = 10\ndump_every = 50\ncheckpoint_every = 0\n[[body]]\nname = \"plate\"\nshape = { kind = \"block\", nx = 12, ny = 12, nz = 3 }\ntemperature = 0.001\n[[body]]\nname = \"projectile\"\nshape = { kind = \"sphere\", diameter = 5.0 }\ncenter = [0.0, 0.0, 5.5]\nvelocity = [0.0, 0.0, -8.0]\ntemperature = 0.001\n",
            ),
            members: 40,
            levels: ENSEMBLE,
        },
        Case {
            name: "default-impact",
            description: "the default scene (sphere into a plate at t/D = 0.41, 8.6 σ/τ); members differ in the thermal seed",
            scene: Scene {
                name: "default-impact".into(),
                ..Scene::default_scene()
            },
            members: 8,
            levels: ENSEMBLE,
        },
    ]
}

/// The quick subset: every case but the default impact, the small impact with 12
/// members.
pub fn quick() -> Vec<Case> {
    all()
        .into_iter()
        .filter(|c| c.name != "default-impact")
        .map(|mut c| {
            if c.members > 0 {
                c.members = 12;
            }
            c
        })
        .collect()
}
