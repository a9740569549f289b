//! The grid, axes and tick labels.

use super::err;
use super::style::{FRAME, INK, Scale, num, text};
use crate::PlotError;
use crate::view::Frame;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The chart as built on the SVG backend, in Nm on both axes.
pub(super) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A nice axis step (1, 2 or 5 times a power of ten) of at least `min_step`.
pub(super) fn nice_step(min_step: f64) -> f64 {
    let p = 10f64.powf(min_step.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= min_step * (1.0 - 1e-9))
        .unwrap_or(10.0 * p)
}

/// Draws the grid, axes, tick labels and axis titles, with one tick step on both axes so
/// that the grid is square like the scale. Over the field map the grid is light.
pub(super) fn draw_axes(
    mut chart: Chart,
    frame: &Frame,
    k: Scale,
    on_field: bool,
) -> Result<(), PlotError> {
    let v = frame.view;
    let step = nice_step(f64::from(k.px(75.0)) / frame.scale());
    let count = |lo: f64, hi: f64| ((hi / step).floor() - (lo / step).ceil()) as usize + 1;
    let dec = (-step.log10().floor()).max(0.0) as usize;
    let fmt = move |x: &f64| num(*x, dec);
    let grid = if on_field {
        RGBColor(0xFF, 0xFF, 0xFF).mix(0.35)
    } else {
        RGBColor(0, 0, 0).mix(0.08)
    };
    chart
        .configure_mesh()
        .x_desc("x (Nm, east)")
        .y_desc("y (Nm, north)")
        .x_labels(count(v.min.x, v.max.x))
        .y_labels(count(v.min.y, v.max.y))
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style(text(
            13.0 * k.0,
            false,
            INK,
            Pos::new(HPos::Center, VPos::Top),
        ))
        .axis_desc_style(text(
            14.5 * k.0,
            false,
            INK,
            Pos::new(HPos::Center, VPos::Top),
        ))
        .bold_line_style(grid.stroke_width(k.w(1.0)))
        .light_line_style(TRANSPARENT)
        .max_light_lines(0)
        .axis_style(FRAME.stroke_width(k.w(1.0)))
        .set_all_tick_mark_size(k.px(5.0))
        .draw()
        .map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::style::quantity;

    #[test]
    fn numbers_and_steps() {
        assert_eq!(num(1.0, 2), "1");
        assert_eq!(num(1.25, 2), "1.25");
        assert_eq!(num(-0.0001, 2), "0");
        assert_eq!(quantity(1e-6, 2), "0.000001");
        assert_eq!(quantity(2.5527e-5, 2), "0.000026");
        assert_eq!(quantity(0.5, 2), "0.5");
        assert_eq!(quantity(0.25, 2), "0.25");
        assert_eq!(quantity(12.345, 2), "12.35");
        assert_eq!(nice_step(0.7), 1.0);
        assert_eq!(nice_step(1.2), 2.0);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(0.03), 0.05);
    }
}
