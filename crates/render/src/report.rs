//! The report of a run: one self-contained `report.html` with every figure of the paper that
//! the run can draw — the trajectory (Figs. 6, 9–11), the evolution curve (Fig. 8), the
//! sensor→motion map (Fig. 7) and the full 256-state table — as inline SVG, a summary and a
//! configuration table, and an animation of the best individual's episode.
//!
//! Every figure is as wide as the page's text (at most 1240 pixels; the SVGs scale, so they stay
//! sharp), not its own pixel width.
//!
//! The page has no external reference (no URL, no `src=`, no external CSS or script): the
//! CSS is inline, the episode's poses are embedded as a compact JSON array of pixel
//! coordinates of the trajectory figure (`x, y, heading°` per frame), and a few lines of
//! plain JavaScript move a robot over the trajectory with play / pause and a slider to scrub.
//! A long episode plays in about [`PLAY_SECONDS`] seconds, a short one at a few frames a
//! second. When the animation shows the
//! last frame the page sets `data-done="1"` on `<body>` (browser tests wait for it); a script
//! error sets `data-error` on `<body>`.
//!
//! The page is written with [`maud::html!`], which escapes every value put in it (the world's
//! and the controller's names, the configuration): escaping is the default, not a call to
//! remember. What goes in unescaped is marked `PreEscaped` where it goes in: the figures' SVG,
//! made by [`SvgCanvas`], which escapes its own text, and the constant CSS and scripts with the
//! animation's numbers.

use gatebot_core::ehw::states::StateSet;
use gatebot_core::learn::evolve::GenerationStats;
use gatebot_core::sim::task::{Task, Trajectory};
use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::svg::{SvgCanvas, inline, num};
use crate::trajectory::{LegSet, TrajectoryFigure, legs};
use crate::{EvolutionFigure, Figure, MapFigure, TransferFigure};

/// About how long the animation of a whole episode takes, in seconds.
pub const PLAY_SECONDS: f64 = 15.0;

/// Shortest and longest time between two animation ticks, in milliseconds. A short episode
/// shows one frame per tick at most every [`MAX_TICK_MS`]; a long one advances several frames
/// per tick every [`MIN_TICK_MS`].
const MIN_TICK_MS: f64 = 16.0;
/// See [`MIN_TICK_MS`].
const MAX_TICK_MS: f64 = 250.0;

/// What a report shows. Build it with [`Report::new`], then set the optional parts.
#[derive(Debug, Clone)]
pub struct Report<'a> {
    /// The task the best individual ran in.
    pub task: &'a Task,
    /// Its recorded episode.
    pub trajectory: &'a Trajectory,
    /// The controller's name.
    pub controller: &'a str,
    /// Its motion table (`Controller::table()`).
    pub table: &'a [u8; 256],
    /// The input states it senses in the task's 64 legs (`Task::states_sensed`), if known:
    /// the full table fades the others.
    pub sensed: Option<&'a StateSet>,
    /// The run's history, one entry per generation; empty for a replay (no Fig. 8 then).
    pub history: &'a [GenerationStats],
    /// The run's seed, if it was evolved.
    pub seed: Option<u64>,
    /// The configuration, as key/value pairs (see [`config_pairs`]).
    pub config: Vec<(String, String)>,
    /// The legs the trajectory figure draws (default: all); the animation plays them all.
    pub legs: LegSet,
    /// For an episode in reality, it beside the exact simulator's (default: none).
    pub transfer: Option<TransferFigure<'a>>,
}

impl<'a> Report<'a> {
    /// A report of `trajectory` of controller `controller` with motion table `table` in `task`.
    pub fn new(
        task: &'a Task,
        trajectory: &'a Trajectory,
        controller: &'a str,
        table: &'a [u8; 256],
    ) -> Self {
        Self {
            task,
            trajectory,
            controller,
            table,
            sensed: None,
            history: &[],
            seed: None,
            config: Vec::new(),
            legs: LegSet::ALL,
            transfer: None,
        }
    }
}

/// A JSON value as key/value rows: objects flattened to dotted keys (`ga.population`),
/// strings unquoted, arrays and other values in compact JSON.
pub fn config_pairs(value: &serde_json::Value) -> Vec<(String, String)> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
        match v {
            serde_json::Value::Object(map) if !map.is_empty() => {
                for (k, v) in map {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let mut out = Vec::new();
    walk("", value, &mut out);
    out
}

const CSS: &str = "
body { font-family: 'DejaVu Sans', Verdana, Arial, sans-serif; color: #202124; margin: 24px auto;
  max-width: 1240px; padding: 0 16px; line-height: 1.45; background: #fff; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 18px; margin: 28px 0 8px; border-bottom: 1px solid #dadce0; padding-bottom: 4px; }
p.lead { color: #5f6368; margin: 0 0 16px; }
table.kv { border-collapse: collapse; font-size: 14px; }
table.kv th, table.kv td { border: 1px solid #dadce0; padding: 4px 10px; text-align: left;
  vertical-align: top; }
table.kv th { background: #f8f9fa; font-weight: normal; color: #5f6368; }
table.kv td { font-family: 'DejaVu Sans Mono', Menlo, Consolas, monospace; }
.tables { display: flex; flex-wrap: wrap; gap: 32px; align-items: flex-start; }
figure { margin: 0 0 8px; }
figure svg { display: block; width: 100%; height: auto; border: 1px solid #eceff1;
  box-sizing: border-box; }
figcaption { color: #5f6368; font-size: 13px; margin-top: 4px; }
.controls { display: flex; gap: 12px; align-items: center; margin: 8px 0; font-size: 14px; }
.controls input[type=range] { flex: 1; max-width: 640px; }
.controls button { font: inherit; padding: 3px 14px; }
#status { font-family: 'DejaVu Sans Mono', Menlo, Consolas, monospace; color: #3c4043; }
";

/// The report as one self-contained HTML page. `maud::html!` escapes every value it is given;
/// only the figures' SVG, the CSS and the scripts go in as `PreEscaped`.
pub fn report_html(report: &Report<'_>) -> String {
    let world = report.task.world();
    let title = format!("gatebot report — {} — {}", world.name, report.controller);
    let figure =
        TrajectoryFigure::new(report.task, report.trajectory, report.controller).legs(report.legs);
    let table = crate::table_figure(
        report.table,
        report.sensed.map(|v| (v, world.name.as_str())),
    );
    let table_caption = format!(
        "The motion of every one of the 256 input states{}.",
        if report.sensed.is_some() {
            "; faded, the states never sensed in the world's 64 legs"
        } else {
            ""
        }
    );
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            (head(&title))
            body data-done="0" {
                h1 { (title) }
                p.lead {
                    "A reimplementation of Keymeulen et al., "
                    i { "Robot Learning using Gate-Level Evolvable Hardware" }
                    " (EWLR-6, 1998): a reactive PLA controller, evolved by a genetic algorithm, \
                     drives a simulated robot to a target while avoiding obstacles."
                }
                (tables(report))
                h2 { "Best individual's episode (Figs. 6, 9–11)" }
                (controls())
                (svg_figure(
                    "trajectory",
                    &trajectory_svg_with_robot(&figure),
                    "Each leg coloured by how it ended and tagged with its number (leg 1 from the \
                     start, leg n from new position n − 1); numbered circles are the 64 new \
                     positions in the order the robot is moved to them after each reach; the \
                     magenta robot replays the episode.",
                ))
                @if let Some(transfer) = &report.transfer {
                    h2 { "The exact simulator and reality (§7.2, Fig. 10)" }
                    (svg_figure(
                        "transfer",
                        &crate::svg(transfer),
                        "The same controller's episode in the exact simulator (left) and in \
                         reality (right: the rapier2d robot, its noisy sensors and motors, the \
                         obstacles moved a little each leg, drawn where the world file has them).",
                    ))
                }
                @if !report.history.is_empty() {
                    h2 { "Evolution (Fig. 8)" }
                    (svg_figure(
                        "evolution",
                        &crate::svg(&EvolutionFigure::new(report.history)),
                        "Fitness of the best individual (reaches + Φ; 64 or more: every target \
                         reached) and the population's mean, and the best individual's robot \
                         steps, per generation.",
                    ))
                }
                h2 { "Sensor → motion map (Fig. 7)" }
                (svg_figure(
                    "map",
                    &crate::svg(&MapFigure::new(report.table)),
                    "The motion chosen in 48 representative input states: 12 obstacle patterns × \
                     4 target directions.",
                ))
                (svg_figure("table", &crate::svg(&table), &table_caption))
                (animation_script(&figure))
            }
        }
    };
    let mut out = page.into_string();
    out.push('\n');
    out
}

/// The `<head>`: the title, the CSS and the script that records a script error on `<body>`.
fn head(title: &str) -> Markup {
    html! {
        head {
            meta charset="utf-8";
            meta name="viewport" content="width=device-width, initial-scale=1";
            title { (title) }
            // a constant: no value of the run is in it
            style { (PreEscaped(CSS)) }
            // a constant: no value of the run is in it
            script { (PreEscaped(ERROR_JS)) }
        }
    }
}

/// Sets `data-error` on `<body>` at the first script error (the browser test reads it).
const ERROR_JS: &str = "window.addEventListener('error', function (e) { \
    document.body && document.body.setAttribute('data-error', String(e.message)); });";

/// The summary table and, if there is one, the configuration table, side by side.
fn tables(report: &Report<'_>) -> Markup {
    html! {
        div.tables {
            div {
                h2 { "Summary" }
                (kv_table("summary", &summary(report)))
            }
            @if !report.config.is_empty() {
                div {
                    h2 { "Configuration" }
                    (kv_table("config", &report.config))
                }
            }
        }
    }
}

/// The summary's rows: the world, the controller, the seed, the generations and the
/// episode's evaluation; `—` for what is not known.
fn summary(report: &Report<'_>) -> Vec<(&'static str, String)> {
    let e = report.trajectory.evaluation;
    let generations = match report.history.last() {
        Some(last) => format!("{} (0–{})", report.history.len(), last.generation),
        None => "—".to_string(),
    };
    vec![
        ("world", report.task.world().name.clone()),
        ("controller", report.controller.to_string()),
        ("seed", report.seed.map_or("—".into(), |s| s.to_string())),
        ("generations", generations),
        (
            "reaches",
            e.map_or("—".into(), |e| format!("{} / 64", e.reaches)),
        ),
        ("steps", e.map_or("—".into(), |e| e.steps.to_string())),
        (
            "outcome",
            e.map_or("—".into(), |e| e.outcome.as_str().to_string()),
        ),
        (
            "fitness",
            e.map_or("—".into(), |e| format!("{:.6}", e.fitness)),
        ),
        ("gatebot", gatebot_core::VERSION.to_string()),
    ]
}

/// A key/value table of class `kv {class}`, one row per pair.
fn kv_table<K: AsRef<str>, V: AsRef<str>>(class: &str, rows: &[(K, V)]) -> Markup {
    html! {
        table.kv.(class) {
            @for (k, v) in rows {
                tr { th { (k.as_ref()) } td { (v.as_ref()) } }
            }
        }
    }
}

/// The animation's controls: play / pause, the slider to scrub and the status line.
fn controls() -> Markup {
    html! {
        div.controls {
            button id="play" type="button" { "Play" }
            input id="scrub" type="range" min="0" max="0" value="0" aria-label="step";
            span id="status" { "step 0" }
        }
    }
}

/// A `<figure>` of the SVG picture `svg` with its caption.
fn svg_figure(id: &str, svg: &str, caption: &str) -> Markup {
    html! {
        figure id=(id) {
            // made by our SvgCanvas, which escapes every text and class it writes; the rest
            // of it (and the report's robot) is numbers and constant markup
            (PreEscaped(inline(svg)))
            figcaption { (caption) }
        }
    }
}

/// The script that plays the episode of `figure`: its frames, leg starts, step count, outcome
/// and pace as `var`s, then [`ANIMATION_JS`].
fn animation_script(figure: &TrajectoryFigure<'_>) -> Markup {
    let (frames, leg_starts) = animation_frames(figure);
    let steps = frames.len() / 3 - leg_starts.len();
    let outcome = figure
        .trajectory
        .evaluation
        .map_or("", |e| e.outcome.as_str());
    let (per_tick, tick_ms) = pace(frames.len() / 3);
    let legs: Vec<String> = leg_starts.iter().map(usize::to_string).collect();
    let vars = format!(
        "\nvar FRAMES = [{}];\nvar LEGS = [{}];\n\
         var STEPS = {steps}, OUTCOME = {}, PER_TICK = {per_tick}, TICK_MS = {tick_ms};\n",
        frames.join(","),
        legs.join(","),
        serde_json::Value::from(outcome),
    );
    html! {
        script {
            // script text is not HTML-escaped: it is numbers, the outcome's fixed name as a
            // JSON string, and the constant ANIMATION_JS, none of which can hold `</script>`
            (PreEscaped(vars))
            (PreEscaped(ANIMATION_JS))
        }
    }
}

/// The frames shown per tick and the time between ticks in milliseconds, so that `frames`
/// frames play in about [`PLAY_SECONDS`].
fn pace(frames: usize) -> (f64, f64) {
    let n = frames.max(1) as f64;
    let tick_ms = (PLAY_SECONDS * 1000.0 / n)
        .clamp(MIN_TICK_MS, MAX_TICK_MS)
        .round();
    let per_tick = (n * tick_ms / (PLAY_SECONDS * 1000.0)).ceil().max(1.0);
    (per_tick, tick_ms)
}

/// The animation script: reads `FRAMES`, `LEGS`, `STEPS`, `OUTCOME`, `PER_TICK`, `TICK_MS`.
const ANIMATION_JS: &str = r#"(function () {
  var n = FRAMES.length / 3, frame = 0, timer = null;
  var bot = document.getElementById('bot'), status = document.getElementById('status');
  var scrub = document.getElementById('scrub'), play = document.getElementById('play');
  scrub.max = String(n - 1);
  function legOf(f) {
    var lo = 0, hi = LEGS.length - 1;
    while (lo < hi) { var m = (lo + hi + 1) >> 1; if (LEGS[m] <= f) { lo = m; } else { hi = m - 1; } }
    return lo;
  }
  function show(f) {
    frame = f;
    bot.setAttribute('transform', 'translate(' + FRAMES[3 * f] + ' ' + FRAMES[3 * f + 1] +
      ') rotate(' + FRAMES[3 * f + 2] + ')');
    var leg = legOf(f);
    var text = 'step ' + (f - leg) + ' / ' + STEPS + ' \u00b7 leg ' + leg +
      (leg > 0 ? ' (from new position ' + leg + ')' : ' (from the start)');
    if (f === n - 1) {
      text += ' \u00b7 ' + OUTCOME;
      document.body.setAttribute('data-done', '1');
    }
    status.textContent = text;
    scrub.value = String(f);
  }
  function stop() {
    if (timer !== null) { clearInterval(timer); timer = null; }
    play.textContent = 'Play';
  }
  function tick() {
    if (frame >= n - 1) { stop(); return; }
    show(Math.min(n - 1, frame + PER_TICK));
    if (frame >= n - 1) { stop(); }
  }
  function start() {
    if (frame >= n - 1) { show(0); }
    if (timer === null) { timer = setInterval(tick, TICK_MS); play.textContent = 'Pause'; }
  }
  play.addEventListener('click', function () { if (timer === null) { start(); } else { stop(); } });
  scrub.addEventListener('input', function () { stop(); show(Number(scrub.value)); });
  show(0);
  start();
})();
"#;

/// The trajectory figure with the animated robot (`<g id="bot">`) on top.
fn trajectory_svg_with_robot(figure: &TrajectoryFigure<'_>) -> String {
    let (w, hgt) = figure.size();
    let mut canvas = SvgCanvas::new(w, hgt);
    figure.draw(&mut canvas);
    let frame = figure.frame();
    let r = figure.task.model().robot_radius() * frame.scale;
    let start = frame.to_px(figure.trajectory.start.position());
    canvas.raw(&format!(
        "<g id=\"bot\" class=\"bot\" transform=\"translate({} {})\">\
         <circle r=\"{}\" fill=\"#ffffff\" fill-opacity=\"0.6\" stroke=\"#d01884\" \
         stroke-width=\"3\"/><line x1=\"0\" y1=\"0\" x2=\"{}\" y2=\"0\" stroke=\"#d01884\" \
         stroke-width=\"3\" stroke-linecap=\"round\"/></g>",
        num(start.0),
        num(start.1),
        num(r),
        num(r)
    ));
    canvas.finish()
}

/// The animation's frames (`x,y,angle` in pixels and screen degrees, flattened, as text) and
/// the frame index at which each leg starts. Frame 0 is the start pose; every step adds the
/// pose after it (a hit adds the pose where the disc touches); each new leg first adds the new
/// position it starts from. So frame `f` of leg `j` is after step `f − j`.
fn animation_frames(figure: &TrajectoryFigure<'_>) -> (Vec<String>, Vec<usize>) {
    let frame = figure.frame();
    let mut out = Vec::new();
    let mut leg_starts = vec![0];
    let push = |pose: &gatebot_core::sim::robot::Pose, out: &mut Vec<String>| {
        let p = frame.to_px(pose.position());
        out.push(format!("{:.1}", p.0));
        out.push(format!("{:.1}", p.1));
        out.push(format!("{:.0}", -pose.heading.to_degrees()));
    };
    let t = figure.trajectory;
    push(&t.start, &mut out);
    let mut leg = 0;
    let hit = figure.hit();
    for step in &t.steps {
        if step.leg != leg {
            leg = step.leg;
            leg_starts.push(out.len() / 3);
            push(&step.from, &mut out);
        }
        match (step.hit, &hit) {
            (true, Some((touch, _))) => push(touch, &mut out),
            _ => push(&step.to, &mut out),
        }
    }
    debug_assert_eq!(legs(t).len().max(1), leg_starts.len().max(1));
    (out, leg_starts)
}

#[cfg(test)]
mod tests {
    use gatebot_core::ehw::handcoded;
    use gatebot_core::sim::params::ModelParams;
    use gatebot_core::sim::task::Controller;
    use gatebot_core::sim::world::World;

    use super::*;

    /// Markup in the world's name, the controller's name and a configuration value.
    const WORLD: &str = r#"<script>W</script> "W" & W"#;
    const CONTROLLER: &str = r#"<script>C</script> "C" & C"#;
    const VALUE: &str = r#"<script>V</script> "V" & V"#;

    /// The report of the hand-coded controller on `convex` renamed [`WORLD`], named
    /// [`CONTROLLER`], with [`VALUE`] in its configuration.
    fn hostile_report() -> String {
        let model = ModelParams::default();
        let mut world = World::builtin("convex", &model).unwrap();
        world.name = WORLD.to_string();
        let task = Task::new(world, model).unwrap();
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        let mut trajectory = Trajectory::default();
        task.run(&controller, &mut trajectory);
        let sensed = task.states_sensed(&controller);
        let mut report = Report::new(&task, &trajectory, CONTROLLER, controller.table());
        report.sensed = Some(&sensed);
        report.config = config_pairs(&serde_json::json!({ "note": VALUE }));
        report_html(&report)
    }

    #[test]
    fn values_are_escaped_by_default() {
        let html = hostile_report();
        for (value, name) in [(WORLD, "W"), (CONTROLLER, "C"), (VALUE, "V")] {
            let escaped =
                format!("&lt;script&gt;{name}&lt;/script&gt; &quot;{name}&quot; &amp; {name}");
            assert!(html.contains(&escaped), "{value} escaped");
            assert!(!html.contains(&format!("<script>{name}")), "{value} raw");
        }
        assert!(html.contains("<th>controller</th><td>&lt;script&gt;C"));
        assert!(html.contains("<th>note</th><td>&lt;script&gt;V"));
        assert!(html.contains("<title>gatebot report — &lt;script&gt;W"));
        // only the page's own two scripts
        assert_eq!(html.matches("<script>").count(), 2);
    }

    #[test]
    fn figures_go_in_unescaped() {
        let html = hostile_report();
        for id in ["trajectory", "map", "table"] {
            assert!(html.contains(&format!("<figure id=\"{id}\"><svg ")), "{id}");
        }
        assert_eq!(html.matches("</svg>").count(), 3);
        assert!(!html.contains("&lt;svg"));
        assert!(html.contains("<style>\nbody {"), "the CSS as it is");
        assert!(html.contains("OUTCOME = \""), "the script as it is");
    }

    #[test]
    fn config_flattens_objects() {
        let v = serde_json::json!({"world": "convex", "ga": {"population": 20, "elitism": true},
            "list": [1, 2]});
        let p = config_pairs(&v);
        assert!(p.contains(&("world".into(), "convex".into())));
        assert!(p.contains(&("ga.population".into(), "20".into())));
        assert!(p.contains(&("ga.elitism".into(), "true".into())));
        assert!(p.contains(&("list".into(), "[1,2]".into())));
    }
}
