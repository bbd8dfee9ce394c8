//! The strip above a plot that holds what would otherwise be drawn over the data: the y
//! description of a panel too short for it to stand beside the axis, the note of points left
//! out, and the legend naming each line.
//!
//! Nothing is ever drawn inside the plot rectangle but grid and data, so a legend or a label
//! cannot hide a curve, wherever the curve goes. The items are laid out left to right from
//! the plot's left edge and wrap onto further rows when the plot is too narrow; every panel
//! of a stack gets the strip of the tallest, so the plots stay equally high.

use plotters::element::PathElement;
use plotters::style::{Color, RGBColor};

use crate::canvas::Area;
use crate::error::DrawFailure;
use crate::style;
use crate::text::{Across, Along, Setting, Typeface};

/// Length of a legend entry's sample line.
const SWATCH: u32 = 24;
/// Space between a sample line and its name.
const SWATCH_GAP: u32 = 6;
/// Space between items on a row.
const GAP: u32 = 22;
/// Height of one row of items.
pub(crate) const ROW: u32 = 24;

/// One thing in the strip.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Item {
    /// The y description, when it does not fit beside the axis.
    Desc(String),
    /// A note in muted text (points left out).
    Note(String),
    /// A legend entry: a sample of the line and its name.
    Entry(String, RGBColor),
}

impl Item {
    /// Its width in pixels.
    pub(crate) fn width(&self, face: &Typeface) -> u32 {
        match self {
            Item::Desc(text) => face.width(text, style::DESC),
            Item::Note(text) => face.width(text, style::NOTE),
            Item::Entry(name, _) => SWATCH + SWATCH_GAP + face.width(name, style::TICK),
        }
    }
}

/// Where each item goes: `(row, x offset)`, packing greedily into rows `available` pixels
/// wide. An item wider than a row gets a row of its own.
pub(crate) fn pack(widths: &[u32], available: u32) -> Vec<(u32, u32)> {
    let mut places = Vec::with_capacity(widths.len());
    let (mut row, mut x) = (0u32, 0u32);
    for &w in widths {
        if x > 0 && x + w > available {
            row += 1;
            x = 0;
        }
        places.push((row, x));
        x += w + GAP;
    }
    places
}

/// How many rows `items` take in a strip `available` pixels wide.
pub(crate) fn rows(face: &Typeface, items: &[Item], available: u32) -> u32 {
    let widths: Vec<u32> = items.iter().map(|i| i.width(face)).collect();
    pack(&widths, available)
        .last()
        .map_or(0, |&(row, _)| row + 1)
}

/// The height of a strip of `rows` rows (none for no rows).
pub(crate) fn height(rows: u32) -> u32 {
    if rows == 0 { 0 } else { rows * ROW + 4 }
}

/// Draws `items` in the strip whose top-left corner is `(left, top)`, `width` wide.
pub(crate) fn draw(
    area: &Area<'_>,
    face: &Typeface,
    items: &[Item],
    (left, top): (i32, i32),
    width: u32,
) -> Result<(), DrawFailure> {
    let widths: Vec<u32> = items.iter().map(|i| i.width(face)).collect();
    for (item, (row, x)) in items.iter().zip(pack(&widths, width)) {
        let x = left + x as i32;
        let mid = top + (row * ROW + ROW / 2) as i32;
        let at = Setting::new(style::TICK, style::INK).anchor(Along::Start, Across::Middle);
        match item {
            Item::Desc(text) => face.draw(
                area,
                text,
                (x, mid),
                Setting::new(style::DESC, style::INK).anchor(Along::Start, Across::Middle),
            )?,
            Item::Note(text) => face.draw(
                area,
                text,
                (x, mid),
                Setting::new(style::NOTE, style::MUTED).anchor(Along::Start, Across::Middle),
            )?,
            Item::Entry(name, colour) => {
                area.draw(&PathElement::new(
                    vec![(x, mid), (x + SWATCH as i32, mid)],
                    colour.stroke_width(3),
                ))?;
                face.draw(area, name, (x + (SWATCH + SWATCH_GAP) as i32, mid), at)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_wrap_onto_new_rows() {
        assert_eq!(pack(&[100, 100, 100], 400), [(0, 0), (0, 122), (0, 244)]);
        assert_eq!(pack(&[100, 100, 100], 250), [(0, 0), (0, 122), (1, 0)]);
        // Too wide for any row: alone on its own.
        assert_eq!(pack(&[500, 100], 250), [(0, 0), (1, 0)]);
        assert!(pack(&[], 250).is_empty());
        assert_eq!(height(0), 0);
        assert_eq!(height(2), 2 * ROW + 4);
    }
}
