//! No performance setting changes a bit of any output: the binary (whose allocator maps
//! large blocks on huge pages, src/alloc.rs) and the library under this test (the system
//! allocator), each with the stage list and the fast kernel, stopped and resumed, write
//! the same thermo table, dumps, final state, bonds and checkpoints. The renewal interval
//! of the fast kernel is varied in tests/engine.rs.

mod folders;

use std::fs;
use std::path::Path;
use std::process::Command;

use folders::*;
use hvi_dem::checkpoint::{self, Checkpoint};
use hvi_dem::engine::Kernel;
use hvi_dem::run::{resume, run, RunOptions};
use hvi_dem::scene::Scene;

/// An impact of about 80k particles: its neighbour list and bond list outgrow the 2 MiB
/// above which the binary's allocator maps blocks on huge pages.
fn scene_text() -> &'static str {
    r#"
name = "bits"
seed = 3
[material]
kappa = 100.0
[breaking]
r_cut = 1.5
[run]
dt = 0.001
steps = 300
thermo_every = 20
dump_every = 100
checkpoint_every = 100
[[body]]
name = "plate"
shape = { kind = "slab", width = 80, layers = 12 }
temperature = 0.0001
[[body]]
name = "projectile"
shape = { kind = "sphere", diameter = 20.0 }
center = [0.0, 0.0, 19.0]
velocity = [0.0, 0.0, -40.0]
temperature = 0.0001
"#
}

/// The checkpoint at `step` of the staging folder of `out`, with what legitimately
/// differs between runs set aside: the wall time, and the scene text (which names the
/// kernel).
fn checkpoint_at(out: &Path, step: u64) -> Checkpoint<'static> {
    let path = checkpoint::path(&partial(out), step);
    let bytes = fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut ck = Checkpoint::from_bytes(&bytes).unwrap();
    ck.wall_seconds = 0.0;
    ck.scene.clear();
    ck
}

/// Run the binary in `dir` with `args`; it must succeed.
fn binary(dir: &Path, args: &[&str]) {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "hvi-dem {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn kernel_and_allocator_change_no_bit_of_any_output() {
    let dir = Scratch::folder("bits");
    fs::write(dir.join("bits.toml"), scene_text()).unwrap();
    let mut scene = Scene::from_toml(scene_text(), "bits").unwrap();
    assert!(scene.build().unwrap().len() > 80_000);
    let stop = |step| RunOptions {
        stop_after: Some(step),
        ..Default::default()
    };
    // The library: the stage list, stopped at 200 with checkpoints at 100 and 200.
    scene.run.kernel = Kernel::Stages;
    let lib = dir.join("lib-stages");
    run(&scene, &lib, &stop(200)).unwrap();
    let reference = [checkpoint_at(&lib, 100), checkpoint_at(&lib, 200)];
    resume(&lib, &RunOptions::default()).unwrap();
    // The binary with either kernel, stopped at the same step and resumed.
    for kernel in ["stages", "fast"] {
        let name = format!("bin-{kernel}");
        let out = dir.join(&name);
        binary(
            &dir,
            &[
                "run",
                "bits.toml",
                "--out",
                &name,
                "--kernel",
                kernel,
                "--stop-after",
                "200",
            ],
        );
        let saved = [checkpoint_at(&out, 100), checkpoint_at(&out, 200)];
        assert!(saved == reference, "{kernel}: checkpoints differ");
        binary(&dir, &["resume", &name]);
        assert_same_output(&lib, &out);
        let summary = fs::read_to_string(out.join("summary.json")).unwrap();
        assert_eq!(
            summary.contains("\"stage_seconds\": null"),
            kernel == "stages",
            "{kernel}: only the fast kernel times its stages"
        );
    }
    let broken = reference[1].broken.len();
    assert!(broken > 100, "the impact must break bonds: {broken}");
    fs::remove_dir_all(&dir).unwrap();
}
