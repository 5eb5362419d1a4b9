//! The scene corpus: every file in `tests/scenes/good` loads and builds; every file in
//! `tests/scenes/bad` is refused with exactly the message written beside its offending
//! line (`# expect: TEXT`), as a one-line error with exit code 2, no panic and no output
//! folder.

mod scratch;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use hvi_dem::run::{run, RunOptions};
use hvi_dem::scene::Scene;
use scratch::Scratch;

const BIN: &str = env!("CARGO_BIN_EXE_hvi-dem");

/// Bad inputs that cannot carry a comment: (file name, expected message, its line).
const UNCOMMENTED: [(&str, &str, Option<usize>); 2] = [
    ("empty.toml", "missing field `name`", Some(1)),
    (
        "folder.toml",
        "is a folder; give a scene file (.toml)",
        None,
    ),
];

fn corpus(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(kind);
    let mut v: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// The message a bad file must fail with, and the line it names (where the comment is).
/// `{dir}` in it stands for the folder of the file.
fn expectation(p: &Path) -> (String, Option<usize>) {
    let (e, line) = written_expectation(p);
    let dir = p.parent().unwrap().display().to_string();
    (e.replace("{dir}", &dir), line)
}

fn written_expectation(p: &Path) -> (String, Option<usize>) {
    let name = p.file_name().unwrap().to_str().unwrap();
    if let Some(&(_, msg, line)) = UNCOMMENTED.iter().find(|u| u.0 == name) {
        return (msg.to_string(), line);
    }
    let text = String::from_utf8_lossy(&fs::read(p).unwrap()).into_owned();
    text.lines()
        .enumerate()
        .find_map(|(k, l)| {
            l.split_once("# expect: ")
                .map(|(_, e)| (e.trim_end().to_string(), Some(k + 1)))
        })
        .unwrap_or_else(|| panic!("{}: no `# expect: ` comment", p.display()))
}

/// The message is the expectation, optionally prefixed by the file and its line.
fn matches(msg: &str, p: &Path, expect: &str, line: Option<usize>) -> bool {
    let origin = p.display();
    msg == expect
        || msg == format!("{origin}: {expect}")
        || line.is_some_and(|l| msg == format!("{origin}:{l}: {expect}"))
}

fn scratch(tag: &str) -> Scratch {
    Scratch::folder(&format!("corpus-{tag}"))
}

fn partial(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

#[test]
fn bad_scenes_fail_with_their_expected_message() {
    let bad = corpus("bad");
    assert!(bad.len() >= 30, "only {} bad scenes", bad.len());
    let dir = scratch("lib");
    let mut wrong = Vec::new();
    for p in &bad {
        let (expect, line) = expectation(p);
        let out = dir.join("out");
        let result = Scene::load(p).and_then(|s| run(&s, &out, &RunOptions::default()));
        match result {
            Ok(_) => wrong.push(format!("{}: accepted", p.display())),
            Err(e) => {
                let msg = e.to_string();
                if !matches(&msg, p, &expect, line) || e.exit_code() != 2 {
                    wrong.push(format!(
                        "{}:\n  expected {expect:?}\n  got      {msg:?} (exit {})",
                        p.display(),
                        e.exit_code()
                    ));
                }
            }
        }
        if out.exists() || partial(&out).exists() {
            wrong.push(format!("{}: left an output folder", p.display()));
        }
    }
    fs::remove_dir_all(&dir).unwrap();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn bad_scenes_through_the_binary_exit_2_with_one_line() {
    let dir = scratch("bin");
    let mut wrong = Vec::new();
    for p in corpus("bad") {
        let (expect, line) = expectation(&p);
        let out = dir.join("out");
        let o = Command::new(BIN)
            .arg("run")
            .arg(&p)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let one_line = err.ends_with('\n') && err.matches('\n').count() == 1;
        let msg = err.trim_end().strip_prefix("error: ").unwrap_or("");
        if o.status.code() != Some(2)
            || !one_line
            || !matches(msg, &p, &expect, line)
            || err.contains("panicked")
            || !o.stdout.is_empty()
            || out.exists()
            || partial(&out).exists()
        {
            wrong.push(format!(
                "{}: exit {:?}, stderr {err:?}, stdout {:?}, output folder {}",
                p.display(),
                o.status.code(),
                String::from_utf8_lossy(&o.stdout),
                out.exists() || partial(&out).exists()
            ));
        }
    }
    fs::remove_dir_all(&dir).unwrap();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn good_scenes_load_build_and_check() {
    let good = corpus("good");
    assert!(good.len() >= 4);
    for p in &good {
        let scene = Scene::load(p).unwrap_or_else(|e| panic!("{e}"));
        let sys = scene
            .build()
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(!sys.is_empty());
        let again = Scene::from_toml(&scene.to_toml(), "round trip").unwrap();
        assert_eq!(again, scene, "{}: TOML round trip", p.display());
        let o = Command::new(BIN).arg("check").arg(p).output().unwrap();
        assert!(
            o.status.success(),
            "{}: {}",
            p.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

#[test]
fn unwritable_out_is_refused_before_anything_runs() {
    let dir = scratch("unwritable");
    let file = dir.join("a-file");
    fs::write(&file, "not a folder").unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good/unbonded_gas.toml");
    // /sys refuses new folders even to root; a path through a regular file refuses
    // everyone.
    for out in [
        Path::new("/sys/hvi-dem-out").to_path_buf(),
        file.join("out"),
    ] {
        let o = Command::new(BIN)
            .arg("run")
            .arg(&scene)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.matches('\n').count(), 1, "{err}");
        let want = format!("error: --out {}: cannot create it: ", out.display());
        assert!(err.starts_with(&want), "{err}");
        assert!(
            err.trim_end().ends_with("; choose a writable folder"),
            "{err}"
        );
        assert!(!out.exists() && !partial(&out).exists());
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_forced_unstable_run_reports_the_blow_up_without_panicking() {
    // κ = 1e300 puts the hard dt bound near 1e-151; --force-dt runs it anyway, positions
    // run off to infinity within a step, and the run must say so, not crash.
    let dir = scratch("forced");
    let scene = dir.join("stiff.toml");
    fs::write(
        &scene,
        "name = \"stiff\"\n[material]\nkappa = 1e300\n[run]\ndt = 0.002\nsteps = 100\n\
         [[body]]\nname = \"s\"\nshape = { kind = \"slab\", width = 3, layers = 1 }\n\
         velocity = [0.0, 1.5, 0.0]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .arg("--force-dt")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let last = err.lines().last().unwrap_or("");
    assert!(last.starts_with("error: blow-up at step "), "{err}");
    assert!(last.contains("non-finite"), "{err}");
    assert!(!out.exists() && !partial(&out).exists());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn force_replaces_only_run_folders() {
    let dir = scratch("force");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good/unbonded_gas.toml");
    let precious = dir.join("thesis");
    fs::create_dir_all(&precious).unwrap();
    fs::write(precious.join("chapter1.tex"), "irreplaceable").unwrap();
    let run = |out: &Path| {
        Command::new(BIN)
            .arg("run")
            .arg(&scene)
            .arg("--out")
            .arg(out)
            .arg("--force")
            .current_dir(&dir)
            .output()
            .unwrap()
    };
    for (out, want) in [
        (
            precious.clone(),
            "is not a run folder (it has files but no scene.toml); --force will not replace it",
        ),
        (
            PathBuf::from("."),
            "name a folder of its own (not '.', '..' or '/')",
        ),
        (
            precious.join(".."),
            "name a folder of its own (not '.', '..' or '/')",
        ),
    ] {
        let o = run(&out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.trim_end().ends_with(want), "{err}");
    }
    assert_eq!(
        fs::read_to_string(precious.join("chapter1.tex")).unwrap(),
        "irreplaceable"
    );
    // A run folder is replaced.
    let out = dir.join("gas");
    assert!(run(&out).status.success());
    assert!(run(&out).status.success());
    assert!(out.join("summary.json").exists());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_and_endless_scene_files_are_refused() {
    let missing = std::env::temp_dir().join("hvi-no-such-scene.toml");
    for (p, want) in [
        (
            missing.as_path(),
            "cannot read: No such file or directory (os error 2)",
        ),
        (
            Path::new("/dev/zero"),
            "larger than 256 MB; a scene is a short text file",
        ),
    ] {
        let o = Command::new(BIN).arg("check").arg(p).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err, format!("error: {}: {want}\n", p.display()));
    }
}
