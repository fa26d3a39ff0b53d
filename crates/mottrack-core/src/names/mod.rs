//! Names (of trackers, sequences, configs) are untrusted input: folder names and
//! `seqinfo.ini` values. This module is the one rule for how every writer prints them: a
//! text-table cell, a Markdown cell, a CSV field, HTML/SVG text and attributes, an HTML
//! anchor, a zip entry name. (JSON needs nothing beyond serde's string escaping.)
//!
//! Readers refuse control characters where names enter ([`has_control`]); the writers still
//! never let one through, so that a name from any source prints on one line.

use std::fmt::Write as _;

/// Whether `text` holds a control character (NUL, newline, escape, DEL, C1 controls).
pub fn has_control(text: &str) -> bool {
    text.chars().any(char::is_control)
}

/// `text` with every control character and invisible layout character (bidi overrides and
/// isolates, zero-width marks, U+2028, U+2029) shown as a Rust escape (`\n`, `\u{1b}`,
/// `\u{202e}`): on one line, and what is printed is what is there.
pub fn visible(text: &str) -> String {
    crate::visible::escape(text)
}

/// The columns `text` takes in a terminal (East Asian wide characters count two, combining
/// marks none): what aligned tables pad by.
pub fn display_width(text: &str) -> usize {
    unicode_width::UnicodeWidthStr::width(text)
}

/// A cell of an aligned text table: [`visible`], so one line whose [`display_width`] is
/// what the table pads.
pub fn text_cell(text: &str) -> String {
    visible(text)
}

/// A cell of a Markdown (GFM) pipe table: [`visible`], with the characters that would end
/// the cell (`|`), start code, emphasis, links, strike-through, entities or inline HTML
/// backslash-escaped, so that a name can neither forge cells or rows nor render as markup.
/// Digits, `.`, `-`, `+` and `%` are left alone, so numbers read as numbers.
pub fn markdown_cell(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in visible(text).chars() {
        if matches!(c, '\\' | '|' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '&' | '~' | '!' | '#' | '$') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// A CSV field as RFC 4180 (and Python's `csv.writer`) writes it: quoted, with quotes
/// doubled, when it holds the delimiter, a quote, CR or LF; as is otherwise. For values that
/// are not names (numbers, fixed headings); names go through [`csv_name`].
pub fn csv_field(text: &str, delimiter: char) -> String {
    if text.contains([delimiter, '"', '\r', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// Whether a spreadsheet would read a cell starting with `text` as a formula (OWASP's list:
/// `=`, `+`, `-`, `@`, TAB, CR; the fullwidth `＝`, `＋`, `－`, `＠` too).
fn is_formula_start(text: &str) -> bool {
    text.starts_with(['=', '+', '-', '@', '\t', '\r', '\u{FF1D}', '\u{FF0B}', '\u{FF0D}', '\u{FF20}'])
}

/// A name as a CSV field: a name a spreadsheet would run as a formula (`=cmd|' /C calc'!A0`,
/// `+1`, `-x`, `@SUM(1)`) gets a leading `'`, as OWASP recommends, and the field is then
/// quoted as [`csv_field`] does. Only for names: a negative number is a number.
pub fn csv_name(text: &str, delimiter: char) -> String {
    if is_formula_start(text) {
        let neutral = format!("'{text}");
        // Quoted too, so that no reader splits it at a `|` or `;` it holds.
        return format!("\"{}\"", neutral.replace('"', "\"\""));
    }
    csv_field(text, delimiter)
}

/// HTML (and SVG) text or a double-quoted attribute value: [`visible`], then `&`, `<`, `>`,
/// `"` and `'` as character references.
pub fn html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in visible(text).chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The longest name used as is in an anchor.
const PLAIN_ANCHOR: usize = 64;
/// The most characters of a name's slug kept in an anchor.
const SLUG_CHARS: usize = 32;

/// FNV-1a (64 bit) of `bytes`: a fixed hash, the same on every machine and release.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// One name's part of an anchor: the name itself when it is plain (ASCII letters, digits,
/// `-`, `_`, at most 64 characters), else a slug of it (ASCII letters and digits kept, other
/// runs as `_`, at most 32 characters), a `.` and 10 hex digits of a hash of its bytes. A
/// plain part holds no `.`, so it never equals another name's hashed part; names that differ
/// only in case, punctuation or Unicode normalisation (`ä`, `a\u{308}`) get different parts.
fn anchor_part(name: &str, out: &mut String) {
    let plain = !name.is_empty()
        && name.len() <= PLAIN_ANCHOR
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if plain {
        out.push_str(name);
        return;
    }
    let mut slug = String::new();
    for c in name.chars() {
        if slug.len() >= SLUG_CHARS {
            break;
        }
        if c.is_ascii_alphanumeric() {
            slug.push(c);
        } else if !slug.ends_with('_') {
            slug.push('_');
        }
    }
    let _ = write!(out, "{slug}.{:010x}", fnv1a(name.as_bytes()) >> 24);
}

/// A unique, stable HTML anchor (an `id`, and a URL fragment without escaping) for a list of
/// parts (a kind, names, numbers): each part as [`anchor_part`] makes it, joined by `~`,
/// which no part holds, so different lists give different anchors.
pub fn anchor(parts: &[&str]) -> String {
    let mut out = String::new();
    for (i, part) in parts.iter().enumerate() {
        if i > 0 {
            out.push('~');
        }
        anchor_part(part, &mut out);
    }
    out
}

/// Why a name cannot be a zip entry name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{} cannot name a zip entry: {reason}", crate::error::quote_str(name))]
pub struct EntryNameError {
    /// The name.
    pub name: String,
    /// Why not.
    pub reason: &'static str,
}

/// The zip entry `<name><extension>` at the archive's root, refused when an unzip would
/// place it elsewhere or show it differently: empty, a path (`/`, `\`, `..`, a drive `C:`),
/// hidden (`.x`), or holding a control character.
pub fn zip_entry(name: &str, extension: &str) -> Result<String, EntryNameError> {
    let refuse = |reason| Err(EntryNameError { name: name.to_string(), reason });
    if name.is_empty() {
        return refuse("it is empty");
    }
    if has_control(name) {
        return refuse("it holds a control character");
    }
    if name.contains(['/', '\\', ':']) || name == ".." {
        return refuse("it is a path");
    }
    if name.starts_with('.') {
        return refuse("it is hidden");
    }
    Ok(format!("{name}{extension}"))
}

#[cfg(test)]
mod tests;
