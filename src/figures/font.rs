//! Embedded text font, so that figures need no system font library.
//!
//! DejaVuSans.ttf: Bitstream Vera licence (DejaVu changes public domain), which allows
//! redistribution and embedding; see <https://dejavu-fonts.github.io/License.html>.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use super::FigureError;

/// Font family name the figures use (also plotters' default family, so that every
/// default text style resolves to the embedded font).
pub(crate) const FAMILY: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("DejaVuSans.ttf");
static REGISTERED: OnceLock<bool> = OnceLock::new();

/// Register the embedded font with plotters (once per process).
pub(crate) fn ensure_font() -> Result<(), FigureError> {
    let ok = *REGISTERED.get_or_init(|| {
        [FontStyle::Normal, FontStyle::Bold]
            .into_iter()
            .all(|style| plotters::style::register_font(FAMILY, style, FONT_BYTES).is_ok())
    });
    if ok { Ok(()) } else { Err(FigureError::Font) }
}
