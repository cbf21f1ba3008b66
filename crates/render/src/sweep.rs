//! The results of a parameter sweep (`gatebot sweep`): `sweep.csv`, one row a run with its
//! parameters and what it found; `sweep.json`, the same for scripts; and one figure per swept
//! parameter — the share of the 64 targets the best reaches at the end, one dot a run and the
//! mean joined, against the parameter's values (the other parameters, worlds and seeds pooled).

use gatebot_core::experiments::reproduce::SeedRun;
use gatebot_core::experiments::sweep::{Grid, SweepDef};
use gatebot_core::sim::world::RESTARTS;
use serde_json::{Value, json};

use crate::document::FigureFile;
use crate::text::plural;
use crate::{CurveFigure, CurvePoint, RenderError};

/// `sweep.csv`: a header, then one row a run, in the plan's order.
pub fn csv(grid: &Grid, runs: &[(SweepDef, SeedRun)]) -> String {
    let mut header = vec!["job".to_string(), "world".into(), "seed".into()];
    header.extend(grid.axes.iter().map(|a| a.name.clone()));
    header.extend(
        [
            "solved_at",
            "generations",
            "reaches",
            "steps",
            "outcome",
            "fitness",
            "training_steps",
        ]
        .map(String::from),
    );
    let mut text = header.join(",");
    text.push('\n');
    for (k, (def, run)) in runs.iter().enumerate() {
        let mut row = vec![k.to_string(), def.world.clone(), def.seed.to_string()];
        row.extend(def.values.iter().map(|(_, v)| csv_field(plain(v))));
        row.extend([
            run.solved_at.map_or(String::new(), |g| g.to_string()),
            run.generations.to_string(),
            run.reaches.to_string(),
            run.steps.to_string(),
            run.outcome.clone(),
            run.fitness.to_string(),
            run.training_steps.to_string(),
        ]);
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

/// A value as its TOML text gives it, a string without its quotes: `"paper"` is `paper`.
fn plain(value: &str) -> &str {
    value
        .strip_prefix('"')
        .and_then(|v| v.strip_suffix('"'))
        .unwrap_or(value)
}

/// A value as a CSV field: quoted, with quotes doubled, when it holds a comma or a quote.
fn csv_field(value: &str) -> String {
    if value.contains([',', '"']) {
        format!("\"{}\"", value.replace('"', "\"\""))
    } else {
        value.to_string()
    }
}

/// `sweep.json`: the grid and every run.
pub fn json(grid: &Grid, runs: &[(SweepDef, SeedRun)]) -> String {
    let value: Value = json!({
        "format": "gatebot-sweep",
        "gatebot_version": gatebot_core::VERSION,
        "model_version": gatebot_core::MODEL_VERSION,
        "grid": grid,
        "runs": runs.iter().map(|(def, run)| json!({
            "world": def.world,
            "seed": def.seed,
            "values": def.values.iter().map(|(n, v)| json!({"name": n, "value": v})).collect::<Vec<_>>(),
            "solved_at": run.solved_at,
            "generations": run.generations,
            "reaches": run.reaches,
            "steps": run.steps,
            "outcome": run.outcome,
            "fitness": run.fitness,
            "training_steps": run.training_steps,
            "best": run.best,
        })).collect::<Vec<_>>(),
    });
    let mut text = serde_json::to_string_pretty(&value).expect("JSON values print");
    text.push('\n');
    text
}

/// One figure per swept parameter, named `sweep-AXIS.svg`.
pub fn figures(grid: &Grid, runs: &[(SweepDef, SeedRun)]) -> Vec<FigureFile> {
    curves(grid, runs)
        .into_iter()
        .map(|(name, figure)| FigureFile {
            file: format!("sweep-{name}.svg"),
            caption: format!(
                "The share of the {RESTARTS} targets the best individual reaches at the end, \
                 per run (dots) and their mean, for each value of `{name}`; the other \
                 parameters, the worlds and the seeds pooled."
            ),
            svg: crate::svg(&figure),
        })
        .collect()
}

/// The [`figures`] as PNG files, named `sweep-AXIS.png`: a name and the bytes each.
pub fn pngs(
    grid: &Grid,
    runs: &[(SweepDef, SeedRun)],
) -> Result<Vec<(String, Vec<u8>)>, RenderError> {
    curves(grid, runs)
        .into_iter()
        .map(|(name, figure)| Ok((format!("sweep-{name}.png"), crate::png(&figure)?)))
        .collect()
}

/// The line `gatebot sweep` ends with: the runs, how many reached every target, and what it
/// wrote into `out`, with `figures` figures (each as SVG and PNG).
pub fn done_line(runs: &[(SweepDef, SeedRun)], out: &str, figures: usize) -> String {
    let solved = runs.iter().filter(|(_, r)| r.solved()).count();
    format!(
        "{}, {solved} reaching all {RESTARTS} targets. Wrote {out}/: sweep.csv, sweep.json, \
         jobs/ and {} (SVG and PNG) in figures/.",
        plural(runs.len() as u64, "run"),
        plural(figures as u64, "figure"),
    )
}

/// Each swept parameter's name and its figure.
fn curves(grid: &Grid, runs: &[(SweepDef, SeedRun)]) -> Vec<(String, CurveFigure)> {
    grid.axes
        .iter()
        .enumerate()
        .map(|(a, axis)| {
            let points = axis
                .values
                .iter()
                .enumerate()
                .map(|(v, value)| CurvePoint {
                    label: plain(value).to_string(),
                    values: runs
                        .iter()
                        .filter(|(def, _)| def.point[a] == v)
                        .map(|(_, run)| percent(run))
                        .collect(),
                })
                .collect();
            let figure = CurveFigure {
                title: format!("Sweep of {}", axis.name),
                points,
                references: Vec::new(),
                x_label: axis.name.clone(),
                y_label: format!("targets the best reaches at the end, of {RESTARTS}"),
            };
            (axis.name.clone(), figure)
        })
        .collect()
}

/// The share of the targets `run`'s best reaches, in percent.
fn percent(run: &SeedRun) -> f64 {
    f64::from(run.reaches) / RESTARTS as f64 * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_csv_has_a_row_a_run_and_a_column_an_axis() {
        let grid = Grid::from_toml(
            "seeds = 1\nworlds = [\"convex\"]\ngenerations = 1\n[ga]\npopulation = [10, 12]\n",
        )
        .unwrap();
        let runs: Vec<(SweepDef, SeedRun)> = grid
            .jobs()
            .unwrap()
            .into_iter()
            .map(|d| {
                let run = d.run(|_| {}).unwrap();
                (d, run)
            })
            .collect();
        let text = csv(&grid, &runs);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].starts_with("job,world,seed,ga.population,solved_at"));
        assert!(lines[2].starts_with("1,convex,1,12,"), "{}", lines[2]);
        let figures = figures(&grid, &runs);
        assert_eq!(figures.len(), 1);
        assert_eq!(figures[0].file, "sweep-ga.population.svg");
        assert!(figures[0].svg.contains("ga.population"));
        let pngs = pngs(&grid, &runs).unwrap();
        assert_eq!(pngs.len(), 1);
        assert_eq!(pngs[0].0, "sweep-ga.population.png");
        assert!(pngs[0].1.starts_with(b"\x89PNG"));
        let line = done_line(&runs, "out", figures.len());
        assert!(line.starts_with("2 runs, "), "{line}");
        assert!(
            line.ends_with("jobs/ and 1 figure (SVG and PNG) in figures/."),
            "{line}"
        );
        assert!(done_line(&runs[..1], "out", 2).starts_with("1 run, "));
        assert_eq!(csv_field("a,\"b\""), "\"a,\"\"b\"\"\"");
        assert_eq!(plain("\"paper\""), "paper");
        assert_eq!(plain("0.3"), "0.3");
    }
}
