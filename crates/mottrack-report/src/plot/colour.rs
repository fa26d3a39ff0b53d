//! Tracker colours: distinct for every tracker of a report, the same in each of its plots.

use super::TRACKER_COLOURS;
use plotters::style::RGBColor;
use std::collections::BTreeSet;
use std::sync::Mutex;

/// The colours of trackers 0, 1, ... as far as asked for, and the set of them (`0xrrggbb`).
struct Given {
    colours: Vec<RGBColor>,
    used: BTreeSet<u32>,
}

static GIVEN: Mutex<Given> = Mutex::new(Given { colours: Vec::new(), used: BTreeSet::new() });

/// The colour of the `k`-th tracker: [`TRACKER_COLOURS`], then for the 11th tracker on hues
/// a golden angle apart at two saturations and lightnesses; one that an earlier tracker has
/// (8-bit channels make hues meet after about a thousand trackers) moves to the first unused
/// code of its own XOR 1, 2, 3, ..., so every tracker of a report has a unique colour code (up
/// to all 2^24 of them), the same in every plot and legend of it, whatever order they are
/// asked for in. Unique codes, not visibly distinct colours: a moved one is often a low bit
/// away from the colour it clashed with, and looks the same.
pub(crate) fn tracker_colour(k: usize) -> RGBColor {
    if let Some(&colour) = TRACKER_COLOURS.get(k) {
        return colour;
    }
    let mut given = GIVEN.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    extend(&mut given, k + 1);
    given.colours[k]
}

/// Gives colours to trackers `colours.len()..count`, each after all earlier ones.
fn extend(given: &mut Given, count: usize) {
    let Given { colours, used } = given;
    while colours.len() < count {
        let next = colours.len();
        let colour = TRACKER_COLOURS.get(next).copied().unwrap_or_else(|| golden(next - TRACKER_COLOURS.len()));
        let start = (u32::from(colour.0) << 16) | (u32::from(colour.1) << 8) | u32::from(colour.2);
        let mut bits = start;
        let mut step = 1_u32;
        while !used.insert(bits) && step < 1 << 24 {
            bits = start ^ step;
            step += 1;
        }
        colours.push(RGBColor((bits >> 16) as u8, (bits >> 8) as u8, bits as u8));
    }
}

/// The colours of the first `count` trackers, computed afresh (no memo).
#[cfg(test)]
pub(crate) fn fresh_colours(count: usize) -> Vec<RGBColor> {
    let mut given = Given { colours: Vec::new(), used: BTreeSet::new() };
    extend(&mut given, count);
    given.colours
}

/// The colour of the `extra`-th tracker after [`TRACKER_COLOURS`], before any move.
fn golden(extra: usize) -> RGBColor {
    let hue = (extra as f64 * 137.507_764 + 20.0) % 360.0;
    let (saturation, lightness) = [(0.70, 0.40), (0.55, 0.60), (0.85, 0.30), (0.45, 0.50)][extra % 4];
    hsl(hue, saturation, lightness)
}

/// The RGB colour of a hue (degrees), saturation and lightness (0..=1).
pub(crate) fn hsl(hue: f64, saturation: f64, lightness: f64) -> RGBColor {
    let chroma = (1.0 - (2.0 * lightness - 1.0).abs()) * saturation;
    let h = hue / 60.0;
    let x = chroma * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (chroma, x, 0.0),
        1 => (x, chroma, 0.0),
        2 => (0.0, chroma, x),
        3 => (0.0, x, chroma),
        4 => (x, 0.0, chroma),
        _ => (chroma, 0.0, x),
    };
    let m = lightness - chroma / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    RGBColor(byte(r), byte(g), byte(b))
}
