//! Motion models: how a track's box is predicted from frame to frame and corrected by a
//! matched detection. The config's `[motion]` table picks one ([`MotionModel::new`]); every
//! track holds its state as a [`Motion`].
//!
//! - `deepsort` ([`deepsort`]): Deep SORT's constant-velocity Kalman filter in
//!   `(cx, cy, a, h)`, bit-identical to the reference;
//! - `deepsort-nsa`: the same filter with StrongSORT's NSA update (measurement noise scaled
//!   by `(1 - confidence)^2`; gating unchanged);
//! - `bytetrack`: the same filter fed ByteTrack's corner round trip of each detection;
//! - `xysr` ([`xysr`]): SORT's filterpy Kalman filter in `[x, y, s, r]`;
//! - `ocsort` ([`ocsort`]): OC-SORT's: the xysr filter with observation-centric re-update
//!   (ORU), plus the observation record (last observation, history, velocity direction);
//! - `botsort` ([`xywh`]): BoT-SORT's `(cx, cy, w, h)` filter fed the corner round trip;
//! - `deepocsort` ([`deepocsort`]): Deep OC-SORT's `(cx, cy, w, h)` filter with ORU and
//!   OC-SORT's observation record.
//!
//! Every model can be moved by a camera-motion warp ([`Motion::warp`], [`crate::camera`]):
//! after the prediction, or before it for `deepocsort`
//! ([`MotionModel::warps_before_prediction`]).
//!
//! Adding a model: a file here with its state type, a [`Motion`] variant holding it, a
//! [`MotionModel`] variant built from its [`MotionConfig`] variant, and the match arms below.

pub mod deepocsort;
pub mod deepsort;
pub mod ocsort;
pub mod xysr;
pub mod xywh;

use crate::config::MotionConfig;
use crate::corners::{Corners, corners_tlwh, tlwh_corners};
use crate::detection::Detection;
use deepocsort::DeepOcSortTrack;
use deepsort::KalmanState;
use mottrack_core::geometry::{Tlwh, Xyah};
use ocsort::{ObservationRecord, OcSortTrack};
use xysr::{XysrFilter, measurement};
use xywh::XywhFilter;

/// A motion model chosen by the config (cheap to copy; shared by all tracks of a tracker).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionModel {
    /// Deep SORT's xyah Kalman filter; `nsa` selects StrongSORT's confidence-scaled update,
    /// `corners` ByteTrack's measurement (the corner round trip, [`corner_round_trip`]).
    DeepSort {
        /// NSA update.
        nsa: bool,
        /// Measure `[x1, y1, x2 - x1, y2 - y1]` rather than the detection's `tlwh`.
        corners: bool,
    },
    /// SORT's xysr filter.
    Xysr {
        /// `r = w / (h + ratio_epsilon)`.
        ratio_epsilon: f64,
    },
    /// OC-SORT's filter and observation record.
    OcSort {
        /// `r = w / (h + ratio_epsilon)`.
        ratio_epsilon: f64,
        /// Velocity from the observation `delta_t` ages back.
        delta_t: u64,
    },
    /// BoT-SORT's xywh filter.
    Xywh,
    /// Deep OC-SORT's filter and observation record.
    DeepOcSort {
        /// Velocity from the observation `delta_t` ages back.
        delta_t: u64,
    },
}

impl MotionModel {
    /// The model a config asks for.
    pub fn new(config: &MotionConfig) -> Self {
        match config {
            MotionConfig::DeepSort { .. } => Self::DeepSort { nsa: false, corners: false },
            MotionConfig::DeepSortNsa { .. } => Self::DeepSort { nsa: true, corners: false },
            MotionConfig::ByteTrack { .. } => Self::DeepSort { nsa: false, corners: true },
            MotionConfig::Xysr { ratio_epsilon, .. } => Self::Xysr { ratio_epsilon: *ratio_epsilon },
            MotionConfig::OcSort { ratio_epsilon, delta_t, .. } => {
                Self::OcSort { ratio_epsilon: *ratio_epsilon, delta_t: *delta_t }
            }
            MotionConfig::BotSort { .. } => Self::Xywh,
            MotionConfig::DeepOcSort { delta_t, .. } => Self::DeepOcSort { delta_t: *delta_t },
        }
    }

    /// The state of a new track started by `detection`.
    pub fn initiate(&self, detection: &Detection<'_>) -> Motion {
        match *self {
            Self::DeepSort { nsa, corners: false } => {
                Motion::Kalman { filter: KalmanState::initiate(&detection.xyah), nsa, corners: false }
            }
            Self::DeepSort { nsa, corners: true } => Motion::Kalman {
                filter: KalmanState::initiate(&corner_round_trip(&detection.tlwh).to_xyah()),
                nsa,
                corners: true,
            },
            Self::Xysr { ratio_epsilon } => Motion::Xysr {
                filter: XysrFilter::new(&measurement(&tlwh_corners(&detection.tlwh), ratio_epsilon)),
                ratio_epsilon,
            },
            Self::OcSort { ratio_epsilon, delta_t } => {
                Motion::OcSort(Box::new(OcSortTrack::new(&scored(detection), ratio_epsilon, delta_t)))
            }
            Self::Xywh => Motion::Xywh(XywhFilter::initiate(&xywh::measurement(&corner_round_trip(&detection.tlwh)))),
            Self::DeepOcSort { delta_t } => {
                Motion::DeepOcSort(Box::new(DeepOcSortTrack::new(&scored(detection), delta_t)))
            }
        }
    }

    /// True when the camera-motion warp of a step moves the tracks before their prediction
    /// (Deep OC-SORT, with the warp of the frame's line), rather than after it (the others,
    /// with the step's line).
    #[inline]
    pub fn warps_before_prediction(&self) -> bool {
        matches!(self, Self::DeepOcSort { .. })
    }

    /// True for the SORT family's filters, whose tracks are dropped when their prediction is
    /// not a number.
    #[inline]
    pub fn drops_invalid_predictions(&self) -> bool {
        !matches!(self, Self::DeepSort { .. } | Self::Xywh)
    }
}

/// ByteTrack's detection box: `tlwh` through `[x1, y1, x2, y2]` and back,
/// `[x1, y1, x2 - x1, y2 - y1]` (not always bit-identical to `tlwh`).
#[inline]
pub fn corner_round_trip(b: &Tlwh) -> Tlwh {
    Tlwh::new(b.x, b.y, (b.x + b.w) - b.x, (b.y + b.h) - b.y)
}

/// `[x1, y1, x2, y2, score]` of a detection.
#[inline]
pub fn scored(detection: &Detection<'_>) -> ocsort::ScoredBox {
    let [x1, y1, x2, y2] = tlwh_corners(&detection.tlwh);
    [x1, y1, x2, y2, detection.confidence]
}

/// The motion state of one track.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Deep SORT's xyah Kalman filter.
    Kalman {
        filter: KalmanState,
        /// StrongSORT's NSA update.
        nsa: bool,
        /// ByteTrack's measurement, [`corner_round_trip`].
        corners: bool,
    },
    /// SORT's xysr filter.
    Xysr {
        filter: XysrFilter,
        /// `r = w / (h + ratio_epsilon)`.
        ratio_epsilon: f64,
    },
    /// OC-SORT's filter and observation record (boxed: it is large, and the Deep SORT
    /// family's tracks stay small).
    OcSort(Box<OcSortTrack>),
    /// BoT-SORT's xywh filter.
    Xywh(XywhFilter),
    /// Deep OC-SORT's filter and observation record (boxed, as OC-SORT's).
    DeepOcSort(Box<DeepOcSortTrack>),
}

impl Motion {
    /// Advances the state by one frame.
    #[inline]
    pub fn predict(&mut self) {
        match self {
            Self::Kalman { filter, .. } => filter.predict(),
            Self::Xysr { filter, .. } => {
                filter.guard_area_velocity();
                filter.predict();
            }
            Self::OcSort(track) => track.predict(),
            Self::Xywh(filter) => filter.predict(),
            Self::DeepOcSort(track) => track.predict(),
        }
    }

    /// ByteTrack's `mean_state[7] = 0` (BoT-SORT's `mean_state[6] = mean_state[7] = 0`)
    /// before predicting a track that is not tracked.
    #[inline]
    pub fn stop_height_velocity(&mut self) {
        match self {
            Self::Kalman { filter, .. } => filter.mean[7] = 0.0,
            Self::Xywh(filter) => filter.stop_size_velocity(),
            Self::Xysr { .. } | Self::OcSort(_) | Self::DeepOcSort(_) => {}
        }
    }

    /// Moves the state by a camera-motion warp ([`crate::camera`]).
    pub fn warp(&mut self, warp: &crate::camera::Warp) {
        match self {
            Self::Kalman { filter, .. } => crate::camera::warp_xyah(&mut filter.mean, warp),
            Self::Xysr { filter, .. } => crate::camera::warp_xysr(&mut filter.x, &mut filter.p, warp),
            Self::OcSort(track) => track.warp(warp),
            Self::Xywh(filter) => filter.warp(warp),
            Self::DeepOcSort(track) => track.warp(warp),
        }
    }

    /// A frame in which no stage matched the track (OC-SORT's `update(None)`).
    #[inline]
    pub fn missed(&mut self) {
        match self {
            Self::OcSort(track) => track.miss(),
            Self::DeepOcSort(track) => track.miss(),
            Self::Kalman { .. } | Self::Xysr { .. } | Self::Xywh(_) => {}
        }
    }

    /// Corrects the state with a matched detection.
    #[inline]
    pub fn update(&mut self, detection: &Detection<'_>) {
        match self {
            Self::Kalman { filter, nsa: false, corners: false } => filter.update(&detection.xyah),
            Self::Kalman { filter, nsa: false, corners: true } => {
                filter.update(&corner_round_trip(&detection.tlwh).to_xyah())
            }
            Self::Kalman { filter, nsa: true, .. } => filter.update_nsa(&detection.xyah, detection.confidence),
            Self::Xysr { filter, ratio_epsilon } => {
                filter.update(&measurement(&tlwh_corners(&detection.tlwh), *ratio_epsilon))
            }
            Self::OcSort(track) => track.update(&scored(detection)),
            Self::Xywh(filter) => filter.update(&xywh::measurement(&corner_round_trip(&detection.tlwh))),
            Self::DeepOcSort(track) => track.update(&scored(detection)),
        }
    }

    /// The current box as `[x1, y1, x2, y2]` (for the xysr filters, exactly
    /// `convert_x_to_bbox`).
    #[inline]
    pub fn corners(&self) -> Corners {
        match self {
            Self::Kalman { .. } | Self::Xywh(_) => tlwh_corners(&self.tlwh()),
            Self::Xysr { filter, .. } => filter.corners(),
            Self::OcSort(track) => track.filter.kf.corners(),
            Self::DeepOcSort(track) => track.filter.corners(),
        }
    }

    /// OC-SORT's observation record, for the models that keep one.
    #[inline]
    pub fn observations(&self) -> Option<&ObservationRecord> {
        match self {
            Self::OcSort(track) => Some(&track.record),
            Self::DeepOcSort(track) => Some(&track.record),
            Self::Kalman { .. } | Self::Xysr { .. } | Self::Xywh(_) => None,
        }
    }

    /// The current (predicted or corrected) box.
    #[inline]
    pub fn tlwh(&self) -> Tlwh {
        match self {
            Self::Kalman { filter, .. } => filter.xyah().to_tlwh(),
            Self::Xywh(filter) => filter.tlwh(),
            Self::Xysr { .. } | Self::OcSort(_) | Self::DeepOcSort(_) => corners_tlwh(&self.corners()),
        }
    }

    /// The squared Mahalanobis distance of a measurement to the projected state (4 dof),
    /// for models that have one (`None` otherwise: the pair counts as gated).
    #[inline]
    pub fn gating_distance(&self, measurement: &Xyah) -> Option<f64> {
        match self {
            Self::Kalman { filter, .. } => Some(filter.gating_distance(measurement)),
            Self::Xysr { .. } | Self::OcSort(_) | Self::Xywh(_) | Self::DeepOcSort(_) => None,
        }
    }

    /// The Kalman state of an xyah filter.
    pub fn kalman(&self) -> Option<&KalmanState> {
        match self {
            Self::Kalman { filter, .. } => Some(filter),
            Self::Xysr { .. } | Self::OcSort(_) | Self::Xywh(_) | Self::DeepOcSort(_) => None,
        }
    }
}
