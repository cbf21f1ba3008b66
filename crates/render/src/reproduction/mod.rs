//! The write-up of `gatebot reproduce`: `reproduction.json` (every number), and the same
//! tables and figures as `reproduction.md` and a self-contained `reproduction.html`, each
//! claim of the paper beside what gatebot measured over the seeds.
//!
//! The document is built once as a list of blocks (headings, paragraphs, tables, figures) and
//! then printed as Markdown and as HTML, so the two never disagree.
//!
//! Each section has its file: the opening and the claims (`claims`), sections 1 to 7
//! (`evolutions`, `generalisation`, `hand_coded`, `training_cost`, `ablations`,
//! `several_worlds`), 8 to 10 (`curve`, `sim_to_real`, `online`) and how to make it again
//! (`how_to`); beside them the paper's figures (`figures`), `reproduction.json` (`summary`)
//! and how numbers are written (`text`).

use gatebot_core::experiments::online::WORLD as ONLINE_WORLD;
use gatebot_core::experiments::plan::{Findings, TRAINED_ON, solved_at};
use gatebot_core::experiments::replays::{Curve, ReplayError, Replays};
use gatebot_core::experiments::sim_to_real::{FIGURE_WORLD, SimToReal};

use crate::document::{self, Block, FigureFile};

mod ablations;
mod claims;
mod curve;
mod evolutions;
mod figures;
mod generalisation;
mod hand_coded;
mod how_to;
mod online;
mod several_worlds;
mod sim_to_real;
mod summary;
mod text;
mod training_cost;

use ablations::ablations;
use claims::{claims, header};
use evolutions::evolutions;
use figures::figures;
use generalisation::generalisation;
use hand_coded::hand_coded;
use how_to::how_to;
use several_worlds::several_worlds;
use summary::summary_json;
use text::{count_text, solved_text};
use training_cost::training_cost;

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
pub(super) type FigureOf<'a> = dyn Fn(&str) -> Option<Block> + 'a;
