//! SVG to PNG with resvg, using the embedded font.

use crate::PlotError;
use crate::fonts;
use resvg::{tiny_skia, usvg};

/// Parses an SVG with the embedded fonts only.
pub(crate) fn parse(svg: &str) -> Result<usvg::Tree, PlotError> {
    let opt = usvg::Options {
        fontdb: fonts::font_db(),
        font_family: fonts::DEJAVU.to_string(),
        ..usvg::Options::default()
    };
    usvg::Tree::from_str(svg, &opt).map_err(|e| PlotError::Svg(e.to_string()))
}

/// Rasterises `svg` onto a white `width` × `height` canvas and encodes it as PNG.
pub(crate) fn svg_to_png(svg: &str, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let tree = parse(svg)?;
    let mut pixmap =
        tiny_skia::Pixmap::new(width, height).ok_or(PlotError::InvalidSize { width, height })?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let size = tree.size();
    let transform = tiny_skia::Transform::from_scale(
        width as f32 / size.width(),
        height as f32 / size.height(),
    );
    resvg::render(&tree, transform, &mut pixmap.as_mut());
    pixmap
        .encode_png()
        .map_err(|e| PlotError::Png(e.to_string()))
}
