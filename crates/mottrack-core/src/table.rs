//! Plain-text and Markdown tables, the one layout of every table mottrack prints (`eval`,
//! `run --delta`, `compare`, `explain`): the first `labels` columns left-aligned, the others
//! right-aligned, two spaces apart, widths counted in characters (`Δ` is one).

/// The width of each column: its widest cell, header included, in characters.
pub fn widths(header: &[String], body: &[Vec<String>]) -> Vec<usize> {
    (0..header.len())
        .map(|i| {
            std::iter::once(header)
                .chain(body.iter().map(Vec::as_slice))
                .map(|r| r[i].chars().count())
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
        let pad = " ".repeat(widths[i].saturating_sub(cell.chars().count()));
        if i < labels {
            text.push_str(cell);
            text.push_str(&pad);
        } else {
            text.push_str(&pad);
            text.push_str(cell);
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
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    let alignment: Vec<String> = (0..header.len()).map(|i| if i < labels { "---" } else { "---:" }.into()).collect();
    let mut out = line(header);
    out.push_str(&line(&alignment));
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
}
