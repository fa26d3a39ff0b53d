use super::*;

#[test]
fn text_cells_are_one_line_and_padded_by_display_width() {
    assert_eq!(text_cell("a\nb\u{1b}[31m"), "a\\nb\\u{1b}[31m");
    assert_eq!(text_cell("evil\u{202e}txt"), "evil\\u{202e}txt");
    assert_eq!(text_cell("one\u{2028}two\u{2029}"), "one\\u{2028}two\\u{2029}");
    assert_eq!(display_width("名前"), 4);
    assert_eq!(display_width("a\u{308}"), 1);
    assert_eq!(display_width("ä"), 1);
}

#[test]
fn markdown_cells_cannot_forge_cells_rows_or_markup() {
    assert_eq!(markdown_cell("a|b"), "a\\|b");
    assert_eq!(markdown_cell("`x` *y* <script>"), "\\`x\\` \\*y\\* \\<script\\>");
    assert_eq!(markdown_cell("&amp;"), "\\&amp;");
    assert_eq!(markdown_cell("a\n| x |"), "a\\\\n\\| x \\|");
    assert_eq!(markdown_cell("-12.50"), "-12.50");
}

#[test]
fn csv_names_are_quoted_and_formulas_neutralised() {
    assert_eq!(csv_field("MOT16-02", ','), "MOT16-02");
    assert_eq!(csv_field("a,b\"c", ','), "\"a,b\"\"c\"");
    assert_eq!(csv_field("-0.5", ','), "-0.5");
    assert_eq!(csv_name("=cmd|' /C calc'!A0", ','), "\"'=cmd|' /C calc'!A0\"");
    assert_eq!(csv_name("+1", ','), "\"'+1\"");
    assert_eq!(csv_name("-x", ','), "\"'-x\"");
    assert_eq!(csv_name("@SUM(1)", ','), "\"'@SUM(1)\"");
    assert_eq!(csv_name("\tx", ','), "\"'\tx\"");
    assert_eq!(csv_name("dice-memory", ','), "dice-memory");
    assert_eq!(csv_name("a b", ' '), "\"a b\"");
}

#[test]
fn html_escapes_text_and_attributes() {
    assert_eq!(
        html("<a href=\"x\" onload='y'>&amp;</a>"),
        "&lt;a href=&quot;x&quot; onload=&#39;y&#39;&gt;&amp;amp;&lt;/a&gt;"
    );
    assert_eq!(html("a\u{0}b"), "a\\u{0}b");
}

#[test]
fn anchors_are_plain_unique_and_stable() {
    assert_eq!(anchor(&["seq", "MOT17-09-FRCNN"]), "seq~MOT17-09-FRCNN");
    let names = ["a b", "a_b", "a.b", "A b", "ä", "a\u{308}", "名前", "<script>", "a~b", "a-b", "A-b"];
    let anchors: Vec<String> = names.iter().map(|n| anchor(&["t", n])).collect();
    for (i, a) in anchors.iter().enumerate() {
        assert!(a.chars().all(|c| c.is_ascii_alphanumeric() || "-_.~".contains(c)), "{a}");
        for b in &anchors[i + 1..] {
            assert_ne!(a, b);
        }
    }
    // Stable: the same on every run and machine (a fixed hash, not the std hasher).
    assert_eq!(anchor(&["ä"]), anchor(&["ä"]));
    assert_eq!(anchor(&["a b"]), format!("a_b.{:010x}", fnv1a(b"a b") >> 24));
    assert_ne!(anchor(&["a-b", "c"]), anchor(&["a", "b-c"]));
    assert!(anchor(&[&"x".repeat(10_000)]).len() < 50);
}

#[test]
fn zip_entries_stay_at_the_root() {
    assert_eq!(zip_entry("MOT16-02", ".txt").unwrap(), "MOT16-02.txt");
    for bad in ["", "a/b", "..", "a\\b", "C:x", ".hidden", "a\nb"] {
        assert!(zip_entry(bad, ".txt").is_err(), "{bad:?}");
    }
}
