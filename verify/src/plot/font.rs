//! The bundled font: DejaVu Sans (`assets/fonts/`, licence beside it),
//! registered with plotters' `ab_glyph` text backend as `sans-serif`, so no
//! fontconfig/freetype system library is needed.

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

use crate::error::{Error, Result};

/// The font family name every plot uses.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();

/// Registers the bundled font once per process (later calls are free).
pub fn ensure_font() -> Result<()> {
    let outcome = REGISTERED.get_or_init(|| {
        register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS)
            .map_err(|_| "the bundled DejaVuSans.ttf is not a valid font".to_string())
    });
    outcome.clone().map_err(|message| Error::Plot {
        file: "(font)".into(),
        message,
    })
}
