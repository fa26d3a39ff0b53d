//! The HTML report (`mottrack report`, `mottrack run --report`): one self-contained
//! `index.html` (inline CSS and SVG, no script, no external resource) with the comparison
//! table (each Δ under its value, the best value of each column marked), the identity
//! switches fixed and introduced, the top switch events with links into the timelines, and
//! per sequence the bars, the alpha curves and, behind a toggle, one identity timeline per
//! tracker. The page is bounded by what it draws: timelines at the plot's resolution, and at
//! most [`TIMELINE_BUDGET`] bytes of them.
//!
//! Anchors ([`mottrack_core::names::anchor`]: plain names as they are, others slugged and
//! hashed): `#metrics`, `#switches`, `#combined`, `#seq~<SEQ>`, `#timeline~<TRACKER>~<SEQ>`,
//! and `#sw~<TRACKER>~<SEQ>~<FRAME>~<GT>` for each switch the events table links to, placed
//! on its mark in the timeline (highlighted when followed).

mod events;

use crate::compare::{Comparison, delta_sign, field, higher_is_better, show, show_delta};
use crate::error::ReportError;
use crate::plot::{self, hex, tracker_colour};
use events::{Change, top_events};
use mottrack_core::names::{anchor, html as escape};
use mottrack_eval::report::FieldValue;
use std::collections::BTreeSet;

type Result<T> = std::result::Result<T, ReportError>;
use std::fmt::Write as _;

/// The metric columns of the HTML table: those of the wide text table.
use crate::compare::WIDE_COLUMNS as COLUMNS;

/// The most bytes of timeline SVG on one page; timelines past it are left out, saying so.
pub const TIMELINE_BUDGET: usize = 12 << 20;

const STYLE: &str = r#"
:root { --ink: #222; --muted: #666; --rule: #222; --thin: #d8d8d8; --better: #1a7f37; --worse: #b42318; }
* { box-sizing: border-box; }
body { margin: 0; background: #fff; color: var(--ink);
  font: 15px/1.5 "Helvetica Neue", Helvetica, Arial, "Liberation Sans", "DejaVu Sans", sans-serif; }
main { max-width: 1360px; margin: 0 auto; padding: 28px 32px 64px; }
h1 { font-size: 26px; font-weight: 600; margin: 0 0 4px; letter-spacing: -0.01em; }
h2 { font-size: 19px; font-weight: 600; margin: 40px 0 8px; padding-bottom: 4px; border-bottom: 1px solid var(--thin); }
h3 { font-size: 15px; font-weight: 600; margin: 24px 0 6px; }
p { margin: 6px 0; max-width: 78ch; }
.meta { color: var(--muted); font-size: 14px; max-width: none; }
nav { font-size: 14px; margin: 14px 0 0; }
nav a { margin-right: 14px; }
a { color: #0b5cad; text-decoration: none; }
a:hover { text-decoration: underline; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; margin: 10px 0 6px; }
thead tr:first-child th { border-top: 2px solid var(--rule); }
thead th { border-bottom: 1px solid var(--rule); font-weight: 600; padding: 5px 7px; text-align: right; white-space: nowrap; }
thead th.label, td.label { text-align: left; }
.top-events td.label { white-space: normal; }
tbody td { padding: 3px 7px; text-align: right; white-space: nowrap; }
tbody tr.group-start td { border-top: 1px solid var(--thin); }
tbody tr:last-child td { border-bottom: 2px solid var(--rule); }
tr.combined td { font-weight: 600; }
table.metrics td, table.metrics th { padding-left: 5px; padding-right: 5px; }
table.metrics td { vertical-align: top; line-height: 1.25; }
.delta { display: block; font-size: 11px; color: var(--muted); }
.delta.better { color: var(--better); }
.delta.worse { color: var(--worse); }
.best { font-weight: 700; }
.best::after { content: "★"; font-size: 9px; vertical-align: super; color: var(--better); margin-left: 1px; }
details.timelines { margin: 6px 0 18px; }
details.timelines > summary { cursor: pointer; font-weight: 600; font-size: 15px; padding: 4px 0; }
.swatch { display: inline-block; width: 10px; height: 10px; border-radius: 2px; margin-right: 6px; vertical-align: baseline; }
.caption, figcaption { color: var(--muted); font-size: 13px; margin: 4px 0 0; max-width: 100ch; }
figure { margin: 14px 0 22px; }
.plots { display: flex; flex-wrap: wrap; gap: 8px 24px; align-items: flex-start; }
.plots figure { margin: 10px 0 14px; max-width: 100%; }
.plots figcaption { width: 0; min-width: 100%; }
.plot svg { display: block; max-width: 100%; height: auto; border: 1px solid #eee; }
.timeline { position: relative; display: inline-block; max-width: 100%; }
.timeline svg { display: block; max-width: 100%; height: auto; border: 1px solid #eee; }
.mark { position: absolute; width: 16px; height: 16px; margin: -8px 0 0 -8px; border-radius: 50%; scroll-margin-top: 45vh; }
.mark:target { outline: 3px solid var(--worse); background: rgba(180, 35, 24, 0.18); }
.tag { font-size: 12px; padding: 1px 6px; border-radius: 8px; }
.tag.fixed { background: #e6f4ea; color: var(--better); }
.tag.introduced { background: #fdecea; color: var(--worse); }
.tag.kept { background: #f0f0f0; color: var(--muted); }
@media print { main { max-width: none; padding: 0; } h2 { break-after: avoid; } figure { break-inside: avoid; } }
"#;

/// The anchor of a sequence's section.
fn sequence_anchor(sequence: &str) -> String {
    anchor(&["seq", sequence])
}

/// The anchor of a timeline figure.
pub(crate) fn timeline_anchor(tracker: &str, sequence: &str) -> String {
    anchor(&["timeline", tracker, sequence])
}

/// The anchor of an identity switch's mark.
pub(crate) fn switch_anchor(tracker: &str, sequence: &str, frame: u32, gt_id: i64) -> String {
    anchor(&["sw", tracker, sequence, &frame.to_string(), &gt_id.to_string()])
}

fn swatch(k: usize) -> String {
    format!("<span class=\"swatch\" style=\"background:{}\"></span>", hex(tracker_colour(k)))
}

/// A value for comparing: larger is better after the sign.
fn goodness(field_name: &str, value: FieldValue) -> Option<f64> {
    let x = match value {
        FieldValue::Integer(i) => i as f64,
        FieldValue::Float(x) => x,
    };
    match higher_is_better(field_name)? {
        true => Some(x),
        false => Some(-x),
    }
}

fn metrics_table(c: &Comparison, out: &mut String) {
    let trackers = &c.evaluation.trackers;
    out.push_str("<table class=\"metrics\" id=\"metrics-table\">\n<thead><tr><th class=\"label\">Sequence</th><th class=\"label\">Tracker</th>");
    for (_, heading) in COLUMNS {
        let _ = write!(out, "<th>{heading}</th>");
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    let rows = crate::compare::table_rows(&c.evaluation, &c.baseline);
    // The best value of each column per sequence (the same shown value: ties all marked).
    let mut best: std::collections::HashMap<(String, &str), String> = std::collections::HashMap::new();
    for (sequence, _, metrics, _) in &rows {
        for (name, _) in COLUMNS {
            let Some(v) = field(metrics, name) else { continue };
            let Some(g) = goodness(name, v) else { continue };
            let key = (sequence.clone(), name);
            let better = match best.get(&key) {
                None => true,
                Some(shown) => rows
                    .iter()
                    .filter(|r| &r.0 == sequence)
                    .filter_map(|r| field(r.2, name))
                    .find(|x| show(name, *x) == *shown)
                    .and_then(|x| goodness(name, x))
                    .is_some_and(|b| g > b),
            };
            if better {
                best.insert(key, show(name, v));
            }
        }
    }
    let mut previous = String::new();
    for (sequence, tracker, metrics, base) in &rows {
        let k = trackers.iter().position(|t| t.name == *tracker).unwrap_or(0);
        let start = *sequence != previous;
        let mut classes = Vec::new();
        if start {
            classes.push("group-start");
        }
        if sequence == "COMBINED" {
            classes.push("combined");
        }
        let _ = write!(
            out,
            "<tr class=\"{}\" data-tracker=\"{}\" data-sequence=\"{}\">",
            classes.join(" "),
            escape(tracker),
            escape(sequence)
        );
        if start {
            let label = if sequence == "COMBINED" {
                "<a href=\"#combined\">Combined</a>".to_string()
            } else {
                format!("<a href=\"#{}\">{}</a>", sequence_anchor(sequence), escape(sequence))
            };
            let _ = write!(out, "<td class=\"label\" rowspan=\"{}\">{label}</td>", trackers.len());
        }
        let _ = write!(out, "<td class=\"label\">{}{}</td>", swatch(k), escape(tracker));
        for (name, _) in COLUMNS {
            match (field(metrics, name), field(base, name)) {
                (Some(v), Some(b)) => {
                    let shown = show(name, v);
                    let is_best = trackers.len() > 1 && best.get(&(sequence.clone(), name)) == Some(&shown);
                    let class = if is_best { " class=\"best\" title=\"best on this sequence\"" } else { "" };
                    let _ = write!(out, "<td><span{class}>{shown}</span>");
                    if *tracker != c.baseline {
                        let sign = match delta_sign(name, v, b) {
                            1 => " better",
                            -1 => " worse",
                            _ => "",
                        };
                        let _ = write!(out, "<span class=\"delta{sign}\">{}</span>", show_delta(name, v, b));
                    }
                    out.push_str("</td>");
                }
                _ => out.push_str("<td>–</td>"),
            }
        }
        out.push_str("</tr>\n");
        previous = sequence.clone();
    }
    out.push_str("</tbody>\n</table>\n");
}

/// Writes the switch counts and the top events; returns the switch marks the events link to.
fn switches_section(c: &Comparison, out: &mut String) -> BTreeSet<String> {
    let _ = writeln!(out, "<section id=\"switches\"><h2>Identity switches</h2>");
    if !c.diffs.is_empty() {
        let _ = writeln!(
            out,
            "<p>A switch of <b>{}</b> is <span class=\"tag fixed\">fixed</span> when the other tracker makes no switch of the same gt id within ±{} frames of it, and a switch of the other tracker is <span class=\"tag introduced\">introduced</span> when the baseline makes none (pairs are formed one to one, closest frames first).</p>",
            escape(&c.baseline),
            c.window
        );
        out.push_str("<table class=\"switch-counts\"><thead><tr><th class=\"label\">Tracker</th><th class=\"label\">Sequence</th><th>Baseline IDSW</th><th>Tracker IDSW</th><th>Fixed</th><th>Introduced</th><th>Persist</th></tr></thead><tbody>\n");
        for d in &c.diffs {
            let k = c.evaluation.trackers.iter().position(|t| t.name == d.tracker).unwrap_or(0);
            for (i, s) in d.sequences.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "<tr class=\"{}\"><td class=\"label\">{}</td><td class=\"label\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    if i == 0 { "group-start" } else { "" },
                    if i == 0 { format!("{}{}", swatch(k), escape(&d.tracker)) } else { String::new() },
                    escape(&s.sequence),
                    s.baseline,
                    s.other,
                    s.fixed.len(),
                    s.introduced.len(),
                    s.persisting.len()
                );
            }
            let (a, b, f, i) = d.totals();
            let _ = writeln!(
                out,
                "<tr class=\"combined\"><td></td><td class=\"label\">Combined</td><td>{a}</td><td>{b}</td><td>{f}</td><td>{i}</td><td>{}</td></tr>",
                b - i
            );
        }
        out.push_str("</tbody></table>\n");
    }
    let rows = top_events(c);
    let _ = writeln!(
        out,
        "<h3>Top identity-switch events</h3><p class=\"caption\">{}, by the frames since the gt was last matched (longest first), each switch once with every tracker it concerns. A link opens that tracker's timeline at the switch; its ids are the tracker ids before → after.</p>",
        if c.diffs.is_empty() { "Switches" } else { "Switches fixed or introduced" }
    );
    out.push_str("<table class=\"top-events\"><thead><tr><th class=\"label\">Sequence</th><th>Frame</th><th>GT id</th><th>Frames since last match</th><th class=\"label\">Change</th><th class=\"label\">Timelines (tracker ids)</th></tr></thead><tbody>\n");
    let mut linked = BTreeSet::new();
    let ids = |v: Option<i64>| v.map_or("?".into(), |v| v.to_string());
    for row in &rows {
        let mut changes: Vec<(Change, Vec<&str>)> = Vec::new();
        for &(who, _, _, change) in &row.concerns {
            match changes.iter_mut().find(|(c, _)| *c == change) {
                Some((_, names)) => names.push(who),
                None => changes.push((change, vec![who])),
            }
        }
        let tags: Vec<String> = changes
            .iter()
            .map(|(change, names)| {
                let names: Vec<String> = names.iter().map(|n| escape(n)).collect();
                match change {
                    Change::Fixed => format!("<span class=\"tag fixed\">fixed by {}</span>", names.join(", ")),
                    Change::Introduced => {
                        format!("<span class=\"tag introduced\">introduced by {}</span>", names.join(", "))
                    }
                    Change::Switch => format!("<span class=\"tag kept\">switch of {}</span>", names.join(", ")),
                }
            })
            .collect();
        let mut links: Vec<String> = Vec::new();
        let mut seen = BTreeSet::new();
        for &(_, timeline, e, _) in &row.concerns {
            if !seen.insert(timeline) {
                continue;
            }
            let target = switch_anchor(timeline, row.sequence, e.frame, e.gt_id.unwrap_or(0));
            links.push(format!(
                "<a href=\"#{target}\">{} ({} → {})</a>",
                escape(timeline),
                ids(e.previous_id),
                ids(e.tracker_id)
            ));
            linked.insert(target);
        }
        let _ = writeln!(
            out,
            "<tr><td class=\"label\">{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"label\">{}</td><td class=\"label\">{}</td></tr>",
            escape(row.sequence),
            row.frame,
            ids(row.gt_id),
            row.since_last_match,
            tags.join(" "),
            links.join(", ")
        );
    }
    if rows.is_empty() {
        out.push_str("<tr><td class=\"label\" colspan=\"6\">No identity switch differs from the baseline.</td></tr>\n");
    }
    out.push_str("</tbody></table>\n</section>\n");
    linked
}

/// The timelines of one sequence, behind a toggle; `budget` is what the page may still spend
/// on timelines.
fn timelines(
    c: &Comparison,
    name: &str,
    linked: &BTreeSet<String>,
    budget: &mut usize,
    out: &mut String,
) -> Result<()> {
    let count = c.events.trackers.iter().filter(|t| t.sequences.iter().any(|s| s.sequence == name)).count();
    let _ = writeln!(
        out,
        "<details class=\"timelines\"><summary>Identity timelines of {} ({count} tracker{})</summary>",
        escape(name),
        if count == 1 { "" } else { "s" }
    );
    for tracker in &c.events.trackers {
        let Some(events) = tracker.sequences.iter().find(|s| s.sequence == name) else { continue };
        let id = timeline_anchor(&tracker.name, name);
        if events.timeline.is_empty() {
            let _ = writeln!(
                out,
                "<p class=\"caption\" id=\"{id}\">{} on {}: no scored ground truth (every gt row is zero-marked or removed by preprocessing), so no timeline.</p>",
                escape(&tracker.name),
                escape(name)
            );
            continue;
        }
        let timeline = plot::timeline(events, &tracker.name)?;
        if timeline.svg.len() > *budget {
            let _ = writeln!(
                out,
                "<p class=\"caption\" id=\"{id}\">The timeline of {} on {} is left out: the page holds at most {} MB of timelines (<code>mottrack plot --kind timeline</code> draws it).</p>",
                escape(&tracker.name),
                escape(name),
                TIMELINE_BUDGET >> 20
            );
            continue;
        }
        *budget -= timeline.svg.len();
        let _ = write!(
            out,
            "<figure class=\"plot\" data-plot=\"timeline\" id=\"{id}\"><div class=\"timeline\">{}",
            timeline.svg
        );
        for m in &timeline.marks {
            let target = switch_anchor(&tracker.name, name, m.frame, m.gt_id);
            if !linked.contains(&target) {
                continue;
            }
            let _ = write!(
                out,
                "<a class=\"mark\" id=\"{target}\" title=\"frame {}, gt {}\" style=\"left:{:.3}%;top:{:.3}%\"></a>",
                m.frame,
                m.gt_id,
                100.0 * m.x,
                100.0 * m.y
            );
        }
        let totals = events.totals();
        let (shown, rows) = timeline.rows;
        let mut scale = String::new();
        if shown < rows {
            let _ = write!(scale, " Shown: the {shown} of {rows} gt ids with the most switches.");
        }
        if timeline.frames_per_column > 1 {
            let _ = write!(
                scale,
                " Drawn at {} frames per column: a column has the colour that covers most of its frames.",
                timeline.frames_per_column
            );
        }
        let _ = writeln!(
            out,
            "</div><figcaption>Identity timeline of <b>{}</b> on {}: one row per gt id ({} ids), frames on x; a bar's colour is the tracker id matched to the gt (CLEAR matching), a black tick with ▲ an identity switch ({} here), a thin grey line a frame where the gt is present but unmatched; blank: the gt is not in the frame.{scale}</figcaption></figure>",
            escape(&tracker.name),
            escape(name),
            rows,
            totals.id_switches
        );
    }
    out.push_str("</details>\n");
    Ok(())
}

fn sequence_section(
    c: &Comparison,
    sequence: Option<&str>,
    linked: &BTreeSet<String>,
    budget: &mut usize,
    out: &mut String,
) -> Result<()> {
    let id = sequence.map_or("combined".to_string(), sequence_anchor);
    let heading = sequence.map_or("All sequences combined".to_string(), escape);
    let _ = writeln!(out, "<section id=\"{id}\"><h2>{heading}</h2>\n<div class=\"plots\">");
    let _ = writeln!(
        out,
        "<figure class=\"plot\" data-plot=\"bars\">{}<figcaption>HOTA, MOTA and IDF1 of each tracker (%).</figcaption></figure>",
        plot::bars(&c.evaluation, sequence)?
    );
    let _ = writeln!(
        out,
        "<figure class=\"plot\" data-plot=\"alpha\">{}<figcaption>HOTA, DetA and AssA at each localisation threshold α (TrackEval's 19 thresholds); the scores in the table are the means over α.</figcaption></figure>",
        plot::alpha(&c.evaluation, sequence)?
    );
    out.push_str("</div>\n");
    if let Some(name) = sequence {
        timelines(c, name, linked, budget, out)?;
    }
    out.push_str("</section>\n");
    Ok(())
}

/// The whole page for `c`.
pub fn page(c: &Comparison) -> Result<String> {
    let trackers: Vec<&str> = c.evaluation.trackers.iter().map(|t| t.name.as_str()).collect();
    let sequences: Vec<&str> = c
        .evaluation
        .trackers
        .first()
        .map(|t| t.sequences.iter().map(|s| s.name.as_str()).collect())
        .unwrap_or_default();
    let mut out = String::new();
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    let _ = writeln!(out, "<title>Tracking report: {}</title>", escape(&trackers.join(", ")));
    let _ = writeln!(out, "<style>{STYLE}</style>\n</head>\n<body>\n<main>");
    let _ = writeln!(
        out,
        "<header><h1>Multi-object tracking report</h1><p class=\"meta\">{} · {} sequence{} ({}) · trackers: {} · baseline: <b>{}</b> · mottrack {}</p>",
        escape(&mottrack_eval::report::benchmark_note(&c.evaluation)),
        sequences.len(),
        if sequences.len() == 1 { "" } else { "s" },
        escape(&sequences.join(", ")),
        escape(&trackers.join(", ")),
        escape(&c.baseline),
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("<nav><a href=\"#metrics\">Metrics</a><a href=\"#switches\">Identity switches</a><a href=\"#combined\">Combined</a>");
    for s in &sequences {
        let _ = write!(out, "<a href=\"#{}\">{}</a>", sequence_anchor(s), escape(s));
    }
    out.push_str("</nav></header>\n");
    let _ = writeln!(
        out,
        "<section id=\"metrics\"><h2>Metrics</h2><p class=\"caption\">TrackEval's HOTA, CLEAR and Identity metrics (scores in %, counts as counts). Under each value, Δ: the difference from {} on the same sequence, in percentage points for scores; <span style=\"color:var(--better)\">green</span> is better, <span style=\"color:var(--worse)\">red</span> worse. <span class=\"best\">Bold</span>: the best value of the column on that sequence.</p>",
        escape(&c.baseline)
    );
    metrics_table(c, &mut out);
    out.push_str("</section>\n");
    let linked = switches_section(c, &mut out);
    let mut budget = TIMELINE_BUDGET;
    sequence_section(c, None, &linked, &mut budget, &mut out)?;
    for s in &sequences {
        sequence_section(c, Some(s), &linked, &mut budget, &mut out)?;
    }
    let _ = writeln!(
        out,
        "<footer><p class=\"caption\">Events are the decisions of the CLEAR matching itself (TrackEval's rules, after preprocessing): per sequence they add up to IDSW, Frag, FP and FN. Produced by <code>mottrack report</code>; list them with <code>mottrack explain</code>.</p></footer>\n</main>\n</body>\n</html>"
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_safe_unique_anchors() {
        assert_eq!(sequence_anchor("MOT17-09-FRCNN"), "seq~MOT17-09-FRCNN");
        assert_eq!(switch_anchor("dice-memory", "S-1", 7, 12), "sw~dice-memory~S-1~7~12");
        assert_ne!(timeline_anchor("a b", "S"), timeline_anchor("a_b", "S"));
        assert_ne!(sequence_anchor("COMBINED"), "combined");
    }
}
