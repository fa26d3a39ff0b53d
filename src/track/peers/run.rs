//! Running a peer tracker over a whole sequence of detections.

use crate::geometry::Tlwh;
use crate::io::detections::DetectionFile;
use crate::track::peers::bytetrack::ByteTracker;
use crate::track::peers::config::{ByteTrackConfig, SortFamilyConfig};
use crate::track::peers::sort_family::SortFamily;
use crate::track::sequence::ResultRow;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

/// Which peer tracker, with its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PeerTracker {
    /// SORT or OC-SORT.
    SortFamily(SortFamilyConfig),
    /// ByteTrack.
    ByteTrack(ByteTrackConfig),
}

/// A peer tracker config and how frames are fed to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeerConfig {
    /// Frames without detections are not given to the tracker (ByteTrack's and OC-SORT's
    /// evaluators skip them, so their frame counters do not advance); false: every frame
    /// is an update call (SORT).
    pub skip_empty_frames: bool,
    /// The tracker.
    pub tracker: PeerTracker,
}

/// Rows and the number of ids handed out.
#[derive(Debug, Clone, Default)]
pub struct PeerOutput {
    /// Rows in frame order, then the tracker's row order.
    pub rows: Vec<ResultRow>,
    /// Ids handed out.
    pub ids_created: u64,
}

/// Tracks every frame of `detections`; boxes enter as `[x, y, x + w, y + h, conf]`.
pub fn track_peer_sequence(
    detections: &DetectionFile,
    config: &PeerConfig,
    mut on_frame: impl FnMut(u32),
) -> Result<PeerOutput> {
    enum Running {
        Sort(SortFamily),
        Byte(ByteTracker),
    }
    let mut tracker = match &config.tracker {
        PeerTracker::SortFamily(c) => Running::Sort(SortFamily::new(c.clone())),
        PeerTracker::ByteTrack(c) => Running::Byte(ByteTracker::new(c.clone())),
    };
    let mut rows = Vec::new();
    let mut boxes: Vec<[f64; 5]> = Vec::new();
    for (index, frame_rows) in detections.frames.iter().enumerate() {
        let frame = index as u32 + 1;
        boxes.clear();
        boxes.extend(frame_rows.iter().map(|r| {
            let b = r.tlwh;
            [b.x, b.y, b.x + b.w, b.y + b.h, r.confidence]
        }));
        if !(boxes.is_empty() && config.skip_empty_frames) {
            let context = || format!("{}: frame {frame}", detections.path.display());
            match &mut tracker {
                Running::Sort(t) => {
                    for row in t.step(&boxes).with_context(context)? {
                        let [x1, y1, x2, y2] = row.corners;
                        rows.push(ResultRow { frame, id: row.id, tlwh: Tlwh::new(x1, y1, x2 - x1, y2 - y1) });
                    }
                }
                Running::Byte(t) => {
                    for row in t.step(&boxes).with_context(context)? {
                        rows.push(ResultRow { frame, id: row.id, tlwh: row.tlwh });
                    }
                }
            }
        }
        on_frame(frame);
    }
    let ids_created = match &tracker {
        Running::Sort(t) => t.ids_created(),
        Running::Byte(t) => t.ids_created(),
    };
    Ok(PeerOutput { rows, ids_created })
}

/// A peer tracker config file: the variant name and the `[peer]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeerVariant {
    /// The variant name; results go to `<out>/<name>/`.
    pub name: String,
    /// The tracker.
    pub peer: PeerConfig,
}
