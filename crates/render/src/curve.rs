//! The generalisation curve (beyond the paper): the share of the legs of worlds never trained
//! in that controllers complete, against the worlds they trained in (1, 4, 16 generated
//! worlds, and worlds drawn afresh), one dot per seed and the mean joined by a line, with
//! reference lines (the hand-coded controller, the controllers evolved in one world).
//!
//! Pixels: the plot area spans the training settings evenly left to right and 0–100% bottom
//! to top.

use crate::Figure;
use crate::canvas::{Canvas, Color, GRID, INK, MUTED, Point, Style, TextStyle, text_width};

const WIDTH: f64 = 860.0;
const HEIGHT: f64 = 430.0;
const LEFT: f64 = 64.0;
const TOP: f64 = 70.0;
const RIGHT: f64 = 250.0;
const BOTTOM: f64 = 62.0;

/// Colour of the evolved controllers' dots and mean.
pub const EVOLVED: Color = Color::hex(0x1a73e8);
/// Colour of one seed's dot: the evolved colour, lighter.
const SEED: Color = Color::hex(0x8ab4f8);
/// Colours of the reference lines, in order.
pub const REFERENCES: [Color; 3] = [
    Color::hex(0xe8710a),
    Color::hex(0x188038),
    Color::hex(0x9334e6),
];

/// One training setting of the curve: its label and one value (percent) per seed.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint {
    /// What it trained in, e.g. `16 worlds`.
    pub label: String,
    /// Percent of the legs completed in the unseen worlds, per seed.
    pub values: Vec<f64>,
}

/// The generalisation curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveFigure {
    /// The title above the plot.
    pub title: String,
    /// The training settings, left to right.
    pub points: Vec<CurvePoint>,
    /// Horizontal reference lines: label and percent.
    pub references: Vec<(String, f64)>,
    /// What the settings are, below the axis.
    pub x_label: String,
    /// What the percent is, above the axis.
    pub y_label: String,
}

impl CurveFigure {
    fn mean(values: &[f64]) -> Option<f64> {
        (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
    }
}

impl Figure for CurveFigure {
    fn size(&self) -> (f64, f64) {
        (WIDTH, HEIGHT)
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let (x0, x1) = (LEFT, WIDTH - RIGHT);
        let (y0, y1) = (HEIGHT - BOTTOM, TOP);
        let n = self.points.len().max(1) as f64;
        let x_of = |i: usize| x0 + (i as f64 + 0.5) / n * (x1 - x0);
        let y_of = |v: f64| y0 - v.clamp(0.0, 100.0) / 100.0 * (y0 - y1);
        c.text(
            (LEFT, 30.0),
            &self.title,
            &TextStyle::new(17.0, INK).class("title"),
        );
        let small = TextStyle::new(11.0, MUTED);
        for step in 0..=5 {
            let v = f64::from(step) * 20.0;
            let y = y_of(v);
            c.line((x0, y), (x1, y), &Style::stroke(GRID, 1.0).class("grid"));
            c.text((x0 - 8.0, y + 4.0), &format!("{v:.0}%"), &small.end());
        }
        c.line((x0, y0), (x1, y0), &Style::stroke(INK, 1.2).class("axis"));
        c.line((x0, y0), (x0, y1), &Style::stroke(INK, 1.2).class("axis"));
        c.text(
            ((x0 + x1) / 2.0, y0 + 44.0),
            &self.x_label,
            &TextStyle::new(13.0, INK).middle(),
        );
        c.text(
            (x0 - 8.0, y1 - 14.0),
            &self.y_label,
            &TextStyle::new(12.0, MUTED),
        );
        for (k, (label, v)) in self.references.iter().enumerate() {
            let color = REFERENCES[k % REFERENCES.len()];
            let y = y_of(*v);
            c.line(
                (x0, y),
                (x1, y),
                &Style::stroke(color, 1.6).class("reference"),
            );
            c.text(
                (x1 + 8.0, y + 4.0),
                &format!("{label} {v:.1}%"),
                &TextStyle::new(11.0, color),
            );
        }
        let mut means: Vec<Point> = Vec::new();
        for (i, point) in self.points.iter().enumerate() {
            let x = x_of(i);
            c.line((x, y0), (x, y0 + 5.0), &Style::stroke(MUTED, 1.0));
            c.text((x, y0 + 20.0), &point.label, &small.middle());
            for &v in &point.values {
                c.circle((x, y_of(v)), 3.5, &Style::fill(SEED).class("seed"));
            }
            if let Some(m) = Self::mean(&point.values) {
                means.push((x, y_of(m)));
                let label = format!("{m:.1}%");
                let w = text_width(&label, 11.0);
                c.text(
                    (x + 10.0 + w / 2.0, y_of(m) - 8.0),
                    &label,
                    &TextStyle::new(11.0, EVOLVED).middle(),
                );
            }
        }
        c.polyline(&means, &Style::stroke(EVOLVED, 2.2).class("mean"));
        for &p in &means {
            c.circle(
                p,
                5.5,
                &Style::fill(EVOLVED).outlined(Color::hex(0xffffff), 1.5),
            );
        }
        c.text(
            (x1 + 8.0, y1 + 4.0),
            "small dots: seeds; large: their mean",
            &TextStyle::new(11.0, EVOLVED),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_seed_is_a_dot_and_every_reference_a_line() {
        let figure = CurveFigure {
            title: "t".into(),
            points: vec![
                CurvePoint {
                    label: "1 world".into(),
                    values: vec![50.0, 70.0],
                },
                CurvePoint {
                    label: "drawn".into(),
                    values: vec![90.0, 100.0, 95.0],
                },
            ],
            references: vec![("hand-coded".into(), 88.0)],
            x_label: "x".into(),
            y_label: "y".into(),
        };
        let r = crate::record(&figure);
        assert_eq!(r.with_class("seed").count(), 5);
        assert_eq!(r.with_class("reference").count(), 1);
        assert_eq!(r.with_class("mean").count(), 1);
        assert!(crate::svg(&figure).contains("hand-coded 88.0%"));
    }
}
