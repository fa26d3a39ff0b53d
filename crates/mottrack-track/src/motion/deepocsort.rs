//! Deep OC-SORT's "new Kalman filter" (GerardMaggiolino/Deep-OC-SORT,
//! trackers/integrated_ocsort_embedding/{ocsort,kalmanfilter}.py with `new_kf`): state
//! `[cx, cy, w, h, vcx, vcy, vw, vh]` measured as `[cx, cy, w, h]`, process noise
//! `Q = diag((w/20)^2, (h/20)^2, (w/20)^2, (h/20)^2, (w/160)^2, (h/160)^2, (w/160)^2,
//! (h/160)^2)` and measurement noise `R = diag((w/20)^2, (h/20)^2, (w/20)^2, (h/20)^2)` from
//! the state's width and height before each step, `P0 = Q(w, h)` with `P[:4, :4] *= 4` and
//! `P[4:, 4:] *= 100`; OC-SORT's freeze / re-update (ORU), whose virtual updates use the
//! filter's untouched identity `R` and `Q`; and the camera-motion correction
//! (`apply_affine_correction`) of the state, the frozen state and the observation record.
//! The products are the dense filterpy ones of [`super::xysr`], in its order.

use super::ocsort::{ObservationRecord, ScoredBox, corners};
use super::xysr::{Mat, add, diagonal, inverse, mul, transpose};
use crate::camera::Warp;
use crate::corners::Corners;

const N: usize = 8;
const M: usize = 4;
const POSITION: f64 = 1.0 / 20.0;
const VELOCITY: f64 = 1.0 / 160.0;

/// A measurement `[cx, cy, w, h]`.
pub type Xywh = [f64; M];

/// `convert_bbox_to_z_new`: `w = x2 - x1`, `cx = x1 + w / 2`.
pub fn measurement(b: &Corners) -> Xywh {
    let w = b[2] - b[0];
    let h = b[3] - b[1];
    [b[0] + w / 2.0, b[1] + h / 2.0, w, h]
}

/// `new_kf_process_noise(w, h)`.
fn process_noise(w: f64, h: f64) -> Mat<N, N> {
    let (pw, ph, vw, vh) = (POSITION * w, POSITION * h, VELOCITY * w, VELOCITY * h);
    diagonal([pw * pw, ph * ph, pw * pw, ph * ph, vw * vw, vh * vh, vw * vw, vh * vh])
}

/// `new_kf_measurement_noise(w, h)`.
fn measurement_noise(w: f64, h: f64) -> Mat<M, M> {
    let (pw, ph) = (POSITION * w, POSITION * h);
    diagonal([pw * pw, ph * ph, pw * pw, ph * ph])
}

fn transition() -> Mat<N, N> {
    let mut f = diagonal([1.0; N]);
    for i in 0..M {
        f[i][i + M] = 1.0;
    }
    f
}

fn observation() -> Mat<M, N> {
    let mut h = [[0.0; N]; M];
    for (i, row) in h.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    h
}

/// `kron(I4, R)` of the warp's 2x2 part.
#[cfg(test)]
fn block_rotation(warp: &Warp) -> Mat<N, N> {
    let mut big = [[0.0; N]; N];
    for k in (0..N).step_by(2) {
        big[k][k] = warp[0];
        big[k][k + 1] = warp[1];
        big[k + 1][k] = warp[3];
        big[k + 1][k + 1] = warp[4];
    }
    big
}

/// A Gaussian state.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub x: [f64; N],
    pub p: Mat<N, N>,
}

impl State {
    /// filterpy's `predict` with process noise `q`: `x = F x`, `P = F P F^T + Q`. F is the
    /// identity plus ones at `(i, i + 4)`, so each dense sum has at most two non-zero terms;
    /// only those are added (the zero terms of finite values cannot change a sum's value).
    fn predict(&mut self, q: &Mat<N, N>) {
        if !finite(&self.x) || !self.p.iter().all(|row| finite(row)) {
            let f = transition();
            let column: Mat<N, 1> = self.x.map(|v| [v]);
            self.x = mul(&f, &column).map(|[v]| v);
            self.p = add(&mul(&mul(&f, &self.p), &transpose(&f)), q);
            return;
        }
        for i in 0..M {
            self.x[i] += self.x[i + M];
        }
        let before = self.p;
        let p = &mut self.p;
        for i in 0..M {
            let velocity = p[i + M];
            for (cell, v) in p[i].iter_mut().zip(velocity) {
                *cell += v;
            }
        }
        if !p.iter().all(|row| finite(row)) {
            // F P overflowed: (F P) F^T meets 0 * inf, as the dense product does.
            let f = transition();
            self.p = add(&mul(&mul(&f, &before), &transpose(&f)), q);
            return;
        }
        for row in p.iter_mut() {
            for j in 0..M {
                row[j] += row[j + M];
            }
        }
        *p = add(p, q);
    }

    /// filterpy's `update` with measurement `z` and noise `r` (Joseph form).
    fn update(&mut self, z: &Xywh, r: &Mat<M, M>) {
        let h = observation();
        let column: Mat<N, 1> = self.x.map(|v| [v]);
        let hx = mul(&h, &column);
        let y: Mat<M, 1> = std::array::from_fn(|i| [z[i] - hx[i][0]]);
        let pht = mul(&self.p, &transpose(&h));
        let s = add(&mul(&h, &pht), r);
        let k = mul(&pht, &inverse(&s));
        for (state, [delta]) in self.x.iter_mut().zip(mul(&k, &y)) {
            *state += delta;
        }
        let kh = mul(&k, &h);
        let mut i_kh = diagonal([1.0; N]);
        for (row, khrow) in i_kh.iter_mut().zip(&kh) {
            for (cell, &value) in row.iter_mut().zip(khrow) {
                *cell -= value;
            }
        }
        let left = mul(&mul(&i_kh, &self.p), &transpose(&i_kh));
        self.p = add(&left, &mul(&mul(&k, r), &transpose(&k)));
    }

    /// `x = kron(I4, R) x`, `x[:2] += t`, `P = kron(I4, R) P kron(I4, R)^T`.
    fn warp(&mut self, warp: &Warp) {
        crate::camera::warp_kron8(&mut self.x, &mut self.p, warp);
    }
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// What the first miss saves for the re-update (`freeze`).
#[derive(Debug, Clone, PartialEq)]
struct Frozen {
    state: State,
    /// The history length at the miss.
    length: usize,
    /// The measurement before the miss (`last_measurement`), moved by the camera since.
    last_measurement: Xywh,
}

/// The new filter with OC-SORT's freeze / re-update.
#[derive(Debug, Clone, PartialEq)]
pub struct NewFilter {
    pub state: State,
    /// One entry per `update` call: the measurement, or `None` for a miss.
    history: Vec<Option<Xywh>>,
    /// Whether the last update had a measurement (starts false).
    observed: bool,
    frozen: Option<Frozen>,
}

impl NewFilter {
    /// A filter at measurement `z`, zero velocity, `P0` from its width and height.
    fn new(z: &Xywh) -> Self {
        let mut p = process_noise(z[2], z[3]);
        for (i, row) in p.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                if i < M && j < M {
                    *cell *= 4.0;
                } else if i >= M && j >= M {
                    *cell *= 100.0;
                }
            }
        }
        let mut x = [0.0; N];
        x[..M].copy_from_slice(z);
        Self { state: State { x, p }, history: Vec::new(), observed: false, frozen: None }
    }

    /// `kf.update(z, R, new_kf=True)`, or `kf.update(None)` for a miss.
    fn update(&mut self, z: Option<(&Xywh, &Mat<M, M>)>) {
        self.history.push(z.map(|(z, _)| *z));
        let Some((z, r)) = z else {
            if self.observed {
                let length = self.history.len();
                // history[-2]: the measurement of the last update call.
                let last_measurement = self.history[length - 2].unwrap_or([f64::NAN; M]);
                self.frozen = Some(Frozen { state: self.state.clone(), length, last_measurement });
            }
            self.observed = false;
            return;
        };
        if !self.observed {
            self.unfreeze();
        }
        self.observed = true;
        self.state.update(z, r);
    }

    /// Restores the frozen state and re-updates it along the linear path from the last
    /// measurement before the gap to the new one, with identity noise (the filter's own
    /// `R` and `Q`, which the new filter never sets).
    fn unfreeze(&mut self) {
        let Some(frozen) = self.frozen.take() else { return };
        let observations: Vec<usize> = (0..self.history.len()).filter(|&i| self.history[i].is_some()).collect();
        let (Some(&index2), Some(&index1)) = (observations.last(), observations.iter().rev().nth(1)) else {
            return;
        };
        let Some(box2) = self.history[index2] else { return };
        let [x1, y1, w1, h1] = frozen.last_measurement;
        let [x2, y2, w2, h2] = box2;
        self.state = frozen.state;
        self.history.truncate(frozen.length - 1);
        let gap = index2 - index1;
        let time_gap = gap as f64;
        let (dx, dy) = ((x2 - x1) / time_gap, (y2 - y1) / time_gap);
        let (dw, dh) = ((w2 - w1) / time_gap, (h2 - h1) / time_gap);
        let identity_r = diagonal([1.0; M]);
        let identity_q = diagonal([1.0; N]);
        for i in 0..gap {
            let step = (i + 1) as f64;
            let virtual_box = [x1 + step * dx, y1 + step * dy, w1 + step * dw, h1 + step * dh];
            self.history.push(Some(virtual_box));
            self.state.update(&virtual_box, &identity_r);
            if i != gap - 1 {
                self.state.predict(&identity_q);
            }
        }
    }

    /// `apply_affine_correction(m, t, new_kf=True)`: the state, and while frozen the frozen
    /// state and its last measurement (centre by `R c + t`, size by `R (w, h)`).
    fn warp(&mut self, warp: &Warp) {
        self.state.warp(warp);
        if !self.observed
            && let Some(frozen) = &mut self.frozen
        {
            frozen.state.warp(warp);
            let m = &mut frozen.last_measurement;
            (m[0], m[1]) = crate::camera::point(warp, m[0], m[1]);
            (m[2], m[3]) = crate::camera::vector(warp, m[2], m[3]);
        }
    }

    /// `convert_x_to_bbox_new`: `[cx - w/2, cy - h/2, cx + w/2, cy + h/2]`.
    pub fn corners(&self) -> Corners {
        let [x, y, w, h, ..] = self.state.x;
        [x - w / 2.0, y - h / 2.0, x + w / 2.0, y + h / 2.0]
    }
}

/// The motion state of one Deep OC-SORT track (`KalmanBoxTracker` with `new_kf`).
#[derive(Debug, Clone, PartialEq)]
pub struct DeepOcSortTrack {
    pub filter: NewFilter,
    pub record: ObservationRecord,
    /// Missed in the last update (`frozen`): the size velocity is stopped before predicting.
    frozen: bool,
}

impl DeepOcSortTrack {
    /// A new track at `det` (its observation record starts empty, as in the reference).
    pub fn new(det: &ScoredBox, delta_t: u64) -> Self {
        Self {
            filter: NewFilter::new(&measurement(&corners(det))),
            record: ObservationRecord::new(delta_t),
            frozen: false,
        }
    }

    /// `predict()`: sizes kept positive, size velocity stopped while frozen, Q from the
    /// current size; `age += 1`.
    pub fn predict(&mut self) {
        let x = &mut self.filter.state.x;
        if x[2] + x[6] <= 0.0 {
            x[6] = 0.0;
        }
        if x[3] + x[7] <= 0.0 {
            x[7] = 0.0;
        }
        if self.frozen {
            x[6] = 0.0;
            x[7] = 0.0;
        }
        let q = process_noise(x[2], x[3]);
        self.filter.state.predict(&q);
        self.record.age += 1;
    }

    /// A matched update: velocity and observation record, then the filter with R from the
    /// predicted size (taken before any re-update).
    pub fn update(&mut self, det: &ScoredBox) {
        self.frozen = false;
        self.record.record(det);
        let x = &self.filter.state.x;
        let r = measurement_noise(x[2], x[3]);
        self.filter.update(Some((&measurement(&corners(det)), &r)));
    }

    /// A frame without a match: `update(None)`.
    pub fn miss(&mut self) {
        self.filter.update(None);
        self.frozen = true;
    }

    /// `apply_affine_correction`: the observation record, then the filter.
    pub fn warp(&mut self, warp: &Warp) {
        self.record.warp(warp);
        self.filter.warp(warp);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn det(x: f64, w: f64) -> ScoredBox {
        [x, 100.0, x + w, 200.0, 0.9]
    }

    #[test]
    fn predict_and_warp_give_the_dense_products() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            match seed % 13 {
                0 | 1 => 0.0,
                2 | 3 => -0.0,
                4 | 5 => 1.0,
                6 => 1e308,
                _ => (seed >> 11) as f64 / (1u64 << 53) as f64 * 200.0 - 100.0,
            }
        };
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x == y || (x.is_nan() && y.is_nan()));
        for _ in 0..4000 {
            let mut state = State {
                x: std::array::from_fn(|_| next()),
                p: std::array::from_fn(|_| std::array::from_fn(|_| next())),
            };
            let q: Mat<N, N> = std::array::from_fn(|_| std::array::from_fn(|_| next()));
            let warp: Warp = std::array::from_fn(|_| next());
            let (f, big) = (transition(), block_rotation(&warp));
            let column: Mat<N, 1> = state.x.map(|v| [v]);
            let mut x = mul(&big, &mul(&f, &column)).map(|[v]| v);
            x[0] += warp[2];
            x[1] += warp[5];
            let p = add(&mul(&mul(&f, &state.p), &transpose(&f)), &q);
            let p = mul(&mul(&big, &p), &transpose(&big));
            state.predict(&q);
            state.warp(&warp);
            // Equal values (NaN where the dense sum has one); only the sign of a zero may differ.
            assert!(same(&state.x, &x));
            assert!(state.p.iter().zip(&p).all(|(a, b)| same(a, b)));
        }
    }

    #[test]
    fn the_initial_covariance_and_first_prediction_follow_the_noise_rules() {
        let mut track = DeepOcSortTrack::new(&det(100.0, 40.0), 3);
        let p = &track.filter.state.p;
        assert_eq!(p[0][0], (40.0 / 20.0_f64).powi(2) * 4.0);
        assert_eq!(p[1][1], (100.0 / 20.0_f64) * (100.0 / 20.0) * 4.0);
        assert_eq!(p[4][4], (40.0 * VELOCITY) * (40.0 * VELOCITY) * 100.0);
        assert_eq!(track.filter.state.x[..4], [120.0, 150.0, 40.0, 100.0]);
        track.predict();
        let p = &track.filter.state.p;
        let p00 = (POSITION * 40.0) * (POSITION * 40.0);
        assert_eq!(p[0][0], p00 * 4.0 + (40.0 * VELOCITY) * (40.0 * VELOCITY) * 100.0 + p00);
        assert_eq!(track.filter.corners(), [100.0, 100.0, 140.0, 200.0]);
    }

    #[test]
    fn without_a_gap_there_is_no_re_update_and_a_gap_re_updates_with_identity_noise() {
        let mut track = DeepOcSortTrack::new(&det(100.0, 40.0), 3);
        track.predict();
        track.update(&det(102.0, 40.0));
        let mut manual = track.filter.state.clone();
        // Two misses: the size velocity is stopped while frozen.
        track.predict();
        track.miss();
        track.predict();
        track.miss();
        assert!(track.frozen);
        track.predict();
        let r = measurement_noise(track.filter.state.x[2], track.filter.state.x[3]);
        track.update(&det(108.0, 40.0));
        // By hand: the state after the first miss's prediction, three virtual updates 2 px
        // apart with R = I, predicting with Q = I between them, then the real update.
        let q = process_noise(manual.x[2], manual.x[3]);
        manual.predict(&q);
        for i in 0..3 {
            let cx = 122.0 + (i + 1) as f64 * 2.0;
            manual.update(&[cx, 150.0, 40.0, 100.0], &diagonal([1.0; M]));
            if i != 2 {
                manual.predict(&diagonal([1.0; N]));
            }
        }
        manual.update(&[128.0, 150.0, 40.0, 100.0], &r);
        assert_eq!(track.filter.state, manual);
        assert!(!track.frozen);
    }

    #[test]
    fn the_camera_moves_the_state_the_frozen_state_and_recent_observations() {
        let mut track = DeepOcSortTrack::new(&det(100.0, 40.0), 3);
        track.predict();
        track.update(&det(102.0, 40.0));
        track.predict();
        track.miss();
        let shift = [1.0, 0.0, 5.0, 0.0, 1.0, -2.0];
        let before = track.clone();
        track.warp(&shift);
        assert_eq!(track.filter.state.x[0], before.filter.state.x[0] + 5.0);
        assert_eq!(track.filter.state.p, before.filter.state.p);
        let frozen = track.filter.frozen.as_ref().unwrap();
        assert_eq!(frozen.last_measurement, [127.0, 148.0, 40.0, 100.0]);
        // The last observation is within delta_t ages: moved twice (one array, two names).
        assert_eq!(track.record.last_observation(), [112.0, 96.0, 152.0, 196.0, 0.9]);
    }
}
