//! The font of every plot: DejaVu Sans (regular and bold), shipped inside the binary by the
//! `dejavu` crate. The layout measures text with it ([`advance`]) and the PNG renderer is given
//! it alone ([`database`]), so text looks the same on a machine with no system fonts.

use std::sync::{Arc, OnceLock};

/// Family name the SVG asks for (and the one font in [`database`]).
pub const FAMILY: &str = "DejaVu Sans";

/// The parsed faces, regular and bold; `None` if the shipped bytes fail to parse.
fn faces() -> Option<&'static (ttf_parser::Face<'static>, ttf_parser::Face<'static>)> {
    static FACES: OnceLock<Option<(ttf_parser::Face<'static>, ttf_parser::Face<'static>)>> =
        OnceLock::new();
    FACES
        .get_or_init(|| {
            let regular = ttf_parser::Face::parse(dejavu::sans::regular(), 0).ok()?;
            let bold = ttf_parser::Face::parse(dejavu::sans::bold(), 0).ok()?;
            Some((regular, bold))
        })
        .as_ref()
}

/// Advance width of `text` in em (sum of the glyphs' horizontal advances, no kerning); a
/// character the font lacks counts as 0.6 em, as does every character if the font fails to parse.
pub fn advance(text: &str, bold: bool) -> f64 {
    const FALLBACK: f64 = 0.6;
    let Some((regular, heavy)) = faces() else {
        return FALLBACK * text.chars().count() as f64;
    };
    let face = if bold { heavy } else { regular };
    let em = f64::from(face.units_per_em());
    text.chars()
        .map(|c| {
            face.glyph_index(c)
                .and_then(|g| face.glyph_hor_advance(g))
                .map_or(FALLBACK, |a| f64::from(a) / em)
        })
        .sum()
}

/// A font database holding the shipped faces only, with every generic family mapped to them.
pub fn database() -> Arc<resvg::usvg::fontdb::Database> {
    static DB: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family(FAMILY);
        db.set_serif_family(FAMILY);
        db.set_monospace_family(FAMILY);
        Arc::new(db)
    })
    .clone()
}
