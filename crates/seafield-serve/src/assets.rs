//! The page, embedded in the binary: no build step, nothing fetched from elsewhere.

use axum::http::header;
use axum::response::IntoResponse;

/// The page.
pub(crate) const INDEX_HTML: &str = include_str!("../assets/index.html");
/// Its script: drawing (SVG), dragging, the side panel, the replay.
pub(crate) const APP_JS: &str = include_str!("../assets/app.js");
/// Its style.
pub(crate) const STYLE_CSS: &str = include_str!("../assets/style.css");

/// An asset with its content type, never cached (the binary may change under the page).
pub(crate) fn asset(content_type: &'static str, body: &'static str) -> impl IntoResponse {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
}
