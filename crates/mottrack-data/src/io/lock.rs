//! The advisory lock of an output folder: `<dir>/.mottrack.lock`, locked (`flock`, through
//! [`std::fs::File::try_lock`]) for as long as a command writes the folder and holding the
//! writer's PID, so that a second command on the same folder fails at once with a message
//! naming the holder instead of mixing its files with the first one's. The lock goes with
//! the process (closed file, exit or kill). A finished command removes the lock file while
//! still holding the lock, so that no lock file is left behind; a command that opened it
//! meanwhile finds, once it holds the lock, that the path names another file (or none) and
//! opens the path again. A killed command leaves it, hidden and skipped by every listing.
//!
//! [`lock_file`] locks one file itself by the same rules (a file a command appends to, such
//! as `tune`'s journal): never through a link, never a FIFO, a device or a folder.

use crate::io::entry::what_is;
use mottrack_core::error::ShowPath as _;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file's name inside the locked folder.
pub const LOCK_FILE: &str = ".mottrack.lock";

/// The open flags of every lock: never through a link (`O_NOFOLLOW`), never blocking on a
/// FIFO planted in between (`O_NONBLOCK`).
pub const NO_FOLLOW_FLAGS: i32 = libc::O_NOFOLLOW | libc::O_NONBLOCK;

/// The width of the holder record in the lock file.
const RECORD_BYTES: usize = 64;

/// A held folder lock; dropping it releases the lock.
#[derive(Debug)]
pub struct FolderLock {
    /// The locked file (the lock lives as long as it is open).
    file: File,
    /// The lock file (`<dir>/.mottrack.lock`), removed when the lock is dropped.
    path: PathBuf,
    /// The folders this lock created, deepest first.
    created_folders: Vec<PathBuf>,
}

/// Why a folder could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the lock.
    #[error(
        "{} is in use by another mottrack command ({holder}; lock file {}): wait for it to finish, or choose another output folder",
        dir.shown(),
        path.shown()
    )]
    Held {
        /// The folder.
        dir: PathBuf,
        /// The lock file.
        path: PathBuf,
        /// Who holds it, from the lock file ("pid 1234, mottrack run").
        holder: String,
    },
    /// Another process holds the lock of a file locked with [`lock_file`].
    #[error("{} is in use by another mottrack command ({holder}): wait for it to finish, or choose another file", path.shown())]
    FileHeld {
        /// The locked file.
        path: PathBuf,
        /// Who holds it ("pid 1234"), as far as the system tells.
        holder: String,
    },
    /// Something other than a regular file (a link, a folder, a FIFO) has the lock file's name.
    #[error(
        "{}: is {what}, not a regular file; mottrack's lock file must be one (a link is never followed): remove it",
        path.shown()
    )]
    NotAFile {
        /// The lock file's path.
        path: PathBuf,
        /// What it is ("a link", "a folder", ...).
        what: &'static str,
    },
    /// The folder or the lock file could not be created, opened or locked.
    #[error("cannot {action} {}: {reason}", path.shown())]
    Io {
        /// What was being done.
        action: &'static str,
        path: PathBuf,
        /// The operating system's reason.
        reason: std::io::Error,
    },
}

/// Locks `dir` (created if missing) for `command` (a few words, e.g. "mottrack run"), or
/// fails at once with [`LockError::Held`] naming the holder.
pub fn lock_folder(dir: &Path, command: &str) -> Result<FolderLock, LockError> {
    let io = |action: &'static str, path: &Path| {
        let path = path.to_path_buf();
        move |reason| LockError::Io { action, path, reason }
    };
    let created_folders: Vec<PathBuf> = dir
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| std::fs::symlink_metadata(a).is_err())
        .map(Path::to_path_buf)
        .collect();
    std::fs::create_dir_all(dir).map_err(io("create folder", dir))?;
    let path = dir.join(LOCK_FILE);
    let not_a_file = |what| LockError::NotAFile { path: path.clone(), what };
    if let Ok(metadata) = std::fs::symlink_metadata(&path)
        && !metadata.file_type().is_file()
    {
        return Err(not_a_file(what_is(&metadata.file_type())));
    }
    let open = |create_new: bool| open_no_follow(&path, create_new);
    // A lock on a lock file that another command removed in between (every command removes
    // its lock file as it finishes) would lock nothing: the path must still name the locked
    // file, else it is opened again.
    let mut attempts = 0;
    let mut file = loop {
        if attempts > 0 {
            // The other command may have removed the folder too, when it was empty.
            std::fs::create_dir_all(dir).map_err(io("create folder", dir))?;
        }
        let mut file = match open(true) {
            Ok(file) => file,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => match open(false) {
                Ok(file) => file,
                Err(e) if e.raw_os_error() == Some(libc::ELOOP) => return Err(not_a_file("a link")),
                Err(reason) => return Err(LockError::Io { action: "open", path, reason }),
            },
            Err(reason) => return Err(LockError::Io { action: "open", path, reason }),
        };
        match file.metadata() {
            Ok(metadata) if metadata.is_file() => {}
            Ok(metadata) => return Err(not_a_file(what_is(&metadata.file_type()))),
            Err(reason) => return Err(LockError::Io { action: "open", path, reason }),
        }
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                // An empty record: the holder is starting (it writes its record right after
                // locking) or finishing (it removes the file, or empties the record when it
                // cannot, then unlocks). Give it a moment, and take the lock if it was
                // finishing; a file removed meanwhile is opened again below.
                let mut holder = String::new();
                let mut acquired = false;
                for _ in 0..50 {
                    let mut text = String::new();
                    let _ = file.rewind();
                    let _ = file.read_to_string(&mut text);
                    holder = mottrack_core::error::excerpt(text.lines().next().map(str::trim).unwrap_or_default());
                    if !holder.is_empty() {
                        break;
                    }
                    if file.try_lock().is_ok() {
                        acquired = true;
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
                if !acquired {
                    if attempts < 20 && !same_file(&file, &path) {
                        // The holder removed this file as it finished: open the path again.
                        attempts += 1;
                        continue;
                    }
                    if holder.is_empty() {
                        holder = "holder unknown".to_string();
                    }
                    return Err(LockError::Held { dir: dir.to_path_buf(), path, holder });
                }
            }
            Err(TryLockError::Error(reason)) => return Err(LockError::Io { action: "lock", path, reason }),
        }
        attempts += 1;
        if same_file(&file, &path) {
            break file;
        }
        if attempts >= 20 {
            // Never a lock on a file the path no longer names: that would exclude nobody.
            let holder = "the lock file was replaced 20 times while being locked".to_string();
            return Err(LockError::Held { dir: dir.to_path_buf(), path, holder });
        }
    };
    // One write of a fixed-width record over the previous one: a reader sees a whole record.
    let mut record = format!("pid {}, {command}", std::process::id());
    while record.len() < RECORD_BYTES - 1 {
        record.push(' ');
    }
    record.push('\n');
    file.rewind().map_err(io("write", &path))?;
    file.write_all(record.as_bytes()).map_err(io("write", &path))?;
    // Cut only a longer file (a truncate costs an inode update even when it changes nothing).
    if file.metadata().map_or(true, |m| m.len() != record.len() as u64) {
        file.set_len(record.len() as u64).map_err(io("write", &path))?;
    }
    Ok(FolderLock { file, path, created_folders })
}

/// Opens `path` for reading and writing, never through a link (O_NOFOLLOW), never blocking
/// on a FIFO planted in between (O_NONBLOCK); `create_new`: only if it does not exist.
fn open_no_follow(path: &Path, create_new: bool) -> std::io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true).write(true);
    if create_new {
        options.create_new(true);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(NO_FOLLOW_FLAGS);
    }
    options.open(path)
}

/// A file locked by [`lock_file`]; the lock lasts as long as `file` is open.
#[derive(Debug)]
pub struct LockedFile {
    /// The open, locked file (read and write, at offset 0).
    pub file: File,
    /// Whether [`lock_file`] created it (it did not exist).
    pub created: bool,
}

/// Opens `path` (created if missing, with its folder) for reading and writing and locks it
/// (`flock`) for as long as the returned file is open, or fails at once: with
/// [`LockError::FileHeld`] naming the holder's pid when the system tells it, or with
/// [`LockError::NotAFile`] when `path` is a link, a folder, a FIFO or a device (never
/// followed or opened as such).
pub fn lock_file(path: &Path) -> Result<LockedFile, LockError> {
    let not_a_file = |what| LockError::NotAFile { path: path.to_path_buf(), what };
    if let Ok(metadata) = std::fs::symlink_metadata(path)
        && !metadata.file_type().is_file()
    {
        return Err(not_a_file(what_is(&metadata.file_type())));
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|reason| LockError::Io {
            action: "create folder",
            path: dir.to_path_buf(),
            reason,
        })?;
    }
    let io = |action: &'static str| move |reason| LockError::Io { action, path: path.to_path_buf(), reason };
    let (file, created) = match open_no_follow(path, true) {
        Ok(file) => (file, true),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => match open_no_follow(path, false) {
            Ok(file) => (file, false),
            Err(e) if e.raw_os_error() == Some(libc::ELOOP) => return Err(not_a_file("a link")),
            Err(reason) => return Err(io("open")(reason)),
        },
        Err(reason) => return Err(io("open")(reason)),
    };
    let metadata = file.metadata().map_err(io("open"))?;
    if !metadata.is_file() {
        return Err(not_a_file(what_is(&metadata.file_type())));
    }
    match file.try_lock() {
        Ok(()) => Ok(LockedFile { file, created }),
        Err(TryLockError::WouldBlock) => {
            let holder =
                flock_holder(&metadata).map_or_else(|| "holder unknown".to_string(), |pid| format!("pid {pid}"));
            Err(LockError::FileHeld { path: path.to_path_buf(), holder })
        }
        Err(TryLockError::Error(reason)) => Err(io("lock")(reason)),
    }
}

/// The pid holding a `flock` on the file of `metadata`, from Linux's `/proc/locks`
/// (`1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF`: pid, then device major:minor in hex
/// and inode).
fn flock_holder(metadata: &std::fs::Metadata) -> Option<u32> {
    use std::os::unix::fs::MetadataExt;
    let dev = metadata.dev();
    let (major, minor) = (libc::major(dev), libc::minor(dev));
    let wanted = format!("{major:02x}:{minor:02x}:{}", metadata.ino());
    let locks = std::fs::read_to_string("/proc/locks").ok()?;
    locks.lines().find_map(|line| {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let at = fields.iter().position(|f| *f == "FLOCK")?;
        (fields.get(at + 4) == Some(&wanted.as_str())).then(|| fields.get(at + 3)?.parse().ok()).flatten()
    })
}

/// Whether `path` (not followed) is the file `file` has open.
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::symlink_metadata(path)) {
        (Ok(open), Ok(named)) => open.dev() == named.dev() && open.ino() == named.ino(),
        _ => false,
    }
}

impl FolderLock {
    /// For a command that wrote nothing: removes the lock file now, then the folders this lock
    /// created that are empty, so that nothing is left where nothing was written. The lock
    /// itself is held until the value is dropped.
    pub fn remove_if_unused(&self) {
        self.remove_file();
        for folder in &self.created_folders {
            if std::fs::remove_dir(folder).is_err() {
                break;
            }
        }
    }
}

impl FolderLock {
    /// Removes the lock file if the path still names it (no other command removes it while
    /// this one holds the lock); else, or if that fails, empties the holder record.
    fn remove_file(&self) {
        if !(same_file(&self.file, &self.path) && std::fs::remove_file(&self.path).is_ok()) {
            let _ = self.file.set_len(0);
        }
    }
}

impl Drop for FolderLock {
    /// Removes the lock file while still holding the lock, then releases it: a finished
    /// command leaves no lock file (so `diff -r` of two runs shows no difference).
    fn drop(&mut self) {
        self.remove_file();
        let _ = self.file.unlock();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lock_file_removed_or_replaced_under_an_open_handle_is_not_the_same_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(LOCK_FILE);
        std::fs::write(&path, "x").unwrap();
        let file = File::open(&path).unwrap();
        assert!(same_file(&file, &path));
        std::fs::remove_file(&path).unwrap();
        assert!(!same_file(&file, &path), "removed");
        std::fs::write(&path, "y").unwrap();
        assert!(!same_file(&file, &path), "replaced by another file");
        // A lock whose file was removed while held does not keep the next one out, and the
        // next one's file is the one at the path (a third is refused).
        let first = lock_folder(dir.path(), "first").unwrap();
        std::fs::remove_file(&path).unwrap();
        drop(first);
        let second = lock_folder(dir.path(), "second").unwrap();
        assert!(same_file(&second.file, &path));
        assert!(matches!(lock_folder(dir.path(), "third"), Err(LockError::Held { .. })));
    }

    #[test]
    fn a_second_lock_names_the_holder_until_the_first_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let first = lock_folder(&out, "mottrack run").unwrap();
        let error = lock_folder(&out, "mottrack run").unwrap_err().to_string();
        assert!(error.contains(&format!("pid {}, mottrack run", std::process::id())), "{error}");
        assert!(error.contains("is in use by another mottrack command"), "{error}");
        drop(first);
        assert!(!out.join(LOCK_FILE).exists(), "a released lock leaves no lock file");
        lock_folder(&out, "mottrack run").unwrap();
    }

    #[test]
    fn a_lock_file_that_is_a_link_or_not_a_file_is_refused_and_never_followed() {
        let dir = tempfile::tempdir().unwrap();
        let precious = dir.path().join("precious.txt");
        std::fs::write(&precious, "precious").unwrap();
        let out = dir.path().join("out");
        std::fs::create_dir_all(&out).unwrap();
        std::os::unix::fs::symlink("../precious.txt", out.join(LOCK_FILE)).unwrap();
        let error = lock_folder(&out, "mottrack run").unwrap_err().to_string();
        assert!(error.contains("not a regular file"), "{error}");
        assert_eq!(std::fs::read_to_string(&precious).unwrap(), "precious");
        std::fs::remove_file(out.join(LOCK_FILE)).unwrap();
        std::fs::create_dir(out.join(LOCK_FILE)).unwrap();
        let error = lock_folder(&out, "mottrack run").unwrap_err().to_string();
        assert!(error.contains("not a regular file"), "{error}");
    }

    #[test]
    fn an_unused_lock_removes_what_it_created() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a/b");
        let lock = lock_folder(&out, "mottrack run").unwrap();
        lock.remove_if_unused();
        drop(lock);
        assert!(!dir.path().join("a").exists());
        // An existing folder stays; a lock file that was there (left by a killed command) goes.
        std::fs::create_dir_all(&out).unwrap();
        let lock = lock_folder(&out, "mottrack run").unwrap();
        lock.remove_if_unused();
        drop(lock);
        assert!(out.is_dir() && !out.join(LOCK_FILE).exists());
        std::fs::write(out.join(LOCK_FILE), "pid 1, mottrack run\n").unwrap();
        let lock = lock_folder(&out, "mottrack run").unwrap();
        assert!(out.join(LOCK_FILE).is_file());
        lock.remove_if_unused();
        assert!(!out.join(LOCK_FILE).exists());
        drop(lock);
        assert!(out.is_dir() && !out.join(LOCK_FILE).exists());
    }

    #[test]
    fn racing_lockers_exclude_each_other_while_lock_files_come_and_go() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let holders = std::sync::atomic::AtomicUsize::new(0);
        let (acquired, most) = (std::sync::atomic::AtomicUsize::new(0), std::sync::atomic::AtomicUsize::new(0));
        use std::sync::atomic::Ordering::SeqCst;
        std::thread::scope(|scope| {
            for _ in 0..4 {
                scope.spawn(|| {
                    for _ in 0..400 {
                        // Each locker opens its own file description, as another process would.
                        let Ok(lock) = lock_folder(&out, "racer") else { continue };
                        let now = holders.fetch_add(1, SeqCst) + 1;
                        most.fetch_max(now, SeqCst);
                        acquired.fetch_add(1, SeqCst);
                        assert!(same_file(&lock.file, &lock.path), "a held lock is the file at the path");
                        std::thread::yield_now();
                        holders.fetch_sub(1, SeqCst);
                        drop(lock);
                    }
                });
            }
        });
        assert_eq!(most.load(SeqCst), 1, "two lockers held the folder at once");
        assert!(acquired.load(SeqCst) > 0);
        assert!(!out.join(LOCK_FILE).exists());
    }

    #[test]
    fn a_locked_file_is_refused_to_a_second_locker_naming_the_pid_and_links_are_never_followed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/journal.jsonl");
        let first = lock_file(&path).unwrap();
        assert!(first.created && path.is_file());
        let error = lock_file(&path).unwrap_err();
        assert!(matches!(&error, LockError::FileHeld { .. }), "{error}");
        // flock locks belong to the open file, so a second open in this process is refused too;
        // /proc/locks names this process.
        assert!(error.to_string().contains(&format!("pid {}", std::process::id())), "{error}");
        drop(first);
        let again = lock_file(&path).unwrap();
        assert!(!again.created);
        drop(again);
        let precious = dir.path().join("precious");
        std::fs::write(&precious, "precious").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&precious, &link).unwrap();
        for (bad, what) in [(&link, "a link"), (&dir.path().to_path_buf(), "a folder")] {
            assert!(matches!(lock_file(bad), Err(LockError::NotAFile { what: w, .. }) if w == what), "{what}");
        }
        assert!(matches!(lock_file(Path::new("/dev/null")), Err(LockError::NotAFile { what: "a device", .. })));
        assert_eq!(std::fs::read_to_string(&precious).unwrap(), "precious");
    }
}
