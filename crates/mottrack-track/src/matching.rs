//! Association: gated min-cost matching of track and detection index lists, and Deep
//! SORT's matching cascade (tracks seen more recently choose first).
//!
//! Each function takes the track and detection index lists and returns matches,
//! unmatched tracks and unmatched detections, in the exact order the reference produces
//! them (that order decides the order of later stages and of new track ids).

use crate::config::SolverKind;
use crate::motion::deepsort::Gate;
use crate::pyset::set_difference_order;
use crate::track::Track;
use mottrack_core::assignment::Solver;
use mottrack_core::assignment::lapjv::{Lapjv, LapjvError, LapjvOptions};
use mottrack_core::assignment::munkres::Munkres;

/// The result of an association, in the exact orders the references produce (Deep SORT's
/// `(matches, unmatched_tracks, unmatched_detections)`). Every matching function and every
/// stage returns it, and the tracker passes one from stage to stage through a frame, so the
/// orders matter: they are the row and column orders of later stages' cost matrices (and
/// so decide ties), and the unmatched detections' order is the order of new track ids.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Association {
    /// `(track index, detection index)` pairs.
    pub matches: Vec<(usize, usize)>,
    /// Tracks not matched, in the order the next stage sees them (at the start of a frame,
    /// the track list order).
    pub unmatched_tracks: Vec<usize>,
    /// Detections not matched, in the order the next stage sees them (at the start of a
    /// frame, the frame's order after NMS).
    pub unmatched_detections: Vec<usize>,
}

impl Association {
    /// A frame's start: no match, every track and detection unmatched in index order.
    pub fn start(&mut self, tracks: usize, detections: usize) {
        self.matches.clear();
        self.unmatched_tracks.clear();
        self.unmatched_tracks.extend(0..tracks);
        self.unmatched_detections.clear();
        self.unmatched_detections.extend(0..detections);
    }

    /// Nothing matched: every track and detection listed unmatched, in the given orders.
    pub fn unmatched(tracks: &[usize], detections: &[usize]) -> Self {
        Self { matches: Vec::new(), unmatched_tracks: tracks.to_vec(), unmatched_detections: detections.to_vec() }
    }
}

/// Why a frame's association could not be computed (the run of the sequence fails).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SolverError {
    /// A dense cost matrix over [`MAX_COST_ENTRIES`], refused before it is allocated.
    #[error(
        "a {rows} x {cols} cost matrix ({:.1} GiB) exceeds the limit of {MAX_COST_ENTRIES} entries ({} MiB); \
         too many tracks and detections in one frame",
        *rows as f64 * *cols as f64 * 8.0 / f64::from(1 << 30),
        (MAX_COST_ENTRIES * 8) >> 20
    )]
    TooLarge { rows: usize, cols: usize },
    /// lap's `lapjv` gave no assignment (SORT, OC-SORT, ByteTrack).
    #[error(transparent)]
    Lapjv(#[from] LapjvError),
    /// The config compensates camera motion and the camera-motion file has no line for
    /// this tracker step (one line per step).
    #[error("the camera-motion file has {lines} lines and has none for tracker step {step}")]
    NoCameraMotion { step: u64, lines: usize },
    /// The config compensates camera motion and the tracker was given none.
    #[error("the config has motion.cmc = \"file\" and no camera motion was given")]
    CameraMotionMissing,
}

/// The largest dense cost matrix an association builds: 2^26 entries (512 MiB of f64). The
/// reference solves a dense assignment, so a bigger one (e.g. 40 000 detections against
/// 40 000 tracks, 12.8 GB) fails its sequence with a message instead of aborting the run.
pub const MAX_COST_ENTRIES: usize = 1 << 26;

/// Refuses a dense `rows x cols` cost matrix over [`MAX_COST_ENTRIES`] before it is
/// allocated. Every stage that builds one checks here first.
pub fn check_matrix_size(rows: usize, cols: usize) -> Result<(), SolverError> {
    if rows.checked_mul(cols).is_some_and(|entries| entries <= MAX_COST_ENTRIES) {
        return Ok(());
    }
    Err(SolverError::TooLarge { rows, cols })
}

/// Scratch space reused across calls: the solvers and the cost buffer.
#[derive(Debug, Default)]
pub struct Workspace {
    scipy: Solver,
    lapjv: Lapjv,
    munkres: Munkres,
    costs: Vec<f64>,
    /// Which rows and columns the solution uses (reused across calls).
    row_used: Vec<bool>,
    col_used: Vec<bool>,
}

impl Workspace {
    pub fn new() -> Self {
        Self::default()
    }

    /// Solves the `rows x cols` assignment in `self.costs` with `solver`.
    fn solve(&mut self, solver: SolverKind, rows: usize, cols: usize) -> Vec<(usize, usize)> {
        // Every cost is finite (callers clip), so no solver can fail.
        match solver {
            SolverKind::Scipy => self.scipy.solve_slice(rows, cols, &self.costs).unwrap_or_default(),
            SolverKind::Lapjv => self
                .lapjv
                .solve(rows, cols, &self.costs, LapjvOptions::extended())
                .map(|solution| solution.pairs().collect())
                .unwrap_or_default(),
            SolverKind::Munkres => self.munkres.solve(rows, cols, &self.costs).unwrap_or_default(),
        }
    }
}

/// The [`Gate`] of each track in `indices` with a Kalman state, indexed by track index (the
/// others are `None`, as are the tracks not listed): stages gate with it pair by pair.
pub fn track_gates(tracks: &[Track], indices: &[usize]) -> Vec<Option<Gate>> {
    let mut gates = vec![None; tracks.len()];
    for &k in indices {
        gates[k] = tracks[k].motion.kalman().map(|state| state.gate());
    }
    gates
}

/// Solves the assignment between `track_indices` (rows) and `detection_indices` (columns).
///
/// `cost(track, detection)` returns `None` for a gated (forbidden) pair. Gated pairs and
/// costs above `max_distance` enter the solver as `max_distance + 1e-5`, exactly as the
/// reference clips them, and a solved pair with such a cost counts as unmatched.
pub fn min_cost_matching(
    workspace: &mut Workspace,
    solver: SolverKind,
    max_distance: f64,
    track_indices: &[usize],
    detection_indices: &[usize],
    mut cost: impl FnMut(usize, usize) -> Option<f64>,
) -> Result<Association, SolverError> {
    min_cost_matching_rows(workspace, solver, max_distance, track_indices, detection_indices, |_, track, dets, row| {
        for (&detection, slot) in dets.iter().zip(row.iter_mut()) {
            // NaN counts as gated, like a cost above the gate.
            if let Some(c) = cost(track, detection)
                && c <= max_distance
            {
                *slot = c;
            }
        }
    })
}

/// [`min_cost_matching`] with the costs given a row at a time, so that a stage can do its
/// per-track work once per row (and per matrix): `fill_row(r, track, detection_indices, row)`
/// is called for rows `r = 0, 1, ...` in order, receives the row filled with the clipped value
/// and must write the cost `c` of every pair it does not gate and whose `c <= max_distance`
/// (leaving the others clipped, as the reference clips them).
pub fn min_cost_matching_rows(
    workspace: &mut Workspace,
    solver: SolverKind,
    max_distance: f64,
    track_indices: &[usize],
    detection_indices: &[usize],
    mut fill_row: impl FnMut(usize, usize, &[usize], &mut [f64]),
) -> Result<Association, SolverError> {
    if track_indices.is_empty() || detection_indices.is_empty() {
        return Ok(Association::unmatched(track_indices, detection_indices));
    }
    let clipped = max_distance + 1e-5;
    let (rows, cols) = (track_indices.len(), detection_indices.len());
    check_matrix_size(rows, cols)?;
    let costs = &mut workspace.costs;
    costs.clear();
    costs.resize(rows * cols, clipped);
    for (r, (&track, row)) in track_indices.iter().zip(costs.chunks_exact_mut(cols)).enumerate() {
        fill_row(r, track, detection_indices, row);
    }
    // Every cost is a finite number <= max_distance + 1e-5 (NaN was gated above).
    let pairs = workspace.solve(solver, rows, cols);
    let costs = &workspace.costs;
    let (row_used, col_used) = (&mut workspace.row_used, &mut workspace.col_used);
    row_used.clear();
    row_used.resize(rows, false);
    col_used.clear();
    col_used.resize(cols, false);
    for &(r, c) in &pairs {
        row_used[r] = true;
        col_used[c] = true;
    }
    let mut result = Association {
        matches: Vec::with_capacity(pairs.len()),
        unmatched_tracks: (0..rows).filter(|&r| !row_used[r]).map(|r| track_indices[r]).collect(),
        unmatched_detections: (0..cols).filter(|&c| !col_used[c]).map(|c| detection_indices[c]).collect(),
    };
    for (r, c) in pairs {
        let (track, detection) = (track_indices[r], detection_indices[c]);
        if costs[r * cols + c] > max_distance {
            result.unmatched_tracks.push(track);
            result.unmatched_detections.push(detection);
        } else {
            result.matches.push((track, detection));
        }
    }
    Ok(result)
}

/// The matching cascade: for `level` in `0..depth`, the tracks of `track_indices` with
/// `time_since_update == 1 + level` (taken from `time_since_update(track)`) are matched
/// against the still unmatched detections (`detection_indices` at first). Unmatched tracks
/// come back in the order of CPython's `set(track_indices) - set(matched)`, which the
/// overlap stage's rows follow. The costs come a row at a time, as in
/// [`min_cost_matching_rows`].
#[allow(clippy::too_many_arguments)]
pub fn matching_cascade(
    workspace: &mut Workspace,
    solver: SolverKind,
    max_distance: f64,
    depth: u32,
    track_indices: &[usize],
    detection_indices: &[usize],
    time_since_update: impl Fn(usize) -> u32,
    mut fill_row: impl FnMut(usize, usize, &[usize], &mut [f64]),
) -> Result<Association, SolverError> {
    let mut unmatched_detections: Vec<usize> = detection_indices.to_vec();
    let mut matches = Vec::new();
    // Level `l` holds the tracks with time_since_update == 1 + l. Only the levels some track
    // is at are visited (the others are empty and match nothing), in increasing order, each
    // with its tracks in `track_indices` order: the cost depends on the tracks, not on
    // `depth` or `max_age`.
    let mut by_level: Vec<(u32, usize)> = track_indices
        .iter()
        .map(|&k| (time_since_update(k), k))
        .filter(|&(age, _)| (1..=depth).contains(&age))
        .collect();
    by_level.sort_by_key(|&(age, _)| age); // stable: list order within a level
    let mut level_tracks: Vec<usize> = Vec::new();
    for group in by_level.chunk_by(|a, b| a.0 == b.0) {
        if unmatched_detections.is_empty() {
            break;
        }
        level_tracks.clear();
        level_tracks.extend(group.iter().map(|&(_, k)| k));
        let step = min_cost_matching_rows(
            workspace,
            solver,
            max_distance,
            &level_tracks,
            &unmatched_detections,
            &mut fill_row,
        )?;
        matches.extend(step.matches);
        unmatched_detections = step.unmatched_detections;
    }
    // `list(set(track_indices) - set(matched tracks))`, in CPython's iteration order.
    let matched: Vec<usize> = matches.iter().map(|&(t, _)| t).collect();
    let unmatched_tracks = set_difference_order(track_indices, &matched);
    Ok(Association { matches, unmatched_tracks, unmatched_detections })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unmatched_order_is_free_columns_then_rejected_pairs() {
        // 2 tracks x 3 detections: track 10 takes det 0 (cheap), track 11's best is det 2
        // but over the gate.
        let costs = [[0.1, 0.9, 0.95], [0.8, 0.9, 0.85]];
        let mut ws = Workspace::new();
        let m =
            min_cost_matching(&mut ws, SolverKind::Scipy, 0.7, &[10, 11], &[0, 1, 2], |t, d| Some(costs[t - 10][d]))
                .unwrap();
        assert_eq!(m.matches, vec![(10, 0)]);
        assert_eq!(m.unmatched_tracks, vec![11]);
        // Column 1 or 2 is free, the other was assigned to track 11 and rejected.
        assert_eq!(m.unmatched_detections.len(), 2);
        let rejected = *m.unmatched_detections.last().unwrap();
        assert!(rejected == 1 || rejected == 2);
    }

    #[test]
    fn gated_pairs_are_never_matched() {
        let mut ws = Workspace::new();
        let m = min_cost_matching(&mut ws, SolverKind::Scipy, 0.2, &[0], &[0], |_, _| None).unwrap();
        assert!(m.matches.is_empty());
        assert_eq!((m.unmatched_tracks, m.unmatched_detections), (vec![0], vec![0]));
        let m = min_cost_matching(&mut ws, SolverKind::Scipy, 0.2, &[], &[3, 4], |_, _| Some(0.0)).unwrap();
        assert_eq!(m.unmatched_detections, vec![3, 4]);
    }

    #[test]
    fn every_solver_finds_the_unique_optimum() {
        let costs = [[0.1, 0.5, 0.6], [0.5, 0.2, 0.6]];
        for solver in [SolverKind::Scipy, SolverKind::Lapjv, SolverKind::Munkres] {
            let mut ws = Workspace::new();
            let m = min_cost_matching(&mut ws, solver, 0.7, &[0, 1], &[0, 1, 2], |t, d| Some(costs[t][d])).unwrap();
            assert_eq!(m.matches, vec![(0, 0), (1, 1)], "{solver:?}");
            assert_eq!(m.unmatched_detections, vec![2], "{solver:?}");
        }
    }

    #[test]
    fn cascade_prefers_recently_seen_tracks() {
        // Track 0 unseen for 3 frames, track 1 for 1 frame; both fit detection 0 equally.
        let tsu = [3, 1];
        let mut ws = Workspace::new();
        let m = matching_cascade(
            &mut ws,
            SolverKind::Scipy,
            0.2,
            30,
            &[0, 1],
            &[0],
            |k| tsu[k],
            |_, _, _, row| row.fill(0.1),
        )
        .unwrap();
        assert_eq!(m.matches, vec![(1, 0)]);
        assert_eq!(m.unmatched_tracks, vec![0]);
        assert!(m.unmatched_detections.is_empty());
    }

    #[test]
    fn cascade_visits_only_the_levels_tracks_are_at() {
        // Ages 7, 1, 5000, 7 with an unbounded depth: three matrices, youngest first, list
        // order inside a level; no loop over the empty levels in between.
        let tsu = [7, 1, 5000, 7];
        let mut levels = Vec::new();
        let mut ws = Workspace::new();
        let m = matching_cascade(
            &mut ws,
            SolverKind::Scipy,
            0.2,
            u32::MAX,
            &[0, 1, 2, 3],
            &[0, 1, 2, 3, 4],
            |k| tsu[k],
            |r, t, dets, row| {
                if r == 0 {
                    levels.push(Vec::new());
                }
                levels.last_mut().unwrap().push(t);
                // Track k fits detection k only.
                if let Some(c) = dets.iter().position(|&d| d == t) {
                    row[c] = 0.1;
                }
            },
        )
        .unwrap();
        assert_eq!(levels, vec![vec![1], vec![0, 3], vec![2]]);
        assert_eq!(m.matches, vec![(1, 1), (0, 0), (3, 3), (2, 2)]);
        // Depth 7 leaves the track of age 5000 out.
        let m = matching_cascade(
            &mut ws,
            SolverKind::Scipy,
            0.2,
            7,
            &[0, 1, 2, 3],
            &[0, 1, 2, 3],
            |k| tsu[k],
            |_, t, dets, row| {
                if let Some(c) = dets.iter().position(|&d| d == t) {
                    row[c] = 0.1;
                }
            },
        )
        .unwrap();
        assert_eq!(m.matches.len(), 3);
    }

    #[test]
    fn a_matrix_over_the_limit_fails_instead_of_allocating() {
        let mut ws = Workspace::new();
        let tracks: Vec<usize> = (0..10_000).collect();
        let detections: Vec<usize> = (0..10_000).collect();
        let error = min_cost_matching(&mut ws, SolverKind::Scipy, 0.7, &tracks, &detections, |_, _| Some(0.1));
        let failure = error.unwrap_err().to_string();
        assert!(
            failure.contains("10000 x 10000 cost matrix (0.7 GiB) exceeds the limit of 67108864 entries"),
            "{failure}"
        );
    }
}
