//! End-to-end properties of the engine: determinism, momentum, the ledger.

use std::path::PathBuf;

use hvi_dem::integrate::Engine;
use hvi_dem::ledger::Ledger;
use hvi_dem::run::{run, RunOptions};
use hvi_dem::scene::Scene;

/// A small sphere-on-plate impact with breaking: 1.2k particles, 600 steps.
fn small_impact() -> Scene {
    Scene::from_toml(
        r#"
name = "small-impact"
seed = 5
[material]
kappa = 100.0
[breaking]
r_cut = 1.5
[run]
dt = 0.001
steps = 600
thermo_every = 50
dump_every = 200
[[body]]
name = "plate"
shape = { kind = "disc", diameter = 17.0, layers = 3 }
temperature = 0.001
[[body]]
name = "projectile"
shape = { kind = "sphere", diameter = 7.0 }
center = [0.0, 0.0, 7.0]
velocity = [0.0, 0.0, -10.0]
temperature = 0.001
"#,
        "small impact",
    )
    .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hvi-dem-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn same_scene_gives_byte_identical_output() {
    let scene = small_impact();
    let (a, b) = (scratch("det-a"), scratch("det-b"));
    let opts = RunOptions::default();
    let sa = run(&scene, &a, &opts).unwrap();
    run(&scene, &b, &opts).unwrap();
    assert!(sa.bonds_broken > 0, "the scene must exercise breaking");
    for f in ["dump.lammpstrj", "thermo.tsv"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(!x.is_empty());
        assert!(x == y, "{f} differs between two runs of one scene");
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn isolated_impact_conserves_momentum_and_ledger() {
    let scene = small_impact();
    let sys = scene.build().unwrap();
    let (mut engine, potential) = Engine::new(sys, &scene.setup());
    let first = Ledger::of(&engine, potential);
    let s = engine.sys();
    let p_scale: f64 = s.vel.iter().map(|v| v.norm()).sum::<f64>() * s.mass;
    let mut last = first;
    let mut worst_p: f64 = 0.0;
    let mut worst_e: f64 = 0.0;
    for step in 1..=scene.steps() {
        let tally = step % 50 == 0 || step == scene.steps();
        if let Some(potential) = engine.step(tally).potential {
            let l = Ledger::of(&engine, potential);
            last = l;
            let dp = (0..3)
                .map(|k| (l.momentum[k] - first.momentum[k]).abs())
                .fold(0.0, f64::max);
            worst_p = worst_p.max(dp / p_scale);
            worst_e = worst_e.max(l.relative_error(&first));
        }
    }
    assert!(last.breaks > 100, "only {} breaks", last.breaks);
    // Pair forces cancel exactly only up to the rounding of each sum: a few ulp per step.
    assert!(worst_p < 1e-13, "momentum drift {worst_p:e} of Σ m|v|");
    // Breaking makes the ledger error first order in dt (see docs/model.md); at
    // dt = 0.001 and ~1.7 breaks per particle it stays below 2e-3.
    assert!(worst_e < 2e-3, "ledger error {worst_e:e}");
    assert!(last.broken > 0.0);
}

#[test]
fn without_breaking_the_ledger_is_second_order() {
    let mut scene = small_impact();
    scene.breaking = None;
    let mut errs = Vec::new();
    for dt in [0.001, 0.0005] {
        scene.run.dt = dt;
        let sys = scene.build().unwrap();
        let (mut engine, potential) = Engine::new(sys, &scene.setup());
        let first = Ledger::of(&engine, potential);
        let steps = (0.5 / dt).round() as u64;
        let mut worst: f64 = 0.0;
        for step in 1..=steps {
            if let Some(potential) = engine.step(step % 10 == 0).potential {
                worst = worst.max(Ledger::of(&engine, potential).relative_error(&first));
            }
        }
        errs.push(worst);
    }
    let order = (errs[0] / errs[1]).log2();
    assert!(errs[0] < 5e-4, "ledger error {:e} at dt = 0.001", errs[0]);
    assert!(
        (1.7..2.3).contains(&order),
        "observed order {order} from {errs:?}"
    );
}
