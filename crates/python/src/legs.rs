//! `gatebot.Legs`: N legs of the task in progress, each driven a motion at a time, all N
//! stepped in one call (in parallel on rayon's threads for large N, with the GIL released):
//! the engine of the vector environment `gatebot.vector.NavigateVectorEnv`.
//!
//! Each robot steps as `gatebot.Leg` does and is rewarded as `gatebot/Navigate-v0` rewards it
//! (the same arithmetic in the same order, so the same bits), with Gymnasium's next-step
//! autoreset: a leg that ended (terminated or truncated) is restarted by the next call to
//! `step`, whose action for it is ignored. The restart's leg is the next of a queue the caller
//! fills (`queue`), which keeps the draws of the legs (numpy's generators, as the single
//! environment draws them) in Python and out of the step. Sensing and motion are the
//! simulator's fast path (`Scene::sense_fast`, `Scene::advance_fast`), tested equal to the
//! reference path `Leg` takes; each robot is stepped on its own, so the result is the same on
//! any number of threads.

use std::collections::VecDeque;
use std::sync::Arc;

use gatebot_core::sim::robot::{Frame, Motion, Step};
use gatebot_core::sim::task;
use gatebot_core::sim::world::RESTARTS;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use crate::task::Task;
use crate::{bad, pool};

/// Robots from which a step is spread over the pool's threads; fewer are stepped in the
/// caller's thread, where a thread's wake-up would cost more than the steps.
const PARALLEL_FROM: usize = 512;

/// Robots a thread steps at a time when the step is spread.
const CHUNK: usize = 128;

/// One robot: its task, the leg in progress and the legs queued for its restarts.
struct Robot {
    task: Arc<task::Task>,
    /// Which leg: 0 from the start, k from new position k.
    leg: u8,
    frame: Frame,
    steps: u32,
    /// The input state it senses where it is.
    inputs: u8,
    /// The centre's distance to the target, metres.
    distance: f64,
    /// Whether the leg ended at the last step, so the next step restarts it.
    ended: bool,
    queue: VecDeque<u8>,
}

/// What one robot's step gave.
#[derive(Clone, Copy, Default)]
struct Report {
    reward: f64,
    terminated: bool,
    truncated: bool,
    /// Whether this step was the autoreset's restart (no motion taken).
    restarted: bool,
    reached: bool,
    hit: bool,
}

impl Robot {
    fn new(task: Arc<task::Task>) -> Self {
        let frame = Frame::new(task.leg_start(0));
        Self {
            task,
            leg: 0,
            frame,
            steps: 0,
            inputs: 0,
            distance: 0.0,
            ended: false,
            queue: VecDeque::new(),
        }
    }

    /// The robot at rest at the start of leg `leg`.
    fn start(&mut self, leg: u8) {
        self.leg = leg;
        self.frame = Frame::new(self.task.leg_start(leg.into()));
        self.steps = 0;
        self.ended = false;
        self.sense();
    }

    /// The input state and the distance where the robot is.
    fn sense(&mut self) {
        self.inputs = self.task.scene().sense_fast(&self.frame);
        self.distance = self.frame.pose.position().dist(self.task.world().target);
    }

    /// The next step: the autoreset's restart if the leg ended, else `motion` and its reward,
    /// `0.5 (d_before − d_after) / EnvDim − 0.5 / MaxSteps`, plus 1 on a reach and
    /// `−0.5 (MaxSteps − steps) / MaxSteps` on a hit, as `Navigate-v0` computes it.
    fn step(&mut self, motion: Motion) -> Report {
        if self.ended {
            // never empty here: `Legs::step` checks the queues first
            let leg = self.queue.pop_front().unwrap_or(0);
            self.start(leg);
            return Report {
                restarted: true,
                ..Report::default()
            };
        }
        let before = self.distance;
        // a hit leaves the robot where it was, sensing what it sensed
        let hit = match self.task.scene().advance_fast(&self.frame, motion) {
            Step::Moved(next) => {
                self.frame = next;
                self.sense();
                false
            }
            Step::Hit => true,
        };
        self.steps += 1;
        let reached = !hit && self.task.reached(&self.frame.pose);
        let max_steps = self.task.model().max_steps;
        let mut reward = 0.5 * (before - self.distance) / self.task.world().env_dim()
            - 0.5 / f64::from(max_steps);
        if reached {
            reward += 1.0;
        }
        if hit {
            reward -= 0.5 * f64::from(max_steps - self.steps) / f64::from(max_steps);
        }
        let terminated = reached || hit;
        let truncated = !terminated && self.steps >= max_steps;
        self.ended = terminated || truncated;
        Report {
            reward,
            terminated,
            truncated,
            restarted: false,
            reached,
            hit,
        }
    }
}

/// N legs in progress, stepped together.
#[pyclass(module = "gatebot")]
pub struct Legs {
    robots: Vec<Robot>,
    /// Observations as 8 bits (`multibinary`) or as the state's number (`discrete`).
    multibinary: bool,
    pool: rayon::ThreadPool,
    /// Whether `reset` has been called.
    started: bool,
}

impl Legs {
    /// The robots' observations: an (N, 8) int8 array of the input bits (bit i in column i),
    /// or an (N,) int64 array of the input states.
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if self.multibinary {
            let bits: Vec<i8> = self
                .robots
                .iter()
                .flat_map(|r| (0..8).map(move |i| ((r.inputs >> i) & 1) as i8))
                .collect();
            let array = PyArray1::from_vec(py, bits).reshape([self.robots.len(), 8])?;
            Ok(array.into_any())
        } else {
            let states = self.column(|r| i64::from(r.inputs));
            Ok(PyArray1::from_vec(py, states).into_any())
        }
    }

    /// One number of each robot.
    fn column<T>(&self, f: impl Fn(&Robot) -> T) -> Vec<T> {
        self.robots.iter().map(f).collect()
    }

    /// The info of Gymnasium's vector environments: each of the single environment's info
    /// keys (`leg`, `state`, `distance`, `steps`, `pose`) an array over the robots, beside its
    /// mask `_key`, true for the robots it speaks of (`has`).
    fn info<'py>(&self, py: Python<'py>, has: &[bool]) -> PyResult<Bound<'py, PyDict>> {
        let info = PyDict::new(py);
        let with_mask = |key: &str, value: Bound<'py, PyAny>| -> PyResult<()> {
            info.set_item(key, value)?;
            info.set_item(format!("_{key}"), PyArray1::from_slice(py, has))
        };
        with_mask(
            "leg",
            PyArray1::from_vec(py, self.column(|r| i64::from(r.leg))).into_any(),
        )?;
        with_mask(
            "state",
            PyArray1::from_vec(py, self.column(|r| i64::from(r.inputs))).into_any(),
        )?;
        with_mask(
            "distance",
            PyArray1::from_vec(py, self.column(|r| r.distance)).into_any(),
        )?;
        with_mask(
            "steps",
            PyArray1::from_vec(py, self.column(|r| i64::from(r.steps))).into_any(),
        )?;
        let poses: Vec<[f64; 3]> = self.column(|r| {
            let p = r.frame.pose;
            [p.x, p.y, p.heading]
        });
        let poses: Vec<f64> = poses.into_iter().flatten().collect();
        let poses = PyArray1::from_vec(py, poses).reshape([self.robots.len(), 3])?;
        with_mask("pose", poses.into_any())?;
        Ok(info)
    }

    /// The robots whose queue is empty: the caller's to fill before the next call.
    fn hungry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let empty = (0..self.robots.len()).filter(|&i| self.robots[i].queue.is_empty());
        PyList::new(py, empty)
    }

    /// An error if robot `i` `needs` a leg from its queue for a restart and the queue has
    /// none.
    fn check_fed(&self, needs: impl Fn(usize, &Robot) -> bool) -> PyResult<()> {
        let mut robots = self.robots.iter().enumerate();
        match robots.position(|(i, r)| needs(i, r) && r.queue.is_empty()) {
            Some(i) => Err(PyRuntimeError::new_err(format!(
                "env {i}: no leg queued for its restart"
            ))),
            None => Ok(()),
        }
    }

    /// The motions of an array of N motion codes, or a `ValueError` naming the first out of
    /// range.
    fn motions(&self, actions: &PyReadonlyArray1<'_, i64>) -> PyResult<Vec<Motion>> {
        let actions = actions.as_array();
        if actions.len() != self.robots.len() {
            return Err(bad(
                "actions",
                format!(
                    "{} motion codes given for {} environments",
                    actions.len(),
                    self.robots.len()
                ),
            ));
        }
        actions
            .iter()
            .enumerate()
            .map(|(i, &a)| match u8::try_from(a) {
                Ok(code) if code <= 7 => Ok(Motion::from_code(code)),
                _ => Err(bad(
                    format!("actions[{i}]"),
                    format!("{a} is not a motion code (0–7)"),
                )),
            })
            .collect()
    }
}

/// A leg number from Python, or a `ValueError` naming `what`.
fn leg_number(what: &str, leg: i64) -> PyResult<u8> {
    match u8::try_from(leg) {
        Ok(k) if usize::from(k) < RESTARTS => Ok(k),
        _ => Err(bad(what, format!("{leg} is not in 0..{RESTARTS}"))),
    }
}

#[pymethods]
impl Legs {
    /// One robot per task of `tasks` (N at least 1; a task may be given many times);
    /// `observation` is `"multibinary"` or `"discrete"`; `threads` the threads a large batch
    /// is stepped on (one per core by default).
    #[new]
    #[pyo3(signature = (tasks, observation = "multibinary", threads = None))]
    fn new(
        tasks: Vec<PyRef<'_, Task>>,
        observation: &str,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        if tasks.is_empty() {
            return Err(bad("num_envs", "must be at least 1, found 0"));
        }
        let multibinary = match observation {
            "multibinary" => true,
            "discrete" => false,
            _ => {
                return Err(bad(
                    "observation",
                    format!("{observation:?} is neither \"multibinary\" nor \"discrete\""),
                ));
            }
        };
        Ok(Self {
            robots: tasks
                .iter()
                .map(|t| Robot::new(Arc::clone(&t.task)))
                .collect(),
            multibinary,
            pool: pool(threads)?,
            started: false,
        })
    }

    /// The number of robots, N.
    fn __len__(&self) -> usize {
        self.robots.len()
    }

    /// Each robot's MaxSteps: an (N,) int64 array.
    fn max_steps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.column(|r| i64::from(r.task.model().max_steps)))
    }

    /// Appends `legs` (leg numbers, 0–63) to robot `env`'s queue of restarts, after emptying
    /// it if `clear`.
    #[pyo3(signature = (env, legs, clear = false))]
    fn queue(&mut self, env: usize, legs: PyReadonlyArray1<'_, i64>, clear: bool) -> PyResult<()> {
        let count = self.robots.len();
        let robot = self
            .robots
            .get_mut(env)
            .ok_or_else(|| bad("env", format!("{env} is not in 0..{count}")))?;
        let legs = legs
            .as_array()
            .iter()
            .map(|&k| leg_number("legs", k))
            .collect::<PyResult<Vec<u8>>>()?;
        if clear {
            robot.queue.clear();
        }
        robot.queue.extend(legs);
        Ok(())
    }

    /// Restarts the robots of `mask` (an (N,) bool array; all of them without it) at rest:
    /// each at its leg of `legs` (an (N,) int64 array of leg numbers) or, without it, at the
    /// next leg of its queue. Returns `(observations, info, hungry)`: the observations of all
    /// N, the info (masked by `mask`), and the robots whose queue is now empty.
    #[pyo3(signature = (mask = None, legs = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        mask: Option<PyReadonlyArray1<'py, bool>>,
        legs: Option<PyReadonlyArray1<'py, i64>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>, Bound<'py, PyList>)> {
        let n = self.robots.len();
        let mask: Vec<bool> = match &mask {
            Some(m) if m.len()? != n => {
                return Err(bad(
                    "reset_mask",
                    format!("{} entries for {n} environments", m.len()?),
                ));
            }
            Some(m) => m.as_array().to_vec(),
            None => vec![true; n],
        };
        let legs = match &legs {
            Some(l) if l.len()? != n => {
                return Err(bad(
                    "options.leg",
                    format!("{} legs for {n} environments", l.len()?),
                ));
            }
            Some(l) => Some(
                l.as_array()
                    .iter()
                    .map(|&k| leg_number("options.leg", k))
                    .collect::<PyResult<Vec<u8>>>()?,
            ),
            None => {
                self.check_fed(|i, _| mask[i])?;
                None
            }
        };
        for (i, robot) in self.robots.iter_mut().enumerate() {
            if mask[i] {
                let leg = match &legs {
                    Some(legs) => legs[i],
                    None => robot.queue.pop_front().unwrap_or(0),
                };
                robot.start(leg);
            }
        }
        self.started = true;
        Ok((
            self.observations(py)?,
            self.info(py, &mask)?,
            self.hungry(py)?,
        ))
    }

    /// Steps every robot by its motion of `actions` (an (N,) int64 array of codes 0–7), or
    /// restarts it if its leg ended at the last step. Returns `(observations, rewards,
    /// terminated, truncated, info, hungry)`: arrays over the N robots, the info of
    /// Gymnasium's vector environments (`reached` and `hit` masked off for the restarted), and
    /// the robots whose queue is now empty. The GIL is released while the robots step.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'py, i64>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyDict>,
        Bound<'py, PyList>,
    )> {
        if !self.started {
            return Err(PyRuntimeError::new_err("step before reset"));
        }
        let motions = self.motions(&actions)?;
        self.check_fed(|_, r| r.ended)?;
        let robots = &mut self.robots;
        let pool = &self.pool;
        let reports: Vec<Report> = py.detach(|| {
            let step = |(robot, &motion): (&mut Robot, &Motion)| robot.step(motion);
            if robots.len() < PARALLEL_FROM {
                robots.iter_mut().zip(&motions).map(step).collect()
            } else {
                pool.install(|| {
                    robots
                        .par_iter_mut()
                        .zip(&motions)
                        .with_min_len(CHUNK)
                        .map(step)
                        .collect()
                })
            }
        });
        let each = |f: fn(&Report) -> bool| -> Vec<bool> { reports.iter().map(f).collect() };
        let rewards = PyArray1::from_vec(py, reports.iter().map(|r| r.reward).collect());
        let terminated = PyArray1::from_vec(py, each(|r| r.terminated));
        let truncated = PyArray1::from_vec(py, each(|r| r.truncated));
        let info = self.info(py, &vec![true; reports.len()])?;
        let moved = each(|r| !r.restarted);
        info.set_item("reached", PyArray1::from_vec(py, each(|r| r.reached)))?;
        info.set_item("_reached", PyArray1::from_slice(py, &moved))?;
        info.set_item("hit", PyArray1::from_vec(py, each(|r| r.hit)))?;
        info.set_item("_hit", PyArray1::from_vec(py, moved))?;
        Ok((
            self.observations(py)?,
            rewards,
            terminated,
            truncated,
            info,
            self.hungry(py)?,
        ))
    }

    fn __repr__(&self) -> String {
        format!("Legs({} robots)", self.robots.len())
    }
}
