//! The run folder's life: `DIR.partial` made (or refused) at the start, renamed to `DIR`
//! when the run is complete, and the names of both.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::Error;

/// The folder a run named by `dir` (`DIR` or `DIR.partial`) has when finished: `DIR`.
pub fn run_folder(dir: &Path) -> PathBuf {
    let name = dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
    match name.strip_suffix(".partial") {
        Some(base) if !base.is_empty() => dir.with_file_name(base),
        _ => dir.to_path_buf(),
    }
}

/// Check the output folder can be written and create its staging folder `DIR.partial`.
pub(super) fn prepare_output(out: &Path, overwrite: bool) -> Result<PathBuf, Error> {
    let named = out
        .file_name()
        .is_some_and(|n| n != "." && n != ".." && !n.is_empty());
    if !named {
        return Err(Error::Input(format!(
            "--out {}: name a folder of its own (not '.', '..' or '/')",
            out.display()
        )));
    }
    // --force replaces only what a run wrote: a folder holding scene.toml, or nothing.
    for dir in [out.to_path_buf(), staging_path(out)] {
        if overwrite && dir.exists() && !is_run_folder(&dir) {
            return Err(Error::Input(format!(
                "--out {}: {} is not a run folder (it has files but no scene.toml); --force will not replace it",
                out.display(),
                dir.display()
            )));
        }
    }
    if out.exists() && !overwrite {
        return Err(Error::Input(format!(
            "--out {}: already exists; pass --force to replace it or choose another folder",
            out.display()
        )));
    }
    let staging = staging_path(out);
    if staging.exists() && !overwrite {
        return Err(Error::Input(format!(
            "--out {}: {} holds an unfinished run; continue it with `hvi-dem resume {}`, or pass --force to start over",
            out.display(),
            staging.display(),
            out.display()
        )));
    }
    if staging.exists() {
        fs::remove_dir_all(&staging).map_err(|e| {
            Error::Input(format!(
                "--out {}: cannot clear {}: {e}",
                out.display(),
                staging.display()
            ))
        })?;
    }
    fs::create_dir_all(&staging).map_err(|e| {
        Error::Input(format!(
            "--out {}: cannot create it: {e}; choose a writable folder",
            out.display()
        ))
    })?;
    Ok(staging)
}

/// A folder `run` wrote (it holds `scene.toml`), or an empty one.
fn is_run_folder(dir: &Path) -> bool {
    dir.join("scene.toml").is_file() || fs::read_dir(dir).is_ok_and(|mut d| d.next().is_none())
}

pub(super) fn staging_path(out: &Path) -> PathBuf {
    let mut name = out
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "out".into());
    name.push(".partial");
    out.with_file_name(name)
}

/// Move the finished staging folder into place, replacing any old run.
pub(super) fn finish_output(staging: &Path, out: &Path) -> Result<(), Error> {
    if out.exists() {
        fs::remove_dir_all(out).map_err(|e| Error::io(out, e))?;
    }
    fs::rename(staging, out).map_err(|e| Error::io(out, e))
}
