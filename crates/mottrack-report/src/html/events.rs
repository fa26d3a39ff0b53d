//! The page's "Top identity-switch events": switches fixed or introduced against the
//! baseline (or, with one tracker, its switches), one row per switch however many trackers
//! it concerns, listing them, longest time since the gt was last matched first.

use crate::compare::Comparison;
use mottrack_eval::events::Event;

/// At most this many rows in the top identity-switch table.
pub(super) const TOP_EVENTS: usize = 25;

/// What a row says a tracker did with the switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Change {
    /// A baseline switch this tracker does not make.
    Fixed,
    /// A switch of this tracker the baseline does not make.
    Introduced,
    /// A switch (no baseline to compare with).
    Switch,
}

/// One switch of one sequence, and every tracker it concerns: `(tracker, its timeline's
/// tracker, the event on that timeline, change)`.
pub(super) struct TopEvent<'a> {
    pub sequence: &'a str,
    pub frame: u32,
    pub gt_id: Option<i64>,
    pub since_last_match: u32,
    pub concerns: Vec<(&'a str, &'a str, &'a Event, Change)>,
}

/// The rows of the table: every (sequence, gt id, frame) once, the longest time since the
/// last match first (ties: sequence, frame, gt id), at most [`TOP_EVENTS`].
pub(super) fn top_events(c: &Comparison) -> Vec<TopEvent<'_>> {
    // (sequence, gt, frame) -> concerns, in the order met.
    let mut found: Vec<TopEvent<'_>> = Vec::new();
    let mut index: std::collections::HashMap<(&str, Option<i64>, u32), usize> = std::collections::HashMap::new();
    let mut rows: Vec<(&str, &Event, &str, &str, Change)> = Vec::new();
    if c.diffs.is_empty() {
        for t in &c.events.trackers {
            for s in &t.sequences {
                rows.extend(
                    s.switches().map(|e| (s.sequence.as_str(), e, t.name.as_str(), t.name.as_str(), Change::Switch)),
                );
            }
        }
    }
    for d in &c.diffs {
        for s in &d.sequences {
            for e in &s.fixed {
                rows.push((s.sequence.as_str(), e, d.tracker.as_str(), c.baseline.as_str(), Change::Fixed));
            }
            for e in &s.introduced {
                rows.push((s.sequence.as_str(), e, d.tracker.as_str(), d.tracker.as_str(), Change::Introduced));
            }
        }
    }
    for (sequence, e, who, timeline, change) in rows {
        let key = (sequence, e.gt_id, e.frame);
        let at = *index.entry(key).or_insert_with(|| {
            found.push(TopEvent {
                sequence,
                frame: e.frame,
                gt_id: e.gt_id,
                since_last_match: e.since_last_match.unwrap_or(0),
                concerns: Vec::new(),
            });
            found.len() - 1
        });
        let row = &mut found[at];
        row.since_last_match = row.since_last_match.max(e.since_last_match.unwrap_or(0));
        row.concerns.push((who, timeline, e, change));
    }
    found.sort_by(|a, b| {
        b.since_last_match
            .cmp(&a.since_last_match)
            .then(a.sequence.cmp(b.sequence))
            .then(a.frame.cmp(&b.frame))
            .then(a.gt_id.cmp(&b.gt_id))
    });
    found.truncate(TOP_EVENTS);
    found
}
