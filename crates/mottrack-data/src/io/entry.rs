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
    /// Not a regular file: "a folder", "a FIFO", "a socket", "a device" ([`what_is`]).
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
            Ok(m) => Entry::NotFile(what_is(&m.file_type())),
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
            Entry::NotFile(what) => Some(NotAFile { what }.to_string()),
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

/// An input file that is not a regular file (a FIFO, a device, a folder): the error
/// [`open_input`] returns inside an [`std::io::Error`], worded `is a FIFO, not a file` as
/// [`Entry::problem`] words it; readers of this crate tell it apart with [`NotAFile::of`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("is {what}, not a file")]
pub(crate) struct NotAFile {
    /// What it is ([`what_is`]).
    pub(crate) what: &'static str,
}

impl NotAFile {
    /// The [`NotAFile`] inside `error`, if it is one.
    pub(crate) fn of(error: &std::io::Error) -> Option<&NotAFile> {
        error.get_ref()?.downcast_ref()
    }
}

/// Opens the input file `path` (a link followed) for reading without ever blocking on what is
/// not a file. A path that is not a regular file is refused (`is a FIFO, not a file`) by its stat,
/// unopened (opening a tape, tty or FIFO has side effects); a regular one is opened with
/// `O_NONBLOCK | O_NOCTTY` and checked again on the open file itself (so a path swapped for
/// a FIFO after the stat cannot slip in), then made blocking again for reading. When the
/// open fails (`ENXIO` for a socket, `EACCES`), what the path is is reported if it is not a
/// file. Every reader of an input file opens it with this.
pub fn open_input(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    let not_a_file = |file_type: &std::fs::FileType| std::io::Error::other(NotAFile { what: what_is(file_type) });
    let stat_refusal = || std::fs::metadata(path).ok().filter(|m| !m.is_file()).map(|m| not_a_file(&m.file_type()));
    if let Some(refusal) = stat_refusal() {
        return Err(refusal);
    }
    let flags = libc::O_NONBLOCK | libc::O_NOCTTY;
    let file = match std::fs::OpenOptions::new().read(true).custom_flags(flags).open(path) {
        Ok(file) => file,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(e),
        Err(e) => return Err(stat_refusal().unwrap_or(e)),
    };
    let file_type = file.metadata()?.file_type();
    if !file_type.is_file() {
        return Err(not_a_file(&file_type));
    }
    let flags = rustix::fs::fcntl_getfl(&file)?;
    rustix::fs::fcntl_setfl(&file, flags - rustix::fs::OFlags::NONBLOCK)?;
    Ok(file)
}

/// What a path that is not a regular file is, for messages: `a folder`, `a FIFO`, `a device`,
/// `a socket`, `a link` (not followed) or `a special file`.
pub fn what_is(file_type: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if file_type.is_symlink() {
        "a link"
    } else if file_type.is_file() {
        "a regular file"
    } else if file_type.is_dir() {
        "a folder"
    } else if file_type.is_fifo() {
        "a FIFO"
    } else if file_type.is_char_device() || file_type.is_block_device() {
        "a device"
    } else if file_type.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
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
    fn fifos_devices_and_folders_are_not_input_files_and_opening_one_never_blocks() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("f");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        std::os::unix::fs::symlink(&fifo, dir.path().join("link")).unwrap();
        std::fs::write(dir.path().join("file"), "x").unwrap();
        let problem = |path: &Path| open_input(path).err().map(|e| (NotAFile::of(&e).cloned(), e.to_string()));
        let fifo_problem = Some((Some(NotAFile { what: "a FIFO" }), "is a FIFO, not a file".to_string()));
        assert_eq!(problem(&fifo), fifo_problem);
        assert_eq!(problem(&dir.path().join("link")), fifo_problem);
        assert_eq!(problem(dir.path()).unwrap().1, "is a folder, not a file");
        assert_eq!(problem(Path::new("/dev/null")).unwrap().1, "is a device, not a file");
        // A socket cannot be opened at all (ENXIO): it is still named for what it is.
        let socket = dir.path().join("s");
        let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
        assert_eq!(problem(&socket), Some((Some(NotAFile { what: "a socket" }), "is a socket, not a file".into())));
        let missing = open_input(&dir.path().join("missing")).unwrap_err();
        assert!(missing.kind() == std::io::ErrorKind::NotFound && NotAFile::of(&missing).is_none());
        // A regular file is read as usual, blocking again (the flag is cleared).
        let file = open_input(&dir.path().join("file")).unwrap();
        assert!(!rustix::fs::fcntl_getfl(&file).unwrap().contains(rustix::fs::OFlags::NONBLOCK));
        assert_eq!(std::io::read_to_string(file).unwrap(), "x");
    }

    #[test]
    fn a_path_swapped_between_a_file_and_a_fifo_is_read_whole_or_refused_and_never_opened_as_a_fifo() {
        let dir = tempfile::tempdir().unwrap();
        let (path, file, fifo) = (dir.path().join("input"), dir.path().join("file"), dir.path().join("fifo"));
        let swap = dir.path().join("swap");
        std::fs::write(&file, "x\n").unwrap();
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        std::fs::hard_link(&file, &path).unwrap();
        let done = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|scope| {
            scope.spawn(|| {
                use std::os::unix::fs::OpenOptionsExt;
                while !done.load(std::sync::atomic::Ordering::Relaxed) {
                    for source in [&fifo, &file] {
                        std::fs::hard_link(source, &swap).unwrap();
                        std::fs::rename(&swap, &path).unwrap();
                    }
                    // A reader blocked in opening the FIFO is let go (it would read nothing).
                    let writer = std::fs::OpenOptions::new().write(true).custom_flags(libc::O_NONBLOCK).open(&fifo);
                    drop(writer);
                }
            });
            let mut buffer = Vec::new();
            let fault =
                (0..20_000).find_map(|_| match crate::mot::text::read_into(&path, &mut buffer, |e| e.to_string()) {
                    Ok(()) => (buffer != b"x\n").then(|| format!("a FIFO was read as the input: {buffer:?}")),
                    Err(error) => Some(error.to_string()).filter(|m| !m.ends_with("is a FIFO, not a file")),
                });
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            assert_eq!(fault, None);
        });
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
