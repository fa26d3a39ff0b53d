//! The results folder: where each job's result file goes, which files of a folder are a
//! run's results, and their removal (`--force`, a failed job's stale file).

use crate::error::RunError;
use crate::request::RunRequest;
use mottrack_data::mot::catalog::Sequence;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The name of each variant's config copy beside its result files.
pub(crate) const CONFIG_FILE: &str = "config.toml";

/// `<out>/<variant>/<SEQ>.txt`.
pub(crate) fn result_path(out_dir: &Path, variant: &str, sequence: &str) -> PathBuf {
    out_dir.join(variant).join(format!("{sequence}.txt"))
}

/// The names `<SEQ>.txt` a run may write: the run's sequences and every sequence folder of
/// their split folders. `--force` clears only these (and config.toml).
pub(crate) fn result_names(request: &RunRequest) -> BTreeSet<String> {
    result_names_of(&request.sequences)
}

/// [`result_names`] of a run on `sequences`.
pub(crate) fn result_names_of(sequences: &[Sequence]) -> BTreeSet<String> {
    let mut names: BTreeSet<String> = sequences.iter().map(|s| format!("{}.txt", s.name)).collect();
    let splits: BTreeSet<&Path> = sequences.iter().filter_map(|s| s.dir.parent()).collect();
    for split in splits {
        for (name, _) in mottrack_data::mot::catalog::subfolders(split) {
            if mottrack_data::mot::catalog::sequence_name(&name).is_ok_and(|valid| valid == name) {
                names.insert(format!("{name}.txt"));
            }
        }
    }
    names
}

/// The largest `config.toml` a run writes is far below this: a larger one is not a run's.
const CONFIG_MAX_BYTES: u64 = 1 << 20;

/// Whether `dir` holds result files (of `names`, or other files that look like results:
/// [`foreign_results`]) and a `config.toml` that differs from the config's text (`found`,
/// [`found_config`] of `dir`). A `config.toml` that
/// cannot be a run's (not a regular file, over [`CONFIG_MAX_BYTES`], not text) differs; it is
/// never opened as a FIFO nor read past that size.
pub(crate) fn holds_other_results(found: Option<FoundConfig>, dir: &Path, names: &BTreeSet<String>) -> bool {
    found.is_some_and(|found| !found.holds) && holds_results(dir, names)
}

/// A `config.toml` found in a results folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FoundConfig {
    /// It is a regular file (not a link, folder or device).
    pub(crate) is_file: bool,
    /// It holds exactly the config's text ([`holds_config`]).
    pub(crate) holds: bool,
}

/// `dir`'s `config.toml` compared with `text`, `None` when there is none.
pub(crate) fn found_config(dir: &Path, text: &str) -> Option<FoundConfig> {
    let metadata = std::fs::symlink_metadata(dir.join(CONFIG_FILE)).ok()?;
    Some(FoundConfig { is_file: metadata.file_type().is_file(), holds: holds_config(dir, text) })
}

/// Whether `dir` holds result files: of `names`, or others that look like results
/// ([`foreign_results`]).
fn holds_results(dir: &Path, names: &BTreeSet<String>) -> bool {
    result_files(dir, names).next().is_some() || !foreign_results(dir, names).is_empty()
}

/// Whether `dir`'s `config.toml` is a regular file holding exactly `text`, read through the
/// capped reader (a FIFO, a device or a file over [`CONFIG_MAX_BYTES`] does not).
pub(crate) fn holds_config(dir: &Path, text: &str) -> bool {
    mottrack_data::mot::text::read_small_string(&dir.join(CONFIG_FILE), CONFIG_MAX_BYTES, |e| e.to_string())
        .is_ok_and(|existing| existing == text)
}

/// The regular, visible `*.txt` files of `dir` other than those of `names` whose first line
/// reads as a MOTChallenge row (at least six comma-separated numbers): results of sequences
/// this run does not know (another split, a renamed sequence), which a new `config.toml`
/// would wrongly describe. A user's `notes.txt` is not one.
pub(crate) fn foreign_results(dir: &Path, names: &BTreeSet<String>) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut found: Vec<PathBuf> = entries
        .flatten()
        .filter(|entry| {
            let name = entry.file_name().to_string_lossy().into_owned();
            name.ends_with(".txt")
                && !name.starts_with('.')
                && !names.contains(&name)
                && entry.file_type().is_ok_and(|t| t.is_file())
                && looks_like_results(&entry.path())
        })
        .map(|entry| entry.path())
        .collect();
    found.sort();
    found
}

/// Whether the first line of `path` (read from its first 4 KiB) is at least six
/// comma-separated numbers.
fn looks_like_results(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0_u8; 4096];
    let Ok(mut file) = mottrack_data::io::entry::open_input(path) else { return false };
    let Ok(n) = file.read(&mut head) else { return false };
    let text = String::from_utf8_lossy(&head[..n]);
    let first = text.lines().next().unwrap_or("");
    let fields: Vec<&str> = first.split(',').map(str::trim).collect();
    fields.len() >= 6 && fields.iter().all(|f| f.parse::<f64>().is_ok())
}

/// The files of `names` in `dir` that are regular files (links are not followed).
fn result_files<'a>(dir: &'a Path, names: &'a BTreeSet<String>) -> impl Iterator<Item = PathBuf> + 'a {
    names
        .iter()
        .map(|name| dir.join(name))
        .filter(|path| std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()))
}

/// Removes the result files (of `names`, regular files only) and the `config.toml` of a
/// results folder (`--force`); every other file stays.
pub(crate) fn clear_results(dir: &Path, names: &BTreeSet<String>) -> Result<(), RunError> {
    let config = std::iter::once(dir.join(CONFIG_FILE))
        .filter(|path| std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()));
    let paths: Vec<PathBuf> = result_files(dir, names).chain(config).collect();
    for path in paths {
        std::fs::remove_file(&path).map_err(|reason| RunError::Remove { path: path.clone(), reason })?;
    }
    Ok(())
}

/// Removes `path`, a result file inside the results folder (the sequence and variant names
/// are plain folder names) of a variant folder that held a run's `config.toml` when the run
/// was planned (its `Folder::written_by_a_run`): a regular file only (a link is never
/// followed, a folder or special file of that name is left alone).
pub(crate) fn remove_stale_result(path: &Path) {
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()) {
        let _ = std::fs::remove_file(path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`holds_other_results`] of `dir`, or `None` if it has not answered within 10 s.
    fn holds_other_results_within(dir: &Path, names: &BTreeSet<String>) -> Option<bool> {
        let (send, receive) = std::sync::mpsc::channel();
        let (dir, names) = (dir.to_path_buf(), names.clone());
        std::thread::spawn(move || send.send(holds_other_results(found_config(&dir, "ours"), &dir, &names)));
        receive.recv_timeout(std::time::Duration::from_secs(10)).ok()
    }

    #[test]
    fn a_config_toml_that_is_a_fifo_a_device_or_too_large_is_another_runs_and_never_read() {
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path().join("v");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("S.txt"), "1,1,1,1,1,1\n").unwrap();
        let names: BTreeSet<String> = ["S.txt".to_string()].into();
        let config = dir.join(CONFIG_FILE);
        std::fs::write(&config, "ours").unwrap();
        assert_eq!(holds_other_results_within(&dir, &names), Some(false));
        std::fs::write(&config, "theirs").unwrap();
        assert_eq!(holds_other_results_within(&dir, &names), Some(true));
        std::fs::remove_file(&config).unwrap();
        assert_eq!(holds_other_results_within(&dir, &names), Some(false), "no config.toml");
        assert!(std::process::Command::new("mkfifo").arg(&config).status().unwrap().success());
        assert_eq!(holds_other_results_within(&dir, &names), Some(true), "a FIFO");
        std::fs::remove_file(&config).unwrap();
        std::os::unix::fs::symlink("/dev/zero", &config).unwrap();
        assert_eq!(holds_other_results_within(&dir, &names), Some(true), "a link to /dev/zero");
        std::fs::remove_file(&config).unwrap();
        // "ours" followed by 2 MiB of a sparse file's zeros: refused for its size.
        let big = std::fs::File::create(&config).unwrap();
        std::io::Write::write_all(&mut &big, b"ours").unwrap();
        big.set_len(2 << 20).unwrap();
        assert_eq!(holds_other_results_within(&dir, &names), Some(true), "over 1 MiB");
    }

    #[test]
    fn a_stale_result_is_removed_only_as_a_regular_file() {
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path().join("out/v");
        std::fs::create_dir_all(&dir).unwrap();
        let outside = temp.path().join("outside.txt");
        std::fs::write(&outside, "keep").unwrap();
        std::fs::write(dir.join("S.txt"), "stale").unwrap();
        std::os::unix::fs::symlink(&outside, dir.join("L.txt")).unwrap();
        std::fs::create_dir(dir.join("F.txt")).unwrap();
        remove_stale_result(&dir.join("L.txt"));
        remove_stale_result(&dir.join("F.txt"));
        assert!(outside.exists() && dir.join("L.txt").exists(), "a link is neither followed nor removed");
        assert!(dir.join("F.txt").is_dir(), "a folder of that name stays");
        remove_stale_result(&dir.join("S.txt"));
        assert!(!dir.join("S.txt").exists());
    }
}
