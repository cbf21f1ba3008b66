//! What `gatebot online` reports: the run's numbers as text and JSON (`online.json`, SPEC §5's
//! fields), the learned map beside the true world ([`LearnedMapFigure`]) and the real legs over
//! time with the fault and the downloads marked ([`TrialsFigure`]).

use gatebot_core::ehw::pla::{ControllerFile, Pla};
use gatebot_core::learn::online::{Mode, OnlineRun, Record};
use gatebot_core::sim::fault::sensor_list;
use gatebot_core::sim::geom::Vec2;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use serde_json::{Value, json};

use crate::canvas::{Canvas, Color, GRID, Point, Style, TextStyle};
use crate::trajectory::{Frame, HIT, REACHED, STUCK, nice_step};
use crate::{Figure, text::plural};

/// How the run was set up, as the report names it.
#[derive(Debug, Clone, Copy)]
pub struct OnlineSetup<'a> {
    /// The world's name or file.
    pub world: &'a str,
    /// The seed.
    pub seed: u64,
    /// Reality's noise level.
    pub noise: u8,
    /// The controller it started with, as given.
    pub start: &'a str,
    /// Reality's control period, s: a real motion's robot time.
    pub control_period: f64,
}

/// The controller file of `pla`, a controller the on-line robot downloaded.
pub fn controller_file(pla: &Pla, setup: &OnlineSetup, run: &OnlineRun) -> ControllerFile {
    let extra = json!({
        "world": setup.world,
        "seed": setup.seed,
        "learned": run.mode.as_str(),
        "gatebot_version": gatebot_core::VERSION,
    });
    let Value::Object(extra) = extra else {
        unreachable!("json! of an object")
    };
    ControllerFile::new(pla, extra)
}

/// The run as one JSON object: SPEC §5's fields (`real_motions`, `real_hits`,
/// `model_evaluations`, `model_robot_steps`, `legs_to_first_success`,
/// `real_motions_to_recover`), the rest of what it did, and the final controller.
pub fn online_json(setup: &OnlineSetup, run: &OnlineRun) -> Value {
    let legs: u64 = run.trials.iter().map(|t| u64::from(t.legs)).sum();
    let per_motion = |steps: u64| {
        if run.real_motions == 0 {
            0.0
        } else {
            steps as f64 / run.real_motions as f64
        }
    };
    let seconds = |motions: Option<u64>| motions.map(|m| m as f64 * setup.control_period);
    json!({
        "world": setup.world,
        "seed": setup.seed,
        "noise": setup.noise,
        "mode": run.mode.as_str(),
        "start": setup.start,
        "fault": run.fault.map(|f| f.spec()),
        "succeeded": run.succeeded(),
        "real_motions": run.real_motions,
        "real_legs": legs,
        "real_hits": run.real_hits,
        "model_evaluations": run.model_evaluations,
        "model_robot_steps": run.model_robot_steps,
        "model_steps_per_real_motion": per_motion(run.model_robot_steps),
        "legs_to_first_success": run.legs_to_first_success,
        "real_motions_to_first_success": run.real_motions_to_first_success,
        "fault_onset": run.fault_onset.map(|(leg, motion)| json!({"leg": leg, "motion": motion})),
        "real_motions_to_recover": run.real_motions_to_recover,
        "real_seconds_to_recover": seconds(run.real_motions_to_recover),
        "real_motions_to_adapt": run.real_motions_to_adapt,
        "real_seconds_to_adapt": seconds(run.real_motions_to_adapt),
        "legs_lost_after_onset": run.legs_lost_after_onset(),
        "odometry_drift_m": run.odometry_drift(),
        "diagnosed": run.diagnosed.map(|(mask, motion)| json!({
            "sensors": sensor_list(mask),
            "motion": motion,
        })),
        "weak_motor": weak_motor_json(run.weak_motor),
        "ignores_failed": run.ignores_failed(),
        "map_precision": run.agreement.map(|a| a.precision),
        "map_recall": run.agreement.map(|a| a.recall),
        "downloads": run.downloads.len(),
        "controller": controller_file(run.controller(), setup, run),
    })
}

/// A weak motor found, as the JSON reports it: the real motion it was found at and the
/// wheels' gains at the end; null if none was.
pub fn weak_motor_json(weak_motor: Option<(u64, [f64; 2])>) -> Value {
    json!(weak_motor.map(|(motion, gains)| json!({"motion": motion, "gains": gains})))
}

/// The run in a few lines for a terminal.
pub fn online_lines(setup: &OnlineSetup, run: &OnlineRun) -> String {
    let legs: u64 = run.trials.iter().map(|t| u64::from(t.legs)).sum();
    let mut text = format!(
        "{} on-line in {} (seed {}, noise {}): {}, {}, {}\n",
        run.mode.as_str(),
        setup.world,
        setup.seed,
        setup.noise,
        plural(run.real_motions, "real motion"),
        plural(legs, "real leg"),
        plural(run.real_hits, "hit"),
    );
    match (run.legs_to_first_success, run.real_motions_to_first_success) {
        (Some(l), Some(m)) => {
            text += &format!("  64 legs in a row first after {l} legs, {m} real motions\n")
        }
        _ => text += "  never 64 legs in a row\n",
    }
    if let Some(f) = run.fault {
        text += &format!("  fault {}", f.spec());
        match run.real_motions_to_recover {
            Some(m) => text += &format!(": recovered in {m} real motions\n"),
            None => text += ": not recovered\n",
        }
    }
    if let Some((mask, motion)) = run.diagnosed {
        text += &format!(
            "  found failed: {} (at real motion {motion}), disconnected\n",
            sensor_list(mask)
        );
    }
    if let Some((motion, [left, right])) = run.weak_motor {
        text += &format!(
            "  found a weak motor (at real motion {motion}): its model's wheels end at \
             {left:.2} and {right:.2}\n"
        );
    }
    if run.mode == Mode::ModelBased {
        text += &format!(
            "  in the model: {} evaluations, {} robot steps ({:.0} per real motion), {}\n",
            run.model_evaluations,
            run.model_robot_steps,
            run.model_robot_steps as f64 / run.real_motions.max(1) as f64,
            plural(run.downloads.len() as u64 - 1, "download"),
        );
    }
    text
}

/// The line after [`online_lines`]: how long the run took, and, model-based, the time spent
/// evolving in the model per real motion (model-free has no model, so only the time).
pub fn online_time_line(mode: Mode, seconds: f64, model_seconds_per_real_motion: f64) -> String {
    match mode {
        Mode::ModelBased => format!(
            "  took {seconds:.1} s, {:.2} ms in the model per real motion\n",
            1e3 * model_seconds_per_real_motion
        ),
        Mode::ModelFree => format!("  took {seconds:.1} s\n"),
    }
}

/// Font sizes: the title, the legend and the axes' numbers.
const TITLE_SIZE: f64 = 16.0;
const SMALL_SIZE: f64 = 12.0;
const INK: Color = Color::hex(0x202124);
const MUTED: Color = Color::hex(0x5f6368);
const WALL: Color = Color::hex(0x3c4043);
const OBSTACLE: Color = Color::hex(0xdadce0);
const LEARNED: Color = Color::hex(0x5f6368);
const TARGET: Color = Color::hex(0xd93025);
const TRUE_PATH: Color = Color::hex(0x1a73e8);
const BELIEVED_PATH: Color = Color::hex(0xe37400);
const FAULT: Color = Color::hex(0xa142f4);

/// Pixels of a panel's longer side, and the margins.
const PANEL_PX: f64 = 460.0;
const MARGIN: f64 = 30.0;
const TOP: f64 = 50.0;

/// The learned map beside the true world: on the left the world as it is with the robot's
/// real path, on the right what the robot learned — the occupied cells, the target where it
/// believes it is, its path as its odometry gave it — over the true obstacles' outlines.
#[derive(Debug, Clone, Copy)]
pub struct LearnedMapFigure<'a> {
    /// The task in the true world.
    pub task: &'a Task,
    /// The run, model-based (with its map and the paths of its last legs).
    pub run: &'a Record,
}

impl LearnedMapFigure<'_> {
    fn frame(&self, panel: usize) -> Frame {
        let w = self.task.world();
        let scale = PANEL_PX / w.width.max(w.height);
        let left = MARGIN + panel as f64 * (PANEL_PX + 2.0 * MARGIN);
        Frame {
            scale,
            origin: (left, TOP + w.height * scale),
        }
    }

    fn arena(c: &mut dyn Canvas, f: &Frame, w: &World, filled: bool) {
        let corners = [
            (0.0, 0.0),
            (w.width, 0.0),
            (w.width, w.height),
            (0.0, w.height),
        ]
        .map(|(x, y)| f.to_px(Vec2::new(x, y)));
        c.polygon(&corners, &Style::fill(Color::hex(0xfcfcfd)).class("arena"));
        for poly in &w.obstacles {
            let pts: Vec<Point> = poly.iter().map(|p| f.to_px(*p)).collect();
            let style = if filled {
                Style::fill(OBSTACLE).outlined(WALL, 1.5)
            } else {
                Style::stroke(WALL, 1.2)
            };
            c.polygon(&pts, &style.class("obstacle"));
        }
        c.polygon(&corners, &Style::stroke(WALL, 3.0).class("wall"));
    }

    /// The legs the record keeps the paths of.
    fn legs_drawn(&self) -> u64 {
        let path = self.run.map.as_ref().map_or(&[][..], |m| &m.path[..]);
        match (path.first(), path.last()) {
            (Some(a), Some(b)) => b.0 - a.0 + 1,
            _ => 0,
        }
    }

    /// The paths of the last legs, true or believed, a polyline a leg.
    fn paths(&self, c: &mut dyn Canvas, f: &Frame, believed: bool) {
        let color = if believed { BELIEVED_PATH } else { TRUE_PATH };
        let mut leg = Vec::new();
        let mut current = None;
        let path = self.run.map.as_ref().map_or(&[][..], |m| &m.path[..]);
        for &(n, real, thought) in path {
            if current != Some(n) && !leg.is_empty() {
                c.polyline(&leg, &Style::stroke(color.alpha(0.6), 1.2).class("path"));
                leg.clear();
            }
            current = Some(n);
            let [x, y] = if believed { thought } else { real };
            leg.push(f.to_px(Vec2::new(x, y)));
        }
        if !leg.is_empty() {
            c.polyline(&leg, &Style::stroke(color.alpha(0.6), 1.2).class("path"));
        }
    }

    fn target(c: &mut dyn Canvas, f: &Frame, at: Vec2, reach: f64) {
        let t = f.to_px(at);
        c.circle(
            t,
            reach * f.scale,
            &Style::fill(TARGET.alpha(0.08)).outlined(TARGET.alpha(0.55), 1.2),
        );
        c.circle(t, 5.0, &Style::fill(TARGET).class("target"));
    }
}

impl Figure for LearnedMapFigure<'_> {
    fn size(&self) -> (f64, f64) {
        let w = self.task.world();
        let scale = PANEL_PX / w.width.max(w.height);
        (
            2.0 * (PANEL_PX + 2.0 * MARGIN),
            TOP + w.height * scale + 50.0,
        )
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let world = self.task.world();
        let reach = self.task.model().reach_radius;
        let title = TextStyle::new(TITLE_SIZE, INK).class("title");
        let small = TextStyle::new(SMALL_SIZE, MUTED);
        let (truth, learned) = (self.frame(0), self.frame(1));
        Self::arena(c, &truth, world, true);
        self.paths(c, &truth, false);
        Self::target(c, &truth, world.target, reach);
        c.text(
            (truth.origin.0, TOP - 18.0),
            &format!("{}: the true world, the real path", world.name),
            &title,
        );
        Self::arena(c, &learned, world, false);
        if let Some(map) = &self.run.map {
            let half = map.cell / 2.0;
            for &[x, y] in &map.occupied {
                let corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
                    .map(|(dx, dy)| learned.to_px(Vec2::new(x + dx, y + dy)));
                c.polygon(&corners, &Style::fill(LEARNED.alpha(0.75)).class("learned"));
            }
            let [x, y] = map.target;
            Self::target(c, &learned, Vec2::new(x, y), reach);
        }
        self.paths(c, &learned, true);
        c.text(
            (learned.origin.0, TOP - 18.0),
            "learned: occupied cells, target, path by odometry",
            &title,
        );
        let bottom = truth.origin.1 + 30.0;
        c.text(
            (truth.origin.0, bottom),
            &format!(
                "the last {} of {} real legs; true obstacles outlined on the right",
                plural(self.legs_drawn(), "leg"),
                self.run.trials.len()
            ),
            &small,
        );
    }
}

/// The real trials over time: the motions of each (a dot, coloured by how it ended), the
/// fault's onset and the downloads marked.
#[derive(Debug, Clone, Copy)]
pub struct TrialsFigure<'a> {
    /// The run.
    pub run: &'a Record,
}

const CHART_W: f64 = 820.0;
const CHART_H: f64 = 300.0;
const CHART_LEFT: f64 = 70.0;

impl Figure for TrialsFigure<'_> {
    fn size(&self) -> (f64, f64) {
        (CHART_LEFT + CHART_W + 30.0, TOP + CHART_H + 82.0)
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let run = self.run;
        let n = run.trials.len().max(1) as f64;
        let most = run
            .trials
            .iter()
            .map(|t| t.motions)
            .max()
            .unwrap_or(1)
            .max(1) as f64;
        let x = |i: f64| CHART_LEFT + CHART_W * i / n;
        let y = |m: f64| TOP + CHART_H * (1.0 - m / most);
        let axis = Style::stroke(MUTED, 1.0);
        c.line(
            (CHART_LEFT, TOP + CHART_H),
            (CHART_LEFT + CHART_W, TOP + CHART_H),
            &axis,
        );
        c.line((CHART_LEFT, TOP), (CHART_LEFT, TOP + CHART_H), &axis);
        let small = TextStyle::new(SMALL_SIZE, MUTED);
        c.text(
            (CHART_LEFT - 6.0, TOP + 4.0),
            &format!("{most:.0}"),
            &small.end(),
        );
        c.text((CHART_LEFT - 6.0, TOP + CHART_H + 4.0), "0", &small.end());
        // the trials counted along the axis, at round numbers, as the other figures number
        // theirs (faint lines up the chart: the marks below the axis are the downloads)
        let step = nice_step(n, 10).max(1.0);
        let mut k = 0.0;
        while k <= n + 1e-9 {
            let at = x(k);
            if k > 0.0 {
                c.line(
                    (at, TOP),
                    (at, TOP + CHART_H),
                    &Style::stroke(GRID, 1.0).class("grid"),
                );
            }
            c.text(
                (at, TOP + CHART_H + 20.0),
                &format!("{k:.0}"),
                &small.middle().class("x-tick"),
            );
            k += step;
        }
        let unit = if run.mode == Mode::ModelBased {
            "leg"
        } else {
            "individual (64 legs)"
        };
        c.text(
            (CHART_LEFT + CHART_W / 2.0, TOP + CHART_H + 42.0),
            &format!("real {unit}, in order ({})", run.trials.len()),
            &small.middle(),
        );
        c.text(
            (CHART_LEFT, TOP - 22.0),
            &format!("real motions per {unit}, {}", run.mode.as_str()),
            &TextStyle::new(TITLE_SIZE, INK).class("title"),
        );
        let legs = run.real_legs();
        for &after_legs in &run.downloads {
            let at = x(after_legs as f64 / legs.max(1) as f64 * n);
            c.line(
                (at, TOP + CHART_H),
                (at, TOP + CHART_H + 6.0),
                &Style::stroke(INK, 1.0).class("download"),
            );
        }
        if let Some((leg, _)) = run.fault_onset {
            let legs_per = run.trials.first().map_or(1, |t| u64::from(t.legs));
            let at = x((leg / legs_per) as f64);
            c.line(
                (at, TOP),
                (at, TOP + CHART_H),
                &Style::stroke(FAULT, 2.0).class("fault"),
            );
            let label = run.fault.as_deref().unwrap_or_default();
            c.text(
                (at + 4.0, TOP + 12.0),
                &format!("fault {label}"),
                &TextStyle::new(SMALL_SIZE, FAULT),
            );
        }
        for (i, t) in run.trials.iter().enumerate() {
            let color = if t.reached == t.legs {
                REACHED
            } else if t.hits > 0 {
                HIT
            } else {
                STUCK
            };
            c.circle(
                (x(i as f64 + 0.5), y(t.motions as f64)),
                2.2,
                &Style::fill(color).class("trial"),
            );
        }
        let legend = [(REACHED, "all reached"), (HIT, "a hit"), (STUCK, "stuck")];
        let mut lx = CHART_LEFT;
        for (color, name) in legend {
            c.circle((lx + 4.0, TOP + CHART_H + 64.0), 4.0, &Style::fill(color));
            c.text((lx + 12.0, TOP + CHART_H + 68.0), name, &small);
            lx += 110.0;
        }
        c.text(
            (lx, TOP + CHART_H + 68.0),
            "ticks below the axis: downloads",
            &small,
        );
    }
}
