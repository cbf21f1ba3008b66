//! `reproduction.json`, the write-up's every number: the plan, the runs, the summaries, the
//! replays and the random searches.

use gatebot_core::experiments::plan::{Findings, TRAINED_ON, solved_at};
use gatebot_core::experiments::replays::Replays;
use gatebot_core::experiments::reproduce::{self, Spread};
use serde_json::{Value, json};

/// `reproduction.json`: the plan, every run (without its per-generation history, which is in
/// `jobs/`), the summaries, the replays and the random searches.
pub(super) fn summary_json(findings: &Findings, replays: &Replays) -> Value {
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
