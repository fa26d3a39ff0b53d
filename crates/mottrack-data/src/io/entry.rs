//! What an entry of a results folder is, for the readers that list one (`eval`, `submit`):
//! a regular file, or something that only looks like one by its name (a folder, FIFO or
//! device named `SEQ.txt`, a dangling link, a link to a file outside the folder). Each
//! non-file is reported as what it is, never as "missing" and never followed out of the
//! folder.

use mottrack_core::error::ShowPath as _;
use std::path::{Path, PathBuf};

/// What a path in a results folder is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Entry {
    /// Nothing of that name.
    Missing,
    /// A regular file, or a link to one inside the folder.
    File,
    /// Not a regular file: "a folder", "a FIFO", "a socket", "a device".
    NotFile(&'static str),
    /// A link whose target does not exist.
    DanglingLink(PathBuf),
    /// A link to a file outside the folder.
    LinkOutside {
        /// Where the link leads (resolved).
        target: PathBuf,
        /// The folder it leaves, as given.
        folder: PathBuf,
    },
}

impl Entry {
    /// What `path`, an entry of `folder`, is.
    pub fn of(path: &Path, folder: &Path) -> Entry {
        let Ok(own) = std::fs::symlink_metadata(path) else { return Entry::Missing };
        if own.file_type().is_symlink() {
            let target = std::fs::read_link(path).unwrap_or_default();
            let Ok(resolved) = path.canonicalize() else { return Entry::DanglingLink(target) };
            let inside = folder.canonicalize().is_ok_and(|f| resolved.starts_with(f));
            if !inside {
                return Entry::LinkOutside { target: resolved, folder: folder.to_path_buf() };
            }
        }
        match std::fs::metadata(path) {
            Ok(m) if m.is_file() => Entry::File,
            Ok(m) => Entry::NotFile(kind(&m.file_type())),
            Err(_) => Entry::DanglingLink(std::fs::read_link(path).unwrap_or_default()),
        }
    }

    /// Whether there is something of that name (a file or not).
    pub fn exists(&self) -> bool {
        *self != Entry::Missing
    }

    /// Why the entry cannot be read as a file, in words that follow its path
    /// (`results/S.txt: is a folder, not a file`); `None` for a file or a missing entry.
    pub fn problem(&self) -> Option<String> {
        match self {
            Entry::Missing | Entry::File => None,
            Entry::NotFile(what) => Some(format!("is {what}, not a file")), // as in [`not_a_file`]
            Entry::DanglingLink(target) => {
                Some(format!("is a dangling link (to {}, which does not exist)", target.shown()))
            }
            Entry::LinkOutside { target, folder } => Some(format!(
                "is a link to {}, outside the tracker folder {}: links out of it are refused (copy the file in instead)",
                target.shown(),
                folder.shown()
            )),
        }
    }
}

/// Why `path` (a link followed) cannot be read as an input file, found before it is opened
/// (opening a FIFO waits for a writer, a device may never end): `is a FIFO, not a file`, as
/// [`Entry::problem`] words it. `None` for a regular file or nothing there (opening then says
/// what is wrong). Every reader of an input file asks this first.
pub fn not_a_file(path: &Path) -> Option<String> {
    let metadata = std::fs::metadata(path).ok()?;
    (!metadata.is_file()).then(|| format!("is {}, not a file", kind(&metadata.file_type())))
}

fn kind(file_type: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_socket() {
            return "a socket";
        }
        if file_type.is_block_device() || file_type.is_char_device() {
            return "a device";
        }
    }
    if file_type.is_dir() { "a folder" } else { "not a regular file" }
}

/// Whether `name` is hidden (starts with `.`), as the temporary files of
/// [`crate::io::atomic::write_atomic`] are: listings skip them.
pub fn is_hidden(name: &str) -> bool {
    name.starts_with('.')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_of_entry_is_told_apart() {
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("results");
        std::fs::create_dir_all(folder.join("D.txt")).unwrap();
        std::fs::write(folder.join("F.txt"), "").unwrap();
        std::fs::write(dir.path().join("outside.txt"), "secret").unwrap();
        std::os::unix::fs::symlink(dir.path().join("outside.txt"), folder.join("L.txt")).unwrap();
        std::os::unix::fs::symlink("F.txt", folder.join("I.txt")).unwrap();
        std::os::unix::fs::symlink("nowhere.txt", folder.join("N.txt")).unwrap();
        let of = |name: &str| Entry::of(&folder.join(name), &folder);
        assert_eq!(of("F.txt"), Entry::File);
        assert_eq!(of("I.txt"), Entry::File, "a link inside the folder is followed");
        assert_eq!(of("M.txt"), Entry::Missing);
        assert_eq!(of("D.txt").problem().unwrap(), "is a folder, not a file");
        assert!(matches!(of("L.txt"), Entry::LinkOutside { .. }));
        assert!(of("N.txt").problem().unwrap().starts_with("is a dangling link (to nowhere.txt"));
    }

    #[test]
    fn fifos_devices_and_folders_are_not_input_files() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("f");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        std::os::unix::fs::symlink(&fifo, dir.path().join("link")).unwrap();
        std::fs::write(dir.path().join("file"), "x").unwrap();
        assert_eq!(not_a_file(&fifo).as_deref(), Some("is a FIFO, not a file"));
        assert_eq!(not_a_file(&dir.path().join("link")).as_deref(), Some("is a FIFO, not a file"));
        assert_eq!(not_a_file(dir.path()).as_deref(), Some("is a folder, not a file"));
        assert_eq!(not_a_file(Path::new("/dev/null")).as_deref(), Some("is a device, not a file"));
        assert_eq!(not_a_file(&dir.path().join("file")), None);
        assert_eq!(not_a_file(&dir.path().join("missing")), None);
    }

    #[test]
    fn a_link_out_names_the_folder_it_leaves() {
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("tracker");
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::write(dir.path().join("outside.txt"), "").unwrap();
        std::os::unix::fs::symlink(dir.path().join("outside.txt"), folder.join("L.txt")).unwrap();
        let problem = Entry::of(&folder.join("L.txt"), &folder).problem().unwrap();
        assert!(problem.contains(&format!("outside the tracker folder {}", folder.display())), "{problem}");
    }
}
