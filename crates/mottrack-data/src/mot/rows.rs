//! MOTChallenge result rows and their writer: `frame,id,x,y,w,h,1,-1,-1,-1`, boxes with two
//! decimals exactly as Python's `%.2f` prints them (what Deep SORT writes).

use mottrack_core::geometry::Tlwh;

/// One row of a MOTChallenge result file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResultRow {
    /// 1-based frame.
    pub frame: u32,
    /// Track identity.
    pub id: u64,
    /// The box.
    pub tlwh: Tlwh,
}

/// Formats rows as a MOTChallenge result file: `frame,id,x,y,w,h,1,-1,-1,-1`, boxes with
/// two decimals (Python's `%.2f`: round half to even on the exact binary value).
pub fn format_rows(rows: &[ResultRow]) -> String {
    let mut text = String::with_capacity(rows.len() * 48);
    for row in rows {
        let b = row.tlwh;
        push_integer(&mut text, u128::from(row.frame));
        text.push(',');
        push_integer(&mut text, u128::from(row.id));
        text.push(',');
        for value in [b.x, b.y, b.w, b.h] {
            push_fixed2(&mut text, value);
            text.push(',');
        }
        text.push_str("1,-1,-1,-1\n");
    }
    text
}

/// Appends `value` with exactly two decimals, rounded half to even on the exact binary
/// value (what Python's `%.2f` and Rust's `{:.2}` print), without the general float
/// formatting machinery (see [`fixed2_hundredths`]).
pub fn push_fixed2(text: &mut String, value: f64) {
    use std::fmt::Write;
    let Some((negative, hundredths)) = fixed2_hundredths(value) else {
        let _ = write!(text, "{value:.2}");
        return;
    };
    if let Ok(small) = u64::try_from(hundredths) {
        push_hundredths(text, negative, small);
        return;
    }
    if negative {
        text.push('-');
    }
    push_integer(text, hundredths / 100);
    text.push('.');
    let cents = (hundredths % 100) as u8;
    text.push(char::from(b'0' + cents / 10));
    text.push(char::from(b'0' + cents % 10));
}

/// The number the `%.2f` text of `value` ([`push_fixed2`]) reads back as, computed without
/// text: `hundredths / 100` is the correctly rounded quotient of two exact doubles, which is
/// the double nearest the decimal, as a correct parser gives it.
pub fn fixed2_value(value: f64) -> f64 {
    match fixed2_hundredths(value) {
        Some((negative, hundredths)) if hundredths < 1 << 53 => {
            let magnitude = hundredths as f64 / 100.0;
            if negative { -magnitude } else { magnitude }
        }
        _ => {
            let mut text = String::new();
            push_fixed2(&mut text, value);
            text.parse().unwrap_or(value)
        }
    }
}

/// `value` rounded to hundredths, half to even on the exact binary value: (sign, |hundredths|).
/// The value is `m * 2^-k` exactly, so `round(100 m / 2^k)` is an integer division with the
/// remainder deciding the rounding. `None` for NaN, infinities and |value| >= 2^63, which
/// are left to the general formatter.
fn fixed2_hundredths(value: f64) -> Option<(bool, u128)> {
    let bits = value.to_bits();
    let negative = bits >> 63 == 1;
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1_u64 << 52) - 1);
    let (mantissa, shift) = match exponent {
        0 => (fraction, 1074),
        0x7ff => return None,
        _ => (fraction | (1_u64 << 52), 1075 - exponent),
    };
    if (1..64).contains(&shift) {
        // |value| < 2^52 (every box coordinate): `100 m < 2^60` fits in 64 bits.
        let scaled = mantissa * 100;
        let quotient = scaled >> shift;
        let remainder = scaled & ((1_u64 << shift) - 1);
        let half = 1_u64 << (shift - 1);
        let hundredths =
            if remainder > half || (remainder == half && quotient & 1 == 1) { quotient + 1 } else { quotient };
        return Some((negative, u128::from(hundredths)));
    }
    let hundredths: u128 = if shift <= 0 {
        if shift < -10 {
            return None;
        }
        (u128::from(mantissa) << -shift) * 100
    } else if shift >= 120 {
        0
    } else {
        let scaled = u128::from(mantissa) * 100;
        let quotient = scaled >> shift;
        let remainder = scaled & ((1_u128 << shift) - 1);
        let half = 1_u128 << (shift - 1);
        if remainder > half || (remainder == half && quotient & 1 == 1) { quotient + 1 } else { quotient }
    };
    Some((negative, hundredths))
}

/// `"00"`, `"01"`, ..., `"99"`: two digits per table entry.
const DIGIT_PAIRS: &[u8; 200] = b"\
0001020304050607080910111213141516171819\
2021222324252627282930313233343536373839\
4041424344454647484950515253545556575859\
6061626364656667686970717273747576777879\
8081828384858687888990919293949596979899";

/// Room for the longest number these writers produce: `-` and 20 digits, or `-`, 18
/// digits, `.` and two decimals.
const NUMBER: usize = 24;

/// A number's ASCII bytes, written backwards to end at [`NUMBER`]; the second half is
/// slack so that a fixed-size copy of [`NUMBER`] bytes from any start stays inside.
struct Digits {
    bytes: [u8; 2 * NUMBER],
    start: usize,
}

impl Digits {
    #[inline(always)]
    fn new() -> Self {
        Self { bytes: [0; 2 * NUMBER], start: NUMBER }
    }

    /// Prepends two digits `pair` (< 100).
    #[inline(always)]
    fn pair(&mut self, pair: u64) {
        let at = 2 * pair as usize;
        self.start -= 2;
        self.bytes[self.start..self.start + 2].copy_from_slice(&DIGIT_PAIRS[at..at + 2]);
    }

    /// Prepends one byte.
    #[inline(always)]
    fn byte(&mut self, byte: u8) {
        self.start -= 1;
        self.bytes[self.start] = byte;
    }

    /// Prepends the decimal digits of `value` (at least one).
    #[inline(always)]
    fn integer(&mut self, mut value: u64) {
        while value >= 100 {
            self.pair(value % 100);
            value /= 100;
        }
        if value >= 10 {
            self.pair(value);
        } else {
            self.byte(b'0' + value as u8);
        }
    }

    /// Appends the bytes written to `text`.
    #[inline(always)]
    fn append_to(&self, text: &mut String) {
        let len = NUMBER - self.start;
        // SAFETY: the bytes are ASCII digits, '.' and '-', so the string stays UTF-8; the
        // fixed-size copy reads `start..start + NUMBER`, inside `bytes` (start <= NUMBER),
        // and writes into the `NUMBER` bytes reserved just before; only `len` of them are
        // kept.
        unsafe {
            let vec = text.as_mut_vec();
            vec.reserve(NUMBER);
            let end = vec.len();
            std::ptr::copy_nonoverlapping(self.bytes.as_ptr().add(self.start), vec.as_mut_ptr().add(end), NUMBER);
            vec.set_len(end + len);
        }
    }
}

/// Appends `-`? `hundredths / 100` `.` two digits.
fn push_hundredths(text: &mut String, negative: bool, hundredths: u64) {
    let mut digits = Digits::new();
    digits.pair(hundredths % 100);
    digits.byte(b'.');
    digits.integer(hundredths / 100);
    if negative {
        digits.byte(b'-');
    }
    digits.append_to(text);
}

/// Appends the decimal digits of `value` (what `{}` prints).
pub fn push_integer(text: &mut String, mut value: u128) {
    if let Ok(small) = u64::try_from(value) {
        push_integer64(text, small);
        return;
    }
    let mut digits = [0_u8; 40];
    let mut start = digits.len();
    loop {
        start -= 1;
        digits[start] = b'0' + (value % 10) as u8;
        value /= 10;
        if value == 0 {
            break;
        }
    }
    for &digit in &digits[start..] {
        text.push(char::from(digit));
    }
}

/// [`push_integer`] in 64-bit arithmetic.
fn push_integer64(text: &mut String, value: u64) {
    let mut digits = Digits::new();
    digits.integer(value);
    digits.append_to(text);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fixed2(value: f64) -> String {
        let mut text = String::new();
        push_fixed2(&mut text, value);
        text
    }

    #[test]
    fn fixed2_matches_the_standard_formatter_on_edge_cases() {
        for value in [
            0.0,
            -0.0,
            0.125,
            0.375,
            2.675,
            1.005,
            -0.001,
            -0.005,
            0.005,
            0.015,
            0.025,
            99.995,
            1e-300,
            5e-324,
            -5e-324,
            123456789.125,
            4503599627370495.5,
            9007199254740993.0,
            1e18,
            -1e18,
            0.994999999999,
            0.995,
        ] {
            assert_eq!(fixed2(value), format!("{value:.2}"), "{value:e}");
        }
    }

    proptest! {
        #[test]
        fn fixed2_matches_the_standard_formatter(value in -1e7..1e7f64, hundredths in -100_000_000i64..100_000_000) {
            prop_assert_eq!(fixed2(value), format!("{value:.2}"));
            // Values near a two-decimal tie.
            let near = hundredths as f64 / 100.0 + 0.005;
            prop_assert_eq!(fixed2(near), format!("{near:.2}"));
        }

        #[test]
        fn fixed2_value_is_the_text_read_back(value in -1e7..1e7f64, hundredths in -100_000_000i64..100_000_000, bits in any::<u64>()) {
            let near = hundredths as f64 / 100.0 + 0.005;
            for v in [value, near, hundredths as f64 / 100.0, f64::from_bits(bits)] {
                let back: f64 = fixed2(v).parse().unwrap();
                prop_assert_eq!(fixed2_value(v).to_bits(), back.to_bits(), "{:e}", v);
            }
        }

        #[test]
        fn fixed2_matches_on_any_bit_pattern(bits in any::<u64>()) {
            let value = f64::from_bits(bits);
            prop_assert_eq!(fixed2(value), format!("{value:.2}"));
        }
    }

    #[test]
    fn digit_pairs_and_integers() {
        for n in 0..100_u64 {
            assert_eq!(&DIGIT_PAIRS[2 * n as usize..2 * n as usize + 2], format!("{n:02}").as_bytes());
        }
        for value in [0, 1, 9, 10, 99, 100, 101, 999, 1000, 12345, u64::from(u32::MAX), u64::MAX - 1, u64::MAX] {
            let mut text = String::from("x");
            push_integer64(&mut text, value);
            assert_eq!(text, format!("x{value}"));
        }
    }

    #[test]
    fn formats_like_python_percent_two_f() {
        let rows = [ResultRow { frame: 3, id: 1, tlwh: Tlwh::new(405.0, -0.001, 0.125, 2.675) }];
        // 2.675 is just below the half in binary; 0.125 is an exact tie (to even).
        assert_eq!(format_rows(&rows), "3,1,405.00,-0.00,0.12,2.67,1,-1,-1,-1\n");
    }
}
