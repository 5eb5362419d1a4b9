//! Output that never looks finished before it is: whole files written to a temporary
//! name and renamed into place, and appended streams whose length at a checkpoint is
//! recorded so a resumed run can cut them back to it.

use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::Error;

/// Write `bytes` to `path` atomically: into `.NAME.tmp` beside it, synced to disk, then
/// renamed over `path`. A crash leaves either the old file or the new one, never a part.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_with(path, |w| w.write_all(bytes))
}

/// As [`write()`], streaming: `fill` writes into the buffered temporary file, so a large file
/// (a final dump) never has to sit in memory whole.
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let tmp = temporary(path);
    let written = File::create(&tmp).and_then(|f| {
        let mut w = BufWriter::with_capacity(1 << 20, f);
        fill(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()
    });
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(Error::io(&tmp, e));
    }
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        Error::io(path, e)
    })?;
    sync_dir(path);
    Ok(())
}

pub fn temporary(path: &Path) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(path.file_name().unwrap_or_default());
    name.push(".tmp");
    path.with_file_name(name)
}

/// Make a rename in `path`'s folder durable (best effort: not every file system can).
pub fn sync_dir(path: &Path) {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

/// A file written front to back (thermo table, dump), with errors that name it.
pub struct Stream {
    path: PathBuf,
    w: BufWriter<File>,
}

impl Stream {
    /// Create (or empty) `path`.
    pub fn create(path: &Path) -> Result<Stream, Error> {
        let f = File::create(path).map_err(|e| Error::io(path, e))?;
        Ok(Stream::wrap(path, f))
    }

    /// Reopen `path` to continue it from byte `len`, cutting off anything written after
    /// that. Refused when the file is shorter than `len` (it lost data).
    pub fn resume(path: &Path, len: u64) -> Result<Stream, Error> {
        let mut f = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::Input(format!("{}: cannot reopen: {e}", path.display())))?;
        let have = f.metadata().map_err(|e| Error::io(path, e))?.len();
        if have < len {
            return Err(Error::Input(format!(
                "{}: {have} bytes, shorter than the {len} the checkpoint recorded; the run folder lost data and cannot be resumed",
                path.display()
            )));
        }
        f.set_len(len).map_err(|e| Error::io(path, e))?;
        f.seek(SeekFrom::Start(len))
            .map_err(|e| Error::io(path, e))?;
        Ok(Stream::wrap(path, f))
    }

    fn wrap(path: &Path, f: File) -> Stream {
        Stream {
            path: path.to_path_buf(),
            w: BufWriter::with_capacity(1 << 20, f),
        }
    }

    /// Write with `put`; an I/O failure becomes an error naming the file.
    pub fn put(
        &mut self,
        put: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
    ) -> Result<(), Error> {
        put(&mut self.w).map_err(|e| Error::io(&self.path, e))
    }

    /// Flush and sync to disk; returns the file's length then.
    pub fn sync(&mut self) -> Result<u64, Error> {
        let e = |e| Error::io(&self.path, e);
        self.w.flush().map_err(e)?;
        let f = self.w.get_ref();
        f.sync_data().map_err(e)?;
        Ok(f.metadata().map_err(e)?.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_is_an_error_naming_the_file() {
        let mut s = Stream::create(Path::new("/dev/full")).unwrap();
        let e = s
            .put(|w| w.write_all(&[b'x'; 1 << 21]))
            .and_then(|_| s.sync().map(|_| ()))
            .unwrap_err();
        assert_eq!(e.exit_code(), 1);
        let msg = e.to_string();
        assert!(
            msg.starts_with("/dev/full: No space left on device"),
            "{msg}"
        );
        assert!(!msg.contains('\n'));
    }

    #[test]
    fn write_replaces_whole_or_not_at_all() {
        let dir = std::env::temp_dir().join(format!("hvi-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("summary.json");
        write(&p, b"old").unwrap();
        write(&p, b"new").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"new");
        assert!(!temporary(&p).exists());
        // A target that cannot be replaced (a folder) fails and leaves no temporary.
        let blocked = dir.join("blocked");
        fs::create_dir_all(blocked.join("inside")).unwrap();
        assert!(write(&blocked, b"x").is_err());
        assert!(!temporary(&blocked).exists());
        fs::remove_dir_all(&dir).unwrap();
    }
}
