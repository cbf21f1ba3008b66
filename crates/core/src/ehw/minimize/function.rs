//! The function to minimize: for each output its ON-set and its don't-care set over the input
//! states, taken from a PLA or set state by state.

use thiserror::Error;

use crate::ehw::pla::{Limits, Pla};
use crate::ehw::states::StateSet;

/// A function the minimizer refuses.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum MinimizeError {
    /// More inputs than [`MAX_INPUTS`]: the `3^n` cubes would not fit.
    #[error("inputs: minimization handles at most {max} inputs, this function has {inputs}")]
    TooManyInputs {
        /// Inputs of the function.
        inputs: usize,
        /// [`MAX_INPUTS`].
        max: usize,
    },
    /// No inputs or outputs, or more outputs than a PLA has.
    #[error("{field}: {value} is out of range 1..={max}")]
    Size {
        /// `inputs` or `outputs`.
        field: &'static str,
        /// The size given.
        value: usize,
        /// The largest allowed.
        max: usize,
    },
}

/// Most inputs the minimizer takes (the robot has 8).
pub const MAX_INPUTS: usize = 12;

/// An incompletely specified multiple-output Boolean function: for each output its ON-set and
/// its don't-care (DC) set, disjoint, over the `2^n` input states (state `x` has `xi` = bit `i`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Function {
    pub(super) inputs: usize,
    pub(super) outputs: usize,
    on: Vec<Vec<u64>>,
    dc: Vec<Vec<u64>>,
}

impl Function {
    /// The function that is 0 everywhere, with no don't-care.
    pub fn new(inputs: usize, outputs: usize) -> Result<Self, MinimizeError> {
        if inputs > MAX_INPUTS {
            return Err(MinimizeError::TooManyInputs {
                inputs,
                max: MAX_INPUTS,
            });
        }
        if inputs == 0 {
            return Err(MinimizeError::Size {
                field: "inputs",
                value: inputs,
                max: MAX_INPUTS,
            });
        }
        if outputs == 0 || outputs > Limits::MAX_OUTPUTS {
            return Err(MinimizeError::Size {
                field: "outputs",
                value: outputs,
                max: Limits::MAX_OUTPUTS,
            });
        }
        let words = (1usize << inputs).div_ceil(64);
        Ok(Self {
            inputs,
            outputs,
            on: vec![vec![0; words]; outputs],
            dc: vec![vec![0; words]; outputs],
        })
    }

    /// The completely specified function a PLA computes.
    pub fn from_pla(pla: &Pla) -> Result<Self, MinimizeError> {
        let mut f = Self::new(pla.inputs(), pla.outputs())?;
        let tt = pla.truth_table();
        for x in 0..f.states() as u32 {
            let y = tt.output(x);
            for j in 0..f.outputs {
                if y >> j & 1 == 1 {
                    f.set_on(x, j);
                }
            }
        }
        Ok(f)
    }

    /// Number of inputs `n`.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of outputs `m`.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Number of input states, `2^n`.
    pub fn states(&self) -> usize {
        1 << self.inputs
    }

    /// Puts state `x` in output `j`'s ON-set (and out of its DC set).
    pub fn set_on(&mut self, x: u32, j: usize) {
        let (w, b) = (x as usize / 64, x % 64);
        self.on[j][w] |= 1 << b;
        self.dc[j][w] &= !(1 << b);
    }

    /// Makes output `j` a don't-care at state `x` (whatever it was).
    pub fn set_dont_care(&mut self, x: u32, j: usize) {
        let (w, b) = (x as usize / 64, x % 64);
        self.dc[j][w] |= 1 << b;
        self.on[j][w] &= !(1 << b);
    }

    /// Makes every output a don't-care at state `x`.
    pub fn set_dont_care_state(&mut self, x: u32) {
        for j in 0..self.outputs {
            self.set_dont_care(x, j);
        }
    }

    /// Makes every output a don't-care at every state outside `known`: a controller's states
    /// that no episode sensed are left free.
    pub fn set_dont_care_outside(&mut self, known: &StateSet) {
        for x in known.unseen().map(u32::from) {
            if (x as usize) < self.states() {
                self.set_dont_care_state(x);
            }
        }
    }

    /// Whether state `x` is in output `j`'s ON-set.
    pub fn is_on(&self, x: u32, j: usize) -> bool {
        self.on[j][x as usize / 64] >> (x % 64) & 1 == 1
    }

    /// Whether output `j` is a don't-care at state `x`.
    pub fn is_dont_care(&self, x: u32, j: usize) -> bool {
        self.dc[j][x as usize / 64] >> (x % 64) & 1 == 1
    }

    /// The outputs whose ON-set or DC set holds `x`, as a mask.
    pub(super) fn care_tag(&self, x: u32) -> u32 {
        (0..self.outputs)
            .filter(|&j| self.is_on(x, j) || self.is_dont_care(x, j))
            .fold(0, |t, j| t | 1 << j)
    }

    /// Whether `pla` realises the function: the same size, 1 on every ON state and 0 on every
    /// state that is neither ON nor a don't-care, for every output.
    pub fn admits(&self, pla: &Pla) -> bool {
        if (pla.inputs(), pla.outputs()) != (self.inputs, self.outputs) {
            return false;
        }
        let tt = pla.truth_table();
        (0..self.states() as u32).all(|x| {
            let y = tt.output(x);
            (0..self.outputs).all(|j| {
                let v = y >> j & 1 == 1;
                self.is_dont_care(x, j) || v == self.is_on(x, j)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::single;
    use super::*;

    #[test]
    fn the_states_outside_a_set_are_left_free() {
        // y = x0 on 2 inputs, state 0b11 known: the other three are free, for any size
        let mut f = single(2, &[0b01, 0b11], &[]);
        let mut known = StateSet::default();
        known.insert(0b11);
        f.set_dont_care_outside(&known);
        assert_eq!((0..4).filter(|&x| f.is_dont_care(x, 0)).count(), 3);
        assert!(f.is_on(0b11, 0) && !f.is_dont_care(0b11, 0));
    }

    #[test]
    fn sizes_are_checked() {
        assert!(matches!(
            Function::new(13, 1),
            Err(MinimizeError::TooManyInputs { inputs: 13, .. })
        ));
        assert!(Function::new(0, 1).is_err());
        assert!(Function::new(3, 0).is_err());
        assert!(Function::new(3, 17).is_err());
    }
}
