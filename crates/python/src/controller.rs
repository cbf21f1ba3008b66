//! `gatebot.Controller`: an evolvable PLA of the robot's size (paper §5: 8 inputs, 3 outputs,
//! 50 rows, 950 architecture bits in SPEC §3's order) and the 256-entry motion table it wires.

use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::{ControllerFile, Pla};
use gatebot_core::sim::task;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::{bad, read_text};

/// Architecture bits of a robot-sized array of the paper's 50 rows.
pub const BITS: usize = Pla::PAPER_ROWS * (2 * Pla::ROBOT_INPUTS + Pla::ROBOT_OUTPUTS);

/// A controller the robot can run.
#[pyclass(frozen, module = "gatebot")]
pub struct Controller {
    /// What it was read from: a path, `handcoded` or `bits`; the `controller` field of an
    /// evaluation.
    pub(crate) name: String,
    pub(crate) pla: Pla,
    pub(crate) table: task::Controller,
}

impl Controller {
    /// `pla` under `name`, refused (naming `name`) when it is not robot-sized.
    pub(crate) fn new(name: String, pla: Pla) -> PyResult<Self> {
        let table = task::Controller::from_pla(&pla).map_err(|e| bad(&name, e))?;
        Ok(Self { name, pla, table })
    }

    /// A robot-sized array of the paper's 50 rows from its architecture bits, bit 0 first.
    pub(crate) fn pla_of_bits(bits: impl ExactSizeIterator<Item = bool>) -> PyResult<Pla> {
        if bits.len() != BITS {
            return Err(bad(
                "bits",
                format!("{BITS} architecture bits expected, found {}", bits.len()),
            ));
        }
        let mut pla = Pla::empty(Pla::PAPER_ROWS, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS)
            .map_err(|e| bad("bits", e))?;
        for (k, bit) in bits.enumerate() {
            pla.set_bit(k, bit);
        }
        Ok(pla)
    }
}

#[pymethods]
impl Controller {
    /// A controller file (`gatebot-controller` JSON, as `best.json`), or `handcoded`.
    #[staticmethod]
    fn from_file(path: &str) -> PyResult<Self> {
        let text = match path {
            "handcoded" => handcoded::FILE.to_string(),
            _ => read_text(path)?,
        };
        let (_, pla) = ControllerFile::parse(&text).map_err(|e| bad(path, e))?;
        Self::new(path.to_string(), pla)
    }

    /// A controller of the paper's 50 rows from its 950 architecture bits (SPEC §3's order,
    /// bit 0 first): a string of `0` and `1`, or a numpy array of bool (or of 0 and 1).
    #[staticmethod]
    fn from_bits(bits: &Bound<'_, PyAny>) -> PyResult<Self> {
        let pla = if let Ok(text) = bits.extract::<String>() {
            Pla::from_bit_string(
                Pla::PAPER_ROWS,
                Pla::ROBOT_INPUTS,
                Pla::ROBOT_OUTPUTS,
                &text,
            )
            .map_err(|e| bad("bits", e))?
        } else if let Ok(array) = bits.extract::<PyReadonlyArray1<'_, bool>>() {
            Self::pla_of_bits(array.as_array().iter().copied())?
        } else if let Ok(array) = bits.extract::<PyReadonlyArray1<'_, u8>>() {
            let array = array.as_array();
            if let Some(k) = array.iter().position(|&b| b > 1) {
                return Err(bad("bits", format!("bit {k} is neither 0 nor 1")));
            }
            Self::pla_of_bits(array.iter().map(|&b| b == 1))?
        } else {
            return Err(bad(
                "bits",
                "expected a string of 0 and 1, or a 1-D numpy array of bool or uint8",
            ));
        };
        Self::new("bits".into(), pla)
    }

    /// The hand-coded controller of the paper's Fig. 11.
    #[staticmethod]
    fn handcoded() -> PyResult<Self> {
        Self::new("handcoded".into(), handcoded::pla())
    }

    /// What it was read from: a path, `handcoded` or `bits`.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The motion code (0–7, SPEC §2) for each of the 256 input states, as uint8.
    fn motion_table<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        PyArray1::from_slice(py, self.table.table())
    }

    /// The motion code for input state `x` (0–255).
    fn motion(&self, x: u8) -> u8 {
        self.table.motion(x) as u8
    }

    /// The architecture bits as a string of `0` and `1`, bit 0 first.
    fn bits(&self) -> String {
        self.pla.to_bit_string()
    }

    /// The architecture bits as a numpy bool array, bit 0 first.
    fn to_numpy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let bits: Vec<bool> = (0..self.pla.bit_len()).map(|k| self.pla.bit(k)).collect();
        PyArray1::from_vec(py, bits)
    }

    /// The controller file's JSON (`gatebot-controller`), which every command reads.
    fn to_json(&self) -> String {
        ControllerFile::new(&self.pla, serde_json::Map::new()).to_json()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.pla == other.pla
    }

    fn __repr__(&self) -> String {
        format!("Controller({:?}, {} rows)", self.name, self.pla.rows())
    }
}
