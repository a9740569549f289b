//! The embedded DejaVu Sans faces, registered once with plotters (for text layout) and
//! loaded once into a font database for resvg (for rasterising), so that text renders the
//! same on a machine without any fonts installed.

use plotters::style::FontStyle;
use resvg::usvg::fontdb;
use std::sync::{Arc, OnceLock};

/// The family name written into the SVG. A list: viewers with DejaVu Sans use it, others fall
/// back to their sans-serif; resvg finds DejaVu Sans in its database.
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";
/// The family loaded into the font database.
pub(crate) const DEJAVU: &str = "DejaVu Sans";

static PLOTTERS_FONTS: OnceLock<bool> = OnceLock::new();
static FONT_DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();

/// Registers the embedded faces with plotters under [`FAMILY`] and `sans-serif`, once.
/// Returns false when a face could not be parsed.
pub(crate) fn register_plotters_fonts() -> bool {
    *PLOTTERS_FONTS.get_or_init(|| {
        let mut ok = true;
        for name in [FAMILY, "sans-serif"] {
            ok &= plotters::style::register_font(name, FontStyle::Normal, dejavu::sans::regular())
                .is_ok();
            ok &=
                plotters::style::register_font(name, FontStyle::Bold, dejavu::sans::bold()).is_ok();
        }
        ok
    })
}

/// A font database holding only the embedded faces, with DejaVu Sans as every generic family.
pub(crate) fn font_db() -> Arc<fontdb::Database> {
    FONT_DB
        .get_or_init(|| {
            let mut db = fontdb::Database::new();
            db.load_font_source(fontdb::Source::Binary(Arc::new(dejavu::sans::regular())));
            db.load_font_source(fontdb::Source::Binary(Arc::new(dejavu::sans::bold())));
            db.set_sans_serif_family(DEJAVU);
            db.set_serif_family(DEJAVU);
            db.set_monospace_family(DEJAVU);
            db.set_cursive_family(DEJAVU);
            db.set_fantasy_family(DEJAVU);
            Arc::new(db)
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_faces_load() {
        assert!(register_plotters_fonts());
        let db = font_db();
        assert_eq!(db.len(), 2);
        assert!(
            db.faces()
                .all(|f| f.families.iter().any(|(n, _)| n == DEJAVU))
        );
    }
}
