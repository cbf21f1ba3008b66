//! The paper's figures remade for the write-up (Figs. 6–11): the median seeds' controllers in
//! `convex`, `concave` and `complex`, and the hand-coded controller.

use gatebot_core::ehw::handcoded;
use gatebot_core::experiments::plan::{Findings, TRAINED_ON};
use gatebot_core::experiments::replays::ReplayError;
use gatebot_core::experiments::reproduce;
use gatebot_core::sim::task::{Controller, Task, Trajectory};

use crate::document::FigureFile;

/// The paper's figures remade from the median seeds (see [`reproduce::median_run`]).
pub(super) fn figures(findings: &Findings) -> Result<Vec<FigureFile>, ReplayError> {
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
