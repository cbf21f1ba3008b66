//! Hardware export (paper §5, Fig. 3): the Verilog and the Berkeley PLA compute the array's
//! truth table, the bitstream is the architecture bits in shift order, and PLA files read back.
//! (The EDA tools check the same files in the CLI's tests; these need no tool.)

use gatebot_core::ehw::export::{self, PlaType, Provenance};
use gatebot_core::ehw::fabric;
use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::{ControllerFile, Pla, Row};
use proptest::prelude::*;

const EVOLVED: &str = include_str!("../../../tests/data/evolved-convex.json");
const ROBOT1: &str = include_str!("../../../tests/data/robot1_in.esp");

/// A random row: any fuses, with empty and contradictory rows forced in now and then.
fn row(inputs: usize, outputs: usize) -> impl Strategy<Value = Row> {
    let (in_mask, out_mask) = ((1u32 << inputs) - 1, (1u32 << outputs) - 1);
    (any::<u32>(), any::<u32>(), any::<u32>(), 0..6u8).prop_map(move |(d, n, o, kind)| {
        let (direct, inverse) = match kind {
            0 => (0, 0),
            1 => (d | 1, n | 1),
            _ => (d & !n, n & !d),
        };
        Row {
            direct: direct & in_mask,
            inverse: inverse & in_mask,
            or: o & out_mask,
        }
    })
}

fn any_pla() -> impl Strategy<Value = Pla> {
    (1..=9usize, 1..=4usize).prop_flat_map(|(i, o)| {
        prop::collection::vec(row(i, o), 1..=30)
            .prop_map(move |rows| Pla::from_rows(i, o, rows).unwrap())
    })
}

/// Evaluates the `assign` statements of an exported `gatebot_ctrl` on input state `x`: a tiny
/// reader of exactly the subset of Verilog that [`export::verilog`] writes.
fn eval_verilog(text: &str, outputs: usize, x: u32) -> u32 {
    let body: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| l.split("//").next().unwrap())
        .collect::<Vec<_>>()
        .join(" ");
    let mut y = 0;
    for statement in body.split(';') {
        let Some(rest) = statement.trim().strip_prefix("assign y[") else {
            continue;
        };
        let (j, expr) = rest.split_once("] =").unwrap();
        let j: usize = j.parse().unwrap();
        assert!(j < outputs);
        let value = expr.split('|').any(|term| {
            let term = term.trim().trim_start_matches('(').trim_end_matches(')');
            match term {
                "1'b1" => true,
                "1'b0" => false,
                _ => term.split('&').all(|lit| {
                    let lit = lit.trim();
                    let (neg, name) = match lit.strip_prefix('~') {
                        Some(n) => (true, n),
                        None => (false, lit),
                    };
                    let i: u32 = name
                        .strip_prefix("x[")
                        .and_then(|s| s.strip_suffix(']'))
                        .unwrap_or_else(|| panic!("literal {lit:?}"))
                        .parse()
                        .unwrap();
                    (x >> i & 1 == 1) != neg
                }),
            }
        });
        y |= (value as u32) << j;
    }
    y
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The Verilog's assigns compute the truth table on every input state, with one assign
    /// per output, and mention no contradictory row.
    #[test]
    fn verilog_computes_the_truth_table(pla in any_pla()) {
        let text = export::verilog(&pla, &Provenance::new("random"));
        prop_assert_eq!(text.matches("assign y[").count(), pla.outputs());
        let header = format!(
            "module gatebot_ctrl(input [{}:0] x, output [{}:0] y);",
            pla.inputs() - 1,
            pla.outputs() - 1
        );
        prop_assert!(text.contains(&header));
        let tt = pla.truth_table();
        for x in 0..1u32 << pla.inputs() {
            prop_assert_eq!(eval_verilog(&text, pla.outputs(), x), tt.output(x), "at {}", x);
        }
    }

    /// The Berkeley PLA reads back to an array with the same truth table, one cube per live row.
    #[test]
    fn pla_round_trip(pla in any_pla()) {
        let text = export::berkeley_pla(&pla, &Provenance::new("random"));
        let parsed = export::parse_berkeley_pla(&text).unwrap();
        let live = pla.row_slice().iter().filter(|r| r.or != 0 && !r.is_contradictory()).count();
        prop_assert_eq!(parsed.cubes.len(), live);
        prop_assert_eq!((parsed.inputs, parsed.outputs), (pla.inputs(), pla.outputs()));
        prop_assert_eq!(parsed.to_pla().unwrap().truth_table(), pla.truth_table());
    }

    /// The bitstream is the bit string, one bit per line, bit 0 first.
    #[test]
    fn bitstream_is_the_bit_string(pla in any_pla()) {
        let b = fabric::bitstream(&pla);
        prop_assert_eq!(b.lines().count(), pla.bit_len());
        prop_assert_eq!(b.lines().collect::<String>(), pla.to_bit_string());
    }
}

/// The evolved controller's header names where it came from.
#[test]
fn evolved_header_has_provenance() {
    let (file, pla) = ControllerFile::parse(EVOLVED).unwrap();
    let p = Provenance::from_file("evolved-convex.json", &file);
    for text in [
        export::verilog(&pla, &p),
        fabric::fabric(&pla, &p),
        export::berkeley_pla(&pla, &p),
    ] {
        assert!(text.contains("controller: evolved-convex.json"), "{text}");
        assert!(text.contains("world: \"convex\""));
        assert!(text.contains("seed: 1"));
        assert!(text.contains("generation: "));
        assert!(text.contains(&format!("gatebot {}", gatebot_core::VERSION)));
    }
    assert!(fabric::fabric(&pla, &p).contains("= 950 architecture bits"));
}

/// Keane's table reads as 256 full minterms of 8 inputs and 3 outputs, named in the file.
#[test]
fn robot1_parses() {
    let p = export::parse_berkeley_pla(ROBOT1).unwrap();
    assert_eq!((p.inputs, p.outputs), (8, 3));
    assert_eq!(p.kind, PlaType::Fd);
    assert_eq!(p.input_names[0], "s1");
    assert_eq!(p.output_names, ["zero", "one", "minus"]);
    assert_eq!(p.cubes.len(), 256);
    assert_eq!(p.dont_care_cubes(), 0);
    assert!(
        p.cubes
            .iter()
            .all(|c| (c.row.direct | c.row.inverse) == 0xFF)
    );
    // the first cube, "11111111 001": all inputs 1, the third output
    assert_eq!(p.cubes[0].row.direct, 0xFF);
    assert_eq!(p.cubes[0].row.or, 0b100);
    let pla = p.to_pla().unwrap();
    let tt = pla.truth_table();
    for c in &p.cubes {
        assert_eq!(tt.output(c.row.direct), c.row.or);
    }
    // and exported again, it reads back the same
    let again = export::berkeley_pla(&pla, &Provenance::new("robot1"));
    let back = export::parse_berkeley_pla(&again)
        .unwrap()
        .to_pla()
        .unwrap();
    assert_eq!(back.truth_table(), tt);
}

/// The hand-coded controller's Verilog: its rows appear as written in its terms.
#[test]
fn handcoded_verilog() {
    let text = export::verilog(&handcoded::pla(), &Provenance::new("handcoded"));
    assert!(
        text.contains("(~x[0] & ~x[1] & ~x[2] & ~x[3] & x[6] & x[7])"),
        "{text}"
    );
    assert!(text.contains("assign y[2] = 1'b0;"));
}
