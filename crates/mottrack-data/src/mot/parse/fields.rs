//! Splitting one line of a MOTChallenge text file into numbers, as Python's csv reader and
//! `float()` read it: the general reader ([`split_line`]) and the fast path for the common
//! line ([`fast_line`]), which must agree wherever the fast path takes a line.

/// Why a line could not be split into numbers.
pub(super) enum LineProblem {
    /// Nothing but spaces.
    Empty,
    /// The 0-based column holds this text, which is not a number.
    NotANumber(usize, std::ops::Range<usize>),
}

/// Splits the line starting at `*position` into numbers (the first 8 go to `out`), moves
/// `*position` past its end, and returns the number of fields. Follows Python's csv
/// reader with `skipinitialspace`: spaces before a field are skipped, a trailing empty
/// field is dropped, and with the space delimiter runs of spaces separate fields.
#[inline]
pub(super) fn split_line(
    bytes: &[u8],
    position: &mut usize,
    delimiter: u8,
    out: &mut [f64; 8],
) -> Result<usize, LineProblem> {
    let n = bytes.len();
    let mut p = *position;
    let mut column = 0usize;
    loop {
        while p < n && bytes[p] == b' ' {
            p += 1;
        }
        if p >= n || bytes[p] == b'\n' || bytes[p] == b'\r' {
            // End of line right after a delimiter (or on a blank line).
            *position = skip_line_end(bytes, p);
            return if column == 0 { Err(LineProblem::Empty) } else { Ok(column) };
        }
        let start = p;
        let value = match fast_number(bytes, &mut p) {
            Some(value) => value,
            None => {
                p = start;
                while p < n && bytes[p] != delimiter && bytes[p] != b'\n' && bytes[p] != b'\r' {
                    p += 1;
                }
                match parse_number(&bytes[start..p]) {
                    Some(value) => value,
                    None => {
                        *position = skip_line_end(bytes, memchr_newline(&bytes[p..]) + p);
                        return Err(LineProblem::NotANumber(column, start..p));
                    }
                }
            }
        };
        if column < out.len() {
            out[column] = value;
        }
        column += 1;
        // The common case first: a delimiter directly followed by the next number.
        if delimiter != b' '
            && p + 1 < n
            && bytes[p] == delimiter
            && (bytes[p + 1].is_ascii_digit() || bytes[p + 1] == b'-')
        {
            p += 1;
            continue;
        }
        // Whitespace after a number is part of the field (float() strips it) or, with the
        // space delimiter, the delimiter itself.
        while p < n && (bytes[p] == b' ' || bytes[p] == b'\t') && bytes[p] != delimiter {
            p += 1;
        }
        if delimiter == b' ' {
            let before = p;
            while p < n && bytes[p] == b' ' {
                p += 1;
            }
            if p >= n || bytes[p] == b'\n' || bytes[p] == b'\r' {
                *position = skip_line_end(bytes, p);
                return Ok(column);
            }
            if p == before {
                // A number directly followed by something else.
                let end = p + memchr_newline(&bytes[p..]);
                *position = skip_line_end(bytes, end);
                return Err(LineProblem::NotANumber(column - 1, start..end));
            }
            continue;
        }
        if p >= n || bytes[p] == b'\n' || bytes[p] == b'\r' {
            *position = skip_line_end(bytes, p);
            return Ok(column);
        }
        if bytes[p] != delimiter {
            let mut end = p;
            while end < n && bytes[end] != delimiter && bytes[end] != b'\n' && bytes[end] != b'\r' {
                end += 1;
            }
            *position = skip_line_end(bytes, end + memchr_newline(&bytes[end..]));
            return Err(LineProblem::NotANumber(column - 1, start..end));
        }
        p += 1;
        // A delimiter at the end of the line: the trailing empty field is dropped.
        let mut q = p;
        while q < n && bytes[q] == b' ' {
            q += 1;
        }
        if q >= n || bytes[q] == b'\n' || bytes[q] == b'\r' {
            *position = skip_line_end(bytes, q);
            return Ok(column);
        }
    }
}

/// [`split_line`] for the common line only: numbers of at most 15 digits (`-` sign,
/// optional `.` and fraction) separated by single `delimiter`s (not a space), ending in
/// `\n`, `\r\n` or at the end of the data. Returns the number of fields and the position after the
/// line, or `None` (the line is then read by [`split_line`]); where it returns a value,
/// `out` and the result are those of [`split_line`].
#[inline]
pub(super) fn fast_line(bytes: &[u8], start: usize, delimiter: u8, out: &mut [f64; 8]) -> Option<(usize, usize)> {
    if delimiter == b' ' {
        return None;
    }
    let line = &bytes[start..];
    let mut i = 0usize;
    let mut column = 0usize;
    loop {
        let negative = line.get(i) == Some(&b'-');
        i += negative as usize;
        // The commonest field, one digit (a class, a flag, an id): no digit run to find.
        if let Some(&[first, next]) = line.get(i..i + 2).map(|pair| <&[u8; 2]>::try_from(pair).unwrap_or(&[0, 0])) {
            let digit = first.wrapping_sub(b'0');
            let crlf = next == b'\r' && line.get(i + 2) == Some(&b'\n');
            if digit <= 9 && (next == delimiter || next == b'\n' || crlf) {
                if column < out.len() {
                    let value = digit as f64;
                    out[column] = if negative { -value } else { value };
                }
                column += 1;
                i += 2 + crlf as usize;
                if next != delimiter {
                    return Some((column, start + i));
                }
                continue;
            }
        }
        let (integer, integer_digits) = digit_run(line, i);
        if integer_digits == 0 {
            return None;
        }
        i += integer_digits;
        let (mut mantissa, mut fraction) = (integer, 0usize);
        if line.get(i) == Some(&b'.') {
            let (value, digits) = digit_run(line, i + 1);
            i += 1 + digits;
            if integer_digits + digits > 15 {
                return None;
            }
            mantissa = integer * U64_POWERS_OF_TEN[digits] + value;
            fraction = digits;
        }
        // At most 15 digits: the mantissa (the digits read as one integer) is below 2^53
        // and exact before the one correctly rounded division, as in `fast_number`.
        if integer_digits + fraction > 15 {
            return None;
        }
        let value = mantissa as i64 as f64;
        let value = if fraction == 0 { value } else { value / POWERS_OF_TEN[fraction] };
        if column < out.len() {
            out[column] = if negative { -value } else { value };
        }
        column += 1;
        match line.get(i) {
            None => return Some((column, bytes.len())),
            Some(&b'\n') => return Some((column, start + i + 1)),
            Some(&b'\r') if line.get(i + 1) == Some(&b'\n') => return Some((column, start + i + 2)),
            Some(&c) if c == delimiter => i += 1,
            Some(_) => return None,
        }
    }
}

/// `10^k` for `k` in `0..=15`.
const U64_POWERS_OF_TEN: [u64; 16] = {
    let mut powers = [1u64; 16];
    let mut k = 1;
    while k < 16 {
        powers[k] = powers[k - 1] * 10;
        k += 1;
    }
    powers
};

/// The run of ASCII digits at `line[i..]`: its value (wrapping beyond 19 digits) and its
/// length. Up to 7 digits are found and converted with a few word operations when 8 bytes
/// are there; longer runs and the end of the data go digit by digit.
#[inline]
fn digit_run(line: &[u8], i: usize) -> (u64, usize) {
    if let Some(chunk) = line.get(i..i + 8) {
        let word = u64::from_le_bytes(chunk.try_into().unwrap_or([0; 8]));
        // Digits become their values 0..=9; every other byte becomes 10 or more (the map is
        // one to one and sends exactly b'0'..=b'9' to 0..=9).
        let values = word ^ 0x3030_3030_3030_3030;
        // The high bit of each byte that is 10 or more (a carry out of such a byte can only
        // mark a byte after it, so the lowest mark is exact).
        let not_digit = (values.wrapping_add(0x7676_7676_7676_7676) | values) & 0x8080_8080_8080_8080;
        let count = (not_digit.trailing_zeros() / 8) as usize;
        if count < 8 {
            if count == 0 {
                return (0, 0);
            }
            // The digits moved to the top bytes: leading zeros below them.
            return (eight_digits(values << (8 * (8 - count))), count);
        }
    }
    let mut value = 0u64;
    let mut k = i;
    while let Some(&c) = line.get(k) {
        let digit = c.wrapping_sub(b'0');
        if digit > 9 {
            break;
        }
        value = value.wrapping_mul(10).wrapping_add(digit as u64);
        k += 1;
    }
    (value, k - i)
}

/// The value of 8 decimal digits held one per byte (0..=9 each), the first (most
/// significant) in the lowest byte: pairs, then quadruples, then the whole.
#[inline]
fn eight_digits(digits: u64) -> u64 {
    let pairs = (digits.wrapping_mul(10)).wrapping_add(digits >> 8);
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const HIGH: u64 = 100 + (1_000_000 << 32);
    const LOW: u64 = 1 + (10_000 << 32);
    ((pairs & MASK).wrapping_mul(HIGH).wrapping_add(((pairs >> 16) & MASK).wrapping_mul(LOW))) >> 32
}

/// The position after the line end at `p` (`\n`, `\r\n`, `\r`, or the end of the data).
#[inline]
fn skip_line_end(bytes: &[u8], mut p: usize) -> usize {
    if p < bytes.len() && bytes[p] == b'\r' {
        p += 1;
    }
    if p < bytes.len() && bytes[p] == b'\n' {
        p += 1;
    }
    p
}

/// A plain decimal (`-12`, `3.25`) at `*p`, converted exactly (at most 2^53 as an integer
/// mantissa, at most 22 fraction digits: one correctly rounded division), if the text
/// there is one and is followed by a separator; moves `*p` past it.
#[inline]
fn fast_number(bytes: &[u8], p: &mut usize) -> Option<f64> {
    let n = bytes.len();
    let mut i = *p;
    let negative = i < n && bytes[i] == b'-';
    if negative || (i < n && bytes[i] == b'+') {
        i += 1;
    }
    let mut mantissa: u64 = 0;
    let mut digits = 0usize;
    while i < n && bytes[i].is_ascii_digit() {
        mantissa = mantissa.wrapping_mul(10).wrapping_add((bytes[i] - b'0') as u64);
        digits += 1;
        i += 1;
    }
    let mut fraction_digits = 0usize;
    if i < n && bytes[i] == b'.' {
        i += 1;
        while i < n && bytes[i].is_ascii_digit() {
            mantissa = mantissa.wrapping_mul(10).wrapping_add((bytes[i] - b'0') as u64);
            fraction_digits += 1;
            i += 1;
        }
    }
    digits += fraction_digits;
    if digits == 0 || digits > 19 || mantissa > (1u64 << 53) || fraction_digits > 22 {
        return None;
    }
    if i < n && !matches!(bytes[i], b',' | b' ' | b'\t' | b'\n' | b'\r') {
        return None;
    }
    *p = i;
    let value = mantissa as f64;
    let value = if fraction_digits == 0 { value } else { value / POWERS_OF_TEN[fraction_digits] };
    Some(if negative { -value } else { value })
}

pub(super) fn memchr_newline(bytes: &[u8]) -> usize {
    bytes.iter().position(|&b| b == b'\n').unwrap_or(bytes.len())
}

/// Exact powers of ten representable in f64.
const POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// Parses a decimal number as Python's `float()` does (correctly rounded; surrounding
/// whitespace allowed). Plain decimals with at most 15 significant digits take an exact
/// fast path (one correctly rounded multiplication or division by an exact power of ten);
/// everything else goes through the standard library's correctly rounded parser.
pub(crate) fn parse_number(field: &[u8]) -> Option<f64> {
    let field = field.trim_ascii();
    if field.is_empty() {
        return None;
    }
    let (negative, body) = match field[0] {
        b'-' => (true, &field[1..]),
        b'+' => (false, &field[1..]),
        _ => (false, field),
    };
    let mut mantissa: u64 = 0;
    let mut digits = 0usize;
    let mut fraction_digits = 0usize;
    let mut seen_point = false;
    let mut simple = !body.is_empty();
    for &b in body {
        match b {
            b'0'..=b'9' => {
                if mantissa == 0 && b == b'0' {
                    // leading zeros do not count as significant digits
                } else {
                    digits += 1;
                }
                mantissa = mantissa.wrapping_mul(10).wrapping_add((b - b'0') as u64);
                if seen_point {
                    fraction_digits += 1;
                }
            }
            b'.' if !seen_point => seen_point = true,
            _ => {
                simple = false;
                break;
            }
        }
    }
    if simple && digits <= 15 && fraction_digits <= 22 && body != b"." {
        let value = mantissa as f64;
        let value = if fraction_digits == 0 { value } else { value / POWERS_OF_TEN[fraction_digits] };
        return Some(if negative { -value } else { value });
    }
    std::str::from_utf8(field).ok()?.parse::<f64>().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_read_as_str_parse_reads_them() {
        let mut texts: Vec<String> =
            ["1.000000", "-0.000000", "0.003387", "-2.006500", "2.570496", "1.", ".5", "+1.25"]
                .iter()
                .map(|t| t.to_string())
                .collect();
        // Camera-motion values (BoT-SORT's GMC files), then a spread of values with 0 to 9 decimals, of every sign.
        let mut random = mottrack_core::random::Random::new(61);
        for _ in 0..20_000 {
            let state = random.next_u64();
            let decimals = (state % 10) as usize;
            let integer = (state >> 8) % 10_u64.pow(1 + (state % 14) as u32);
            let text = format!("{integer}");
            let (head, tail) = text.split_at(text.len().saturating_sub(decimals));
            let sign = if state & 1 == 0 { "-" } else { "" };
            texts.push(format!("{sign}{}.{tail}", if head.is_empty() { "0" } else { head }));
        }
        for text in &texts {
            let expected: f64 = text.parse().unwrap();
            let got = parse_number(text.as_bytes()).unwrap_or_else(|| panic!("{text} not read"));
            assert_eq!(got.to_bits(), expected.to_bits(), "{text}");
        }
        for other in ["", "-", ".", "1e5", "1.2.3", "nan", "inf", "0x10", "1234567890123456", "-.5e-3", "007"] {
            let expected = other.parse::<f64>().ok().map(f64::to_bits);
            assert_eq!(parse_number(other.as_bytes()).map(f64::to_bits), expected, "{other:?}");
        }
    }

    #[test]
    fn fast_number_path_agrees_with_the_standard_parser() {
        for text in [
            "0",
            "1",
            "-1",
            "440.55",
            "1418.85009765625",
            "0.1",
            ".5",
            "5.",
            "-0.0",
            "+3.25",
            "123456789012345",
            "0.000000000000000000001",
        ] {
            let expected: f64 = text.parse().unwrap();
            assert_eq!(parse_number(text.as_bytes()).unwrap().to_bits(), expected.to_bits(), "{text}");
        }
        assert_eq!(parse_number(b"1e-3"), Some(1e-3));
        assert_eq!(parse_number(b" 7 "), Some(7.0));
        assert_eq!(parse_number(b"12345678901234567890.5"), Some(12345678901234567890.5));
        assert_eq!(parse_number(b"abc"), None);
        assert_eq!(parse_number(b"."), None);
        assert_eq!(parse_number(b"-"), None);
        assert_eq!(parse_number(b""), None);
    }

    proptest::proptest! {
        /// Where the fast line reader takes a line, it reads what `split_line` reads: the
        /// same fields, bit for bit, the same count and the same end.
        #[test]
        fn the_fast_line_reader_agrees_with_split_line(
            tokens in proptest::collection::vec(proptest::sample::select(vec![
                "0", "7", "1015", "-", ".", "31", "000", "9999999", ",", ",", ",", "\t", " ", "\n", "\r", "\r\n", "x", "+", "e",
            ]), 0..40),
            delimiter in proptest::sample::select(b",\t ".to_vec()),
            start in 0usize..8,
        ) {
            let text = tokens.concat().into_bytes();
            let start = start.min(text.len());
            let (mut fast, mut general) = ([7.5f64; 8], [7.5f64; 8]);
            if let Some((columns, end)) = fast_line(&text, start, delimiter, &mut fast) {
                let mut position = start;
                let split = split_line(&text, &mut position, delimiter, &mut general);
                proptest::prop_assert!(matches!(split, Ok(c) if c == columns), "{:?}", String::from_utf8_lossy(&text));
                proptest::prop_assert_eq!(position, end);
                proptest::prop_assert_eq!(fast.map(f64::to_bits), general.map(f64::to_bits));
            }
        }
    }

    #[test]
    fn digit_runs_read_as_words_give_what_one_digit_at_a_time_gives() {
        let mut seed = 12345u64;
        for _ in 0..20000 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let length = (seed >> 60) as usize;
            let mut text: Vec<u8> = (0..length).map(|k| b'0' + ((seed >> (4 * k % 56)) % 10) as u8).collect();
            text.push([b',', b'.', b'\n', b'x', b'/', b':', 0x89, 0xff][(seed >> 33) as usize % 8]);
            text.extend(b"12345678".iter().take((seed >> 40) as usize % 9));
            for i in 0..text.len() {
                let mut value = 0u64;
                let count = text[i..].iter().take_while(|b| b.is_ascii_digit()).count();
                for &b in &text[i..i + count] {
                    value = value.wrapping_mul(10).wrapping_add((b - b'0') as u64);
                }
                assert_eq!(digit_run(&text, i), (value, count), "{:?} at {i}", String::from_utf8_lossy(&text));
            }
        }
    }

    #[test]
    fn the_fast_line_reader_takes_the_common_lines() {
        let mut out = [0.0; 8];
        let line = b"3,1,1015.31,-854.91,44.86,107.07,1,-1,-1,-1\n2";
        assert_eq!(fast_line(line, 0, b',', &mut out), Some((10, line.len() - 1)));
        assert_eq!(out, [3.0, 1.0, 1015.31, -854.91, 44.86, 107.07, 1.0, -1.0]);
        assert_eq!(fast_line(b"1\t2.", 0, b'\t', &mut out), Some((2, 4)));
        assert_eq!(fast_line(b"1,2\r\n", 0, b',', &mut out), Some((2, 5)));
        assert_eq!(fast_line(b"1,2.5\r\n3", 0, b',', &mut out), Some((2, 7)));
        for other in [
            &b"1,2\r"[..],
            b"1,2\rx",
            b"1,2.5\r3\n",
            b"1,2,\n",
            b".5,1\n",
            b"1, 2\n",
            b"1234567890123456\n",
            b"\n",
            b"",
        ] {
            assert_eq!(fast_line(other, 0, b',', &mut out), None, "{}", String::from_utf8_lossy(other));
        }
    }
}
