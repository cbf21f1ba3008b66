//! The two PLA evaluators agree, and the bit string and controller file round-trip (SPEC §3).

use gatebot_core::ehw::pla::{ControllerFile, Pla, Row};
use proptest::prelude::*;

/// A random row over `inputs` inputs and `outputs` outputs: any fuses, so contradictory rows
/// (both fuses of an input) and empty rows (no AND fuse) occur, and they are also forced in.
fn row(inputs: usize, outputs: usize) -> impl Strategy<Value = Row> {
    let (in_mask, out_mask) = ((1u32 << inputs) - 1, (1u32 << outputs) - 1);
    (any::<u32>(), any::<u32>(), any::<u32>(), 0..8u8).prop_map(move |(d, n, o, kind)| {
        let (direct, inverse) = match kind {
            // an empty row: the constant 1
            0 => (0, 0),
            // a contradictory row: some input with both fuses
            1 => (
                d | 1 << (n as usize % inputs),
                n | 1 << (n as usize % inputs),
            ),
            // sparse rows, which are true on many states
            2 | 3 => (d & n & o, !d & n & !o),
            _ => (d, n),
        };
        Row {
            direct: direct & in_mask,
            inverse: inverse & in_mask,
            or: o & out_mask,
        }
    })
}

/// A random PLA of the given size with 1..=60 rows.
fn pla_of(inputs: usize, outputs: usize) -> impl Strategy<Value = Pla> {
    prop::collection::vec(row(inputs, outputs), 1..=60)
        .prop_map(move |rows| Pla::from_rows(inputs, outputs, rows).expect("rows fit the size"))
}

/// A random PLA of any size with 1..=10 inputs and 1..=5 outputs.
fn any_pla() -> impl Strategy<Value = Pla> {
    (1..=10usize, 1..=5usize).prop_flat_map(|(i, o)| pla_of(i, o))
}

proptest! {
    /// Robot-sized arrays: the truth table, the motion table and the naive walk agree.
    #[test]
    fn robot_sized_evaluators_agree(pla in pla_of(8, 3)) {
        let tt = pla.truth_table();
        let motions = pla.motion_table();
        prop_assert_eq!(tt.len(), 256);
        for x in 0..256u32 {
            let y = pla.eval_naive(x);
            prop_assert_eq!(tt.output(x), y, "truth table at {}", x);
            prop_assert_eq!(motions[x as usize] as u32, y, "motion table at {}", x);
        }
    }

    /// Arrays of other sizes: the truth table and the naive walk agree on every input state.
    #[test]
    fn any_size_evaluators_agree(pla in any_pla()) {
        let tt = pla.truth_table();
        prop_assert_eq!(tt.len(), 1 << pla.inputs());
        for x in 0..(1u32 << pla.inputs()) {
            prop_assert_eq!(tt.output(x), pla.eval_naive(x), "at {}", x);
        }
    }

    /// Each row's support holds exactly the states where the naive product of that row is 1.
    #[test]
    fn row_supports_match_products(pla in any_pla()) {
        for (r, support) in pla.row_supports().iter().enumerate() {
            let row = pla.row_slice()[r];
            for x in 0..(1u32 << pla.inputs()) {
                prop_assert_eq!(support.get(x as usize), row.product(x), "row {} at {}", r, x);
            }
        }
    }

    /// `from_bit_string(to_bit_string())` gives the same array, and the string has the size's
    /// length of 0s and 1s.
    #[test]
    fn bit_string_round_trip(pla in any_pla()) {
        let bits = pla.to_bit_string();
        prop_assert_eq!(bits.len(), pla.rows() * (2 * pla.inputs() + pla.outputs()));
        prop_assert!(bits.bytes().all(|b| b == b'0' || b == b'1'));
        let back = Pla::from_bit_string(pla.rows(), pla.inputs(), pla.outputs(), &bits).unwrap();
        prop_assert_eq!(back, pla);
    }

    /// A controller file written as JSON parses back to the same array and the same extras.
    #[test]
    fn controller_file_round_trip(pla in any_pla(), seed in any::<u64>(), generation in any::<u32>()) {
        let mut extra = serde_json::Map::new();
        extra.insert("seed".into(), seed.into());
        extra.insert("generation".into(), generation.into());
        extra.insert("world".into(), "convex".into());
        let file = ControllerFile::new(&pla, extra);
        let text = file.to_json();
        let (parsed, back) = ControllerFile::parse(&text).unwrap();
        prop_assert_eq!(&back, &pla);
        prop_assert_eq!(&parsed, &file);
        prop_assert_eq!(parsed.to_json(), text);
    }
}

/// The paper-sized array of all-ones fuses is all contradictory rows: every output is 0.
#[test]
fn all_fuses_blown_is_constant_zero() {
    let bits = "1".repeat(950);
    let pla = Pla::from_bit_string(50, 8, 3, &bits).unwrap();
    assert!(pla.motion_table().iter().all(|&m| m == 0));
    assert!((0..256).all(|x| pla.truth_table().output(x) == 0));
}

/// The controller file names its sizes and bit count as SPEC §3 writes them.
#[test]
fn controller_file_fields_follow_spec() {
    let pla = Pla::empty(Pla::PAPER_ROWS, 8, 3).unwrap();
    let text = ControllerFile::new(&pla, Default::default()).to_json();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "gatebot-controller");
    assert_eq!(v["version"], 1);
    assert_eq!(
        (
            v["rows"].as_u64(),
            v["inputs"].as_u64(),
            v["outputs"].as_u64()
        ),
        (Some(50), Some(8), Some(3))
    );
    assert_eq!(v["bits"].as_str().unwrap().len(), 950);
}

/// A controller file keeps its `fitness` exactly through JSON: the file is written in the
/// shortest round-trip form, so reading it must give the same `f64` back. (This value is one
/// that serde_json without its `float_roundtrip` feature reads back one ulp off.)
#[test]
fn controller_file_keeps_fitness_exactly() {
    let fitness = 13.036014864120727_f64;
    let pla = Pla::empty(1, 8, 3).unwrap();
    let mut extra = serde_json::Map::new();
    extra.insert("fitness".into(), fitness.into());
    let text = ControllerFile::new(&pla, extra).to_json();
    assert!(
        text.contains("13.036014864120727"),
        "written exactly: {text}"
    );
    let (parsed, _) = ControllerFile::parse(&text).unwrap();
    assert_eq!(parsed.extra["fitness"].as_f64(), Some(fitness));
}
