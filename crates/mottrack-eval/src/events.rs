//! The error events behind the CLEAR counts (`mottrack explain`): every identity switch,
//! fragmentation, false positive and missed target, with its frame, ids and box, and the
//! identity timeline of each gt id.
//!
//! Nothing here matches boxes: the events are what [`clear::evaluate_with`] decides, frame by
//! frame, on the same preprocessed [`Sequence`] (distractors removed, only scored gt), told to
//! a [`ClearSink`]. So the events of a sequence add up exactly to its IDSW, Frag, CLR_FP and
//! CLR_FN, and [`SequenceEvents::clear`] holds the counts of that very pass.
//!
//! Ids are the file's own ids (not TrackEval's relabelled ones); frames are 1-based.

use crate::clear::{self, ClearCounts, ClearSink};
use crate::error::MatchError;
use crate::evaluation::BenchmarkSource;
use crate::ground_truth::GroundTruth;
use crate::matching::Matcher;
use crate::sequence::{Frame, Sequence};
use mottrack_core::geometry::Tlwh;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::parse::FrameTable;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EventKind {
    /// Identity switch: a gt is matched to another tracker id than at its last match.
    IdSwitch,
    /// Fragmentation: a gt's tracked run resumes after it was not matched.
    Fragmentation,
    /// False positive: a tracker box matched to no gt.
    FalsePositive,
    /// Missed target (false negative): a gt box matched to no tracker box.
    FalseNegative,
}

impl mottrack_core::named::Named for EventKind {
    const NAMES: &'static [(Self, &'static str)] = &[
        (EventKind::IdSwitch, "idsw"),
        (EventKind::Fragmentation, "frag"),
        (EventKind::FalsePositive, "fp"),
        (EventKind::FalseNegative, "fn"),
    ];
}

impl EventKind {
    /// Every kind, in report order.
    pub const ALL: [EventKind; 4] =
        [EventKind::IdSwitch, EventKind::Fragmentation, EventKind::FalsePositive, EventKind::FalseNegative];

    /// The short name (`idsw`, `frag`, `fp`, `fn`).
    pub fn name(self) -> &'static str {
        match self {
            EventKind::IdSwitch => "idsw",
            EventKind::Fragmentation => "frag",
            EventKind::FalsePositive => "fp",
            EventKind::FalseNegative => "fn",
        }
    }
}

/// One error event. Fields that do not apply to its kind are `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub kind: EventKind,
    /// Frame (1-based, as in the files).
    pub frame: u32,
    /// The gt id (all kinds but FP).
    pub gt_id: Option<i64>,
    /// The tracker id: the new one of a switch, the box's own of an FP, the one the run
    /// resumed with of a Frag.
    pub tracker_id: Option<i64>,
    /// IDSW: the tracker id of the gt's last match.
    pub previous_id: Option<i64>,
    /// IDSW and Frag: frames since the gt was last matched (1 = it was matched in the
    /// previous frame).
    pub since_last_match: Option<u32>,
    /// IDSW: whether the gt was present but unmatched in some frame since its last match
    /// (an occlusion or a miss), rather than taken over directly.
    pub unmatched_between: Option<bool>,
    /// Frag: frames between the gt's last match and the resumed run.
    pub gap: Option<u32>,
    /// The box: the gt's (IDSW, Frag, FN) or the tracker's (FP).
    pub tlwh: Tlwh,
}

/// One stretch of a gt id's identity timeline: consecutive frames in which it is present
/// and matched to the same tracker id (or unmatched).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// First frame (1-based).
    pub first: u32,
    /// Last frame (inclusive).
    pub last: u32,
    /// The covering tracker id; `None`: present but unmatched (a missed target).
    pub tracker_id: Option<i64>,
}

/// The identity timeline of one gt id.
#[derive(Debug, Clone, PartialEq)]
pub struct TimelineRow {
    pub gt_id: i64,
    /// Its spans in frame order; frames in no span are frames where the gt is absent.
    pub spans: Vec<Span>,
}

/// Counts of each kind of event.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EventTotals {
    pub id_switches: u64,
    pub fragmentations: u64,
    pub false_positives: u64,
    pub false_negatives: u64,
}

impl EventTotals {
    pub fn get(&self, kind: EventKind) -> u64 {
        match kind {
            EventKind::IdSwitch => self.id_switches,
            EventKind::Fragmentation => self.fragmentations,
            EventKind::FalsePositive => self.false_positives,
            EventKind::FalseNegative => self.false_negatives,
        }
    }

    fn add(&mut self, kind: EventKind) {
        match kind {
            EventKind::IdSwitch => self.id_switches += 1,
            EventKind::Fragmentation => self.fragmentations += 1,
            EventKind::FalsePositive => self.false_positives += 1,
            EventKind::FalseNegative => self.false_negatives += 1,
        }
    }

    /// The totals of `events`.
    pub(crate) fn of<'a>(events: impl IntoIterator<Item = &'a Event>) -> Self {
        let mut totals = Self::default();
        for event in events {
            totals.add(event.kind);
        }
        totals
    }

    /// The same counts from CLEAR.
    pub fn of_clear(counts: &ClearCounts) -> Self {
        Self {
            id_switches: counts.id_switches,
            fragmentations: counts.fragmentations,
            false_positives: counts.false_positives,
            false_negatives: counts.false_negatives,
        }
    }
}

/// The events and timeline of one tracker on one sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceEvents {
    pub sequence: String,
    /// Number of frames (`seqLength`).
    pub frames: u32,
    /// Every event, in frame order (within a frame: switches, fragmentations, misses,
    /// false positives).
    pub events: Vec<Event>,
    /// One row per scored gt id, sorted by id.
    pub timeline: Vec<TimelineRow>,
    /// The CLEAR counts of the same pass.
    pub clear: ClearCounts,
}

impl SequenceEvents {
    /// Counts of the events by kind (equal to [`EventTotals::of_clear`] of `clear`).
    pub fn totals(&self) -> EventTotals {
        EventTotals::of(&self.events)
    }

    /// Per frame (1-based, every frame), the counts of its events.
    pub fn per_frame(&self) -> Vec<(u32, EventTotals)> {
        let mut out: Vec<(u32, EventTotals)> = (1..=self.frames).map(|f| (f, EventTotals::default())).collect();
        for event in &self.events {
            if let Some(slot) = out.get_mut(event.frame as usize - 1) {
                slot.1.add(event.kind);
            }
        }
        out
    }

    /// The identity switches only.
    pub fn switches(&self) -> impl Iterator<Item = &Event> {
        self.events.iter().filter(|e| e.kind == EventKind::IdSwitch)
    }
}

/// The events of one tracker, per sequence (sorted by name).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerEvents {
    pub name: String,
    pub sequences: Vec<SequenceEvents>,
}

/// The result of [`explain`](crate::explain).
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    pub benchmark: Benchmark,
    pub benchmark_source: BenchmarkSource,
    /// Per tracker, sorted by name.
    pub trackers: Vec<TrackerEvents>,
}

/// Collects the decisions of one CLEAR pass as events.
struct Collector<'a> {
    sequence: &'a Sequence,
    gt_table: &'a FrameTable,
    tracker_table: &'a FrameTable,
    /// Relabelled id to the file's id.
    gt_original: Vec<i64>,
    tracker_original: Vec<i64>,
    /// Per relabelled gt: frame index of its last match.
    last_match: Vec<Option<usize>>,
    /// Per relabelled gt: present and unmatched in some frame since its last match.
    missed_since_match: Vec<bool>,
    /// Per relabelled gt: it has had a tracked run.
    has_run: Vec<bool>,
    /// Events of the current frame (switches and fragmentations come before `frame`).
    events: Vec<Event>,
    spans: Vec<Vec<Span>>,
    matched_gt: Vec<bool>,
    matched_tracker: Vec<bool>,
}

impl<'a> Collector<'a> {
    fn new(sequence: &'a Sequence, gt_table: &'a FrameTable, tracker_table: &'a FrameTable) -> Self {
        let mut gt_original = vec![0; sequence.num_gt_ids];
        let mut tracker_original = vec![0; sequence.num_tracker_ids];
        for (t, frame) in sequence.frames().enumerate() {
            let (gt_rows, tracker_rows) = sequence.source_rows(t).expect("a prepared sequence has its source rows");
            for (&g, &row) in frame.gt_ids.iter().zip(gt_rows) {
                gt_original[g as usize] = gt_table.rows[row as usize].id;
            }
            for (&k, &row) in frame.tracker_ids.iter().zip(tracker_rows) {
                tracker_original[k as usize] = tracker_table.rows[row as usize].id;
            }
        }
        let n = sequence.num_gt_ids;
        Self {
            sequence,
            gt_table,
            tracker_table,
            gt_original,
            tracker_original,
            last_match: vec![None; n],
            missed_since_match: vec![false; n],
            has_run: vec![false; n],
            events: Vec::new(),
            spans: vec![Vec::new(); n],
            matched_gt: Vec::new(),
            matched_tracker: Vec::new(),
        }
    }

    fn rows(&self, t: usize) -> (&'a [u32], &'a [u32]) {
        self.sequence.source_rows(t).expect("a prepared sequence has its source rows")
    }

    fn gt_box(&self, t: usize, i: usize) -> Tlwh {
        self.gt_table.rows[self.rows(t).0[i] as usize].tlwh
    }

    fn tracker_box(&self, t: usize, j: usize) -> Tlwh {
        self.tracker_table.rows[self.rows(t).1[j] as usize].tlwh
    }

    fn event(kind: EventKind, t: usize, tlwh: Tlwh) -> Event {
        Event {
            kind,
            frame: t as u32 + 1,
            gt_id: None,
            tracker_id: None,
            previous_id: None,
            since_last_match: None,
            unmatched_between: None,
            gap: None,
            tlwh,
        }
    }

    fn extend_span(&mut self, g: usize, frame: u32, tracker_id: Option<i64>) {
        let spans = &mut self.spans[g];
        match spans.last_mut() {
            Some(span) if span.last + 1 == frame && span.tracker_id == tracker_id => span.last = frame,
            _ => spans.push(Span { first: frame, last: frame, tracker_id }),
        }
    }

    fn finish(self) -> (Vec<Event>, Vec<TimelineRow>) {
        let mut timeline: Vec<TimelineRow> =
            self.spans.into_iter().zip(self.gt_original).map(|(spans, gt_id)| TimelineRow { gt_id, spans }).collect();
        timeline.sort_by_key(|row| row.gt_id);
        (self.events, timeline)
    }
}

impl ClearSink for Collector<'_> {
    fn id_switch(&mut self, t: usize, frame: &Frame<'_>, i: u32, j: u32, previous: u32) {
        let g = frame.gt_ids[i as usize] as usize;
        let mut event = Self::event(EventKind::IdSwitch, t, self.gt_box(t, i as usize));
        event.gt_id = Some(self.gt_original[g]);
        event.tracker_id = Some(self.tracker_original[frame.tracker_ids[j as usize] as usize]);
        event.previous_id = Some(self.tracker_original[previous as usize]);
        event.since_last_match = self.last_match[g].map(|last| (t - last) as u32);
        event.unmatched_between = Some(self.missed_since_match[g]);
        self.events.push(event);
    }

    fn run_start(&mut self, t: usize, gt: u32) {
        let g = gt as usize;
        if std::mem::replace(&mut self.has_run[g], true) {
            let frame = self.sequence.frame(t);
            let Some(i) = frame.gt_ids.iter().position(|&id| id == gt) else { return };
            let mut event = Self::event(EventKind::Fragmentation, t, self.gt_box(t, i));
            event.gt_id = Some(self.gt_original[g]);
            event.since_last_match = self.last_match[g].map(|last| (t - last) as u32);
            event.gap = self.last_match[g].map(|last| (t - last - 1) as u32);
            self.events.push(event);
        }
    }

    fn frame(&mut self, t: usize, frame: &Frame<'_>, pairs: &[(u32, u32)]) {
        self.matched_gt.clear();
        self.matched_gt.resize(frame.gt_ids.len(), false);
        self.matched_tracker.clear();
        self.matched_tracker.resize(frame.tracker_ids.len(), false);
        let number = t as u32 + 1;
        for &(i, j) in pairs {
            self.matched_gt[i as usize] = true;
            self.matched_tracker[j as usize] = true;
            let g = frame.gt_ids[i as usize] as usize;
            let k = self.tracker_original[frame.tracker_ids[j as usize] as usize];
            if let Some(event) = self.events.iter_mut().rev().take_while(|e| e.frame == number).find(|e| {
                e.kind == EventKind::Fragmentation && e.gt_id == Some(self.gt_original[g]) && e.tracker_id.is_none()
            }) {
                event.tracker_id = Some(k);
            }
            self.last_match[g] = Some(t);
            self.missed_since_match[g] = false;
            self.extend_span(g, number, Some(k));
        }
        for (i, &g) in frame.gt_ids.iter().enumerate() {
            if self.matched_gt[i] {
                continue;
            }
            let g = g as usize;
            self.missed_since_match[g] = true;
            let mut event = Self::event(EventKind::FalseNegative, t, self.gt_box(t, i));
            event.gt_id = Some(self.gt_original[g]);
            self.events.push(event);
            self.extend_span(g, number, None);
        }
        for (j, &k) in frame.tracker_ids.iter().enumerate() {
            if self.matched_tracker[j] {
                continue;
            }
            let mut event = Self::event(EventKind::FalsePositive, t, self.tracker_box(t, j));
            event.tracker_id = Some(self.tracker_original[k as usize]);
            self.events.push(event);
        }
    }
}

/// The events of one prepared sequence (built from `gt` and `tracker`, so that it has its
/// source rows).
pub(crate) fn sequence_events(
    sequence: &Sequence,
    gt: &GroundTruth,
    tracker: &FrameTable,
    matcher: &mut Matcher,
) -> Result<SequenceEvents, MatchError> {
    let mut collector = Collector::new(sequence, gt.table(), tracker);
    let counts = clear::evaluate_with(sequence, matcher, &mut collector)?;
    let (events, timeline) = collector.finish();
    Ok(SequenceEvents {
        sequence: sequence.name.clone(),
        frames: sequence.num_timesteps() as u32,
        events,
        timeline,
        clear: counts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pair::{Workspace, prepare};
    use mottrack_data::mot::parse::{FileKind, parse};
    use std::path::Path;

    /// A sequence from gt and tracker lines (MOTChallenge text), prepared with MOT15 rules
    /// (no preprocessing).
    fn events(gt: &str, tracker: &str, frames: u32) -> SequenceEvents {
        let gt_table = parse(Path::new("gt.txt"), gt.as_bytes(), FileKind::GroundTruth, "S", frames).unwrap();
        let gt = GroundTruth::new(Path::new("gt.txt"), "S", gt_table, Benchmark::Mot15);
        let table = parse(Path::new("t.txt"), tracker.as_bytes(), FileKind::Tracker, "S", frames).unwrap();
        let mut work = Workspace::new();
        let sequence = prepare(&gt, &table, Path::new("t.txt"), &mut work).unwrap();
        sequence_events(&sequence, &gt, &table, work.matcher()).unwrap()
    }

    fn gt_line(frame: u32, id: i64, x: f64) -> String {
        format!("{frame},{id},{x},0,10,10,1,1,1\n")
    }

    fn tracker_line(frame: u32, id: i64, x: f64) -> String {
        format!("{frame},{id},{x},0,10,10,1,-1,-1,-1\n")
    }

    #[test]
    fn an_occlusion_then_a_new_id_is_a_switch_and_a_fragmentation() {
        // gt 7 tracked by 1 in frames 1-2, missed in 3-4 (tracker box elsewhere), then
        // tracked by 2 in frame 5.
        let mut gt = String::new();
        let mut tracker = String::new();
        for f in 1..=5 {
            gt += &gt_line(f, 7, 0.0);
        }
        for f in 1..=2 {
            tracker += &tracker_line(f, 1, 0.0);
        }
        for f in 3..=4 {
            tracker += &tracker_line(f, 9, 500.0);
        }
        tracker += &tracker_line(5, 2, 1.0);
        let e = events(&gt, &tracker, 5);
        assert_eq!(e.totals(), EventTotals::of_clear(&e.clear));
        assert_eq!(
            e.totals(),
            EventTotals { id_switches: 1, fragmentations: 1, false_positives: 2, false_negatives: 2 }
        );
        let switch = e.switches().next().unwrap();
        assert_eq!((switch.frame, switch.gt_id, switch.previous_id, switch.tracker_id), (5, Some(7), Some(1), Some(2)));
        assert_eq!((switch.since_last_match, switch.unmatched_between), (Some(3), Some(true)));
        let frag = e.events.iter().find(|e| e.kind == EventKind::Fragmentation).unwrap();
        assert_eq!((frag.frame, frag.gap, frag.tracker_id), (5, Some(2), Some(2)));
        let fp = e.events.iter().find(|e| e.kind == EventKind::FalsePositive).unwrap();
        assert_eq!((fp.frame, fp.tracker_id, fp.tlwh.x), (3, Some(9), 500.0));
        assert_eq!(
            e.timeline[0].spans,
            vec![
                Span { first: 1, last: 2, tracker_id: Some(1) },
                Span { first: 3, last: 4, tracker_id: None },
                Span { first: 5, last: 5, tracker_id: Some(2) },
            ]
        );
        let per_frame = e.per_frame();
        assert_eq!(per_frame.len(), 5);
        assert_eq!(per_frame[4].1.id_switches, 1);
        assert_eq!(per_frame[2].1, EventTotals { false_positives: 1, false_negatives: 1, ..Default::default() });
    }

    #[test]
    fn a_direct_takeover_is_a_switch_without_a_gap() {
        let gt = gt_line(1, 3, 0.0) + &gt_line(2, 3, 0.0);
        let tracker = tracker_line(1, 1, 0.0) + &tracker_line(2, 2, 0.0);
        let e = events(&gt, &tracker, 2);
        let switch = e.switches().next().unwrap();
        assert_eq!((switch.since_last_match, switch.unmatched_between), (Some(1), Some(false)));
        assert_eq!(e.totals().fragmentations, 0);
    }

    #[test]
    fn no_tracker_boxes_gives_one_miss_per_gt_box() {
        let gt = gt_line(1, 3, 0.0) + &gt_line(2, 3, 0.0) + &gt_line(2, 4, 50.0);
        let e = events(&gt, "", 2);
        assert_eq!(e.totals(), EventTotals { false_negatives: 3, ..Default::default() });
        assert_eq!(e.totals(), EventTotals::of_clear(&e.clear));
        assert_eq!(e.timeline.len(), 2);
    }
}
