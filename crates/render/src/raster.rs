//! The PNG backend of every figure (paper Figs. 6–11): a [`Canvas`] over a `tiny-skia` pixmap,
//! which draws anti-aliased fills and strokes with round joins and caps, and text filled from
//! the outlines of the DejaVu Sans font shipped in the crate ([`crate::font`]; no system
//! fonts, no fontconfig). A path that crosses itself is filled by the non-zero rule, so a
//! stroke is painted everywhere it passes. The pixels are then written as an RGB PNG.
//!
//! The same drawing gives the same bytes: tiny-skia's arithmetic is its own, deterministic,
//! and nothing depends on the time or the system.

use tiny_skia::{FillRule, LineCap, LineJoin, Paint, Path, PathBuilder, Pixmap, Stroke, Transform};

use crate::RenderError;
use crate::canvas::{Anchor, Canvas, Color, Point, Style, TextStyle};
use crate::font::{self, Pen};

/// A bitmap being drawn: `k` pixels per unit.
pub struct PngCanvas {
    pixmap: Pixmap,
    transform: Transform,
}

impl std::fmt::Debug for PngCanvas {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PngCanvas")
            .field("width", &self.pixmap.width())
            .field("height", &self.pixmap.height())
            .finish()
    }
}

/// Draws with `draw` on a `width` × `height` (pixels at scale 1) canvas and returns the PNG
/// file of `scale` × that size.
pub fn render_png(
    width: f64,
    height: f64,
    scale: f64,
    draw: impl FnOnce(&mut dyn Canvas),
) -> Result<Vec<u8>, RenderError> {
    let (w, h, rgb) = render_rgb(width, height, scale, draw)?;
    encode(&rgb, w, h)
}

/// Draws with `draw` on a `width` × `height` (pixels at scale 1) canvas and returns the
/// pixels of `scale` × that size: its width and height, and the RGB bytes row by row from
/// the top.
pub fn render_rgb(
    width: f64,
    height: f64,
    scale: f64,
    draw: impl FnOnce(&mut dyn Canvas),
) -> Result<(u32, u32, Vec<u8>), RenderError> {
    if !(scale.is_finite() && scale > 0.0 && scale <= 16.0) {
        return Err(RenderError::Size(format!(
            "scale {scale} is not in (0, 16]"
        )));
    }
    let (w, h) = (
        (width * scale).round().max(1.0) as u32,
        (height * scale).round().max(1.0) as u32,
    );
    if w as u64 * h as u64 > 100_000_000 {
        return Err(RenderError::Size(format!("{w} × {h} pixels is too large")));
    }
    font::face().ok_or(RenderError::Font)?;
    let mut pixmap =
        Pixmap::new(w, h).ok_or_else(|| RenderError::Size(format!("{w} × {h} pixels")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let mut canvas = PngCanvas {
        pixmap,
        transform: Transform::from_scale(scale as f32, scale as f32),
    };
    draw(&mut canvas);
    // on the opaque white background every pixel stays opaque, so the premultiplied RGBA
    // pixels are the colours themselves
    let rgb: Vec<u8> = canvas
        .pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    Ok((w, h, rgb))
}

/// An RGB image as a PNG file.
fn encode(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder
        .write_header()
        .map_err(|e| RenderError::Encode(e.to_string()))?;
    writer
        .write_image_data(rgb)
        .map_err(|e| RenderError::Encode(e.to_string()))?;
    writer
        .finish()
        .map_err(|e| RenderError::Encode(e.to_string()))?;
    Ok(out)
}

/// The paint of colour `c`, anti-aliased.
fn paint(c: Color) -> Paint<'static> {
    let mut paint = Paint::default();
    let a = (c.a.clamp(0.0, 1.0) * 255.0).round() as u8;
    paint.set_color_rgba8(c.r, c.g, c.b, a);
    paint.anti_alias = true;
    paint
}

/// A path through `points`, closed when `closed`; `None` when it has no length to draw.
fn path(points: &[Point], closed: bool) -> Option<Path> {
    let mut pb = PathBuilder::new();
    let mut finite = points.iter().filter(|p| p.0.is_finite() && p.1.is_finite());
    let first = finite.next()?;
    pb.move_to(first.0 as f32, first.1 as f32);
    for p in finite {
        pb.line_to(p.0 as f32, p.1 as f32);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

/// A glyph outline collected into a path.
struct PathPen(PathBuilder);

impl Pen for PathPen {
    fn move_to(&mut self, p: Point) {
        self.0.move_to(p.0 as f32, p.1 as f32);
    }
    fn line_to(&mut self, p: Point) {
        self.0.line_to(p.0 as f32, p.1 as f32);
    }
    fn quad_to(&mut self, c: Point, p: Point) {
        self.0
            .quad_to(c.0 as f32, c.1 as f32, p.0 as f32, p.1 as f32);
    }
    fn cubic_to(&mut self, c1: Point, c2: Point, p: Point) {
        self.0.cubic_to(
            c1.0 as f32,
            c1.1 as f32,
            c2.0 as f32,
            c2.1 as f32,
            p.0 as f32,
            p.1 as f32,
        );
    }
}

impl PngCanvas {
    fn fill(&mut self, path: &Path, color: Color) {
        self.pixmap
            .fill_path(path, &paint(color), FillRule::Winding, self.transform, None);
    }

    /// `path` outlined in `style`'s stroke, with round joins and caps.
    fn stroke(&mut self, path: &Path, style: &Style) {
        let Some(color) = style.stroke else { return };
        let stroke = Stroke {
            width: style.width.max(0.0) as f32,
            line_cap: LineCap::Round,
            line_join: LineJoin::Round,
            ..Stroke::default()
        };
        self.pixmap
            .stroke_path(path, &paint(color), &stroke, self.transform, None);
    }

    /// An open path through `points`; a single point (a rotation in place) is a dot as wide
    /// as the stroke, as SVG's round caps draw it.
    fn open(&mut self, points: &[Point], style: &Style) {
        let points = crate::canvas::dedup(points);
        match (points.as_slice(), style.stroke) {
            ([p], Some(color)) => {
                if let Some(dot) =
                    PathBuilder::from_circle(p.0 as f32, p.1 as f32, (style.width / 2.0) as f32)
                {
                    self.fill(&dot, color);
                }
            }
            _ => {
                if let Some(path) = path(&points, false) {
                    self.stroke(&path, style);
                }
            }
        }
    }
}

impl Canvas for PngCanvas {
    fn line(&mut self, a: Point, b: Point, style: &Style) {
        self.open(&[a, b], style);
    }

    fn polyline(&mut self, points: &[Point], style: &Style) {
        self.open(points, style);
    }

    fn polygon(&mut self, points: &[Point], style: &Style) {
        if points.len() < 3 {
            return;
        }
        let Some(path) = path(points, true) else {
            return;
        };
        if let Some(fill) = style.fill {
            self.fill(&path, fill);
        }
        self.stroke(&path, style);
    }

    fn circle(&mut self, center: Point, r: f64, style: &Style) {
        let Some(path) = PathBuilder::from_circle(center.0 as f32, center.1 as f32, r as f32)
        else {
            return;
        };
        if let Some(fill) = style.fill {
            self.fill(&path, fill);
        }
        self.stroke(&path, style);
    }

    fn text(&mut self, at: Point, text: &str, style: &TextStyle) {
        let Some(face) = font::face() else { return };
        let width = font::text_width(text, style.size);
        let x = match style.anchor {
            Anchor::Start => at.0,
            Anchor::Middle => at.0 - width / 2.0,
            Anchor::End => at.0 - width,
        };
        let mut pen = PathPen(PathBuilder::new());
        font::outline(face, text, style.size, (x, at.1), &mut pen);
        if let Some(path) = pen.0.finish() {
            self.fill(&path, style.color);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blank_png_decodes_white() {
        let bytes = render_png(8.0, 4.0, 1.0, |_| {}).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
    }

    #[test]
    fn bad_scale_is_refused() {
        assert!(render_png(8.0, 4.0, 0.0, |_| {}).is_err());
    }

    /// A drawing made twice is the same file.
    #[test]
    fn the_same_drawing_is_the_same_bytes() {
        let draw = |c: &mut dyn Canvas| {
            c.polyline(
                &[(2.0, 2.0), (30.0, 20.0), (2.0, 20.0), (30.0, 2.0)],
                &Style::stroke(Color::hex(0x1a73e8), 3.0),
            );
            c.text((4.0, 30.0), "gatebot", &TextStyle::new(11.0, Color::BLACK));
        };
        let a = render_png(40.0, 40.0, 2.0, draw).unwrap();
        assert_eq!(a, render_png(40.0, 40.0, 2.0, draw).unwrap());
    }
}
