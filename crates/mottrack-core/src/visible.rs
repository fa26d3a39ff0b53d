//! Which characters a printed name or path may not hold as they are, and their escapes: the
//! rule behind `names::visible` and the paths of messages (`error::ShowPath`), kept apart so
//! that neither module imports the other.

/// Characters that change how the text around them is laid out without being seen: bidi
/// overrides and isolates, zero-width marks that could hide or reorder a table's cells, and
/// the line and paragraph separators (U+2028, U+2029) that split a line for many readers.
fn is_invisible_format(c: char) -> bool {
    matches!(c, '\u{200B}'..='\u{200F}' | '\u{2028}'..='\u{202E}' | '\u{2060}'..='\u{2069}' | '\u{FEFF}')
}

/// `text` with every control character and invisible layout character shown as a Rust
/// escape (`\n`, `\u{1b}`, `\u{202e}`).
pub(crate) fn escape(text: &str) -> String {
    if !text.chars().any(|c| c.is_control() || is_invisible_format(c)) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_control() || is_invisible_format(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}
