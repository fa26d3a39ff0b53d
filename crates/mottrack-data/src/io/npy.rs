//! The `.npy` container of the detection files: the header (magic, version, dictionary; 2-D,
//! C order, `<f8` or `<f4`), and the byte-level helpers the detection reader decodes rows with.

use mottrack_core::error::{InputError, excerpt};
use std::path::Path;

/// Reads into `buffer` until it is full or the stream ends; returns the bytes read.
pub fn read_full(reader: &mut impl std::io::Read, buffer: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match reader.read(&mut buffer[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// Whether no value is infinite or NaN (all exponent bits set): an integer OR over the
/// values without an early exit, so that it vectorises (most rows are valid).
#[inline(always)]
pub fn finite_f32(values: &[f32]) -> bool {
    let mut bad = 0_u32;
    for v in values {
        bad |= u32::from(v.to_bits() & 0x7f80_0000 == 0x7f80_0000);
    }
    bad == 0
}

/// [`finite_f32`] on little-endian float32 bytes.
#[inline(always)]
pub fn finite_f32_bytes(bytes: &[u8]) -> bool {
    let mut bad = 0_u32;
    for b in bytes.as_chunks::<4>().0 {
        bad |= u32::from(u32::from_le_bytes(*b) & 0x7f80_0000 == 0x7f80_0000);
    }
    bad == 0
}

/// [`finite_f32`] on little-endian float64 bytes: `x * 0` is a zero for a finite `x` and NaN
/// otherwise, so the sum of these is zero exactly when every value is finite. Four sums,
/// so that the loop runs in SSE2 lanes (a 64-bit integer compare has no SSE2 form).
#[inline(always)]
pub fn finite_f64_bytes(bytes: &[u8]) -> bool {
    let mut sums = [0.0_f64; 4];
    let (chunks, rest) = bytes.as_chunks::<32>();
    for chunk in chunks {
        for (sum, b) in sums.iter_mut().zip(chunk.as_chunks::<8>().0) {
            let x = f64::from_le_bytes(*b);
            *sum += x * 0.0;
        }
    }
    let mut tail = 0.0;
    for b in rest.as_chunks::<8>().0 {
        let x = f64::from_le_bytes(*b);
        tail += x * 0.0;
    }
    sums[0] + sums[1] + sums[2] + sums[3] + tail == 0.0
}

/// Decodes little-endian float32 bytes (`4 * out.len()` of them) into `out`.
#[inline(always)]
pub fn decode_f32(bytes: &[u8], out: &mut [f32]) {
    let bytes = &bytes[..4 * out.len()];
    #[cfg(target_endian = "little")]
    // SAFETY: `bytes` holds exactly `out.len()` float32 values' bytes, `out` is valid for
    // that many bytes of writes, the two do not overlap, and every bit pattern is a valid f32.
    unsafe {
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), out.as_mut_ptr().cast::<u8>(), bytes.len());
    }
    #[cfg(not(target_endian = "little"))]
    for (slot, b) in out.iter_mut().zip(bytes.as_chunks::<4>().0) {
        *slot = f32::from_le_bytes(*b);
    }
}

#[inline(always)]
fn f32_at(bytes: &[u8]) -> f32 {
    f32::from_le_bytes(bytes.try_into().unwrap_or([0; 4]))
}

#[inline(always)]
fn f64_at(bytes: &[u8]) -> f64 {
    f64::from_le_bytes(bytes.try_into().unwrap_or([0; 8]))
}

/// The element type of a `.npy` matrix.
#[derive(Debug, Clone, Copy)]
pub enum Element {
    /// Little-endian float64.
    F8,
    /// Little-endian float32.
    F4,
}

impl Element {
    /// Bytes per value.
    pub fn size(self) -> usize {
        match self {
            Element::F8 => 8,
            Element::F4 => 4,
        }
    }

    /// Value `column` of a row's bytes, widened to f64.
    #[inline(always)]
    pub fn value(self, row: &[u8], column: usize) -> f64 {
        match self {
            Element::F8 => f64_at(&row[column * 8..column * 8 + 8]),
            Element::F4 => f64::from(f32_at(&row[column * 4..column * 4 + 4])),
        }
    }
}

/// numpy refuses headers longer than this by default (`max_header_size`); so do we, before
/// reading them.
pub const MAX_NPY_HEADER: usize = 10_000;

/// The checked header of a 2-D C-order `<f8` / `<f4` `.npy` matrix.
#[derive(Debug)]
pub struct NpyHeader {
    pub rows: usize,
    pub columns: usize,
    pub element: Element,
    /// Where the data starts: the bytes of the magic, version, length and dictionary.
    pub data_offset: u64,
}

impl NpyHeader {
    /// Bytes per matrix row.
    pub fn row_bytes(&self) -> usize {
        self.columns * self.element.size()
    }

    /// Reads the magic, version and header dictionary; the stream is left at the data.
    pub fn read(path: &Path, reader: &mut impl std::io::Read) -> Result<Self, InputError> {
        let invalid = |why: String| InputError::file(path, format!("not a valid .npy file: {why}"));
        let io = |e: std::io::Error| InputError::file(path, format!("cannot read detection file: {e}"));
        let mut preamble = [0_u8; 8];
        if read_full(reader, &mut preamble).map_err(io)? < 8 || &preamble[..6] != b"\x93NUMPY" {
            return Err(invalid("it does not start with the .npy magic string".into()));
        }
        let (major, minor) = (preamble[6], preamble[7]);
        let header_length = match major {
            1 => {
                let mut length = [0_u8; 2];
                if read_full(reader, &mut length).map_err(io)? < 2 {
                    return Err(invalid("the header length is missing".into()));
                }
                usize::from(u16::from_le_bytes(length))
            }
            2 | 3 => {
                let mut length = [0_u8; 4];
                if read_full(reader, &mut length).map_err(io)? < 4 {
                    return Err(invalid("the header length is missing".into()));
                }
                u32::from_le_bytes(length) as usize
            }
            _ => return Err(invalid(format!("unsupported format version {major}.{minor}"))),
        };
        if header_length > MAX_NPY_HEADER {
            return Err(invalid(format!(
                "the header is {header_length} bytes long, more than the {MAX_NPY_HEADER} numpy accepts"
            )));
        }
        let mut text = vec![0_u8; header_length];
        if read_full(reader, &mut text).map_err(io)? < header_length {
            return Err(invalid(format!("the file ends inside its {header_length}-byte header")));
        }
        let dict = npy_header::parse(&text).map_err(invalid)?;
        if dict.fortran_order {
            return Err(InputError::file(path, "Fortran-order arrays are not supported; save the matrix in C order"));
        }
        let [rows, columns] = dict.shape[..] else {
            return Err(InputError::file(path, format!("expected a 2-D matrix, found shape {:?}", dict.shape)));
        };
        let element = match dict.descr.as_str() {
            "<f8" => Element::F8,
            "<f4" => Element::F4,
            other => {
                return Err(InputError::file(
                    path,
                    format!("expected dtype <f8 or <f4, found {}", mottrack_core::error::excerpt(other)),
                ));
            }
        };
        let too_big = || InputError::file(path, format!("expected a detection matrix, found {columns} columns"));
        let columns = usize::try_from(columns).map_err(|_| too_big())?;
        if columns.checked_mul(element.size()).is_none_or(|b| b > 1 << 24) {
            return Err(too_big());
        }
        let rows = usize::try_from(rows)
            .map_err(|_| InputError::file(path, format!("expected a detection matrix, found {rows} rows")))?;
        let data_offset = if major == 1 { 10 } else { 12 } + header_length as u64;
        Ok(Self { rows, columns, element, data_offset })
    }
}

/// A whole 2-D C-order matrix of `<f2`, `<f4` or `<f8` values (an embeddings file), widened
/// to f64: `(rows, columns, values)` row by row.
pub(crate) fn read_matrix(path: &Path) -> Result<(usize, usize, Vec<f64>), InputError> {
    let cannot_read = |e: std::io::Error| InputError::file(path, format!("cannot read the embeddings: {e}"));
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut crate::io::entry::open_input(path).map_err(cannot_read)?, &mut bytes)
        .map_err(cannot_read)?;
    let invalid = |why: String| InputError::file(path, format!("not a valid .npy file: {why}"));
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(invalid("it does not start with the .npy magic string".into()));
    }
    let (length, start) = match bytes[6] {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 if bytes.len() >= 12 => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        major => return Err(invalid(format!("unsupported format version {major}"))),
    };
    if length > MAX_NPY_HEADER || start + length > bytes.len() {
        return Err(invalid(format!("a {length}-byte header does not fit")));
    }
    let dict = npy_header::parse(&bytes[start..start + length]).map_err(invalid)?;
    if dict.fortran_order {
        return Err(InputError::file(path, "Fortran-order arrays are not supported; save the matrix in C order"));
    }
    let [rows, columns] = dict.shape[..] else {
        return Err(InputError::file(path, format!("expected a 2-D matrix (N x D), found shape {:?}", dict.shape)));
    };
    let size = match dict.descr.as_str() {
        "<f2" => 2,
        "<f4" => 4,
        "<f8" => 8,
        other => {
            return Err(InputError::file(
                path,
                format!("expected dtype float16, float32 or float64 (<f2, <f4, <f8), found {}", excerpt(other)),
            ));
        }
    };
    let (rows, columns) = (rows as usize, columns as usize);
    let data = &bytes[start + length..];
    if rows.checked_mul(columns).and_then(|n| n.checked_mul(size)) != Some(data.len()) {
        return Err(invalid(format!(
            "{rows} x {columns} values of {size} bytes do not match its {} data bytes",
            data.len()
        )));
    }
    let values = match size {
        2 => data.chunks_exact(2).map(|b| f16_to_f64(u16::from_le_bytes([b[0], b[1]]))).collect(),
        4 => data.chunks_exact(4).map(|b| f64::from(f32_at(b))).collect(),
        _ => data.chunks_exact(8).map(f64_at).collect(),
    };
    Ok((rows, columns, values))
}

/// An IEEE half-precision value, exactly.
fn f16_to_f64(bits: u16) -> f64 {
    let sign = if bits >> 15 == 1 { -1.0 } else { 1.0 };
    let exponent = i32::from((bits >> 10) & 0x1f);
    let fraction = f64::from(bits & 0x3ff);
    match exponent {
        0 => sign * fraction * 2f64.powi(-24),
        31 if fraction == 0.0 => sign * f64::INFINITY,
        31 => f64::NAN,
        _ => sign * (1.0 + fraction / 1024.0) * 2f64.powi(exponent - 15),
    }
}

/// A `.npy` (version 1.0) of a C-order float64 matrix with `columns` columns.
pub(crate) fn matrix_bytes(columns: usize, values: &[f64]) -> Vec<u8> {
    let rows = values.len().checked_div(columns).unwrap_or(0);
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {columns}), }}");
    // Magic (6) + version (2) + length (2) + header + newline, padded to a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    bytes.reserve(values.len() * 8);
    for value in values {
        bytes.extend_from_slice(&value.to_le_bytes());
    }
    bytes
}

/// The `.npy` header dictionary (`{'descr': '<f4', 'fortran_order': False, 'shape': (N, M), }`),
/// parsed in one left-to-right pass (linear time, bounded nesting).
mod npy_header {
    /// The three keys numpy writes.
    #[derive(Debug)]
    pub struct Dict {
        pub descr: String,
        pub fortran_order: bool,
        pub shape: Vec<u64>,
    }

    enum Value {
        Str(String),
        Bool(bool),
        Tuple(Vec<u64>),
        /// A list or any other value (a structured dtype): only its text is kept.
        Other(String),
    }

    struct Parser<'a> {
        text: &'a [u8],
        at: usize,
    }

    impl Parser<'_> {
        fn skip_space(&mut self) {
            while self.text.get(self.at).is_some_and(|b| b.is_ascii_whitespace()) {
                self.at += 1;
            }
        }

        fn peek(&mut self) -> Option<u8> {
            self.skip_space();
            self.text.get(self.at).copied()
        }

        fn expect(&mut self, byte: u8) -> Result<(), String> {
            match self.peek() {
                Some(b) if b == byte => {
                    self.at += 1;
                    Ok(())
                }
                Some(b) => Err(format!(
                    "expected '{}' at byte {} of the header, found '{}'",
                    byte as char,
                    self.at,
                    (b as char).escape_debug()
                )),
                None => Err(format!("the header ends where '{}' was expected", byte as char)),
            }
        }

        fn string(&mut self) -> Result<String, String> {
            let Some(q @ (b'\'' | b'"')) = self.peek() else {
                return Err(format!("expected a quoted string at byte {} of the header", self.at));
            };
            let begin = self.at + 1;
            let Some(length) = self.text[begin..].iter().position(|&b| b == q || b == b'\\') else {
                return Err("a string in the header is not closed".into());
            };
            if self.text[begin + length] == b'\\' {
                return Err("escapes in header strings are not supported".into());
            }
            self.at = begin + length + 1;
            String::from_utf8(self.text[begin..begin + length].to_vec()).map_err(|_| "the header is not UTF-8".into())
        }

        fn integer(&mut self) -> Result<u64, String> {
            self.skip_space();
            let begin = self.at;
            while self.text.get(self.at).is_some_and(u8::is_ascii_digit) {
                self.at += 1;
            }
            let digits = std::str::from_utf8(&self.text[begin..self.at]).unwrap_or("");
            let value =
                digits.parse::<u64>().map_err(|_| format!("expected a dimension at byte {begin} of the header"))?;
            if self.text.get(self.at) == Some(&b'L') {
                self.at += 1;
            }
            Ok(value)
        }

        fn value(&mut self) -> Result<Value, String> {
            match self.peek() {
                Some(b'\'' | b'"') => Ok(Value::Str(self.string()?)),
                Some(b'(') => {
                    self.at += 1;
                    let mut items = Vec::new();
                    loop {
                        if self.peek() == Some(b')') {
                            self.at += 1;
                            return Ok(Value::Tuple(items));
                        }
                        items.push(self.integer()?);
                        match self.peek() {
                            Some(b',') => self.at += 1,
                            Some(b')') => {}
                            _ => return Err(format!("expected ',' or ')' in the shape at byte {}", self.at)),
                        }
                    }
                }
                Some(b'[') => {
                    // A structured dtype: skip the balanced brackets (strings may hold any byte).
                    let begin = self.at;
                    let mut depth = 0_usize;
                    while let Some(&b) = self.text.get(self.at) {
                        match b {
                            b'[' | b'(' => depth += 1,
                            b']' | b')' => depth -= 1,
                            b'\'' | b'"' => {
                                self.string()?;
                                continue;
                            }
                            _ => {}
                        }
                        self.at += 1;
                        if depth == 0 {
                            let text = String::from_utf8_lossy(&self.text[begin..self.at]).into_owned();
                            return Ok(Value::Other(text));
                        }
                    }
                    Err("a list in the header is not closed".into())
                }
                _ => {
                    let rest = &self.text[self.at..];
                    for (word, value) in [(&b"True"[..], true), (&b"False"[..], false)] {
                        if rest.starts_with(word) {
                            self.at += word.len();
                            return Ok(Value::Bool(value));
                        }
                    }
                    Err(format!("unexpected value at byte {} of the header", self.at))
                }
            }
        }
    }

    /// Parses the header bytes (after the length field).
    pub fn parse(text: &[u8]) -> Result<Dict, String> {
        let mut parser = Parser { text, at: 0 };
        parser.expect(b'{')?;
        let (mut descr, mut fortran_order, mut shape) = (None, None, None);
        loop {
            if parser.peek() == Some(b'}') {
                parser.at += 1;
                break;
            }
            let key = parser.string()?;
            parser.expect(b':')?;
            let value = parser.value()?;
            match (key.as_str(), value) {
                ("descr", Value::Str(s) | Value::Other(s)) => descr = Some(s),
                ("fortran_order", Value::Bool(b)) => fortran_order = Some(b),
                ("shape", Value::Tuple(t)) => shape = Some(t),
                ("descr" | "fortran_order" | "shape", _) => {
                    return Err(format!("the header's '{}' has the wrong type", mottrack_core::error::excerpt(&key)));
                }
                _ => return Err(format!("the header has an unexpected key '{}'", mottrack_core::error::excerpt(&key))),
            }
            match parser.peek() {
                Some(b',') => parser.at += 1,
                Some(b'}') => {}
                _ => return Err(format!("expected ',' or '}}' at byte {} of the header", parser.at)),
            }
        }
        if parser.text[parser.at..].iter().any(|b| !b.is_ascii_whitespace()) {
            return Err("the header has text after its dictionary".into());
        }
        let missing = |key: &str| format!("the header has no '{key}'");
        Ok(Dict {
            descr: descr.ok_or_else(|| missing("descr"))?,
            fortran_order: fortran_order.ok_or_else(|| missing("fortran_order"))?,
            shape: shape.ok_or_else(|| missing("shape"))?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_f64_bytes_is_is_finite_of_every_value() {
        let specials = [0.0, -0.0, 1.0, -1.5, f64::MAX, f64::MIN, f64::MIN_POSITIVE, 5e-324, f64::INFINITY];
        let odd = [f64::NEG_INFINITY, f64::NAN, -f64::NAN, f64::from_bits(0x7ff0_0000_0000_0001)];
        for (k, &value) in specials.iter().chain(&odd).enumerate() {
            for at in 0..9 {
                let mut values = [1.25; 9];
                values[at] = value;
                let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
                assert_eq!(finite_f64_bytes(&bytes), value.is_finite(), "{k}: {value:e} at {at}");
            }
        }
        assert!(finite_f64_bytes(&[]));
    }
}
