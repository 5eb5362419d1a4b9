//! Every subcommand, with its stdout a pipe nobody reads (`hvi-dem … | head -0`), ends
//! quietly with its usual exit code — 0, or 2 for bad input — and no panic, having
//! written all its files first; a stdout that fails otherwise (`> /dev/full`) ends it
//! with a one-line error and exit code 1.

mod scratch;

use scratch::Scratch;
use std::ffi::OsStr;
use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_hvi-dem");

/// A small impact (65 particles, 100 steps): a run takes about 0.2 s.
const TINY: &str = r#"
name = "tiny"
seed = 7
[breaking]
r_cut = 1.5
[run]
dt = 0.002
steps = 100
thermo_every = 10
dump_every = 50
checkpoint_every = 40
[[body]]
name = "plate"
shape = { kind = "disc", diameter = 6.0, layers = 2 }
[[body]]
name = "projectile"
shape = { kind = "sphere", diameter = 2.0 }
center = [0.0, 0.0, 3.0]
velocity = [0.0, 0.0, -4.0]
"#;

/// A fresh scratch folder holding the scene `tiny.toml`.
fn scratch(tag: &str) -> Scratch {
    let d = Scratch::folder(&format!("cli-{tag}"));
    fs::write(d.join("tiny.toml"), TINY).unwrap();
    d
}

/// Run `hvi-dem ARGS` in `dir` with stdout the write end of a pipe whose read end is
/// closed before the program starts: its first write fails with EPIPE. Returns the exit
/// code and stderr, after checking stderr holds no panic.
fn into_closed_pipe(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(BIN)
        .args(args.iter().map(OsStr::new))
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        !err.contains("panicked"),
        "hvi-dem {args:?} panicked: {err}"
    );
    (o.status.code(), err)
}

/// `hvi-dem ARGS` into a closed pipe succeeds: exit code 0, no error on stderr.
fn quiet(dir: &Path, args: &[&str]) {
    let (code, err) = into_closed_pipe(dir, args);
    assert_eq!(code, Some(0), "hvi-dem {args:?}: {err}");
    assert!(!err.contains("error"), "hvi-dem {args:?}: {err}");
}

/// `hvi-dem ARGS` with its stdout redirected to `/dev/full`.
fn into_dev_full(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdout(fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A finished run of `tiny.toml` in `dir/name`, printed to nowhere.
fn finished_run(dir: &Path, name: &str) {
    let o = Command::new(BIN)
        .args(["run", "tiny.toml", "--out", name])
        .current_dir(dir)
        .stdout(Stdio::null())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn summary(folder: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(folder.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn run_stop_after_and_resume_into_a_closed_pipe_finish_their_folders() {
    let dir = scratch("run");
    quiet(&dir, &["run", "tiny.toml", "--out", "whole"]);
    assert!(!dir.join("whole.partial").exists());
    assert_eq!(summary(&dir.join("whole"))["complete"], true);

    quiet(
        &dir,
        &["run", "tiny.toml", "--out", "legs", "--stop-after", "50"],
    );
    let staging = dir.join("legs.partial");
    assert_eq!(summary(&staging)["complete"], false);
    assert_eq!(summary(&staging)["steps_done"], 50);
    // A --stop-after at or before the step the run starts from could never match: it is
    // refused, in one line with exit code 2, before anything is written.
    for (args, from) in [
        (vec!["resume", "legs", "--stop-after", "50"], 50),
        (vec!["resume", "legs", "--stop-after", "3"], 50),
        (
            vec!["run", "tiny.toml", "--out", "none", "--stop-after", "0"],
            0,
        ),
    ] {
        let (code, err) = into_closed_pipe(&dir, &args);
        assert_eq!(code, Some(2), "hvi-dem {args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains(&format!(
                "the run starts from step {from}; give a later step"
            )),
            "{err}"
        );
    }
    assert!(!dir.join("none").exists() && !dir.join("none.partial").exists());
    assert_eq!(summary(&staging)["steps_done"], 50);
    quiet(&dir, &["resume", "legs"]);
    assert!(!staging.exists());
    assert_eq!(summary(&dir.join("legs"))["complete"], true);
    for f in ["thermo.tsv", "dump.lammpstrj", "final.lammpstrj"] {
        let whole = fs::read(dir.join("whole").join(f)).unwrap();
        assert!(!whole.is_empty(), "{f} is empty");
        assert!(
            whole == fs::read(dir.join("legs").join(f)).unwrap(),
            "{f} differs"
        );
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn analyze_into_a_closed_pipe_writes_its_files() {
    let dir = scratch("analyze");
    finished_run(&dir, "r");
    let analysis = dir.join("r/analysis.json");
    let before = fs::read(&analysis).unwrap();
    fs::remove_file(&analysis).unwrap();
    quiet(&dir, &["analyze", "r"]);
    assert!(fs::read(&analysis).unwrap() == before);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_into_a_closed_pipe_writes_its_table() {
    let dir = scratch("sweep");
    fs::write(
        dir.join("s.toml"),
        "name = 's'\nbase = 'tiny.toml'\nthreads = 1\n[grid]\nkappa = [100.0, 200.0]\n",
    )
    .unwrap();
    quiet(&dir, &["sweep", "s.toml", "--out", "sw"]);
    let table = fs::read_to_string(dir.join("sw/table.csv")).unwrap();
    assert_eq!(table.lines().count(), 3, "{table}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn calibrate_into_a_closed_pipe_writes_its_table() {
    let dir = scratch("calibrate");
    fs::write(
        dir.join("c.toml"),
        "name = 'c'\nbase = 'tiny.toml'\nthreads = 1\nmax_runs = 1\n[target]\nprojectile_largest_fraction = 0.5\n[bounds]\nkappa = [50.0, 200.0]\n",
    )
    .unwrap();
    quiet(&dir, &["calibrate", "c.toml", "--out", "cal"]);
    let table = fs::read_to_string(dir.join("cal/calibration.csv")).unwrap();
    assert_eq!(table.lines().count(), 2, "{table}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scene_and_check_into_a_closed_pipe_exit_0_and_bad_input_exits_2() {
    let dir = scratch("scene");
    quiet(&dir, &["scene", "--default"]);
    quiet(&dir, &["check", "tiny.toml"]);
    for args in [&["scene"][..], &["check", "missing.toml"]] {
        let (code, err) = into_closed_pipe(&dir, args);
        assert_eq!(code, Some(2), "hvi-dem {args:?}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        assert_eq!(err.matches('\n').count(), 1, "not one line: {err}");
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn deck_into_a_closed_pipe_writes_both_files() {
    let dir = scratch("deck");
    quiet(&dir, &["deck", "tiny.toml", "--out", "d"]);
    let input = fs::read_to_string(dir.join("d/in.lammps")).unwrap();
    assert!(input.contains("run 100"), "{input}");
    assert!(fs::metadata(dir.join("d/data.lammps")).unwrap().len() > 0);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compare_into_a_closed_pipe_writes_its_table_and_plot() {
    let dir = scratch("compare");
    finished_run(&dir, "a");
    finished_run(&dir, "b");
    quiet(&dir, &["compare", "a", "b"]);
    quiet(
        &dir,
        &["compare", "a", "b", "--envelope", "a", "--out", "cmp"],
    );
    let table = fs::read_to_string(dir.join("cmp/compare.tsv")).unwrap();
    // A header and the frames at steps 0, 50 and 100.
    assert_eq!(table.lines().count(), 4, "{table}");
    let png = fs::read(dir.join("cmp/compare.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_stdout_that_fails_otherwise_is_one_error_line_and_exit_1() {
    let dir = scratch("full");
    for args in [
        &["scene", "--default"][..],
        &["deck", "tiny.toml", "--out", "d"],
    ] {
        let (code, err) = into_dev_full(&dir, args);
        assert_eq!(code, Some(1), "hvi-dem {args:?}: {err}");
        assert_eq!(
            err,
            "error: cannot write to stdout: No space left on device (os error 28)\n"
        );
    }
    fs::remove_dir_all(&dir).unwrap();
}
