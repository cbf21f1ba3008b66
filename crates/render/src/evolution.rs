//! The evolution curve of paper Fig. 8, against the generation, in two panels that share the
//! generation axis: above, the fitness of the best individual and the population's mean, in
//! the fitness's own unit (reaches + Φ, SPEC §2: one per target reached plus Φ ≤ 1 for the
//! last leg, so a run that reaches all 64 targets scores between 64 and 65); below, the best
//! individual's robot steps, in motions.
//!
//! The paper normalised both to 1 on one axis (fitness / 64, steps / 3015); drawn so, fitness
//! rises above the "1" of its axis when every target is reached, and the steps, normalised to
//! their own maximum, hide under the fitness line. Each axis here holds its values in their
//! unit, from 0 to a round number at or above the largest.
//!
//! The data is the run's history (`State::history`), or `generations.csv` read back by
//! [`parse_generations_csv`]. Pixels: each panel spans the generations left to right and its
//! axis's range bottom to top.

use gatebot_core::learn::evolve::GenerationStats;
use gatebot_core::sim::world::RESTARTS;

use crate::Figure;
use crate::canvas::{Canvas, Color, GRID, INK, MUTED, Point, Style, TextStyle};
use crate::trajectory::nice_step;

const WIDTH: f64 = 880.0;
const HEIGHT: f64 = 600.0;
const LEFT: f64 = 76.0;
const RIGHT: f64 = 280.0;
/// The fitness panel's top and bottom, and the steps panel's.
const FITNESS_PANEL: (f64, f64) = (84.0, 344.0);
const STEPS_PANEL: (f64, f64) = (404.0, 534.0);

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

/// One curve: its class, colour, width, and its value in a generation.
struct Curve {
    class: &'static str,
    color: Color,
    width: f64,
    value: fn(&GenerationStats) -> f64,
}

/// The fitness curves, the mean first so that the best is drawn on top.
const FITNESS_CURVES: [Curve; 2] = [
    Curve {
        class: "mean-fitness",
        color: MEAN,
        width: 1.6,
        value: |h| h.mean_fitness,
    },
    Curve {
        class: "best-fitness",
        color: BEST,
        width: 2.4,
        value: |h| h.best_fitness,
    },
];

/// The steps curve.
const STEPS_CURVE: Curve = Curve {
    class: "best-steps",
    color: STEPS,
    width: 2.0,
    value: |h| h.best_steps as f64,
};

/// A panel: its class, top and bottom in pixels, and its axis's top value.
#[derive(Debug, Clone, Copy)]
struct Panel {
    class: &'static str,
    top: f64,
    bottom: f64,
    max: f64,
}

impl Panel {
    fn y(&self, v: f64) -> f64 {
        self.bottom - v / self.max * (self.bottom - self.top)
    }
}

/// Fig. 8: the evolution curve of a run.
#[derive(Debug, Clone, Copy)]
pub struct EvolutionFigure<'a> {
    /// One entry per generation, in order.
    pub history: &'a [GenerationStats],
}

/// A round number (a multiple of a 1, 2 or 5 × 10^k step) at or above `v`, and at least 1.
fn round_up(v: f64) -> f64 {
    let v = v.max(1.0);
    let step = nice_step(v, 10);
    (v / step - 1e-9).ceil() * step
}

impl<'a> EvolutionFigure<'a> {
    /// The curve of `history`.
    pub fn new(history: &'a [GenerationStats]) -> Self {
        Self { history }
    }

    /// The top of the fitness axis: a round number at or above every best and mean fitness.
    pub fn fitness_max(&self) -> f64 {
        round_up(
            self.history
                .iter()
                .map(|h| h.best_fitness.max(h.mean_fitness))
                .fold(0.0, f64::max),
        )
    }

    /// The top of the steps axis: a round number at or above every best individual's steps.
    pub fn steps_max(&self) -> f64 {
        round_up(self.history.iter().map(|h| h.best_steps).max().unwrap_or(0) as f64)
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

    fn panels(&self) -> [Panel; 2] {
        [
            Panel {
                class: "fitness-panel",
                top: FITNESS_PANEL.0,
                bottom: FITNESS_PANEL.1,
                max: self.fitness_max(),
            },
            Panel {
                class: "steps-panel",
                top: STEPS_PANEL.0,
                bottom: STEPS_PANEL.1,
                max: self.steps_max(),
            },
        ]
    }

    /// One panel: its frame, grid, value axis titled `title`, and `curves`.
    fn panel(&self, c: &mut dyn Canvas, panel: &Panel, title: &str, curves: &[Curve]) {
        let (x0, x1) = (LEFT, WIDTH - RIGHT);
        let (g0, g1) = self.x_range();
        let x = |g: f64| x0 + (g - g0) / (g1 - g0) * (x1 - x0);
        c.polygon(
            &[
                (x0, panel.top),
                (x1, panel.top),
                (x1, panel.bottom),
                (x0, panel.bottom),
            ],
            &Style::fill(Color::WHITE).class(panel.class),
        );
        let small = TextStyle::new(TICK_SIZE, MUTED);
        let step = nice_step(
            panel.max,
            if panel.bottom - panel.top > 200.0 {
                8
            } else {
                4
            },
        );
        let mut v = 0.0;
        while v <= panel.max + 1e-9 {
            let y = panel.y(v);
            c.line((x0, y), (x1, y), &Style::stroke(GRID, 1.0).class("grid"));
            c.line((x0 - 5.0, y), (x0, y), &Style::stroke(MUTED, 1.0));
            c.text((x0 - 8.0, y + 4.5), &number(v, step), &small.end());
            v += step;
        }
        let gstep = nice_step(g1 - g0, 10).max(1.0);
        let mut g = (g0 / gstep).ceil() * gstep;
        while g <= g1 + 1e-9 {
            let gx = x(g);
            c.line(
                (gx, panel.top),
                (gx, panel.bottom),
                &Style::stroke(GRID, 1.0).class("grid"),
            );
            g += gstep;
        }
        let axis = Style::stroke(INK, 1.2).class("axis");
        c.line((x0, panel.bottom), (x1, panel.bottom), &axis);
        c.line((x0, panel.bottom), (x0, panel.top), &axis);
        c.text(
            (x0 - 8.0, panel.top - 12.0),
            title,
            &TextStyle::new(13.0, INK).class("axis-label"),
        );
        for curve in curves {
            let pts: Vec<Point> = self
                .history
                .iter()
                .map(|h| (x(h.generation as f64), panel.y((curve.value)(h))))
                .collect();
            let style = Style::stroke(curve.color, curve.width).class(curve.class);
            c.polyline(&pts, &style);
            if pts.len() <= 40 {
                for p in &pts {
                    c.circle(*p, 2.8, &Style::fill(curve.color).class("point"));
                }
            }
        }
    }
}

/// `v` with as many decimals as `step` needs.
fn number(v: f64, step: f64) -> String {
    if step >= 1.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

const TICK_SIZE: f64 = 13.0;

impl Figure for EvolutionFigure<'_> {
    fn size(&self) -> (f64, f64) {
        (WIDTH, HEIGHT)
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let (x0, x1) = (LEFT, WIDTH - RIGHT);
        let (g0, g1) = self.x_range();
        c.text(
            (20.0, 32.0),
            "Fitness and robot steps of the best individual",
            &TextStyle::new(18.0, INK).class("title"),
        );
        let [fitness, steps] = self.panels();
        self.panel(c, &fitness, "fitness (reaches + Φ)", &FITNESS_CURVES);
        // every target reached: the fitness is 64 and more
        let all = RESTARTS as f64;
        if all <= fitness.max {
            let y = fitness.y(all);
            c.line(
                (x0, y),
                (x1, y),
                &Style::stroke(MUTED, 1.0).class("all-reached"),
            );
            c.text(
                (x1 - 4.0, y - 5.0),
                "all 64 targets reached",
                &TextStyle::new(11.5, MUTED).end(),
            );
        }
        self.panel(
            c,
            &steps,
            "best individual's robot steps (motions)",
            std::slice::from_ref(&STEPS_CURVE),
        );
        // the generations, under the lower panel
        let small = TextStyle::new(TICK_SIZE, MUTED);
        let gstep = nice_step(g1 - g0, 10).max(1.0);
        let mut g = (g0 / gstep).ceil() * gstep;
        while g <= g1 + 1e-9 {
            let gx = x0 + (g - g0) / (g1 - g0) * (x1 - x0);
            let y = steps.bottom;
            c.line((gx, y), (gx, y + 5.0), &Style::stroke(MUTED, 1.0));
            c.text((gx, y + 20.0), &format!("{g:.0}"), &small.middle());
            g += gstep;
        }
        c.text(
            ((x0 + x1) / 2.0, steps.bottom + 44.0),
            "generation",
            &TextStyle::new(14.0, INK).middle(),
        );
        if self.history.is_empty() {
            c.text(
                ((x0 + x1) / 2.0, (fitness.top + fitness.bottom) / 2.0),
                "no generations yet",
                &TextStyle::new(14.0, MUTED).middle(),
            );
        }
        self.legend(c, x1 + 24.0, FITNESS_PANEL.0);
    }
}

impl EvolutionFigure<'_> {
    fn legend(&self, c: &mut dyn Canvas, x: f64, y: f64) {
        let w = RIGHT - 36.0;
        let h = 236.0;
        c.polygon(
            &[(x, y), (x + w, y), (x + w, y + h), (x, y + h)],
            &Style::fill(Color::hex(0xf8f9fa))
                .outlined(Color::hex(0xdadce0), 1.0)
                .class("legend"),
        );
        let text = TextStyle::new(14.0, INK);
        let note = TextStyle::new(12.0, MUTED);
        let entries = [
            (BEST, 2.4, "best fitness", "reaches + Φ, upper panel"),
            (MEAN, 1.6, "mean fitness", "of the population"),
            (
                STEPS,
                2.0,
                "best individual's steps",
                "motions, lower panel",
            ),
        ];
        for (i, (color, width, name, unit)) in entries.iter().enumerate() {
            let ly = y + 28.0 + i as f64 * 44.0;
            c.line(
                (x + 12.0, ly - 4.5),
                (x + 40.0, ly - 4.5),
                &Style::stroke(*color, *width + 0.6),
            );
            c.text((x + 50.0, ly), name, &text);
            c.text((x + 50.0, ly + 17.0), unit, &note.class("legend-unit"));
        }
        if let Some(last) = self.history.last() {
            let ly = y + 28.0 + 3.0 * 44.0;
            c.line(
                (x + 10.0, ly - 16.0),
                (x + w - 10.0, ly - 16.0),
                &Style::stroke(Color::hex(0xdadce0), 1.0),
            );
            c.text(
                (x + 12.0, ly + 4.0),
                &format!(
                    "generation {}: best {:.3}",
                    last.generation, last.best_fitness
                ),
                &note,
            );
            c.text(
                (x + 12.0, ly + 23.0),
                &format!("{} reaches, {} steps", last.best_reaches, last.best_steps),
                &note,
            );
            c.text(
                (x + 12.0, ly + 42.0),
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

    /// Every target reached puts the best fitness above 64: the axis holds it, and the steps
    /// get an axis of their own in motions.
    #[test]
    fn the_axes_hold_every_value() {
        let h = [stats(0, 10.0, 10), stats(1, 64.9, 3015)];
        let f = EvolutionFigure::new(&h);
        assert_eq!(f.fitness_max(), 70.0);
        assert_eq!(f.steps_max(), 3500.0);
        let few = EvolutionFigure::new(&h[..1]);
        assert_eq!(few.fitness_max(), 10.0);
        assert_eq!(EvolutionFigure::new(&[]).fitness_max(), 1.0);
        assert_eq!(round_up(0.4), 1.0);
        assert_eq!(round_up(3.0), 3.0);
        assert_eq!(round_up(3.2), 3.5);
    }
}
