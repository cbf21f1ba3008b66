//! The gate-level evolvable hardware (paper §5, Fig. 3): a programmable logic array of an AND
//! array and an OR array whose fuses are the *architecture bits*, the GA's chromosome.
//!
//! Each AND row has two fuses per input (direct `xi` and inverse `¬xi`) and computes the
//! conjunction of what is connected to it; each output column ORs the rows connected to it. A row
//! with no AND fuse is the constant 1, a row with both fuses of one input the constant 0. The
//! paper's array is 50 rows × (2·8 + 3) = 950 bits; any size within [`Limits`] works.
//!
//! The bit order is the contract of SPEC §3: row-major, within a row bit `2i` is the direct fuse
//! of `xi`, bit `2i + 1` its inverse fuse, then one bit per output.
//!
//! Two evaluators compute the same function: [`Pla::truth_table`] evaluates all `2^n` inputs at
//! once with one bitset per literal (the *support* of each row is a hypercube, paper §6), and
//! [`Pla::eval_naive`] walks the rows for one input. Tests hold them equal.

use serde::{Deserialize, Serialize};

use thiserror::Error;

/// A controller (PLA) that cannot be built or read.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControllerError {
    /// The JSON text does not parse or lacks a required field.
    #[error("{0}")]
    Json(String),
    /// `format` is not `gatebot-controller`.
    #[error("format: expected \"gatebot-controller\", found {0:?}")]
    Format(String),
    /// `version` is not 1.
    #[error("version: expected 1, found {0}")]
    Version(u32),
    /// A size is out of its bounds.
    #[error("{field}: {value} is out of range {min}..={max}")]
    Size {
        /// `rows`, `inputs` or `outputs`.
        field: &'static str,
        /// The size asked for.
        value: usize,
        /// Smallest allowed.
        min: usize,
        /// Largest allowed.
        max: usize,
    },
    /// `bits` has the wrong length for the sizes.
    #[error("bits: expected {expected} characters (rows × (2·inputs + outputs)), found {found}")]
    BitsLength {
        /// rows × (2·inputs + outputs).
        expected: usize,
        /// Characters found.
        found: usize,
    },
    /// `bits` holds a character other than 0 and 1.
    #[error("bits: character {position} is not 0 or 1")]
    BitsCharacter {
        /// Index of the first bad character.
        position: usize,
    },
    /// A row connects an input or output beyond the array's size.
    #[error("row {row}: connects an input or output the array does not have")]
    RowOutOfRange {
        /// Index of the row.
        row: usize,
    },
    /// The robot needs 8 inputs and 3 outputs.
    #[error(
        "inputs/outputs: the robot needs 8 inputs and 3 outputs, this controller has {inputs} and {outputs}"
    )]
    NotRobotSized {
        /// Inputs of the controller.
        inputs: usize,
        /// Outputs of the controller.
        outputs: usize,
    },
}

/// The largest arrays gatebot builds; sizes are checked against these before allocating.
#[derive(Debug, Clone, Copy)]
pub struct Limits;

impl Limits {
    /// Most AND rows of a controller.
    pub const MAX_ROWS: usize = 4096;
    /// Most inputs (the truth table has `2^inputs` entries).
    pub const MAX_INPUTS: usize = 16;
    /// Most outputs.
    pub const MAX_OUTPUTS: usize = 16;
}

/// One row of the AND array with its OR fuses, as bit masks over inputs and outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Row {
    /// Bit `i` set: the direct fuse of input `xi` is connected.
    pub direct: u32,
    /// Bit `i` set: the inverse fuse of input `xi` is connected.
    pub inverse: u32,
    /// Bit `j` set: this row drives output `yj`.
    pub or: u32,
}

impl Row {
    /// The row with these direct, inverse and OR fuse masks.
    pub const fn new(direct: u32, inverse: u32, or: u32) -> Self {
        Self {
            direct,
            inverse,
            or,
        }
    }

    /// True when some input has both fuses connected: the product is the constant 0.
    pub fn is_contradictory(&self) -> bool {
        self.direct & self.inverse != 0
    }

    /// Whether the product term is true for input state `x` (bit `i` of `x` is `xi`).
    pub fn product(&self, x: u32) -> bool {
        // every direct literal needs xi = 1, every inverse literal needs xi = 0
        (x & self.direct) == self.direct && (x & self.inverse) == 0
    }
}

/// A programmable logic array: `rows` AND rows over `inputs` inputs, OR-ed into `outputs`.
///
/// # Example
///
/// ```
/// use gatebot_core::ehw::pla::{Pla, Row};
///
/// // over 2 inputs and 3 outputs: y0 = x0 ∧ ¬x1, y2 = x1
/// let rows = vec![Row::new(0b01, 0b10, 0b001), Row::new(0b10, 0, 0b100)];
/// let pla = Pla::from_rows(2, 3, rows).unwrap();
/// let bits = pla.to_bit_string(); // each row: x0 ¬x0 x1 ¬x1, then y0 y1 y2
/// assert_eq!(bits, "10011000010001");
/// assert_eq!(Pla::from_bit_string(2, 2, 3, &bits), Ok(pla.clone()));
/// let table = pla.truth_table();
/// assert_eq!((0..4).map(|x| table.output(x)).collect::<Vec<_>>(), [0, 1, 4, 4]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Pla {
    inputs: usize,
    outputs: usize,
    rows: Vec<Row>,
}

impl Pla {
    /// The paper's array: 50 rows, 8 inputs, 3 outputs (950 architecture bits).
    pub const PAPER_ROWS: usize = 50;
    /// Inputs of the robot controller: 6 proximity bits and 2 target-sector bits.
    pub const ROBOT_INPUTS: usize = 8;
    /// Outputs of the robot controller: the 3 bits of the motion code.
    pub const ROBOT_OUTPUTS: usize = 3;

    /// An array of the given size with every fuse open (every row the constant 1, driving
    /// nothing, so every output is 0).
    ///
    /// # Errors
    ///
    /// [`ControllerError::Size`] naming the first of `rows`, `inputs` and `outputs` outside
    /// `1..=`[`Limits`]' bound.
    pub fn empty(rows: usize, inputs: usize, outputs: usize) -> Result<Self, ControllerError> {
        check_size(rows, inputs, outputs)?;
        Ok(Self {
            inputs,
            outputs,
            rows: vec![Row::default(); rows],
        })
    }

    /// An array made of the given rows; masks may not name inputs or outputs beyond the size.
    ///
    /// # Errors
    ///
    /// [`ControllerError::Size`] as [`Pla::empty`] (the rows counted from `rows`), or
    /// [`ControllerError::RowOutOfRange`] naming the first row whose masks set a bit at or
    /// beyond `inputs` (direct, inverse) or `outputs` (OR).
    pub fn from_rows(
        inputs: usize,
        outputs: usize,
        rows: Vec<Row>,
    ) -> Result<Self, ControllerError> {
        check_size(rows.len(), inputs, outputs)?;
        let in_mask = low_mask(inputs);
        let out_mask = low_mask(outputs);
        if let Some(r) = rows
            .iter()
            .position(|r| (r.direct | r.inverse) & !in_mask != 0 || r.or & !out_mask != 0)
        {
            return Err(ControllerError::RowOutOfRange { row: r });
        }
        Ok(Self {
            inputs,
            outputs,
            rows,
        })
    }

    /// Number of AND rows.
    pub fn rows(&self) -> usize {
        self.rows.len()
    }

    /// Number of inputs `n`.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of outputs `m`.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Architecture bits per row: `2n + m`.
    pub fn row_width(&self) -> usize {
        2 * self.inputs + self.outputs
    }

    /// Total architecture bits: `rows × (2n + m)`.
    pub fn bit_len(&self) -> usize {
        self.rows.len() * self.row_width()
    }

    /// The rows of the array.
    pub fn row_slice(&self) -> &[Row] {
        &self.rows
    }

    /// The rows of the array, to change fuses in place. Crate-only: every fuse set must stay
    /// within the array's inputs and outputs, which the evaluators rely on (outside the crate,
    /// [`Pla::from_rows`] checks the rows and [`Pla::set_bit`] can only name real fuses).
    pub(crate) fn rows_mut(&mut self) -> &mut [Row] {
        &mut self.rows
    }

    /// Opens both fuses of every input of `mask` (bit i = input xi) in every AND row: the
    /// circuit no longer reads those inputs, so its truth table is the same whatever they are
    /// (how the robot rewires itself round a failed sensor).
    pub fn disconnect_inputs(&mut self, mask: u32) {
        for row in &mut self.rows {
            row.direct &= !mask;
            row.inverse &= !mask;
        }
    }

    /// Architecture bit `k` in the SPEC §3 order.
    ///
    /// # Panics
    ///
    /// When `k` ≥ [`Pla::bit_len`].
    pub fn bit(&self, k: usize) -> bool {
        let (row, col) = (k / self.row_width(), k % self.row_width());
        let r = &self.rows[row];
        if col < 2 * self.inputs {
            let mask = if col % 2 == 0 { r.direct } else { r.inverse };
            mask >> (col / 2) & 1 == 1
        } else {
            r.or >> (col - 2 * self.inputs) & 1 == 1
        }
    }

    /// Sets architecture bit `k` in the SPEC §3 order.
    ///
    /// # Panics
    ///
    /// When `k` ≥ [`Pla::bit_len`].
    pub fn set_bit(&mut self, k: usize, value: bool) {
        let width = self.row_width();
        let inputs = self.inputs;
        let (row, col) = (k / width, k % width);
        let r = &mut self.rows[row];
        let (mask, bit) = if col < 2 * inputs {
            let m = if col % 2 == 0 {
                &mut r.direct
            } else {
                &mut r.inverse
            };
            (m, col / 2)
        } else {
            (&mut r.or, col - 2 * inputs)
        };
        if value {
            *mask |= 1 << bit;
        } else {
            *mask &= !(1 << bit);
        }
    }

    /// The architecture bits as a string of `0` and `1`, bit 0 first.
    pub fn to_bit_string(&self) -> String {
        let digit = |mask: u32, i: usize| if mask >> i & 1 == 1 { '1' } else { '0' };
        let mut bits = String::with_capacity(self.bit_len());
        for row in &self.rows {
            for i in 0..self.inputs {
                bits.push(digit(row.direct, i));
                bits.push(digit(row.inverse, i));
            }
            bits.extend((0..self.outputs).map(|j| digit(row.or, j)));
        }
        bits
    }

    /// Parses architecture bits (bit 0 first) for an array of the given size.
    ///
    /// # Errors
    ///
    /// [`ControllerError::Size`] as [`Pla::empty`]; [`ControllerError::BitsLength`] when
    /// `bits` is not `rows × (2·inputs + outputs)` bytes long; [`ControllerError::BitsCharacter`]
    /// at the byte index of the first character other than `0` and `1`.
    pub fn from_bit_string(
        rows: usize,
        inputs: usize,
        outputs: usize,
        bits: &str,
    ) -> Result<Self, ControllerError> {
        let mut pla = Self::empty(rows, inputs, outputs)?;
        let expected = pla.bit_len();
        if bits.len() != expected {
            return Err(ControllerError::BitsLength {
                expected,
                found: bits.chars().count(),
            });
        }
        for (k, c) in bits.bytes().enumerate() {
            match c {
                b'0' => {}
                b'1' => pla.set_bit(k, true),
                _ => return Err(ControllerError::BitsCharacter { position: k }),
            }
        }
        Ok(pla)
    }

    /// Parses the architecture bits of a robot-sized array (8 inputs, 3 outputs) of as many
    /// rows as `bits` makes (at least one).
    ///
    /// # Errors
    ///
    /// As [`Pla::from_bit_string`].
    pub fn robot_from_bit_string(bits: &str) -> Result<Self, ControllerError> {
        let row_bits = 2 * Self::ROBOT_INPUTS + Self::ROBOT_OUTPUTS;
        let rows = (bits.len() / row_bits).max(1);
        Self::from_bit_string(rows, Self::ROBOT_INPUTS, Self::ROBOT_OUTPUTS, bits)
    }

    /// Evaluates the array on one input state, row by row (the reference evaluator).
    /// Bit `i` of `x` is `xi`; bit `j` of the result is `yj`.
    pub fn eval_naive(&self, x: u32) -> u32 {
        let mut y = 0;
        for row in &self.rows {
            let mut product = true;
            for i in 0..self.inputs {
                let xi = x >> i & 1 == 1;
                if row.direct >> i & 1 == 1 && !xi {
                    product = false;
                }
                if row.inverse >> i & 1 == 1 && xi {
                    product = false;
                }
            }
            if product {
                y |= row.or;
            }
        }
        y
    }

    /// The support of each row: the set of input states where its product is 1, as a bitset
    /// over the `2^n` input indices (bit `x` of the set is the product at input `x`).
    pub fn row_supports(&self) -> Vec<Bitset> {
        let literals = Literals::new(self.inputs);
        self.rows.iter().map(|r| literals.support(r)).collect()
    }

    /// The whole function at once: the support of each output, the union of the supports of
    /// the rows connected to it (paper §6).
    pub fn truth_table(&self) -> TruthTable {
        let literals = Literals::new(self.inputs);
        let words = literals.words();
        let mut supports = vec![Bitset::zeros(words); self.outputs];
        for row in &self.rows {
            if row.or == 0 || row.is_contradictory() {
                continue;
            }
            let support = literals.support(row);
            for (j, out) in supports.iter_mut().enumerate() {
                if row.or >> j & 1 == 1 {
                    out.or_assign(&support);
                }
            }
        }
        TruthTable {
            inputs: self.inputs,
            supports,
        }
    }

    /// The motion code for each of the 256 input states of the robot controller
    /// (`y0 + 2·y1 + 4·y2`). Only for the robot's 8-input, 3-output arrays.
    ///
    /// # Panics
    ///
    /// In builds with debug assertions, when the array is not 8 inputs by 3 outputs (without
    /// them the table means nothing).
    ///
    /// The fixed-size twin of [`Pla::truth_table`]. The 256 states are 4 words of 64: word
    /// `q = x6 + 2·x7` holds the states of x0..x5 as bit index. A row's support within a word is
    /// one mask, the states that have every input of its direct fuses among x0..x5 (one
    /// looked-up mask) and none of its inverse fuses (another); which words it is in depends on
    /// its x6, x7 fuses alone, and which outputs on its OR fuses. So rows are first OR-ed by
    /// (x6 x7 fuses, OR fuses), and each word gathers the sums of the 4 x6 x7 fuse patterns it
    /// allows. No branch per row: a contradictory row's support is empty, or its x6 x7 fuses
    /// allow no word.
    pub fn motion_table(&self) -> [u8; 256] {
        debug_assert_eq!((self.inputs, self.outputs), (8, 3));
        // sums[or << 4 | high]: the rows of OR fuses `or` and x6 x7 fuses `high`
        let mut sums = [0u64; 128];
        for row in &self.rows {
            let (direct, inverse) = (row.direct, row.inverse);
            let low = HAS_ALL[(direct & 63) as usize] & HAS_NONE[(inverse & 63) as usize];
            // the fuses of x6 and x7, `direct + 4·inverse` (the array has 8 inputs)
            let high = direct >> 6 | inverse >> 4 & 12;
            sums[((row.or << 4 | high) & 127) as usize] |= low;
        }
        let mut table = [0u8; 256];
        for (highs, chunk) in WORD_FUSES.iter().zip(table.chunks_exact_mut(64)) {
            // output yj of a state: some row with OR fuse j covers it
            let mut y = [0u64; 3];
            for or in 1..8 {
                let sum = highs.iter().fold(0, |w, &high| w | sums[or << 4 | high]);
                for (j, out) in y.iter_mut().enumerate() {
                    if or >> j & 1 == 1 {
                        *out |= sum;
                    }
                }
            }
            // transpose: byte x gathers bit x of the three outputs
            for (k, bytes) in chunk.chunks_exact_mut(8).enumerate() {
                let byte = |j: usize| SPREAD[(y[j] >> (8 * k) & 0xff) as usize];
                let codes = byte(0) | byte(1) << 1 | byte(2) << 2;
                bytes.copy_from_slice(&codes.to_le_bytes());
            }
        }
        table
    }
}

/// The truth table of a [`Pla`]: for each output, its support over the `2^n` input states.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TruthTable {
    inputs: usize,
    supports: Vec<Bitset>,
}

impl TruthTable {
    /// The outputs for input state `x`, bit `j` for `yj`.
    pub fn output(&self, x: u32) -> u32 {
        self.supports
            .iter()
            .enumerate()
            .map(|(j, s)| (s.get(x as usize) as u32) << j)
            .fold(0, |a, b| a | b)
    }

    /// Number of input states, `2^n`.
    pub fn len(&self) -> usize {
        1 << self.inputs
    }

    /// Never true: a table has at least one input state.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The support of output `j`.
    pub fn support(&self, j: usize) -> &Bitset {
        &self.supports[j]
    }
}

/// A fixed-length set of input states, 64 to a word.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Bitset {
    words: Vec<u64>,
}

impl Bitset {
    fn zeros(words: usize) -> Self {
        Self {
            words: vec![0; words],
        }
    }

    /// Whether state `x` is in the set.
    pub fn get(&self, x: usize) -> bool {
        self.words[x / 64] >> (x % 64) & 1 == 1
    }

    /// Number of states in the set.
    pub fn count(&self) -> u32 {
        self.words.iter().map(|w| w.count_ones()).sum()
    }

    /// Whether every state of `self` is in `other`.
    pub fn is_subset(&self, other: &Bitset) -> bool {
        self.words
            .iter()
            .zip(&other.words)
            .all(|(a, b)| a & !b == 0)
    }

    /// The states of the set, in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.words.len() * 64).filter(|&x| self.get(x))
    }

    fn or_assign(&mut self, other: &Bitset) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a |= b;
        }
    }
}

/// The bitset of each direct literal `xi` over all input states, and the mask of valid states.
struct Literals {
    direct: Vec<Bitset>,
    all: Bitset,
}

impl Literals {
    fn new(inputs: usize) -> Self {
        let states = 1usize << inputs;
        let words = states.div_ceil(64);
        let all = Bitset {
            words: (0..words)
                .map(|w| {
                    let bits = (states - 64 * w).min(64);
                    low_mask64(bits)
                })
                .collect(),
        };
        let direct = (0..inputs)
            .map(|i| {
                let mut s = Bitset::zeros(words);
                for x in 0..states {
                    if x >> i & 1 == 1 {
                        s.words[x / 64] |= 1 << (x % 64);
                    }
                }
                s
            })
            .collect();
        Self { direct, all }
    }

    fn words(&self) -> usize {
        self.all.words.len()
    }

    /// The hypercube where the row's product is 1.
    fn support(&self, row: &Row) -> Bitset {
        let mut s = self.all.clone();
        for (i, lit) in self.direct.iter().enumerate() {
            let (d, n) = (row.direct >> i & 1 == 1, row.inverse >> i & 1 == 1);
            for (w, (a, l)) in s.words.iter_mut().zip(&lit.words).enumerate() {
                if d {
                    *a &= l;
                }
                if n {
                    *a &= !l & self.all.words[w];
                }
            }
        }
        s
    }
}

/// For each set `m` of x0..x5 (bit i for xi), the states among the 64 of x0..x5 (as bit
/// index) where every input of `m` is 1: where a row whose direct fuses are `m` can be true.
const HAS_ALL: [u64; 64] = states_where(true);
/// For each set `m` of x0..x5, the states where every input of `m` is 0: where a row whose
/// inverse fuses are `m` can be true.
const HAS_NONE: [u64; 64] = states_where(false);

/// For each set `m` of x0..x5, the states `x` of x0..x5 where every input of `m` is 1 (`all`)
/// or every one is 0, as a bit mask.
const fn states_where(all: bool) -> [u64; 64] {
    let mut states = [0u64; 64];
    let mut m = 0;
    while m < 64 {
        let mut x = 0;
        while x < 64 {
            if x & m == if all { m } else { 0 } {
                states[m] |= 1 << x;
            }
            x += 1;
        }
        m += 1;
    }
    states
}

/// For each word `q = x6 + 2·x7`, the four x6 x7 fuse patterns (`direct + 4·inverse`, 2 bits
/// each) whose product is true there: direct fuses within `q`, inverse fuses outside it.
const WORD_FUSES: [[usize; 4]; 4] = {
    let mut fuses = [[0usize; 4]; 4];
    let mut q = 0;
    while q < 4 {
        let (mut k, mut high) = (0, 0);
        while high < 16 {
            let (direct, inverse) = (high & 3, high >> 2);
            if q & direct == direct && q & inverse == 0 {
                fuses[q][k] = high;
                k += 1;
            }
            high += 1;
        }
        q += 1;
    }
    fuses
};

/// For each byte `b`, the word whose byte `k` is bit `k` of `b`.
const SPREAD: [u64; 256] = {
    let mut spread = [0u64; 256];
    let mut b = 0;
    while b < 256 {
        let mut k = 0;
        while k < 8 {
            spread[b] |= ((b as u64 >> k) & 1) << (8 * k);
            k += 1;
        }
        b += 1;
    }
    spread
};

fn low_mask(n: usize) -> u32 {
    if n >= 32 { u32::MAX } else { (1u32 << n) - 1 }
}

fn low_mask64(n: usize) -> u64 {
    if n >= 64 { u64::MAX } else { (1u64 << n) - 1 }
}

fn check_size(rows: usize, inputs: usize, outputs: usize) -> Result<(), ControllerError> {
    let checks = [
        ("rows", rows, 1, Limits::MAX_ROWS),
        ("inputs", inputs, 1, Limits::MAX_INPUTS),
        ("outputs", outputs, 1, Limits::MAX_OUTPUTS),
    ];
    for (field, value, min, max) in checks {
        if value < min || value > max {
            return Err(ControllerError::Size {
                field,
                value,
                min,
                max,
            });
        }
    }
    Ok(())
}

/// The controller file of SPEC §3: a PLA with its provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerFile {
    /// Always `gatebot-controller`.
    pub format: String,
    /// Always 1.
    pub version: u32,
    /// AND rows.
    pub rows: usize,
    /// Inputs.
    pub inputs: usize,
    /// Outputs.
    pub outputs: usize,
    /// The architecture bits, bit 0 first.
    pub bits: String,
    /// Other fields (fitness, world, seed, generation, ...), kept as they are.
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

impl ControllerFile {
    /// The `format` value of a controller file.
    pub const FORMAT: &'static str = "gatebot-controller";
    /// The `version` value of a controller file.
    pub const VERSION: u32 = 1;

    /// A controller file for `pla` with the given extra fields.
    pub fn new(pla: &Pla, extra: serde_json::Map<String, serde_json::Value>) -> Self {
        Self {
            format: Self::FORMAT.to_string(),
            version: Self::VERSION,
            rows: pla.rows(),
            inputs: pla.inputs(),
            outputs: pla.outputs(),
            bits: pla.to_bit_string(),
            extra,
        }
    }

    /// Parses and checks a controller file's JSON text.
    ///
    /// # Errors
    ///
    /// [`ControllerError::Json`] with serde_json's message when `text` is not JSON of a
    /// controller file (a field missing, of the wrong type); else [`ControllerFile::to_pla`]'s.
    pub fn parse(text: &str) -> Result<(Self, Pla), ControllerError> {
        let file: Self =
            serde_json::from_str(text).map_err(|e| ControllerError::Json(e.to_string()))?;
        let pla = file.to_pla()?;
        Ok((file, pla))
    }

    /// Checks `format` and `version` and decodes the bits.
    ///
    /// # Errors
    ///
    /// [`ControllerError::Format`] when `format` is not [`Self::FORMAT`],
    /// [`ControllerError::Version`] when `version` is not [`Self::VERSION`]; else
    /// [`Pla::from_bit_string`]'s errors for `rows`, `inputs`, `outputs` and `bits`.
    pub fn to_pla(&self) -> Result<Pla, ControllerError> {
        if self.format != Self::FORMAT {
            return Err(ControllerError::Format(self.format.clone()));
        }
        if self.version != Self::VERSION {
            return Err(ControllerError::Version(self.version));
        }
        Pla::from_bit_string(self.rows, self.inputs, self.outputs, &self.bits)
    }

    /// The file as pretty JSON text, ending in a newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a controller file serialises");
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The motion table row by row, the definition: the rows true at `x` OR their OR fuses.
    fn reference_motions(pla: &Pla) -> [u8; 256] {
        std::array::from_fn(|x| {
            pla.row_slice()
                .iter()
                .filter(|r| r.product(x as u32))
                .fold(0, |y, r| y | r.or) as u8
        })
    }

    /// Random robot-sized PLAs, with rows of every kind forced in: all fuses connected (a
    /// contradictory row driving every output), none (the constant 1 driving nothing), every
    /// AND fuse and no OR fuse, no AND fuse and every OR fuse, one literal of x6 or x7.
    #[test]
    fn motion_table_is_the_row_by_row_definition() {
        use rand::{RngExt, SeedableRng};
        let mut rng = crate::rng::Prng::seed_from_u64(16);
        let special = [
            Row::new(0xff, 0xff, 7),
            Row::new(0, 0, 0),
            Row::new(0xff, 0xff, 0),
            Row::new(0, 0, 7),
            Row::new(1 << 6, 0, 1),
            Row::new(0, 1 << 7, 2),
            Row::new(1 << 7, 1 << 6, 4),
            Row::new(1 << 6, 1 << 6, 7),
        ];
        for case in 0..3000 {
            let rows: usize = rng.random_range(1..=60);
            let density = [0.05, 0.2, 0.5][case % 3];
            let mask = |rng: &mut crate::rng::Prng, bits: u32| {
                (0..bits).fold(0, |m, b| m | u32::from(rng.random_bool(density)) << b)
            };
            let mut rows: Vec<Row> = (0..rows)
                .map(|_| Row::new(mask(&mut rng, 8), mask(&mut rng, 8), mask(&mut rng, 3)))
                .collect();
            if case % 2 == 0 {
                let at = rng.random_range(0..rows.len());
                rows.insert(at, special[case / 2 % special.len()]);
            }
            let pla = Pla::from_rows(8, 3, rows).unwrap();
            assert_eq!(pla.motion_table(), reference_motions(&pla), "case {case}");
        }
        for row in special {
            let pla = Pla::from_rows(8, 3, vec![row; 50]).unwrap();
            assert_eq!(pla.motion_table(), reference_motions(&pla), "{row:?}");
        }
    }

    #[test]
    fn empty_row_is_constant_one() {
        let pla = Pla::from_rows(8, 3, vec![Row::new(0, 0, 0b101)]).unwrap();
        let tt = pla.truth_table();
        for x in 0..256 {
            assert_eq!(tt.output(x), 0b101);
            assert_eq!(pla.eval_naive(x), 0b101);
        }
        assert_eq!(pla.row_supports()[0].count(), 256);
    }

    #[test]
    fn contradictory_row_is_constant_zero() {
        // x3 and ¬x3 on one row
        let pla = Pla::from_rows(8, 3, vec![Row::new(1 << 3, 1 << 3 | 1, 0b111)]).unwrap();
        let tt = pla.truth_table();
        for x in 0..256 {
            assert_eq!(tt.output(x), 0);
            assert_eq!(pla.eval_naive(x), 0);
        }
        assert_eq!(pla.row_supports()[0].count(), 0);
    }

    #[test]
    fn single_literal_row_covers_half() {
        let pla = Pla::from_rows(8, 3, vec![Row::new(0, 1 << 7, 0b010)]).unwrap();
        let tt = pla.truth_table();
        assert_eq!(tt.support(1).count(), 128);
        assert!(tt.support(1).iter().all(|x| x < 128));
        assert_eq!(tt.support(0).count(), 0);
    }

    #[test]
    fn bit_order_follows_spec() {
        let mut pla = Pla::empty(2, 8, 3).unwrap();
        pla.set_bit(19 + 5, true); // row 1, inverse fuse of x2
        pla.set_bit(19 + 17, true); // row 1, OR fuse to y1
        pla.set_bit(0, true); // row 0, direct fuse of x0
        assert_eq!(pla.row_slice()[1], Row::new(0, 1 << 2, 1 << 1));
        assert_eq!(pla.row_slice()[0], Row::new(1, 0, 0));
        let s = pla.to_bit_string();
        assert_eq!(s.len(), 38);
        assert_eq!(s.find('1'), Some(0));
        let back = Pla::from_bit_string(2, 8, 3, &s).unwrap();
        assert_eq!(back, pla);
    }

    #[test]
    fn the_bit_string_is_every_bit_in_order() {
        let mut pla = Pla::empty(5, 8, 3).unwrap();
        for k in (0..pla.bit_len()).filter(|k| k * 7 % 3 == 0 || k % 11 == 4) {
            pla.set_bit(k, true);
        }
        let bits: String = (0..pla.bit_len())
            .map(|k| if pla.bit(k) { '1' } else { '0' })
            .collect();
        assert_eq!(pla.to_bit_string(), bits);
    }

    #[test]
    fn small_tables_mask_unused_states() {
        // 3 inputs: 8 states in a 64-bit word; an empty row covers exactly 8
        let pla = Pla::from_rows(3, 1, vec![Row::new(0, 0, 1), Row::new(0, 0b100, 1)]).unwrap();
        assert_eq!(pla.truth_table().support(0).count(), 8);
        assert_eq!(pla.row_supports()[1].count(), 4);
    }

    #[test]
    fn sizes_are_bounded_before_allocation() {
        let err = Pla::from_bit_string(1_000_000_000_000, 8, 3, "").unwrap_err();
        assert!(matches!(err, ControllerError::Size { field: "rows", .. }));
        assert!(Pla::empty(50, 17, 3).is_err());
        assert!(Pla::empty(50, 8, 0).is_err());
    }

    #[test]
    fn bit_string_errors() {
        assert!(matches!(
            Pla::from_bit_string(1, 8, 3, "0101"),
            Err(ControllerError::BitsLength {
                expected: 19,
                found: 4
            })
        ));
        let bad = "0".repeat(18) + "2";
        assert!(matches!(
            Pla::from_bit_string(1, 8, 3, &bad),
            Err(ControllerError::BitsCharacter { position: 18 })
        ));
    }

    #[test]
    fn controller_file_round_trip() {
        let pla = Pla::from_rows(8, 3, vec![Row::new(3, 4, 5), Row::new(0, 0, 2)]).unwrap();
        let mut extra = serde_json::Map::new();
        extra.insert("seed".into(), 7.into());
        let text = ControllerFile::new(&pla, extra).to_json();
        let (file, back) = ControllerFile::parse(&text).unwrap();
        assert_eq!(back, pla);
        assert_eq!(file.extra["seed"], 7);
    }

    #[test]
    fn controller_file_refuses_wrong_format_and_version() {
        let pla = Pla::empty(1, 8, 3).unwrap();
        let mut file = ControllerFile::new(&pla, Default::default());
        file.format = "other".into();
        assert!(matches!(file.to_pla(), Err(ControllerError::Format(_))));
        file.format = ControllerFile::FORMAT.into();
        file.version = 2;
        assert!(matches!(file.to_pla(), Err(ControllerError::Version(2))));
    }

    /// A circuit with inputs disconnected computes the same motion whatever those inputs are.
    #[test]
    fn disconnected_inputs_are_not_read() {
        let mut pla = crate::ehw::handcoded::pla();
        pla.disconnect_inputs(0b0110);
        let table = pla.motion_table();
        for x in 0..256usize {
            assert_eq!(table[x], table[x & !0b0110], "state {x}");
        }
        assert_ne!(table, crate::ehw::handcoded::pla().motion_table());
    }
}
