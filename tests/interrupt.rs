//! A real SIGINT, SIGTERM or SIGHUP stops a run after its current step with a checkpoint and an
//! incomplete summary; `resume` then finishes it with exactly the bytes of a run that was
//! never interrupted.

mod folders;

use std::fs;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

use folders::*;

/// True once process `pid` catches SIGHUP, SIGINT and SIGTERM (its `SigCgt` mask in
/// /proc has bits 0, 1 and 14): the run's handlers are in place.
fn handlers_installed(pid: u32) -> bool {
    let status = fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    let mask = status
        .lines()
        .find_map(|l| l.strip_prefix("SigCgt:"))
        .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        .unwrap_or(0);
    let want = (1 << 0) | (1 << 1) | (1 << 14);
    mask & want == want
}

/// Wait until the child has installed its handlers and `path` exists (the run is under
/// way), then send `signal`.
fn signal_when(child: &Child, path: &Path, signal: &str) {
    let start = Instant::now();
    while !(handlers_installed(child.id()) && path.exists()) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the run never got under way"
        );
        sleep(Duration::from_millis(2));
    }
    sleep(Duration::from_millis(20));
    let ok = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill -{signal} failed");
}

/// Check how a signalled child stopped; returns the step it stopped at.
fn stopped(child: Child, out: &Path) -> u64 {
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "stderr: {err}");
    assert_eq!(err.matches('\n').count(), 1, "not one line: {err}");
    assert!(err.starts_with("error: interrupted at step "), "{err}");
    let want = format!("continue with `hvi-dem resume {}`", out.display());
    assert!(err.trim_end().ends_with(&want), "{err}");
    assert!(!out.exists(), "an interrupted run looks finished");
    let summary = fs::read_to_string(partial(out).join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(v["complete"], false);
    let done = v["steps_done"].as_u64().unwrap();
    assert!(done > 0 && done < v["steps"].as_u64().unwrap(), "{summary}");
    let step: u64 = err["error: interrupted at step ".len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(step, done);
    done
}

#[test]
fn sigint_sigterm_sighup_then_resume_gives_the_uninterrupted_bytes() {
    let dir = Scratch::folder("interrupt");
    let path = scene_path("tiny_impact_long.toml");
    let scene = folders::scene("tiny_impact_long.toml");
    reference(&scene, &dir.join("full"));
    let out = dir.join("run");
    let spawn = |args: &[&std::ffi::OsStr]| {
        Command::new(BIN)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };

    let child = spawn(&[
        "run".as_ref(),
        path.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    let first = hvi_dem::checkpoint::path(&partial(&out), 0);
    signal_when(&child, &first, "INT");
    let a = stopped(child, &out);

    let child = spawn(&["resume".as_ref(), out.as_os_str()]);
    signal_when(&child, &partial(&out), "TERM");
    let b = stopped(child, &out);
    assert!(b >= a);

    let child = spawn(&["resume".as_ref(), out.as_os_str()]);
    signal_when(&child, &partial(&out), "HUP");
    let c = stopped(child, &out);
    assert!(c >= b);

    let o = Command::new(BIN).arg("resume").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!partial(&out).exists());
    assert_same_output(&dir.join("full"), &out);
    let v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["complete"], true);
    assert_eq!(v["steps_done"], v["steps"]);
    fs::remove_dir_all(&dir).unwrap();
}
