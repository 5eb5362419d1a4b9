//! The native deck (`hvi-dem deck SCENE --native`) against hvi-dem's built system: LAMMPS
//! runs the deck for 0 steps and its atoms, types and bonds are matched to hvi-dem's by
//! position, and its velocities are checked per body (drift, bulk velocity, temperature).

#[allow(dead_code)]
mod common;
mod scratch;

use scratch::Scratch;
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

use common::{read_local_bonds, run_in, Mode};
use hvi_dem::lammps::deck::DeckOptions;
use hvi_dem::lammps::native_deck::{native_deck, write_native_deck};
use hvi_dem::scene::Scene;
use hvi_dem::system::System;

/// Positions must agree to this (σ).
const MATCH: f64 = 1e-9;

/// A LAMMPS atom at step 0.
struct Atom {
    id: u64,
    body: u32,
    x: [f64; 3],
    v: [f64; 3],
}

fn scene(bodies: &str, material: &str) -> Scene {
    let text = format!(
        "name = \"native\"\nseed = 11\n[material]\n{material}\n[run]\ndt = 0.002\nsteps = 10\ndump_every = 5\n{bodies}"
    );
    Scene::from_toml(&text, "native test scene").unwrap()
}

fn dir(name: &str) -> Scratch {
    Scratch::unmade(&format!("native-{name}"))
}

/// Run the native deck of `scene` for 0 steps in `dir`: every atom and bond at step 0.
fn lammps_step0(scene: &Scene, dir: &Path, mode: Mode) -> (Vec<Atom>, BTreeSet<(u64, u64)>) {
    let mut d = native_deck(scene).unwrap();
    let cut = d.input.find("\nthermo_style").unwrap();
    d.input.truncate(cut + 1);
    d.input.push_str(
        "compute BL all property/local batom1 batom2\n\
         dump A all custom 1 atoms.dump id type x y z vx vy vz\n\
         dump_modify A sort id format float %.17g\n\
         dump B all local 1 bonds.local c_BL[1] c_BL[2]\n\
         run 0\n",
    );
    let _ = std::fs::remove_dir_all(dir);
    write_native_deck(dir, &d).unwrap();
    run_in(dir, mode);
    let text = std::fs::read_to_string(dir.join("atoms.dump")).unwrap();
    let frames = hvi_dem::io::dump::read_frames(text.as_bytes(), "atoms.dump").unwrap();
    let f = &frames[0];
    let atoms = (0..f.ids.len())
        .map(|k| Atom {
            id: f.ids[k],
            body: f.types[k] - 1,
            x: f.pos[k],
            v: f.vel[k],
        })
        .collect();
    let bonds = if d.input.contains("create_bonds") {
        let text = std::fs::read_to_string(dir.join("bonds.local")).unwrap();
        read_local_bonds(&text).remove(0).1
    } else {
        BTreeSet::new()
    };
    (atoms, bonds)
}

/// For each LAMMPS atom, the hvi-dem particle at its position (within [`MATCH`]); panics
/// naming the first atom without one or matched twice. Also returns the largest distance.
fn match_by_position(sys: &System, atoms: &[Atom]) -> (Vec<usize>, f64) {
    let cell = 0.5;
    let key = |x: [f64; 3]| x.map(|c| (c / cell).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, p) in sys.pos.iter().enumerate() {
        grid.entry(key([p.x, p.y, p.z])).or_default().push(i);
    }
    let mut taken = vec![false; sys.len()];
    let mut worst: f64 = 0.0;
    let matched = atoms
        .iter()
        .map(|a| {
            let k = key(a.x);
            let mut best = (f64::INFINITY, usize::MAX);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let c = [k[0] + dx, k[1] + dy, k[2] + dz];
                        for &i in grid.get(&c).into_iter().flatten() {
                            let p = sys.pos[i];
                            let d = ((p.x - a.x[0]).powi(2)
                                + (p.y - a.x[1]).powi(2)
                                + (p.z - a.x[2]).powi(2))
                            .sqrt();
                            if d < best.0 {
                                best = (d, i);
                            }
                        }
                    }
                }
            }
            assert!(
                best.0 <= MATCH,
                "LAMMPS atom {} at {:?} has no hvi-dem particle within {MATCH} σ (nearest {} σ)",
                a.id,
                a.x,
                best.0
            );
            assert!(
                !taken[best.1],
                "hvi-dem particle {} matched twice",
                best.1 + 1
            );
            taken[best.1] = true;
            worst = worst.max(best.0);
            best.1
        })
        .collect();
    (matched, worst)
}

/// The geometric check: same atoms, bodies and bonds as hvi-dem's system, matched by
/// position. Returns the matching (LAMMPS atom k ↔ hvi-dem particle).
fn check_geometry(scene: &Scene, atoms: &[Atom], bonds: &BTreeSet<(u64, u64)>) -> Vec<usize> {
    let sys = scene.build().unwrap();
    assert_eq!(atoms.len(), sys.len(), "atom count");
    assert_eq!(bonds.len(), sys.bonds.len(), "bond count");
    let (matched, worst) = match_by_position(&sys, atoms);
    assert!(worst <= MATCH, "worst position difference {worst} σ");
    for (a, &i) in atoms.iter().zip(&matched) {
        assert_eq!(a.body, sys.body[i], "body of LAMMPS atom {}", a.id);
    }
    let by_id: HashMap<u64, usize> = atoms
        .iter()
        .zip(&matched)
        .map(|(a, &i)| (a.id, i))
        .collect();
    let theirs: BTreeSet<(usize, usize)> = bonds
        .iter()
        .map(|&(p, q)| {
            let (i, j) = (by_id[&p], by_id[&q]);
            (i.min(j), i.max(j))
        })
        .collect();
    let ours: BTreeSet<(usize, usize)> = sys
        .bonds
        .iter()
        .map(|b| {
            let (i, j) = (b.i as usize, b.j as usize);
            (i.min(j), i.max(j))
        })
        .collect();
    assert_eq!(theirs.len(), bonds.len(), "a bond listed twice");
    let missing: Vec<_> = ours.difference(&theirs).take(3).collect();
    let extra: Vec<_> = theirs.difference(&ours).take(3).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "bond sets differ: hvi-dem only {missing:?}, LAMMPS only {extra:?}"
    );
    matched
}

/// Per body: mean velocity = bulk velocity (drift-free thermal part) and thermal
/// temperature Σm|v − v̄|²/(3N − 3) within 3 standard errors, T·sqrt(2/(3N − 3)), of the
/// body's temperature (LAMMPS scales it to T exactly, so it is in fact at round-off).
fn check_velocities(scene: &Scene, atoms: &[Atom]) {
    let m = scene.material.mass;
    for (k, body) in scene.bodies.iter().enumerate() {
        let mine: Vec<&Atom> = atoms.iter().filter(|a| a.body as usize == k).collect();
        let n = mine.len() as f64;
        let mean: [f64; 3] = std::array::from_fn(|d| mine.iter().map(|a| a.v[d]).sum::<f64>() / n);
        for d in 0..3 {
            let tol = 1e-12 * (1.0 + body.velocity[d].abs());
            assert!(
                (mean[d] - body.velocity[d]).abs() <= tol,
                "body {k}: mean velocity {mean:?}, bulk {:?}",
                body.velocity
            );
        }
        if mine.len() == 1 {
            // no thermal degrees of freedom: the one atom moves at the bulk velocity
            continue;
        }
        let dof = 3.0 * n - 3.0;
        let t = mine
            .iter()
            .map(|a| (0..3).map(|d| m * (a.v[d] - mean[d]).powi(2)).sum::<f64>())
            .sum::<f64>()
            / dof;
        let se = body.temperature * (2.0 / dof).sqrt();
        assert!(
            (t - body.temperature).abs() <= 3.0 * se + 1e-12,
            "body {k}: thermal temperature {t}, want {} ± {se}",
            body.temperature
        );
    }
}

fn check(name: &str, scene: &Scene, mode: Mode) -> (Vec<Atom>, Vec<usize>) {
    let d = dir(name);
    let (atoms, bonds) = lammps_step0(scene, &d, mode);
    let matched = check_geometry(scene, &atoms, &bonds);
    check_velocities(scene, &atoms);
    std::fs::remove_dir_all(&d).unwrap();
    (atoms, matched)
}

const BONDED: &str = "kappa = 100.0";

#[test]
fn a_block_off_the_lattice_origin() {
    let s = scene(
        "[[body]]\nname = \"b\"\nshape = { kind = \"block\", nx = 7, ny = 4, nz = 5 }\ncenter = [0.3, -1.7, 2.25]\ntemperature = 0.2\nvelocity = [0.5, -1.0, 3.0]\n",
        BONDED,
    );
    check("block", &s, Mode::Serial);
}

#[test]
fn a_slab() {
    let s = scene(
        "[[body]]\nname = \"s\"\nshape = { kind = \"slab\", width = 12, layers = 3 }\ncenter = [-5.0, 7.5, -0.01]\ntemperature = 0.05\n",
        BONDED,
    );
    check("slab", &s, Mode::Serial);
}

#[test]
fn discs_of_whole_and_fractional_diameter() {
    // diameter 10: sites on the rim (r = 5 spacings exactly) are kept; 9.3: an even grid
    let s = scene(
        "[[body]]\nname = \"d10\"\nshape = { kind = \"disc\", diameter = 10.0, layers = 2 }\ncenter = [0.0, 0.0, 0.0]\n[[body]]\nname = \"d9\"\nshape = { kind = \"disc\", diameter = 9.3, layers = 3 }\ncenter = [20.1, 0.4, 3.3]\ntemperature = 0.1\n",
        BONDED,
    );
    check("disc", &s, Mode::Serial);
}

#[test]
fn spheres_with_sites_on_the_surface() {
    // diameter 6: (3,0,0) and (2,2,1) lie on the surface; 5.5: an even grid, 2: seven sites, 0.5: one (warm: no thermal velocity)
    let s = scene(
        "[[body]]\nname = \"s6\"\nshape = { kind = \"sphere\", diameter = 6.0 }\ntemperature = 0.3\n[[body]]\nname = \"s55\"\nshape = { kind = \"sphere\", diameter = 5.5 }\ncenter = [12.0, -3.3, 0.7]\nvelocity = [0.0, 0.0, -4.0]\n[[body]]\nname = \"s2\"\nshape = { kind = \"sphere\", diameter = 2.0 }\ncenter = [-9.0, 0.0, 0.0]\n[[body]]\nname = \"s05\"\nshape = { kind = \"sphere\", diameter = 0.5 }\ncenter = [-9.0, 9.0, 9.0]\ntemperature = 0.3\nvelocity = [1.0, 0.0, 0.0]\n",
        BONDED,
    );
    check("sphere", &s, Mode::Serial);
}

#[test]
fn a_cylinder() {
    let s = scene(
        "[[body]]\nname = \"c\"\nshape = { kind = \"cylinder\", diameter = 4.0, length = 9 }\ncenter = [1.0, 2.0, 3.0]\ntemperature = 0.1\nvelocity = [0.2, 0.0, 0.0]\n",
        BONDED,
    );
    check("cylinder", &s, Mode::Serial);
}

#[test]
fn without_bonds_the_deck_has_none() {
    let s = scene(
        "[[body]]\nname = \"b\"\nshape = { kind = \"block\", nx = 4, ny = 4, nz = 4 }\ntemperature = 0.1\n",
        "kappa = 0.0",
    );
    assert!(!native_deck(&s).unwrap().input.contains("create_bonds"));
    check("unbonded", &s, Mode::Serial);
}

/// A sphere striking a disc, 10 σ/τ, both bodies warm, on 2 MPI ranks; its velocities at
/// each position are those of the serial run (`loop geom`).
#[test]
fn an_impact_on_two_ranks_has_the_serial_velocities() {
    let s = scene(
        "[[body]]\nname = \"plate\"\nshape = { kind = \"disc\", diameter = 21.0, layers = 4 }\ntemperature = 0.1\n[[body]]\nname = \"ball\"\nshape = { kind = \"sphere\", diameter = 7.0 }\ncenter = [0.0, 0.0, 7.0]\nvelocity = [0.0, 0.0, -10.0]\ntemperature = 0.1\n",
        "kappa = 200.0\n[breaking]\nr_cut = 1.2",
    );
    let (two, m2) = check("impact2", &s, Mode::TwoRanks);
    let (one, m1) = check("impact1", &s, Mode::Serial);
    let mut v1 = vec![[0.0; 3]; one.len()];
    for (a, &i) in one.iter().zip(&m1) {
        v1[i] = a.v;
    }
    let worst = two
        .iter()
        .zip(&m2)
        .map(|(a, &i)| {
            (0..3)
                .map(|d| (a.v[d] - v1[i][d]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-12,
        "1 vs 2 ranks: velocities differ by up to {worst}"
    );
}

/// The data deck's physics and output lines are the native deck's.
#[test]
fn the_native_deck_shares_the_data_decks_physics_and_output() {
    let s = scene(
        "[[body]]\nname = \"b\"\nshape = { kind = \"block\", nx = 3, ny = 3, nz = 3 }\ntemperature = 0.1\n",
        "kappa = 100.0\n[breaking]\nr_cut = 1.3",
    );
    let native = native_deck(&s).unwrap().input;
    let data = hvi_dem::lammps::deck::deck(&s, &s.build().unwrap(), DeckOptions::default())
        .unwrap()
        .input;
    let from = |t: &str, at: &str| t[t.find(at).unwrap()..].to_string();
    let tail = from(&data, "pair_style");
    let (physics, output) = tail.split_at(tail.find("thermo_style").unwrap());
    assert!(native.contains(physics), "{native}");
    assert!(native.ends_with(output), "{native}");
}

fn cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hvi-dem"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn native_refuses_points_and_data_file_bodies() {
    let d = dir("cli");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        d.join("pair.data"),
        "pair\n\n2 atoms\n1 atom types\n\n-5 5 xlo xhi\n-5 5 ylo yhi\n-5 5 zlo zhi\n\nMasses\n\n1 1\n\nAtoms # bond\n\n1 1 1 0 0 0\n2 1 1 1.2 0 0\n\nVelocities\n\n1 0 0 0\n2 0 0 0\n",
    )
    .unwrap();
    let shapes = [
        (
            "points",
            "{ kind = \"points\", positions = [[0.0, 0.0, 0.0]] }",
        ),
        (
            "lammps_data",
            "{ kind = \"lammps_data\", file = \"pair.data\" }",
        ),
    ];
    for (kind, shape) in shapes {
        let scene = d.join(format!("{kind}.toml"));
        std::fs::write(
            &scene,
            format!("name = \"x\"\n[run]\ndt = 0.002\nsteps = 1\n[[body]]\nname = \"plate\"\nshape = {{ kind = \"slab\", width = 3, layers = 1 }}\n[[body]]\nname = \"odd\"\nshape = {shape}\ncenter = [0.0, 0.0, 9.0]\n"),
        )
        .unwrap();
        let out = d.join(format!("out-{kind}"));
        let r = cli(&[
            "deck",
            scene.to_str().unwrap(),
            "--native",
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{kind}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{kind}: {err}");
        assert!(
            err.contains(&format!(
                "body[1].shape.kind = \"{kind}\" is not a lattice shape"
            )) && err.contains("without --native"),
            "{kind}: {err}"
        );
        assert!(!out.exists(), "{kind}: {} was created", out.display());
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_cli_writes_in_lammps_alone() {
    let d = dir("cli-ok");
    let _ = std::fs::remove_dir_all(&d);
    let r = cli(&[
        "deck",
        "scenes/default.toml",
        "--native",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["in.lammps"]);
    let sys = Scene::load(Path::new("scenes/default.toml"))
        .unwrap()
        .build()
        .unwrap();
    let said = String::from_utf8_lossy(&r.stdout);
    assert!(
        said.contains(&format!("{} atoms, {} bonds", sys.len(), sys.bonds.len())),
        "{said}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}
