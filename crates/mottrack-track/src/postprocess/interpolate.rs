//! Linear gap interpolation equal to `dti` of ByteTrack's `tools/interpolation.py`
//! ("disconnected track interpolation"; ByteTrack and OC-SORT apply it to their MOT17/MOT20
//! results).
//!
//! For every track with at least [`Interpolation::min_track_len`] rows, every pair of
//! consecutive rows of that track (in input order) whose frames `a < b` are more than one and
//! at most `max_gap + 1` apart gets one new row per missing frame `f` in `a+1..b`, with each
//! box component `(f − a) · (right − left) / (b − a) + left` in float64, in that operation
//! order (as numpy evaluates dti's expression). dti's `n_min` and `n_dti` map to
//! `min_track_len = n_min + 1` (its test is `n_frame > n_min`) and `max_gap = n_dti − 2` (its
//! test is `1 < b − a < n_dti`); its defaults `n_min = 25, n_dti = 20` are
//! [`Interpolation::DTI_DEFAULTS`], its `__main__`'s `n_min = 5` is [`Interpolation::DTI_MAIN`].
//! As in dti (whose per-track dict is keyed by frame), a frame produced twice for one track,
//! possible only when the track's rows are not in frame order, keeps the later box at the
//! first position.
//!
//! Order of the result: dti concatenates, per track id ascending, the track's rows in input
//! order followed by its new rows in frame order, and then sorts by frame with numpy's
//! unstable quicksort, so its order within a frame is not portable. Here the same
//! concatenation is sorted by frame with a *stable* sort: within a frame rows come by
//! ascending id, and (only with duplicate input rows) original rows before new ones.

use mottrack_data::mot::rows::{ResultRow, push_fixed2, push_integer};

/// Parameters of [`interpolate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interpolation {
    /// G: fill gaps of at most G missing frames; 0 turns interpolation off.
    pub max_gap: u32,
    /// L: only tracks with at least L rows are interpolated.
    pub min_track_len: usize,
}

impl Interpolation {
    /// dti's defaults `n_min=25, n_dti=20`: G = 18, L = 26.
    pub const DTI_DEFAULTS: Self = Self { max_gap: 18, min_track_len: 26 };
    /// dti as ByteTrack's `interpolation.py` `__main__` calls it, `n_min=5, n_dti=20`: G = 18, L = 6.
    pub const DTI_MAIN: Self = Self { max_gap: 18, min_track_len: 6 };
}

/// A result row after interpolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputRow {
    pub row: ResultRow,
    /// Whether [`interpolate`] created it (false: an input row, unchanged).
    pub interpolated: bool,
}

/// One sequence's `rows` with the interpolated rows added, in the order documented in the
/// module comment. With `max_gap == 0` the rows come back unchanged, sorted by frame (stable).
pub fn interpolate(rows: &[ResultRow], params: Interpolation) -> Vec<OutputRow> {
    let mut out: Vec<OutputRow> = Vec::with_capacity(rows.len() + rows.len() / 8);
    interpolate_by_id(rows, params, |row, interpolated| out.push(OutputRow { row, interpolated }));
    out.sort_by_key(|r| r.row.frame);
    out
}

/// [`interpolate`]'s rows before its sort by frame, each passed to `push` with whether it is
/// new: per id ascending, the id's rows in input order, then its new rows in frame order.
pub(crate) fn interpolate_by_id(rows: &[ResultRow], params: Interpolation, mut push: impl FnMut(ResultRow, bool)) {
    // Indices grouped by id ascending, each group in input order.
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by_key(|&i| rows[i].id);
    let mut new_rows: Vec<ResultRow> = Vec::new();
    for track in order.chunk_by(|&a, &b| rows[a].id == rows[b].id) {
        for &i in track {
            push(rows[i], false);
        }
        if params.max_gap > 0 && track.len() >= params.min_track_len {
            new_rows.clear();
            fill_track(rows, track, params.max_gap, &mut new_rows);
            for &row in &new_rows {
                push(row, true);
            }
        }
    }
}

/// dti's inner loop for one track: appends its new rows to `new_rows` (dict semantics).
fn fill_track(rows: &[ResultRow], track: &[usize], max_gap: u32, new_rows: &mut Vec<ResultRow>) {
    let mut highest: Option<u32> = None;
    for pair in track.windows(2) {
        let (left, right) = (rows[pair[0]], rows[pair[1]]);
        let gap = i64::from(right.frame) - i64::from(left.frame);
        if gap <= 1 || gap > i64::from(max_gap) + 1 {
            continue;
        }
        let span = gap as f64;
        let (l, r) = (left.tlwh, right.tlwh);
        for step in 1..gap {
            let frame = left.frame + step as u32;
            let t = step as f64;
            let mut tlwh = l;
            tlwh.x = t * (r.x - l.x) / span + l.x;
            tlwh.y = t * (r.y - l.y) / span + l.y;
            tlwh.w = t * (r.w - l.w) / span + l.w;
            tlwh.h = t * (r.h - l.h) / span + l.h;
            let row = ResultRow { frame, id: left.id, tlwh };
            match highest {
                Some(top) if frame <= top => match new_rows.iter_mut().find(|n| n.frame == frame) {
                    Some(existing) => *existing = row,
                    None => new_rows.push(row),
                },
                _ => {
                    highest = Some(frame);
                    new_rows.push(row);
                }
            }
        }
    }
}

/// Formats rows as a MOTChallenge result file, `frame,id,x,y,w,h,1,-1,-1,-1` per row, like
/// [`mottrack_data::mot::rows::format_rows`]: input rows keep its `%.2f` boxes, interpolated
/// rows print each box number as Rust's `{}` of the f64, the shortest decimal that parses
/// back to the same double, without exponent (e.g. `581.2425000000001`, `19.857499999999998`,
/// `117`, `-0`), so no precision is lost.
pub fn format_output_rows(rows: &[OutputRow]) -> String {
    // About 48 bytes a `%.2f` row, 96 a row of shortest decimals.
    let full = rows.iter().filter(|r| r.interpolated).count();
    let mut text = String::with_capacity(rows.len() * 48 + full * 48);
    for OutputRow { row, interpolated } in rows {
        push_output_row(&mut text, row, *interpolated);
    }
    text
}

/// Appends `row` as [`format_output_rows`] writes it: its box with two decimals (`full`
/// false) or every digit (`full` true).
pub(crate) fn push_output_row(text: &mut String, row: &ResultRow, full: bool) {
    push_integer(text, u128::from(row.frame));
    text.push(',');
    push_integer(text, u128::from(row.id));
    text.push(',');
    let b = row.tlwh;
    for value in [b.x, b.y, b.w, b.h] {
        if full {
            push_shortest(text, value);
        } else {
            push_fixed2(text, value);
        }
        text.push(',');
    }
    text.push_str("1,-1,-1,-1\n");
}

/// Appends `value` exactly as `{}` prints it (the shortest decimal that parses back to it,
/// the closest of them, without exponent): zmij's digits, with its `.0` of whole numbers
/// dropped, where they are sure to be the same (see [`may_tie`]); otherwise `{}` itself.
fn push_shortest(text: &mut String, value: f64) {
    let mut buffer = zmij::Buffer::new();
    let printed = buffer.format_finite(value);
    // An exponent (`e`, a sign, at most three digits) ends the text.
    let bytes = printed.as_bytes();
    if !bytes[bytes.len().saturating_sub(5)..].contains(&b'e') {
        if !may_tie(value) {
            text.push_str(printed.strip_suffix(".0").unwrap_or(printed));
            return;
        }
        if push_tie(text, value, printed) {
            return;
        }
    }
    use std::fmt::Write;
    let _ = write!(text, "{value}");
}

/// What `{}` prints for a `value` that [`may_tie`] whose zmij digits are `printed`, when
/// that is sure without `{}` itself: `value` (normal, not whole) is `M / 2^f` exactly (M
/// odd), whose decimal expansion has exactly `f` digits after the point, and a midpoint of
/// two decimals of `p` digits after the point has exactly `p + 1`. So unless `f = p + 1`
/// there is no tie and the digits are `{}`'s; in a tie `{}` takes the candidate of larger
/// magnitude when it reads back as `value` (zmij the even one). Appends it to `text` and
/// says so when sure.
fn push_tie(text: &mut String, value: f64, printed: &str) -> bool {
    match tie_upper(value, printed) {
        Some(Some(upper)) => text.push_str(upper.text()),
        Some(None) => text.push_str(printed),
        None => return false,
    }
    true
}

/// A short decimal kept on the stack.
struct Short {
    bytes: [u8; 40],
    len: usize,
}

impl Short {
    fn text(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or_default()
    }
}

/// [`push_tie`]'s choice: `Some(None)` zmij's digits, `Some(Some(upper))` the upper
/// candidate, `None` not sure.
fn tie_upper(value: f64, printed: &str) -> Option<Option<Short>> {
    let bits = value.to_bits();
    let (exponent, mantissa, fraction_bits) = binary_parts(value);
    if exponent == 0 || exponent == 0x7ff || fraction_bits <= 0 || fraction_bits > 32 {
        return None;
    }
    let (whole, fraction) = printed.trim_start_matches('-').split_once('.')?;
    if fraction_bits as usize != fraction.len() + 1 {
        return Some(None);
    }
    // Both scaled by 10^f: the exact value M * 5^f and zmij's digits * 10.
    let odd = u128::from(mantissa >> mantissa.trailing_zeros());
    let exact = odd.checked_mul(5_u128.checked_pow(fraction_bits as u32)?)?;
    let digits = whole
        .bytes()
        .chain(fraction.bytes())
        .try_fold(0_u128, |n, b| n.checked_mul(10)?.checked_add(u128::from(b.wrapping_sub(b'0'))))?;
    if digits.checked_mul(10)? > exact {
        return Some(None);
    }
    // zmij's is the lower candidate: the upper one is its last digit plus one (a 9 would
    // carry: not sure), if it reads back.
    let last = *printed.as_bytes().last()?;
    if !last.is_ascii_digit() || last == b'9' {
        return None;
    }
    let mut candidate = Short { bytes: [0; 40], len: printed.len() };
    candidate.bytes.get_mut(..printed.len())?.copy_from_slice(printed.as_bytes());
    candidate.bytes[printed.len() - 1] = last + 1;
    match candidate.text().parse::<f64>() {
        Ok(back) if back.to_bits() == bits => Some(Some(candidate)),
        Ok(_) => Some(None),
        Err(_) => None,
    }
}

/// `value`'s biased exponent, its mantissa with the implicit bit, and (for a normal value)
/// the number of binary digits after the point of its exact value `M / 2^fraction_bits`
/// (M odd).
fn binary_parts(value: f64) -> (i32, u64, i32) {
    let bits = value.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let mantissa = (bits & ((1_u64 << 52) - 1)) | (1_u64 << 52);
    (exponent, mantissa, 52 - (exponent - 1023) - mantissa.trailing_zeros() as i32)
}

/// Whether two shortest decimals of `value` can be equally close (zmij then takes the even
/// one, `{}` the upper one), or `value` is 0, subnormal, whole or not finite. A tie needs
/// the exact value `M / 2^k` (M odd), whose decimal expansion has `k` digits after the
/// point, to have at most 18 significant digits (17 printed plus a final 5): at least
/// `k + floor(log10 |value|) + 1`, bounded below through the binary exponent.
fn may_tie(value: f64) -> bool {
    let (exponent, _, fraction_bits) = binary_parts(value);
    if exponent == 0 || exponent == 0x7ff {
        return true;
    }
    // 2^binary <= |value| < 2^(binary + 1).
    let binary = exponent - 1023;
    let decimal = (f64::from(binary) * std::f64::consts::LOG10_2).floor() as i32;
    let significant_digits_at_least = fraction_bits + decimal + 1;
    fraction_bits <= 0 || significant_digits_at_least <= 18
}

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_core::geometry::Tlwh;

    fn row(frame: u32, id: u64, x: f64) -> ResultRow {
        ResultRow { frame, id, tlwh: Tlwh::new(x, 2.0 * x, 10.0, 20.0 + x) }
    }

    /// `push_shortest` prints what `{}` prints, on box-like values, their neighbours, whole
    /// numbers, signed zeros, tiny and huge values and random bit patterns.
    #[test]
    fn the_shortest_printer_equals_display() {
        let mut random = mottrack_core::random::Random::new(62);
        let mut values = vec![0.0, -0.0, 1.0, -1.0, 117.0, 1e15, 1e16, 1e17, 1e-5, 1e-4, 1e-7, 0.1, 0.3, f64::MAX];
        values.extend([f64::MIN_POSITIVE, 5e-324, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 123456789012345680.0]);
        // Ties of two 17-digit decimals: zmij and `{}` round them differently.
        values.extend([f64::from_bits(0xc2ef_2d08_c1b7_47a4), 1234.0 + 2f64.powi(-14), 0.5 + 2f64.powi(-20)]);
        for k in 1..60 {
            let v = random.range(-100.0, 2000.0);
            values.extend([(v * 2f64.powi(k)).round() / 2f64.powi(k), 2f64.powi(k), 2f64.powi(-k), 2f64.powi(k) * 0.1]);
            values.extend([f64::from_bits(2f64.powi(k).to_bits() - 1), f64::from_bits(2f64.powi(-k).to_bits() - 1)]);
        }
        for _ in 0..200_000 {
            let v = random.range(-100.0, 2000.0);
            values.extend([v, (v * 100.0).round() / 100.0, v.round(), f64::from_bits(v.to_bits() + 1)]);
            values.push(v / 3.0 * 7.0 + 0.1);
            // Few significant bits (float32 values, GSI's cancellations): ties are common.
            values.extend([f64::from(v as f32), -f64::from((v / 7.0) as f32), f64::from((v * 1e-3) as f32)]);
            values.push((v * 2f64.powi(20)).round() / 2f64.powi(20 + random.index(12) as i32));
            let bits = ((random.range(0.0, 1.0) * 2f64.powi(32)) as u64) << 32
                | (random.range(0.0, 1.0) * 2f64.powi(32)) as u64;
            values.push(f64::from_bits(bits));
        }
        for v in values {
            let mut text = String::new();
            push_shortest(&mut text, v);
            assert_eq!(text, format!("{v}"), "{:#x}", v.to_bits());
        }
    }

    fn frames_of(out: &[OutputRow], id: u64) -> Vec<(u32, bool)> {
        out.iter().filter(|r| r.row.id == id).map(|r| (r.row.frame, r.interpolated)).collect()
    }

    #[test]
    fn fills_gaps_up_to_max_gap_only_for_long_tracks() {
        // id 1: frames 1, 3 (gap 1), 6 (gap 2), 10 (gap 3); id 2 has too few rows.
        let rows = [row(1, 1, 0.0), row(3, 1, 2.0), row(6, 1, 5.0), row(10, 1, 9.0), row(1, 2, 0.0), row(5, 2, 4.0)];
        let params = Interpolation { max_gap: 2, min_track_len: 4 };
        let out = interpolate(&rows, params);
        assert_eq!(
            frames_of(&out, 1),
            vec![(1, false), (2, true), (3, false), (4, true), (5, true), (6, false), (10, false)]
        );
        assert_eq!(frames_of(&out, 2), vec![(1, false), (5, false)]);
        // Linear: x = frame - 1 on this track.
        for r in out.iter().filter(|r| r.interpolated) {
            assert_eq!(r.row.tlwh.x, f64::from(r.row.frame - 1));
        }
        // Exactly L rows qualify (dti: n_frame > n_min = L - 1).
        let out = interpolate(&rows, Interpolation { max_gap: 3, min_track_len: 2 });
        assert_eq!(frames_of(&out, 2).len(), 5);
        let off = interpolate(&rows, Interpolation { max_gap: 0, min_track_len: 0 });
        assert!(off.iter().all(|r| !r.interpolated) && off.len() == rows.len());
    }

    #[test]
    fn order_is_by_frame_then_id() {
        let rows = [row(4, 7, 1.0), row(1, 7, 0.0), row(1, 3, 0.0), row(3, 3, 1.0)];
        let out = interpolate(&rows, Interpolation { max_gap: 5, min_track_len: 2 });
        let keys: Vec<(u32, u64)> = out.iter().map(|r| (r.row.frame, r.row.id)).collect();
        // id 7's rows are out of frame order (4 then 1): no gap is filled, as in dti.
        assert_eq!(keys, vec![(1, 3), (1, 7), (2, 3), (3, 3), (4, 7)]);
    }

    #[test]
    fn writer_keeps_fixed2_for_inputs_and_full_precision_for_new_rows() {
        let rows = [
            ResultRow { frame: 1, id: 1, tlwh: Tlwh::new(0.1, 0.2, 10.0, 20.0) },
            ResultRow { frame: 4, id: 1, tlwh: Tlwh::new(0.4, 0.3, 10.0, 21.0) },
        ];
        let out = interpolate(&rows, Interpolation { max_gap: 2, min_track_len: 1 });
        let text = format_output_rows(&out);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "1,1,0.10,0.20,10.00,20.00,1,-1,-1,-1");
        assert_eq!(lines[3], "4,1,0.40,0.30,10.00,21.00,1,-1,-1,-1");
        for (line, r) in lines.iter().zip(&out).filter(|(_, r)| r.interpolated) {
            let fields: Vec<f64> = line.split(',').skip(2).take(4).map(|f| f.parse().unwrap()).collect();
            let b = r.row.tlwh;
            assert_eq!(fields, vec![b.x, b.y, b.w, b.h], "{line}");
        }
        // 1 * (0.4 - 0.1) / 3 + 0.1 in float64.
        assert_eq!(lines[1], "2,1,0.2,0.23333333333333334,10,20.333333333333332,1,-1,-1,-1");
    }
}
