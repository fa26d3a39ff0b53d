//! SVG plots drawn with `plotters` (its SVG backend): grouped bars of HOTA, MOTA and IDF1
//! per tracker ([`bars`]), HOTA, DetA and AssA against the localisation threshold alpha
//! ([`alpha`], TrackEval's curves), and the identity timeline of one tracker on one
//! sequence ([`timeline`]), drawn at the plot's resolution: its size is bounded by the
//! pixels it covers, not by the number of boxes.
//!
//! Names are drawn as [`mottrack_core::names::visible`] text (plotters escapes it for SVG).

use crate::error::ReportError;
use mottrack_core::names::visible;
use mottrack_eval::events::{SequenceEvents, Span};
use mottrack_eval::hota::{self, PerAlpha};
use mottrack_eval::{Evaluation, Metrics};

type Result<T> = std::result::Result<T, ReportError>;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod colour;
#[cfg(test)]
use colour::hsl;
pub(crate) use colour::tracker_colour;

/// Colours of the trackers (Okabe-Ito, safe for colour-blind readers, then three of Paul
/// Tol's muted scheme: every built-in tracker has its own).
const TRACKER_COLOURS: [RGBColor; 10] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
    RGBColor(136, 34, 85),
    RGBColor(153, 153, 51),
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

/// Height of one legend line, in pixels.
const LEGEND_LINE: u32 = 20;

/// The width of `text` at 13 px, in pixels: 8 per terminal column, a little over what
/// common sans-serif fonts take, so that entries never run into each other.
fn text_width(text: &str) -> i32 {
    8 * mottrack_core::names::display_width(text) as i32
}

/// The legend's lines for `names` in `width` pixels: each line the (index, text width) of
/// its entries, as many per line as fit.
fn legend_lines(names: &[String], width: u32) -> Vec<Vec<(usize, i32)>> {
    let mut lines: Vec<Vec<(usize, i32)>> = vec![Vec::new()];
    let mut used = 0;
    for (k, name) in names.iter().enumerate() {
        let text = text_width(name);
        let entry = text + 40;
        if used > 0 && used + entry - 20 > width as i32 - 16 {
            lines.push(Vec::new());
            used = 0;
        }
        used += entry;
        if let Some(line) = lines.last_mut() {
            line.push((k, text));
        }
    }
    lines
}

/// A legend in `area`, one line after another, each centred: a swatch (or a line) in each
/// tracker's colour and its name. Every name is drawn (wrapped, never dropped).
fn legend(area: &DrawingArea<SVGBackend<'_>, Shift>, names: &[String], line: bool) -> Result<()> {
    let font = (FONT, 13).into_font().color(&INK);
    let (w, _) = area.dim_in_pixel();
    for (row, entries) in legend_lines(names, w).iter().enumerate() {
        let total: i32 = entries.iter().map(|(_, t)| t + 40).sum::<i32>() - 20;
        let mut x = (w as i32 - total).max(0) / 2;
        let y = (LEGEND_LINE * row as u32 + LEGEND_LINE / 2 + 2) as i32;
        for &(k, width) in entries {
            let colour = tracker_colour(k);
            if line {
                area.draw(&PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(3))).map_err(plot_error)?;
            } else {
                area.draw(&Rectangle::new([(x + 2, y - 6), (x + 14, y + 6)], colour.filled())).map_err(plot_error)?;
            }
            let style = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
            area.draw(&Text::new(names[k].clone(), (x + 21, y), style)).map_err(plot_error)?;
            x += width + 40;
        }
    }
    Ok(())
}

/// The legend strip's height for `names` in `width` pixels.
fn legend_height(names: &[String], width: u32) -> u32 {
    LEGEND_LINE * legend_lines(names, width).len() as u32 + 6
}

/// The names of `trackers` as the legends draw them.
fn legend_names<T>(trackers: &[(&str, T)]) -> Vec<String> {
    trackers.iter().map(|(name, _)| visible(name)).collect()
}

/// Least pixels per bar: its value label (`100.0` at 11 px) fits above it.
const BAR_SLOT: u32 = 30;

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
        (Some(name), _) => visible(name),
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
    // Wide enough that every bar has room for its label.
    let width = 440u32.max(BAR_SLOT * slots as u32 + 90);
    let names = legend_names(&trackers);
    let strip = legend_height(&names, width);
    let height = 334 + strip;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root
            .titled(&format!("HOTA, MOTA, IDF1: {}", title(evaluation, sequence)), (FONT, 19).into_font().color(&INK))
            .map_err(plot_error)?;
        let (strip, root) = root.split_vertically(strip);
        legend(&strip, &names, false)?;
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
    let width = 820u32;
    let names = legend_names(&curves);
    let strip = legend_height(&names, width);
    let height = 336 + strip;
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
        let (strip, root) = root.split_vertically(strip);
        legend(&strip, &names, true)?;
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
    /// One per identity switch of a drawn row.
    pub(crate) marks: Vec<Mark>,
    /// The gt ids drawn, of how many (the rows with the most switches when not all fit).
    pub(crate) rows: (usize, usize),
    /// Frames per drawn column: 1 when every span is drawn as it is.
    pub(crate) frames_per_column: u32,
}

/// Least pixels per gt row on the timeline (long sequences; short ones get taller rows).
const ROW_HEIGHT: u32 = 7;
/// The most gt rows a timeline draws.
pub(crate) const MAX_ROWS: usize = 150;
/// The most bars a timeline draws: beyond, several frames share a column (twice as many
/// until the bars fit), drawn in the state that covers most of them.
const MAX_BARS: usize = 12_000;
/// Width of the timeline in pixels, and of its plot area (less the margins and labels).
const TIMELINE_WIDTH: u32 = 1200;
const PLOT_WIDTH: u64 = 1130;

/// The state of a gt in a frame: matched to a tracker id, or present but missed.
type State = Option<i64>;

/// The runs `(first, last, state)` of one row at `per` frames per column: a column takes
/// the state covering most of its frames (ties: the earliest), equal neighbours merge; with
/// `per` = 1 the spans themselves.
fn columns(spans: &[Span], frames: u32, per: u32) -> Vec<(u32, u32, State)> {
    if per <= 1 {
        return spans.iter().map(|s| (s.first, s.last, s.tracker_id)).collect();
    }
    let mut runs: Vec<(u32, u32, State)> = Vec::new();
    let mut next = 0;
    let mut column_start = 1u32;
    while column_start <= frames && next < spans.len() {
        let column_end = column_start.saturating_add(per - 1).min(frames);
        let mut cover: Vec<(State, u32)> = Vec::new();
        let mut i = next;
        while i < spans.len() && spans[i].first <= column_end {
            let s = &spans[i];
            let overlap = s.last.min(column_end).saturating_sub(s.first.max(column_start)) + 1;
            if s.last >= column_start {
                match cover.iter_mut().find(|(state, _)| *state == s.tracker_id) {
                    Some((_, n)) => *n += overlap,
                    None => cover.push((s.tracker_id, overlap)),
                }
            }
            i += 1;
        }
        // Spans ending in this column are done with.
        while next < spans.len() && spans[next].last <= column_end {
            next += 1;
        }
        let best = cover.iter().fold(None, |best: Option<(State, u32)>, &(state, n)| match best {
            Some((_, m)) if m >= n => best,
            _ => Some((state, n)),
        });
        if let Some((state, _)) = best {
            match runs.last_mut() {
                Some(last) if last.2 == state && last.1 + 1 == column_start => last.1 = column_end,
                _ => runs.push((column_start, column_end, state)),
            }
        }
        column_start = match spans.get(next) {
            // Skip the empty columns before the next span.
            Some(s) if s.first > column_end + 1 => column_start + (s.first - column_start) / per * per,
            _ => column_end + 1,
        };
    }
    runs
}

/// The identity timeline of `tracker` on one sequence: frames on x, one row per gt id
/// (sorted by id, top to bottom; at most [`MAX_ROWS`], those with the most switches); a bar
/// coloured by the tracker id that covers the gt in those frames, a thin grey line where the
/// gt is present but unmatched, nothing where it is absent; each identity switch a black
/// tick with a triangle above it. Drawn at the plot's resolution: when rows times frames
/// exceed the plot's pixels or [`MAX_BARS`], several frames share a column; ticks falling
/// in one column of a row are drawn once, and ticks in neighbouring columns as one band.
pub fn timeline(events: &SequenceEvents, tracker: &str) -> Result<TimelinePlot> {
    let total_rows = events.timeline.len();
    if total_rows == 0 {
        return Err(ReportError::NothingToDraw { sequence: events.sequence.clone() });
    }
    let mut switches_of: std::collections::HashMap<i64, usize> = std::collections::HashMap::new();
    for e in events.switches() {
        if let Some(gt) = e.gt_id {
            *switches_of.entry(gt).or_default() += 1;
        }
    }
    // The rows drawn: all, or those with the most switches (ties: lower gt id), in gt order.
    let mut drawn: Vec<usize> = (0..total_rows).collect();
    if total_rows > MAX_ROWS {
        let count = |r: &usize| switches_of.get(&events.timeline[*r].gt_id).copied().unwrap_or(0);
        drawn.sort_by(|a, b| count(b).cmp(&count(a)).then(a.cmp(b)));
        drawn.truncate(MAX_ROWS);
        drawn.sort_unstable();
    }
    let rows = drawn.len();
    let frames = events.frames.max(1);
    let mut per = (frames as u64).div_ceil(PLOT_WIDTH).max(1) as u32;
    let bars = loop {
        let bars: Vec<Vec<(u32, u32, State)>> =
            drawn.iter().map(|&i| columns(&events.timeline[i].spans, frames, per)).collect();
        if bars.iter().map(Vec::len).sum::<usize>() <= MAX_BARS || per >= frames {
            break bars;
        }
        per *= 2;
    };
    let row_height = (480 / rows as u32).clamp(ROW_HEIGHT, 22);
    let (width, height) = (TIMELINE_WIDTH, 110 + row_height * rows as u32);
    let row_of: std::collections::HashMap<i64, usize> =
        drawn.iter().enumerate().map(|(r, &i)| (events.timeline[i].gt_id, r)).collect();
    // Row r (0 = top) is drawn at y = rows - 1 - r, so that integer ticks are rows.
    let y_of = |r: usize| (rows - 1 - r) as f64;
    let frames = frames as f64;
    let mut marks = Vec::new();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{} · {}: identity timeline (colour = tracker id, ▲ = identity switch, grey line = missed)",
                    visible(&events.sequence),
                    visible(tracker)
                ),
                (FONT, 16).into_font().color(&INK),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.5..frames + 0.5, -0.5..rows as f64 - 0.5)
            .map_err(plot_error)?;
        let ids: Vec<i64> = drawn.iter().map(|&i| events.timeline[i].gt_id).collect();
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
        for (r, runs) in bars.into_iter().enumerate() {
            let y = y_of(r);
            let shapes = runs.into_iter().map(move |(first, last, state)| {
                let (x0, x1) = (first as f64 - 0.5, last as f64 + 0.5);
                match state {
                    Some(id) => Rectangle::new([(x0, y - 0.38), (x1, y + 0.38)], id_colour(id).filled()),
                    None => Rectangle::new([(x0, y - 0.06), (x1, y + 0.06)], missed.filled()),
                }
            });
            chart.draw_series(shapes).map_err(plot_error)?;
        }
        let switches: Vec<(u32, i64, usize)> =
            events.switches().filter_map(|e| Some((e.frame, e.gt_id?, *row_of.get(&e.gt_id?)?))).collect();
        // One tick per (row, column).
        let mut ticks: Vec<(usize, u32)> = switches.iter().map(|&(frame, _, r)| (r, (frame - 1) / per)).collect();
        ticks.sort_unstable();
        ticks.dedup();
        let tick_x = |column: u32| (column * per + 1) as f64 + (per - 1) as f64 / 2.0;
        // Ticks in neighbouring columns of a row are one black band (a switch in every
        // column: a flickering id), with one triangle at its start.
        let mut bands: Vec<(usize, u32, u32)> = Vec::new();
        for &(r, column) in &ticks {
            match bands.last_mut() {
                Some(band) if band.0 == r && band.2 + 1 == column => band.2 = column,
                _ => bands.push((r, column, column)),
            }
        }
        chart
            .draw_series(bands.iter().filter(|b| b.1 == b.2).map(|&(r, column, _)| {
                let (x, y) = (tick_x(column), y_of(r));
                PathElement::new(vec![(x, y - 0.5), (x, y + 0.5)], BLACK.stroke_width(1))
            }))
            .map_err(plot_error)?;
        chart
            .draw_series(bands.iter().filter(|b| b.1 < b.2).map(|&(r, first, last)| {
                let (x0, x1, y) = ((first * per) as f64 + 0.5, ((last + 1) * per) as f64 + 0.5, y_of(r));
                Rectangle::new([(x0, y - 0.5), (x1, y + 0.5)], BLACK.mix(0.75).filled())
            }))
            .map_err(plot_error)?;
        chart
            .draw_series(
                bands
                    .iter()
                    .map(|&(r, column, _)| TriangleMarker::new((tick_x(column), y_of(r) + 0.75), 3, BLACK.filled())),
            )
            .map_err(plot_error)?;
        for &(frame, gt_id, r) in &switches {
            let (px, py) = chart.backend_coord(&(tick_x((frame - 1) / per), y_of(r)));
            marks.push(Mark { frame, gt_id, x: px as f64 / width as f64, y: py as f64 / height as f64 });
        }
        root.present().map_err(plot_error)?;
    }
    Ok(TimelinePlot { svg, width, height, marks, rows: (rows, total_rows), frames_per_column: per })
}

#[cfg(test)]
mod tests;
