//! Output files written atomically: to a temporary name beside the target, renamed when
//! complete, so a failed or killed run never leaves a truncated file under the final name.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A temporary path beside `path`, unique to this process.
pub fn temp_path(path: &Path) -> PathBuf {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dir.join(format!(".{name}.part{}", std::process::id()))
}

/// Write `path` through a temporary file: `write` fills the temporary path; on success it is
/// renamed to `path`, on failure removed.
pub fn write_via_temp(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temp_path(path);
    match write(&tmp) {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|source| {
            let _ = std::fs::remove_file(&tmp);
            Error::Write {
                file: path.to_path_buf(),
                reason: source.to_string(),
            }
        }),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Write bytes to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_via_temp(path, |tmp| {
        std::fs::write(tmp, bytes).map_err(|source| Error::Write {
            file: path.to_path_buf(),
            reason: source.to_string(),
        })
    })
}

/// Check that `path` can be written before any work is done: its folder is created when
/// missing, and must accept a file.
pub fn check_writable(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    let probe = temp_path(path);
    std::fs::write(&probe, b"").map_err(|source| Error::Write {
        file: path.to_path_buf(),
        reason: source.to_string(),
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Create an output folder (and its parents) if it does not exist.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        file: dir.to_path_buf(),
        reason: format!("cannot create the folder: {source}"),
    })
}
