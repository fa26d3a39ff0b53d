//! SVG plots drawn with `plotters` (its SVG backend): grouped bars of HOTA, MOTA and IDF1
//! per tracker ([`bars`]), HOTA, DetA and AssA against the localisation threshold alpha
//! ([`alpha`], TrackEval's curves), and the identity timeline of one tracker on one
//! sequence ([`timeline`]).

use crate::error::ReportError;
use mottrack_eval::events::SequenceEvents;
use mottrack_eval::hota::{self, PerAlpha};
use mottrack_eval::{Evaluation, Metrics};

type Result<T> = std::result::Result<T, ReportError>;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Colours of the trackers (Okabe-Ito, safe for colour-blind readers).
const TRACKER_COLOURS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(120, 120, 120),
];

/// Colours of tracker ids on the timeline (20 distinct hues; consecutive ids differ).
const ID_COLOURS: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(174, 199, 232),
    RGBColor(255, 187, 120),
    RGBColor(152, 223, 138),
    RGBColor(255, 152, 150),
    RGBColor(197, 176, 213),
    RGBColor(196, 156, 148),
    RGBColor(247, 182, 210),
    RGBColor(219, 219, 141),
    RGBColor(158, 218, 229),
    RGBColor(57, 59, 121),
    RGBColor(99, 121, 57),
];

const FONT: &str = "sans-serif";
const INK: RGBColor = RGBColor(34, 34, 34);
const GRID: RGBColor = RGBColor(225, 225, 225);

/// The colour of the `k`-th tracker.
pub(crate) fn tracker_colour(k: usize) -> RGBColor {
    TRACKER_COLOURS[k % TRACKER_COLOURS.len()]
}

/// `#rrggbb` of a colour (for the HTML legend).
pub(crate) fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

fn id_colour(id: i64) -> RGBColor {
    // A multiplicative hash keeps neighbouring ids apart in the palette.
    let h = (id as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 59;
    ID_COLOURS[(h as usize + id.rem_euclid(20) as usize) % ID_COLOURS.len()]
}

fn plot_error<E: std::error::Error + Send + Sync + 'static>(e: E) -> ReportError {
    ReportError::Plot(Box::new(e))
}

/// A one-line legend centred in `area`: a swatch (or a line) in each tracker's colour and
/// its name.
fn legend(area: &DrawingArea<SVGBackend<'_>, Shift>, names: &[&str], line: bool) -> Result<()> {
    let font = (FONT, 13).into_font().color(&INK);
    let widths: Vec<i32> =
        names.iter().map(|n| area.estimate_text_size(n, &font).map_or(8 * n.len() as i32, |(w, _)| w as i32)).collect();
    let total: i32 = widths.iter().map(|w| w + 40).sum::<i32>() - 20;
    let (w, h) = area.dim_in_pixel();
    let mut x = (w as i32 - total).max(0) / 2;
    let y = h as i32 / 2;
    for (k, (name, width)) in names.iter().zip(widths).enumerate() {
        let colour = tracker_colour(k);
        if line {
            area.draw(&PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(3))).map_err(plot_error)?;
        } else {
            area.draw(&Rectangle::new([(x + 2, y - 6), (x + 14, y + 6)], colour.filled())).map_err(plot_error)?;
        }
        let style = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(name.to_string(), (x + 21, y), style)).map_err(plot_error)?;
        x += width + 40;
    }
    Ok(())
}

/// The metrics of each tracker on `sequence` (`None`: all sequences combined).
fn per_tracker<'a>(evaluation: &'a Evaluation, sequence: Option<&str>) -> Result<Vec<(&'a str, &'a Metrics)>> {
    evaluation
        .trackers
        .iter()
        .map(|t| {
            let metrics = match sequence {
                None => &t.combined,
                Some(name) => {
                    &t.sequences
                        .iter()
                        .find(|s| s.name == name)
                        .ok_or_else(|| ReportError::UnknownSequence {
                            sequence: name.to_string(),
                            tracker: t.name.clone(),
                        })?
                        .metrics
                }
            };
            Ok((t.name.as_str(), metrics))
        })
        .collect()
}

fn title(evaluation: &Evaluation, sequence: Option<&str>) -> String {
    match (sequence, &evaluation.coverage) {
        (Some(name), _) => name.to_string(),
        (None, Some(coverage)) => format!("{coverage} combined"),
        (None, None) => "all sequences combined".to_string(),
    }
}

/// Grouped bars of HOTA, MOTA and IDF1 (in %), one bar per tracker in each group, on
/// `sequence` (`None`: combined). Needs the HOTA, CLEAR and Identity metrics.
pub fn bars(evaluation: &Evaluation, sequence: Option<&str>) -> Result<String> {
    let trackers = per_tracker(evaluation, sequence)?;
    let mut groups: Vec<(&str, Vec<f64>)> = Vec::new();
    for (name, pick) in [("HOTA", 0), ("MOTA", 1), ("IDF1", 2)] {
        let mut values = Vec::new();
        for (tracker, m) in &trackers {
            let value = match pick {
                0 => m.hota.as_ref().map(|h| hota::mean(&h.finalize().hota)),
                1 => m.clear.map(|c| c.finalize().mota),
                _ => m.identity.map(|i| i.finalize().idf1),
            };
            values.push(
                100.0 * value.ok_or_else(|| ReportError::NotComputed { metric: name, tracker: tracker.to_string() })?,
            );
        }
        groups.push((name, values));
    }
    let n = trackers.len().max(1);
    let slots = groups.len() * (n + 1) - 1;
    let low = groups.iter().flat_map(|(_, v)| v).fold(0.0f64, |a, &b| a.min(b));
    let low = if low < 0.0 { (low / 10.0).floor() * 10.0 } else { 0.0 };
    let (width, height) = (440u32, 360u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root
            .titled(&format!("HOTA, MOTA, IDF1: {}", title(evaluation, sequence)), (FONT, 19).into_font().color(&INK))
            .map_err(plot_error)?;
        let (strip, root) = root.split_vertically(26);
        legend(&strip, &trackers.iter().map(|(n, _)| *n).collect::<Vec<_>>(), false)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .margin_top(4)
            .x_label_area_size(36)
            .y_label_area_size(52)
            .build_cartesian_2d((0..slots as i32).into_segmented(), low..100.0)
            .map_err(plot_error)?;
        let names: Vec<&str> = groups.iter().map(|(n, _)| *n).collect();
        let middle = (n as i32 - 1) / 2;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .x_labels(slots + 1)
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(s) if s % (n as i32 + 1) == middle => {
                    names.get((s / (n as i32 + 1)) as usize).map_or(String::new(), |n| n.to_string())
                }
                _ => String::new(),
            })
            .y_desc("score (%)")
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style((FONT, 14).into_font().color(&INK))
            .axis_desc_style((FONT, 14).into_font().color(&INK))
            .draw()
            .map_err(plot_error)?;
        for (k, _) in trackers.iter().enumerate() {
            let colour = tracker_colour(k);
            let bars = groups.iter().enumerate().map(move |(g, (_, values))| {
                let slot = (g * (n + 1) + k) as i32;
                Rectangle::new(
                    [(SegmentValue::Exact(slot), 0.0), (SegmentValue::Exact(slot + 1), values[k])],
                    colour.filled(),
                )
            });
            chart.draw_series(bars).map_err(plot_error)?;
            let labels = groups.iter().enumerate().map(move |(g, (_, values))| {
                let slot = (g * (n + 1) + k) as i32;
                let anchor = if values[k] >= 0.0 { VPos::Bottom } else { VPos::Top };
                Text::new(
                    format!("{:.1}", values[k]),
                    (SegmentValue::CenterOf(slot), values[k]),
                    (FONT, 11).into_font().color(&INK).pos(Pos::new(HPos::Center, anchor)),
                )
            });
            chart.draw_series(labels).map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// HOTA, DetA and AssA (in %) against alpha, one line per tracker, in three panels, on
/// `sequence` (`None`: combined). Needs the HOTA metrics.
pub fn alpha(evaluation: &Evaluation, sequence: Option<&str>) -> Result<String> {
    let trackers = per_tracker(evaluation, sequence)?;
    let mut curves: Vec<(&str, [PerAlpha; 3])> = Vec::new();
    for (tracker, m) in &trackers {
        let h =
            m.hota.as_ref().ok_or_else(|| ReportError::NotComputed { metric: "HOTA", tracker: tracker.to_string() })?;
        let s = h.finalize();
        curves.push((tracker, [s.hota, s.det_a, s.ass_a]));
    }
    let alphas = hota::alphas();
    let (width, height) = (820u32, 360u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root
            .titled(
                &format!("HOTA, DetA, AssA against the localisation threshold α: {}", title(evaluation, sequence)),
                (FONT, 18).into_font().color(&INK),
            )
            .map_err(plot_error)?;
        let (strip, root) = root.split_vertically(24);
        legend(&strip, &curves.iter().map(|(n, _)| *n).collect::<Vec<_>>(), true)?;
        let panels: Vec<DrawingArea<SVGBackend<'_>, Shift>> = root.split_evenly((1, 3));
        for (p, (panel, name)) in panels.iter().zip(["HOTA", "DetA", "AssA"]).enumerate() {
            let mut chart = ChartBuilder::on(panel)
                .caption(name, (FONT, 15).into_font().color(&INK))
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(44)
                .build_cartesian_2d(0.0..1.0, 0.0..100.0)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .bold_line_style(GRID)
                .light_line_style(WHITE)
                .x_labels(6)
                .y_labels(6)
                .x_desc("α")
                .y_desc(if p == 0 { "score (%)" } else { "" })
                .y_label_formatter(&|y| format!("{y:.0}"))
                .x_label_formatter(&|x| format!("{x:.1}"))
                .label_style((FONT, 12).into_font().color(&INK))
                .axis_desc_style((FONT, 13).into_font().color(&INK))
                .draw()
                .map_err(plot_error)?;
            for (k, (_, values)) in curves.iter().enumerate() {
                let colour = tracker_colour(k);
                let points: Vec<(f64, f64)> =
                    alphas.iter().zip(values[p].iter()).map(|(&a, &v)| (a, 100.0 * v)).collect();
                chart.draw_series(LineSeries::new(points.clone(), colour.stroke_width(2))).map_err(plot_error)?;
                chart
                    .draw_series(points.iter().map(|&point| Circle::new(point, 2, colour.filled())))
                    .map_err(plot_error)?;
            }
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Where an identity switch is drawn on a [`TimelinePlot`], as fractions of its width and
/// height (for links that point at it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Mark {
    pub frame: u32,
    pub gt_id: i64,
    /// Horizontal position, 0..1 of the width.
    pub x: f64,
    /// Vertical position, 0..1 of the height.
    pub y: f64,
}

/// An identity timeline and where its switches are.
#[derive(Debug, Clone, PartialEq)]
pub struct TimelinePlot {
    pub svg: String,
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// One per identity switch.
    pub(crate) marks: Vec<Mark>,
}

/// Least pixels per gt row on the timeline (long sequences; short ones get taller rows).
const ROW_HEIGHT: u32 = 7;

/// The identity timeline of `tracker` on one sequence: frames on x, one row per gt id
/// (sorted by id, top to bottom); a bar coloured by the tracker id that covers the gt in
/// those frames, a thin grey line where the gt is present but unmatched, nothing where it
/// is absent; each identity switch a black tick with a triangle above it.
pub fn timeline(events: &SequenceEvents, tracker: &str) -> Result<TimelinePlot> {
    let rows = events.timeline.len();
    if rows == 0 {
        return Err(ReportError::NothingToDraw { sequence: events.sequence.clone() });
    }
    let frames = events.frames.max(1) as f64;
    let row_height = (480 / rows as u32).clamp(ROW_HEIGHT, 22);
    let (width, height) = (1200u32, 110 + row_height * rows as u32);
    let row_of = |gt: i64| events.timeline.iter().position(|r| r.gt_id == gt);
    // Row r (0 = top) is drawn at y = rows - 1 - r, so that integer ticks are rows.
    let y_of = |r: usize| (rows - 1 - r) as f64;
    let mut marks = Vec::new();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{} · {tracker}: identity timeline (colour = tracker id, ▲ = identity switch, grey line = missed)",
                    events.sequence
                ),
                (FONT, 16).into_font().color(&INK),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.5..frames + 0.5, -0.5..rows as f64 - 0.5)
            .map_err(plot_error)?;
        let ids: Vec<i64> = events.timeline.iter().map(|r| r.gt_id).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .x_labels(12)
            .y_labels(rows.clamp(2, 40))
            .y_label_formatter(&|y| {
                let r = rows as f64 - 1.0 - y;
                if (r - r.round()).abs() < 0.01 && r >= -0.01 {
                    ids.get(r.round().max(0.0) as usize).map_or(String::new(), |id| id.to_string())
                } else {
                    String::new()
                }
            })
            .x_label_formatter(&|x| format!("{x:.0}"))
            .x_desc("frame")
            .y_desc("gt id")
            .label_style((FONT, 12).into_font().color(&INK))
            .axis_desc_style((FONT, 13).into_font().color(&INK))
            .draw()
            .map_err(plot_error)?;
        let missed = RGBColor(170, 170, 170);
        for (r, row) in events.timeline.iter().enumerate() {
            let y = y_of(r);
            let shapes = row.spans.iter().map(move |span| {
                let (x0, x1) = (span.first as f64 - 0.5, span.last as f64 + 0.5);
                match span.tracker_id {
                    Some(id) => Rectangle::new([(x0, y - 0.38), (x1, y + 0.38)], id_colour(id).filled()),
                    None => Rectangle::new([(x0, y - 0.06), (x1, y + 0.06)], missed.filled()),
                }
            });
            chart.draw_series(shapes).map_err(plot_error)?;
        }
        let switches: Vec<(u32, i64, usize)> =
            events.switches().filter_map(|e| Some((e.frame, e.gt_id?, row_of(e.gt_id?)?))).collect();
        chart
            .draw_series(switches.iter().map(|&(frame, _, r)| {
                let y = y_of(r);
                PathElement::new(vec![(frame as f64, y - 0.5), (frame as f64, y + 0.5)], BLACK.stroke_width(1))
            }))
            .map_err(plot_error)?;
        chart
            .draw_series(
                switches
                    .iter()
                    .map(|&(frame, _, r)| TriangleMarker::new((frame as f64, y_of(r) + 0.75), 3, BLACK.filled())),
            )
            .map_err(plot_error)?;
        for &(frame, gt_id, r) in &switches {
            let (px, py) = chart.backend_coord(&(frame as f64, y_of(r)));
            marks.push(Mark { frame, gt_id, x: px as f64 / width as f64, y: py as f64 / height as f64 });
        }
        root.present().map_err(plot_error)?;
    }
    Ok(TimelinePlot { svg, width, height, marks })
}

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_core::geometry::Tlwh;
    use mottrack_eval::clear::ClearCounts;
    use mottrack_eval::events::{Event, EventKind, Span, TimelineRow};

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
}
