//! Section 10 of the write-up of `gatebot reproduce`, the paper's outlook (§7.2, Conclusion):
//! on-line evolution in the real world, model-based (in the map the robot learns) against
//! model-free (every individual on the real robot), in `concave`, without a fault and with
//! each kind of fault, from a random controller and from the generalist prior, a run per
//! seed: how many succeeded, the real motions to 64 legs in a row (to recover and to adapt,
//! after a fault), the ratio of the medians, and the figures of the median runs (the learned
//! map beside the true world; the real legs over time with the fault).

use gatebot_core::experiments::online::{self, Bound, Configuration, OnlineDef};
use gatebot_core::experiments::reproduce::Spread;
use gatebot_core::learn::online::Agreement;
use gatebot_core::learn::online::{Mode, Record};
use gatebot_core::sim::fault::sensor_list;
use gatebot_core::sim::task::Task;
use serde_json::{Value, json};

use crate::document::{Block, FigureFile, table};
use crate::online::{LearnedMapFigure, TrialsFigure, weak_motor_json};

/// The learned map's figure under `figures/`.
pub const MAP_FIGURE: &str = "online-learned-map.svg";
/// The real legs' figure of the blinded runs under `figures/`.
pub const LEGS_FIGURE: &str = "online-legs.svg";

/// "12,345" or "≥ 12,345"; "—" for none.
fn bound_text(b: Option<Bound>) -> String {
    match b {
        None => "—".into(),
        Some(Bound::Exact(v)) => count(v),
        Some(Bound::Above(v)) => format!("≥ {}", count(v)),
    }
}

/// A count with thousands separated.
fn count(v: f64) -> String {
    let digits = format!("{:.0}", v.round());
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The run of `c` whose real motions are the median's (the lower of the two middle ones).
fn median_run<'a>(c: &Configuration<'a>) -> Option<&'a (OnlineDef, Record)> {
    let motions = c.motions();
    let mut order: Vec<usize> = (0..motions.len()).collect();
    order.sort_by_key(|&i| (!motions[i].1, motions[i].0));
    order.get((order.len().max(1) - 1) / 2).map(|&i| c.runs[i])
}

/// The ratio of model-free's median real motions to model-based's, if both were run: exact,
/// or at least, when model-free's median is a bound; none when model-based's is.
pub fn ratio(configurations: &[Configuration]) -> Option<Bound> {
    let median = |name: &str| {
        configurations
            .iter()
            .find(|c| c.name == name)
            .and_then(|c| online::quantile(&c.motions(), 0.5))
    };
    match (median("model-based-none")?, median("model-free-none")?) {
        (Bound::Exact(based), Bound::Exact(free)) => Some(Bound::Exact(free / based)),
        (Bound::Exact(based), Bound::Above(free)) => Some(Bound::Above(free / based)),
        (Bound::Above(_), _) => None,
    }
}

/// The section's figures: the median model-based run's learned map in `task`'s world, and the
/// median blinded run's real legs.
pub fn figures(runs: &[(OnlineDef, Record)], task: &Task) -> Vec<FigureFile> {
    let configurations = online::configurations(runs);
    let find = |name: &str| configurations.iter().find(|c| c.name == name);
    let mut figures = Vec::new();
    if let Some((def, record)) = find("model-based-none").and_then(median_run) {
        figures.push(FigureFile {
            file: MAP_FIGURE.into(),
            caption: format!(
                "What the robot learned on-line in `{}` (model-based, seed {}, the median run): \
                 the true world and the real path of its last legs (left), the cells its own \
                 readings found occupied, the target where it believes it is and its path as \
                 its odometry gave it (right).",
                online::WORLD,
                def.seed
            ),
            svg: crate::svg(&LearnedMapFigure { task, run: record }),
        });
    }
    if let Some((def, record)) = find("model-based-blind").and_then(median_run) {
        figures.push(FigureFile {
            file: LEGS_FIGURE.into(),
            caption: format!(
                "The real legs of the median blinded run (model-based, seed {}, `{}`): the \
                 motions of each leg, coloured by how it ended, the fault's onset marked and a \
                 tick for each download.",
                def.seed,
                def.fault.as_deref().unwrap_or_default()
            ),
            svg: crate::svg(&TrialsFigure { run: record }),
        });
    }
    figures
}

/// What a configuration is, for the table.
fn what(c: &Configuration) -> String {
    let (def, _) = c.runs[0];
    let what = match &def.fault {
        None => def.mode.as_str().into(),
        Some(f) => format!("{}, `{f}`", def.mode.as_str()),
    };
    if def.prior.is_some() {
        format!("{what}, from the prior")
    } else {
        what
    }
}

/// The median and quartiles of `motions`, or the one run's.
fn quartiles_text(motions: &[(u64, bool)]) -> String {
    let q = |p| online::quantile(motions, p);
    match motions.len() {
        0 => "—".into(),
        1 => bound_text(q(0.5)),
        _ => format!(
            "{} ({} – {})",
            bound_text(q(0.5)),
            bound_text(q(0.25)),
            bound_text(q(0.75))
        ),
    }
}

/// For a sensor fault: in how many runs the failed sensors, and only they, were found, and in
/// how many the final controller ignores them; otherwise in how many a sensor was found
/// failed (wrongly) and a motor weak.
fn diagnosis_text(c: &Configuration) -> (String, String) {
    let n = c.runs.len();
    let count =
        |f: &dyn Fn(&OnlineDef, &Record) -> bool| c.runs.iter().filter(|(d, r)| f(d, r)).count();
    if count(&|_, r| r.ignores_failed.is_none()) > 0 {
        let wrong = count(&|_, r| r.diagnosed.is_some());
        let mut found = if wrong == 0 {
            "none found failed".into()
        } else {
            format!("{wrong} of {n} found one failed")
        };
        let weak = count(&|_, r| r.weak_motor.is_some());
        if weak > 0 {
            found += &format!("; {weak} of {n} found a motor weak");
        }
        return (found, "—".into());
    }
    let right = count(&|d, r| {
        let mask = d
            .fault
            .as_deref()
            .and_then(|f| gatebot_core::sim::fault::Fault::parse(f).ok())
            .map_or(0, |f| f.sensors());
        r.diagnosed.is_some_and(|(found, _)| found == mask)
    });
    let ignores = count(&|_, r| r.ignores_failed == Some(true));
    (
        format!("{right} of {n} found exactly the failed"),
        format!("{ignores} of {n}"),
    )
}

/// Section 10: what was run, the table, the ratio and the figures.
pub fn section(
    runs: &[(OnlineDef, Record)],
    doc: &mut Vec<Block>,
    figure: &dyn Fn(&str) -> Option<Block>,
) {
    let configurations = online::configurations(runs);
    doc.push(Block::Subheading(
        "10. The paper's outlook: on-line evolution in the real world, with faults (§7.2)".into(),
    ));
    let based = runs.first().map(|(d, _)| d.params);
    doc.push(Block::Para(format!(
        "The paper ends on evolution \"in an internal model of the environment learned during \
         the robot's interaction with the environment\", which also copes with failures of the \
         robot itself. Here the robot acts in reality (`gatebot-reality`, noise 1) in `{}` \
         from a random controller (or, with a fault, from the prior: the best of `{}`'s \
         first seed), leg after leg from the 64 new positions, until it completes 64 legs in a \
         row (after a fault: 64 that all start after it). Model-based: it maps \
         the world from its own readings and odometry and, after each leg it fails, evolves \
         in the exact simulator on that map ({} generations at most) and downloads the best; \
         at most {} real legs. Model-free: every individual of the same GA drives its 64 legs \
         on the real robot. Real motions are the paper's \"interactions\": to 64 legs in a \
         row, or with a fault from its onset to the recovery (to adapt: to the download that \
         then completed them); a run that did not succeed \
         counts as at least what it drove and ranks above every run that did (a \"≥\"). The \
         learned map is scored where the robot has been: the share of its occupied cells within \
         10 cm of a true edge, and of the true edges within its sensors' reach of its path, the \
         share with an occupied cell within 10 cm. \
         `docs/online.md` has the method.",
        online::WORLD,
        gatebot_core::experiments::plan::PRIOR,
        based.map_or(0, |p| p.generations_per_update),
        based.map_or(0, |p| p.max_legs),
    )));
    let mut rows = Vec::new();
    for c in &configurations {
        let legs: Vec<(u64, bool)> = c
            .runs
            .iter()
            .map(|(_, r)| (r.real_legs(), r.succeeded))
            .collect();
        let steps: Vec<(u64, bool)> = c
            .runs
            .iter()
            .filter(|(d, _)| d.mode == Mode::ModelBased)
            .map(|(_, r)| (r.model_robot_steps / r.real_motions.max(1), true))
            .collect();
        let (found, ignores) = diagnosis_text(c);
        let agreement: Vec<_> = c
            .runs
            .iter()
            .filter_map(|(_, r)| r.map.as_ref().map(|m| m.agreement))
            .collect();
        let share = |of: fn(&Agreement) -> f64| {
            Spread::of(agreement.iter().map(|a| 100.0 * of(a))).map(|s| s.median)
        };
        let map_text = match (share(|a| a.precision), share(|a| a.recall)) {
            (Some(p), Some(r)) => format!("{p:.0}% / {r:.0}%"),
            _ => "—".into(),
        };
        rows.push(vec![
            what(c),
            format!("{} of {}", c.succeeded(), c.runs.len()),
            quartiles_text(&c.motions()),
            quartiles_text(&c.motions_to_adapt()),
            bound_text(online::quantile(&legs, 0.5)),
            bound_text(online::quantile(&steps, 0.5)),
            map_text,
            found,
            ignores,
        ]);
    }
    doc.push(table(
        &[
            "on-line",
            "succeeded",
            "real motions: median (quartiles)",
            "after a fault, real motions to adapt",
            "real legs, median",
            "model steps per real motion, median",
            "learned map: cells on a true edge / true edges seen and mapped, median",
            "sensors found failed",
            "final controller ignores them",
        ],
        rows,
    ));
    doc.push(Block::Para(match ratio(&configurations) {
        Some(r) => format!(
            "Model-free needs {}× the real motions of model-based (the ratio of the medians; \
             the paper's family reports about 250×).",
            bound_text(Some(r))
        ),
        None => "The ratio of the medians is not known: model-based's median run did not \
                 succeed."
            .into(),
    }));
    doc.extend(figure(MAP_FIGURE));
    doc.extend(figure(LEGS_FIGURE));
}

/// The section in `reproduction.json`: every run's numbers, per configuration, and the ratio.
pub fn json(runs: &[(OnlineDef, Record)]) -> Value {
    let configurations = online::configurations(runs);
    let bound = |b: Option<Bound>| {
        b.map(|b| {
            json!({
                "value": b.value(),
                "at_least": matches!(b, Bound::Above(_)),
            })
        })
    };
    json!({
        "world": online::WORLD,
        "configurations": configurations.iter().map(|c| {
            let motions = c.motions();
            let adapt = c.motions_to_adapt();
            json!({
                "configuration": c.name,
                "mode": c.runs[0].0.mode.as_str(),
                "fault": c.runs[0].0.fault,
                "from_prior": c.runs[0].0.prior.is_some(),
                "succeeded": c.succeeded(),
                "median_real_motions": bound(online::quantile(&motions, 0.5)),
                "q1_real_motions": bound(online::quantile(&motions, 0.25)),
                "q3_real_motions": bound(online::quantile(&motions, 0.75)),
                "median_real_motions_to_adapt": bound(online::quantile(&adapt, 0.5)),
                "q1_real_motions_to_adapt": bound(online::quantile(&adapt, 0.25)),
                "q3_real_motions_to_adapt": bound(online::quantile(&adapt, 0.75)),
                "runs": c.runs.iter().zip(&motions).map(|((d, r), &(m, ok))| json!({
                    "seed": d.seed,
                    "succeeded": ok,
                    "real_motions": m,
                    "real_motions_to_adapt": r.real_motions_to_adapt,
                    "real_legs": r.real_legs(),
                    "real_hits": r.real_hits,
                    "model_robot_steps": r.model_robot_steps,
                    "diagnosed": r.diagnosed.map(|(mask, _)| sensor_list(mask)),
                    "weak_motor": weak_motor_json(r.weak_motor),
                    "ignores_failed": r.ignores_failed,
                    "map_agreement": r.map.as_ref().map(|m| json!({
                        "precision": m.agreement.precision,
                        "recall": m.agreement.recall,
                    })),
                })).collect::<Vec<_>>(),
            })
        }).collect::<Vec<_>>(),
        "ratio_model_free_to_model_based": bound(ratio(&configurations)),
    })
}
