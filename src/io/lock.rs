//! The advisory lock of an output folder: `<dir>/.mottrack.lock`, locked (`flock`, through
//! [`std::fs::File::try_lock`]) for as long as a command writes the folder and holding the
//! writer's PID, so that a second command on the same folder fails at once with a message
//! naming the holder instead of mixing its files with the first one's. The lock goes with
//! the process (closed file, exit or kill); the lock file itself stays, hidden, and is
//! skipped by every listing.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file's name inside the locked folder.
pub const LOCK_FILE: &str = ".mottrack.lock";

/// The width of the holder record in the lock file.
const RECORD_BYTES: usize = 64;

/// A held folder lock; dropping it releases the lock.
#[derive(Debug)]
pub struct FolderLock {
    /// The locked file (the lock lives as long as it is open).
    file: File,
    /// Its path.
    pub path: PathBuf,
}

/// Why a folder could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the lock.
    #[error(
        "{} is in use by another mottrack command ({holder}; lock file {}): wait for it to finish, or choose another output folder",
        dir.display(),
        path.display()
    )]
    Held {
        /// The folder.
        dir: PathBuf,
        /// The lock file.
        path: PathBuf,
        /// Who holds it, from the lock file ("pid 1234, mottrack run").
        holder: String,
    },
    /// The folder or the lock file could not be created, opened or locked.
    #[error("cannot {action} {}: {reason}", path.display())]
    Io {
        /// What was being done.
        action: &'static str,
        /// The path.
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
    std::fs::create_dir_all(dir).map_err(io("create folder", dir))?;
    let path = dir.join(LOCK_FILE);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(io("open", &path))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) => {
            // The holder writes its record right after locking: give it a moment.
            let mut holder = String::new();
            for _ in 0..50 {
                let mut text = String::new();
                let _ = file.rewind();
                let _ = file.read_to_string(&mut text);
                holder = text.lines().next().map(str::trim).unwrap_or_default().chars().take(80).collect();
                if !holder.is_empty() {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(10));
            }
            if holder.is_empty() {
                holder = "holder unknown".to_string();
            }
            return Err(LockError::Held { dir: dir.to_path_buf(), path, holder });
        }
        Err(TryLockError::Error(reason)) => return Err(LockError::Io { action: "lock", path, reason }),
    }
    // One write of a fixed-width record over the previous one: a reader sees a whole record.
    let mut record = format!("pid {}, {command}", std::process::id());
    while record.len() < RECORD_BYTES - 1 {
        record.push(' ');
    }
    record.push('\n');
    file.rewind().map_err(io("write", &path))?;
    file.write_all(record.as_bytes()).map_err(io("write", &path))?;
    file.set_len(record.len() as u64).map_err(io("write", &path))?;
    Ok(FolderLock { file, path })
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        let _ = self.file.unlock();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_names_the_holder_until_the_first_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let first = lock_folder(&out, "mottrack run").unwrap();
        let error = lock_folder(&out, "mottrack run").unwrap_err().to_string();
        assert!(error.contains(&format!("pid {}, mottrack run", std::process::id())), "{error}");
        assert!(error.contains("is in use by another mottrack command"), "{error}");
        drop(first);
        lock_folder(&out, "mottrack run").unwrap();
    }
}
