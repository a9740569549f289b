//! What a geographic figure adds (a scenario with a frame, [`crate::PlotOptions::frame`]):
//! water under the plotting area, a graticule of latitude and longitude labelled in degrees
//! and minutes, and a scale bar in nautical miles. Land is the obstacles' fill.

use super::style::{INK, Scale, text};
use super::{Area, err};
use crate::PlotError;
use crate::geom;
use crate::view::Frame;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use seafield::Vec2;

/// The sea.
pub(super) const WATER: RGBColor = RGBColor(0xDC, 0xEB, 0xF5);
/// Graticule lines and labels.
const GRATICULE: RGBColor = RGBColor(0x2F, 0x5F, 0x8A);

/// Graticule steps, minutes of arc.
const STEPS_MIN: [f64; 14] = [
    0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1200.0, 1800.0,
];

/// Fills the plotting area with the sea's colour.
pub(super) fn draw_water(frame: &Frame, root: &Area) -> Result<(), PlotError> {
    root.draw(&Rectangle::new(
        [(frame.x0, frame.y0), (frame.x1 - 1, frame.y1 - 1)],
        WATER.filled(),
    ))
    .map_err(err)
}

/// A latitude or longitude in degrees and minutes: `60°25′N`, `5°07.5′E`.
pub(super) fn dm(value: f64, positive: char, negative: char, step_min: f64) -> String {
    let hemi = if value < 0.0 { negative } else { positive };
    let total_min = (value.abs() * 60.0 * 2.0).round() / 2.0;
    let deg = (total_min / 60.0).floor();
    let min = total_min - deg * 60.0;
    if step_min >= 60.0 && min == 0.0 {
        format!("{deg:.0}°{hemi}")
    } else if min.fract() == 0.0 {
        format!("{deg:.0}°{min:02.0}′{hemi}")
    } else {
        format!("{deg:.0}°{min:04.1}′{hemi}")
    }
}

/// Draws the parallels and meridians over the view, each labelled where it meets the
/// plotting area's left (parallels) or bottom (meridians) side.
pub(super) fn draw_graticule(
    geo: &seafield::Frame,
    frame: &Frame,
    k: Scale,
    root: &Area,
) -> Result<(), PlotError> {
    let v = frame.view;
    // The view's range of latitude and longitude (relative to the origin's, continuous).
    let (mut lat0, mut lat1, mut lon0, mut lon1) = (90f64, -90f64, 540f64, -540f64);
    const N: usize = 24;
    for i in 0..=N {
        for j in 0..=N {
            if i != 0 && i != N && j != 0 && j != N {
                continue;
            }
            let p = Vec2::new(
                v.min.x + v.width() * i as f64 / N as f64,
                v.min.y + v.height() * j as f64 / N as f64,
            );
            let (lat, lon) = geo.to_geo(p);
            let rel = seafield::frame::wrap_lon(lon - geo.origin_lon_deg);
            lat0 = lat0.min(lat);
            lat1 = lat1.max(lat);
            lon0 = lon0.min(rel);
            lon1 = lon1.max(rel);
        }
    }
    if !(lat1 > lat0 && lon1 > lon0) || lon1 - lon0 > 180.0 {
        return Ok(());
    }
    // About five lines across the smaller of the two spans.
    let pick = |span_deg: f64| {
        STEPS_MIN
            .iter()
            .copied()
            .find(|s| span_deg * 60.0 / s <= 6.0)
            .unwrap_or(3600.0)
    };
    let lat_step = pick(lat1 - lat0);
    let lon_step = pick((lon1 - lon0).max(lat1 - lat0)).max(lat_step);
    let line = GRATICULE.mix(0.45).stroke_width(k.w(0.8));
    let label = text(
        11.5 * k.0,
        false,
        GRATICULE,
        Pos::new(HPos::Left, VPos::Bottom),
    );
    let label_bottom = text(
        11.5 * k.0,
        false,
        GRATICULE,
        Pos::new(HPos::Left, VPos::Bottom),
    );
    let pad = k.px(3.0);
    const SAMPLES: usize = 96;
    // Parallels.
    let mut m = (lat0 * 60.0 / lat_step).ceil() * lat_step;
    while m <= lat1 * 60.0 {
        let lat = m / 60.0;
        let pts: Vec<Vec2> = (0..=SAMPLES)
            .map(|i| {
                let rel = lon0 + (lon1 - lon0) * i as f64 / SAMPLES as f64;
                geo.to_local(lat, geo.origin_lon_deg + rel)
            })
            .collect();
        for run in geom::clip_polyline(&pts, &v) {
            let px: Vec<(i32, i32)> = run.iter().map(|&p| frame.px_i(p)).collect();
            root.draw(&PathElement::new(px.clone(), line))
                .map_err(err)?;
            if let Some(&(x, y)) = px.iter().min_by_key(|p| p.0)
                && x <= frame.x0 + pad
            {
                root.draw(&Text::new(
                    dm(lat, 'N', 'S', lat_step),
                    (frame.x0 + pad, y - pad),
                    label.clone(),
                ))
                .map_err(err)?;
            }
        }
        m += lat_step;
    }
    // Meridians.
    let abs0 = geo.origin_lon_deg + lon0;
    let abs1 = geo.origin_lon_deg + lon1;
    let mut m = (abs0 * 60.0 / lon_step).ceil() * lon_step;
    while m <= abs1 * 60.0 {
        let lon = m / 60.0;
        let pts: Vec<Vec2> = (0..=SAMPLES)
            .map(|i| {
                let lat = lat0 + (lat1 - lat0) * i as f64 / SAMPLES as f64;
                geo.to_local(lat, lon)
            })
            .collect();
        for run in geom::clip_polyline(&pts, &v) {
            let px: Vec<(i32, i32)> = run.iter().map(|&p| frame.px_i(p)).collect();
            root.draw(&PathElement::new(px.clone(), line))
                .map_err(err)?;
            if let Some(&(x, y)) = px.iter().max_by_key(|p| p.1)
                && y >= frame.y1 - 1 - pad
            {
                root.draw(&Text::new(
                    dm(seafield::frame::wrap_lon(lon), 'E', 'W', lon_step),
                    (x + pad, frame.y1 - 1 - pad),
                    label_bottom.clone(),
                ))
                .map_err(err)?;
            }
        }
        m += lon_step;
    }
    Ok(())
}

/// A scale bar in nautical miles in the plotting area's lower right corner, about a fifth
/// of its width, in alternating segments.
pub(super) fn draw_scale_bar(frame: &Frame, k: Scale, root: &Area) -> Result<(), PlotError> {
    let v = frame.view;
    let target = v.width() / 5.0;
    let length = super::axes::nice_step(target * 0.6).min(target.max(1e-9) * 1.5);
    let px_len = (length * frame.scale()).round() as i32;
    if px_len < k.px(20.0) {
        return Ok(());
    }
    let right = frame.x1 - 1 - k.px(14.0);
    let left = right - px_len;
    let base = frame.y1 - 1 - k.px(16.0);
    let h = k.px(5.0);
    let back = RGBColor(0xFF, 0xFF, 0xFF).mix(0.75);
    root.draw(&Rectangle::new(
        [
            (left - k.px(6.0), base - h - k.px(20.0)),
            (right + k.px(6.0), base + k.px(6.0)),
        ],
        back.filled(),
    ))
    .map_err(err)?;
    let parts = 4;
    for i in 0..parts {
        let a = left + px_len * i / parts;
        let b = left + px_len * (i + 1) / parts;
        let style = if i % 2 == 0 {
            INK.filled()
        } else {
            WHITE.filled()
        };
        root.draw(&Rectangle::new([(a, base - h), (b, base)], style))
            .map_err(err)?;
    }
    root.draw(&Rectangle::new(
        [(left, base - h), (right, base)],
        INK.stroke_width(k.w(1.0)),
    ))
    .map_err(err)?;
    let dec = if length >= 1.0 { 0 } else { 2 };
    let label = format!("{} Nm", super::style::num(length, dec));
    root.draw(&Text::new(
        label,
        ((left + right) / 2, base - h - k.px(3.0)),
        text(12.0 * k.0, false, INK, Pos::new(HPos::Center, VPos::Bottom)),
    ))
    .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::dm;

    #[test]
    fn degrees_and_minutes() {
        assert_eq!(dm(60.4166667, 'N', 'S', 5.0), "60°25′N");
        assert_eq!(dm(-33.5, 'N', 'S', 30.0), "33°30′S");
        assert_eq!(dm(5.125, 'E', 'W', 0.5), "5°07.5′E");
        assert_eq!(dm(-4.0, 'E', 'W', 60.0), "4°W");
        assert_eq!(dm(0.0, 'E', 'W', 10.0), "0°00′E");
    }
}
