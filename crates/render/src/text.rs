//! The terminal's reports and their JSON: what `gatebot run`, `gatebot assess` (and its
//! transfer to reality) and `gatebot worlds` print. Text for people (aligned columns, one summary line) and JSON for
//! scripts, from the same numbers.

use gatebot_core::ehw::minimize;
use gatebot_core::ehw::pla::Pla;
use gatebot_core::experiments::assess::{self, WorldAssessment};
use gatebot_core::experiments::minimization::Minimization;
use gatebot_core::experiments::reproduce::target_percent;
use gatebot_core::experiments::transfer::{self, Transfer};
use gatebot_core::learn::evolve::State;
use gatebot_core::learn::run::{CHECKPOINT, GENERATED_DIR, RunSpec, Training};
use gatebot_core::sim::memo::ReuseStats;
use gatebot_core::sim::rules::Broken;
use gatebot_core::sim::world::{self, Group, RESTARTS, World};
use serde_json::{Value, json};

/// One line of a replay: the episode, the legs and the states sensed.
pub fn run_line(controller: &str, a: &WorldAssessment) -> String {
    replay_line(controller, a, "")
}

/// [`run_line`] of a run in reality: the same line, saying it ran in reality, at which noise
/// level and with which seed of reality's random differences.
pub fn reality_run_line(controller: &str, a: &WorldAssessment, noise: u8, seed: u64) -> String {
    replay_line(
        controller,
        a,
        &format!(", in reality (noise {noise}, seed {seed})"),
    )
}

/// The replay's line, `place` after the world's name.
fn replay_line(controller: &str, a: &WorldAssessment, place: &str) -> String {
    let e = &a.episode;
    format!(
        "{controller} in {}{place}: {} of 64 targets reached, {} steps, {} (fitness {:.4}); {}/64 \
         legs driven on their own, {} of 256 input states sensed in them.",
        a.world,
        e.reaches,
        e.steps,
        e.outcome.as_str(),
        e.fitness,
        a.legs,
        a.sensed.count()
    )
}

/// The replay summary of SPEC §4, with the legs driven on their own.
pub fn run_json(controller: &str, a: &WorldAssessment) -> Value {
    let e = &a.episode;
    json!({
        "world": a.world,
        "controller": controller,
        "reaches": e.reaches,
        "steps": e.steps,
        "outcome": e.outcome.as_str(),
        "fitness": e.fitness,
        "leg_steps": e.leg_steps,
        "distance": e.distance,
        "legs": a.legs,
        "input_states": a.sensed.count(),
        "gatebot_version": gatebot_core::VERSION,
    })
}

/// [`run_json`] of a run in reality: the same fields, with `"reality": true`, the noise level
/// and the seed of reality's random differences.
pub fn reality_run_json(controller: &str, a: &WorldAssessment, noise: u8, seed: u64) -> Value {
    let mut v = run_json(controller, a);
    if let Value::Object(fields) = &mut v {
        fields.insert("reality".into(), Value::Bool(true));
        fields.insert("noise".into(), noise.into());
        fields.insert("seed".into(), seed.into());
    }
    v
}

/// The assessment of `controller` in many worlds as a table, one world a row, and a line of
/// the means.
pub fn assessment_table(controller: &str, rows: &[WorldAssessment]) -> String {
    let line = |cells: [&dyn std::fmt::Display; 6]| {
        format!(
            "{:<24} {:>5} {:>8}  {:<7} {:>7} {:>7}\n",
            cells[0], cells[1], cells[2], cells[3], cells[4], cells[5]
        )
    };
    let mut text = line([
        &"world", &"legs", &"reaches", &"outcome", &"steps", &"states",
    ]);
    for r in rows {
        let e = &r.episode;
        text += &line([
            &r.world,
            &r.legs,
            &e.reaches,
            &e.outcome.as_str(),
            &e.steps,
            &r.sensed.count(),
        ]);
    }
    let (legs, reaches) = assess::means(rows);
    text += &format!(
        "{controller} in {} worlds: {:.1}% of the legs driven on their own ({legs:.1} of \
         {RESTARTS} a world), {:.1}% of the targets in episodes ({reaches:.1} of {RESTARTS}).",
        rows.len(),
        target_percent(legs),
        target_percent(reaches),
    );
    text
}

/// The assessment as JSON; `sources` are where the worlds came from, in the rows' order.
pub fn assessment_json(controller: &str, rows: &[WorldAssessment], sources: &[String]) -> Value {
    let worlds: Vec<Value> = rows
        .iter()
        .zip(sources)
        .map(|(r, source)| {
            json!({
                "world": r.world,
                "source": source,
                "legs": r.legs,
                "reaches": r.episode.reaches,
                "outcome": r.episode.outcome.as_str(),
                "steps": r.episode.steps,
                "input_states": r.sensed.count(),
            })
        })
        .collect();
    let (legs, reaches) = assess::means(rows);
    json!({
        "controller": controller,
        "worlds": worlds,
        "mean": {
            "legs": legs,
            "legs_percent": target_percent(legs),
            "reaches": reaches,
            "reaches_percent": target_percent(reaches),
        },
        "gatebot_version": gatebot_core::VERSION,
    })
}

/// A ratio to two decimals, or `-` where there is none.
fn ratio_text(ratio: Option<f64>) -> String {
    ratio.map_or("-".into(), |r| format!("{r:.2}"))
}

/// The transfer to reality at noise `noise`, a row per world: legs in the exact simulator and
/// how the others ended (hit/stuck), reality's mean and range over the seeds and how its
/// others ended on average, the ratio; then the pooled ratio.
pub fn transfer_table(controller: &str, rows: &[Transfer], noise: u8) -> String {
    let line = |cells: [&dyn std::fmt::Display; 7]| {
        format!(
            "{:<24} {:>5} {:>9} {:>8} {:>7} {:>11} {:>8}\n",
            cells[0], cells[1], cells[2], cells[3], cells[4], cells[5], cells[6]
        )
    };
    let mut text = line([
        &"world",
        &"exact",
        &"hit/stuck",
        &"reality",
        &"range",
        &"hit/stuck",
        &"transfer",
    ]);
    for r in rows {
        let (lo, hi) = r.range();
        text += &line([
            &r.world,
            &r.exact.reached,
            &format!("{}/{}", r.exact.hits, r.exact.stuck()),
            &format!("{:.1}", r.mean_real()),
            &format!("{lo}-{hi}"),
            &format!("{:.1}/{:.1}", r.mean_hits(), r.mean_stuck()),
            &ratio_text(r.ratio()),
        ]);
    }
    let seeds = rows.first().map_or(0, |r| r.real.len()) as u64;
    text += &format!(
        "{controller} in {}, {} of reality at noise {noise}: transfer ratio {} (legs in reality \
         ÷ legs in the exact simulator, each of the 64 driven on its own).",
        plural(rows.len() as u64, "world"),
        plural(seeds, "seed"),
        ratio_text(transfer::pooled_ratio(rows)),
    );
    text
}

/// [`transfer_table`] as JSON: per world (from `sources`, in the rows' order) the exact legs
/// (reached, hits, stuck), reality's per seed and their means, and the ratio; then the pooled
/// ratio.
pub fn transfer_json(controller: &str, rows: &[Transfer], sources: &[String], noise: u8) -> Value {
    let worlds: Vec<Value> = rows
        .iter()
        .zip(sources)
        .map(|(r, source)| {
            json!({
                "world": r.world,
                "source": source,
                "exact_legs": r.exact.reached,
                "exact_hits": r.exact.hits,
                "exact_stuck": r.exact.stuck(),
                "reality_legs": r.real.iter().map(|(seed, legs)| json!({
                    "seed": seed,
                    "legs": legs.reached,
                    "hits": legs.hits,
                    "stuck": legs.stuck(),
                })).collect::<Vec<_>>(),
                "reality_mean": r.mean_real(),
                "reality_hits_mean": r.mean_hits(),
                "reality_stuck_mean": r.mean_stuck(),
                "transfer": r.ratio(),
            })
        })
        .collect();
    json!({
        "controller": controller,
        "reality": true,
        "noise": noise,
        "worlds": worlds,
        "transfer": transfer::pooled_ratio(rows),
        "gatebot_version": gatebot_core::VERSION,
    })
}

/// One line describing a world: its arena, obstacles, start, target and new positions.
pub fn world_line(w: &World) -> String {
    format!(
        "{:<11} {} × {} m, {}, start ({}, {}), target ({}, {}), {} new positions",
        w.name,
        w.width,
        w.height,
        plural(w.obstacles.len() as u64, "obstacle"),
        w.start.x,
        w.start.y,
        w.target.x,
        w.target.y,
        if w.restarts.is_some() {
            "64 listed"
        } else {
            "64 generated"
        },
    )
}

/// The line `gatebot worlds --check` prints of a world that loads and makes its new positions:
/// `ok` when it breaks none of the worlds' rules, else that it is valid and how many warnings
/// follow (each a broken rule).
pub fn check_line(w: &World, broken: usize) -> String {
    match broken {
        0 => format!("ok: {}", world_line(w)),
        n => format!(
            "valid, with {}: {}",
            plural(n as u64, "warning"),
            world_line(w)
        ),
    }
}

/// The line `gatebot worlds` prints above a group's worlds.
pub fn group_heading(group: &Group) -> String {
    format!("{}:", group.title)
}

/// A world as JSON, with where it came from (its group's key when it is a built-in world,
/// else null) and the rules it breaks.
pub fn world_json(w: &World, source: &str, broken: &[Broken]) -> Value {
    let broken: Vec<String> = broken.iter().map(ToString::to_string).collect();
    json!({
        "name": w.name,
        "source": source,
        "group": world::group(source).map(|g| g.key),
        "arena": { "width": w.width, "height": w.height },
        "obstacles": w.obstacles.len(),
        "start": { "x": w.start.x, "y": w.start.y, "heading_deg": w.start.heading.to_degrees() },
        "target": { "x": w.target.x, "y": w.target.y },
        "restarts": if w.restarts.is_some() { "listed" } else { "generated" },
        "broken_rules": broken,
    })
}

/// The line `gatebot evolve` ends with: where the run evolved, what its kept controller does,
/// what it cost (`seconds` on `threads`, and the share of steps `reused` saved), and what it
/// wrote into `out`.
pub fn evolve_line(
    spec: &RunSpec,
    name: &str,
    state: &State,
    (seconds, threads): (f64, usize),
    reused: ReuseStats,
    out: &str,
) -> String {
    let (_, scored, generation) = &state.best;
    let eval = &scored.episode;
    let (evaluations, robot_steps) = state
        .history
        .last()
        .map_or((0, 0), |g| (g.evaluations, g.robot_steps));
    let worlds = state.sample.len();
    let targets = RESTARTS * worlds;
    let result = if worlds > 1 {
        let scored_in = if spec.is_generated() {
            "validation worlds (never trained in), which chose it among the best of every draw"
        } else {
            "training worlds"
        };
        format!(
            "(generation {generation}) completes {} of the {targets} legs of the {worlds} \
             {scored_in}, driven on their own, and reaches {} of their targets in episodes",
            scored.legs.map_or("?".into(), |l| l.to_string()),
            eval.reaches,
        )
    } else if eval.reaches as usize == RESTARTS {
        format!(
            "reached all {RESTARTS} targets at generation {generation}, in {} steps",
            eval.steps
        )
    } else {
        format!(
            "did not reach all targets in {} generations; the best (generation {generation}) \
             reached {} of {RESTARTS} and then {} after {} steps",
            state.generation + 1,
            eval.reaches,
            match eval.outcome.as_str() {
                "hit" => "hit an obstacle",
                "stuck" => "was stuck",
                other => other,
            },
            eval.steps
        )
    };
    let legs = match scored.legs {
        Some(l) if worlds == 1 => format!("; {l}/{RESTARTS} legs driven on their own"),
        _ => String::new(),
    };
    let place = match &spec.training {
        None => format!("on {name}"),
        Some(Training::Worlds(list)) => format!("in {} worlds at once", list.len()),
        Some(Training::Generated(_)) => format!(
            "in generated worlds, {} at a time, drawn afresh every {} generations{}",
            spec.config.train.worlds,
            spec.config.train.redraw_every,
            match spec.config.train.replay {
                0.0 => String::new(),
                share => format!(
                    " ({:.0}% of each later draw replayed from the worlds its best failed)",
                    100.0 * share
                ),
            }
        ),
    };
    // what leg reuse saved in this process (a resumed run's earlier part is not counted)
    let reuse = if reused.steps_reused > 0 {
        format!(
            "; {:.0}% of the legs' steps taken from earlier legs, not simulated",
            100.0 * reused.step_rate()
        )
    } else {
        String::new()
    };
    let worlds_dir = if spec.is_generated() {
        format!(", the training worlds ({GENERATED_DIR}/)")
    } else {
        String::new()
    };
    format!(
        "Evolved {place} (seed {}): the best controller {result} (fitness {:.4}{legs}). \
         {evaluations} episodes, {robot_steps} robot steps, {seconds:.1} s on {threads} \
         thread{}{reuse}. \
         Wrote {out}/: run.json, best.json, generations.csv, {CHECKPOINT}, the pictures \
         (trajectory, fitness, map){worlds_dir} and report.html.",
        spec.seed,
        eval.fitness,
        if threads == 1 { "" } else { "s" },
    )
}

/// What `gatebot minimize` says of `original` (named `controller`) and its minimization.
pub fn minimization_lines(controller: &str, original: &Pla, m: &Minimization) -> String {
    let min = &m.result.pla;
    let mut text = format!(
        "{controller}: {} rows before ({} distinct rows drive an output, {} AND fuses).\n",
        original.rows(),
        minimize::live_rows(original),
        minimize::literals(original)
    );
    text += &format!(
        "Minimized: {} rows after ({} AND fuses); {} ({}, {}).\n",
        min.rows(),
        minimize::literals(min),
        if m.result.exact {
            "exact: no PLA computing this function has fewer rows, nor, with as many rows, \
             fewer AND fuses"
        } else {
            "the search stopped at its limit: the best cover found, not proved minimum"
        },
        plural(m.result.primes as u64, "prime implicant"),
        plural(m.result.nodes, "search node")
    );
    if let Some(u) = &m.unseen {
        let (name, free, e) = (&u.world, 256 - u.sensed.count(), &u.episode);
        text += &format!(
            "Don't-cares: {free} of the 256 input states were never visited in {name}; \
             their outputs were left free.\n\
             WARNING: the minimized controller may act differently from the original on \
             those {free} unseen states (in other worlds, or from other positions).\n\
             In {name} it drives the same path as the original: {} targets reached, {} \
             steps, {} (checked).\n",
            e.reaches,
            e.steps,
            e.outcome.as_str()
        );
    }
    text
}

/// The line a command ends with when it wrote `files` into `dir`: `Wrote a, b into dir/.`
pub fn wrote_line(files: &[&str], dir: &str) -> String {
    format!("Wrote {} into {dir}/.", files.join(", "))
}

/// `1 obstacle`, `9 obstacles`.
pub fn plural(n: u64, noun: &str) -> String {
    match n {
        1 => format!("1 {noun}"),
        n => format!("{n} {noun}s"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gatebot_core::ehw::handcoded;
    use gatebot_core::sim::params::ModelParams;
    use gatebot_core::sim::task::{Controller, Task};

    fn convex() -> WorldAssessment {
        let model = ModelParams::default();
        let world = World::builtin("convex", &model).unwrap();
        let task = Task::new(world, model).unwrap();
        WorldAssessment::of(&task, &Controller::from_pla(&handcoded::pla()).unwrap())
    }

    #[test]
    fn the_table_has_a_row_a_world_and_the_means() {
        let a = convex();
        let text = assessment_table("handcoded", &[a.clone(), a.clone()]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[0].starts_with("world "), "{text}");
        assert!(lines[1].starts_with("convex "), "{text}");
        assert_eq!(lines[1], lines[2]);
        assert!(
            lines[3].starts_with(&format!(
                "handcoded in 2 worlds: {:.1}% of the legs",
                100.0 * f64::from(a.legs) / 64.0
            )),
            "{text}"
        );
    }

    #[test]
    fn the_json_says_what_the_text_says() {
        let a = convex();
        let json = assessment_json("handcoded", std::slice::from_ref(&a), &["convex".into()]);
        assert_eq!(json["worlds"][0]["legs"], a.legs);
        assert_eq!(json["worlds"][0]["source"], "convex");
        assert_eq!(json["mean"]["reaches"], f64::from(a.episode.reaches));
        let run = run_json("handcoded", &a);
        assert_eq!(run["input_states"], a.sensed.count());
        assert!(run_line("handcoded", &a).contains(&format!("{}/64 legs", a.legs)));
    }

    /// A run in reality says so, with its noise and seed; the exact simulator's line does not.
    #[test]
    fn a_run_in_reality_says_its_noise_and_seed() {
        let a = convex();
        let exact = run_line("handcoded", &a);
        let real = reality_run_line("handcoded", &a, 2, 7);
        assert!(
            real.starts_with("handcoded in convex, in reality (noise 2, seed 7): "),
            "{real}"
        );
        assert!(exact.starts_with("handcoded in convex: "), "{exact}");
        assert!(!exact.contains("reality"), "{exact}");
        let (_, rest) = real.split_once(": ").unwrap();
        assert_eq!(exact.split_once(": ").unwrap().1, rest, "the same numbers");
        let json = reality_run_json("handcoded", &a, 2, 7);
        assert_eq!(
            (&json["reality"], &json["noise"], &json["seed"]),
            (&true.into(), &2.into(), &7.into())
        );
    }
}
