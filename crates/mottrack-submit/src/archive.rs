//! Deterministic zip bytes: entries sorted by name, deflated at a fixed level, with a fixed
//! timestamp (1980-01-01 00:00), fixed Unix permissions (0644) and no extra fields, so the
//! same files always give the same bytes.

use std::io::{Cursor, Write};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, System, ZipWriter};

/// The deflate level of every entry.
const DEFLATE_LEVEL: i64 = 6;
/// The permissions of every entry (`rw-r--r--`).
const ENTRY_PERMISSIONS: u32 = 0o644;

/// Why the zip could not be made (in memory: only the zip library can fail).
#[derive(Debug, thiserror::Error)]
#[error("cannot {action} the zip: {reason}")]
pub struct ArchiveError {
    /// What was being done ("add MOT16-01.txt to").
    pub action: String,
    /// The zip library's reason.
    pub reason: ArchiveReason,
}

/// What the zip library said.
#[derive(Debug, thiserror::Error)]
pub enum ArchiveReason {
    #[error(transparent)]
    Zip(#[from] zip::result::ZipError),
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

fn failed<E: Into<ArchiveReason>>(action: impl Into<String>) -> impl FnOnce(E) -> ArchiveError {
    let action = action.into();
    move |e| ArchiveError { action, reason: e.into() }
}

/// Builds a zip holding `entries` (name, contents), in name order whatever the input order.
pub fn zip_bytes(entries: &[(String, Vec<u8>)]) -> Result<Vec<u8>, ArchiveError> {
    let mut sorted: Vec<&(String, Vec<u8>)> = entries.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(DEFLATE_LEVEL))
        .last_modified_time(DateTime::DEFAULT)
        .unix_permissions(ENTRY_PERMISSIONS)
        .system(System::Unix);
    let mut writer = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, contents) in sorted {
        writer.start_file(name.as_str(), options).map_err(failed(format!("add {name} to")))?;
        writer.write_all(contents).map_err(failed(format!("write {name} into")))?;
    }
    let cursor = writer.finish().map_err(failed("finish"))?;
    Ok(cursor.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    #[test]
    fn same_entries_in_any_order_give_the_same_bytes() {
        let a = ("b.txt".to_string(), b"1,1,0,0,1,1\n".to_vec());
        let b = ("a.txt".to_string(), Vec::new());
        let first = zip_bytes(&[a.clone(), b.clone()]).unwrap();
        let second = zip_bytes(&[b, a]).unwrap();
        assert_eq!(first, second);
        let mut archive = zip::ZipArchive::new(Cursor::new(first)).unwrap();
        assert_eq!(archive.file_names().collect::<Vec<_>>().len(), 2);
        let mut entry = archive.by_index(0).unwrap();
        assert_eq!(entry.name().unwrap(), "a.txt");
        assert_eq!(entry.last_modified(), Some(DateTime::DEFAULT));
        assert_eq!(entry.unix_mode(), Some(0o100644));
        let mut text = String::new();
        entry.read_to_string(&mut text).unwrap();
        assert_eq!(text, "");
    }
}
