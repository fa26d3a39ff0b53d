use super::*;
use mottrack_core::geometry::Tlwh;
use mottrack_eval::clear::ClearCounts;
use mottrack_eval::events::{Event, EventKind, TimelineRow};

#[test]
fn the_timeline_marks_each_switch_inside_the_plot() {
    let row = |gt, spans| TimelineRow { gt_id: gt, spans };
    let events = SequenceEvents {
        sequence: "S".into(),
        frames: 100,
        events: vec![Event {
            kind: EventKind::IdSwitch,
            frame: 60,
            gt_id: Some(4),
            tracker_id: Some(2),
            previous_id: Some(1),
            since_last_match: Some(11),
            unmatched_between: Some(true),
            gap: None,
            tlwh: Tlwh { x: 0.0, y: 0.0, w: 1.0, h: 1.0 },
        }],
        timeline: vec![
            row(
                4,
                vec![
                    Span { first: 1, last: 49, tracker_id: Some(1) },
                    Span { first: 50, last: 59, tracker_id: None },
                    Span { first: 60, last: 100, tracker_id: Some(2) },
                ],
            ),
            row(9, vec![Span { first: 10, last: 20, tracker_id: Some(3) }]),
        ],
        clear: ClearCounts::default(),
    };
    let plot = timeline(&events, "t").unwrap();
    assert!(plot.svg.starts_with("<svg"), "{}", &plot.svg[..100]);
    assert!(plot.svg.matches("<polygon").count() + plot.svg.matches("<path").count() > 0);
    assert_eq!(plot.marks.len(), 1);
    let m = plot.marks[0];
    // Frame 60 of 100, right of the 58 px of margin and labels; gt 4 is the top row of two.
    assert!(m.x > 0.55 && m.x < 0.65 && m.y > 0.0 && m.y < 0.5, "{m:?}");
    assert_ne!(id_colour(1), id_colour(2));
}

fn span(first: u32, last: u32, id: Option<i64>) -> Span {
    Span { first, last, tracker_id: id }
}

#[test]
fn columns_take_the_state_covering_most_frames_and_merge_neighbours() {
    let spans = [span(1, 3, Some(1)), span(4, 4, Some(2)), span(5, 8, Some(1)), span(20, 21, None)];
    assert_eq!(columns(&spans, 30, 1), vec![(1, 3, Some(1)), (4, 4, Some(2)), (5, 8, Some(1)), (20, 21, None)]);
    // Four frames a column: 1-4 is mostly id 1, 5-8 id 1 (merged), 9-16 empty, 17-20 and 21-24 missed.
    assert_eq!(columns(&spans, 30, 4), vec![(1, 8, Some(1)), (17, 24, None)]);
}

/// A gt row whose tracker id changes every frame (a flickering tracker).
fn flickering(frames: u32, rows: usize) -> SequenceEvents {
    let timeline = (0..rows as i64)
        .map(|gt| TimelineRow {
            gt_id: gt,
            spans: (1..=frames).map(|f| span(f, f, Some(gt * 10_000 + f as i64))).collect(),
        })
        .collect();
    let switch = |gt: i64, frame: u32| Event {
        kind: EventKind::IdSwitch,
        frame,
        gt_id: Some(gt),
        tracker_id: Some(gt * 10_000 + frame as i64),
        previous_id: Some(gt * 10_000 + frame as i64 - 1),
        since_last_match: Some(1),
        unmatched_between: Some(false),
        gap: None,
        tlwh: Tlwh { x: 0.0, y: 0.0, w: 1.0, h: 1.0 },
    };
    SequenceEvents {
        sequence: "S".into(),
        frames,
        events: (0..rows as i64).flat_map(|gt| (2..=frames).map(move |f| switch(gt, f))).collect(),
        timeline,
        clear: ClearCounts::default(),
    }
}

#[test]
fn a_flickering_timeline_is_bounded_by_its_pixels_not_its_boxes() {
    let small = timeline(&flickering(1000, 100), "t").unwrap();
    let large = timeline(&flickering(8000, 400), "t").unwrap();
    assert_eq!(small.rows, (100, 100));
    assert_eq!(large.rows, (MAX_ROWS, 400));
    assert!(small.frames_per_column > 1 && large.frames_per_column > small.frames_per_column);
    for plot in [&small, &large] {
        let rects = plot.svg.matches("<rect").count() as u64;
        assert!(rects <= MAX_BARS as u64 + 100, "{rects} rects");
        // A switch in every frame of every row: one band per row, not one tick per switch.
        assert!(plot.svg.matches("<polygon").count() <= MAX_ROWS + 10);
        assert!(plot.svg.len() < 1_000_000, "{} bytes", plot.svg.len());
    }
}

#[test]
fn every_tracker_has_its_own_colour_in_the_legends_beyond_ten() {
    // Distinct well past where 8-bit hues a golden angle apart meet (about 1270 trackers),
    // and the same whatever order they are asked for in.
    // Asked last first, each tracker gets the colour a fresh assignment of all 3000 gives it,
    // and a shorter fresh assignment gives a prefix of it.
    let fresh: Vec<String> = colour::fresh_colours(3000).into_iter().map(hex).collect();
    let mut colours = vec![String::new(); 3000];
    for k in (0..3000).rev() {
        colours[k] = hex(tracker_colour(k));
    }
    assert_eq!(colours, fresh);
    let shorter: Vec<String> = colour::fresh_colours(1500).into_iter().map(hex).collect();
    assert_eq!(shorter[..], fresh[..1500]);
    let mut unique = colours.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), colours.len(), "{colours:?}");
    assert_eq!(hex(tracker_colour(0)), "#0072b2");
    assert_eq!(hex(hsl(0.0, 1.0, 0.5)), "#ff0000");
    assert_eq!(hex(hsl(240.0, 1.0, 0.5)), "#0000ff");
    // Every one of 14 trackers is drawn in its own colour in a legend.
    let names: Vec<String> = (0..14).map(|k| format!("tracker-{k}")).collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1400, 80)).into_drawing_area();
        legend(&root, &names, false).unwrap();
        root.present().unwrap();
    }
    let fills: Vec<&str> = svg.split("fill=\"").skip(1).filter_map(|rest| rest.split('"').next()).collect();
    for k in 0..14 {
        let colour = hex(tracker_colour(k)).to_uppercase();
        assert!(fills.iter().any(|f| f.eq_ignore_ascii_case(&colour)), "{colour} not among {fills:?}");
    }
}
