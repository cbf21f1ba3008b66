//! The robot's trajectory in a world: paper Figs. 6 (convex obstacles), 9 (concave), 10 (the
//! more complex unseen world) and 11 (the hand-coded controller).
//!
//! The picture shows the arena and its walls, one polygon per obstacle (`class="obstacle"`),
//! the target with its reach radius, the start, the 64 new positions numbered in the order the
//! robot is moved to them (`class="restart"`, filled when the episode drove from them), the
//! path coloured by leg, the robot's outline (disc and heading tick) about every half metre,
//! and how the episode ended: for a hit, the robot where its disc first touches and a red
//! cross at the contact point (`class="hit"`); for a stuck robot, the last steps of the last
//! leg drawn thick (`class="loop"`) so the loop shows. A legend box beside the arena names the
//! world, the controller, reaches, steps, outcome and fitness.
//!
//! The world maps to pixels by a [`Frame`]: metres scaled to fit [`ARENA_PX`], y up in the
//! world and down on the canvas.

use gatebot_core::sim::geom::Vec2;
use gatebot_core::sim::robot::{Motion, Pose};
use gatebot_core::sim::task::{Outcome, Task, Trajectory};

use crate::Figure;
use crate::canvas::{Canvas, Color, Point, Style, TextStyle, dedup, text_width};

/// The larger side of the arena, in pixels.
pub const ARENA_PX: f64 = 680.0;
const LEFT: f64 = 44.0;
const TOP: f64 = 52.0;
const BOTTOM: f64 = 40.0;
const GAP: f64 = 28.0;
const PANEL: f64 = 290.0;

/// Colours of the legs, in turn (leg k has `LEG_COLORS[k % 10]`); no red (the hit) or grey
/// (the obstacles) among them.
pub const LEG_COLORS: [Color; 10] = [
    Color::hex(0x1f77b4),
    Color::hex(0xff7f0e),
    Color::hex(0x2ca02c),
    Color::hex(0x9467bd),
    Color::hex(0x8c564b),
    Color::hex(0xe377c2),
    Color::hex(0x17becf),
    Color::hex(0xbcbd22),
    Color::hex(0x393b79),
    Color::hex(0x637939),
];

const INK: Color = Color::hex(0x202124);
const MUTED: Color = Color::hex(0x5f6368);
const WALL: Color = Color::hex(0x3c4043);
const OBSTACLE: Color = Color::hex(0xa8adb3);
const TARGET: Color = Color::hex(0xd93025);
const START: Color = Color::hex(0x188038);
const LOOP: Color = Color::hex(0xf29900);
const GRID: Color = Color::hex(0xe8eaed);

/// How world metres map to canvas pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Pixels per metre.
    pub scale: f64,
    /// The pixel of the world's origin (the arena's lower-left corner).
    pub origin: Point,
}

impl Frame {
    /// The pixel of world point `p`.
    pub fn to_px(&self, p: Vec2) -> Point {
        (
            self.origin.0 + p.x * self.scale,
            self.origin.1 - p.y * self.scale,
        )
    }

    /// The world point of pixel `p`.
    pub fn to_world(&self, p: Point) -> Vec2 {
        Vec2::new(
            (p.0 - self.origin.0) / self.scale,
            (self.origin.1 - p.1) / self.scale,
        )
    }

    /// The end of a heading tick of `len` pixels from the pixel of `pose`.
    pub fn heading_tip(&self, pose: &Pose, len: f64) -> Point {
        let c = self.to_px(pose.position());
        (
            c.0 + pose.heading.cos() * len,
            c.1 - pose.heading.sin() * len,
        )
    }
}

/// The trajectory figure of one episode.
#[derive(Debug, Clone, Copy)]
pub struct TrajectoryFigure<'a> {
    /// The task the episode ran in (world, model, new positions).
    pub task: &'a Task,
    /// What the episode did.
    pub trajectory: &'a Trajectory,
    /// The controller's name, for the legend.
    pub controller: &'a str,
    /// Metres of travel between two drawn robot outlines (default: [`outline_spacing`]).
    pub outline_spacing: f64,
    /// For a stuck episode, how many of the last steps to highlight (default 120).
    pub loop_steps: usize,
}

/// One leg of the episode: its number and the poses it passed through, starting pose first.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// 0 from the start, k after the k-th reach.
    pub number: u32,
    /// The poses, the first one where the leg started.
    pub poses: Vec<Pose>,
}

/// The legs of a recorded episode, in order. Hit steps (which leave the robot in place) add
/// no pose.
pub fn legs(trajectory: &Trajectory) -> Vec<Leg> {
    let mut legs: Vec<Leg> = Vec::new();
    for step in &trajectory.steps {
        if legs.last().is_none_or(|l| l.number != step.leg) {
            legs.push(Leg {
                number: step.leg,
                poses: vec![step.from],
            });
        }
        if !step.hit {
            legs.last_mut().expect("a leg").poses.push(step.to);
        }
    }
    if legs.is_empty() {
        legs.push(Leg {
            number: 0,
            poses: vec![trajectory.start],
        });
    }
    legs
}

/// The default spacing of robot outlines: two robot diameters, or more for a long episode so
/// that it has at most about [`MAX_OUTLINES`] of them, rounded up to a quarter metre.
pub fn outline_spacing(task: &Task, trajectory: &Trajectory) -> f64 {
    let length: f64 = legs(trajectory)
        .iter()
        .map(|l| {
            l.poses
                .windows(2)
                .map(|w| w[0].position().dist(w[1].position()))
                .sum::<f64>()
        })
        .sum();
    let min = 2.0 * task.model().robot_diameter;
    let spacing = (length / MAX_OUTLINES).max(min);
    if spacing > min {
        (spacing * 4.0).ceil() / 4.0
    } else {
        min
    }
}

/// About how many robot outlines a long episode gets at most.
pub const MAX_OUTLINES: f64 = 150.0;

/// Where a hit happened: the pose at which the robot's disc first touches an edge while
/// performing `motion` from `from` (a fraction of a step along the exact arc), and the
/// contact point on that edge.
pub fn contact(task: &Task, from: &Pose, motion: Motion) -> (Pose, Vec2) {
    let model = task.model();
    let radius = model.robot_radius();
    let edges = task.scene().edges();
    let nearest = |p: Vec2| {
        edges
            .iter()
            .map(|e| (e.dist_to_point(p), e.closest_point(p)))
            .fold((f64::INFINITY, p), |a, b| if b.0 < a.0 { b } else { a })
    };
    let touches = |t: f64| nearest(task.scene().pose_after(from, motion, t).position()).0 <= radius;
    // the first of 64 samples that touches, then bisection to a micrometre
    let mut hi = 1.0;
    if let Some(k) = (1..=64).find(|&k| touches(k as f64 / 64.0)) {
        let mut lo = (k - 1) as f64 / 64.0;
        hi = k as f64 / 64.0;
        for _ in 0..40 {
            let mid = (lo + hi) / 2.0;
            if touches(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let pose = task.scene().pose_after(from, motion, hi);
    (pose, nearest(pose.position()).1)
}

impl<'a> TrajectoryFigure<'a> {
    /// The figure of `trajectory` in `task`, by controller `controller`, with default options.
    pub fn new(task: &'a Task, trajectory: &'a Trajectory, controller: &'a str) -> Self {
        Self {
            task,
            trajectory,
            controller,
            outline_spacing: outline_spacing(task, trajectory),
            loop_steps: 120,
        }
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
        let small = TextStyle::new(11.0, MUTED);
        let tick = nice_step(w.width.max(w.height), 6);
        let mut x = 0.0;
        while x <= w.width + 1e-9 {
            let (a, b) = (f.to_px(Vec2::new(x, 0.0)), f.to_px(Vec2::new(x, w.height)));
            c.line(a, b, &Style::stroke(GRID, 1.0).class("grid"));
            c.line(a, (a.0, a.1 + 5.0), &Style::stroke(MUTED, 1.0));
            c.text((a.0, a.1 + 18.0), &fmt_m(x), &small.middle());
            x += tick;
        }
        let mut y = 0.0;
        while y <= w.height + 1e-9 {
            let (a, b) = (f.to_px(Vec2::new(0.0, y)), f.to_px(Vec2::new(w.width, y)));
            c.line(a, b, &Style::stroke(GRID, 1.0).class("grid"));
            c.line(a, (a.0 - 5.0, a.1), &Style::stroke(MUTED, 1.0));
            c.text((a.0 - 8.0, a.1 + 4.0), &fmt_m(y), &small.end());
            y += tick;
        }
        let below = f.to_px(Vec2::new(w.width, 0.0));
        c.text((below.0 + 4.0, below.1 + 32.0), "metres", &small.end());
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

    /// The labels of the start and the target, on top of the paths.
    fn labels(&self, c: &mut dyn Canvas, f: &Frame) {
        let world = self.task.world();
        let t = f.to_px(world.target);
        let r = self.task.model().reach_radius * f.scale;
        label(
            c,
            (t.0, t.1 + r + 14.0),
            "target",
            &TextStyle::new(12.0, TARGET).middle().class("label"),
        );
        let s = f.to_px(world.start.position());
        let r = self.task.model().robot_radius() * f.scale;
        label(
            c,
            (s.0, s.1 + r + 14.0),
            "start",
            &TextStyle::new(12.0, START).middle().class("label"),
        );
    }

    fn restarts(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        let label = TextStyle::new(9.5, MUTED).class("restart-label");
        for (k, pose) in self.task.restarts().iter().enumerate() {
            let p = f.to_px(pose.position());
            let used = legs.iter().any(|l| l.number as usize == k + 1);
            let tip = f.heading_tip(pose, 10.0);
            c.line(p, tip, &Style::stroke(MUTED, 1.2).class("restart-heading"));
            let style = if used {
                Style::fill(LEG_COLORS[(k + 1) % 10]).outlined(INK, 1.0)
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

    fn paths(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        for leg in legs {
            let color = LEG_COLORS[leg.number as usize % 10];
            let pts: Vec<Point> = leg.poses.iter().map(|p| f.to_px(p.position())).collect();
            c.polyline(&dedup(&pts), &Style::stroke(color, 1.6).class("path"));
        }
        // outlines about every `outline_spacing` metres, on top of all paths
        for leg in legs {
            let color = LEG_COLORS[leg.number as usize % 10];
            let style = Style::stroke(color.alpha(0.55), 1.0).class("robot");
            let mut last: Option<Vec2> = None;
            for pose in &leg.poses {
                if last.is_none_or(|q| q.dist(pose.position()) >= self.outline_spacing) {
                    self.robot(c, f, pose, style);
                    last = Some(pose.position());
                }
            }
        }
    }

    fn ending(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        let outcome = self.trajectory.evaluation.map(|e| e.outcome);
        let last = legs.last().expect("at least one leg");
        let end = *last.poses.last().expect("a leg has a pose");
        match outcome {
            Some(Outcome::Hit) => {
                if let Some((touch, at)) = self.hit() {
                    self.robot(c, f, &touch, Style::stroke(TARGET, 2.0).class("robot-end"));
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
            Some(Outcome::Stuck) => {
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
                self.robot(c, f, &end, Style::stroke(LOOP, 2.0).class("robot-end"));
            }
            _ => self.robot(c, f, &end, Style::stroke(INK, 2.0).class("robot-end")),
        }
    }

    fn legend(&self, c: &mut dyn Canvas, f: &Frame, legs: &[Leg]) {
        let w = self.task.world();
        let x0 = f.origin.0 + w.width * f.scale + GAP;
        let y0 = TOP;
        let width = PANEL - 16.0;
        let e = self.trajectory.evaluation;
        let outcome = e.map_or("running", |e| e.outcome.as_str());
        let rows: Vec<(&str, String)> = vec![
            ("world", w.name.clone()),
            ("controller", self.controller.to_string()),
            (
                "reaches",
                e.map_or("–".into(), |e| format!("{} / 64", e.reaches)),
            ),
            (
                "steps",
                e.map_or(self.trajectory.steps.len().to_string(), |e| {
                    e.steps.to_string()
                }),
            ),
            ("outcome", outcome.to_string()),
            (
                "fitness",
                e.map_or("–".into(), |e| format!("{:.4}", e.fitness)),
            ),
        ];
        let line = 19.0;
        let keys_top = y0 + 22.0 + rows.len() as f64 * line + 14.0;
        let keys = 7.0;
        let height = keys_top - y0 + keys * 24.0 + 8.0;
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
        let label = TextStyle::new(13.0, MUTED);
        let value = TextStyle::new(13.0, INK);
        for (i, (k, v)) in rows.iter().enumerate() {
            let y = y0 + 22.0 + i as f64 * line;
            c.text((x0 + 12.0, y), k, &label);
            let shown = shorten(v, width - 110.0, 13.0);
            c.text((x0 + 100.0, y), &shown, &value.class("legend-value"));
        }
        c.line(
            (x0 + 10.0, keys_top - 10.0),
            (x0 + width - 10.0, keys_top - 10.0),
            &Style::stroke(Color::hex(0xdadce0), 1.0),
        );
        let r = self.task.model().robot_radius() * f.scale;
        let sym = x0 + 24.0;
        let tx = x0 + 48.0;
        let small = TextStyle::new(12.0, INK);
        let mut y = keys_top + 8.0;
        // start
        c.circle((sym, y), r.min(9.0), &Style::stroke(START, 2.0));
        c.text((tx, y + 4.0), "start", &small);
        y += 24.0;
        c.circle(
            (sym, y),
            9.0,
            &Style::fill(TARGET.alpha(0.08)).outlined(TARGET.alpha(0.55), 1.2),
        );
        c.circle((sym, y), 4.0, &Style::fill(TARGET));
        c.text((tx, y + 4.0), "target and reach radius", &small);
        y += 24.0;
        c.circle(
            (sym - 5.0, y),
            4.0,
            &Style::fill(LEG_COLORS[1]).outlined(INK, 1.0),
        );
        c.circle(
            (sym + 7.0, y),
            4.0,
            &Style::fill(Color::WHITE).outlined(MUTED, 1.0),
        );
        c.text((tx, y + 4.0), "new positions 1–64 (filled: used)", &small);
        y += 24.0;
        let shown = legs.len().clamp(1, 10);
        for (i, color) in LEG_COLORS.iter().enumerate().take(shown) {
            let x = sym - 12.0 + i as f64 * 2.6;
            c.line((x, y - 6.0), (x, y + 6.0), &Style::stroke(*color, 2.6));
        }
        c.text((tx, y + 4.0), "path, a colour per leg", &small);
        y += 24.0;
        c.circle(
            (sym, y),
            r.min(9.0),
            &Style::stroke(LEG_COLORS[0].alpha(0.55), 1.0),
        );
        c.text(
            (tx, y + 4.0),
            &format!("robot every {} m", fmt_m(self.outline_spacing)),
            &small,
        );
        y += 24.0;
        let d = 6.0;
        c.line(
            (sym - d, y - d),
            (sym + d, y + d),
            &Style::stroke(TARGET, 3.0),
        );
        c.line(
            (sym - d, y + d),
            (sym + d, y - d),
            &Style::stroke(TARGET, 3.0),
        );
        c.text((tx, y + 4.0), "hit: contact point", &small);
        y += 24.0;
        c.line(
            (sym - 12.0, y),
            (sym + 12.0, y),
            &Style::stroke(LOOP.alpha(0.6), 6.0),
        );
        c.text(
            (tx, y + 4.0),
            &format!("stuck: last {} steps", self.loop_steps),
            &small,
        );
    }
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
        c.text(
            (LEFT, 30.0),
            &title,
            &TextStyle::new(17.0, INK).class("title"),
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
        self.ending(c, &f, &legs);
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

/// `s`, cut with an ellipsis to fit `width` pixels at `size`.
pub(crate) fn shorten(s: &str, width: f64, size: f64) -> String {
    if text_width(s, size) <= width {
        return s.to_string();
    }
    let mut out: String = s.chars().collect();
    while !out.is_empty() && text_width(&out, size) + text_width("…", size) > width {
        out.pop();
    }
    out.push('…');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trips() {
        let f = Frame {
            scale: 100.0,
            origin: (10.0, 510.0),
        };
        let p = f.to_px(Vec2::new(1.0, 2.0));
        assert_eq!(p, (110.0, 310.0));
        let q = f.to_world(p);
        assert!((q.x - 1.0).abs() < 1e-12 && (q.y - 2.0).abs() < 1e-12);
    }

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(5.0, 6), 1.0);
        assert_eq!(nice_step(12.0, 6), 2.0);
        assert_eq!(nice_step(300.0, 8), 50.0);
    }

    #[test]
    fn shorten_fits() {
        assert_eq!(shorten("abc", 100.0, 10.0), "abc");
        let s = shorten(&"x".repeat(100), 60.0, 10.0);
        assert!(s.ends_with('…') && text_width(&s, 10.0) <= 60.0);
    }
}
