//! What the run-folder tests share: scratch folders, reference runs, output comparison.
// Each test binary that includes this module uses part of it.
#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};

use hvi_dem::run::{run, RunOptions, Summary};
use hvi_dem::scene::Scene;

#[path = "../scratch/mod.rs"]
mod scratch;
pub use scratch::Scratch;

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_hvi-dem");

/// A scene of the corpus's good folder.
pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/good")
        .join(name)
}

pub fn scene(name: &str) -> Scene {
    Scene::load(&scene_path(name)).unwrap()
}

/// `DIR.partial` of run folder `DIR`.
pub fn partial(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Run `scene` uninterrupted into `out`.
pub fn reference(scene: &Scene, out: &Path) -> Summary {
    run(scene, out, &RunOptions::default()).unwrap()
}

/// Assert two finished run folders hold byte-identical thermo tables, dumps, final
/// states and (for impact scenes) analyses.
pub fn assert_same_output(a: &Path, b: &Path) {
    for f in ["fragments.tsv", "analysis.json", "cloud.png"] {
        assert_eq!(
            a.join(f).exists(),
            b.join(f).exists(),
            "{f} in one folder only"
        );
        if a.join(f).exists() {
            assert!(
                fs::read(a.join(f)).unwrap() == fs::read(b.join(f)).unwrap(),
                "{f} differs"
            );
        }
    }
    for f in [
        "thermo.tsv",
        "dump.lammpstrj",
        "final.lammpstrj",
        "bonds.tsv",
    ] {
        let (x, y) = (fs::read(a.join(f)), fs::read(b.join(f)));
        let (x, y) = (x.unwrap(), y.unwrap());
        assert!(!x.is_empty(), "{f} is empty");
        assert!(
            x == y,
            "{f} differs between {} ({} bytes) and {} ({} bytes)",
            a.display(),
            x.len(),
            b.display(),
            y.len()
        );
    }
}
