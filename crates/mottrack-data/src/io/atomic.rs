//! File output, the one way every command writes a file.
//!
//! [`write_atomic`] writes a temporary file `.<name>.tmp<PID>` beside the target, then
//! renames it, so a failed or interrupted run never leaves a half-written file.
//! [`write_output`] is what every `--output FILE` goes through: `-` is standard output; a
//! path that exists and is not a regular file (a FIFO, a terminal, `/dev/null`,
//! `/dev/stdout`) is opened and written through, never replaced by a regular file; a
//! regular file (or a link to one: its target) or a new path is written atomically.
//! [`refuse_input`] refuses an output that is one of the command's inputs (same file:
//! device and inode), and [`remove_stale_temporaries`] removes the temporary files that
//! killed processes left behind.

use mottrack_core::error::ShowPath as _;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// A file-system operation failed.
    #[error("cannot {action} {}: {reason}", path.shown())]
    Io {
        /// What was being done ("create folder", "write", "rename ... to").
        action: String,
        /// The path it was done to.
        path: PathBuf,
        /// The operating system's reason.
        reason: std::io::Error,
    },
    /// The output path is a folder.
    #[error("{}: is a folder, not a file; give a file name", .0.shown())]
    IsFolder(PathBuf),
    /// The output is one of the command's inputs.
    #[error("{}: is an input of this command ({what}); choose another output path", output.shown())]
    IsInput {
        /// The output path as given.
        output: PathBuf,
        /// What the input is ("the result file ...", "the gt file ...").
        what: String,
    },
}

fn io_error(action: impl Into<String>, path: &Path) -> impl FnOnce(std::io::Error) -> WriteError {
    let action = action.into();
    let path = path.to_path_buf();
    move |reason| WriteError::Io { action, path, reason }
}

/// The temporary file [`write_atomic`] writes beside `path` (`.<name>.tmp<PID>`).
fn temporary_path(path: &Path) -> PathBuf {
    let parent = parent_of(path);
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    parent.join(format!(".{file_name}{TEMPORARY_INFIX}{}", std::process::id()))
}

/// What separates a target's name from the writer's PID in a temporary file name.
const TEMPORARY_INFIX: &str = ".tmp";

fn parent_of(path: &Path) -> &Path {
    path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename),
/// creating the parent folder if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)?;
    file.commit()
}

/// A file written piece by piece into its temporary file ([`temporary_path`]) and renamed to
/// its target by [`AtomicFile::commit`]: until then the target is untouched, and a file
/// dropped without a commit (an error on the way) leaves no temporary file behind.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
    /// Bytes handed to the file so far, and how many of them were handed to the disk
    /// ([`start_writeback`]).
    written: u64,
    started: u64,
}

/// Asks the kernel to start writing `len` bytes of `file` from `offset` to the disk without
/// waiting, so that the flush at [`AtomicFile::commit`] finds less to write (Linux only; a
/// hint: failures are ignored, the flush decides).
fn start_writeback(file: &std::fs::File, offset: u64, len: u64) {
    #[cfg(target_os = "linux")]
    {
        use std::os::fd::AsRawFd;
        let (Ok(offset), Ok(len)) = (i64::try_from(offset), i64::try_from(len)) else { return };
        // SAFETY: a plain system call on an open descriptor; it reads no memory of ours.
        unsafe { libc::sync_file_range(file.as_raw_fd(), offset, len, libc::SYNC_FILE_RANGE_WRITE) };
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (file, offset, len);
}

/// The bytes [`AtomicFile::write_all`] lets pile up in the file before it starts their
/// writeback.
const WRITEBACK_STEP: u64 = 1 << 16;
/// A page of the page cache (the common size; a larger one only makes a range less aligned).
const PAGE: u64 = 4096;

impl AtomicFile {
    /// Starts writing `path`, creating its parent folder if needed.
    pub fn create(path: &Path) -> Result<Self, WriteError> {
        let parent = parent_of(path);
        std::fs::create_dir_all(parent).map_err(io_error("create folder", parent))?;
        let temporary = temporary_path(path);
        // A regular file of that name is a stale one of this PID; anything else (a planted
        // link) is left alone, and the exclusive, link-refusing create below fails on it.
        if std::fs::symlink_metadata(&temporary).is_ok_and(|m| m.file_type().is_file()) {
            let _ = std::fs::remove_file(&temporary);
        }
        let file = create_new(&temporary).map_err(io_error("create", &temporary))?;
        Ok(Self {
            target: path.to_path_buf(),
            temporary,
            file: Some(std::io::BufWriter::with_capacity(1 << 16, file)),
            written: 0,
            started: 0,
        })
    }

    /// Appends `bytes`; once a step's worth has reached the file, its writeback starts.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), WriteError> {
        let Some(file) = &mut self.file else { return Ok(()) };
        file.write_all(bytes).map_err(io_error("write", &self.temporary))?;
        self.written += bytes.len() as u64;
        // Whole pages only: a partial last page would be written twice.
        let in_file = (self.written - file.buffer().len() as u64) & !(PAGE - 1);
        if in_file >= self.started + WRITEBACK_STEP {
            start_writeback(file.get_ref(), self.started, in_file - self.started);
            self.started = in_file;
        }
        Ok(())
    }

    /// Flushes the file to disk and renames it to its target.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let Some(file) = self.file.take() else { return Ok(()) };
        let result = (|| -> Result<(), WriteError> {
            let file = file.into_inner().map_err(|e| io_error("write", &self.temporary)(e.into_error()))?;
            // A flush that fails (a full disk or quota found only now, an I/O error) means the
            // file may be incomplete; a file system without flushes is not an error.
            match file.sync_all() {
                Err(e) if !matches!(e.raw_os_error(), Some(libc::EINVAL | libc::ENOTSUP)) => {
                    return Err(io_error("flush", &self.temporary)(e));
                }
                _ => {}
            }
            drop(file);
            std::fs::rename(&self.temporary, &self.target)
                .map_err(io_error(format!("rename {} to", self.temporary.shown()), &self.target))
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&self.temporary);
        }
        result
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

/// Creates `path`, which must not exist; a link of that name is never followed.
fn create_new(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW);
    }
    options.open(path)
}

/// Whether `path` means standard output (`-`).
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Writes an `--output`: `-` to standard output; an existing path that is not a regular
/// file (FIFO, character device, `/dev/stdout`, `/dev/fd/N`) opened and written through;
/// a link to a regular file through its target, atomically; a regular file or a new path
/// atomically ([`write_atomic`]). A folder is refused.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    if is_stdout(path) {
        let mut stdout = std::io::stdout().lock();
        stdout.write_all(bytes).map_err(io_error("write", Path::new("standard output")))?;
        return stdout.flush().map_err(io_error("write", Path::new("standard output")));
    }
    let descriptor = path.starts_with("/dev/fd") || path.starts_with("/proc/self/fd") || {
        let text = path.as_os_str();
        text == "/dev/stdout" || text == "/dev/stderr"
    };
    match std::fs::metadata(path) {
        Ok(metadata) if metadata.is_dir() => Err(WriteError::IsFolder(path.to_path_buf())),
        Ok(metadata) if !metadata.is_file() || descriptor => {
            // Written through: an open descriptor (appended to, as the shell opened it), a
            // FIFO or a device keeps being what it is.
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .append(descriptor)
                .open(path)
                .map_err(io_error("open", path))?;
            file.write_all(bytes).map_err(io_error("write", path))?;
            file.flush().map_err(io_error("write", path))
        }
        Ok(_) if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) => {
            let target = path.canonicalize().map_err(io_error("resolve the link", path))?;
            write_atomic(&target, bytes)
        }
        _ => write_atomic(path, bytes),
    }
}

/// Whether `a` and `b` are the same existing file (device and inode; links followed).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => same_inode(&a, &b),
        _ => false,
    }
}

#[cfg(unix)]
fn same_inode(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_inode(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    false
}

/// Refuses `output` when it is one of `inputs` (each with a few words saying what it is,
/// e.g. "the result file of dice on S-01"). Only existing regular files can clash:
/// standard output, FIFOs and devices are never inputs.
pub fn refuse_input<'a>(output: &Path, inputs: impl IntoIterator<Item = (&'a Path, String)>) -> Result<(), WriteError> {
    if is_stdout(output) || !std::fs::metadata(output).is_ok_and(|m| m.is_file()) {
        return Ok(());
    }
    for (input, what) in inputs {
        if same_file(output, input) {
            return Err(WriteError::IsInput { output: output.to_path_buf(), what });
        }
    }
    Ok(())
}

/// A temporary file of [`write_atomic`] in `dir` whose writer is no longer running:
/// `.<name>.tmp<PID>` with no `/proc/<PID>` (on systems without `/proc`, none is stale).
/// Returns the PID.
fn stale_temporary(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let at = rest.rfind(TEMPORARY_INFIX)?;
    let pid: u32 = rest[at + TEMPORARY_INFIX.len()..].parse().ok()?;
    if at == 0 || pid == std::process::id() || !Path::new("/proc/self").is_dir() {
        return None;
    }
    (!Path::new("/proc").join(pid.to_string()).exists()).then_some(pid)
}

/// Removes the stale temporary files (see [`stale_temporary`]) directly in `dir` of the
/// files named in `targets` (`.<target>.tmp<PID>` for a target `S.txt`: the names
/// [`write_atomic`] gives, never another hidden file); returns the removed paths with their
/// writers' PIDs. Only regular files are removed.
pub fn remove_stale_temporaries(dir: &Path, targets: &[&str]) -> Vec<(PathBuf, u32)> {
    remove_stale_temporaries_of(dir, |target| targets.contains(&target))
}

/// [`remove_stale_temporaries`] of the targets `ours` accepts, asked only about the
/// targets of stale temporary files found.
pub fn remove_stale_temporaries_of(dir: &Path, mut ours: impl FnMut(&str) -> bool) -> Vec<(PathBuf, u32)> {
    let mut removed = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = stale_temporary(&name) else { continue };
        // `.<target>.tmp<PID>`, the PID as written.
        let target =
            name[1..].rfind(TEMPORARY_INFIX).map(|at| (&name[1..1 + at], &name[1 + at + TEMPORARY_INFIX.len()..]));
        let Some((target, written)) = target else { continue };
        if written != pid.to_string() || !ours(target) {
            continue;
        }
        if entry.file_type().is_ok_and(|t| t.is_file()) && std::fs::remove_file(entry.path()).is_ok() {
            removed.push((entry.path(), pid));
        }
    }
    removed.sort();
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/out.txt");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(path.parent().unwrap()).unwrap().collect();
        assert_eq!(names.len(), 1, "no temporary file is left behind");
    }

    #[test]
    fn a_link_to_a_file_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.txt");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_output(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert!(matches!(write_output(dir.path(), b"x"), Err(WriteError::IsFolder(_))));
        assert!(same_file(&link, &target) && !same_file(&link, dir.path()));
    }

    #[test]
    fn temporary_names_of_dead_writers_are_stale() {
        assert_eq!(stale_temporary(".S.txt.tmp4294967295"), Some(4294967295));
        assert_eq!(stale_temporary(&format!(".S.txt.tmp{}", std::process::id())), None, "this process");
        assert_eq!(stale_temporary(".S.txt.tmp1"), None, "pid 1 is alive");
        assert_eq!(stale_temporary("S.txt.tmp4294967295"), None, "not hidden");
        assert_eq!(stale_temporary(".S.txt.tmpx"), None);
    }

    #[test]
    fn a_planted_temporary_link_is_never_followed() {
        let dir = tempfile::tempdir().unwrap();
        let precious = dir.path().join("precious.txt");
        std::fs::write(&precious, "precious").unwrap();
        let path = dir.path().join("out/S.txt");
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::os::unix::fs::symlink(&precious, temporary_path(&path)).unwrap();
        let _ = write_atomic(&path, b"result");
        assert_eq!(std::fs::read_to_string(&precious).unwrap(), "precious");
        // A stale regular temporary file of this process is replaced.
        std::fs::remove_file(temporary_path(&path)).unwrap();
        std::fs::write(temporary_path(&path), "stale").unwrap();
        write_atomic(&path, b"result").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"result");
        assert!(!temporary_path(&path).exists());
    }

    #[test]
    fn only_the_temporary_names_of_the_given_targets_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        for name in
            [".S.txt.tmp4294967295", ".notes.tmp4294967295", ".config.toml.tmp4294967295", ".T.txt.tmp4294967295"]
        {
            std::fs::write(dir.path().join(name), "x").unwrap();
        }
        let removed = remove_stale_temporaries(dir.path(), &["S.txt", "config.toml"]);
        let names: Vec<String> =
            removed.iter().map(|(p, _)| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(names, [".S.txt.tmp4294967295", ".config.toml.tmp4294967295"].map(String::from));
        assert!(dir.path().join(".notes.tmp4294967295").exists() && dir.path().join(".T.txt.tmp4294967295").exists());
    }
}
