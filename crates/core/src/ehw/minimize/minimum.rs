//! The minimizer: a function's fewest-rows PLA from its primes and their cover, each row then
//! connected to the outputs it is needed for; and what a PLA's rows and AND fuses count.

use crate::ehw::pla::{Pla, Row};

use super::cover::{CoverProblem, Search};
use super::function::{Function, MinimizeError};
use super::primes::{cube_states, prime_implicants};

/// Limits of the covering search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Most branch-and-bound nodes before the search stops with the best cover so far
    /// (*default* 100 000).
    pub node_limit: u64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            node_limit: 100_000,
        }
    }
}

/// The result of [`minimize`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Minimized {
    /// The minimized array: one row per chosen prime (at least one row).
    pub pla: Pla,
    /// Whether the search finished, proving the fewest rows, then the fewest AND fuses.
    pub exact: bool,
    /// Number of multiple-output prime implicants.
    pub primes: usize,
    /// Branch-and-bound nodes searched.
    pub nodes: u64,
}

/// Rows that can make an output 1 (drive one and are not the constant 0), each distinct cube
/// once: what the array needs of its rows before minimization.
pub fn live_rows(pla: &Pla) -> usize {
    let mut cubes: Vec<(u32, u32)> = pla
        .row_slice()
        .iter()
        .filter(|r| r.or != 0 && !r.is_contradictory())
        .map(|r| (r.direct, r.inverse))
        .collect();
    cubes.sort_unstable();
    cubes.dedup();
    cubes.len()
}

/// AND fuses (literals) of the rows that can make an output 1.
pub fn literals(pla: &Pla) -> usize {
    pla.row_slice()
        .iter()
        .filter(|r| r.or != 0 && !r.is_contradictory())
        .map(|r| (r.direct | r.inverse).count_ones() as usize)
        .sum()
}

/// Minimizes a controller's own function (no don't-cares) with the default options.
///
/// ```
/// use gatebot_core::ehw::{handcoded, minimize};
/// let pla = handcoded::pla();
/// let min = minimize::minimize_pla(&pla).unwrap();
/// assert!(min.exact);
/// assert!(min.pla.rows() <= pla.rows());
/// assert_eq!(min.pla.truth_table(), pla.truth_table());
/// ```
pub fn minimize_pla(pla: &Pla) -> Result<Minimized, MinimizeError> {
    Ok(minimize(&Function::from_pla(pla)?, &Options::default()))
}

/// The fewest-rows (then fewest-AND-fuses) PLA realising `f`; see the module documentation for
/// what is proved and when.
pub fn minimize(f: &Function, options: &Options) -> Minimized {
    let primes = prime_implicants(f);
    let problem = CoverProblem::new(f, &primes);
    let mut search = Search {
        problem: &problem,
        best: None,
        nodes: 0,
        limit: options.node_limit,
        truncated: false,
    };
    search.best = Some(problem.greedy());
    let all: Vec<usize> = (0..problem.cover.len()).collect();
    search.branch(problem.full(), all, &mut Vec::new(), 0);
    let (_, chosen) = search.best.take().expect("the greedy cover is a solution");
    let (nodes, exact) = (search.nodes, !search.truncated);
    let rows = connect(f, chosen.iter().map(|&k| problem.rows[k]).collect());
    let pla = Pla::from_rows(f.inputs, f.outputs, rows).expect("rows of the function's size");
    debug_assert!(f.admits(&pla), "the cover realises the function");
    Minimized {
        pla,
        exact,
        primes: primes.len(),
        nodes,
    }
}

/// The chosen cubes with their OR fuses: each to the outputs of its tag whose ON-set it meets,
/// then connections that other rows make redundant removed; sorted; at least one row.
fn connect(f: &Function, cubes: Vec<Row>) -> Vec<Row> {
    let mut rows: Vec<Row> = cubes
        .into_iter()
        .map(|mut r| {
            r.or &= (0..f.outputs)
                .filter(|&j| cube_states(&r, f.inputs).any(|x| f.is_on(x, j)))
                .fold(0, |t, j| t | 1 << j);
            r
        })
        .collect();
    for j in 0..f.outputs {
        // try the rows covering the fewest ON states of y_j first
        let mut order: Vec<usize> = (0..rows.len())
            .filter(|&k| rows[k].or >> j & 1 == 1)
            .collect();
        order.sort_by_key(|&k| {
            cube_states(&rows[k], f.inputs)
                .filter(|&x| f.is_on(x, j))
                .count()
        });
        for k in order {
            let needed = cube_states(&rows[k], f.inputs).any(|x| {
                f.is_on(x, j)
                    && !rows
                        .iter()
                        .enumerate()
                        .any(|(o, r)| o != k && r.or >> j & 1 == 1 && r.product(x))
            });
            if !needed {
                rows[k].or &= !(1 << j);
            }
        }
    }
    rows.retain(|r| r.or != 0);
    rows.sort_unstable_by_key(|r| {
        (
            r.or.trailing_zeros(),
            !r.or,
            (r.direct | r.inverse).count_ones(),
            r.direct | r.inverse,
            r.direct,
        )
    });
    if rows.is_empty() {
        rows.push(Row::default());
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{cube, single};
    use super::*;

    fn sorted(mut v: Vec<Row>) -> Vec<Row> {
        v.sort_unstable_by_key(|r| (r.direct, r.inverse, r.or));
        v
    }

    #[test]
    fn primes_of_a_textbook_function() {
        // f(x0,x1,x2) = Σm(0,1,2,5,6,7) (x0 = LSB): the cyclic function with six primes
        let f = single(3, &[0, 1, 2, 5, 6, 7], &[]);
        let primes = prime_implicants(&f);
        assert_eq!(primes.len(), 6, "{primes:?}");
        let min = minimize(&f, &Options::default());
        assert!(min.exact);
        assert_eq!(min.pla.rows(), 3);
        assert_eq!(literals(&min.pla), 6);
        assert!(f.admits(&min.pla));
    }

    #[test]
    fn classic_four_variable_function() {
        // Σm(4,8,10,11,12,15) + d(9,14), a textbook QM exercise: minimum 3 terms
        let f = single(4, &[4, 8, 10, 11, 12, 15], &[9, 14]);
        let min = minimize(&f, &Options::default());
        assert!(min.exact);
        assert_eq!(min.pla.rows(), 3, "{:?}", min.pla.row_slice());
        // x1 ¬x2 ¬x3 + x3 ¬x1 + x3 x2 (x3 the most significant)
        assert_eq!(literals(&min.pla), 7);
        assert!(f.admits(&min.pla));
        // without the don't-cares: as many rows, more AND fuses
        let strict = single(4, &[4, 8, 10, 11, 12, 15], &[]);
        let min = minimize(&strict, &Options::default());
        assert_eq!((min.pla.rows(), literals(&min.pla)), (3, 9));
        assert!(!f.admits(&Pla::empty(1, 4, 1).unwrap()));
    }

    #[test]
    fn dont_cares_widen_the_cover() {
        // y = x0 on 3 of its 4 states, the fourth free: one literal
        let f = single(2, &[0b01, 0b11], &[]);
        assert_eq!(
            minimize(&f, &Options::default()).pla.row_slice(),
            [cube("1-", 1)]
        );
        let f = single(3, &[0b001, 0b011, 0b101], &[0b111]);
        let min = minimize(&f, &Options::default());
        assert_eq!(min.pla.row_slice(), [cube("1--", 1)]);
        // everything free: no row drives the output
        let f = single(2, &[], &[0, 1, 2, 3]);
        let min = minimize(&f, &Options::default());
        assert_eq!(min.pla.rows(), 1);
        assert_eq!(min.pla.row_slice()[0].or, 0);
    }

    #[test]
    fn constant_functions() {
        let one = single(3, &[0, 1, 2, 3, 4, 5, 6, 7], &[]);
        let min = minimize(&one, &Options::default());
        assert_eq!(
            min.pla.row_slice(),
            [Row {
                or: 1,
                ..Row::default()
            }]
        );
        let zero = single(3, &[], &[]);
        let min = minimize(&zero, &Options::default());
        assert_eq!(min.pla.truth_table().support(0).count(), 0);
        assert_eq!(min.primes, 0);
    }

    #[test]
    fn shared_rows_serve_several_outputs() {
        // y0 = x0 x1 + x2, y1 = x0 x1 + ¬x2: three rows, the product x0 x1 shared
        let mut f = Function::new(3, 2).unwrap();
        for x in 0..8u32 {
            let (a, b, c) = (x & 1 == 1, x & 2 == 2, x & 4 == 4);
            if a && b || c {
                f.set_on(x, 0);
            }
            if a && b || !c {
                f.set_on(x, 1);
            }
        }
        let primes = prime_implicants(&f);
        assert!(primes.contains(&cube("11-", 0b11)), "{primes:?}");
        let min = minimize(&f, &Options::default());
        assert!(min.exact);
        assert_eq!(
            sorted(min.pla.row_slice().to_vec()),
            sorted(vec![
                cube("11-", 0b11),
                cube("--1", 0b01),
                cube("--0", 0b10)
            ])
        );
        // minimized one output at a time, the same function would take four rows
        assert!(f.admits(&min.pla));
    }

    #[test]
    fn shared_prime_is_not_forced() {
        // y0 = x0, y1 = x0 x1: the prime x0 x1 is tagged with both outputs, but serving y0
        // with it (x0 x1 + x0 ¬x1) costs an AND fuse more than x0 alone
        let mut f = Function::new(2, 2).unwrap();
        for x in 0..4u32 {
            if x & 1 == 1 {
                f.set_on(x, 0);
            }
            if x == 3 {
                f.set_on(x, 1);
            }
        }
        let min = minimize(&f, &Options::default());
        assert_eq!(min.pla.rows(), 2);
        // the row x0 x1 could serve y0 too, but its connection is redundant and removed
        assert_eq!(
            sorted(min.pla.row_slice().to_vec()),
            sorted(vec![cube("1-", 0b01), cube("11", 0b10)])
        );
    }

    #[test]
    fn handcoded_controller() {
        let pla = crate::ehw::handcoded::pla();
        let min = minimize_pla(&pla).unwrap();
        assert!(min.exact);
        assert_eq!(min.pla.truth_table(), pla.truth_table());
        assert!(min.pla.rows() <= live_rows(&pla));
        // its six rows are already the fewest, but they can be much shorter: rows 0..2 and 5
        // all give Rotation-Right, and their union is x1 + x2 + x3 + x7 ¬x6
        assert_eq!(min.pla.rows(), 6);
        assert!(
            literals(&min.pla) < literals(&pla),
            "{:?}",
            min.pla.row_slice()
        );
    }

    #[test]
    fn node_limit_gives_a_correct_cover() {
        let pla = crate::ehw::handcoded::pla();
        let f = Function::from_pla(&pla).unwrap();
        let min = minimize(&f, &Options { node_limit: 0 });
        assert!(!min.exact);
        assert!(f.admits(&min.pla));
    }
}
