//! The evolution curve of paper Fig. 8: the fitness of the best individual normalised to the
//! 64 new positions (`best_fitness / 64`), the mean fitness likewise, and the best individual's
//! robot steps normalised to the largest over the run (the legend says what 1 is, as the
//! paper's "1 = 3015 motions"), against the generation.
//!
//! The data is the run's history (`State::history`), or `generations.csv` read back by
//! [`parse_generations_csv`]. Pixels: the plot area spans the generations left to right and
//! 0..=1 (more when a run reached every target: fitness then exceeds 64) bottom to top.

use gatebot_core::learn::evolve::GenerationStats;
use gatebot_core::sim::world::RESTARTS;

use crate::Figure;
use crate::canvas::{Canvas, Color, Point, Style, TextStyle};
use crate::trajectory::nice_step;

const WIDTH: f64 = 860.0;
const HEIGHT: f64 = 490.0;
const LEFT: f64 = 64.0;
const TOP: f64 = 78.0;
const RIGHT: f64 = 270.0;
const BOTTOM: f64 = 58.0;

const INK: Color = Color::hex(0x202124);
const MUTED: Color = Color::hex(0x5f6368);
const GRID: Color = Color::hex(0xe8eaed);
/// Colour of the best fitness curve.
pub const BEST: Color = Color::hex(0x1a73e8);
/// Colour of the mean fitness curve.
pub const MEAN: Color = Color::hex(0x188038);
/// Colour of the best individual's steps curve.
pub const STEPS: Color = Color::hex(0xe8710a);

/// A line of `generations.csv` that could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("generations.csv line {line}: {message}")]
pub struct CsvError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Reads `generations.csv` (its header, then one line per generation, as
/// `GenerationStats::csv_line` writes them). Blank lines are skipped.
pub fn parse_generations_csv(text: &str) -> Result<Vec<GenerationStats>, CsvError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let err = |line: usize, message: String| CsvError {
        line: line + 1,
        message,
    };
    match lines.next() {
        Some((_, h)) if h.trim() == GenerationStats::CSV_HEADER => {}
        Some((i, h)) => {
            return Err(err(
                i,
                format!(
                    "expected the header `{}`, found `{}`",
                    GenerationStats::CSV_HEADER,
                    h.trim()
                ),
            ));
        }
        None => return Err(err(0, "empty file, expected a header".into())),
    }
    let mut out = Vec::new();
    for (i, line) in lines {
        let f: Vec<&str> = line.trim().split(',').map(str::trim).collect();
        if f.len() != 7 {
            return Err(err(i, format!("expected 7 fields, found {}", f.len())));
        }
        let int = |k: usize, name: &str| {
            f[k].parse::<u64>()
                .map_err(|_| err(i, format!("{name} `{}` is not a whole number", f[k])))
        };
        let real = |k: usize, name: &str| {
            f[k].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(i, format!("{name} `{}` is not a finite number", f[k])))
        };
        let small = |v: u64, name: &str| {
            u32::try_from(v).map_err(|_| err(i, format!("{name} {v} is too large")))
        };
        out.push(GenerationStats {
            generation: small(int(0, "generation")?, "generation")?,
            best_fitness: real(1, "best_fitness")?,
            best_reaches: small(int(2, "best_reaches")?, "best_reaches")?,
            best_steps: int(3, "best_steps")?,
            mean_fitness: real(4, "mean_fitness")?,
            evaluations: int(5, "evaluations")?,
            robot_steps: int(6, "robot_steps")?,
        });
    }
    Ok(out)
}

/// One curve: its class, colour, width, and the normalised value of a generation.
struct Curve {
    class: &'static str,
    color: Color,
    width: f64,
    value: Box<dyn Fn(&GenerationStats) -> f64>,
}

/// Fig. 8: the evolution curve of a run.
#[derive(Debug, Clone, Copy)]
pub struct EvolutionFigure<'a> {
    /// One entry per generation, in order.
    pub history: &'a [GenerationStats],
}

impl<'a> EvolutionFigure<'a> {
    /// The curve of `history`.
    pub fn new(history: &'a [GenerationStats]) -> Self {
        Self { history }
    }

    /// The largest best-individual steps of the run: what 1 on the steps curve means.
    pub fn steps_unit(&self) -> u64 {
        self.history.iter().map(|h| h.best_steps).max().unwrap_or(0)
    }

    /// The generation range on the x axis.
    fn x_range(&self) -> (f64, f64) {
        let first = self.history.first().map_or(0.0, |h| h.generation as f64);
        let last = self.history.last().map_or(1.0, |h| h.generation as f64);
        if last > first {
            (first, last)
        } else {
            (first, first + 1.0)
        }
    }

    /// The top of the y axis: 1, or a tenth above the highest normalised fitness.
    fn y_max(&self) -> f64 {
        let top = self
            .history
            .iter()
            .map(|h| h.best_fitness.max(h.mean_fitness) / RESTARTS as f64)
            .fold(1.0, f64::max);
        (top * 10.0 - 1e-9).ceil() / 10.0
    }
}

impl Figure for EvolutionFigure<'_> {
    fn size(&self) -> (f64, f64) {
        (WIDTH, HEIGHT)
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let (x0, x1) = (LEFT, WIDTH - RIGHT);
        let (y0, y1) = (HEIGHT - BOTTOM, TOP);
        let (g0, g1) = self.x_range();
        let ymax = self.y_max();
        let px = |g: f64, v: f64| -> Point {
            (
                x0 + (g - g0) / (g1 - g0) * (x1 - x0),
                y0 - v / ymax * (y0 - y1),
            )
        };
        c.text(
            (LEFT, 30.0),
            "Fitness and robot steps of the best individual",
            &TextStyle::new(17.0, INK).class("title"),
        );
        // grid, ticks and labels
        let small = TextStyle::new(11.0, MUTED);
        let ystep = nice_step(ymax, 10);
        let mut v = 0.0;
        while v <= ymax + 1e-9 {
            let (a, b) = (px(g0, v), px(g1, v));
            c.line(a, b, &Style::stroke(GRID, 1.0).class("grid"));
            c.line((a.0 - 5.0, a.1), a, &Style::stroke(MUTED, 1.0));
            c.text((a.0 - 8.0, a.1 + 4.0), &format!("{v:.1}"), &small.end());
            v += ystep;
        }
        let gstep = nice_step(g1 - g0, 10).max(1.0);
        let mut g = (g0 / gstep).ceil() * gstep;
        while g <= g1 + 1e-9 {
            let (a, b) = (px(g, 0.0), px(g, ymax));
            c.line(a, b, &Style::stroke(GRID, 1.0).class("grid"));
            c.line(a, (a.0, a.1 + 5.0), &Style::stroke(MUTED, 1.0));
            c.text((a.0, a.1 + 18.0), &format!("{g:.0}"), &small.middle());
            g += gstep;
        }
        c.line(
            px(g0, 0.0),
            px(g1, 0.0),
            &Style::stroke(INK, 1.2).class("axis"),
        );
        c.line(
            px(g0, 0.0),
            px(g0, ymax),
            &Style::stroke(INK, 1.2).class("axis"),
        );
        c.text(
            ((x0 + x1) / 2.0, y0 + 40.0),
            "generation",
            &TextStyle::new(13.0, INK).middle(),
        );
        c.text(
            (x0 - 8.0, y1 - 12.0),
            "normalised (0 to 1)",
            &TextStyle::new(12.0, MUTED),
        );
        if self.history.is_empty() {
            c.text(
                ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
                "no generations yet",
                &TextStyle::new(14.0, MUTED).middle(),
            );
        }
        // the curves
        let unit = self.steps_unit().max(1) as f64;
        let n = RESTARTS as f64;
        let series = [
            Curve {
                class: "mean-fitness",
                color: MEAN,
                width: 1.4,
                value: Box::new(move |h| h.mean_fitness / n),
            },
            Curve {
                class: "best-steps",
                color: STEPS,
                width: 1.8,
                value: Box::new(move |h| h.best_steps as f64 / unit),
            },
            Curve {
                class: "best-fitness",
                color: BEST,
                width: 2.4,
                value: Box::new(move |h| h.best_fitness / n),
            },
        ];
        for curve in &series {
            let (color, width) = (&curve.color, &curve.width);
            let pts: Vec<Point> = self
                .history
                .iter()
                .map(|h| px(h.generation as f64, (curve.value)(h)))
                .collect();
            c.polyline(&pts, &Style::stroke(*color, *width).class(curve.class));
            if pts.len() <= 40 {
                for p in &pts {
                    c.circle(*p, 2.6, &Style::fill(*color).class("point"));
                }
            }
        }
        self.legend(c, x1 + 24.0, TOP);
    }
}

impl EvolutionFigure<'_> {
    fn legend(&self, c: &mut dyn Canvas, x: f64, y: f64) {
        let w = RIGHT - 40.0;
        let h = 214.0;
        c.polygon(
            &[(x, y), (x + w, y), (x + w, y + h), (x, y + h)],
            &Style::fill(Color::hex(0xf8f9fa))
                .outlined(Color::hex(0xdadce0), 1.0)
                .class("legend"),
        );
        let text = TextStyle::new(13.0, INK);
        let note = TextStyle::new(11.5, MUTED);
        let entries = [
            (
                BEST,
                2.4,
                "best fitness",
                "1 = 64 new positions".to_string(),
            ),
            (
                STEPS,
                1.8,
                "best individual's steps",
                format!("1 = {} motions", self.steps_unit()),
            ),
            (
                MEAN,
                1.4,
                "mean fitness",
                "of the population, / 64".to_string(),
            ),
        ];
        for (i, (color, width, name, unit)) in entries.iter().enumerate() {
            let ly = y + 26.0 + i as f64 * 44.0;
            c.line(
                (x + 12.0, ly - 4.0),
                (x + 40.0, ly - 4.0),
                &Style::stroke(*color, *width + 0.6),
            );
            c.text((x + 50.0, ly), name, &text);
            c.text((x + 50.0, ly + 16.0), unit, &note.class("legend-unit"));
        }
        if let Some(last) = self.history.last() {
            let ly = y + 26.0 + 3.0 * 44.0;
            c.line(
                (x + 10.0, ly - 16.0),
                (x + w - 10.0, ly - 16.0),
                &Style::stroke(Color::hex(0xdadce0), 1.0),
            );
            c.text(
                (x + 12.0, ly + 2.0),
                &format!(
                    "generation {}: best {:.3}",
                    last.generation, last.best_fitness
                ),
                &note,
            );
            c.text(
                (x + 12.0, ly + 20.0),
                &format!("{} reaches, {} steps", last.best_reaches, last.best_steps),
                &note,
            );
            c.text(
                (x + 12.0, ly + 38.0),
                &format!("{} episodes simulated", last.evaluations),
                &note,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(generation: u32, best: f64, steps: u64) -> GenerationStats {
        GenerationStats {
            generation,
            best_fitness: best,
            best_reaches: best as u32,
            best_steps: steps,
            mean_fitness: best / 2.0,
            evaluations: 20 * (generation as u64 + 1),
            robot_steps: 1000,
        }
    }

    #[test]
    fn csv_round_trips() {
        let h = vec![stats(0, 0.5, 40), stats(1, 1.25, 300)];
        let mut text = String::from(GenerationStats::CSV_HEADER);
        text.push('\n');
        for s in &h {
            text.push_str(&s.csv_line());
            text.push('\n');
        }
        assert_eq!(parse_generations_csv(&text).unwrap(), h);
        assert_eq!(
            parse_generations_csv(&text.replace('\n', "\r\n")).unwrap(),
            h
        );
    }

    #[test]
    fn csv_errors_name_the_line() {
        let text = format!("{}\n0,1,1,1,1,1\n", GenerationStats::CSV_HEADER);
        let e = parse_generations_csv(&text).unwrap_err();
        assert_eq!(e.line, 2);
        assert!(parse_generations_csv("a,b\n").is_err());
        let text = format!("{}\n0,NaN,1,1,1,1,1\n", GenerationStats::CSV_HEADER);
        assert!(
            parse_generations_csv(&text)
                .unwrap_err()
                .message
                .contains("best_fitness")
        );
    }

    #[test]
    fn axis_grows_past_one_when_all_targets_are_reached() {
        let h = [stats(0, 10.0, 10), stats(1, 64.9, 3015)];
        let f = EvolutionFigure::new(&h);
        assert!((f.y_max() - 1.1).abs() < 1e-12);
        assert_eq!(f.steps_unit(), 3015);
        assert!((EvolutionFigure::new(&h[..1]).y_max() - 1.0).abs() < 1e-12);
    }
}
