//! The trajectory figure of one episode (Figs. 6, 9, 10, 11): the arena, the target, the new
//! positions, the legs coloured by how they ended and numbered, the ending, and the legend.

use gatebot_core::sim::geom::Vec2;
use gatebot_core::sim::robot::Pose;
use gatebot_core::sim::task::{Outcome, Task, Trajectory};

use crate::Figure;
use crate::canvas::{
    Canvas, Color, GRID, INK, MUTED, Point, Style, TextStyle, dedup, shorten, text_width, wrap,
};

use super::frame::Frame;
use super::legs::{Leg, LegSet, contact, legs};

/// The larger side of the arena, in pixels.
pub const ARENA_PX: f64 = 680.0;
const LEFT: f64 = 48.0;
const TOP: f64 = 62.0;
const BOTTOM: f64 = 50.0;
const GAP: f64 = 28.0;
const PANEL: f64 = 300.0;

/// Colour of a leg that reached the target.
pub const REACHED: Color = Color::hex(0x1a73e8);
/// Colour of the leg that ended in a hit.
pub const HIT: Color = Color::hex(0xc5221f);
/// Colour of the leg that got stuck.
pub const STUCK: Color = Color::hex(0xe37400);

const WALL: Color = Color::hex(0x3c4043);
const OBSTACLE: Color = Color::hex(0xa8adb3);
const TARGET: Color = Color::hex(0xd93025);
const START: Color = Color::hex(0x188038);
const LOOP: Color = Color::hex(0xf29900);
const USED: Color = Color::hex(0x8ab4f8);

/// Font sizes: the title, the legend, the axes' numbers, the new positions' numbers.
const TITLE_SIZE: f64 = 18.0;
const LEGEND_SIZE: f64 = 14.0;
const TICK_SIZE: f64 = 13.0;
const RESTART_SIZE: f64 = 10.5;

/// The trajectory figure of one episode.
#[derive(Debug, Clone, Copy)]
pub struct TrajectoryFigure<'a> {
    /// The task the episode ran in (world, model, new positions).
    pub task: &'a Task,
    /// What the episode did.
    pub trajectory: &'a Trajectory,
    /// The controller's name, for the title and the legend.
    pub controller: &'a str,
    /// The legs drawn (default: all).
    pub legs: LegSet,
    /// For a stuck episode, how many of the last steps to highlight (default 120).
    pub loop_steps: usize,
}

/// How a leg ended, as its colour tells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ending {
    Reached,
    Hit,
    Stuck,
    /// The episode is not over (a figure drawn while it runs).
    Running,
}

impl Ending {
    fn color(self) -> Color {
        match self {
            Ending::Reached => REACHED,
            Ending::Hit => HIT,
            Ending::Stuck => STUCK,
            Ending::Running => INK,
        }
    }
}

/// A box in pixels: left, top, right, bottom.
type Rect = (f64, f64, f64, f64);

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// The box of a text of `size` whose baseline starts at `at` (`x0`) or is centred on it.
fn text_box(x0: f64, baseline: f64, text: &str, size: f64) -> Rect {
    (
        x0 - 2.0,
        baseline - size * 0.8,
        x0 + text_width(text, size) + 2.0,
        baseline + size * 0.25,
    )
}

impl<'a> TrajectoryFigure<'a> {
    /// The figure of `trajectory` in `task`, by controller `controller`, every leg drawn.
    pub fn new(task: &'a Task, trajectory: &'a Trajectory, controller: &'a str) -> Self {
        Self {
            task,
            trajectory,
            controller,
            legs: LegSet::ALL,
            loop_steps: 120,
        }
    }

    /// The figure drawing only the legs in `legs`.
    pub fn legs(self, legs: LegSet) -> Self {
        Self { legs, ..self }
    }

    /// How the world maps to pixels.
    pub fn frame(&self) -> Frame {
        let w = self.task.world();
        let scale = ARENA_PX / w.width.max(w.height);
        Frame {
            scale,
            origin: (LEFT, TOP + w.height * scale),
        }
    }

    /// The hit, if the episode ended with one: the touching pose and the contact point.
    pub fn hit(&self) -> Option<(Pose, Vec2)> {
        let last = self.trajectory.steps.last()?;
        last.hit
            .then(|| contact(self.task, &last.from, last.motion))
    }

    /// How leg `leg` of `all` ended: every leg but the last reached.
    fn ending(&self, leg: &Leg, all: &[Leg]) -> Ending {
        let last = all.last().is_none_or(|l| l.number == leg.number);
        match (last, self.trajectory.evaluation.map(|e| e.outcome)) {
            (false, _) | (true, Some(Outcome::Done)) => Ending::Reached,
            (true, Some(Outcome::Hit)) => Ending::Hit,
            (true, Some(Outcome::Stuck)) => Ending::Stuck,
            (true, None) => Ending::Running,
        }
    }

    /// The boxes of the new positions' markers and numbers, which labels keep clear of.
    fn restart_boxes(&self, f: &Frame) -> Vec<Rect> {
        let mut boxes = Vec::new();
        for (k, pose) in self.task.restarts().iter().enumerate() {
            let p = f.to_px(pose.position());
            boxes.push((p.0 - 6.0, p.1 - 6.0, p.0 + 6.0, p.1 + 6.0));
            boxes.push(text_box(
                p.0 + 5.0,
                p.1 - 5.0,
                &(k + 1).to_string(),
                RESTART_SIZE,
            ));
        }
        boxes
    }

    fn arena(&self, c: &mut dyn Canvas, f: &Frame) {
        let w = self.task.world();
        let corners = [
            Vec2::new(0.0, 0.0),
            Vec2::new(w.width, 0.0),
            Vec2::new(w.width, w.height),
            Vec2::new(0.0, w.height),
        ]
        .map(|p| f.to_px(p));
        c.polygon(&corners, &Style::fill(Color::hex(0xfcfcfd)).class("arena"));
        let small = TextStyle::new(TICK_SIZE, MUTED);
        let tick = nice_step(w.width.max(w.height), 6);
        let mut x = 0.0;
        while x <= w.width + 1e-9 {
            let (a, b) = (f.to_px(Vec2::new(x, 0.0)), f.to_px(Vec2::new(x, w.height)));
            c.line(a, b, &Style::stroke(GRID, 1.0).class("grid"));
            c.line(a, (a.0, a.1 + 5.0), &Style::stroke(MUTED, 1.0));
            c.text((a.0, a.1 + 19.0), &fmt_m(x), &small.middle());
            x += tick;
        }
        let mut y = 0.0;
        while y <= w.height + 1e-9 {
            let (a, b) = (f.to_px(Vec2::new(0.0, y)), f.to_px(Vec2::new(w.width, y)));
            c.line(a, b, &Style::stroke(GRID, 1.0).class("grid"));
            c.line(a, (a.0 - 5.0, a.1), &Style::stroke(MUTED, 1.0));
            c.text((a.0 - 8.0, a.1 + 4.5), &fmt_m(y), &small.end());
            y += tick;
        }
        let axis = TextStyle::new(TICK_SIZE, INK).class("axis-label");
        let bottom = f.to_px(Vec2::new(w.width / 2.0, 0.0));
        c.text((bottom.0, bottom.1 + 38.0), "x (m)", &axis.middle());
        let top = f.to_px(Vec2::new(0.0, w.height));
        c.text((top.0 - 8.0, top.1 - 10.0), "y (m)", &axis);
        c.polygon(&corners, &Style::stroke(WALL, 3.0).class("wall"));
        for poly in &w.obstacles {
            let pts: Vec<Point> = poly.iter().map(|p| f.to_px(*p)).collect();
            c.polygon(
                &pts,
                &Style::fill(OBSTACLE).outlined(WALL, 1.5).class("obstacle"),
            );
        }
    }

    fn target(&self, c: &mut dyn Canvas, f: &Frame) {
        let t = f.to_px(self.task.world().target);
        let r = self.task.model().reach_radius * f.scale;
        c.circle(
            t,
            r,
            &Style::fill(TARGET.alpha(0.08))
                .outlined(TARGET.alpha(0.55), 1.2)
                .class("reach"),
        );
        c.circle(
            t,
            5.0,
            &Style::fill(TARGET)
                .outlined(Color::WHITE, 1.5)
                .class("target"),
        );
    }

    /// The labels of the start and the target, on top of the paths, each beside its mark
    /// where it covers no new position's marker or number (below, above, right or left).
    fn labels(&self, c: &mut dyn Canvas, f: &Frame) {
        let world = self.task.world();
        let mut taken = self.restart_boxes(f);
        let arena = {
            let (a, b) = (
                f.to_px(Vec2::new(0.0, world.height)),
                f.to_px(Vec2::new(world.width, 0.0)),
            );
            (a.0, a.1, b.0, b.1)
        };
        let marks = [
            (
                world.target,
                self.task.model().reach_radius * f.scale,
                "target",
                TARGET,
            ),
            (
                world.start.position(),
                self.task.model().robot_radius() * f.scale,
                "start",
                START,
            ),
        ];
        for (at, r, text, color) in marks {
            let p = f.to_px(at);
            let size = 13.0;
            let w = text_width(text, size);
            let candidates = [
                (p.0, p.1 + r + size + 2.0),
                (p.0, p.1 - r - 5.0),
                (p.0 + r + 6.0 + w / 2.0, p.1 + size * 0.35),
                (p.0 - r - 6.0 - w / 2.0, p.1 + size * 0.35),
            ];
            let fits = |q: &Point| {
                let b = text_box(q.0 - w / 2.0, q.1, text, size);
                let inside = b.0 >= arena.0 && b.2 <= arena.2 && b.1 >= arena.1 && b.3 <= arena.3;
                inside && !taken.iter().any(|t| overlaps(&b, t))
            };
            let q = candidates
                .iter()
                .copied()
                .find(fits)
                .unwrap_or(candidates[0]);
            taken.push(text_box(q.0 - w / 2.0, q.1, text, size));
            label(
                c,
                q,
                text,
                &TextStyle::new(size, color).middle().class("label"),
            );
        }
    }

    fn restarts(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        let label = TextStyle::new(RESTART_SIZE, MUTED).class("restart-label");
        for (k, pose) in self.task.restarts().iter().enumerate() {
            let p = f.to_px(pose.position());
            // the leg from new position k + 1 is numbered k + 1 in the episode
            let used = legs.iter().any(|l| l.number as usize == k + 1);
            let tip = f.heading_tip(pose, 10.0);
            c.line(p, tip, &Style::stroke(MUTED, 1.2).class("restart-heading"));
            let style = if used {
                Style::fill(USED).outlined(INK, 1.0)
            } else {
                Style::fill(Color::WHITE).outlined(MUTED, 1.0)
            };
            c.circle(p, 4.0, &style.class("restart"));
            c.text((p.0 + 5.0, p.1 - 5.0), &(k + 1).to_string(), &label);
        }
    }

    fn robot(&self, c: &mut dyn Canvas, f: &Frame, pose: &Pose, style: Style) {
        let r = self.task.model().robot_radius() * f.scale;
        let p = f.to_px(pose.position());
        c.circle(p, r, &style);
        c.line(
            p,
            f.heading_tip(pose, r),
            &Style {
                fill: None,
                ..style
            },
        );
    }

    /// The drawn legs, each in the colour of its ending.
    fn paths(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        for leg in legs.iter().filter(|l| self.legs.contains(l.label())) {
            let color = self.ending(leg, legs).color();
            let pts: Vec<Point> = leg.poses.iter().map(|p| f.to_px(p.position())).collect();
            c.polyline(
                &dedup(&pts),
                &Style::stroke(color.alpha(0.85), 1.7).class("path"),
            );
        }
    }

    /// Each drawn leg's number, in a tag of its colour halfway along it.
    fn leg_labels(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        for leg in legs.iter().filter(|l| self.legs.contains(l.label())) {
            let pts: Vec<Point> = leg.poses.iter().map(|p| f.to_px(p.position())).collect();
            let at = halfway(&pts);
            let color = self.ending(leg, legs).color();
            let text = leg.label().to_string();
            let size = 10.5;
            let w = text_width(&text, size) + 6.0;
            let (x0, x1) = (at.0 - w / 2.0, at.0 + w / 2.0);
            let (y0, y1) = (at.1 - 7.5, at.1 + 6.0);
            c.polygon(
                &[(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
                &Style::fill(Color::WHITE.alpha(0.9))
                    .outlined(color, 1.2)
                    .class("leg-tag"),
            );
            c.text(
                (at.0, at.1 + 3.8),
                &text,
                &TextStyle::new(size, color).middle().class("leg-label"),
            );
        }
    }

    /// How the episode ended, if its last leg is drawn.
    fn end(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        let last = legs.last().expect("at least one leg");
        if !self.legs.contains(last.label()) {
            return;
        }
        let end = *last.poses.last().expect("a leg has a pose");
        match self.ending(last, legs) {
            Ending::Hit => {
                if let Some((touch, at)) = self.hit() {
                    self.robot(c, f, &touch, Style::stroke(HIT, 2.0).class("robot-end"));
                    let p = f.to_px(at);
                    let d = 7.0;
                    for (w, color, class) in [(5.5, Color::WHITE, "hit-halo"), (3.0, TARGET, "hit")]
                    {
                        let s = Style::stroke(color, w).class(class);
                        c.line((p.0 - d, p.1 - d), (p.0 + d, p.1 + d), &s);
                        c.line((p.0 - d, p.1 + d), (p.0 + d, p.1 - d), &s);
                    }
                }
            }
            Ending::Stuck => {
                let n = self.loop_steps.min(last.poses.len());
                let tail: Vec<Point> = last.poses[last.poses.len() - n..]
                    .iter()
                    .map(|p| f.to_px(p.position()))
                    .collect();
                let tail = dedup(&tail);
                let style = Style::stroke(LOOP.alpha(0.6), 6.0).class("loop");
                if tail.len() >= 2 {
                    c.polyline(&tail, &style);
                } else {
                    // turning in place: a ring round the robot
                    let r = self.task.model().robot_radius() * f.scale;
                    c.circle(tail[0], r + 5.0, &style);
                }
                self.robot(c, f, &end, Style::stroke(STUCK, 2.0).class("robot-end"));
            }
            Ending::Reached | Ending::Running => {
                self.robot(c, f, &end, Style::stroke(INK, 2.0).class("robot-end"))
            }
        }
    }

    /// The legend's rows: a name and its value, the value wrapped to lines.
    fn rows(&self, legs: &[Leg], width: f64) -> Vec<(&'static str, Vec<String>)> {
        let w = self.task.world();
        let e = self.trajectory.evaluation;
        let one = |s: String| vec![shorten(&s, width, LEGEND_SIZE)];
        let driven = legs.len();
        // only the legs the episode has: `--legs 1-3,10` of a one-leg episode draws `1 of 1`
        let drawn = if self.legs.is_all() {
            format!("all {driven}")
        } else {
            format!("{} of {driven}", self.legs.up_to(driven as u32))
        };
        vec![
            ("world", wrap(&w.name, width, LEGEND_SIZE, 2)),
            ("controller", wrap(self.controller, width, LEGEND_SIZE, 4)),
            (
                "reaches",
                one(e.map_or("–".into(), |e| format!("{} / 64", e.reaches))),
            ),
            (
                "steps",
                one(e.map_or(self.trajectory.steps.len().to_string(), |e| {
                    e.steps.to_string()
                })),
            ),
            (
                "outcome",
                one(e.map_or("running".into(), |e| e.outcome.as_str().to_string())),
            ),
            (
                "fitness",
                one(e.map_or("–".into(), |e| format!("{:.4}", e.fitness))),
            ),
            ("legs drawn", wrap(&drawn, width, LEGEND_SIZE, 3)),
        ]
    }

    /// The keys of what the picture shows: a drawing function for the symbol and the text.
    fn keys(&self, legs: &[Leg]) -> Vec<(Key, String)> {
        let drawn: Vec<Ending> = legs
            .iter()
            .filter(|l| self.legs.contains(l.label()))
            .map(|l| self.ending(l, legs))
            .collect();
        let mut keys = vec![
            (Key::Start, "start".to_string()),
            (Key::Target, "target and reach radius".to_string()),
            (
                Key::Restart,
                "new positions 1–64 (filled: a leg started there)".to_string(),
            ),
        ];
        if !drawn.is_empty() {
            keys.push((
                Key::Tag,
                "leg number: leg 1 from the start, leg n from new position n − 1".to_string(),
            ));
        }
        if drawn.contains(&Ending::Reached) {
            keys.push((Key::Leg(REACHED), "leg that reached the target".to_string()));
        }
        if drawn.contains(&Ending::Hit) {
            keys.push((Key::Leg(HIT), "leg that hit an obstacle".to_string()));
            keys.push((Key::Cross, "hit: contact point".to_string()));
        }
        if drawn.contains(&Ending::Stuck) {
            keys.push((Key::Leg(STUCK), "leg that got stuck".to_string()));
            keys.push((
                Key::Loop,
                format!("stuck: its last {} steps", self.loop_steps),
            ));
        }
        if drawn.contains(&Ending::Running) {
            keys.push((Key::Leg(INK), "leg under way".to_string()));
        }
        keys
    }

    fn legend(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        let w = self.task.world();
        let x0 = f.origin.0 + w.width * f.scale + GAP;
        let y0 = TOP;
        let width = PANEL - 12.0;
        let value_x = x0 + 104.0;
        let rows = self.rows(legs, x0 + width - 10.0 - value_x);
        let key_size = 13.0;
        let tx = x0 + 50.0;
        let keys: Vec<(Key, Vec<String>)> = self
            .keys(legs)
            .into_iter()
            .map(|(k, t)| (k, wrap(&t, x0 + width - 10.0 - tx, key_size, 3)))
            .collect();
        let line = LEGEND_SIZE * 1.4;
        let key_line = key_size * 1.3;
        let rows_height: f64 = rows.iter().map(|(_, v)| v.len() as f64 * line).sum();
        let keys_top = y0 + 24.0 + rows_height + 12.0;
        let keys_height: f64 = keys
            .iter()
            .map(|(_, t)| (t.len() as f64 - 1.0) * key_line + 26.0)
            .sum();
        let height = keys_top - y0 + keys_height + 10.0;
        let box_pts = [
            (x0, y0),
            (x0 + width, y0),
            (x0 + width, y0 + height),
            (x0, y0 + height),
        ];
        c.polygon(
            &box_pts,
            &Style::fill(Color::hex(0xf8f9fa))
                .outlined(Color::hex(0xdadce0), 1.0)
                .class("legend"),
        );
        let label = TextStyle::new(LEGEND_SIZE, MUTED);
        let value = TextStyle::new(LEGEND_SIZE, INK).class("legend-value");
        let mut y = y0 + 24.0;
        for (k, lines) in &rows {
            c.text((x0 + 12.0, y), k, &label);
            for l in lines {
                c.text((value_x, y), l, &value);
                y += line;
            }
        }
        c.line(
            (x0 + 10.0, keys_top - 8.0),
            (x0 + width - 10.0, keys_top - 8.0),
            &Style::stroke(Color::hex(0xdadce0), 1.0),
        );
        let r = (self.task.model().robot_radius() * f.scale).min(9.0);
        let sym = x0 + 24.0;
        let text = TextStyle::new(key_size, INK).class("legend-key");
        let mut y = keys_top + 10.0;
        for (key, lines) in &keys {
            key.draw(c, (sym, y), r);
            for (i, l) in lines.iter().enumerate() {
                c.text((tx, y + 4.5 + i as f64 * key_line), l, &text);
            }
            y += (lines.len() as f64 - 1.0) * key_line + 26.0;
        }
    }
}

/// A symbol of the legend.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Key {
    Start,
    Target,
    Restart,
    Tag,
    Leg(Color),
    Cross,
    Loop,
}

impl Key {
    /// Draws the symbol centred on `at`; `r` is the robot's radius in the legend.
    fn draw(self, c: &mut dyn Canvas, at: Point, r: f64) {
        let (x, y) = at;
        match self {
            Key::Start => c.circle(at, r, &Style::stroke(START, 2.0)),
            Key::Target => {
                c.circle(
                    at,
                    9.0,
                    &Style::fill(TARGET.alpha(0.08)).outlined(TARGET.alpha(0.55), 1.2),
                );
                c.circle(at, 4.0, &Style::fill(TARGET));
            }
            Key::Restart => {
                c.circle((x - 6.0, y), 4.0, &Style::fill(USED).outlined(INK, 1.0));
                c.circle(
                    (x + 6.0, y),
                    4.0,
                    &Style::fill(Color::WHITE).outlined(MUTED, 1.0),
                );
            }
            Key::Tag => {
                let (x0, x1, y0, y1) = (x - 8.0, x + 8.0, y - 7.5, y + 6.0);
                c.polygon(
                    &[(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
                    &Style::fill(Color::WHITE).outlined(REACHED, 1.2),
                );
                c.text((x, y + 3.8), "n", &TextStyle::new(10.5, REACHED).middle());
            }
            Key::Leg(color) => c.line((x - 12.0, y), (x + 12.0, y), &Style::stroke(color, 2.2)),
            Key::Cross => {
                let d = 6.0;
                let s = Style::stroke(TARGET, 3.0);
                c.line((x - d, y - d), (x + d, y + d), &s);
                c.line((x - d, y + d), (x + d, y - d), &s);
            }
            Key::Loop => c.line(
                (x - 12.0, y),
                (x + 12.0, y),
                &Style::stroke(LOOP.alpha(0.6), 6.0),
            ),
        }
    }
}

/// The point halfway along the path through `points`.
fn halfway(points: &[Point]) -> Point {
    let len = |a: Point, b: Point| ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let total: f64 = points.windows(2).map(|w| len(w[0], w[1])).sum();
    let mut left = total / 2.0;
    for w in points.windows(2) {
        let d = len(w[0], w[1]);
        if d >= left && d > 0.0 {
            let t = left / d;
            return (
                w[0].0 + (w[1].0 - w[0].0) * t,
                w[0].1 + (w[1].1 - w[0].1) * t,
            );
        }
        left -= d;
    }
    points.last().copied().unwrap_or((0.0, 0.0))
}

impl Figure for TrajectoryFigure<'_> {
    fn size(&self) -> (f64, f64) {
        let w = self.task.world();
        let scale = self.frame().scale;
        (
            LEFT + w.width * scale + GAP + PANEL,
            TOP + w.height * scale + BOTTOM,
        )
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let f = self.frame();
        let legs = legs(self.trajectory);
        let world = self.task.world();
        let title = format!("Trajectory in {} — {}", world.name, self.controller);
        let title = shorten(&title, self.size().0 - LEFT - 12.0, TITLE_SIZE);
        c.text(
            (LEFT, 32.0),
            &title,
            &TextStyle::new(TITLE_SIZE, INK).class("title"),
        );
        self.arena(c, &f);
        self.target(c, &f);
        self.restarts(c, &f, &legs);
        self.robot(
            c,
            &f,
            &world.start,
            Style::stroke(START, 2.0).class("start"),
        );
        self.paths(c, &f, &legs);
        self.end(c, &f, &legs);
        self.leg_labels(c, &f, &legs);
        self.labels(c, &f);
        self.legend(c, &f, &legs);
    }
}

/// Centred text on a translucent white box, legible over the paths.
fn label(c: &mut dyn Canvas, at: Point, text: &str, style: &TextStyle) {
    let w = text_width(text, style.size) + 6.0;
    let (x0, x1) = (at.0 - w / 2.0, at.0 + w / 2.0);
    let (y0, y1) = (at.1 - style.size * 0.95, at.1 + style.size * 0.3);
    c.polygon(
        &[(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
        &Style::fill(Color::WHITE.alpha(0.8)).class("label-box"),
    );
    c.text(at, text, style);
}

/// A step of 1, 2 or 5 × 10^k giving at most `n` intervals over `span`.
pub(crate) fn nice_step(span: f64, n: usize) -> f64 {
    let raw = (span / n as f64).max(1e-9);
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw - 1e-12)
        .unwrap_or(10.0 * mag)
}

fn fmt_m(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(5.0, 6), 1.0);
        assert_eq!(nice_step(12.0, 6), 2.0);
        assert_eq!(nice_step(300.0, 8), 50.0);
    }
}
