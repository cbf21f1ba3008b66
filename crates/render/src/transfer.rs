//! The transfer figure (paper Fig. 10, simulation beside "the real environment"): one
//! controller's episode in the exact simulator and in reality, side by side, each drawn as
//! the trajectory figure draws it. Reality's obstacles moved a little each leg; the figure
//! draws the world as its file gives it.

use gatebot_core::sim::task::{Task, Trajectory};

use crate::canvas::{Canvas, Point, Style, TextStyle};
use crate::{Figure, TrajectoryFigure};

/// Two episodes of a controller in one world: the exact simulator's and reality's.
#[derive(Debug, Clone, Copy)]
pub struct TransferFigure<'a> {
    /// The episode in the exact simulator, drawn on the left.
    pub exact: TrajectoryFigure<'a>,
    /// The episode in reality, drawn on the right.
    pub real: TrajectoryFigure<'a>,
}

impl<'a> TransferFigure<'a> {
    /// `exact` and `real`, the episodes of one controller in `task`'s world, each titled by
    /// its name in `names` (the controller, and where it ran).
    pub fn new(
        task: &'a Task,
        exact: &'a Trajectory,
        real: &'a Trajectory,
        names: [&'a str; 2],
    ) -> Self {
        Self {
            exact: TrajectoryFigure::new(task, exact, names[0]),
            real: TrajectoryFigure::new(task, real, names[1]),
        }
    }
}

impl Figure for TransferFigure<'_> {
    fn size(&self) -> (f64, f64) {
        let ((lw, lh), (rw, rh)) = (self.exact.size(), self.real.size());
        (lw + rw, lh.max(rh))
    }

    fn draw(&self, canvas: &mut dyn Canvas) {
        self.exact.draw(canvas);
        let dx = self.exact.size().0;
        self.real.draw(&mut Shifted { inner: canvas, dx });
    }
}

/// A canvas drawing on another `dx` pixels to the right.
struct Shifted<'c> {
    inner: &'c mut dyn Canvas,
    dx: f64,
}

impl Shifted<'_> {
    fn at(&self, p: Point) -> Point {
        (p.0 + self.dx, p.1)
    }

    fn all(&self, points: &[Point]) -> Vec<Point> {
        points.iter().map(|&p| self.at(p)).collect()
    }
}

impl Canvas for Shifted<'_> {
    fn line(&mut self, a: Point, b: Point, style: &Style) {
        let (a, b) = (self.at(a), self.at(b));
        self.inner.line(a, b, style);
    }

    fn polyline(&mut self, points: &[Point], style: &Style) {
        let points = self.all(points);
        self.inner.polyline(&points, style);
    }

    fn polygon(&mut self, points: &[Point], style: &Style) {
        let points = self.all(points);
        self.inner.polygon(&points, style);
    }

    fn circle(&mut self, center: Point, r: f64, style: &Style) {
        let center = self.at(center);
        self.inner.circle(center, r, style);
    }

    fn text(&mut self, at: Point, text: &str, style: &TextStyle) {
        let at = self.at(at);
        self.inner.text(at, text, style);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record;
    use gatebot_core::ehw::handcoded;
    use gatebot_core::sim::params::ModelParams;
    use gatebot_core::sim::task::Controller;
    use gatebot_core::sim::world::World;

    #[test]
    fn the_right_panel_is_the_trajectory_figure_moved_right() {
        let model = ModelParams::default();
        let world = World::builtin("convex", &model).unwrap();
        let task = Task::new(world, model).unwrap();
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        let mut t = Trajectory::default();
        task.run(&controller, &mut t);
        let both = TransferFigure::new(&task, &t, &t, ["left", "right"]);
        let alone = TrajectoryFigure::new(&task, &t, "right");
        let (w, h) = alone.size();
        assert_eq!(both.size(), (2.0 * w, h));
        let left = record(&TrajectoryFigure::new(&task, &t, "left"));
        let (pair, right) = (record(&both), record(&alone));
        assert_eq!(pair.items.len(), left.items.len() + right.items.len());
        assert_eq!(pair.items[..left.items.len()], left.items[..]);
        for (drawn, alone) in pair.items[left.items.len()..].iter().zip(&right.items) {
            let moved: Vec<Point> = alone.points().iter().map(|p| (p.0 + w, p.1)).collect();
            assert_eq!(drawn.points(), moved);
            assert_eq!(drawn.class(), alone.class());
        }
    }
}
