//! Colours, sizes and text styles shared by every part of the figure.

use super::{Area, Px};
use crate::fonts::FAMILY;
use crate::view::Frame;
use plotters::prelude::*;
use plotters::style::text_anchor::Pos;
use plotters::style::{FontDesc, FontFamily, FontStyle};
use seafield::Vec2;

// Colours.
pub(super) const ROUTE: RGBColor = RGBColor(0xC6, 0x28, 0x28);
pub(super) const LAND: RGBColor = RGBColor(0xD8, 0xC6, 0x9A);
pub(super) const LAND_EDGE: RGBColor = RGBColor(0x7A, 0x65, 0x3A);
pub(super) const SAFETY: RGBColor = RGBColor(0x4E, 0x34, 0x2E);
/// The safety ring over the field map, where it lies on the edge of the dark infinite area.
pub(super) const SAFETY_ON_FIELD: RGBColor = RGBColor(0xF2, 0xA9, 0x00);
/// The detection ring over the field map.
pub(super) const DETECTION_ON_FIELD: RGBColor = RGBColor(0x4A, 0x5A, 0x66);
pub(super) const DETECTION: RGBColor = RGBColor(0x9A, 0xA5, 0xB1);
pub(super) const START: RGBColor = RGBColor(0x2E, 0x7D, 0x32);
pub(super) const GOAL: RGBColor = RGBColor(0x6A, 0x1B, 0x9A);
pub(super) const ESCAPE: RGBColor = RGBColor(0xEF, 0x6C, 0x00);
pub(super) const GUIDE: RGBColor = RGBColor(0x55, 0x55, 0x55);
pub(super) const INK: RGBColor = RGBColor(0x21, 0x21, 0x21);
pub(super) const MUTED: RGBColor = RGBColor(0x55, 0x55, 0x55);
pub(super) const FRAME: RGBColor = RGBColor(0x60, 0x60, 0x60);

/// The vessels' colours, in turn: apart from the route's red, the start's green, the goal's
/// purple, the escapes' orange and the land, and from each other.
const VESSELS: [RGBColor; 8] = [
    RGBColor(0x15, 0x65, 0xC0),
    RGBColor(0x00, 0x83, 0x8F),
    RGBColor(0xAD, 0x14, 0x57),
    RGBColor(0x6D, 0x4C, 0x41),
    RGBColor(0x28, 0x35, 0x93),
    RGBColor(0x82, 0x77, 0x17),
    RGBColor(0x02, 0x77, 0xBD),
    RGBColor(0x88, 0x0E, 0x4F),
];

/// The colour of the scenario's vessel number `index` (0-based), the same in every figure.
pub(crate) fn vessel_colour(index: usize) -> RGBColor {
    VESSELS[index % VESSELS.len()]
}

/// Sizes scaled to the figure: 1.0 for 900 px.
#[derive(Clone, Copy)]
pub(super) struct Scale(pub(super) f64);

impl Scale {
    pub(super) fn px(self, v: f64) -> i32 {
        (v * self.0).round() as i32
    }
    pub(super) fn w(self, v: f64) -> u32 {
        (v * self.0).round().max(1.0) as u32
    }
}

/// A text style: `px` is the font size in pixels as it appears in the SVG.
pub(super) fn text(px: f64, bold: bool, colour: RGBColor, pos: Pos) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    // plotters writes font-size = size / 1.24.
    TextStyle {
        font: FontDesc::new(FontFamily::Name(FAMILY), px * 1.24, style),
        color: colour.to_backend_color(),
        pos,
    }
}

pub(super) fn text_size(area: &Area, s: &str, style: &TextStyle) -> (i32, i32) {
    match area.estimate_text_size(s, style) {
        Ok((w, h)) => (w as i32, h as i32),
        Err(_) => (
            (s.chars().count() as f64 * style.font.get_size() * 0.5) as i32,
            style.font.get_size() as i32,
        ),
    }
}

/// Points mapped to pixels, consecutive duplicates removed.
pub(super) fn path_px(frame: &Frame, pts: &[Vec2]) -> Vec<Px> {
    let mut out: Vec<Px> = Vec::with_capacity(pts.len());
    for p in pts {
        let q = frame.px_i(*p);
        if out.last() != Some(&q) {
            out.push(q);
        }
    }
    out
}

/// Numbers as written in the figure: at most `dec` decimals, trailing zeros dropped.
pub(super) fn num(v: f64, dec: usize) -> String {
    let s = format!("{v:.dec$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// A quantity (not an axis tick) with `dec` decimals, or with `dec` significant digits
/// when it is below 1: a safety distance of 1e-6 Nm is "0.000001", not "0".
pub(super) fn quantity(v: f64, dec: usize) -> String {
    let a = v.abs();
    if a > 0.0 && a < 1.0 && a.is_finite() {
        let lead = (-a.log10().floor()) as usize;
        num(v, (dec + lead - 1).min(17))
    } else {
        num(v, dec)
    }
}

/// Cuts `s` with an ellipsis until it fits `max_w` pixels.
pub(super) fn fit(area: &Area, s: &str, style: &TextStyle, max_w: i32) -> String {
    if text_size(area, s, style).0 <= max_w {
        return s.to_string();
    }
    let mut chars: Vec<char> = s.chars().collect();
    while chars.len() > 1 {
        chars.pop();
        let t: String = chars.iter().chain(['…'].iter()).collect();
        if text_size(area, &t, style).0 <= max_w {
            return t;
        }
    }
    s.to_string()
}
