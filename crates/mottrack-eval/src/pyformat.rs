//! Python's number formatting, as TrackEval's output files use it (evaluation.md §6):
//! [`repr`] is `repr(float)` / `str(float)` (shortest round-trip digits, `.0` on integral
//! values, exponent below 1e-4 and from 1e16), [`general`] is `'{0:1.5g}'.format(x)`-style
//! `%g` with a given number of significant digits (round-half-even on the exact binary
//! value, trailing zeros stripped, exponent below 1e-4 and from 10^precision).

/// The sign, decimal digits (no leading zeros) and exponent of a finite non-zero `x` as
/// Rust's `{:e}`/`{:.Ne}` print it: `x = ±d.ddd × 10^exponent`.
fn split_scientific(text: &str) -> (bool, String, i32) {
    let (negative, body) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text),
    };
    let (mantissa, exponent) = body.split_once('e').unwrap_or((body, "0"));
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    (negative, digits, exponent.parse().unwrap_or(0))
}

/// Special values as Python prints them, or `None` for finite non-zero values.
fn special(x: f64, zero: &str) -> Option<String> {
    if x.is_nan() {
        Some("nan".into())
    } else if x.is_infinite() {
        Some(if x > 0.0 { "inf" } else { "-inf" }.into())
    } else if x == 0.0 {
        Some(if x.is_sign_negative() { format!("-{zero}") } else { zero.to_string() })
    } else {
        None
    }
}

/// `digits` (at least one) scaled by `10^exponent` (first digit's place) in fixed notation.
fn fixed(digits: &str, exponent: i32, force_fraction: bool) -> String {
    let mut out = String::new();
    if exponent >= 0 {
        let integer_len = exponent as usize + 1;
        if digits.len() <= integer_len {
            out.push_str(digits);
            out.extend(std::iter::repeat_n('0', integer_len - digits.len()));
            if force_fraction {
                out.push_str(".0");
            }
        } else {
            out.push_str(&digits[..integer_len]);
            out.push('.');
            out.push_str(&digits[integer_len..]);
        }
    } else {
        out.push_str("0.");
        out.extend(std::iter::repeat_n('0', (-exponent - 1) as usize));
        out.push_str(digits);
    }
    out
}

/// `d.ddde±XX` with at least two exponent digits, as Python writes exponents.
fn scientific(digits: &str, exponent: i32) -> String {
    let mut out = digits[..1].to_string();
    if digits.len() > 1 {
        out.push('.');
        out.push_str(&digits[1..]);
    }
    out.push('e');
    out.push(if exponent < 0 { '-' } else { '+' });
    out.push_str(&format!("{:02}", exponent.unsigned_abs()));
    out
}

/// Python's `repr(x)` for a float (also `str(x)`, and what `csv.writer` writes).
pub fn repr(x: f64) -> String {
    if let Some(text) = special(x, "0.0") {
        return text;
    }
    let (negative, digits, exponent) = split_scientific(&format!("{x:e}"));
    let body =
        if (-4..16).contains(&exponent) { fixed(&digits, exponent, true) } else { scientific(&digits, exponent) };
    if negative { format!("-{body}") } else { body }
}

/// Python's `format(x, 'g')` with `precision` significant digits (`'{0:1.5g}'` is
/// `general(x, 5)`).
pub(crate) fn general(x: f64, precision: usize) -> String {
    if let Some(text) = special(x, "0") {
        return text;
    }
    let precision = precision.max(1);
    // Rust's exact formatting rounds half to even on the exact binary value, as Python does.
    let (negative, digits, exponent) = split_scientific(&format!("{:.*e}", precision - 1, x));
    let digits = digits.trim_end_matches('0');
    let digits = if digits.is_empty() { "0" } else { digits };
    let body = if exponent >= -4 && exponent < precision as i32 {
        fixed(digits, exponent, false)
    } else {
        scientific(digits, exponent)
    };
    if negative { format!("-{body}") } else { body }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repr_matches_python() {
        let cases = [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (222.0, "222.0"),
            (0.5, "0.5"),
            (0.1, "0.1"),
            (0.15000000000000002, "0.15000000000000002"),
            (0.549351167667314, "0.549351167667314"),
            (1e-5, "1e-05"),
            (0.0001, "0.0001"),
            (1.5e-7, "1.5e-07"),
            (1e16, "1e+16"),
            (1e15, "1000000000000000.0"),
            (123456789.125, "123456789.125"),
            (-0.1049683083637143, "-0.1049683083637143"),
            (1e22, "1e+22"),
            (2.5e-300, "2.5e-300"),
            (f64::INFINITY, "inf"),
            (f64::NAN, "nan"),
        ];
        for (x, expected) in cases {
            assert_eq!(repr(x), expected, "repr({x:e})");
        }
    }

    #[test]
    fn general_matches_python_1_5g() {
        let cases = [
            (0.0, "0"),
            (100.0, "100"),
            (62.5, "62.5"),
            (-39.28571428, "-39.286"),
            (0.1012317975673132, "0.10123"),
            (55.51155115511551, "55.512"),
            (39.99570912884786, "39.996"),
            (1.23456e-5, "1.2346e-05"),
            (-123456.0, "-1.2346e+05"),
            (99999.5, "1e+05"),
            (12345.5, "12346"),
            (0.125, "0.125"),
            (0.00012345, "0.00012345"),
            (33.33333333333333, "33.333"),
            (4.2125, "4.2125"),
        ];
        for (x, expected) in cases {
            assert_eq!(general(x, 5), expected, "general({x:e}, 5)");
        }
        // Ties on the exact binary value round half to even, as Python does.
        assert_eq!(general(0.125, 2), "0.12");
        assert_eq!(general(0.375, 2), "0.38");
        assert_eq!(general(2.5, 1), "2");
    }
}
