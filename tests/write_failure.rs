//! A write that fails mid-run — the dump, when the file-size limit makes every write
//! past it fail with EFBIG as a full disk does with ENOSPC; or a checkpoint, when its
//! temporary name is blocked — stops the run with a one-line error and keeps the last good
//! checkpoint; once the cause is gone, `resume` finishes the run with the bytes of one
//! that never failed. (`/dev/full` itself is exercised in `io::atomic`'s unit tests, an
//! unwritable `--out` in tests/scene_corpus.rs.)

mod folders;

use std::fs;
use std::process::Command;

use folders::*;
use hvi_dem::checkpoint;

#[test]
fn a_failed_write_keeps_the_last_checkpoint_and_resume_recovers() {
    let dir = Scratch::folder("write-failure");
    let path = scene_path("tiny_impact_long.toml");
    let scene = folders::scene("tiny_impact_long.toml");
    reference(&scene, &dir.join("full"));
    let dump_len = fs::metadata(dir.join("full/dump.lammpstrj")).unwrap().len();
    let out = dir.join("run");
    // 150 blocks of 512 bytes (POSIX sh): less than the dump needs, more than a
    // checkpoint. SIGXFSZ is ignored so the write returns an error instead.
    let limit = 150 * 512;
    assert!(dump_len > 2 * limit);
    let o = Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 150; exec \"$0\" \"$@\"")
        .arg(BIN)
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.matches('\n').count(), 1, "not one line: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains("File too large"), "{err}");
    assert!(err.contains("its last checkpoint (step "), "{err}");
    assert!(!out.exists(), "a failed run looks finished");
    let staging = partial(&out);
    let (_, ck) = checkpoint::latest(&staging).unwrap();
    assert!(ck.step > 0, "no checkpoint after step 0 survived");
    let kept = format!("its last checkpoint (step {}) is kept in", ck.step);
    assert!(err.contains(&kept), "{err}");
    assert!(fs::read_dir(checkpoint::folder(&staging))
        .unwrap()
        .all(|e| !e.unwrap().file_name().to_string_lossy().ends_with(".tmp")));

    let o = Command::new(BIN).arg("resume").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_same_output(&dir.join("full"), &out);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_checkpoint_that_cannot_be_written_stops_the_run_and_keeps_the_one_before() {
    let dir = Scratch::folder("checkpoint-failure");
    let path = scene_path("tiny_impact_long.toml");
    let scene = folders::scene("tiny_impact_long.toml");
    reference(&scene, &dir.join("full"));
    let out = dir.join("run");
    let staging = partial(&out);
    // Block the temporary name the step-200000 checkpoint will be written under with a
    // folder: creating the file fails (EISDIR) whoever runs the test.
    let blocked = hvi_dem::io::atomic::temporary(&checkpoint::path(&staging, 200_000));
    let child = Command::new(BIN)
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while !checkpoint::path(&staging, 0).exists() {
        assert!(start.elapsed().as_secs() < 60, "the run never checkpointed");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    fs::create_dir_all(blocked.join("in-the-way")).unwrap();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.matches('\n').count(), 1, "not one line: {err}");
    let want = format!(
        "error: {}: Is a directory (os error 21) — the run stopped at step 200000; its last checkpoint (step 100000) is kept in {}: fix the cause, then `hvi-dem resume {}`",
        blocked.display(),
        staging.display(),
        out.display()
    );
    assert_eq!(err.trim_end(), want);
    assert!(!out.exists());
    let (_, ck) = checkpoint::latest(&staging).unwrap();
    assert_eq!(ck.step, 100_000);
    fs::remove_dir_all(&blocked).unwrap();
    let o = Command::new(BIN).arg("resume").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_same_output(&dir.join("full"), &out);
    fs::remove_dir_all(&dir).unwrap();
}
