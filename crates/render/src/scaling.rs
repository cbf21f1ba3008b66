//! The cost of a robot step as worlds grow (`gatebot bench`): nanoseconds per step against the
//! number of obstacles at one density (the arena growing with them), and against the arena's
//! side with the obstacles fixed; both on a logarithmic axis, one panel each, so that a flat
//! line is a cost that does not grow.
//!
//! Pixels: each panel's plot area spans its first to last x value, log-scaled, left to right,
//! and 0 to a little above the largest cost bottom to top.

use crate::Figure;
use crate::canvas::{Canvas, Color, GRID, INK, MUTED, Point, Style, TextStyle};

const WIDTH: f64 = 860.0;
const HEIGHT: f64 = 380.0;
const TOP: f64 = 76.0;
const BOTTOM: f64 = 62.0;
const MARGIN: f64 = 64.0;
const GAP: f64 = 70.0;

const SERIES: Color = Color::hex(0x1a73e8);

/// One sweep: its title, the x axis' name, and (x, ns per step) points, x growing.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Above the panel, e.g. `obstacles at 0.4 per m²`.
    pub title: String,
    /// Under the x axis, e.g. `obstacles`.
    pub axis: String,
    /// (x, nanoseconds per step), x > 0 and growing.
    pub points: Vec<(f64, f64)>,
}

/// The cost of a step as worlds grow, two sweeps side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingFigure {
    /// The title above both panels.
    pub title: String,
    /// The left panel and the right one.
    pub sweeps: [Sweep; 2],
}

impl Figure for ScalingFigure {
    fn size(&self) -> (f64, f64) {
        (WIDTH, HEIGHT)
    }

    fn draw(&self, c: &mut dyn Canvas) {
        c.text(
            (MARGIN, 30.0),
            &self.title,
            &TextStyle::new(17.0, INK).class("title"),
        );
        let top = self
            .sweeps
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold(0.0f64, f64::max);
        let ceiling = nice_ceiling(top * 1.15);
        let panel = (WIDTH - 2.0 * MARGIN - GAP) / 2.0;
        for (k, sweep) in self.sweeps.iter().enumerate() {
            let x0 = MARGIN + k as f64 * (panel + GAP);
            draw_sweep(c, sweep, (x0, x0 + panel), ceiling);
        }
    }
}

/// The smallest of 1, 2 or 5 times a power of ten at least `v` (100 for nothing to show).
fn nice_ceiling(v: f64) -> f64 {
    if !(v > 0.0 && v.is_finite()) {
        return 100.0;
    }
    let power = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|&c| c >= v)
        .unwrap_or(10.0 * power)
}

/// One panel between `x0` and `x1`, costs from 0 to `ceiling`.
fn draw_sweep(c: &mut dyn Canvas, sweep: &Sweep, (x0, x1): (f64, f64), ceiling: f64) {
    let (y0, y1) = (HEIGHT - BOTTOM, TOP);
    let small = TextStyle::new(11.0, MUTED);
    let y_of = |v: f64| y0 - (v / ceiling).clamp(0.0, 1.0) * (y0 - y1);
    let xs: Vec<f64> = sweep.points.iter().map(|p| p.0.log10()).collect();
    let (lo, hi) = match (xs.first(), xs.last()) {
        (Some(&lo), Some(&hi)) if hi > lo => (lo, hi),
        (Some(&lo), _) => (lo - 0.5, lo + 0.5),
        _ => (0.0, 1.0),
    };
    let pad = (x1 - x0) * 0.06;
    let x_of = |log: f64| x0 + pad + (log - lo) / (hi - lo) * (x1 - x0 - 2.0 * pad);
    c.text((x0, y1 - 22.0), &sweep.title, &TextStyle::new(13.0, INK));
    // round ticks: fifths of 100 or 500, quarters of 200
    let ticks = if (ceiling / 10f64.powf(ceiling.log10().floor()) - 2.0).abs() < 1e-9 {
        4
    } else {
        5
    };
    for step in 0..=ticks {
        let v = ceiling * f64::from(step) / f64::from(ticks);
        let y = y_of(v);
        c.line((x0, y), (x1, y), &Style::stroke(GRID, 1.0).class("grid"));
        c.text((x0 - 8.0, y + 4.0), &format!("{v:.0}"), &small.end());
    }
    c.line((x0, y0), (x1, y0), &Style::stroke(INK, 1.2).class("axis"));
    c.line((x0, y0), (x0, y1), &Style::stroke(INK, 1.2).class("axis"));
    c.text(
        ((x0 + x1) / 2.0, y0 + 44.0),
        &format!("{} (logarithmic)", sweep.axis),
        &TextStyle::new(12.0, INK).middle(),
    );
    c.text((x0 - 8.0, y1 - 6.0), "ns per step", &small);
    let points: Vec<Point> = sweep
        .points
        .iter()
        .zip(&xs)
        .map(|(&(x, v), &log)| {
            let at = (x_of(log), y_of(v));
            c.line((at.0, y0), (at.0, y0 + 5.0), &Style::stroke(MUTED, 1.0));
            c.text((at.0, y0 + 20.0), &format_x(x), &small.middle());
            c.text(
                (at.0, at.1 - 10.0),
                &format!("{v:.0}"),
                &TextStyle::new(11.0, SERIES).middle(),
            );
            at
        })
        .collect();
    c.polyline(&points, &Style::stroke(SERIES, 2.2).class("cost"));
    for &p in &points {
        c.circle(
            p,
            4.5,
            &Style::fill(SERIES).outlined(Color::hex(0xffffff), 1.5),
        );
    }
}

/// An x value as the axis shows it: `10`, `1,000`, `16 m` stays `16`.
fn format_x(x: f64) -> String {
    let n = x.round() as u64;
    let digits = n.to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> ScalingFigure {
        ScalingFigure {
            title: "cost".into(),
            sweeps: [
                Sweep {
                    title: "obstacles".into(),
                    axis: "obstacles".into(),
                    points: vec![(10.0, 150.0), (100.0, 170.0), (10_000.0, 260.0)],
                },
                Sweep {
                    title: "arena".into(),
                    axis: "side, m".into(),
                    points: vec![(16.0, 120.0), (500.0, 60.0)],
                },
            ],
        }
    }

    #[test]
    fn ceilings_are_round() {
        assert_eq!(nice_ceiling(299.0), 500.0);
        assert_eq!(nice_ceiling(100.0), 100.0);
        assert_eq!(nice_ceiling(101.0), 200.0);
        assert_eq!(nice_ceiling(0.0), 100.0);
        assert_eq!(nice_ceiling(f64::NAN), 100.0);
    }

    #[test]
    fn x_values_get_thousands_separators() {
        assert_eq!(format_x(10.0), "10");
        assert_eq!(format_x(1_000.0), "1,000");
        assert_eq!(format_x(10_000.0), "10,000");
        assert_eq!(format_x(158.1), "158");
    }

    #[test]
    fn every_point_is_drawn_with_its_cost_and_its_x() {
        let svg = crate::svg(&figure());
        assert_eq!(svg.matches("<circle").count(), 5, "{svg}");
        for label in [
            "10,000",
            "260",
            "500",
            "ns per step",
            "side, m (logarithmic)",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        // one sweep of a single point still draws
        let mut one = figure();
        one.sweeps[1].points.truncate(1);
        assert_eq!(crate::svg(&one).matches("<circle").count(), 4);
    }
}
