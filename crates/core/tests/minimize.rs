//! Exact two-level minimization (paper §5, Fig. 3): the minimized array computes the same
//! function, has no more rows than the original, is as small as a brute-force search finds on
//! small functions, and with don't-cares for the states a robot never visits it drives the same
//! path.

use gatebot_core::ehw::export;
use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::minimize::{self, Function, Options};
use gatebot_core::ehw::pla::{ControllerFile, Pla, Row};
use gatebot_core::ehw::states::StateSet;
use gatebot_core::learn::ga::{self, Purpose};
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::World;
use proptest::prelude::*;

/// The evolved convex controller kept as test data (tests/data/README.md).
const EVOLVED: &str = include_str!("../../../tests/data/evolved-convex.json");
/// Keane's robot truth table in Berkeley PLA format (tests/data/README.md).
const ROBOT1: &str = include_str!("../../../tests/data/robot1_in.esp");

fn evolved() -> Pla {
    ControllerFile::parse(EVOLVED).unwrap().1
}

/// A GA-initialised robot controller (50 rows, SPEC §2 initialisation).
fn random_controller(seed: u64) -> Pla {
    let mut rng = ga::stream(seed, 0, 0, Purpose::Init);
    ga::random_individual(&mut rng, &GaParams::default(), 8, 3).unwrap()
}

/// An incompletely specified function of `n` inputs and `m` outputs: per (state, output)
/// 0 off, 1 on, 2 don't-care.
fn function(n: usize, m: usize, values: &[u8]) -> Function {
    let mut f = Function::new(n, m).unwrap();
    for x in 0..1u32 << n {
        for j in 0..m {
            match values[x as usize * m + j] % 3 {
                1 => f.set_on(x, j),
                2 => f.set_dont_care(x, j),
                _ => {}
            }
        }
    }
    f
}

/// The fewest (rows, AND fuses) of any cover, by trying every set of cubes of increasing size:
/// each cube connected to every output whose ON ∪ DC holds it.
fn brute_force(f: &Function) -> (usize, usize) {
    let n = f.inputs();
    let mut implicants: Vec<Row> = Vec::new();
    let mut cube = vec![0u8; n]; // 0 absent, 1 direct, 2 inverse
    loop {
        let mut row = Row::default();
        for (i, &c) in cube.iter().enumerate() {
            match c {
                1 => row.direct |= 1 << i,
                2 => row.inverse |= 1 << i,
                _ => {}
            }
        }
        row.or = (0..f.outputs())
            .filter(|&j| {
                (0..1u32 << n)
                    .filter(|&x| row.product(x))
                    .all(|x| f.is_on(x, j) || f.is_dont_care(x, j))
            })
            .fold(0, |t, j| t | 1 << j);
        if row.or != 0 {
            implicants.push(row);
        }
        // next cube, as a base-3 counter
        let Some(i) = cube.iter().position(|&c| c < 2) else {
            break;
        };
        cube[i] += 1;
        cube[..i].fill(0);
    }
    let covers = |set: &[&Row]| {
        (0..1u32 << n).all(|x| {
            (0..f.outputs())
                .all(|j| !f.is_on(x, j) || set.iter().any(|r| r.or >> j & 1 == 1 && r.product(x)))
        })
    };
    for k in 0..=implicants.len() {
        let mut best: Option<usize> = None;
        for_each_subset(&implicants, k, &mut Vec::new(), 0, &mut |set| {
            if covers(set) {
                let lits = set
                    .iter()
                    .map(|r| (r.direct | r.inverse).count_ones() as usize)
                    .sum();
                best = Some(best.map_or(lits, |b: usize| b.min(lits)));
            }
        });
        if let Some(lits) = best {
            return (k, lits);
        }
    }
    unreachable!("all implicants cover the function")
}

fn for_each_subset<'a>(
    items: &'a [Row],
    k: usize,
    chosen: &mut Vec<&'a Row>,
    from: usize,
    visit: &mut dyn FnMut(&[&Row]),
) {
    if chosen.len() == k {
        visit(chosen);
        return;
    }
    for i in from..items.len() {
        if items.len() - i < k - chosen.len() {
            return;
        }
        chosen.push(&items[i]);
        for_each_subset(items, k, chosen, i + 1, visit);
        chosen.pop();
    }
}

/// Rows and AND fuses that matter (a minimized array has one row driving nothing only when
/// every output is 0 or free).
fn cost(pla: &Pla) -> (usize, usize) {
    let rows = pla.row_slice().iter().filter(|r| r.or != 0).count();
    (rows, minimize::literals(pla))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// On 3-input, 2-output functions with don't-cares, the result realises the function and
    /// has the fewest rows, then the fewest AND fuses, that trying every set of cubes finds.
    #[test]
    fn as_small_as_brute_force(values in prop::collection::vec(0u8..3, 16)) {
        let f = function(3, 2, &values);
        let min = minimize::minimize(&f, &Options::default());
        prop_assert!(min.exact);
        prop_assert!(f.admits(&min.pla));
        prop_assert_eq!(cost(&min.pla), brute_force(&f));
    }

    /// The same with one output of 4 inputs, where covers are larger.
    #[test]
    fn as_small_as_brute_force_4_inputs(values in prop::collection::vec(0u8..3, 16)) {
        let f = function(4, 1, &values);
        let min = minimize::minimize(&f, &Options::default());
        prop_assert!(f.admits(&min.pla));
        prop_assert_eq!(cost(&min.pla), brute_force(&f));
    }

}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// GA-initialised robot controllers: the same truth table, proved minimum, no more rows
    /// than the original's distinct live rows, and the PLA export of the result reads back to
    /// the same function.
    #[test]
    fn random_controllers_keep_their_function(seed in any::<u64>()) {
        let pla = random_controller(seed);
        let min = minimize::minimize_pla(&pla).unwrap();
        prop_assert!(min.exact);
        prop_assert_eq!(min.pla.truth_table(), pla.truth_table());
        prop_assert!(min.pla.rows() <= minimize::live_rows(&pla).max(1));
        let text = export::berkeley_pla(&min.pla, &export::Provenance::new("min"));
        let back = export::parse_berkeley_pla(&text).unwrap().to_pla().unwrap();
        prop_assert_eq!(back.truth_table(), pla.truth_table());
    }

    /// Random don't-care states: the result is 1 on every ON state and 0 on every OFF state,
    /// also when the search stops at its node limit (kept small here, for speed); with more
    /// freedom, never more rows.
    #[test]
    fn dont_cares_are_respected(seed in any::<u64>(), free in prop::collection::vec(any::<u8>(), 0..200)) {
        let pla = random_controller(seed);
        let mut f = Function::from_pla(&pla).unwrap();
        for &x in &free {
            f.set_dont_care_state(x as u32);
        }
        let min = minimize::minimize(&f, &Options { node_limit: 2_000 });
        prop_assert!(f.admits(&min.pla));
        let strict = minimize::minimize_pla(&pla).unwrap();
        if min.exact && strict.exact {
            prop_assert!(min.pla.rows() <= strict.pla.rows());
        }
    }
}

/// The evolved controller: exact, the same function, fewer rows; and deterministic.
#[test]
fn evolved_controller() {
    let pla = evolved();
    let min = minimize::minimize_pla(&pla).unwrap();
    assert!(min.exact);
    assert_eq!(min.pla.truth_table(), pla.truth_table());
    assert!(min.pla.rows() < minimize::live_rows(&pla));
    assert_eq!(minimize::minimize_pla(&pla).unwrap(), min, "deterministic");
}

/// Keane's robot table (256 minterm cubes, tests/data): 13 product terms, as its documentation
/// and espresso report.
#[test]
fn robot1_minimizes_to_13_terms() {
    let parsed = export::parse_berkeley_pla(ROBOT1).unwrap();
    let pla = parsed.to_pla().unwrap();
    assert_eq!(pla.rows(), 256);
    let min = minimize::minimize_pla(&pla).unwrap();
    assert!(min.exact);
    assert_eq!(min.pla.rows(), 13);
    assert_eq!(min.pla.truth_table(), pla.truth_table());
}

/// With the states never visited in convex free, the minimized controller is smaller and
/// drives exactly the same episode there.
#[test]
fn unseen_states_as_dont_cares_keep_the_path() {
    let model = ModelParams::default();
    let world = World::builtin("convex", &model).unwrap();
    let task = Task::new(world, model).unwrap();
    for pla in [evolved(), handcoded::pla()] {
        let controller = Controller::from_pla(&pla).unwrap();
        let mut visited = StateSet::default();
        let eval = task.run(&controller, &mut visited);
        assert!(visited.count() > 0 && visited.count() < 256);
        let mut f = Function::from_pla(&pla).unwrap();
        for x in visited.unseen() {
            f.set_dont_care_state(x as u32);
        }
        let min = minimize::minimize(&f, &Options::default());
        assert!(f.admits(&min.pla));
        let strict = minimize::minimize_pla(&pla).unwrap();
        assert!(min.pla.rows() <= strict.pla.rows());
        let again = task.evaluate(&Controller::from_pla(&min.pla).unwrap());
        assert_eq!(again, eval, "the same episode");
        // on the visited states the tables agree
        let (a, b) = (pla.motion_table(), min.pla.motion_table());
        assert!(
            (0..=255u8)
                .filter(|&x| visited.contains(x))
                .all(|x| a[x as usize] == b[x as usize])
        );
    }
}

/// A function of 12 inputs (the limit) minimizes; 13 is refused.
#[test]
fn input_limit() {
    let pla = Pla::from_rows(
        12,
        1,
        vec![Row {
            direct: 1 << 11,
            inverse: 1,
            or: 1,
        }],
    )
    .unwrap();
    let min = minimize::minimize_pla(&pla).unwrap();
    assert_eq!(min.pla.rows(), 1);
    assert!(minimize::minimize_pla(&Pla::empty(1, 13, 1).unwrap()).is_err());
}
