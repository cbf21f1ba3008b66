//! Section 9 of the write-up of `gatebot reproduce`, beyond the paper: sim-to-real transfer
//! (§7.2, Fig. 10 "real environment"). The controllers evolved in `concave` and in generated
//! worlds, without and with training noise, replayed in reality (`gatebot-reality`) at each
//! noise level: the transfer ratio per controller, pooled over worlds, with its spread over
//! seeds; and the median `concave` controller's episode in `complex` in both models.

use gatebot_core::experiments::plan::TRAINED_ON;
use gatebot_core::experiments::reproduce::Spread;
use gatebot_core::experiments::sim_to_real::{DEFAULT_LEVEL, FIGURE_WORLD, SimToReal};
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world;
use serde_json::{Value, json};

use crate::TransferFigure;
use crate::document::{Block, FigureFile, table};

/// The figure's file under `figures/`.
pub const FIGURE: &str = "fig10-real.svg";

/// A column of the table: its name and which worlds it pools.
type Column = (&'static str, fn(&str) -> bool);

/// The columns of the table.
fn columns() -> [Column; 4] {
    [
        (TRAINED_ON, |w| w == TRAINED_ON),
        (FIGURE_WORLD, |w| w == FIGURE_WORLD),
        ("test worlds", |w| world::TEST.iter().any(|(n, _)| *n == w)),
        ("all", |_| true),
    ]
}

/// "0.93" for one seed, "0.93 (0.88–0.97)" for more: the median and quartiles; "—" for none.
fn ratio_text(ratios: &[f64]) -> String {
    match Spread::of(ratios.iter().copied()) {
        None => "—".into(),
        Some(s) if s.n == 1 => format!("{:.2}", s.median),
        Some(s) => format!("{:.2} ({:.2}–{:.2})", s.median, s.q1, s.q3),
    }
}

/// The figure: the median `concave` controller in `complex`, exact beside reality.
pub fn figure(s: &SimToReal, task: &Task) -> Option<FigureFile> {
    let e = s.figure.as_ref()?;
    let names = [
        format!("{} seed {}, exact simulator", e.experiment, e.seed),
        format!("reality (noise {}, seed {})", e.level, e.reality_seed),
    ];
    let figure = TransferFigure::new(task, &e.exact, &e.real, [&names[0], &names[1]]);
    Some(FigureFile {
        file: FIGURE.into(),
        caption: format!(
            "Fig. 10 in \"the real environment\": the `{}` controller of median transfer (seed \
             {}) in `{}`, in the exact simulator (left) and in reality at noise {} (right; \
             reality moved the obstacles a little each leg, the figure draws them as the world \
             file has them).",
            e.experiment, e.seed, e.world, e.level
        ),
        svg: crate::svg(&figure),
    })
}

/// Section 9: what reality is, the ratios per experiment and level, and the figure.
pub fn section(s: &SimToReal, doc: &mut Vec<Block>, figure: Option<Block>) {
    doc.push(Block::Subheading(
        "9. Beyond the paper: from the simulator to the real world (§7.2)".into(),
    ));
    doc.push(Block::Para(format!(
        "The paper downloads its best controller to the robot and finds that it still works, \
         though the real world differs in its motors, its sensors and its obstacles. Here the \
         real world is `gatebot-reality` (`docs/reality.md`): the robot a rapier2d rigid body \
         on lagging, noisy wheels, IR cones with thresholds that vary from sensor to sensor, a \
         noisy camera, and every obstacle moved and turned a little each leg; at noise 0 only \
         the physics differs, 1 is the default envelope, 2 double. Each controller drives the \
         64 legs of {} worlds in the exact simulator and in reality from {} of reality's seeds \
         per level. The transfer ratio is reality's legs ÷ the exact simulator's, pooled over \
         the worlds of a column; a cell gives its median over the seeds (quartiles). A ratio \
         above 1 is a controller that completes more legs in reality than in the simulator: \
         the noise frees it from loops the exact simulator repeats. The legs are means over \
         the seeds and worlds, of 64. \
         Controllers trained with noise (`gatebot evolve --train-noise 1`) were evolved in the \
         exact simulator with a pose, turn and obstacle noise of about reality's default.",
        s.worlds.len(),
        s.reality_seeds.len()
    )));
    let mut header = vec!["controllers", "seeds", "reality noise"];
    header.extend(columns().iter().map(|(name, _)| *name));
    header.push("legs per world: exact → reality");
    header.push("lost legs: hit / stuck, per world");
    let mut rows = Vec::new();
    for g in &s.groups {
        for (l, level) in s.levels.iter().enumerate() {
            let mut row = vec![
                format!("`{}`: {}", g.experiment, g.what),
                g.seeds.len().to_string(),
                level.to_string(),
            ];
            row.extend(
                columns()
                    .iter()
                    .map(|(_, keep)| ratio_text(&g.ratios(l, keep))),
            );
            let (exact, real) = g.mean_legs(l);
            row.push(format!("{exact:.1} → {real:.1}"));
            let (hits, stuck) = g.lost(l);
            row.push(format!("{hits:.1} / {stuck:.1}"));
            rows.push(row);
        }
    }
    doc.push(table(&header, rows));
    doc.extend(figure);
}

/// The section in `reproduction.json`: per experiment, level and seed, the legs per world.
pub fn json(s: &SimToReal) -> Value {
    json!({
        "worlds": s.worlds,
        "levels": s.levels,
        "reality_seeds": s.reality_seeds,
        "experiments": s.groups.iter().map(|g| json!({
            "experiment": g.experiment,
            "training_noise": g.training_noise,
            "seeds": g.seeds,
            "levels": s.levels.iter().enumerate().map(|(l, level)| json!({
                "level": level,
                "ratio": g.ratios(l, |_| true),
                "ratio_by_column": columns().iter().map(|(name, keep)| json!({
                    "worlds": name,
                    "ratio": g.ratios(l, keep),
                })).collect::<Vec<_>>(),
                "legs": g.transfers[l].iter().map(|per_world| per_world.iter().map(|t| json!({
                    "world": t.world,
                    "exact": t.exact.reached,
                    "real": t.real.iter().map(|(_, legs)| legs.reached).collect::<Vec<_>>(),
                    "real_hits": t.real.iter().map(|(_, legs)| legs.hits).collect::<Vec<_>>(),
                })).collect::<Vec<_>>()).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "figure": s.figure.as_ref().map(|e| json!({
            "experiment": e.experiment,
            "seed": e.seed,
            "world": e.world,
            "level": e.level,
            "reality_seed": e.reality_seed,
        })),
    })
}

/// The claims table's cell: each experiment's ratio at the default level over every world.
pub fn claim(s: &SimToReal) -> String {
    let parts: Vec<String> = s
        .groups
        .iter()
        .map(|g| {
            let ratios = s
                .level_index(DEFAULT_LEVEL)
                .map_or(Vec::new(), |l| g.ratios(l, |_| true));
            format!("`{}` {}", g.experiment, ratio_text(&ratios))
        })
        .collect();
    format!(
        "transfer ratio (legs in reality ÷ in the simulator) at reality's default noise, over \
         {} worlds, median (quartiles) over seeds: {} (section 9)",
        s.worlds.len(),
        parts.join("; ")
    )
}
