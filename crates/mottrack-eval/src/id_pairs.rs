//! The (gt id, tracker id) pairs that co-occur with a non-zero IoU in some frame, numbered
//! in order of first occurrence: the id x id accumulators of HOTA and Identity are indexed
//! by these slots, so their memory grows with the pairs that occur, not with G x T.

/// No slot (an empty hash-table cell).
const EMPTY: u32 = u32::MAX;

/// A hash map from an id pair to its slot (open addressing, linear probing; a cell holds
/// only the slot, 4 bytes, and the pair is looked up by it).
#[derive(Debug, Clone, Default)]
pub struct PairIndex {
    /// Slots, or `EMPTY` for a free cell. Length a power of two, at least twice the pairs.
    cells: Vec<u32>,
    /// The pairs by slot.
    pairs: Vec<(u32, u32)>,
    /// Per gt id, the last pairs looked up `(tracker id, slot)`: a gt box overlaps mostly
    /// the same tracker ids from one frame to the next, so most lookups end here.
    recent: Vec<[(u32, u32); RECENT]>,
}

/// Pairs remembered per gt id.
const RECENT: usize = 4;

impl PairIndex {
    /// Forgets every pair, keeping the allocations.
    pub fn clear(&mut self) {
        self.pairs.clear();
        self.cells.fill(EMPTY);
        self.recent.fill([(EMPTY, EMPTY); RECENT]);
    }

    /// The pairs, by slot.
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// The slot of `(gt, tracker)`, numbering it next if it is new.
    #[inline]
    pub fn slot(&mut self, gt: u32, tracker: u32) -> u32 {
        if gt as usize >= self.recent.len() {
            self.recent.resize(gt as usize + 1, [(EMPTY, EMPTY); RECENT]);
        }
        let recent = &mut self.recent[gt as usize];
        if let Some(&(_, slot)) = recent.iter().find(|e| e.0 == tracker) {
            return slot;
        }
        let slot = self.lookup(gt, tracker);
        let recent = &mut self.recent[gt as usize];
        recent.copy_within(0..RECENT - 1, 1);
        recent[0] = (tracker, slot);
        slot
    }

    /// [`PairIndex::slot`] through the hash table.
    fn lookup(&mut self, gt: u32, tracker: u32) -> u32 {
        if (self.pairs.len() + 1) * 2 > self.cells.len() {
            self.grow();
        }
        let mask = self.cells.len() - 1;
        let mut at = hash(gt, tracker) & mask;
        loop {
            let slot = self.cells[at];
            if slot == EMPTY {
                let slot = self.pairs.len() as u32;
                self.cells[at] = slot;
                self.pairs.push((gt, tracker));
                return slot;
            }
            if self.pairs[slot as usize] == (gt, tracker) {
                return slot;
            }
            at = (at + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let size = (self.cells.len() * 2).max(1024);
        self.cells.clear();
        self.cells.resize(size, EMPTY);
        let mask = size - 1;
        for (slot, &(gt, tracker)) in self.pairs.iter().enumerate() {
            let mut at = hash(gt, tracker) & mask;
            while self.cells[at] != EMPTY {
                at = (at + 1) & mask;
            }
            self.cells[at] = slot as u32;
        }
    }
}

#[inline]
fn hash(gt: u32, tracker: u32) -> usize {
    let key = ((gt as u64) << 32) | tracker as u64;
    (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 20) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_numbered_in_first_occurrence_order_and_survive_growth() {
        let mut index = PairIndex::default();
        assert_eq!(index.slot(7, 3), 0);
        assert_eq!(index.slot(3, 7), 1);
        assert_eq!(index.slot(7, 3), 0);
        for k in 0..5000 {
            assert_eq!(index.slot(k, k + 1), k + 2);
        }
        assert_eq!(index.slot(3, 7), 1);
        assert_eq!(index.pairs()[2], (0, 1));
        assert_eq!(index.pairs().len(), 5002);
        index.clear();
        assert_eq!(index.slot(3, 7), 0);
    }
}
