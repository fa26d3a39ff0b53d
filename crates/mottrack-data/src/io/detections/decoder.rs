//! The row decoder: the one place a row's values are checked and decoded, for the checking
//! pass and for every later read of the same rows.

use super::{DetectionRow, Features, MAX_COORDINATE};
use crate::io::npy::{Element, decode_f32, finite_f32, finite_f32_bytes, finite_f64_bytes};
use mottrack_core::error::InputError;
use mottrack_core::geometry::Tlwh;
use mottrack_core::numeric::normalize_in_place;
use std::path::PathBuf;

/// Decodes and validates the rows of one detection matrix: the one place a row's values
/// are checked, for the checking pass and for every later read of the same rows.
#[derive(Debug, Clone)]
pub(crate) struct RowDecoder {
    pub(super) path: PathBuf,
    pub(super) element: Element,
    pub(super) columns: usize,
    pub(super) lead: usize,
    pub(super) dimension: usize,
    pub(super) length: u32,
    pub(super) features: Features,
}

impl RowDecoder {
    pub fn row_bytes(&self) -> usize {
        self.columns * self.element.size()
    }

    /// What the check validated of the features: the most a reader of these rows may decode.
    pub fn features(&self) -> Features {
        self.features
    }

    /// The feature values kept per row when decoding `features` (0 with [`Features::None`]).
    pub fn kept_dimension(&self, features: Features) -> usize {
        if features == Features::None { 0 } else { self.dimension }
    }

    /// Decodes and checks the row of 0-based matrix index `index` held in `bytes`; its
    /// features, when `features` keeps them, are appended to `out` (float32) or `out64`; the row's
    /// [`DetectionRow::feature_index`] is `position`. Returns the row's frame and the row.
    /// `features` above what the rows were checked for is lowered to it.
    /// `checked`: `bytes` are held in memory or mapped, validated by the check (a map's
    /// bytes unless its file changed since, which the stream tells by the stamp and the frames),
    /// so the finiteness of features that are not kept need not be tested again: they are
    /// not used.
    #[allow(clippy::too_many_arguments)]
    pub fn decode(
        &self,
        index: usize,
        bytes: &[u8],
        position: usize,
        features: Features,
        checked: bool,
        out: &mut Vec<f32>,
        out64: &mut Vec<f64>,
    ) -> Result<(u32, DetectionRow), InputError> {
        let features = features.min(self.features);
        let skip = checked && features == Features::None;
        self.decode_row(index, bytes, position, features, false, skip, out, out64)
    }

    /// Checks the row of 0-based matrix index `index` held in `bytes` (its features too, when
    /// the decoder validates them) without decoding its features: the check of a whole file.
    pub fn check(&self, index: usize, bytes: &[u8]) -> Result<(u32, DetectionRow), InputError> {
        self.decode_row(
            index,
            bytes,
            0,
            Features::None,
            self.features != Features::None,
            false,
            &mut Vec::new(),
            &mut Vec::new(),
        )
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn decode_row(
        &self,
        index: usize,
        bytes: &[u8],
        position: usize,
        features: Features,
        validate_features: bool,
        skip_features: bool,
        out: &mut Vec<f32>,
        out64: &mut Vec<f64>,
    ) -> Result<(u32, DetectionRow), InputError> {
        let path = &self.path;
        let (element, lead, length) = (self.element, self.lead, self.length);
        let row_number = index + 1;
        let size = element.size();
        let mut head = [0.0_f64; 10];
        match element {
            Element::F8 => {
                for (slot, b) in head[..lead].iter_mut().zip(bytes.as_chunks::<8>().0) {
                    *slot = f64::from_le_bytes(*b);
                }
            }
            Element::F4 => {
                for (slot, b) in head[..lead].iter_mut().zip(bytes.as_chunks::<4>().0) {
                    *slot = f64::from(f32::from_le_bytes(*b));
                }
            }
        }
        let feature_bytes = &bytes[lead * size..];
        let (keep32, keep64) = (features == Features::Float32, features == Features::Float64);
        let first = out.len();
        // Float32 features checked for zero in the same pass as for finiteness (a file
        // without features, `--feature-dim 0`, has none to check).
        let mut zero = false;
        let validate_features = validate_features && !feature_bytes.is_empty();
        let features_finite = match element {
            // Checked before and not kept.
            _ if skip_features => true,
            // Decoded straight into the feature list when kept (checked there).
            Element::F4 if keep32 => {
                out.resize(first + self.dimension, 0.0);
                decode_f32(feature_bytes, &mut out[first..]);
                finite_f32(&out[first..])
            }
            Element::F4 if validate_features => {
                let (finite, nonzero) = finite_and_nonzero_square_f32_bytes(feature_bytes);
                zero = !nonzero;
                finite
            }
            Element::F4 => finite_f32_bytes(feature_bytes),
            Element::F8 => {
                let finite = finite_f64_bytes(feature_bytes);
                zero = finite && validate_features && normalises_to_nan(feature_bytes);
                finite
            }
        };
        let finite = head[..lead].iter().all(|v| v.is_finite()) && features_finite;
        if !finite {
            let column = (0..self.columns).find(|&c| !element.value(bytes, c).is_finite()).unwrap_or(0);
            return Err(InputError::row(
                path,
                row_number,
                format!("non-finite value {} in column {}", element.value(bytes, column), column + 1),
            ));
        }
        let frame = head[0];
        if frame.fract() != 0.0 {
            return Err(InputError::row(path, row_number, format!("frame {frame} (column 1) is not an integer")));
        }
        if frame < 1.0 || frame > f64::from(length) {
            return Err(InputError::row(
                path,
                row_number,
                format!("frame {frame} is outside the sequence's frames 1..={length}"),
            ));
        }
        let tlwh = Tlwh::new(head[2], head[3], head[4], head[5]);
        if !(tlwh.w > 0.0 && tlwh.h > 0.0 && (tlwh.w * tlwh.h).is_normal()) {
            return Err(InputError::row(
                path,
                row_number,
                format!("box width and height must be positive, found w={} h={}", tlwh.w, tlwh.h),
            ));
        }
        let coordinates = [("x", tlwh.x), ("y", tlwh.y), ("w", tlwh.w), ("h", tlwh.h)];
        if let Some((name, value)) = coordinates.iter().find(|(_, v)| v.abs() > MAX_COORDINATE) {
            return Err(InputError::row(
                path,
                row_number,
                format!("box {name} = {value:e} lies beyond {MAX_COORDINATE:e} pixels"),
            ));
        }
        if zero {
            return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
        }
        if keep32 {
            // Features are float32 values (stored as float32, decoded above, or as float64
            // whose cast is exact for them).
            if let Element::F8 = element {
                out.extend(feature_bytes.as_chunks::<8>().0.iter().map(|b| f64::from_le_bytes(*b) as f32));
            }
            let feature = &mut out[first..];
            normalize_in_place(feature);
            if !finite_f32(feature) {
                return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
            }
        }
        if keep64 {
            let first = out64.len();
            match element {
                Element::F8 => out64.extend(feature_bytes.as_chunks::<8>().0.iter().map(|b| f64::from_le_bytes(*b))),
                Element::F4 => {
                    out64.extend(feature_bytes.as_chunks::<4>().0.iter().map(|b| f64::from(f32::from_le_bytes(*b))))
                }
            }
            let feature = &mut out64[first..];
            normalize_in_place(feature);
            // Finite values divided by their norm are all finite unless the norm is zero,
            // which makes every one of them NaN or infinite: the first tells.
            if !feature.first().is_none_or(|v| v.is_finite()) {
                return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
            }
        }
        let row = DetectionRow { tlwh, confidence: head[6], feature_index: position };
        Ok((frame as u32, row))
    }
}

/// Whether the float32 L2 normalisation of a float64 feature of finite values (the feature
/// bytes of a row) yields a non-finite value, without computing it: exactly when a value is
/// not finite as float32 (beyond its range) or every float32 square is zero (the norm is
/// then 0). Otherwise the sum of the non-negative squares is at least the largest of them,
/// so no value divided by the norm exceeds 1 by more than rounding.
fn normalises_to_nan(feature_bytes: &[u8]) -> bool {
    let (mut any_square, mut infinite) = (false, false);
    for b in feature_bytes.as_chunks::<8>().0 {
        let v = f64::from_le_bytes(*b) as f32;
        any_square |= v * v != 0.0;
        infinite |= !v.is_finite();
    }
    infinite || !any_square
}

/// For little-endian float32 bytes: whether every value is finite, and whether some value's
/// float32 square is not zero (see [`normalises_to_nan`]: a feature of finite values with no
/// such square normalises to NaN). `v * v` rounds to zero exactly when `|v| <= 2^-75`
/// (`v^2 <= 2^-150`, half the smallest subnormal, which rounds to even, zero), so the test
/// is an integer comparison of the magnitude bits, in one pass with the finiteness test.
fn finite_and_nonzero_square_f32_bytes(bytes: &[u8]) -> (bool, bool) {
    const EXPONENT: u32 = 0x7f80_0000;
    const TWO_TO_MINUS_75: u32 = (127 - 75) << 23;
    // Signed 32-bit lanes (magnitudes fit), so that the loop vectorises with SSE2 compares.
    let (mut bad, mut nonzero) = (0_i32, 0_i32);
    for b in bytes.as_chunks::<4>().0 {
        let magnitude = (u32::from_le_bytes(*b) & 0x7fff_ffff) as i32;
        bad |= i32::from(magnitude >= EXPONENT as i32);
        nonzero |= i32::from(magnitude > TWO_TO_MINUS_75 as i32);
    }
    (bad == 0, nonzero != 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_zero_square_test_is_the_float32_multiplication() {
        assert_eq!(f32::from_bits((127 - 75) << 23), 2.0_f32.powi(-75));
        let around = |v: f32| [v, f32::from_bits(v.to_bits() - 1), f32::from_bits(v.to_bits() + 1)];
        let mut values: Vec<f32> = [2.0_f32.powi(-75), 2.0_f32.powi(-74), 1.5 * 2.0_f32.powi(-75), 1e-30, 1.0]
            .into_iter()
            .flat_map(around)
            .collect();
        values.extend([0.0, -0.0, f32::MIN_POSITIVE, 1e-45, -3e-23, f32::MAX, f32::INFINITY, f32::NAN]);
        // Every float32 within 2^20 representable steps of the threshold, both signs.
        let threshold = (127 - 75) << 23;
        values.extend(
            (threshold - (1 << 20)..threshold + (1 << 20)).flat_map(|b| [f32::from_bits(b), -f32::from_bits(b)]),
        );
        for v in values {
            let bytes = v.to_le_bytes();
            let (finite, nonzero) = finite_and_nonzero_square_f32_bytes(&bytes);
            assert_eq!(finite, v.is_finite(), "{v:e}");
            if v.is_finite() {
                assert_eq!(nonzero, v * v != 0.0, "{v:e}");
            }
        }
    }
}
