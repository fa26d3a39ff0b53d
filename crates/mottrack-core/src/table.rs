//! Plain-text and Markdown tables, the one layout of every table mottrack prints (`eval`,
//! `run --delta`, `compare`, `explain`): the first `labels` columns left-aligned, the others
//! right-aligned, two spaces apart, widths counted in terminal columns (`Δ` is one, `名` two).
//! Every cell is a name or a number: cells go through [`crate::names::text_cell`] or
//! [`crate::names::markdown_cell`], so a name can neither break a line nor forge a cell.

use crate::names;

/// The width of each column: its widest cell, header included, in terminal columns.
pub fn widths(header: &[String], body: &[Vec<String>]) -> Vec<usize> {
    (0..header.len())
        .map(|i| {
            std::iter::once(header)
                .chain(body.iter().map(Vec::as_slice))
                .map(|r| names::display_width(&names::text_cell(&r[i])))
                .max()
                .unwrap_or(0)
        })
        .collect()
}

/// One aligned line of `cells` (trailing spaces trimmed, ending in a line break).
pub fn line(cells: &[String], widths: &[usize], labels: usize) -> String {
    let mut text = String::new();
    for (i, cell) in cells.iter().enumerate() {
        if i > 0 {
            text.push_str("  ");
        }
        let cell = names::text_cell(cell);
        let pad = " ".repeat(widths[i].saturating_sub(names::display_width(&cell)));
        if i < labels {
            text.push_str(&cell);
            text.push_str(&pad);
        } else {
            text.push_str(&pad);
            text.push_str(&cell);
        }
    }
    text.trim_end().to_string() + "\n"
}

/// A rule line (`----`) as wide as a line of `widths`, with its line break.
pub fn rule(widths: &[usize]) -> String {
    let total: usize = widths.iter().sum::<usize>() + 2 * widths.len().saturating_sub(1);
    "-".repeat(total) + "\n"
}

/// A Markdown pipe table: the header, the alignment row (`---` for the `labels` columns,
/// `---:` for the others), then `body`.
pub fn markdown(header: &[String], body: &[Vec<String>], labels: usize) -> String {
    let line = |cells: &[String]| {
        let cells: Vec<String> = cells.iter().map(|c| names::markdown_cell(c)).collect();
        format!("| {} |\n", cells.join(" | "))
    };
    let alignment: Vec<String> = (0..header.len()).map(|i| if i < labels { "---" } else { "---:" }.into()).collect();
    let mut out = line(header);
    out.push_str(&format!("| {} |\n", alignment.join(" | ")));
    for row in body {
        out.push_str(&line(row));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(texts: &[&str]) -> Vec<String> {
        texts.iter().map(|t| t.to_string()).collect()
    }

    #[test]
    fn labels_left_numbers_right_widths_in_characters() {
        let header = cells(&["Tracker", "Δ"]);
        let body = vec![cells(&["a", "1.5"]), cells(&["long name", ""])];
        let widths = widths(&header, &body);
        assert_eq!(widths, [9, 3]);
        assert_eq!(line(&header, &widths, 1), "Tracker      Δ\n");
        assert_eq!(line(&body[0], &widths, 1), "a          1.5\n");
        assert_eq!(line(&body[1], &widths, 1), "long name\n");
        assert_eq!(rule(&widths), "--------------\n");
        assert_eq!(markdown(&header, &body, 1), "| Tracker | Δ |\n| --- | ---: |\n| a | 1.5 |\n| long name |  |\n");
    }

    #[test]
    fn names_cannot_break_lines_or_forge_cells() {
        let header = cells(&["Tracker", "IDSW"]);
        let body = vec![cells(&["名前", "1"]), cells(&["a\nb|c", "22"])];
        let widths = widths(&header, &body);
        assert_eq!(line(&body[0], &widths, 1), "名前        1\n");
        assert_eq!(line(&body[1], &widths, 1), "a\\nb|c     22\n");
        assert_eq!(markdown(&header, &body[1..], 1).lines().nth(2), Some("| a\\\\nb\\|c | 22 |"));
    }
}
