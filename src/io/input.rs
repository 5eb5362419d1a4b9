//! Reading input files: scenes, sweeps, calibrations.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::Error;

/// An input file as text; `what` names its kind in messages ("scene", "sweep"). Refuses a
/// folder, a file over 256 MB (a device such as /dev/zero must not fill memory) and bytes
/// that are not UTF-8, each in one line naming the file.
pub fn read_text(path: &Path, what: &str) -> Result<String, Error> {
    let shown = path.display();
    if path.is_dir() {
        return Err(Error::Input(format!(
            "{shown}: is a folder; give a {what} file (.toml)"
        )));
    }
    let limit: u64 = 1 << 28;
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            std::io::Read::read_to_end(&mut std::io::Read::take(f, limit + 1), &mut bytes)
        })
        .map_err(|e| Error::Input(format!("{shown}: cannot read: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(Error::Input(format!(
            "{shown}: larger than {} MB; a {what} is a short text file",
            limit >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::Input(format!(
            "{shown}: not UTF-8 text (bad byte at offset {}); save the {what} as UTF-8",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Parse TOML `text` as a `T`; the error names `origin` and the line, on one line.
pub fn parse_toml<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, Error> {
    toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
        let msg = e.message().replace('\n', " ");
        match line {
            Some(l) => Error::Input(format!("{origin}:{l}: {msg}")),
            None => Error::Input(format!("{origin}: {msg}")),
        }
    })
}
