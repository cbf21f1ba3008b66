//! The drawing backend of every figure (paper Figs. 6–11): a [`Canvas`] takes five primitives —
//! line, polyline, polygon, circle and text — so that a figure is described once and drawn to
//! SVG ([`crate::svg::SvgCanvas`]), PNG ([`crate::raster::PngCanvas`]) or a list of primitives
//! for tests ([`crate::recording::Recording`]).
//!
//! **Coordinates are pixels**: the origin is the top-left corner, x to the right, y *down*,
//! one unit is one CSS pixel of the SVG and one pixel of a PNG drawn at scale 1. Widths, radii
//! and font sizes are in the same unit. Each figure maps its own data (metres of the world,
//! generations, fitness) to pixels, and says how in its module.

/// A point in pixels: `(x, y)`, y down.
pub type Point = (f64, f64);

/// An sRGB colour with opacity `a` in 0..=1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color {
    /// Red, 0..=255.
    pub r: u8,
    /// Green, 0..=255.
    pub g: u8,
    /// Blue, 0..=255.
    pub b: u8,
    /// Opacity, 0 (transparent) ..= 1 (opaque).
    pub a: f64,
}

impl Color {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b, a: 1.0 }
    }

    /// The colour `0xRRGGBB`, opaque.
    pub const fn hex(rgb: u32) -> Self {
        Self::rgb((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8)
    }

    /// The same colour with opacity `a`.
    pub const fn alpha(self, a: f64) -> Self {
        Self { a, ..self }
    }

    /// Black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// White.
    pub const WHITE: Color = Color::rgb(255, 255, 255);

    /// `#rrggbb`, the opacity left out.
    pub fn to_hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// Relative luminance (0 black ..= 1 white), to choose a legible ink on this colour.
    pub fn luminance(self) -> f64 {
        let lin = |c: u8| {
            let c = c as f64 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * lin(self.r) + 0.7152 * lin(self.g) + 0.0722 * lin(self.b)
    }

    /// Black or white, whichever reads better on this colour.
    pub fn ink(self) -> Color {
        if self.luminance() > 0.3 {
            Color::hex(0x202124)
        } else {
            Color::WHITE
        }
    }
}

/// The ink of titles, axes and labels, shared by every figure.
pub(crate) const INK: Color = Color::hex(0x202124);
/// The ink of secondary text and ticks.
pub(crate) const MUTED: Color = Color::hex(0x5f6368);
/// The colour of grid lines.
pub(crate) const GRID: Color = Color::hex(0xe8eaed);

/// How a shape is painted: an optional fill, an optional outline of `width` pixels, and an
/// optional class name (an SVG `class` attribute; tests find shapes by it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Fill colour, if filled. Lines and polylines ignore it.
    pub fill: Option<Color>,
    /// Outline colour, if outlined.
    pub stroke: Option<Color>,
    /// Outline width in pixels.
    pub width: f64,
    /// What the shape is (`"obstacle"`, `"restart"`, `"hit"`, ...).
    pub class: Option<&'static str>,
}

impl Style {
    /// An outline of `width` pixels.
    pub const fn stroke(color: Color, width: f64) -> Self {
        Self {
            fill: None,
            stroke: Some(color),
            width,
            class: None,
        }
    }

    /// A fill without outline.
    pub const fn fill(color: Color) -> Self {
        Self {
            fill: Some(color),
            stroke: None,
            width: 0.0,
            class: None,
        }
    }

    /// This style with an outline as well.
    pub const fn outlined(self, color: Color, width: f64) -> Self {
        Self {
            stroke: Some(color),
            width,
            ..self
        }
    }

    /// This style with a class name.
    pub const fn class(self, class: &'static str) -> Self {
        Self {
            class: Some(class),
            ..self
        }
    }
}

/// Where a text's anchor point lies along the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// How a text is set: the point given to [`Canvas::text`] is on the baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextStyle {
    /// Font size (the em) in pixels.
    pub size: f64,
    /// Colour.
    pub color: Color,
    /// Horizontal placement.
    pub anchor: Anchor,
    /// What the text is, as for [`Style::class`].
    pub class: Option<&'static str>,
}

impl TextStyle {
    /// Text of `size` pixels in `color`, starting at the point.
    pub const fn new(size: f64, color: Color) -> Self {
        Self {
            size,
            color,
            anchor: Anchor::Start,
            class: None,
        }
    }

    /// Placed by `anchor`.
    pub const fn anchor(self, anchor: Anchor) -> Self {
        Self { anchor, ..self }
    }

    /// Centred on the point.
    pub const fn middle(self) -> Self {
        self.anchor(Anchor::Middle)
    }

    /// Ending at the point.
    pub const fn end(self) -> Self {
        self.anchor(Anchor::End)
    }

    /// With a class name.
    pub const fn class(self, class: &'static str) -> Self {
        Self {
            class: Some(class),
            ..self
        }
    }
}

/// A surface that figures draw on, in pixels (see the module doc).
pub trait Canvas {
    /// A straight line from `a` to `b` with `style`'s outline.
    fn line(&mut self, a: Point, b: Point, style: &Style);
    /// An open path through `points` with `style`'s outline, round joins and caps.
    fn polyline(&mut self, points: &[Point], style: &Style);
    /// A closed polygon through `points`, filled and/or outlined.
    fn polygon(&mut self, points: &[Point], style: &Style);
    /// A circle of radius `r` about `center`, filled and/or outlined.
    fn circle(&mut self, center: Point, r: f64, style: &Style);
    /// One line of text whose baseline passes through `at`.
    fn text(&mut self, at: Point, text: &str, style: &TextStyle);
}

/// The width of `text` at `size` pixels, measured with the shipped font's advances and
/// kerning (see [`crate::font`]).
pub fn text_width(text: &str, size: f64) -> f64 {
    crate::font::text_width(text, size)
}

/// `s`, cut with an ellipsis to fit `width` pixels at `size`.
pub fn shorten(s: &str, width: f64, size: f64) -> String {
    if text_width(s, size) <= width {
        return s.to_string();
    }
    let mut out: String = s.to_string();
    while !out.is_empty() && text_width(&out, size) + text_width("…", size) > width {
        out.pop();
    }
    out.push('…');
    out
}

/// `s` broken into at most `lines` lines of at most `width` pixels at `size`, measured: after
/// a space, `/`, `-` or `_` where it can, inside a word that is wider than a line; the last
/// line ends with an ellipsis if the text does not fit.
pub fn wrap(s: &str, width: f64, size: f64, lines: usize) -> Vec<String> {
    // the pieces a line may end after, each with the break character it ends in
    let mut pieces: Vec<String> = Vec::new();
    let mut piece = String::new();
    for ch in s.chars() {
        piece.push(ch);
        if matches!(ch, ' ' | '/' | '-' | '_') {
            pieces.push(std::mem::take(&mut piece));
        }
    }
    if !piece.is_empty() {
        pieces.push(piece);
    }
    let mut out: Vec<String> = Vec::new();
    let mut line = String::new();
    for piece in pieces {
        let joined = format!("{line}{piece}");
        if text_width(joined.trim_end(), size) <= width {
            line = joined;
            continue;
        }
        if !line.is_empty() {
            out.push(line.trim_end().to_string());
            line = String::new();
        }
        // a piece wider than a line is cut where it must be
        for ch in piece.chars() {
            if !line.is_empty() && text_width(format!("{line}{ch}").trim_end(), size) > width {
                out.push(std::mem::take(&mut line));
            }
            line.push(ch);
        }
    }
    if !line.trim_end().is_empty() || out.is_empty() {
        out.push(line.trim_end().to_string());
    }
    if out.len() > lines {
        let tail = out[lines - 1..].join(" ");
        out.truncate(lines - 1);
        out.push(shorten(&tail, width, size));
    }
    out
}

/// Removes consecutive duplicate points (a rotation in place leaves the centre where it was).
pub fn dedup(points: &[Point]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(points.len());
    for &p in points {
        if out
            .last()
            .is_none_or(|q| (q.0 - p.0).abs() > 1e-9 || (q.1 - p.1).abs() > 1e-9)
        {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_round_trips() {
        assert_eq!(Color::hex(0x0072b2).to_hex(), "#0072b2");
        assert_eq!(Color::hex(0x0072b2).alpha(0.5).a, 0.5);
    }

    #[test]
    fn ink_contrasts() {
        assert_eq!(Color::hex(0xf0e442).ink(), Color::hex(0x202124));
        assert_eq!(Color::hex(0x333333).ink(), Color::WHITE);
    }

    #[test]
    fn shorten_fits() {
        assert_eq!(shorten("abc", 100.0, 10.0), "abc");
        let s = shorten(&"x".repeat(100), 60.0, 10.0);
        assert!(s.ends_with('…') && text_width(&s, 10.0) <= 60.0);
    }

    /// A long name is wrapped where it breaks, never wider than the line, and every
    /// character is kept when the lines suffice.
    #[test]
    fn wrap_breaks_at_measured_widths() {
        let name = "runs/concave-seed12/best.json of generation 412";
        let lines = wrap(name, 120.0, 13.0, 4);
        assert!(lines.len() > 1, "{lines:?}");
        assert!(
            lines.iter().all(|l| text_width(l, 13.0) <= 120.0),
            "{lines:?}"
        );
        assert_eq!(lines.concat().replace(' ', ""), name.replace(' ', ""));
        assert_eq!(wrap("short", 120.0, 13.0, 3), vec!["short"]);
        let long = "x".repeat(200);
        let two = wrap(&long, 120.0, 13.0, 2);
        assert_eq!(two.len(), 2);
        assert!(two[1].ends_with('…') && text_width(&two[1], 13.0) <= 120.0);
    }

    #[test]
    fn dedup_drops_repeats_only() {
        let p = dedup(&[(0.0, 0.0), (0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 0.0)]);
        assert_eq!(p, vec![(0.0, 0.0), (1.0, 0.0), (0.0, 0.0)]);
    }
}
