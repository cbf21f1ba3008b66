//! The hand-coded controller of the paper's Fig. 11: a reactive strategy of mutually exclusive
//! rows, written by hand. It ships as the controller file `controllers/handcoded.json`, whose
//! `terms` field lists each row as a cube; this module embeds that file.
//!
//! A cube has one character per input x0..x7 (`1` direct, `0` inverse, `-` not connected),
//! then the outputs y0 y1 y2. Inputs: x0 left, x1 front-left, x2 front, x3 front-right,
//! x4 right, x5 back obstacle; x6 x7 the target sector (00 front, 10 right, 01 back, 11 left,
//! written x6 x7). Outputs: the motion code `y0 + 2·y1 + 4·y2`. An input state that no row
//! covers gives 000, Forward.
//!
//! | row | cube       | out | rule |
//! |-----|------------|-----|------|
//! | 0   | `--1-----` | 110 | obstacle ahead: Rotation-Right |
//! | 1   | `-10-----` | 110 | obstacle front-left, front clear: Rotation-Right |
//! | 2   | `-001----` | 110 | obstacle front-right only: Rotation-Right |
//! | 3   | `-0000-10` | 010 | front and right clear, target right: Forward-Right |
//! | 4   | `0000--11` | 100 | front and left clear, target left: Forward-Left |
//! | 5   | `-000--01` | 110 | front clear, target behind: Rotation-Right |
//!
//! Everything else is Forward: with the target ahead, and with an obstacle on the side the
//! target is on, which the robot then follows. The paper's table has 11 rows but is not
//! printed; this one is the smallest we found that reaches every target in `convex`. Rules that
//! turn *toward* the target when blocked oscillate at a sector boundary (turn right, the target
//! moves into the left sector, turn left, ...), so every avoiding turn here is clockwise. What it
//! lacks is any way out of a pocket whose back wall stands between it and the target: it
//! reaches all 64 targets in `convex`, but in `concave` it loops inside the U-shaped obstacle
//! (new position 5 lies in its mouth), as the paper's Fig. 11 shows for its own
//! hand-coded strategy.

use crate::ehw::pla::{ControllerFile, Pla};

/// The controller file, as shipped.
pub const FILE: &str = include_str!("../../../../controllers/handcoded.json");

/// The hand-coded controller as a PLA (8 inputs, 3 outputs).
pub fn pla() -> Pla {
    ControllerFile::parse(FILE)
        .expect("the shipped handcoded.json is valid")
        .1
}

/// The `terms` of the shipped file: (cube of 8 inputs, outputs y0 y1 y2).
pub fn terms() -> Vec<(String, String)> {
    let (file, _) = ControllerFile::parse(FILE).expect("the shipped handcoded.json is valid");
    file.extra["terms"]
        .as_array()
        .expect("terms is an array")
        .iter()
        .map(|t| {
            let t = t.as_str().expect("a term is a string");
            let mut parts = t.split_whitespace();
            let cube = parts.next().expect("a cube").to_string();
            let out = parts.next().expect("outputs").to_string();
            (cube, out)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_match_the_written_terms() {
        let pla = pla();
        let terms = terms();
        assert_eq!(terms.len(), pla.rows());
        for (row, (cube, out)) in pla.row_slice().iter().zip(&terms) {
            for (i, c) in cube.chars().enumerate() {
                let (d, n) = (row.direct >> i & 1, row.inverse >> i & 1);
                let expect = match c {
                    '1' => (1, 0),
                    '0' => (0, 1),
                    _ => (0, 0),
                };
                assert_eq!((d, n), expect, "{cube} input {i}");
            }
            for (j, c) in out.chars().enumerate() {
                assert_eq!(row.or >> j & 1 == 1, c == '1', "{cube} output {j}");
            }
        }
    }

    #[test]
    fn reaches_every_target_in_convex_and_fails_in_concave() {
        use crate::sim::params::ModelParams;
        use crate::sim::task::{Controller, Outcome, Task};
        use crate::sim::world::World;
        let model = ModelParams::default();
        let controller = Controller::from_pla(&pla()).unwrap();
        let run = |name: &str| {
            let world = World::builtin(name, &model).unwrap();
            Task::new(world, model).unwrap().evaluate(&controller)
        };
        assert_eq!(run("convex").outcome, Outcome::Done);
        let concave = run("concave");
        assert!(concave.reaches < 64);
        assert_eq!(concave.outcome, Outcome::Stuck);
    }

    #[test]
    fn rows_are_mutually_exclusive() {
        let supports = pla().row_supports();
        for (a, sa) in supports.iter().enumerate() {
            for sb in &supports[a + 1..] {
                assert!(sa.iter().all(|x| !sb.get(x)), "row {a} overlaps");
            }
        }
    }
}
