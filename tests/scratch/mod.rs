//! Scratch space for one test: a folder (or file) under the build's temporary folder
//! (`target/tmp`), named after the test and this process, removed when the test passes
//! and kept, its path printed, when the test fails, so what it wrote can be read.

// Each test crate that includes this module uses one constructor or both.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::fs;
use std::ops::Deref;
use std::path::{Path, PathBuf};

pub struct Scratch(PathBuf);

impl Scratch {
    /// A fresh, empty folder.
    pub fn folder(tag: &str) -> Scratch {
        let s = Scratch::unmade(tag);
        fs::create_dir_all(&s.0).unwrap();
        s
    }

    /// A path where nothing exists yet, for a folder or file the test makes itself.
    pub fn unmade(tag: &str) -> Scratch {
        let p = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("hvi-{tag}-{}", std::process::id()));
        remove(&p);
        Scratch(p)
    }
}

/// Remove `p`, a folder or a file, if it exists.
fn remove(p: &Path) {
    if p.is_dir() {
        let _ = fs::remove_dir_all(p);
    } else {
        let _ = fs::remove_file(p);
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept for inspection: {}", self.0.display());
        } else {
            remove(&self.0);
        }
    }
}

impl Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<OsStr> for Scratch {
    fn as_ref(&self) -> &OsStr {
        self.0.as_os_str()
    }
}
