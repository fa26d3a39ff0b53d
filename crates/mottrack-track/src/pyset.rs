//! The iteration order of CPython's `set` for small non-negative integers.
//!
//! Deep SORT computes the tracks left over by the cascade as
//! `list(set(confirmed) - set(matched))`. That order becomes the row order of the overlap
//! stage's cost matrix, and through tie-breaking among gated entries it decides the order
//! of unmatched detections and so of new track ids. To reproduce the reference row for row
//! this module replays CPython's (3.7+) open-addressing table for integer keys (hash =
//! value): 8 initial slots, 9 linear probes then perturbed probing, growth when
//! `fill * 5 >= mask * 3`, and the two code paths of `set_difference`.

const MIN_SIZE: usize = 8;
const LINEAR_PROBES: usize = 9;
const PERTURB_SHIFT: u32 = 5;

/// A CPython set of small non-negative integers (no deletions needed here).
#[derive(Debug, Clone)]
struct PySet {
    table: Vec<Option<usize>>,
    used: usize,
}

impl PySet {
    fn new() -> Self {
        Self { table: vec![None; MIN_SIZE], used: 0 }
    }

    fn mask(&self) -> usize {
        self.table.len() - 1
    }

    /// `set(iterable)`: incremental adds in iteration order.
    fn from_iter(keys: impl IntoIterator<Item = usize>) -> Self {
        let mut set = Self::new();
        for key in keys {
            set.add(key);
        }
        set
    }

    /// `set_lookkey`: follows the key's probe sequence (the one `add` and `insert_clean`
    /// placed it by) to the key or the first empty slot; without deletions every slot before
    /// the key on that path stays occupied, so an empty slot means absent.
    fn contains(&self, key: usize) -> bool {
        let mask = self.mask();
        let mut i = key & mask;
        let mut perturb = key;
        loop {
            let probes = if i + LINEAR_PROBES <= mask { LINEAR_PROBES } else { 0 };
            for j in 0..=probes {
                match self.table[i + j] {
                    None => return false,
                    Some(existing) if existing == key => return true,
                    Some(_) => {}
                }
            }
            perturb >>= PERTURB_SHIFT;
            i = (i * 5 + 1 + perturb) & mask;
        }
    }

    /// `set_add_entry`: probe for the key or the first empty slot; grow when 3/5 full.
    fn add(&mut self, key: usize) {
        let mask = self.mask();
        let mut i = key & mask;
        let mut perturb = key;
        loop {
            let probes = if i + LINEAR_PROBES <= mask { LINEAR_PROBES } else { 0 };
            for j in 0..=probes {
                match self.table[i + j] {
                    None => {
                        self.table[i + j] = Some(key);
                        self.used += 1;
                        // No deletions, so fill == used.
                        if self.used * 5 >= mask * 3 {
                            let minimum = if self.used > 50000 { self.used * 2 } else { self.used * 4 };
                            self.resize(minimum);
                        }
                        return;
                    }
                    Some(existing) if existing == key => return,
                    Some(_) => {}
                }
            }
            perturb >>= PERTURB_SHIFT;
            i = (i * 5 + 1 + perturb) & mask;
        }
    }

    /// `set_table_resize`: the smallest power of two above `minimum_used`, keys re-inserted
    /// in old slot order.
    fn resize(&mut self, minimum_used: usize) {
        let mut size = MIN_SIZE;
        while size <= minimum_used {
            size <<= 1;
        }
        let old = std::mem::replace(&mut self.table, vec![None; size]);
        for key in old.into_iter().flatten() {
            self.insert_clean(key);
        }
    }

    /// `set_insert_clean`: insertion into a table known to have no such key and no dummies.
    fn insert_clean(&mut self, key: usize) {
        let mask = self.mask();
        let mut i = key & mask;
        let mut perturb = key;
        loop {
            if self.table[i].is_none() {
                self.table[i] = Some(key);
                return;
            }
            if i + LINEAR_PROBES <= mask {
                for j in 1..=LINEAR_PROBES {
                    if self.table[i + j].is_none() {
                        self.table[i + j] = Some(key);
                        return;
                    }
                }
            }
            perturb >>= PERTURB_SHIFT;
            i = (i * 5 + 1 + perturb) & mask;
        }
    }

    /// `set_copy` (`set_merge` into an empty set).
    fn copy(&self) -> Self {
        let mut result = Self::new();
        if self.used * 5 >= result.mask() * 3 {
            result.resize(self.used * 2);
        }
        if result.table.len() == self.table.len() {
            result.table.clone_from(&self.table);
        } else {
            for key in self.keys() {
                result.insert_clean(key);
            }
        }
        result.used = self.used;
        result
    }

    /// Keys in slot order (iteration order).
    fn keys(&self) -> impl Iterator<Item = usize> + '_ {
        self.table.iter().flatten().copied()
    }
}

/// `list(set(a) - set(b))` with `a` and `b` built from the given sequences, in CPython's
/// iteration order.
pub fn set_difference_order(a: &[usize], b: &[usize]) -> Vec<usize> {
    let left = PySet::from_iter(a.iter().copied());
    let right = PySet::from_iter(b.iter().copied());
    if (left.used >> 2) > right.used {
        // set_copy_and_difference: copy, then discard (discarding leaves the order).
        left.copy().keys().filter(|&k| !right.contains(k)).collect()
    } else {
        let mut result = PySet::new();
        for key in left.keys() {
            if !right.contains(key) {
                result.add(key);
            }
        }
        result.keys().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_sets_iterate_in_ascending_order() {
        assert_eq!(set_difference_order(&[0, 1, 2, 3], &[1]), vec![0, 2, 3]);
    }

    #[test]
    fn matches_cpython_3_11_on_generated_cases() {
        // Each line: a (space separated) | b | list(set(a) - set(b)), from
        // scripts/pyset_cases.py run with CPython 3.11.
        let cases = include_str!("../../../tests/data/pyset_cases.txt");
        let mut count = 0;
        for line in cases.lines().filter(|l| !l.starts_with('#') && !l.is_empty()) {
            let parts: Vec<Vec<usize>> =
                line.split('|').map(|p| p.split_whitespace().map(|v| v.parse().expect("a number")).collect()).collect();
            assert_eq!(set_difference_order(&parts[0], &parts[1]), parts[2], "case {line}");
            count += 1;
        }
        assert!(count >= 500, "only {count} cases");
    }

    #[test]
    fn lookup_agrees_with_a_scan_of_the_table() {
        for n in [0, 1, 5, 7, 40, 300, 2000] {
            let keys: Vec<usize> = (0..n).map(|k| (k * 7919 + 13) % 5003).collect();
            let set = PySet::from_iter(keys.iter().copied());
            for probe in 0..5100 {
                assert_eq!(set.contains(probe), set.table.contains(&Some(probe)), "{n} {probe}");
            }
            let copy = set.copy();
            assert!(keys.iter().all(|&k| copy.contains(k)));
        }
    }
}
