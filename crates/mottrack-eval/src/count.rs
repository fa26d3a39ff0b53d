//! TrackEval's `Count` metric: numbers of boxes and ids after preprocessing.

use crate::sequence::Sequence;

/// Box and id counts of one sequence or several added together.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Dets: tracker boxes.
    pub tracker_dets: u64,
    /// GT_Dets: scored gt boxes.
    pub gt_dets: u64,
    /// IDs: tracker ids.
    pub tracker_ids: u64,
    /// GT_IDs: gt ids.
    pub gt_ids: u64,
}

impl Counts {
    pub(crate) fn of(sequence: &Sequence) -> Self {
        Self {
            tracker_dets: sequence.num_tracker_dets() as u64,
            gt_dets: sequence.num_gt_dets() as u64,
            tracker_ids: sequence.num_tracker_ids as u64,
            gt_ids: sequence.num_gt_ids as u64,
        }
    }
}

impl std::ops::Add for Counts {
    type Output = Self;

    fn add(self, o: Self) -> Self {
        Self {
            tracker_dets: self.tracker_dets + o.tracker_dets,
            gt_dets: self.gt_dets + o.gt_dets,
            tracker_ids: self.tracker_ids + o.tracker_ids,
            gt_ids: self.gt_ids + o.gt_ids,
        }
    }
}

impl std::iter::Sum for Counts {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |a, b| a + b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_add() {
        let s = Sequence::from_frames("s", &[(vec![0, 1], vec![0], vec![0.0, 0.0]), (vec![1], vec![], vec![])]);
        let c = Counts::of(&s);
        assert_eq!(c, Counts { tracker_dets: 1, gt_dets: 3, tracker_ids: 1, gt_ids: 2 });
        assert_eq!([c, c].into_iter().sum::<Counts>().gt_dets, 6);
    }
}
