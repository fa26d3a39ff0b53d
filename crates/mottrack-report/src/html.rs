//! The HTML report (`mottrack report`, `mottrack run --report`): one self-contained
//! `index.html` (inline CSS and SVG, no script, no external resource) with the comparison
//! table and its Δ columns, the identity switches fixed and introduced, the top switch
//! events with links into the timelines, and per sequence the bars, the alpha curves and
//! one identity timeline per tracker.
//!
//! Anchors: `#metrics`, `#switches`, `#seq-<SEQ>`, `#timeline-<TRACKER>-<SEQ>`, and one
//! `#sw-<TRACKER>-<SEQ>-<FRAME>-<GT>` per identity switch, placed on its mark in the
//! timeline (highlighted when followed).

use crate::compare::{Comparison, delta_sign, field, show, show_delta};
use crate::error::ReportError;
use crate::plot::{self, hex, tracker_colour};
use mottrack_eval::events::Event;

type Result<T> = std::result::Result<T, ReportError>;
use std::fmt::Write as _;

/// The metric columns of the HTML table: those of the wide text table.
use crate::compare::WIDE_COLUMNS as COLUMNS;

/// At most this many rows in the top identity-switch table.
const TOP_EVENTS: usize = 25;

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
tbody td { padding: 3px 7px; text-align: right; white-space: nowrap; }
tbody tr.group-start td { border-top: 1px solid var(--thin); }
tbody tr:last-child td { border-bottom: 2px solid var(--rule); }
tr.combined td { font-weight: 600; }
td.delta, th.delta { font-size: 12px; color: var(--muted); padding-left: 2px; padding-right: 10px; }
td.delta.better { color: var(--better); }
td.delta.worse { color: var(--worse); }
td.baseline-row { color: var(--muted); }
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

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A fragment-identifier-safe form of a name.
fn slug(text: &str) -> String {
    text.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// The anchor of a timeline figure.
pub(crate) fn timeline_anchor(tracker: &str, sequence: &str) -> String {
    format!("timeline-{}-{}", slug(tracker), slug(sequence))
}

/// The anchor of an identity switch's mark.
pub(crate) fn switch_anchor(tracker: &str, sequence: &str, frame: u32, gt_id: i64) -> String {
    format!("sw-{}-{}-{frame}-{gt_id}", slug(tracker), slug(sequence))
}

fn swatch(k: usize) -> String {
    format!("<span class=\"swatch\" style=\"background:{}\"></span>", hex(tracker_colour(k)))
}

fn metrics_table(c: &Comparison, out: &mut String) {
    let trackers = &c.evaluation.trackers;
    out.push_str("<table class=\"metrics\" id=\"metrics-table\">\n<thead><tr><th class=\"label\">Sequence</th><th class=\"label\">Tracker</th>");
    for (_, heading) in COLUMNS {
        let _ = write!(out, "<th>{heading}</th><th class=\"delta\">Δ</th>");
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    let rows = crate::compare::table_rows(&c.evaluation, &c.baseline);
    let mut previous = String::new();
    for (sequence, tracker, metrics, base) in rows {
        let k = trackers.iter().position(|t| t.name == tracker).unwrap_or(0);
        let start = sequence != previous;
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
            escape(&sequence)
        );
        if start {
            let label = if sequence == "COMBINED" {
                "Combined".to_string()
            } else {
                format!("<a href=\"#seq-{}\">{}</a>", slug(&sequence), escape(&sequence))
            };
            let _ = write!(out, "<td class=\"label\" rowspan=\"{}\">{label}</td>", trackers.len());
        }
        let _ = write!(out, "<td class=\"label\">{}{}</td>", swatch(k), escape(tracker));
        for (name, _) in COLUMNS {
            match (field(metrics, name), field(base, name)) {
                (Some(v), Some(b)) => {
                    let _ = write!(out, "<td>{}</td>", show(name, v));
                    if tracker == c.baseline {
                        out.push_str("<td class=\"delta\"></td>");
                    } else {
                        let class = match delta_sign(name, v, b) {
                            1 => " better",
                            -1 => " worse",
                            _ => "",
                        };
                        let _ = write!(out, "<td class=\"delta{class}\">{}</td>", show_delta(name, v, b));
                    }
                }
                _ => out.push_str("<td>–</td><td class=\"delta\"></td>"),
            }
        }
        out.push_str("</tr>\n");
        previous = sequence;
    }
    out.push_str("</tbody>\n</table>\n");
}

/// A top-event row: `(tracker of the timeline, sequence, event, tag, tag class)`.
type TopEvent<'a> = (&'a str, &'a str, &'a Event, String, &'static str);

fn top_events(c: &Comparison) -> Vec<TopEvent<'_>> {
    let mut rows: Vec<TopEvent<'_>> = Vec::new();
    if c.diffs.is_empty() {
        for t in &c.events.trackers {
            for s in &t.sequences {
                rows.extend(s.switches().map(|e| (t.name.as_str(), s.sequence.as_str(), e, "switch".into(), "kept")));
            }
        }
    }
    for d in &c.diffs {
        for s in &d.sequences {
            for e in &s.fixed {
                rows.push((c.baseline.as_str(), s.sequence.as_str(), e, format!("fixed by {}", d.tracker), "fixed"));
            }
            for e in &s.introduced {
                rows.push((
                    d.tracker.as_str(),
                    s.sequence.as_str(),
                    e,
                    format!("introduced by {}", d.tracker),
                    "introduced",
                ));
            }
        }
    }
    // Longest occlusions first: the switches an occlusion memory is about.
    rows.sort_by(|a, b| {
        b.2.since_last_match.cmp(&a.2.since_last_match).then(a.1.cmp(b.1)).then(a.2.frame.cmp(&b.2.frame))
    });
    rows.truncate(TOP_EVENTS);
    rows
}

fn switches_section(c: &Comparison, out: &mut String) {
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
        "<h3>Top identity-switch events</h3><p class=\"caption\">{} by the time since the gt was last matched (longest first). The link opens the timeline at the switch.</p>",
        if c.diffs.is_empty() { "Switches, ordered" } else { "Switches fixed or introduced, ordered" }
    );
    out.push_str("<table class=\"top-events\"><thead><tr><th class=\"label\">Sequence</th><th>Frame</th><th>GT id</th><th>Tracker ids</th><th>Frames since last match</th><th class=\"label\">Between</th><th class=\"label\">Change</th><th class=\"label\">Timeline</th></tr></thead><tbody>\n");
    for (tracker, sequence, e, tag, class) in &rows {
        let ids = |v: Option<i64>| v.map_or("?".into(), |v| v.to_string());
        let _ = writeln!(
            out,
            "<tr><td class=\"label\">{}</td><td>{}</td><td>{}</td><td>{} → {}</td><td>{}</td><td class=\"label\">{}</td><td class=\"label\"><span class=\"tag {class}\">{}</span></td><td class=\"label\"><a href=\"#{}\">{} timeline</a></td></tr>",
            escape(sequence),
            e.frame,
            ids(e.gt_id),
            ids(e.previous_id),
            ids(e.tracker_id),
            e.since_last_match.unwrap_or(0),
            if e.unmatched_between == Some(true) { "occluded / missed" } else { "taken over" },
            escape(tag),
            switch_anchor(tracker, sequence, e.frame, e.gt_id.unwrap_or(0)),
            escape(tracker)
        );
    }
    if rows.is_empty() {
        out.push_str("<tr><td class=\"label\" colspan=\"8\">No identity switch differs from the baseline.</td></tr>\n");
    }
    out.push_str("</tbody></table>\n</section>\n");
}

fn sequence_section(c: &Comparison, sequence: Option<&str>, out: &mut String) -> Result<()> {
    let id = sequence.map_or("COMBINED".to_string(), slug);
    let heading = sequence.map_or("All sequences combined".to_string(), escape);
    let _ = writeln!(out, "<section id=\"seq-{id}\"><h2>{heading}</h2>\n<div class=\"plots\">");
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
        for tracker in &c.events.trackers {
            let Some(events) = tracker.sequences.iter().find(|s| s.sequence == name) else { continue };
            let timeline = plot::timeline(events, &tracker.name)?;
            let _ = write!(
                out,
                "<figure class=\"plot\" data-plot=\"timeline\" id=\"{}\"><div class=\"timeline\">{}",
                timeline_anchor(&tracker.name, name),
                timeline.svg
            );
            for m in &timeline.marks {
                let _ = write!(
                    out,
                    "<a class=\"mark\" id=\"{}\" title=\"frame {}, gt {}\" style=\"left:{:.3}%;top:{:.3}%\"></a>",
                    switch_anchor(&tracker.name, name, m.frame, m.gt_id),
                    m.frame,
                    m.gt_id,
                    100.0 * m.x,
                    100.0 * m.y
                );
            }
            let totals = events.totals();
            let _ = writeln!(
                out,
                "</div><figcaption>Identity timeline of <b>{}</b> on {}: one row per gt id ({} ids), frames on x; a bar's colour is the tracker id matched to the gt (CLEAR matching), a black tick with ▲ an identity switch ({} here), a thin grey line a frame where the gt is present but unmatched; blank: the gt is not in the frame.</figcaption></figure>",
                escape(&tracker.name),
                escape(name),
                events.timeline.len(),
                totals.id_switches
            );
        }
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
    out.push_str("<nav><a href=\"#metrics\">Metrics</a><a href=\"#switches\">Identity switches</a><a href=\"#seq-COMBINED\">Combined</a>");
    for s in &sequences {
        let _ = write!(out, "<a href=\"#seq-{}\">{}</a>", slug(s), escape(s));
    }
    out.push_str("</nav></header>\n");
    let _ = writeln!(
        out,
        "<section id=\"metrics\"><h2>Metrics</h2><p class=\"caption\">TrackEval's HOTA, CLEAR and Identity metrics (scores in %, counts as counts). Δ: difference from {} on the same sequence, in percentage points for scores; <span style=\"color:var(--better)\">green</span> is better, <span style=\"color:var(--worse)\">red</span> worse.</p>",
        escape(&c.baseline)
    );
    metrics_table(c, &mut out);
    out.push_str("</section>\n");
    switches_section(c, &mut out);
    sequence_section(c, None, &mut out)?;
    for s in &sequences {
        sequence_section(c, Some(s), &mut out)?;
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
    fn names_become_safe_anchors_and_text() {
        assert_eq!(slug("dice memory/1"), "dice_memory_1");
        assert_eq!(switch_anchor("a b", "S-1", 7, 12), "sw-a_b-S-1-7-12");
        assert_eq!(escape("<a&\"b\">"), "&lt;a&amp;&quot;b&quot;&gt;");
    }
}
