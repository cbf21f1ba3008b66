//! Hardware in the loop (paper §5–6: the controller is a circuit, "downloaded into the robot
//! evolvable hardware board"): the robot driven by a [`Circuit`] outside the simulator — a
//! simulated or real EHW board — asked for every motion. [`InTheLoop`] is a [`Simulator`]
//! that senses and moves as the simulator it wraps, but takes each motion from the circuit,
//! not from the controller the task is given; the task, its legs and its fitness do not
//! change. Where the circuit holds the controller's bits, an episode is the software's bit for
//! bit. Talking to the circuit (a process, a serial port) is the caller's; the core only asks.

use crate::sim::robot::{Motion, Pose};
use crate::sim::simulator::Simulator;
use crate::sim::task::Controller;

/// A circuit that computes the motion code from the input state, as the EHW's outputs do.
pub trait Circuit {
    /// The outputs `y` (the motion code, y0 + 2·y1 + 4·y2; bits above the third are ignored)
    /// for input state `x` (Σ xi·2^i).
    fn outputs(&self, x: u8) -> u8;
}

/// The software truth table as a circuit: the oracle a hardware circuit is checked against.
impl Circuit for Controller {
    fn outputs(&self, x: u8) -> u8 {
        self.table()[x as usize]
    }
}

impl<C: Circuit + ?Sized> Circuit for &C {
    fn outputs(&self, x: u8) -> u8 {
        (**self).outputs(x)
    }
}

/// `simulator` with every motion taken from `circuit`.
#[derive(Debug, Clone)]
pub struct InTheLoop<S, C> {
    simulator: S,
    circuit: C,
}

impl<S, C> InTheLoop<S, C> {
    /// The robot in `simulator`, driven by `circuit`.
    pub fn new(simulator: S, circuit: C) -> Self {
        Self { simulator, circuit }
    }

    /// The circuit.
    pub fn circuit(&self) -> &C {
        &self.circuit
    }
}

impl<S: Simulator, C: Circuit> Simulator for InTheLoop<S, C> {
    type Robot = S::Robot;

    fn place(&self, pose: Pose) -> Self::Robot {
        self.simulator.place(pose)
    }

    fn pose(&self, robot: &Self::Robot) -> Pose {
        self.simulator.pose(robot)
    }

    /// A step of the wrapped simulator whose motion the circuit chose; `decide`, the task's
    /// controller, is not asked.
    fn step(
        &self,
        robot: &mut Self::Robot,
        _decide: impl FnOnce(u8) -> Motion,
    ) -> (u8, Motion, bool) {
        self.simulator
            .step(robot, |x| Motion::from_code(self.circuit.outputs(x) & 7))
    }

    fn encoders(&self, robot: &Self::Robot) -> Option<(f64, f64)> {
        self.simulator.encoders(robot)
    }
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::task::{Task, Trajectory};

    /// A circuit that answers as `first` for `switch_after` motions, then as `second`: a
    /// download half-way.
    struct Reconfigured {
        first: Controller,
        second: Controller,
        switch_after: u64,
        asked: Cell<u64>,
    }

    impl Circuit for Reconfigured {
        fn outputs(&self, x: u8) -> u8 {
            let k = self.asked.get();
            self.asked.set(k + 1);
            let c = if k < self.switch_after {
                &self.first
            } else {
                &self.second
            };
            c.outputs(x)
        }
    }

    #[test]
    fn the_software_table_in_the_loop_is_the_software_run() {
        let task = Task::builtin("concave");
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        let (mut plain, mut looped) = (Trajectory::default(), Trajectory::default());
        let e = task.run(&controller, &mut plain);
        let wired = InTheLoop::new(task.scene().clone(), &controller);
        let hil = task.in_simulator(task.world().clone(), wired);
        // the task's own controller is ignored: the circuit drives
        let other = Controller::from_table([0; 256]);
        assert_eq!(hil.run(&other, &mut looped), e);
        assert_eq!(looped.steps, plain.steps);
    }

    #[test]
    fn after_a_download_the_motions_are_the_second_controllers() {
        let task = Task::builtin("concave");
        let first = Controller::from_pla(&handcoded::pla()).unwrap();
        let second = Controller::from_table(std::array::from_fn(|x| (x as u8) % 8));
        let circuit = Reconfigured {
            first: first.clone(),
            second: second.clone(),
            switch_after: 40,
            asked: Cell::new(0),
        };
        let hil = task.in_simulator(
            task.world().clone(),
            InTheLoop::new(task.scene().clone(), &circuit),
        );
        let mut t = Trajectory::default();
        hil.run(&first, &mut t);
        assert!(t.steps.len() > 40, "{} steps", t.steps.len());
        for (k, s) in t.steps.iter().enumerate() {
            let by = if k < 40 { &first } else { &second };
            assert_eq!(s.motion, by.motion(s.inputs), "step {k}");
        }
        assert!(
            t.steps[40..]
                .iter()
                .any(|s| first.motion(s.inputs) != s.motion)
        );
    }
}
