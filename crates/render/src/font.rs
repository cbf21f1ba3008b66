//! The font of every figure's text (paper Figs. 6–11): DejaVu Sans, shipped in `assets/` so
//! that no system fonts are needed. The PNG backend fills its glyph outlines, and every
//! figure measures its text with the font's own advances and kerning ([`text_width`]), so a
//! legend box, a wrapped name or an ellipsis fits the text as the PNG draws it (the SVG names
//! the same font first).

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, GlyphId, OutlineCurve};

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`).
pub const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The shipped font, parsed once per process; `None` if it cannot be read.
pub(crate) fn face() -> Option<&'static FontRef<'static>> {
    static FACE: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FACE.get_or_init(|| FontRef::try_from_slice(FONT).ok())
        .as_ref()
}

/// The glyphs of `text` set at `size` pixels to the em: each glyph and the x of its origin,
/// from 0, with kerning; and the advance of the whole line.
fn layout(font: &FontRef<'_>, text: &str, size: f64) -> (Vec<(GlyphId, f64)>, f64) {
    let k = size / f64::from(font.units_per_em().unwrap_or(2048.0));
    let mut x = 0.0;
    let mut last: Option<GlyphId> = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for ch in text.chars() {
        let id = font.glyph_id(ch);
        if let Some(prev) = last {
            x += f64::from(font.kern_unscaled(prev, id)) * k;
        }
        glyphs.push((id, x));
        x += f64::from(font.h_advance_unscaled(id)) * k;
        last = Some(id);
    }
    (glyphs, x)
}

/// The width of `text` set in the shipped font at `size` pixels to the em.
pub fn text_width(text: &str, size: f64) -> f64 {
    match face() {
        Some(font) => layout(font, text, size).1,
        // the font is compiled in; were it unreadable, about DejaVu Sans's mean advance
        None => text.chars().count() as f64 * 0.6 * size,
    }
}

/// A pen that receives a glyph outline in pixels, y down.
pub(crate) trait Pen {
    /// Starts a new contour at `p`.
    fn move_to(&mut self, p: (f64, f64));
    /// A straight edge to `p`.
    fn line_to(&mut self, p: (f64, f64));
    /// A quadratic Bézier edge through control `c` to `p`.
    fn quad_to(&mut self, c: (f64, f64), p: (f64, f64));
    /// A cubic Bézier edge through controls `c1`, `c2` to `p`.
    fn cubic_to(&mut self, c1: (f64, f64), c2: (f64, f64), p: (f64, f64));
}

/// Traces the outlines of `text` at `size` pixels with its baseline starting at `origin`.
pub(crate) fn outline(
    font: &FontRef<'_>,
    text: &str,
    size: f64,
    origin: (f64, f64),
    pen: &mut dyn Pen,
) {
    let k = size / f64::from(font.units_per_em().unwrap_or(2048.0));
    let (glyphs, _) = layout(font, text, size);
    for (id, x) in glyphs {
        let Some(outline) = font.outline(id) else {
            continue;
        };
        // font units are y up; the canvas is y down
        let px = |p: ab_glyph::Point| {
            (
                origin.0 + x + f64::from(p.x) * k,
                origin.1 - f64::from(p.y) * k,
            )
        };
        let mut at: Option<ab_glyph::Point> = None;
        for curve in &outline.curves {
            let (start, end) = match curve {
                OutlineCurve::Line(a, b)
                | OutlineCurve::Quad(a, _, b)
                | OutlineCurve::Cubic(a, _, _, b) => (*a, *b),
            };
            if at != Some(start) {
                pen.move_to(px(start));
            }
            match curve {
                OutlineCurve::Line(_, b) => pen.line_to(px(*b)),
                OutlineCurve::Quad(_, c, b) => pen.quad_to(px(*c), px(*b)),
                OutlineCurve::Cubic(_, c1, c2, b) => pen.cubic_to(px(*c1), px(*c2), px(*b)),
            }
            at = Some(end);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_font_reads_and_measures() {
        assert!(face().is_some());
        let w = text_width("mmmm", 10.0);
        assert!(w > text_width("iiii", 10.0) && w > 20.0 && w < 45.0, "{w}");
        assert_eq!(text_width("", 12.0), 0.0);
        // width scales with the size
        assert!((text_width("gatebot", 20.0) - 2.0 * text_width("gatebot", 10.0)).abs() < 1e-9);
    }
}
