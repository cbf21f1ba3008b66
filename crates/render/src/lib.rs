//! # gatebot-render
//!
//! The pictures and the reports of gatebot, after the figures of Keymeulen et al., *Robot
//! Learning using Gate-Level Evolvable Hardware* (EWLR-6, 1998):
//!
//! | figure | paper | module |
//! |---|---|---|
//! | [`TrajectoryFigure`] | Figs. 6, 9, 10, 11: the robot's path in a world | [`trajectory`] |
//! | [`EvolutionFigure`] | Fig. 8: fitness and steps of the best individual per generation | [`evolution`] |
//! | [`MapFigure`], [`TableFigure`] | Fig. 7: the sensor→motion map, 48 states and all 256 | [`map`] |
//! | [`report_html`] | all of them in one self-contained HTML page with an animation | [`report`] |
//! | [`CurveFigure`] | beyond the paper: the generalisation curve, and a sweep's figures | [`curve`], [`sweep`] |
//!
//! Beside the figures it prints every report: [`document`] is a document of blocks printed as
//! Markdown and as HTML, [`reproduction`] writes a reproduction up with it (and as JSON),
//! [`sweep`] a parameter sweep's results (CSV, JSON, a figure per parameter), and
//! [`text`] holds what the commands print on a terminal, as text and as JSON. HTML is written
//! with maud, which escapes every value by default.
//!
//! A figure implements [`Figure`]: it knows its size and draws itself on any [`Canvas`], in
//! pixels. [`svg()`] writes SVG text, [`png()`] a PNG file (tiny-skia, with the shipped DejaVu Sans
//! font), and [`record()`] keeps the primitives for tests. The crate does no file I/O: it returns
//! `String`s and bytes, and the caller writes them.
//!
//! ```
//! use gatebot_core::ehw::handcoded;
//! use gatebot_core::sim::{params::ModelParams, task::{Controller, Task, Trajectory}, world::World};
//!
//! let model = ModelParams::default();
//! let world = World::builtin("convex", &model).unwrap();
//! let task = Task::new(world, model).unwrap();
//! let controller = Controller::from_pla(&handcoded::pla()).unwrap();
//! let mut trajectory = Trajectory::default();
//! task.run(&controller, &mut trajectory);
//!
//! let figure = gatebot_render::TrajectoryFigure::new(&task, &trajectory, "handcoded");
//! let svg = gatebot_render::svg(&figure);
//! assert!(svg.starts_with("<svg"));
//! let map = gatebot_render::map_svg(controller.table());
//! assert!(map.contains("Forward-Left"));
//! ```

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod canvas;
pub mod curve;
pub mod document;
pub mod evolution;
pub mod font;
pub mod hardware;
pub mod map;
pub mod online;
pub mod raster;
pub mod recording;
pub mod report;
pub mod reproduction;
pub mod scaling;
pub mod svg;
pub mod sweep;
pub mod text;
pub mod trajectory;
pub mod transfer;

pub use canvas::{Anchor, Canvas, Color, Point, Style, TextStyle};
pub use curve::{CurveFigure, CurvePoint};
pub use evolution::{CsvError, EvolutionFigure, parse_generations_csv};
pub use map::{MapFigure, TableFigure};
pub use recording::Recording;
pub use report::{Report, config_pairs, report_html};
pub use scaling::{ScalingFigure, Sweep};
pub use trajectory::{LegSet, TrajectoryFigure};
pub use transfer::TransferFigure;

use gatebot_core::ehw::states::StateSet;
use gatebot_core::learn::evolve::GenerationStats;
use gatebot_core::sim::task::{Task, Trajectory};

/// Why a picture could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The shipped font could not be loaded.
    #[error("the shipped font could not be loaded")]
    Font,
    /// The requested size is not drawable.
    #[error("bad picture size: {0}")]
    Size(String),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
}

/// A picture: its size in pixels and how to draw it.
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (f64, f64);
    /// Draws the picture on `canvas`, which is [`Figure::size`] large.
    fn draw(&self, canvas: &mut dyn Canvas);
}

/// The figure as a standalone SVG document.
pub fn svg(figure: &dyn Figure) -> String {
    let (w, h) = figure.size();
    let mut canvas = svg::SvgCanvas::new(w, h);
    figure.draw(&mut canvas);
    canvas.finish()
}

/// The figure as a PNG file, one pixel per unit.
pub fn png(figure: &dyn Figure) -> Result<Vec<u8>, RenderError> {
    png_scaled(figure, 1.0)
}

/// The figure as a PNG file, `scale` pixels per unit (2 for high-density screens).
pub fn png_scaled(figure: &dyn Figure, scale: f64) -> Result<Vec<u8>, RenderError> {
    let (w, h) = figure.size();
    raster::render_png(w, h, scale, |c| figure.draw(c))
}

/// The figure's pixels, `scale` pixels per unit: its width, height and RGB bytes row by row
/// from the top (what a Gymnasium environment's `rgb_array` render returns).
pub fn rgb(figure: &dyn Figure, scale: f64) -> Result<(u32, u32, Vec<u8>), RenderError> {
    let (w, h) = figure.size();
    raster::render_rgb(w, h, scale, |c| figure.draw(c))
}

/// The primitives the figure draws, for tests.
pub fn record(figure: &dyn Figure) -> Recording {
    let (w, h) = figure.size();
    let mut canvas = Recording::new(w, h);
    figure.draw(&mut canvas);
    canvas
}

/// Figs. 6, 9–11 as SVG: the episode `trajectory` of controller `controller` (a name for the
/// legend) in `task`'s world.
pub fn trajectory_svg(task: &Task, trajectory: &Trajectory, controller: &str) -> String {
    svg(&TrajectoryFigure::new(task, trajectory, controller))
}

/// Figs. 6, 9–11 as PNG.
pub fn trajectory_png(
    task: &Task,
    trajectory: &Trajectory,
    controller: &str,
) -> Result<Vec<u8>, RenderError> {
    png(&TrajectoryFigure::new(task, trajectory, controller))
}

/// Fig. 8 as SVG, from the history of a run (one entry per generation, as in
/// `generations.csv`; see [`parse_generations_csv`]).
pub fn evolution_svg(history: &[GenerationStats]) -> String {
    svg(&EvolutionFigure::new(history))
}

/// Fig. 8 as PNG.
pub fn evolution_png(history: &[GenerationStats]) -> Result<Vec<u8>, RenderError> {
    png(&EvolutionFigure::new(history))
}

/// Fig. 7 as SVG: the motion of the 48 representative states, from a controller's 256-entry
/// motion table (`Controller::table()`).
pub fn map_svg(table: &[u8; 256]) -> String {
    svg(&MapFigure::new(table))
}

/// Fig. 7 as PNG.
pub fn map_png(table: &[u8; 256]) -> Result<Vec<u8>, RenderError> {
    png(&MapFigure::new(table))
}

/// All 256 input states of a motion table as a 16 × 16 grid, SVG; with `sensed` (the states
/// sensed in a world, and its name) the others are faded.
pub fn table_svg(table: &[u8; 256], sensed: Option<(&StateSet, &str)>) -> String {
    svg(&table_figure(table, sensed))
}

/// All 256 input states of a motion table as a 16 × 16 grid, PNG; `sensed` as for
/// [`table_svg`].
pub fn table_png(
    table: &[u8; 256],
    sensed: Option<(&StateSet, &str)>,
) -> Result<Vec<u8>, RenderError> {
    png(&table_figure(table, sensed))
}

/// The full table, faded where `sensed` (if any) says the states were never sensed.
pub(crate) fn table_figure<'a>(
    table: &'a [u8; 256],
    sensed: Option<(&'a StateSet, &'a str)>,
) -> TableFigure<'a> {
    let figure = TableFigure::new(table);
    match sensed {
        Some((v, world)) => figure.sensed(v, world),
        None => figure,
    }
}
