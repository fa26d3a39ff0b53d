//! Precomputed camera motion (CMC): BoT-SORT's `GMC-<VIDEO>.txt` files, one 2x3 similarity
//! matrix per frame. Each line is tab-separated (a trailing tab is allowed): column 0 a
//! 0-based frame index, columns 1-6 `H00 H01 H02 H10 H11 H12`. As BoT-SORT's
//! `GMC.applyFile` does, line `k` is the warp of the `k`-th tracker step and column 0 is not
//! used for lookup (it is checked to count up from 0, so that a shuffled file is an error).
//!
//! The file of a sequence is `<DIR>/GMC-<VIDEO>.txt`, where VIDEO is the sequence name
//! without a `-DPM`, `-FRCNN` or `-SDP` suffix ([`file_name`]); a data root keeps them in
//! `<data>/cmc/` ([`crate::mot::catalog::DataRoot::cmc_dir`]).

use crate::mot::parse::parse_number;
use crate::mot::text;
use mottrack_core::error::{InputError, quote_str};
use std::path::{Path, PathBuf};

/// The folder of a data root that holds the CMC files.
pub const CMC_FOLDER: &str = "cmc";

/// One frame's warp `[H00, H01, H02, H10, H11, H12]`: `x' = H00 x + H01 y + H02`,
/// `y' = H10 x + H11 y + H12`.
pub type Warp = [f64; 6];

/// The identity warp.
pub const IDENTITY: Warp = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0];

/// The warps of one video, line by line.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraMotion {
    /// The file read.
    pub path: PathBuf,
    /// One warp per line, in file order.
    pub warps: Vec<Warp>,
}

impl CameraMotion {
    /// The warp of the `step`-th tracker step (1-based), `None` past the end of the file.
    #[inline]
    pub fn warp(&self, step: u64) -> Option<&Warp> {
        usize::try_from(step).ok().and_then(|s| s.checked_sub(1)).and_then(|k| self.warps.get(k))
    }

    /// Fails unless the file has a line for each of `steps` steps.
    pub fn check_covers(&self, steps: u32) -> Result<(), InputError> {
        if self.warps.len() < steps as usize {
            return Err(InputError::file(
                &self.path,
                format!("has {} lines, but the sequence has {steps} frames (one line per frame)", self.warps.len()),
            ));
        }
        Ok(())
    }
}

/// The video of a sequence name: without a `-DPM`, `-FRCNN` or `-SDP` suffix.
pub fn video_name(sequence: &str) -> &str {
    for suffix in ["-FRCNN", "-DPM", "-SDP"] {
        if let Some(video) = sequence.strip_suffix(suffix) {
            return video;
        }
    }
    sequence
}

/// `GMC-<VIDEO>.txt` of a sequence name.
pub fn file_name(sequence: &str) -> String {
    format!("GMC-{}.txt", video_name(sequence))
}

/// Reads and validates a CMC file.
pub fn read(path: &Path) -> Result<CameraMotion, InputError> {
    let text = text::read_string(path, |e| {
        if let Some(problem) = crate::io::entry::NotAFile::of(e) {
            format!(
                "{problem}: a camera-motion file GMC-<VIDEO>.txt is one text file; move it aside \
                 (--cmc DIR names the folder that holds the files)"
            )
        } else if e.kind() == std::io::ErrorKind::NotFound {
            "camera-motion file not found (expected GMC-<VIDEO>.txt)".to_string()
        } else {
            format!("cannot read camera-motion file: {e}")
        }
    })?;
    parse(path, &text)
}

/// Parses the text of a CMC file (see the module documentation). Blank lines are refused
/// after the first data line only at the end (trailing blank lines are allowed).
pub fn parse(path: &Path, text: &str) -> Result<CameraMotion, InputError> {
    if let Some(warps) = parse_plain(text.as_bytes()) {
        return Ok(CameraMotion { path: path.to_path_buf(), warps });
    }
    parse_lines(path, text)
}

/// [`parse`] line by line, for any text.
fn parse_lines(path: &Path, text: &str) -> Result<CameraMotion, InputError> {
    if text.as_bytes().contains(&0) {
        text::check(path, text.as_bytes())?;
    }
    let lines: Vec<&str> = text.lines().collect();
    let last = lines.iter().rposition(|l| !l.trim().is_empty()).map_or(0, |k| k + 1);
    let mut warps = Vec::with_capacity(last);
    for (number, raw) in lines[..last].iter().enumerate() {
        let error = |message: String| InputError::line(path, number + 1, message);
        if raw.len() > text::MAX_LINE_BYTES {
            return Err(error(format!("line longer than {} bytes (1 MiB)", text::MAX_LINE_BYTES)));
        }
        let line = raw.trim_end_matches(['\r', '\n']);
        let line = line.strip_suffix('\t').unwrap_or(line);
        let (fields, count) = tab_fields(line);
        if count != 7 {
            return Err(error(format!(
                "expected 7 tab-separated columns (frame index, H00 H01 H02 H10 H11 H12), found {count}"
            )));
        }
        let index = fields[0]
            .parse::<u64>()
            .map_err(|_| error(format!("column 1 (frame index): {} is not a whole number", quote_str(fields[0]))))?;
        if index != number as u64 {
            return Err(error(format!("frame index {index}, expected {number} (one line per frame, in order from 0)")));
        }
        let mut warp = [0.0; 6];
        for (k, slot) in warp.iter_mut().enumerate() {
            let field = fields[k + 1];
            *slot = parse_number(field.as_bytes()).filter(|v| v.is_finite()).ok_or_else(|| {
                error(format!(
                    "column {} (H{}): {} is not a finite number",
                    k + 2,
                    ["00", "01", "02", "10", "11", "12"][k],
                    quote_str(field)
                ))
            })?;
        }
        warps.push(warp);
    }
    if warps.is_empty() {
        return Err(InputError::file(path, "camera-motion file has no lines"));
    }
    Ok(CameraMotion { path: path.to_path_buf(), warps })
}

/// The warps of a text whose every line is `index\tH00\t..\tH12` (a trailing tab allowed,
/// the last newline optional) with the indices counting up from 0 and the H's plain decimals
/// (`-?digits[.digits]`, at most 15 significant and 8 fraction digits), the form BoT-SORT
/// writes, read in one pass; `None` for any other text, which [`parse`] then reads line by
/// line (or refuses, naming the line). A plain decimal is `mantissa / 10^k`, one correctly
/// rounded division of exact values, so it is the correctly rounded value `parse_number` gives.
fn parse_plain(text: &[u8]) -> Option<Vec<Warp>> {
    let mut warps = Vec::with_capacity(text.len() / 64 + 1);
    let mut at = 0;
    while at < text.len() {
        let (index, next) = plain_decimal(text, at, false)?;
        if index != warps.len() as f64 {
            return None;
        }
        at = next;
        let mut warp = [0.0; 6];
        for slot in &mut warp {
            if text.get(at) != Some(&b'\t') {
                return None;
            }
            (*slot, at) = plain_decimal(text, at + 1, true)?;
        }
        if text.get(at) == Some(&b'\t') {
            at += 1;
        }
        match text.get(at) {
            Some(b'\n') => at += 1,
            None => {}
            Some(_) => return None,
        }
        warps.push(warp);
    }
    (!warps.is_empty()).then_some(warps)
}

/// The plain decimal at `text[start..]` (a whole number unless `signed_decimal`) and the
/// position after it; `None` unless it has the form [`parse_plain`] reads. Its significant
/// digits are those of the mantissa (leading zeros add nothing to it). At most 19 bytes are
/// read (so the mantissa cannot overflow): a longer number ends in a digit where the caller
/// expects a tab or a newline, and the text goes to the line reader.
#[inline]
fn plain_decimal(text: &[u8], start: usize, signed_decimal: bool) -> Option<(f64, usize)> {
    /// `10^k` for the fraction digits read here, all exact.
    const SCALE: [f64; 9] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8];
    const WINDOW: usize = 19;
    let negative = signed_decimal && text.get(start) == Some(&b'-');
    let begin = start + usize::from(negative);
    let rest = text.get(begin..)?;
    let rest = &rest[..rest.len().min(WINDOW)];
    let mut mantissa = 0_u64;
    let mut at = 0;
    let mut digits = |at: &mut usize| {
        while let Some(digit) = rest.get(*at).map(|b| b.wrapping_sub(b'0')).filter(|&d| d <= 9) {
            mantissa = mantissa * 10 + u64::from(digit);
            *at += 1;
        }
    };
    digits(&mut at);
    if at == 0 {
        return None;
    }
    let mut fraction = 0;
    if signed_decimal && rest.get(at) == Some(&b'.') {
        at += 1;
        let first = at;
        digits(&mut at);
        fraction = at - first;
        if fraction == 0 {
            return None;
        }
    }
    if mantissa >= 1_000_000_000_000_000 {
        return None;
    }
    let value = mantissa as f64 / *SCALE.get(fraction)?;
    Some((if negative { -value } else { value }, begin + at))
}

/// The first seven tab-separated fields of `line`, trimmed, and the number of fields, as
/// `line.split('\t')` gives them. Split at each tab byte (the searcher of `str::split` costs
/// more than these short fields); a tab is ASCII, so every piece is a whole `str`.
fn tab_fields(line: &str) -> ([&str; 7], usize) {
    let (mut fields, mut count, mut start) = ([""; 7], 0, 0);
    let bytes = line.as_bytes();
    // Each tab ends a field, and the end of the line the last one.
    for at in (0..bytes.len()).filter(|&at| bytes[at] == b'\t').chain([bytes.len()]) {
        if let Some(slot) = fields.get_mut(count) {
            *slot = line[start..at].trim();
        }
        count += 1;
        start = at + 1;
    }
    (fields, count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tab_fields_are_those_of_str_split() {
        for line in ["", "\t", "a", "a\tb", "\ta\t", " a \t b\t\t", "é\tü\t1", "1\t2\t3\t4\t5\t6\t7\t8\t9"] {
            let split: Vec<&str> = line.split('\t').map(str::trim).collect();
            let (fields, count) = tab_fields(line);
            assert_eq!(count, split.len(), "{line:?}");
            assert_eq!(&fields[..count.min(7)], &split[..count.min(7)], "{line:?}");
        }
    }

    #[test]
    fn reads_botsort_lines_with_their_trailing_tab() {
        let text = "0\t1.000000\t0.000000\t0.000000\t0.000000\t1.000000\t0.000000\t\n\
                    1\t1.004654\t-0.003387\t2.570496\t0.003387\t1.004654\t-2.006500\t\n";
        let cmc = parse(Path::new("GMC-X.txt"), text).unwrap();
        assert_eq!(cmc.warps.len(), 2);
        assert_eq!(cmc.warps[0], IDENTITY);
        assert_eq!(cmc.warps[1], [1.004654, -0.003387, 2.570496, 0.003387, 1.004654, -2.0065]);
        assert_eq!(cmc.warp(2), Some(&cmc.warps[1]));
        assert_eq!(cmc.warp(0), None);
        assert_eq!(cmc.warp(3), None);
        assert!(cmc.check_covers(2).is_ok());
        let short = cmc.check_covers(3).unwrap_err().to_string();
        assert!(short.contains("GMC-X.txt") && short.contains("has 2 lines"), "{short}");
    }

    #[test]
    fn the_one_pass_reader_reads_what_the_line_reader_reads() {
        let mut random = mottrack_core::random::Random::new(23);
        let number = |random: &mut mottrack_core::random::Random| -> String {
            let digits = ["0", "00", "1", "12", "007", "123456", "9999999"][random.index(7)];
            let fraction = ["", ".0", ".5", ".000000", ".003387", ".12345678", ".0000001"][random.index(7)];
            let sign = if random.index(3) == 0 { "-" } else { "" };
            format!("{sign}{digits}{fraction}")
        };
        for _ in 0..300 {
            let lines = 1 + random.index(5);
            let mut text = String::new();
            for index in 0..lines {
                let fields: Vec<String> = (0..6).map(|_| number(&mut random)).collect();
                let tab = if random.index(2) == 0 { "\t" } else { "" };
                let newline = if index + 1 < lines || random.index(2) == 0 { "\n" } else { "" };
                text.push_str(&format!("{index}\t{}{tab}{newline}", fields.join("\t")));
            }
            let plain = parse_plain(text.as_bytes()).unwrap_or_else(|| panic!("{text:?}"));
            let lines = parse_lines(Path::new("GMC-Z.txt"), &text).unwrap().warps;
            let bits = |warps: &[Warp]| warps.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&plain), bits(&lines), "{text:?}");
        }
        // Any other form is left to the line reader.
        for text in [
            "",
            "0\t1\t0\t0\t0\t1\t0\n\n",
            "0\t1\t0\t0\t0\t1\t0\r\n",
            "0\t+1\t0\t0\t0\t1\t0\n",
            "0\t1e0\t0\t0\t0\t1\t0\n",
            "0\t1.\t0\t0\t0\t1\t0\n",
            "0\t.5\t0\t0\t0\t1\t0\n",
            "0\t 1\t0\t0\t0\t1\t0\n",
            "0\t1\t0\t0\t0\t1\n",
            "0\t1\t0\t0\t0\t1\t0\t0\n",
            "0\t1\t0\t0\t0\t1\t0\t\t\n",
            "1\t1\t0\t0\t0\t1\t0\n",
            "-0\t1\t0\t0\t0\t1\t0\n",
            "0.0\t1\t0\t0\t0\t1\t0\n",
            "0\t1.123456789\t0\t0\t0\t1\t0\n",
            "0\t1234567890123456\t0\t0\t0\t1\t0\n",
            "0\t0000000000000000000000001\t0\t0\t0\t1\t0\n",
        ] {
            assert_eq!(parse_plain(text.as_bytes()), None, "{text:?}");
        }
    }

    #[test]
    fn bad_lines_name_the_file_and_line() {
        for (text, expect) in [
            ("0\t1\t0\t0\t0\t1\t0\n1\t1\t0\t0\t0\t1\n", "GMC-Y.txt:2"),
            ("0\t1\t0\t0\t0\t1\tx\n", "H12"),
            ("0\t1\t0\t0\t0\t1\tinf\n", "finite"),
            ("1\t1\t0\t0\t0\t1\t0\n", "expected 0"),
            ("", "no lines"),
            ("0 1 0 0 0 1 0\n", "tab-separated"),
        ] {
            let error = parse(Path::new("GMC-Y.txt"), text).unwrap_err().to_string();
            assert!(error.contains("GMC-Y.txt") && error.contains(expect), "{text:?}: {error}");
        }
    }

    #[test]
    fn video_names_drop_the_detector_suffix() {
        assert_eq!(file_name("MOT17-05-FRCNN"), "GMC-MOT17-05.txt");
        assert_eq!(file_name("MOT17-09-SDP"), "GMC-MOT17-09.txt");
        assert_eq!(file_name("MOT17-02-DPM"), "GMC-MOT17-02.txt");
        assert_eq!(file_name("MOT20-01"), "GMC-MOT20-01.txt");
        assert_eq!(file_name("SYNTH-01"), "GMC-SYNTH-01.txt");
    }
}
