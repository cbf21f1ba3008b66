//! The SVG backend of every figure (paper Figs. 6–11): a [`Canvas`] that writes SVG 1.1 text
//! itself, one element per primitive, so that a figure is a standalone `.svg` file or, with
//! [`inline`], an `<svg>` element inside the HTML report. Coordinates are user units = pixels.

use std::fmt::Write;

use crate::canvas::{Anchor, Canvas, Color, Point, Style, TextStyle};

/// The font stack of every text: the shipped DejaVu Sans first, as the PNGs use it.
pub const FONT_FAMILY: &str = "'DejaVu Sans', Verdana, Arial, sans-serif";

/// The SVG namespace declaration of a standalone file.
const XMLNS: &str = r#" xmlns="http://www.w3.org/2000/svg""#;

/// An SVG document being written.
#[derive(Debug, Clone)]
pub struct SvgCanvas {
    out: String,
}

impl SvgCanvas {
    /// A blank `width` × `height` pixel drawing on a white background.
    pub fn new(width: f64, height: f64) -> Self {
        let mut out = String::with_capacity(64 * 1024);
        let _ = write!(
            out,
            r#"<svg{XMLNS} width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FONT_FAMILY}">"#,
            w = num(width),
            h = num(height),
        );
        out.push('\n');
        let _ = writeln!(
            out,
            r#"<rect class="background" x="0" y="0" width="{}" height="{}" fill="white"/>"#,
            num(width),
            num(height)
        );
        Self { out }
    }

    /// Appends an SVG fragment as it is (the report adds its animated robot this way).
    pub fn raw(&mut self, fragment: &str) {
        self.out.push_str(fragment);
        self.out.push('\n');
    }

    /// The finished document.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }

    fn open(&mut self, tag: &str, class: Option<&'static str>) {
        self.out.push('<');
        self.out.push_str(tag);
        if let Some(c) = class {
            let _ = write!(self.out, r#" class="{}""#, escape(c));
        }
    }

    fn paint(&mut self, style: &Style, fill: bool) {
        match (fill, style.fill) {
            (true, Some(c)) => self.color_attr("fill", c),
            _ => self.out.push_str(r#" fill="none""#),
        }
        if let Some(c) = style.stroke {
            self.color_attr("stroke", c);
            let _ = write!(self.out, r#" stroke-width="{}""#, num(style.width));
        }
    }

    fn color_attr(&mut self, name: &str, c: Color) {
        let _ = write!(self.out, r#" {name}="{}""#, c.to_hex());
        if c.a < 1.0 {
            let _ = write!(self.out, r#" {name}-opacity="{}""#, num3(c.a));
        }
    }

    fn points(&mut self, points: &[Point]) {
        self.out.push_str(r#" points=""#);
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                self.out.push(' ');
            }
            let _ = write!(self.out, "{},{}", num(p.0), num(p.1));
        }
        self.out.push('"');
    }
}

impl Canvas for SvgCanvas {
    fn line(&mut self, a: Point, b: Point, style: &Style) {
        self.open("line", style.class);
        let _ = write!(
            self.out,
            r#" x1="{}" y1="{}" x2="{}" y2="{}""#,
            num(a.0),
            num(a.1),
            num(b.0),
            num(b.1)
        );
        self.paint(style, false);
        self.out.push_str(" stroke-linecap=\"round\"/>\n");
    }

    fn polyline(&mut self, points: &[Point], style: &Style) {
        if points.len() < 2 {
            return;
        }
        self.open("polyline", style.class);
        self.points(points);
        self.paint(style, false);
        self.out
            .push_str(" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n");
    }

    fn polygon(&mut self, points: &[Point], style: &Style) {
        if points.len() < 3 {
            return;
        }
        self.open("polygon", style.class);
        self.points(points);
        self.paint(style, true);
        self.out.push_str(" stroke-linejoin=\"round\"/>\n");
    }

    fn circle(&mut self, center: Point, r: f64, style: &Style) {
        self.open("circle", style.class);
        let _ = write!(
            self.out,
            r#" cx="{}" cy="{}" r="{}""#,
            num(center.0),
            num(center.1),
            num(r)
        );
        self.paint(style, true);
        self.out.push_str("/>\n");
    }

    fn text(&mut self, at: Point, text: &str, style: &TextStyle) {
        self.open("text", style.class);
        let anchor = match style.anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let _ = write!(
            self.out,
            r#" x="{}" y="{}" font-size="{}" text-anchor="{anchor}""#,
            num(at.0),
            num(at.1),
            num(style.size)
        );
        self.color_attr("fill", style.color);
        let _ = writeln!(self.out, ">{}</text>", escape(text));
    }
}

/// `svg` made fit to sit inside HTML: the XML namespace declaration (a URL) dropped, as HTML
/// parsers put `<svg>` in the SVG namespace by themselves.
pub fn inline(svg: &str) -> String {
    svg.replacen(XMLNS, "", 1)
}

/// Escapes text for XML text and attributes with maud's escaper, the one of the HTML report
/// (`&`, `<`, `>`, `"`), and `'` as `&#39;` too, as the figures have always been written, so
/// that a figure made again is the same file.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let _ = maud::Escaper::new(&mut out).write_str(s);
    out.replace('\'', "&#39;")
}

/// A coordinate with at most 2 decimals, no trailing zeros.
pub(crate) fn num(v: f64) -> String {
    trim(format!("{:.2}", if v.is_finite() { v } else { 0.0 }))
}

/// A number with at most 3 decimals, no trailing zeros.
fn num3(v: f64) -> String {
    trim(format!("{v:.3}"))
}

fn trim(s: String) -> String {
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.256), "1.26");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(f64::NAN), "0");
    }

    #[test]
    fn primitives_become_elements() {
        let mut c = SvgCanvas::new(10.0, 10.0);
        c.circle((1.0, 2.0), 3.0, &Style::fill(Color::BLACK).class("dot"));
        c.text(
            (0.0, 5.0),
            "a<b & 'c'",
            &TextStyle::new(9.0, Color::BLACK).middle(),
        );
        c.polyline(
            &[(0.0, 0.0), (1.0, 1.0)],
            &Style::stroke(Color::BLACK.alpha(0.5), 2.0),
        );
        let s = c.finish();
        assert!(s.contains(r##"<circle class="dot" cx="1" cy="2" r="3" fill="#000000"/>"##));
        assert!(s.contains("a&lt;b &amp; &#39;c&#39;"));
        assert!(s.contains(r#"stroke-opacity="0.5""#));
        assert!(s.ends_with("</svg>\n"));
        assert!(!inline(&s).contains("http"));
    }

    #[test]
    fn escaped_text_and_attributes_read_back_as_written() {
        const MARKUP: &str = r#"<a href="x">&'y'</a>"#;
        assert_eq!(
            escape(MARKUP),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;y&#39;&lt;/a&gt;"
        );
        let mut c = SvgCanvas::new(10.0, 10.0);
        let style = TextStyle::new(9.0, Color::BLACK).class(MARKUP);
        c.text((0.0, 5.0), MARKUP, &style);
        let svg = c.finish();
        let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
        let text = doc
            .descendants()
            .find(|n| n.has_tag_name("text"))
            .expect("a text");
        assert_eq!(text.attribute("class"), Some(MARKUP));
        assert_eq!(text.text(), Some(MARKUP));
    }
}
