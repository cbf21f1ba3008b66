//! The write-up's opening: its title, the command, version, machine and plan it came from, and
//! each claim of the paper beside what gatebot measured.

use gatebot_core::experiments::plan::{Findings, TRAINED_ON, solved_at};
use gatebot_core::experiments::replays::Replays;
use gatebot_core::experiments::reproduce::Spread;
use gatebot_core::experiments::sim_to_real::SimToReal;
use gatebot_core::sim::world::RESTARTS;

use crate::document::{Block, table};

use super::how_to::command;
use super::sim_to_real;
use super::text::{duration_text, seeds_text, solved_text, spread_text};
use super::training_cost::random_text;

/// Title, and the command, version, machine and plan it came from.
pub(super) fn header(doc: &mut Vec<Block>, findings: &Findings) {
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
pub(super) fn claims(
    doc: &mut Vec<Block>,
    findings: &Findings,
    replays: &Replays,
    real: Option<&SimToReal>,
) {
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
