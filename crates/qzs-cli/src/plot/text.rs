//! Text of the plots: a small markup for subscripts, widths measured with the shipped font (so
//! the layout knows where every label ends), and the SVG `<text>` element.
//!
//! Markup: `_` followed by `{…}` or by a run of letters and digits is a subscript: `α_QZS`,
//! `k_v`, `T_{Fz}`. Everything else is literal.

use super::fonts;
use std::fmt::Write;

/// Font size of subscripts relative to the text.
const SUB_SCALE: f64 = 0.72;
/// Downward shift of subscripts, in units of the text's font size.
const SUB_SHIFT: f64 = 0.28;

/// A piece of text: literal, or a subscript.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Span {
    /// The characters.
    pub text: String,
    /// Whether it is set as a subscript.
    pub sub: bool,
}

/// `markup` as spans ([`Span`]); an `_` with nothing to subscript stays literal.
pub fn spans(markup: &str) -> Vec<Span> {
    let mut out: Vec<Span> = Vec::new();
    let mut push = |text: String, sub: bool| {
        if text.is_empty() {
            return;
        }
        match out.last_mut() {
            Some(last) if last.sub == sub => last.text.push_str(&text),
            _ => out.push(Span { text, sub }),
        }
    };
    let mut rest = markup;
    while let Some(i) = rest.find('_') {
        push(rest[..i].to_string(), false);
        let after = &rest[i + 1..];
        if let Some(inner) = after.strip_prefix('{').and_then(|a| a.split_once('}')) {
            push(inner.0.to_string(), true);
            rest = inner.1;
            continue;
        }
        let n = after
            .char_indices()
            .find(|(_, c)| !c.is_alphanumeric())
            .map_or(after.len(), |(k, _)| k);
        if n == 0 {
            push("_".into(), false);
        } else {
            push(after[..n].to_string(), true);
        }
        rest = &after[n..];
    }
    push(rest.to_string(), false);
    out
}

/// Width in pixels of `markup` set at `size` px in the shipped font (advance widths, no kerning).
pub fn width(markup: &str, size: f64, bold: bool) -> f64 {
    spans(markup)
        .iter()
        .map(|s| {
            let scale = if s.sub { size * SUB_SCALE } else { size };
            fonts::advance(&s.text, bold) * scale
        })
        .sum()
}

/// XML-escaped `s`.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// How a text element is placed and set.
#[derive(Debug, Clone, Copy)]
pub struct Style {
    /// Font size, px.
    pub size: f64,
    /// Bold weight.
    pub bold: bool,
    /// Fill colour, `#RRGGBB`.
    pub colour: &'static str,
    /// Horizontal anchor: 0 left, 0.5 centre, 1 right (of the measured width).
    pub anchor: f64,
    /// Rotation in degrees about the anchor point (−90: reading upwards).
    pub rotate: f64,
}

impl Style {
    /// Regular text of `size` px, left-anchored, dark grey.
    pub fn new(size: f64) -> Style {
        Style {
            size,
            bold: false,
            colour: "#222222",
            anchor: 0.0,
            rotate: 0.0,
        }
    }
}

/// Appends a `<text>` of `markup` at `(x, y)` (baseline) in `style` to `svg`.
pub fn write(svg: &mut String, markup: &str, (x, y): (f64, f64), style: Style) {
    let w = width(markup, style.size, style.bold);
    let transform = if style.rotate == 0.0 {
        String::new()
    } else {
        format!(" transform=\"rotate({} {x:.1} {y:.1})\"", style.rotate)
    };
    let _ = write!(
        svg,
        "<text x=\"{:.1}\" y=\"{y:.1}\" font-size=\"{}\"{}{transform} fill=\"{}\">",
        x - style.anchor * w,
        style.size,
        if style.bold {
            " font-weight=\"bold\""
        } else {
            ""
        },
        style.colour
    );
    let shift = SUB_SHIFT * style.size;
    let mut shifted = false;
    for s in spans(markup) {
        let text = escape(&s.text);
        match (s.sub, shifted) {
            (true, _) => {
                let _ = write!(
                    svg,
                    "<tspan dy=\"{shift:.1}\" font-size=\"{:.1}\">{text}</tspan>",
                    style.size * SUB_SCALE
                );
                shifted = true;
            }
            (false, true) => {
                let _ = write!(svg, "<tspan dy=\"{:.1}\">{text}</tspan>", -shift);
                shifted = false;
            }
            (false, false) => svg.push_str(&text),
        }
    }
    svg.push_str("</text>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(text: &str, sub: bool) -> Span {
        Span {
            text: text.into(),
            sub,
        }
    }

    #[test]
    fn subscripts_are_parsed() {
        assert_eq!(
            spans("α = α_QZS = 0.5"),
            [s("α = α", false), s("QZS", true), s(" = 0.5", false)]
        );
        assert_eq!(
            spans("f/(k_v R)"),
            [s("f/(k", false), s("v", true), s(" R)", false)]
        );
        assert_eq!(
            spans("T_{F z}!"),
            [s("T", false), s("F z", true), s("!", false)]
        );
        assert_eq!(spans("a_ b"), [s("a_ b", false)]);
    }

    #[test]
    fn widths_come_from_the_font() {
        // DejaVu Sans: digits advance 1303/2048 em, so ten at 20 px are 127.2 px wide.
        assert!((width("0123456789", 20.0, false) - 127.246).abs() < 0.01);
        // A subscript is set at 72 %.
        let plain = width("QZS", 10.0, false);
        assert!((width("_QZS", 10.0, false) - 0.72 * plain).abs() < 1e-9);
    }

    #[test]
    fn the_element_shifts_subscripts_and_back() {
        let mut svg = String::new();
        write(&mut svg, "k_v R", (0.0, 10.0), Style::new(10.0));
        assert!(
            svg.contains(
                "k<tspan dy=\"2.8\" font-size=\"7.2\">v</tspan><tspan dy=\"-2.8\"> R</tspan>"
            ),
            "{svg}"
        );
    }
}
