//! Motion models: how a track's box is predicted from frame to frame and corrected by a
//! matched detection. The config's `[motion]` table picks one ([`MotionModel::new`]); every
//! track holds its state as a [`Motion`].
//!
//! - `deepsort` ([`deepsort`]): Deep SORT's constant-velocity Kalman filter in
//!   `(cx, cy, a, h)`, bit-identical to the reference;
//! - `deepsort-nsa`: the same filter with StrongSORT's NSA update (measurement noise scaled
//!   by `(1 - confidence)^2`; gating unchanged).
//!
//! Adding a model: a file here with its state type, a [`Motion`] variant holding it, a
//! [`MotionModel`] variant built from its [`MotionConfig`] variant, and the match arms below.

pub mod deepsort;
pub mod ocsort;
pub mod xysr;

use crate::geometry::{Tlwh, Xyah};
use crate::track::config::MotionConfig;
use crate::track::detection::Detection;
use deepsort::KalmanState;

/// A motion model chosen by the config (cheap to copy; shared by all tracks of a tracker).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionModel {
    /// Deep SORT's xyah Kalman filter; `nsa` selects StrongSORT's confidence-scaled update.
    DeepSort {
        /// NSA update.
        nsa: bool,
    },
}

impl MotionModel {
    /// The model a config asks for.
    pub fn new(config: &MotionConfig) -> Self {
        match config {
            MotionConfig::DeepSort {} => Self::DeepSort { nsa: false },
            MotionConfig::DeepSortNsa {} => Self::DeepSort { nsa: true },
        }
    }

    /// The state of a new track started by `detection`.
    pub fn initiate(&self, detection: &Detection<'_>) -> Motion {
        match *self {
            Self::DeepSort { nsa } => Motion::Kalman { filter: KalmanState::initiate(&detection.xyah), nsa },
        }
    }
}

/// The motion state of one track.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Deep SORT's xyah Kalman filter.
    Kalman {
        /// Mean and covariance.
        filter: KalmanState,
        /// StrongSORT's NSA update.
        nsa: bool,
    },
}

impl Motion {
    /// Advances the state by one frame.
    #[inline]
    pub fn predict(&mut self) {
        match self {
            Self::Kalman { filter, .. } => filter.predict(),
        }
    }

    /// Corrects the state with a matched detection.
    #[inline]
    pub fn update(&mut self, detection: &Detection<'_>) {
        match self {
            Self::Kalman { filter, nsa: false } => filter.update(&detection.xyah),
            Self::Kalman { filter, nsa: true } => filter.update_nsa(&detection.xyah, detection.confidence),
        }
    }

    /// The current (predicted or corrected) box.
    #[inline]
    pub fn tlwh(&self) -> Tlwh {
        match self {
            Self::Kalman { filter, .. } => filter.xyah().to_tlwh(),
        }
    }

    /// The squared Mahalanobis distance of a measurement to the projected state (4 dof),
    /// for models that have one (`None` otherwise: the pair counts as gated).
    #[inline]
    pub fn gating_distance(&self, measurement: &Xyah) -> Option<f64> {
        match self {
            Self::Kalman { filter, .. } => Some(filter.gating_distance(measurement)),
        }
    }

    /// The Kalman state of an xyah filter.
    pub fn kalman(&self) -> Option<&KalmanState> {
        match self {
            Self::Kalman { filter, .. } => Some(filter),
        }
    }
}
