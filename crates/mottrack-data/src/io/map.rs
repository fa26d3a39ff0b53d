//! Memory maps of input files, for a process that enabled them ([`enable`]).
//!
//! A checked `.npy` detection file is then read from a map of it, by the check and by
//! every stream after it, instead of being read twice into buffers. Touching a page of a
//! map beyond the end of a file truncated meanwhile raises `SIGBUS`; a process enables maps
//! only once it handles that signal, naming the file whose map holds the faulting address
//! ([`path_at`], which only loads atomics and so may be called from a signal handler).
//! Without [`enable`] (the default, e.g. for library users) nothing is mapped.
//!
//! A file is mapped only when it holds at most [`MAP_FILE_BYTES`], while the maps alive
//! hold at most [`MAP_BYTES`] in all and a [`SLOTS`] entry is free: the pages of a map
//! count in the process's resident memory until it is dropped, so larger files are read
//! through a window as without maps.

use mottrack_core::error::ShowPath as _;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicU64, AtomicUsize, Ordering};

/// The largest file mapped.
pub(crate) const MAP_FILE_BYTES: u64 = 16 << 20;
/// The most bytes mapped at once in the process.
pub(crate) const MAP_BYTES: u64 = 64 << 20;
/// The most files mapped at once.
pub(crate) const SLOTS: usize = 64;

static ENABLED: AtomicBool = AtomicBool::new(false);
static MAPPED_BYTES: AtomicU64 = AtomicU64::new(0);

/// Lets this process read input files through memory maps.
///
/// # Safety
///
/// A page of a map whose file was truncated meanwhile raises `SIGBUS` when touched: call
/// this only once a `SIGBUS` handler is installed that reports [`path_at`] the faulting
/// address and ends the process (or where no mapped file can shrink).
pub unsafe fn enable() {
    ENABLED.store(true, Ordering::Release);
}

/// Whether [`enable`] was called.
pub(crate) fn enabled() -> bool {
    ENABLED.load(Ordering::Acquire)
}

/// One registered map: its address range and the path shown in messages. `sequence` is
/// odd while the slot is written (a seqlock, so that a reader never sees half of an update).
struct Slot {
    sequence: AtomicUsize,
    start: AtomicUsize,
    length: AtomicUsize,
    path: AtomicPtr<u8>,
    path_length: AtomicUsize,
    used: AtomicBool,
}

#[allow(clippy::declare_interior_mutable_const)]
const EMPTY: Slot = Slot {
    sequence: AtomicUsize::new(0),
    start: AtomicUsize::new(0),
    length: AtomicUsize::new(0),
    path: AtomicPtr::new(std::ptr::null_mut()),
    path_length: AtomicUsize::new(0),
    used: AtomicBool::new(false),
};

static REGISTRY: [Slot; SLOTS] = [EMPTY; SLOTS];

/// The shown path of the live map holding `address`, if any. Async-signal-safe: atomic loads
/// only, no allocation, no lock.
pub fn path_at(address: usize) -> Option<&'static [u8]> {
    for slot in &REGISTRY {
        let before = slot.sequence.load(Ordering::Acquire);
        if before % 2 == 1 {
            continue;
        }
        let (start, length) = (slot.start.load(Ordering::Acquire), slot.length.load(Ordering::Acquire));
        let (path, path_length) = (slot.path.load(Ordering::Acquire), slot.path_length.load(Ordering::Acquire));
        if slot.sequence.load(Ordering::Acquire) != before || path.is_null() {
            continue;
        }
        if address >= start && address - start < length {
            // SAFETY: a registered path stays allocated until its map is dropped, and a map
            // holding the faulting address is in use, so not being dropped.
            return Some(unsafe { std::slice::from_raw_parts(path, path_length) });
        }
    }
    None
}

/// Writes `fields` into `slot` under its seqlock.
fn publish(slot: &Slot, start: usize, length: usize, path: *mut u8, path_length: usize) {
    slot.sequence.fetch_add(1, Ordering::AcqRel);
    slot.length.store(length, Ordering::Release);
    slot.start.store(start, Ordering::Release);
    slot.path.store(path, Ordering::Release);
    slot.path_length.store(path_length, Ordering::Release);
    slot.sequence.fetch_add(1, Ordering::AcqRel);
}

/// A read-only map of a whole input file, registered for [`path_at`] while it lives.
#[derive(Debug)]
pub(crate) struct Map {
    map: memmap2::Mmap,
    /// The mapped file, for its stamp.
    file: std::fs::File,
    slot: usize,
    /// The shown path, pointed to by the slot.
    _path: Box<[u8]>,
}

impl Map {
    /// A map of `file` (`length` bytes, opened from `path`), or `None` when the file is empty
    /// or too large, the budget or the slots are used up, or the map fails (the caller then
    /// reads the file). The caller maps only when [`enabled`].
    pub(crate) fn of(file: &std::fs::File, path: &Path, length: u64) -> Option<Map> {
        if length == 0 || length > MAP_FILE_BYTES {
            return None;
        }
        let admitted = MAPPED_BYTES.fetch_update(Ordering::AcqRel, Ordering::Acquire, |used| {
            used.checked_add(length).filter(|&total| total <= MAP_BYTES)
        });
        if admitted.is_err() {
            return None;
        }
        let release = || MAPPED_BYTES.fetch_sub(length, Ordering::AcqRel);
        let Some(slot) = REGISTRY.iter().position(|s| !s.used.swap(true, Ordering::AcqRel)) else {
            release();
            return None;
        };
        let mapped = file.try_clone().ok().and_then(|file| {
            // SAFETY: the map is read as plain bytes that may change under it (every value
            // read is validated again, and a changed stamp refuses the result); a truncation
            // meanwhile raises SIGBUS, which the process that enabled maps handles.
            let map = unsafe { memmap2::MmapOptions::new().len(length as usize).map(&file) }.ok()?;
            Some((map, file))
        });
        let Some((map, file)) = mapped else {
            REGISTRY[slot].used.store(false, Ordering::Release);
            release();
            return None;
        };
        let mut shown: Box<[u8]> = path.shown().into_bytes().into_boxed_slice();
        publish(&REGISTRY[slot], map.as_ptr() as usize, map.len(), shown.as_mut_ptr(), shown.len());
        Some(Map { map, file, slot, _path: shown })
    }

    /// The mapped bytes.
    pub(crate) fn bytes(&self) -> &[u8] {
        &self.map
    }

    /// The mapped file.
    pub(crate) fn file(&self) -> &std::fs::File {
        &self.file
    }
}

impl Drop for Map {
    fn drop(&mut self) {
        let slot = &REGISTRY[self.slot];
        publish(slot, 0, 0, std::ptr::null_mut(), 0);
        slot.used.store(false, Ordering::Release);
        MAPPED_BYTES.fetch_sub(self.map.len() as u64, Ordering::AcqRel);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_names_its_file_at_its_addresses_while_it_lives() {
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("S.npy");
        std::fs::write(&path, vec![7_u8; 10_000]).unwrap();
        let file = std::fs::File::open(&path).unwrap();
        assert!(Map::of(&file, &path, 0).is_none() && Map::of(&file, &path, MAP_FILE_BYTES + 1).is_none());
        let map = Map::of(&file, &path, 10_000).unwrap();
        assert_eq!(map.bytes(), &[7_u8; 10_000][..]);
        let start = map.bytes().as_ptr() as usize;
        let shown = path.shown().into_bytes();
        assert_eq!(path_at(start), Some(&shown[..]));
        assert_eq!(path_at(start + 9_999), Some(&shown[..]));
        assert_eq!(path_at(start + 10_000 + 8192), None);
        assert_eq!(path_at(start.wrapping_sub(1)), None);
        drop(map);
        assert_eq!(path_at(start), None, "dropped");
        // The slots and the byte budget bound what is mapped (other tests may hold maps
        // meanwhile), and come back when maps drop.
        let maps: Vec<Map> = std::iter::from_fn(|| Map::of(&file, &path, 10_000)).take(SLOTS + 1).collect();
        assert!(maps.len() <= SLOTS && !maps.is_empty(), "{}", maps.len());
        drop(maps);
        let big = temp.path().join("B.npy");
        std::fs::write(&big, vec![0_u8; MAP_FILE_BYTES as usize]).unwrap();
        let big_file = std::fs::File::open(&big).unwrap();
        let maps: Vec<Map> = std::iter::from_fn(|| Map::of(&big_file, &big, MAP_FILE_BYTES)).take(SLOTS).collect();
        assert!(maps.len() as u64 <= MAP_BYTES / MAP_FILE_BYTES && !maps.is_empty(), "{}", maps.len());
        drop(maps);
        assert!(Map::of(&file, &path, 10_000).is_some());
    }
}
