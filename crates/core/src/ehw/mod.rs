//! The evolvable hardware (paper §5, Fig. 3): the programmable logic array whose architecture
//! bits the GA evolves, its export to Verilog and Berkeley PLA, the reconfigurable EHW fabric
//! and an FPGA project around it, exact two-level minimization, the hand-coded controller of
//! Fig. 11, and sets of the 256 input states.
//!
//! It owns logic only: it must not use the robot, its world or learning (`sim`, `learn`,
//! `experiments`). A circuit knows inputs and outputs, not what they mean to the robot.

pub mod export;
pub mod fabric;
pub mod fpga;
pub mod handcoded;
pub mod minimize;
pub mod pla;
pub mod states;
