//! Draws every figure for the built-in worlds with the hand-coded controller, and a short
//! evolution on `convex`, into a directory:
//! `cargo run -p gatebot-render --example gallery DIR [WORLD.toml ...]`.

use std::path::PathBuf;

use gatebot_core::ehw::handcoded;
use gatebot_core::learn::evolve::Evolution;
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::{Controller, Task, Trajectory};
use gatebot_core::sim::world::World;
use gatebot_render::{Report, config_pairs};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "gallery".into()));
    std::fs::create_dir_all(&dir)?;
    let model = ModelParams::default();
    let controller = Controller::from_pla(&handcoded::pla())?;
    let extra: Vec<String> = std::env::args().skip(2).collect();
    let mut worlds = Vec::new();
    for name in ["convex", "concave", "complex"] {
        worlds.push(World::builtin(name, &model)?);
    }
    for path in &extra {
        let stem = std::path::Path::new(path)
            .file_stem()
            .unwrap()
            .to_string_lossy();
        worlds.push(World::from_toml(
            &std::fs::read_to_string(path)?,
            &stem,
            &model,
        )?);
    }
    for world in worlds {
        let name = world.name.clone();
        let name = name.as_str();
        let task = Task::new(world, model)?;
        let mut trajectory = Trajectory::default();
        let e = task.run(&controller, &mut trajectory);
        println!(
            "{name}: {} reaches, {} steps, {}",
            e.reaches,
            e.steps,
            e.outcome.as_str()
        );
        std::fs::write(
            dir.join(format!("{name}-trajectory.svg")),
            gatebot_render::trajectory_svg(&task, &trajectory, "handcoded"),
        )?;
        std::fs::write(
            dir.join(format!("{name}-trajectory.png")),
            gatebot_render::trajectory_png(&task, &trajectory, "handcoded")?,
        )?;
    }
    std::fs::write(
        dir.join("map.svg"),
        gatebot_render::map_svg(controller.table()),
    )?;
    std::fs::write(
        dir.join("map.png"),
        gatebot_render::map_png(controller.table())?,
    )?;
    std::fs::write(
        dir.join("map@4x.png"),
        gatebot_render::png_scaled(&gatebot_render::MapFigure::new(controller.table()), 4.0)?,
    )?;
    std::fs::write(
        dir.join("table.svg"),
        gatebot_render::table_svg(controller.table(), None),
    )?;
    std::fs::write(
        dir.join("table.png"),
        gatebot_render::table_png(controller.table(), None)?,
    )?;

    let generations: u32 = std::env::var("GENERATIONS")
        .ok()
        .and_then(|g| g.parse().ok())
        .unwrap_or(30);
    let world = World::builtin("convex", &model)?;
    let task = Task::new(world, model)?;
    let ga = GaParams {
        generations,
        ..GaParams::default()
    };
    let evolution = Evolution::new(task.clone(), ga, 1)?;
    let state = evolution.run(|_| {});
    std::fs::write(dir.join("generations.csv"), state.generations_csv())?;
    std::fs::write(
        dir.join("fitness.svg"),
        gatebot_render::evolution_svg(&state.history),
    )?;
    std::fs::write(
        dir.join("fitness.png"),
        gatebot_render::evolution_png(&state.history)?,
    )?;
    let best = Controller::from_pla(&state.best.0)?;
    let mut trajectory = Trajectory::default();
    let e = task.run(&best, &mut trajectory);
    println!(
        "evolved: {} reaches, {} steps, {}",
        e.reaches,
        e.steps,
        e.outcome.as_str()
    );
    std::fs::write(
        dir.join("best-trajectory.png"),
        gatebot_render::trajectory_png(&task, &trajectory, "best")?,
    )?;
    std::fs::write(
        dir.join("best-map.png"),
        gatebot_render::map_png(best.table())?,
    )?;
    let mut report = Report::new(&task, &trajectory, "best", best.table());
    report.history = &state.history;
    report.seed = Some(1);
    report.config = config_pairs(&serde_json::json!({
        "world": "convex", "seed": 1, "ga": { "generations": generations, "population": 20 }
    }));
    std::fs::write(
        dir.join("report.html"),
        gatebot_render::report_html(&report),
    )?;
    Ok(())
}
