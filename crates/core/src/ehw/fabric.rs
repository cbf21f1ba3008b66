//! The reconfigurable gate-level EHW (paper §5, Fig. 3): the AND and OR arrays whose fuses are
//! the architecture bits, held in a register that a serial configuration chain loads, so that
//! any controller of the fabric's size runs on it after its [`bitstream`] is shifted in — the
//! paper's "download" of a chromosome into the evolvable hardware board.
//!
//! - [`fabric`]: module `gatebot_ehw`, a `rows × (2n + m)`-bit fuse register loaded through
//!   the chain, and the arrays evaluated combinationally from it.
//! - [`bitstream`]: the architecture bits one per line, bit 0 first — the order they are
//!   shifted into the fabric, and a file `$readmemb` reads.
//!
//! The arrays' text is shared with the FPGA top level of [`crate::ehw::fpga`], which double
//! buffers the same chain.

use std::fmt::Write as _;

use crate::ehw::export::Provenance;
use crate::ehw::pla::Pla;

/// The AND and OR arrays in Verilog, combinational from `fuse[BITS-1:0]` (fuse `k` is
/// architecture bit `k`, SPEC §3) and `x`, driving `y`; the localparams `ROWS`, `N`, `M` and
/// `W` must be declared before it.
pub(crate) const ARRAYS: &str =
    "  // AND array: row r is 1 when each of its connected literals is 1
  wire [ROWS-1:0] product;
  genvar r, i, j;
  generate
    for (r = 0; r < ROWS; r = r + 1) begin : and_row
      wire [N-1:0] ok;
      for (i = 0; i < N; i = i + 1) begin : literal
        assign ok[i] = (x[i] | ~fuse[r*W + 2*i]) & (~x[i] | ~fuse[r*W + 2*i + 1]);
      end
      assign product[r] = &ok;
    end
    // OR array: output j is 1 when a row connected to it is 1
    for (j = 0; j < M; j = j + 1) begin : or_column
      wire [ROWS-1:0] term;
      for (r = 0; r < ROWS; r = r + 1) begin : connect
        assign term[r] = product[r] & fuse[r*W + 2*N + j];
      end
      assign y[j] = |term;
    end
  endgenerate
";

/// The reconfigurable EHW of the controller's size: Verilog-2001 module
/// `gatebot_ehw(input cfg_clk, input cfg_en, input cfg_in, input [n-1:0] x, output [m-1:0] y)`.
///
/// It holds a `rows × (2n + m)`-bit fuse register, `fuse[k]` being architecture bit `k` in the
/// SPEC §3 order. While `cfg_en` is high, each rising edge of `cfg_clk` shifts one bit in from
/// `cfg_in`: the new bit enters at the top, `fuse[BITS-1]`, and every bit moves one place
/// down, so after `BITS` clocks the first bit shifted in sits in `fuse[0]`. Shifting in the
/// [`bitstream`] (bit 0 first) therefore leaves fuse `k` holding bit `k`. The AND and OR
/// arrays are combinational from the fuses and `x`, built with generate loops.
///
/// The module depends only on the sizes; the controller names them in the header.
pub fn fabric(pla: &Pla, provenance: &Provenance) -> String {
    let (rows, n, m) = (pla.rows(), pla.inputs(), pla.outputs());
    let bits = pla.bit_len();
    let w = pla.row_width();
    let mut out = String::new();
    out.push_str(
        "// gatebot_ehw: the reconfigurable gate-level evolvable hardware (Keymeulen et al. 1998,\n\
         // §5, Fig. 3): an AND array and an OR array whose fuses are the architecture bits.\n",
    );
    let _ = writeln!(
        out,
        "// size: {rows} rows x (2*{n} + {m}) = {bits} architecture bits, taken from:"
    );
    provenance.header("//   ", &mut out);
    let _ = write!(
        out,
        "// Configuration: hold cfg_en high and give {bits} rising edges of cfg_clk, presenting\n\
         // architecture bit k on cfg_in at edge k (bit 0 first, the order of the bitstream file);\n\
         // afterwards fuse[k] holds bit k. With cfg_en low the fuses keep their values.\n\
         // Bit order (SPEC §3): row r holds bits r*{w} .. r*{w}+{}: bit r*{w}+2i is the direct fuse\n\
         // of x[i], bit r*{w}+2i+1 its inverse fuse, bit r*{w}+{}+j the OR fuse to y[j]. A row with\n\
         // no AND fuse is the constant 1; a row with both fuses of one input the constant 0.\n",
        w - 1,
        2 * n
    );
    let _ = writeln!(
        out,
        "module gatebot_ehw(input cfg_clk, input cfg_en, input cfg_in, input [{}:0] x, output [{}:0] y);",
        n - 1,
        m - 1
    );
    let _ = write!(
        out,
        "  localparam integer ROWS = {rows};
  localparam integer N = {n};
  localparam integer M = {m};
  localparam integer W = 2 * N + M;
  localparam integer BITS = ROWS * W;

  // the configuration chain: a new bit enters at fuse[BITS-1] and every bit moves down one
  // place per clock, so the first bit shifted in ends in fuse[0]
  reg [BITS-1:0] fuse;
  always @(posedge cfg_clk)
    if (cfg_en)
      fuse <= {{cfg_in, fuse[BITS-1:1]}};

"
    );
    out.push_str(ARRAYS);
    out.push_str("endmodule\n");
    out
}

/// The architecture bits one per line (`0` or `1`), bit 0 first: the order they are shifted
/// into [`fabric`], and a file for `$readmemb` into a memory `reg b [0:BITS-1]`.
pub fn bitstream(pla: &Pla) -> String {
    let mut out = String::with_capacity(2 * pla.bit_len());
    for k in 0..pla.bit_len() {
        out.push(if pla.bit(k) { '1' } else { '0' });
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::pla::Row;

    fn sample() -> Pla {
        Pla::from_rows(
            4,
            2,
            vec![
                Row::new(0b0001, 0b1000, 0b01),
                Row::new(0b0010, 0b0010, 0b11),
                Row::new(0b0100, 0, 0),
                Row::new(0, 0b0100, 0b01),
            ],
        )
        .unwrap()
    }

    #[test]
    fn bitstream_is_the_bits_one_per_line() {
        let pla = sample();
        let b = bitstream(&pla);
        let joined: String = b.lines().collect();
        assert_eq!(joined, pla.to_bit_string());
        assert_eq!(b.lines().count(), pla.bit_len());
    }

    #[test]
    fn fabric_is_sized_by_the_controller() {
        let f = fabric(&sample(), &Provenance::new("s"));
        assert!(f.contains(
            "module gatebot_ehw(input cfg_clk, input cfg_en, input cfg_in, input [3:0] x, output [1:0] y);"
        ));
        assert!(f.contains("localparam integer ROWS = 4;"));
        assert!(f.contains("localparam integer N = 4;"));
        assert!(f.contains("localparam integer M = 2;"));
        assert!(f.contains("fuse <= {cfg_in, fuse[BITS-1:1]};"));
    }
}
