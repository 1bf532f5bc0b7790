//! Text of the plots, drawn by plotters in DejaVu Sans registered from the `dejavu` crate's bytes
//! (no system font is read), and a small markup for subscripts, which plotters 0.3.7 cannot set
//! (its SVG backend writes one `<text>` per string): each span is its own plotters text, placed
//! by the widths plotters measures.
//!
//! Markup: `_` followed by `{…}` or by a run of letters and digits is a subscript: `α_QZS`,
//! `k_v`, `T_{Fz}`. Everything else is literal.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The family every text asks for: registered with plotters, the one font resvg is given.
pub const FAMILY: &str = "DejaVu Sans";
/// plotters' SVG backend writes `font-size` = size / 1.24: a text of `s` px is asked at 1.24 s.
const SVG_SIZE: f64 = 1.24;
/// Shown width per width plotters measures: plotters' ab_glyph layout scales DejaVu Sans to its
/// ascent − descent (1901 + 483 font units) per size, the SVG to an em (2048 units) per size/1.24.
const SHOWN_PER_MEASURED: f64 = 2384.0 / (2048.0 * SVG_SIZE);
/// Font size of subscripts relative to the text.
const SUB_SCALE: f64 = 0.72;
/// Downward shift of a subscript's middle from the text's, in units of the text's size.
const SUB_SHIFT: f64 = 0.36;

/// Registers the shipped faces with plotters (once).
pub fn register() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    // The bytes are the crate's TTF files, which parse: a failure could only leave the texts
    // unmeasured and undrawn, reported then by plotters as a font error.
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FAMILY, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// `text` as markup that [`spans`] reads back as `text` itself: a backslash before every `_`.
pub fn literal(text: &str) -> String {
    text.replace('_', "\\_")
}

/// `markup` as spans (text, is a subscript); an `_` after a backslash or with nothing to
/// subscript is a literal `_`.
pub fn spans(markup: &str) -> Vec<(String, bool)> {
    let mut out: Vec<(String, bool)> = Vec::new();
    let mut push = |text: &str, sub: bool| match out.last_mut() {
        _ if text.is_empty() => {}
        Some(last) if last.1 == sub => last.0.push_str(text),
        _ => out.push((text.to_string(), sub)),
    };
    let mut rest = markup;
    while let Some(i) = rest.find('_') {
        if let Some(text) = rest[..i].strip_suffix('\\') {
            push(text, false);
            push("_", false);
            rest = &rest[i + 1..];
            continue;
        }
        push(&rest[..i], false);
        let after = &rest[i + 1..];
        if let Some((inner, tail)) = after.strip_prefix('{').and_then(|a| a.split_once('}')) {
            push(inner, true);
            rest = tail;
            continue;
        }
        let n = after
            .find(|c: char| !c.is_alphanumeric())
            .unwrap_or(after.len());
        push(if n == 0 { "_" } else { &after[..n] }, n > 0);
        rest = &after[n..];
    }
    push(rest, false);
    out
}

/// How a text is set (in dark grey): size (px per em), weight, whether it is centred on its point
/// (else it starts there) and whether it reads upwards.
#[derive(Debug, Clone, Copy)]
pub struct Style {
    pub size: f64,
    pub bold: bool,
    pub centred: bool,
    pub upwards: bool,
}

impl Style {
    /// Regular text of `size` px, left-anchored.
    pub fn new(size: f64) -> Style {
        Style {
            size,
            bold: false,
            centred: false,
            upwards: false,
        }
    }

    /// Regular text of `size` px, centred.
    pub fn centred(size: f64) -> Style {
        Style {
            centred: true,
            ..Style::new(size)
        }
    }

    /// The plotters style of a span at `size` px, anchored at `h`.
    fn plotters(self, size: f64, h: HPos) -> TextStyle<'static> {
        let turn = if self.upwards {
            FontTransform::Rotate270
        } else {
            FontTransform::None
        };
        font(size, self.bold)
            .transform(turn)
            .color(&RGBColor(0x22, 0x22, 0x22))
            .pos(Pos::new(h, VPos::Center))
    }
}

/// The registered font at `size` px, bold or regular.
pub fn font(size: f64, bold: bool) -> FontDesc<'static> {
    let weight = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    FontDesc::new(FontFamily::Name(FAMILY), size * SVG_SIZE, weight)
}

/// Shown width in px of plain `text` at `size` px, as plotters measures it (in whole pixels,
/// rounded down: one is added, so that a span never starts inside the one before it).
fn measure(text: &str, size: f64, bold: bool) -> f64 {
    font(size, bold)
        .box_size(text)
        .map_or(0.6 * size * text.chars().count() as f64, |(w, _)| {
            f64::from(w + 1) * SHOWN_PER_MEASURED
        })
}

/// Width in px of `markup` set at `size` px.
pub fn width(markup: &str, size: f64, bold: bool) -> f64 {
    spans(markup)
        .iter()
        .map(|(t, sub)| measure(t, if *sub { size * SUB_SCALE } else { size }, bold))
        .sum()
}

/// Draws `markup` on `area` with its middle line through `(x, y)` (area pixels), in `style` at
/// the largest size ≤ its own at which it fits in `room` px.
///
/// # Errors
/// When plotters cannot draw (a font it cannot find).
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    markup: &str,
    (x, y): (f64, f64),
    mut style: Style,
    room: f64,
) -> Result<(), String> {
    style.size *= (room / width(markup, style.size, style.bold)).min(1.0);
    let spans = spans(markup);
    let put = |text: &str, size: f64, h: HPos, along: f64, across: f64| {
        let at = if style.upwards {
            (x + across, y - along)
        } else {
            (x + along, y + across)
        };
        area.draw_text(
            text,
            &style.plotters(size, h),
            (at.0.round() as i32, at.1.round() as i32),
        )
        .map_err(|e| e.to_string())
    };
    let (h, share) = match style.centred {
        true => (HPos::Center, 0.5),
        false => (HPos::Left, 0.0),
    };
    if let [(text, false)] = spans.as_slice() {
        return put(text, style.size, h, 0.0, 0.0);
    }
    let mut along = -share * width(markup, style.size, style.bold);
    for (text, sub) in &spans {
        let (size, across) = match sub {
            true => (style.size * SUB_SCALE, SUB_SHIFT * style.size),
            false => (style.size, 0.0),
        };
        // An SVG text drops its leading blanks: they are a shift instead.
        let shown = text.trim_start();
        let lead = measure(&text[..text.len() - shown.len()], size, style.bold);
        put(shown, size, HPos::Left, along + lead, across)?;
        along += measure(text, size, style.bold);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subscripts_are_parsed() {
        let s = |t: &str, sub| (t.to_string(), sub);
        assert_eq!(
            spans("α = α_QZS = 0.5"),
            [s("α = α", false), s("QZS", true), s(" = 0.5", false)]
        );
        assert_eq!(
            spans("T_{F z}!"),
            [s("T", false), s("F z", true), s("!", false)]
        );
        assert_eq!(spans("a_ b"), [s("a_ b", false)]);
        assert_eq!(
            spans(&literal("data/04_two_dof.toml")),
            [s("data/04_two_dof.toml", false)]
        );
    }

    #[test]
    fn widths_come_from_the_registered_font() {
        register();
        // DejaVu Sans: digits advance 1303/2048 em, so ten at 20 px are 127.2 px wide (plotters
        // measures in whole pixels of its own scale, 1.065 of the shown one).
        assert!((width("0123456789", 20.0, false) - 127.246).abs() < 1.0);
        let plain = width("QZS", 10.0, false);
        assert!((width("_QZS", 10.0, false) - 0.72 * plain).abs() < 1.0);
    }
}
