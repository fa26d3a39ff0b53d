//! OC-SORT's `KalmanFilterNew` (noahcao/OC_SORT, trackers/ocsort_tracker/kalmanfilter.py):
//! the SORT filter of [`super::xysr`] plus observation-centric re-update (ORU). At the first
//! frame without an observation the filter state is saved ("freeze"); when an observation
//! arrives again the saved state is restored ("unfreeze") and re-updated along a virtual
//! linear path from the last observation to the new one, then updated with the new one.

use super::xysr::{Measurement, XysrFilter, measurement};
use crate::corners::{Corners, speed_direction};

/// A detection as OC-SORT keeps it: `[x1, y1, x2, y2, score]`.
pub type ScoredBox = [f64; 5];

/// OC-SORT's "no observation" placeholder.
pub const PLACEHOLDER: ScoredBox = [-1.0; 5];

/// numpy's `sum()` of a 5-vector (a plain left-to-right loop below 8 elements).
pub fn sum5(b: &ScoredBox) -> f64 {
    let mut s = 0.0;
    for v in b {
        s += v;
    }
    s
}

/// The corners of a scored box.
pub fn corners(b: &ScoredBox) -> Corners {
    [b[0], b[1], b[2], b[3]]
}

/// The observation record of an OC-SORT track (`KalmanBoxTracker` of ocsort.py): what
/// VDC, OCR and the output read. The newest observation is the last observation: the
/// reference keeps one array for both (`last_observation = observations[age] = bbox`),
/// which matters when the camera-motion correction moves them.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationRecord {
    /// Velocity from the observation `delta_t` ages back.
    pub delta_t: u64,
    /// Predictions so far (the reference's `age`, from 0).
    pub age: u64,
    /// `(age, observation)`, ascending by age.
    pub observations: Vec<(u64, ScoredBox)>,
    /// The normalised direction of the last motion between observations, once known.
    pub velocity: Option<[f64; 2]>,
}

impl ObservationRecord {
    /// An empty record (a new track's detection is not recorded, as in the reference).
    pub fn new(delta_t: u64) -> Self {
        Self { delta_t, age: 0, observations: Vec::new(), velocity: None }
    }

    /// The last matched detection, or [`PLACEHOLDER`].
    pub fn last_observation(&self) -> ScoredBox {
        self.observations.last().map_or(PLACEHOLDER, |&(_, b)| b)
    }

    /// `k_previous_obs(observations, age, delta_t)`: the observation `delta_t` ages back,
    /// else the nearest younger one within `delta_t`, else the newest, else the placeholder.
    pub fn previous_observation(&self) -> ScoredBox {
        self.within_delta_t().unwrap_or_else(|| self.last_observation())
    }

    fn within_delta_t(&self) -> Option<ScoredBox> {
        // Ages below 0 do not exist: start where `age - (delta_t - i)` is at least 0, so the
        // cost does not grow with delta_t (the skipped ages were never found).
        (self.delta_t.saturating_sub(self.age)..self.delta_t)
            .find_map(|i| self.observation_at(self.age.wrapping_sub(self.delta_t - i)))
    }

    fn observation_at(&self, age: u64) -> Option<ScoredBox> {
        self.observations.binary_search_by_key(&age, |&(a, _)| a).ok().map(|i| self.observations[i].1)
    }

    /// Records a matched detection: the velocity direction from the observation `delta_t`
    /// ages back (else the last one), then the observation itself.
    pub fn record(&mut self, det: &ScoredBox) {
        let last = self.last_observation();
        if sum5(&last) >= 0.0 {
            let previous = self.within_delta_t().unwrap_or(last);
            self.velocity = Some(speed_direction(&corners(&previous), &corners(det)));
        }
        match self.observations.last_mut() {
            Some(entry) if entry.0 == self.age => entry.1 = *det,
            _ => self.observations.push((self.age, *det)),
        }
    }

    /// Deep OC-SORT's `apply_affine_correction` of the record: the last observation (when
    /// its sum is positive), then the observations of ages `age - delta_t ..= age`, corners
    /// by `R p + t`. The last observation is one of those when it is recent, so it moves
    /// twice, as in the reference, where both names hold one array.
    pub fn warp(&mut self, warp: &crate::camera::Warp) {
        if let Some(last) = self.observations.last_mut()
            && sum5(&last.1) > 0.0
        {
            crate::camera::warp_corners(&mut last.1[..4], warp);
        }
        let oldest = self.age.saturating_sub(self.delta_t);
        for (age, observation) in &mut self.observations {
            if *age >= oldest && *age <= self.age {
                crate::camera::warp_corners(&mut observation[..4], warp);
            }
        }
    }

    /// The output box: the last observation, or `None` while it is the placeholder
    /// (`sum() < 0`: the filter's box is written).
    pub fn last_observation_box(&self) -> Option<Corners> {
        let last = self.last_observation();
        (sum5(&last) >= 0.0).then(|| corners(&last))
    }
}

/// The motion state of one OC-SORT track: the ORU filter and the observation record.
#[derive(Debug, Clone, PartialEq)]
pub struct OcSortTrack {
    pub filter: ObservationCentricFilter,
    /// `r = w / (h + ratio_epsilon)`.
    pub ratio_epsilon: f64,
    pub record: ObservationRecord,
}

impl OcSortTrack {
    /// A new track at `det` (its observation record starts empty, as in the reference).
    pub fn new(det: &ScoredBox, ratio_epsilon: f64, delta_t: u64) -> Self {
        Self {
            filter: ObservationCentricFilter::new(&measurement(&corners(det), ratio_epsilon)),
            ratio_epsilon,
            record: ObservationRecord::new(delta_t),
        }
    }

    /// SORT's area guard, the filter prediction, `age += 1`.
    pub fn predict(&mut self) {
        self.filter.kf.guard_area_velocity();
        self.filter.predict();
        self.record.age += 1;
    }

    /// A matched update: velocity, observation record, filter (with ORU).
    pub fn update(&mut self, det: &ScoredBox) {
        self.record.record(det);
        self.filter.update(Some(&measurement(&corners(det), self.ratio_epsilon)));
    }

    /// A frame without a match: `update(None)` (the filter freezes at the first miss).
    pub fn miss(&mut self) {
        self.filter.update(None);
    }

    /// Deep OC-SORT's `apply_affine_correction` for the original filter: the record
    /// ([`ObservationRecord::warp`]), the filter and the state saved for the re-update
    /// ([`crate::camera`]).
    pub fn warp(&mut self, warp: &crate::camera::Warp) {
        self.record.warp(warp);
        let kf = &mut self.filter.kf;
        crate::camera::warp_xysr(&mut kf.x, &mut kf.p, warp);
        if let Some((saved, _)) = &mut self.filter.saved {
            crate::camera::warp_xysr(&mut saved.x, &mut saved.p, warp);
        }
    }
}

/// A SORT filter with OC-SORT's freeze / re-update.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationCentricFilter {
    pub kf: XysrFilter,
    /// One entry per `update` call: the measurement, or `None` for a miss.
    history: Vec<Option<Measurement>>,
    /// Whether the last update had a measurement (starts false).
    observed: bool,
    /// The filter and the history length saved at the first miss.
    saved: Option<(XysrFilter, usize)>,
}

impl ObservationCentricFilter {
    /// A filter at measurement `z` (not recorded in the history, as in the reference).
    pub fn new(z: &Measurement) -> Self {
        Self { kf: XysrFilter::new(z), history: Vec::new(), observed: false, saved: None }
    }

    /// The plain filterpy prediction (the caller applies SORT's area guard).
    pub fn predict(&mut self) {
        self.kf.predict();
    }

    /// `update(z)`, or `update(None)` for a frame without an observation.
    pub fn update(&mut self, z: Option<&Measurement>) {
        self.history.push(z.copied());
        let Some(z) = z else {
            if self.observed {
                self.saved = Some((self.kf.clone(), self.history.len()));
            }
            self.observed = false;
            return;
        };
        if !self.observed {
            self.unfreeze();
        }
        self.observed = true;
        self.kf.update(z);
    }

    /// Restores the state saved at the first miss and re-updates it along the virtual
    /// path between the last two observations of the history.
    fn unfreeze(&mut self) {
        let Some((saved, length)) = self.saved.take() else { return };
        let observations: Vec<usize> = (0..self.history.len()).filter(|&i| self.history[i].is_some()).collect();
        let (Some(&index2), Some(&index1)) = (observations.last(), observations.iter().rev().nth(1)) else {
            // Unreachable: a freeze follows an observation and the new one is in the history.
            return;
        };
        let (Some(box1), Some(box2)) = (self.history[index1], self.history[index2]) else { return };
        self.kf = saved;
        // The saved history minus its last entry (the miss that froze it).
        self.history.truncate(length - 1);
        let [x1, y1, s1, r1] = box1;
        let (w1, h1) = ((s1 * r1).sqrt(), (s1 / r1).sqrt());
        let [x2, y2, s2, r2] = box2;
        let (w2, h2) = ((s2 * r2).sqrt(), (s2 / r2).sqrt());
        let gap = index2 - index1;
        let time_gap = gap as f64;
        let dx = (x2 - x1) / time_gap;
        let dy = (y2 - y1) / time_gap;
        let dw = (w2 - w1) / time_gap;
        let dh = (h2 - h1) / time_gap;
        for i in 0..gap {
            let step = (i + 1) as f64;
            let x = x1 + step * dx;
            let y = y1 + step * dy;
            let w = w1 + step * dw;
            let h = h1 + step * dh;
            let virtual_box = [x, y, w * h, w / h];
            // Observed again, so these updates do not recurse.
            self.history.push(Some(virtual_box));
            self.kf.update(&virtual_box);
            if i != gap - 1 {
                self.kf.predict();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_a_gap_it_is_the_plain_filter() {
        let z0 = [50.0, 50.0, 400.0, 0.5];
        let mut plain = XysrFilter::new(&z0);
        let mut oc = ObservationCentricFilter::new(&z0);
        for step in 1..6 {
            let z = [50.0 + step as f64, 50.0, 400.0, 0.5];
            plain.predict();
            plain.update(&z);
            oc.predict();
            oc.update(Some(&z));
        }
        assert_eq!(plain, oc.kf);
    }

    #[test]
    fn after_a_gap_the_state_is_re_updated_along_the_virtual_path() {
        let z0 = [50.0, 50.0, 400.0, 0.25];
        let mut oc = ObservationCentricFilter::new(&z0);
        let z1 = [52.0, 50.0, 400.0, 0.25];
        oc.predict();
        oc.update(Some(&z1));
        // Three misses, then an observation 8 px further.
        let mut manual = oc.kf.clone();
        for _ in 0..3 {
            oc.predict();
            oc.update(None);
        }
        let z2 = [60.0, 50.0, 400.0, 0.25];
        oc.predict();
        oc.update(Some(&z2));
        // By hand: predict, then 4 virtual updates 2 px apart (w = 10, h = 40 constant),
        // predicting between them, then the real update.
        manual.predict();
        for i in 0..4 {
            let x = 52.0 + (i + 1) as f64 * 2.0;
            let (w, h) = ((400.0_f64 * 0.25).sqrt(), (400.0_f64 / 0.25).sqrt());
            manual.update(&[x, 50.0, w * h, w / h]);
            if i != 3 {
                manual.predict();
            }
        }
        manual.update(&z2);
        assert_eq!(oc.kf, manual);
        assert_eq!(oc.history.len(), 5, "one entry per update call");
        assert!(oc.history.iter().all(Option::is_some));
    }

    #[test]
    fn a_track_missed_before_any_observation_has_nothing_to_restore() {
        let z0 = [50.0, 50.0, 400.0, 0.25];
        let mut oc = ObservationCentricFilter::new(&z0);
        let mut plain = oc.kf.clone();
        oc.predict();
        oc.update(None);
        oc.predict();
        oc.update(Some(&z0));
        plain.predict();
        plain.predict();
        plain.update(&z0);
        assert_eq!(oc.kf, plain);
    }
}
