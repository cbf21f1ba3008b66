//! The write-up of `gatebot reproduce`: `reproduction.json` (every number), and the same
//! tables and figures as `reproduction.md` and a self-contained `reproduction.html`, each
//! claim of the paper beside what gatebot measured over the seeds.
//!
//! The document is built once as a list of blocks (headings, paragraphs, tables, figures) and
//! then printed as Markdown and as HTML, so the two never disagree.

use gatebot_core::ehw::handcoded;
use gatebot_core::experiments::online::WORLD as ONLINE_WORLD;
use gatebot_core::experiments::plan::{Findings, Plan, TRAINED_ON, solved_at};
use gatebot_core::experiments::replays::{Curve, ReplayError, Replays};
use gatebot_core::experiments::reproduce::{
    self, Experiment, RandomSearch, SeedRun, Spread, StateUse,
};
use gatebot_core::experiments::sim_to_real::{FIGURE_WORLD, SimToReal};
use gatebot_core::sim::task::{Controller, Task, Trajectory};
use gatebot_core::sim::world::RESTARTS;
use serde_json::{Value, json};

use crate::document::{self, Block, FigureFile, table};

mod curve;
mod online;
mod sim_to_real;

/// The write-up of a reproduction, ready to be written to files.
#[derive(Debug, Clone, PartialEq)]
pub struct WriteUp {
    /// `reproduction.json`: every number.
    pub json: String,
    /// `reproduction.md`.
    pub markdown: String,
    /// `reproduction.html`, self-contained.
    pub html: String,
    /// The figures, for `figures/`.
    pub figures: Vec<FigureFile>,
    /// One line for the terminal.
    pub headline: String,
}

/// The write-up of `findings`, their replays, their generalisation curve and their
/// controllers in reality (each if the plan ran its experiments).
pub fn write_up(
    findings: &Findings,
    replays: &Replays,
    curve: Option<&Curve>,
    real: Option<&SimToReal>,
) -> Result<WriteUp, ReplayError> {
    let mut figures = figures(findings)?;
    figures.extend(curve.map(curve::figure));
    figures.extend(real.and_then(|s| sim_to_real::figure(s, &findings.tasks[FIGURE_WORLD])));
    if !findings.online.is_empty() {
        figures.extend(online::figures(
            &findings.online,
            &findings.tasks[ONLINE_WORLD],
        ));
    }
    let blocks = document(findings, replays, curve, real, &figures);
    let mut summary = summary_json(findings, replays);
    if let Some(curve) = curve {
        summary["generalisation_curve"] = curve::json(curve);
    }
    if let Some(real) = real {
        summary["sim_to_real"] = sim_to_real::json(real);
    }
    if !findings.online.is_empty() {
        summary["online"] = online::json(&findings.online);
    }
    let mut json = serde_json::to_string_pretty(&summary).expect("JSON values print");
    json.push('\n');
    Ok(WriteUp {
        json,
        markdown: document::markdown(&blocks, &figures),
        html: document::html("gatebot: reproduction", &blocks, &figures),
        figures,
        headline: headline(findings, replays),
    })
}

/// One line for the terminal.
fn headline(findings: &Findings, replays: &Replays) -> String {
    let part = |name: &str| {
        let runs = findings.runs_of(name);
        format!(
            "{name}: {}{}",
            solved_text(runs),
            solved_at(runs).map_or(String::new(), |s| format!(
                " (median generation {})",
                count_text(s.median)
            ))
        )
    };
    format!(
        "{}; {}; on worlds they never saw, {TRAINED_ON} controllers reach {:.1}% of the \
         targets leg by leg ({:.1}% in episodes).",
        part("convex"),
        part("concave"),
        replays.unseen_percent(true),
        replays.unseen_percent(false)
    )
}

/// The paper's figures remade from the median seeds (see [`reproduce::median_run`]).
fn figures(findings: &Findings) -> Result<Vec<FigureFile>, ReplayError> {
    let mut figures = Vec::new();
    let trajectory = |task: &Task, controller: &Controller, name: String| {
        let mut t = Trajectory::default();
        task.run(controller, &mut t);
        crate::trajectory_svg(task, &t, &name)
    };
    let median = |name: &str| {
        let runs = findings.runs_of(name);
        reproduce::median_run(runs).map(|i| &runs[i])
    };
    if let Some(run) = median("convex") {
        let controller = Controller::from_pla(&run.best_pla()?)?;
        let task = &findings.tasks["convex"];
        figures.push(FigureFile {
            file: "fig6-convex.svg".into(),
            caption: format!(
                "Fig. 6: the best controller of the median convex seed ({}) in `convex`.",
                run.seed
            ),
            svg: trajectory(task, &controller, format!("convex seed {}", run.seed)),
        });
        figures.push(FigureFile {
            file: "fig7-map.svg".into(),
            caption: format!(
                "Fig. 7: its sensor→motion map, 12 obstacle patterns × 4 target sectors \
                 (seed {}).",
                run.seed
            ),
            svg: crate::map_svg(controller.table()),
        });
        figures.push(FigureFile {
            file: "fig8-fitness.svg".into(),
            caption: format!(
                "Fig. 8: fitness and steps of the best individual per generation (seed {}).",
                run.seed
            ),
            svg: crate::evolution_svg(&run.history),
        });
    }
    if let Some(run) = median(TRAINED_ON) {
        let controller = Controller::from_pla(&run.best_pla()?)?;
        figures.push(FigureFile {
            file: "fig9-concave.svg".into(),
            caption: format!(
                "Fig. 9: the best controller of the median concave seed ({}) in `concave`.",
                run.seed
            ),
            svg: trajectory(
                &findings.tasks[TRAINED_ON],
                &controller,
                format!("concave seed {}", run.seed),
            ),
        });
        figures.push(FigureFile {
            file: "fig10-complex.svg".into(),
            caption: format!(
                "Fig. 10: the same controller, with no further learning, in the unseen \
                 world `complex` (seed {}).",
                run.seed
            ),
            svg: trajectory(
                &findings.tasks["complex"],
                &controller,
                format!("concave seed {} in complex", run.seed),
            ),
        });
    }
    let hand = Controller::from_pla(&handcoded::pla())?;
    figures.push(FigureFile {
        file: "fig11-handcoded.svg".into(),
        caption: "Fig. 11: the hand-coded controller in `concave`.".into(),
        svg: trajectory(&findings.tasks[TRAINED_ON], &hand, "hand-coded".into()),
    });
    Ok(figures)
}

/// "median 120 (quartiles 80–200)", or "—" for an empty sample.
fn spread_text(s: Option<Spread>) -> String {
    match s {
        None => "—".into(),
        Some(s) if s.n == 1 => count_text(s.median),
        Some(s) => format!(
            "median {} (quartiles {}–{})",
            count_text(s.median),
            count_text(s.q1),
            count_text(s.q3)
        ),
    }
}

/// A statistic of counts (generations, rows): whole, or halfway between two (`36.5`), as
/// medians and quartiles of counts are; other values to one decimal.
fn count_text(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn duration_text(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.0} s")
    } else {
        format!("{:.1} minutes", seconds / 60.0)
    }
}

fn seeds_text(findings: &Findings) -> String {
    let seeds = &findings.plan.seeds;
    match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if a != b => format!("Seeds {a}–{b}"),
        (Some(a), _) => format!("Seed {a}"),
        _ => "no seeds".into(),
    }
}

fn solved_text(runs: &[SeedRun]) -> String {
    let solved = runs.iter().filter(|r| r.solved()).count();
    format!("{solved}/{} seeds reach all {RESTARTS}", runs.len())
}

fn document(
    findings: &Findings,
    replays: &Replays,
    curve: Option<&Curve>,
    real: Option<&SimToReal>,
    figures: &[FigureFile],
) -> Vec<Block> {
    let figure = |file: &str| {
        figures
            .iter()
            .position(|f| f.file == file)
            .map(Block::Figure)
    };
    let mut doc = Vec::new();
    header(&mut doc, findings);
    claims(&mut doc, findings, replays, real);
    evolutions(&mut doc, findings, &figure);
    generalisation(&mut doc, replays, &figure);
    hand_coded(&mut doc, replays, &figure);
    training_cost(&mut doc, findings);
    ablations(&mut doc, findings);
    several_worlds(&mut doc, findings, replays);
    if let Some(curve) = curve {
        curve::section(curve, &mut doc, figure(curve::FIGURE));
    }
    if let Some(real) = real {
        sim_to_real::section(real, &mut doc, figure(sim_to_real::FIGURE));
    }
    if !findings.online.is_empty() {
        online::section(&findings.online, &mut doc, &figure);
    }
    how_to(&mut doc, &findings.plan);
    doc
}

/// The figure block of a file under `figures/`, if it was made.
type FigureOf<'a> = dyn Fn(&str) -> Option<Block> + 'a;

/// Title, and the command, version, machine and plan it came from.
fn header(doc: &mut Vec<Block>, findings: &Findings) {
    let plan = &findings.plan;
    doc.push(Block::Heading(
        "Reproducing Keymeulen et al. (1998) with gatebot".into(),
    ));
    doc.push(Block::Para(format!(
        "Made by `{}` with gatebot {} (model version {}) on {}, {} threads, in {}{}. \
         {}, at most {} generations per evolution{}{}.",
        command(plan),
        gatebot_core::VERSION,
        gatebot_core::MODEL_VERSION,
        findings.machine,
        findings.threads,
        duration_text(findings.seconds),
        if findings.resumed {
            " (resumed: the runs already finished were reused, and their time is not counted)"
        } else {
            ""
        },
        seeds_text(findings),
        plan.generations,
        if plan.generated_generations == plan.generations {
            String::new()
        } else {
            format!(
                " ({} in the generalisation curve's generated worlds)",
                plan.generated_generations
            )
        },
        if plan.quick {
            " (the --quick smoke test: too few seeds and generations to judge the claims)"
        } else {
            ""
        }
    )));
    doc.push(Block::Para(
        "The GA is the paper's (§6.1) but for one change: selection gives *leg credit*. An \
         individual's score is the paper's fitness (the episode's reaches plus Φ) plus the number \
         of the 64 legs it completes when each is driven on its own from its new position, so the \
         legs after the episode's first hit or loop count too. Every number below about an \
         episode (reaches, steps, outcome) is the paper's episode; the `paper-fitness` ablation \
         selects on the paper's fitness alone."
            .into(),
    ));
}

/// Each claim of the paper beside what was measured.
fn claims(doc: &mut Vec<Block>, findings: &Findings, replays: &Replays, real: Option<&SimToReal>) {
    let convex = findings.runs_of("convex");
    let concave = findings.runs_of(TRAINED_ON);
    doc.push(Block::Subheading("The paper's claims beside ours".into()));
    let hand = |w: &str| {
        replays
            .handcoded
            .iter()
            .find(|(n, _)| n == w)
            .map_or("—".into(), |(_, e)| {
                format!("{}/{RESTARTS} reaches, {}", e.reaches, e.outcome.as_str())
            })
    };
    let complex_legs = replays
        .generalisation
        .iter()
        .find(|(w, _)| w == "complex")
        .and_then(|(_, r)| Spread::of(r.iter().map(|&(_, l)| f64::from(l))));
    let steps_solved = Spread::of(convex.iter().filter(|r| r.solved()).map(|r| r.steps as f64));
    let mut rows = vec![
        vec![
            "Convex world (§7.1): the best controller reaches every target".into(),
            "by generation 200".into(),
            format!(
                "{}; generation {}",
                solved_text(convex),
                spread_text(solved_at(convex))
            ),
        ],
        vec![
            "Concave world (§7.2): 64 targets reached".into(),
            "at generation 285".into(),
            format!(
                "{}; generation {}",
                solved_text(concave),
                spread_text(solved_at(concave))
            ),
        ],
        vec![
            "Steps of the best over the 64 legs (Fig. 8)".into(),
            "normalised to 3015 motions".into(),
            format!("{} (solved convex seeds)", spread_text(steps_solved)),
        ],
        vec![
            "A controller evolved in the concave world, in the unseen complex world \
                 (Fig. 10)"
                .into(),
            "reaches the targets".into(),
            format!(
                "reaches {} of the {RESTARTS} targets leg by leg; over all {} unseen \
                     worlds, {:.1}% leg by leg and {:.1}% in episodes{}",
                spread_text(complex_legs),
                replays.unseen().count(),
                replays.unseen_percent(true),
                replays.unseen_percent(false),
                if replays.several.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; trained in {} worlds at once (beyond the paper, section 7), \
                             {:.1}% leg by leg on the worlds those never saw",
                        replays.several.iter().filter(|(_, t, _)| *t).count(),
                        replays.several_percent(false)
                    )
                }
            ),
        ],
        vec![
            "The 11-row hand-coded controller (Fig. 11)".into(),
            "fails around concave obstacles".into(),
            format!("convex: {}; concave: {}", hand("convex"), hand(TRAINED_ON)),
        ],
        vec![
            "Training cost (§7.1)".into(),
            "10–100× fewer steps than evolved neural networks or rules".into(),
            format!(
                "{} robot steps to reach all 64 in convex; random search with the same \
                     budget: {}",
                spread_text(Spread::of(
                    convex
                        .iter()
                        .filter(|r| r.solved())
                        .map(|r| r.training_steps as f64)
                )),
                random_text(findings, "convex")
            ),
        ],
    ];
    if let Some(real) = real {
        rows.push(vec![
            "The evolved controller downloaded to the robot, in the real world (§7.2)".into(),
            "works, though motors, sensors and obstacles differ".into(),
            sim_to_real::claim(real),
        ]);
    }
    doc.push(table(&["claim", "paper (one run)", "gatebot"], rows));
    doc.push(Block::Para(
        "The paper shows one run of each experiment; here every number is over seeds. A \
         success rate over 10 seeds moves by about ±2 between neighbouring configurations. \
         The sweeps behind the defaults, and what the trajectories say about the runs that \
         fail, are in `docs/model.md` and `docs/experiments.md`."
            .into(),
    ));
}

/// Sections 1 and 2: evolution in `convex` and `concave`, seed by seed, with their figures.
fn evolutions(doc: &mut Vec<Block>, findings: &Findings, figure: &FigureOf) {
    for (n, (name, title, figs)) in [
        (
            "convex",
            "Convex world (§7.1, Figs. 6–8)",
            &["fig6-convex.svg", "fig7-map.svg", "fig8-fitness.svg"][..],
        ),
        (
            TRAINED_ON,
            "Concave world (§7.2, Fig. 9)",
            &["fig9-concave.svg"][..],
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let runs = findings.runs_of(name);
        doc.push(Block::Subheading(format!("{}. {title}", n + 1)));
        doc.push(Block::Para(format!(
            "{}; generation of success {}; steps of the best at the end {}.",
            solved_text(runs),
            spread_text(solved_at(runs)),
            spread_text(Spread::of(runs.iter().map(|r| r.steps as f64)))
        )));
        doc.push(runs_table(runs));
        for f in figs {
            doc.extend(figure(f));
        }
    }
}

/// Section 3: the `concave` controllers in every world.
fn generalisation(doc: &mut Vec<Block>, replays: &Replays, figure: &FigureOf) {
    doc.push(Block::Subheading(
        "3. Generalisation (§7.2, Fig. 10)".into(),
    ));
    doc.push(Block::Para(format!(
        "Every controller evolved in `{TRAINED_ON}` (one per seed, solved or not), replayed \
         with no learning in every world, two ways: the paper's episode, where the first hit or \
         loop ends everything after it, and leg by leg, each of the 64 legs driven on its own \
         from its new position. Over the unseen worlds they reach {:.1}% of the targets leg by \
         leg and {:.1}% in episodes.",
        replays.unseen_percent(true),
        replays.unseen_percent(false)
    )));
    let list = |r: &[(u32, u32)], pick: fn(&(u32, u32)) -> u32| {
        r.iter()
            .map(|x| pick(x).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mean = |r: &[(u32, u32)], pick: fn(&(u32, u32)) -> u32| {
        Spread::of(r.iter().map(|x| f64::from(pick(x)))).map_or(0.0, |s| s.mean)
    };
    doc.push(table(
        &[
            "world",
            "seen in training",
            "leg by leg, per seed",
            "mean",
            "episode reaches, per seed",
            "mean",
        ],
        replays
            .generalisation
            .iter()
            .map(|(w, r)| {
                vec![
                    format!("`{w}`"),
                    if w == TRAINED_ON { "yes" } else { "no" }.into(),
                    list(r, |x| x.1),
                    format!("{:.1}", mean(r, |x| x.1)),
                    list(r, |x| x.0),
                    format!("{:.1}", mean(r, |x| x.0)),
                ]
            })
            .collect(),
    ));
    doc.extend(figure("fig10-complex.svg"));
    input_states(doc, replays);
}

/// Section 3, continued: the legs in unseen worlds beside the input states met in training.
fn input_states(doc: &mut Vec<Block>, replays: &Replays) {
    let trained = Spread::of(replays.trained_states.iter().map(|&n| n as f64));
    let Some(trained) = trained else { return };
    doc.push(Block::Para(format!(
        "Where they fail: in `{TRAINED_ON}` the controllers sense on average {:.0} of the \
         256 input states (between {:.0} and {:.0}). In the unseen worlds, a leg that senses \
         an input state the controller never sensed in training fails {:.0}% of the time, a \
         leg that does not {:.0}%. In a state it never met, a controller does \
         whatever its rows happen to give; the paper foresaw it (§7: \"it is unlikely that the \
         robot will ever experience most of them in the simulation\").",
        trained.mean,
        trained.min,
        trained.max,
        replays.fail_percent(true),
        replays.fail_percent(false),
    )));
    let rows = Spread::of(replays.minimized_rows.iter().map(|&n| n as f64));
    doc.push(Block::Para(format!(
        "Those states are free for any circuit that drives the same training legs. Left free \
         and minimized exactly (fewest rows, then fewest AND fuses, as `gatebot minimize \
         --dont-care unseen` does with the states one episode never senses), the same \
         controllers keep every leg in `{TRAINED_ON}` and \
         need a median of {:.0} rows; on the unseen worlds they reach {:.1}% of the targets leg \
         by leg, against {:.1}% as evolved. {}",
        rows.map_or(0.0, |r| r.median),
        replays.minimized_percent(),
        replays.unseen_percent(true),
        if replays.minimized_percent() > replays.unseen_percent(true) {
            "The compact sum of products generalises better, as the paper argues (§7)."
        } else {
            "Here the compact sum of products does not generalise better."
        }
    )));
    let mean = |u: &[StateUse], f: fn(&StateUse) -> u32| {
        Spread::of(u.iter().map(|x| f64::from(f(x)))).map_or(0.0, |s| s.mean)
    };
    doc.push(table(
        &[
            "unseen world",
            "new input states, mean",
            "failed legs, mean",
            "of which through a new state",
            "reaching legs through a new state, mean",
            "minimized: legs reached, mean",
        ],
        replays
            .state_use
            .iter()
            .zip(&replays.minimized_legs)
            .map(|((w, u), (_, legs))| {
                let legs = Spread::of(legs.iter().map(|&l| f64::from(l)));
                vec![
                    format!("`{w}`"),
                    format!("{:.1}", mean(u, |x| x.new_states as u32)),
                    format!("{:.1}", mean(u, |x| x.failed)),
                    format!("{:.1}", mean(u, |x| x.failed_through_new)),
                    format!("{:.1}", mean(u, |x| x.reached_through_new)),
                    format!("{:.1}", legs.map_or(0.0, |s| s.mean)),
                ]
            })
            .collect(),
    ));
}

/// Section 4: the hand-coded controller in every world.
fn hand_coded(doc: &mut Vec<Block>, replays: &Replays, figure: &FigureOf) {
    doc.push(Block::Subheading(
        "4. The hand-coded controller (Fig. 11)".into(),
    ));
    doc.push(Block::Para(
        "The hand-coded controller of `controllers/handcoded.json` (mutually exclusive rows: \
         avoid when an obstacle is sensed, else turn towards the target) in every world."
            .into(),
    ));
    doc.push(table(
        &["world", "reaches", "steps", "outcome"],
        replays
            .handcoded
            .iter()
            .map(|(w, e)| {
                vec![
                    format!("`{w}`"),
                    format!("{}/{RESTARTS}", e.reaches),
                    e.steps.to_string(),
                    e.outcome.as_str().into(),
                ]
            })
            .collect(),
    ));
    doc.extend(figure("fig11-handcoded.svg"));
}

/// Section 5: robot steps spent in training, and random search on the same budget.
fn training_cost(doc: &mut Vec<Block>, findings: &Findings) {
    doc.push(Block::Subheading(
        "5. Training cost, and random search on the same budget".into(),
    ));
    doc.push(Block::Para(
        "Robot steps simulated in training (every motion of every episode, and of the legs \
         driven for leg credit, of every generation; elites are not simulated again) until the \
         best reached all 64 targets, or in the whole run when it did not. Random search spends \
         the same number of robot steps, per seed, on fresh individuals drawn like the GA's \
         first generation."
            .into(),
    ));
    let mut rows = Vec::new();
    for (world, searches) in &findings.random {
        for (run, search) in findings.runs_of(world).iter().zip(searches) {
            rows.push(vec![
                format!("`{world}`"),
                run.seed.to_string(),
                run.training_steps.to_string(),
                if run.solved() {
                    format!("all {RESTARTS}")
                } else {
                    format!("{}", run.reaches)
                },
                search.evaluations.to_string(),
                search.best_reaches.to_string(),
            ]);
        }
    }
    doc.push(table(
        &[
            "world",
            "seed",
            "GA robot steps",
            "GA reaches",
            "random individuals",
            "random search best reaches",
        ],
        rows,
    ));
}

/// Section 6: the ablations.
fn ablations(doc: &mut Vec<Block>, findings: &Findings) {
    doc.push(Block::Subheading(format!(
        "6. Ablations (in `{}`)",
        reproduce::ABLATION_WORLD
    )));
    doc.push(Block::Para(
        "Each design choice of the paper turned off or changed alone, everything else default; \
         `paper-fitness` drops leg credit, the one change to the paper's GA."
            .into(),
    ));
    doc.push(table(
        &[
            "variant",
            "change",
            "success",
            "generation of success",
            "reaches at the end",
        ],
        findings
            .runs
            .iter()
            .filter(|(e, _)| {
                e.world == reproduce::ABLATION_WORLD && e.also.is_empty() && e.noise == 0.0
            })
            .map(|(e, runs)| ablation_row(e, runs))
            .collect(),
    ));
}

/// Section 7, beyond the paper: training in several worlds at once.
fn several_worlds(doc: &mut Vec<Block>, findings: &Findings, replays: &Replays) {
    let Some(e) = findings.experiment(reproduce::SEVERAL_WORLDS) else {
        return;
    };
    if replays.several.is_empty() {
        return;
    }
    doc.push(Block::Subheading(
        "7. Beyond the paper: training in several worlds".into(),
    ));
    let also: Vec<String> = e.also.iter().map(|w| format!("`{w}`")).collect();
    doc.push(Block::Para(format!(
        "The paper trains in one world. `{}` evolves in `{}` and also in {}: to each \
         individual's score it adds the legs it completes there, each of the 64 driven on its \
         own. It runs all {} generations (it does not stop when `{}` is solved). Its \
         controllers, replayed leg by leg, complete {:.1}% of the targets of the worlds they \
         never saw and {:.1}% of those they trained in. In those same unseen worlds, the `{}` \
         controllers, trained in one world, complete {:.1}%.",
        e.name,
        e.world,
        also.join(", "),
        e.ga.generations,
        e.world,
        replays.several_percent(false),
        replays.several_percent(true),
        TRAINED_ON,
        replays.one_world_percent_where_several_unseen(),
    )));
    doc.push(table(
        &["world", "trained in", "legs reached, per seed", "mean"],
        replays
            .several
            .iter()
            .map(|(w, trained, legs)| {
                let mean = Spread::of(legs.iter().map(|&l| f64::from(l)));
                vec![
                    format!("`{w}`"),
                    if *trained { "yes" } else { "no" }.into(),
                    legs.iter()
                        .map(|l| l.to_string())
                        .collect::<Vec<_>>()
                        .join(" "),
                    format!("{:.1}", mean.map_or(0.0, |s| s.mean)),
                ]
            })
            .collect(),
    ));
}

/// How to make the document again.
fn how_to(doc: &mut Vec<Block>, plan: &Plan) {
    doc.push(Block::Subheading("How to make this again".into()));
    doc.push(Block::Para(format!(
        "`{}` writes `reproduction.json` (every number), `reproduction.md`, \
         `reproduction.html` and `figures/` into its output directory (default \
         `runs/reproduce/`). Every run is kept in `jobs/` as it finishes, so \
         `gatebot reproduce --resume DIR` continues an interrupted reproduction. Results are \
         bit-identical for any thread count.",
        command(plan)
    )));
}

fn ablation_row(e: &Experiment, runs: &[SeedRun]) -> Vec<String> {
    let change = if e.name == TRAINED_ON {
        "none (the defaults, with leg credit)".to_string()
    } else {
        e.what.clone()
    };
    vec![
        format!("`{}`", e.name),
        change,
        solved_text(runs),
        spread_text(solved_at(runs)),
        spread_text(Spread::of(runs.iter().map(|r| f64::from(r.reaches)))),
    ]
}

fn runs_table(runs: &[SeedRun]) -> Block {
    table(
        &[
            "seed",
            "all 64 at generation",
            "reaches",
            "steps",
            "outcome",
            "training robot steps",
        ],
        runs.iter()
            .map(|r| {
                vec![
                    r.seed.to_string(),
                    r.solved_at.map_or("—".into(), |g| g.to_string()),
                    r.reaches.to_string(),
                    r.steps.to_string(),
                    r.outcome.clone(),
                    r.training_steps.to_string(),
                ]
            })
            .collect(),
    )
}

fn random_text(findings: &Findings, world: &str) -> String {
    let Some((_, searches)) = findings.random.iter().find(|(w, _)| w == world) else {
        return "—".into();
    };
    let solved = searches.iter().filter(|s| s.solved_after.is_some()).count();
    format!(
        "{solved}/{} seeds find a controller reaching all {RESTARTS}; best reaches {}",
        searches.len(),
        spread_text(Spread::of(
            searches
                .iter()
                .map(|s: &RandomSearch| f64::from(s.best_reaches))
        ))
    )
}

/// The command that makes this plan (without machine paths).
fn command(plan: &Plan) -> String {
    let mut c = "gatebot reproduce".to_string();
    if plan.quick {
        c.push_str(" --quick");
    } else if plan.seeds.len() as u64 != Plan::DEFAULT_SEEDS {
        c.push_str(&format!(" --seeds {}", plan.seeds.len()));
    }
    if plan.generations != Plan::default_generations(plan.quick) {
        c.push_str(&format!(" --generations {}", plan.generations));
    }
    let every = if plan.quick {
        1
    } else {
        plan.seeds.len() as u64
    };
    if plan.online_seeds != every {
        c.push_str(&format!(" --online-seeds {}", plan.online_seeds));
    }
    c
}

/// `reproduction.json`: the plan, every run (without its per-generation history, which is in
/// `jobs/`), the summaries, the replays and the random searches.
fn summary_json(findings: &Findings, replays: &Replays) -> Value {
    let experiments: Vec<Value> = findings
        .runs
        .iter()
        .map(|(e, runs)| {
            let runs_json: Vec<Value> = runs
                .iter()
                .map(|r| {
                    json!({
                        "seed": r.seed,
                        "solved_at": r.solved_at,
                        "generations": r.generations,
                        "reaches": r.reaches,
                        "steps": r.steps,
                        "outcome": r.outcome,
                        "fitness": r.fitness,
                        "training_steps": r.training_steps,
                        "best": r.best,
                    })
                })
                .collect();
            json!({
                "name": e.name,
                "world": e.world,
                "what": e.what,
                "ga": e.ga,
                "training_noise": e.noise,
                "solved": runs.iter().filter(|r| r.solved()).count(),
                "seeds": runs.len(),
                "solved_at": solved_at(runs),
                "steps": Spread::of(runs.iter().map(|r| r.steps as f64)),
                "reaches": Spread::of(runs.iter().map(|r| f64::from(r.reaches))),
                "training_steps": Spread::of(runs.iter().map(|r| r.training_steps as f64)),
                "runs": runs_json,
            })
        })
        .collect();
    json!({
        "format": "gatebot-reproduction",
        "gatebot_version": gatebot_core::VERSION,
        "model_version": gatebot_core::MODEL_VERSION,
        "plan": findings.plan,
        "machine": findings.machine,
        "threads": findings.threads,
        "seconds": findings.seconds,
        "resumed": findings.resumed,
        "experiments": experiments,
        "random_search": findings.random.iter().map(|(w, s)| json!({"world": w, "runs": s})).collect::<Vec<_>>(),
        "generalisation": {
            "trained_on": TRAINED_ON,
            "worlds": replays.generalisation.iter().map(|(w, r)| json!({
                "world": w,
                "unseen": w != TRAINED_ON,
                "episode_reaches": r.iter().map(|x| x.0).collect::<Vec<_>>(),
                "legs_reached": r.iter().map(|x| x.1).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "unseen_percent_legs": replays.unseen_percent(true),
            "unseen_percent_episodes": replays.unseen_percent(false),
            "input_states": {
                "sensed_in_training": replays.trained_states,
                "worlds": replays.state_use.iter().map(|(w, u)| json!({"world": w, "per_seed": u})).collect::<Vec<_>>(),
                "fail_percent_through_new_states": replays.fail_percent(true),
                "fail_percent_otherwise": replays.fail_percent(false),
            },
            "minimized_beyond_training": {
                "rows": replays.minimized_rows,
                "worlds": replays.minimized_legs.iter().map(|(w, l)| json!({"world": w, "legs_reached": l})).collect::<Vec<_>>(),
                "unseen_percent_legs": replays.minimized_percent(),
            },
        },
        "several_worlds": {
            "experiment": reproduce::SEVERAL_WORLDS,
            "worlds": replays.several.iter().map(|(w, t, l)| json!({
                "world": w,
                "trained_in": t,
                "legs_reached": l,
            })).collect::<Vec<_>>(),
            "unseen_percent_legs": replays.several_percent(false),
            "trained_percent_legs": replays.several_percent(true),
            "one_world_percent_legs_there": replays.one_world_percent_where_several_unseen(),
        },
        "handcoded": replays.handcoded.iter().map(|(w, e)| json!({
            "world": w,
            "reaches": e.reaches,
            "steps": e.steps,
            "outcome": e.outcome.as_str(),
        })).collect::<Vec<_>>(),
    })
}
