//! `gatebot.Leg`: one leg of the task driven a motion at a time by the caller (a learner, or
//! the Gymnasium environment): the robot placed at the k-th new position, its input state
//! sensed, moved by the motion given, until it reaches the target, hits, or runs out of
//! steps. The exact simulator's reference path (`Scene::sense`, then `Scene::advance`), which
//! the episode's fast step is tested equal to, so a leg driven here with a controller's
//! motions is the leg `Task.evaluate` drives.

use std::sync::Arc;

use gatebot_core::sim::robot::{Frame, Motion, Step};
use gatebot_core::sim::task::{self, Observer, StepRecord, Trajectory};
use gatebot_core::sim::world::RESTARTS;
use gatebot_render::TrajectoryFigure;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;

use crate::bad;
use crate::task::Task;

/// One leg in progress.
#[pyclass(module = "gatebot")]
pub struct Leg {
    task: Arc<task::Task>,
    /// Which leg: 0 from the start, k from new position k.
    leg: u32,
    frame: Frame,
    steps: u32,
    /// `reached`, `hit` or `None` while it goes on.
    end: Option<&'static str>,
    trajectory: Trajectory,
}

#[pymethods]
impl Leg {
    /// Leg `leg` of `task` (0 from the start, k from the k-th new position, k < 64), the
    /// robot at rest at its start.
    #[new]
    fn new(task: &Task, leg: usize) -> PyResult<Self> {
        if leg >= RESTARTS {
            return Err(bad("leg", format!("{leg} is not in 0..{RESTARTS}")));
        }
        let task = Arc::clone(&task.task);
        let start = task.leg_start(leg);
        let mut trajectory = Trajectory::default();
        trajectory.start(&start);
        Ok(Self {
            leg: leg as u32,
            frame: Frame::new(start),
            steps: 0,
            end: None,
            trajectory,
            task,
        })
    }

    /// The input state the robot senses where it is (0–255; bit order of SPEC §2: IR bits
    /// 0–5, target sector bits 6–7).
    fn observe(&self) -> u8 {
        self.task.scene().sense(&self.frame)
    }

    /// Moves the robot by motion `motion` (0–7, the paper's eight) from the state it senses;
    /// returns `(inputs, reached, hit)`: the state it senses after, whether it reached the
    /// target, whether it hit (and stayed where it was). A leg that has ended takes no step.
    fn step(&mut self, motion: u8) -> PyResult<(u8, bool, bool)> {
        if motion > 7 {
            return Err(bad(
                "motion",
                format!("{motion} is not a motion code (0–7)"),
            ));
        }
        if let Some(end) = self.end {
            return Err(bad("step", format!("the leg has ended ({end})")));
        }
        let motion = Motion::from_code(motion);
        let scene = self.task.scene();
        let from = self.frame.pose;
        let inputs = scene.sense(&self.frame);
        let hit = match scene.advance(&self.frame, motion) {
            Step::Moved(next) => {
                self.frame = next;
                false
            }
            Step::Hit => true,
        };
        self.steps += 1;
        let to = self.frame.pose;
        self.trajectory.step(&StepRecord {
            leg: self.leg,
            from,
            inputs,
            motion,
            to,
            hit,
        });
        let reached = !hit && self.task.reached(&to);
        self.end = match (hit, reached) {
            (true, _) => Some("hit"),
            (_, true) => Some("reached"),
            _ => None,
        };
        Ok((scene.sense(&self.frame), reached, hit))
    }

    /// Motions taken so far.
    #[getter]
    fn steps(&self) -> u32 {
        self.steps
    }

    /// `reached`, `hit`, or `None` while the leg goes on (running out of steps is the
    /// caller's to count against `Task.max_steps`).
    #[getter]
    fn end(&self) -> Option<&'static str> {
        self.end
    }

    /// Where the robot is: `(x, y, heading)`, metres and radians.
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        let p = self.frame.pose;
        (p.x, p.y, p.heading)
    }

    /// The robot's centre's distance to the target's, metres.
    #[getter]
    fn distance(&self) -> f64 {
        self.frame.pose.position().dist(self.task.world().target)
    }

    /// The arena's diagonal, metres: the fitness's distance scale (`EnvDim`).
    #[getter]
    fn env_dim(&self) -> f64 {
        self.task.world().env_dim()
    }

    /// The world, the robot and its path so far drawn as the trajectory figure: an
    /// (H, W, 3) uint8 array, `scale` pixels per figure unit.
    #[pyo3(signature = (scale = 1.0))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        scale: f64,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        let name = format!("leg {}", self.leg);
        let figure = TrajectoryFigure::new(&self.task, &self.trajectory, &name);
        let (w, h, rgb) = gatebot_render::rgb(&figure, scale).map_err(|e| bad("render", e))?;
        PyArray1::from_vec(py, rgb).reshape([h as usize, w as usize, 3])
    }
}
