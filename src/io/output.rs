//! Output files, written safely.
//!
//! - Every target is checked before any work ([`check_outputs`]): it must not exist, or be a
//!   regular file (never a device, folder or symbolic link), must not be an input file nor
//!   another output of the same run, and its folder must accept a file.
//! - Files are written under a short temporary name beside the target,
//!   `.glidersim-<hash of the target's name>-<pid>.part`, and an [`OutputBatch`] renames them
//!   all only when every one is complete: a failed run leaves every previous file untouched.
//! - Live temporaries are listed process-wide; [`abandon_outputs`] removes them (the binary's
//!   handler of SIGINT, SIGTERM, SIGHUP and SIGQUIT calls it, then exits with 128 + the signal
//!   number). Temporaries of a target left by a process that no longer runs (SIGKILL, power
//!   loss) are removed on its next write.

use std::ffi::OsStr;
use std::fs;
use std::io::Write;
use std::path::{Component, Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use crate::error::{Error, Result};

/// Temporaries (and probes) that exist or are about to, removed on SIGINT/SIGTERM.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn register(path: &Path) {
    live().push(path.to_path_buf());
}

fn unregister_locked(live: &mut Vec<PathBuf>, path: &Path) {
    if let Some(i) = live.iter().rposition(|p| p == path) {
        live.swap_remove(i);
    }
}

/// Remove a temporary and forget it.
fn discard(path: &Path) {
    let mut live = live();
    let _ = fs::remove_file(path);
    unregister_locked(&mut live, path);
}

/// An I/O error as a person reads it: "no space left on device", "permission denied".
pub fn io_reason(e: &std::io::Error) -> String {
    use std::io::ErrorKind as K;
    match e.kind() {
        K::StorageFull => "no space left on device".into(),
        K::PermissionDenied => "permission denied".into(),
        K::QuotaExceeded => "disk quota exceeded".into(),
        K::FileTooLarge => "file too large for the file system".into(),
        K::ReadOnlyFilesystem => "read-only file system".into(),
        _ => e.to_string(),
    }
}

/// The reason of a writer's error: the I/O error at the root of its chain when there is one
/// (a log writer's "I/O error from writing" says nothing of the disk being full).
pub fn error_reason(e: &(dyn std::error::Error + 'static)) -> String {
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            return io_reason(io);
        }
        cause = c.source();
    }
    e.to_string()
}

fn write_err(file: &Path, reason: impl Into<String>) -> Error {
    Error::Write {
        file: file.to_path_buf(),
        reason: reason.into(),
    }
}

/// The folder a target is written in (`.` for a bare name).
fn folder(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// 64-bit FNV-1a of the target's name: short, and the same in every run, so temporaries of
/// one target share a prefix whatever the length of its name.
fn name_hash(name: &OsStr) -> u64 {
    name.as_encoded_bytes()
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        })
}

/// `.glidersim-<hash>-`: the start of every temporary name of `path`'s target.
fn temp_prefix(path: &Path) -> String {
    let name = path.file_name().unwrap_or_default();
    format!(".glidersim-{:016x}-", name_hash(name))
}

/// The temporary beside `path` that process `pid` writes it through:
/// `.glidersim-<16 hex digits of the name's hash>-<pid>.part` (at most 43 bytes, so any
/// target name the file system accepts also has a temporary).
pub fn temp_path(path: &Path, pid: u32) -> PathBuf {
    folder(path).join(format!("{}{pid}.part", temp_prefix(path)))
}

fn sibling(path: &Path, suffix: &str) -> PathBuf {
    folder(path).join(format!(
        "{}{}.{suffix}",
        temp_prefix(path),
        std::process::id()
    ))
}

/// Whether process `pid` is running; `None` when this system cannot tell (no /proc).
fn pid_alive(pid: u32) -> Option<bool> {
    if !Path::new("/proc/self").exists() {
        return None;
    }
    Some(Path::new(&format!("/proc/{pid}")).exists())
}

/// Remove temporaries of `path`'s target left by processes that no longer run.
fn remove_stale(path: &Path) {
    let prefix = temp_prefix(path);
    let Ok(entries) = fs::read_dir(folder(path)) else {
        return;
    };
    let me = std::process::id();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(&prefix)) else {
            continue;
        };
        let pid = [".part", ".old", ".probe"]
            .iter()
            .find_map(|s| rest.strip_suffix(s))
            .and_then(|p| p.parse::<u32>().ok());
        let Some(pid) = pid.filter(|&p| p != me) else {
            continue;
        };
        let regular = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if regular && pid_alive(pid) == Some(false) {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Refuse a target that exists and is not a regular file. Replacing a device node with a
/// file breaks the system (as root), replacing a symbolic link leaves the file it points to
/// stale, and a folder cannot be replaced.
fn check_target(path: &Path) -> Result<()> {
    #[cfg(unix)]
    let trailing_slash = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().ends_with(b"/")
    };
    #[cfg(not(unix))]
    let trailing_slash = false;
    let named = matches!(path.components().next_back(), Some(Component::Normal(_)));
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => Err(write_err(
            path,
            "is a symbolic link; give the file it points to (writing would replace the link, not the file)",
        )),
        Ok(m) if m.is_dir() => Err(write_err(path, "is a directory; give a file name")),
        Ok(m) if !m.is_file() => Err(write_err(
            path,
            "is not a regular file (a device, FIFO or socket); refusing to replace it",
        )),
        _ if !named || trailing_slash => Err(write_err(path, "is not a file name")),
        _ => Ok(()),
    }
}

/// The file a path names, independent of its spelling: symbolic links and `.`/`..`
/// resolved as far as the path exists, the rest appended.
fn identity(path: &Path) -> PathBuf {
    if let Ok(c) = fs::canonicalize(path) {
        return c;
    }
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    for base in abs.ancestors() {
        if let Ok(mut out) = fs::canonicalize(base) {
            let rest = abs.strip_prefix(base).unwrap_or(Path::new(""));
            for c in rest.components() {
                match c {
                    Component::ParentDir => {
                        out.pop();
                    }
                    Component::Normal(n) => out.push(n),
                    _ => {}
                }
            }
            return out;
        }
    }
    abs
}

/// Create `path`'s folder if missing and check that it accepts a new file.
fn probe(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    let probe = sibling(path, "probe");
    register(&probe);
    let made = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe);
    discard(&probe);
    made.map(drop).map_err(|e| write_err(path, io_reason(&e)))
}

/// Check the output files of a run before any work is done.
///
/// Each output must not exist or be a regular file (not a directory, device, FIFO, socket
/// or symbolic link), must not be one of `inputs` nor another output (compared after
/// resolving links, `.` and `..`, so `./g.json` is `g.json`), and its folder is created when
/// missing and must accept a file. Errors are [`Error::Write`] naming the output.
pub fn check_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<()> {
    let inputs: Vec<(&Path, PathBuf)> = inputs.iter().map(|p| (*p, identity(p))).collect();
    let mut seen: Vec<(&Path, PathBuf)> = Vec::new();
    for &out in outputs {
        check_target(out)?;
        let id = identity(out);
        if let Some((input, _)) = inputs.iter().find(|(_, i)| *i == id) {
            return Err(write_err(
                out,
                format!(
                    "is the input file {}; writing it would replace the input",
                    input.display()
                ),
            ));
        }
        if let Some((first, _)) = seen.iter().find(|(_, i)| *i == id) {
            return Err(write_err(
                out,
                format!(
                    "is the same file as the output {}; give each output its own file",
                    first.display()
                ),
            ));
        }
        seen.push((out, id));
    }
    for &out in outputs {
        probe(out)?;
    }
    Ok(())
}

/// Check that `path` can be written before any work is done ([`check_outputs`] of one
/// output and no inputs).
pub fn check_writable(path: &Path) -> Result<()> {
    check_outputs(&[], &[path])
}

struct Staged {
    target: PathBuf,
    id: PathBuf,
    tmp: PathBuf,
    /// A file of an output folder, recorded as ours in the folder's [`OWNED_RECORD`].
    owned: bool,
}

/// The record, in every output folder that glidersim names files in (`fly --plot DIR`,
/// `logs/`, `polar --plot-dir`, ...), of the files it wrote there: one line per file,
/// `<FNV-1a 64 of the content, 16 hex digits> <size in bytes> <name>`. A file of such a
/// folder is replaced only when the record lists it with its present size and content; any
/// other file (the user's, or ours changed since) is refused by name.
pub const OWNED_RECORD: &str = ".glidersim-outputs";

/// FNV-1a 64 of a file's content, and its size.
fn content_hash(path: &Path) -> std::io::Result<(u64, u64)> {
    use std::io::Read;
    let mut f = fs::File::open(path)?;
    let mut buf = vec![0u8; 1 << 16];
    let (mut h, mut n) = (0xcbf2_9ce4_8422_2325u64, 0u64);
    loop {
        let k = f.read(&mut buf)?;
        if k == 0 {
            return Ok((h, n));
        }
        n += k as u64;
        for &b in &buf[..k] {
            h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// The record of `dir`: name -> (hash, size). A missing or unreadable record is empty.
fn read_record(dir: &Path) -> Vec<(String, u64, u64)> {
    let Ok(text) = fs::read_to_string(dir.join(OWNED_RECORD)) else {
        return Vec::new();
    };
    text.lines()
        .filter_map(|l| {
            let mut it = l.splitn(3, ' ');
            let h = u64::from_str_radix(it.next()?, 16).ok()?;
            let n = it.next()?.parse().ok()?;
            Some((it.next()?.to_string(), h, n))
        })
        .collect()
}

/// Refuse any of `paths` (files that glidersim names in an output folder) that exists and is
/// not recorded as ours, unchanged, in its folder's [`OWNED_RECORD`]. Called before any work.
pub fn check_owned(paths: &[&Path]) -> Result<()> {
    for &p in paths {
        if fs::symlink_metadata(p).is_err() {
            continue;
        }
        check_target(p)?;
        let name = p.file_name().unwrap_or_default().to_string_lossy();
        let recorded = read_record(folder(p))
            .into_iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, h, n)| (h, n));
        let now = content_hash(p).ok();
        if recorded.is_none() || recorded != now {
            return Err(write_err(
                p,
                format!(
                    "exists and was not written by glidersim{} (its folder's {OWNED_RECORD} does not list it as it is); move it away or choose another folder",
                    if recorded.is_some() { ", or was changed since" } else { "" }
                ),
            ));
        }
    }
    Ok(())
}

/// Files written together: each to its temporary, then all renamed by [`Self::commit`].
/// Dropped without a commit (an error on the way), it removes its temporaries and every
/// previous file stays as it was.
#[derive(Default)]
pub struct OutputBatch {
    staged: Vec<Staged>,
}

impl OutputBatch {
    pub fn new() -> Self {
        Self::default()
    }

    /// Write `path`'s content: `write` fills the temporary path it is given.
    pub fn write(&mut self, path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        check_target(path)?;
        let id = identity(path);
        if let Some(s) = self.staged.iter().find(|s| s.id == id) {
            return Err(write_err(
                path,
                format!(
                    "is the same file as the output {}; give each output its own file",
                    s.target.display()
                ),
            ));
        }
        remove_stale(path);
        let tmp = temp_path(path, std::process::id());
        register(&tmp);
        if let Err(e) = write(&tmp) {
            discard(&tmp);
            return Err(e);
        }
        self.staged.push(Staged {
            target: path.to_path_buf(),
            id,
            tmp,
            owned: false,
        });
        Ok(())
    }

    /// Record the staged `path`, a file glidersim names in an output folder, in the folder's
    /// [`OWNED_RECORD`] on commit (checked before any work by [`check_owned`]).
    pub fn own(&mut self, path: &Path) {
        for s in self.staged.iter_mut().filter(|s| s.target == path) {
            s.owned = true;
        }
    }

    /// [`Self::write_bytes`] of a file glidersim names in an output folder.
    pub fn write_owned_bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.write_bytes(path, bytes)?;
        if let Some(s) = self.staged.last_mut() {
            s.owned = true;
        }
        Ok(())
    }

    /// Stage the updated [`OWNED_RECORD`] of every folder with owned files.
    fn stage_records(&mut self) -> Result<()> {
        let mut folders: Vec<PathBuf> = Vec::new();
        for s in self.staged.iter().filter(|s| s.owned) {
            let dir = folder(&s.target).to_path_buf();
            if !folders.contains(&dir) {
                folders.push(dir);
            }
        }
        for dir in folders {
            let mut record = read_record(&dir);
            for s in self
                .staged
                .iter()
                .filter(|s| s.owned && folder(&s.target) == dir)
            {
                let name = s
                    .target
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned();
                let (h, n) =
                    content_hash(&s.tmp).map_err(|e| write_err(&s.target, io_reason(&e)))?;
                record.retain(|(r, _, _)| *r != name);
                record.push((name, h, n));
            }
            // Entries of files that are gone say nothing.
            record.retain(|(r, _, _)| {
                dir.join(r).exists() || self.staged.iter().any(|s| s.target == dir.join(r))
            });
            record.sort();
            let text: String = record
                .iter()
                .map(|(r, h, n)| format!("{h:016x} {n} {r}\n"))
                .collect();
            self.write_bytes(&dir.join(OWNED_RECORD), text.as_bytes())?;
        }
        Ok(())
    }

    /// Write `bytes` to `path`, synced to disk before the rename.
    pub fn write_bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.write(path, |tmp| {
            let mut f = fs::File::create(tmp).map_err(|e| write_err(path, io_reason(&e)))?;
            f.write_all(bytes)
                .and_then(|()| f.sync_all())
                .map_err(|e| write_err(path, io_reason(&e)))
        })
    }

    /// Rename every temporary to its target; returns the targets. If any rename fails, the
    /// ones already done are undone (the previous files were kept as hard links) and the
    /// error names the file that failed.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        self.stage_records()?;
        // Holding the list keeps a signal from cleaning up half-way through the renames.
        let mut live = live();
        let staged = std::mem::take(&mut self.staged);
        let result = commit_locked(&staged);
        for s in &staged {
            let _ = fs::remove_file(&s.tmp);
            unregister_locked(&mut live, &s.tmp);
        }
        result.map(|()| {
            staged
                .into_iter()
                .map(|s| s.target)
                .filter(|t| t.file_name() != Some(OsStr::new(OWNED_RECORD)))
                .collect()
        })
    }
}

impl Drop for OutputBatch {
    fn drop(&mut self) {
        for s in self.staged.drain(..) {
            discard(&s.tmp);
        }
    }
}

/// What a target was before the renames of a commit.
enum Before {
    Absent,
    /// Kept under this hard link.
    Kept(PathBuf),
    /// Existed, but could not be kept (no hard links on this file system).
    Lost,
}

fn commit_locked(staged: &[Staged]) -> Result<()> {
    for s in staged {
        check_target(&s.target)?;
    }
    // A single rename is atomic by itself; several need the previous files to roll back.
    let keep = staged.len() > 1;
    let undo = |before: &[Before]| {
        for (s, b) in staged.iter().zip(before) {
            match b {
                Before::Kept(b) => {
                    let _ = fs::rename(b, &s.target);
                }
                Before::Absent => {
                    let _ = fs::remove_file(&s.target);
                }
                Before::Lost => {}
            }
        }
    };
    let mut before = Vec::new();
    for s in staged {
        let b = if !keep || !s.target.exists() {
            Before::Absent
        } else {
            let b = sibling(&s.target, "old");
            let _ = fs::remove_file(&b);
            match fs::hard_link(&s.target, &b) {
                Ok(()) => Before::Kept(b),
                Err(_) => Before::Lost,
            }
        };
        if let Err(e) = fs::rename(&s.tmp, &s.target) {
            if let Before::Kept(b) = &b {
                let _ = fs::remove_file(b);
            }
            undo(&before);
            return Err(write_err(&s.target, io_reason(&e)));
        }
        before.push(b);
    }
    for b in &before {
        if let Before::Kept(b) = b {
            let _ = fs::remove_file(b);
        }
    }
    Ok(())
}

/// Write `path` through a temporary file: `write` fills the temporary path; on success it is
/// renamed to `path`, on failure removed.
pub fn write_via_temp(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let mut batch = OutputBatch::new();
    batch.write(path, write)?;
    batch.commit().map(drop)
}

/// Write bytes to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut batch = OutputBatch::new();
    batch.write_bytes(path, bytes)?;
    batch.commit().map(drop)
}

/// Create an output folder (and its parents) if it does not exist.
pub fn create_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(write_err(dir, "is not a folder"));
    }
    fs::create_dir_all(dir).map_err(|source| Error::Write {
        file: dir.to_path_buf(),
        reason: format!("cannot create the folder: {source}"),
    })
}

/// Every live temporary of this process, removed; while the returned guard lives no
/// temporary is created or renamed. A program's signal handler calls this and exits (the
/// library installs no handler: process policy belongs to the binary or to Python).
pub fn abandon_outputs() -> AbandonedOutputs {
    let live = live();
    for p in live.iter() {
        let _ = fs::remove_file(p);
    }
    AbandonedOutputs(live)
}

/// Held by [`abandon_outputs`]' caller until it exits.
pub struct AbandonedOutputs(#[allow(dead_code)] MutexGuard<'static, Vec<PathBuf>>);
