//! Exact two-level minimization of the EHW's function (paper §5, Fig. 3): the fewest AND rows
//! that compute what an evolved array computes.
//!
//! The EHW is a PLA: its AND rows are shared by all outputs, so the function is minimized as a
//! *multiple-output* problem, where one product term may serve several outputs at the cost of
//! one row. The method is Quine–McCluskey's, extended to several outputs and don't-cares:
//!
//! 1. **Prime implicants** ([`prime_implicants`]). Every minterm carries a *tag*, the set of
//!    outputs whose ON-set or don't-care set holds it. Cubes that differ in one variable merge
//!    when their tags meet, and the merged cube's tag is the intersection, which is exactly the
//!    set of outputs whose ON ∪ DC holds the whole merged cube. A cube is a multiple-output
//!    prime when no merge keeps its whole tag: no larger cube is an implicant of all its
//!    outputs. Every product term of a minimum cover can be grown into such a prime (with its
//!    tag as OR fuses) without adding a row or an AND fuse, so the primes suffice.
//! 2. **Covering.** The elements to cover are the pairs (input state, output) in the ON-sets
//!    (don't-cares need not be covered). A prime covers the ON pairs inside its cube for each
//!    output of its tag. A branch and bound finds the cheapest set of primes covering every
//!    element: at each node it takes essential primes, drops dominated primes, bounds below by
//!    a set of elements no two of which one prime covers, and branches on the element with the
//!    fewest primes; the first solution comes from a greedy cover.
//!
//! **What "exact" means here.** The cost of a cover is lexicographic: first the number of rows
//! (product terms), then the number of AND fuses (literals). When the search finishes within
//! [`Options::node_limit`] nodes, [`Minimized::exact`] is `true` and the result has the fewest
//! rows of *every* PLA realising the function (any sum-of-products with shared rows, agreeing
//! with the function on every state that is not a don't-care), and, among those, the fewest AND
//! fuses. When the limit is reached the search stops with the best cover found so far and
//! `exact` is `false`: the result is still correct and irredundant, only not proved minimum.
//! The OR fuses are not part of the cost: after the cover is chosen, each row drives every
//! output it is needed for, and connections whose states other rows already cover are removed
//! one by one (irredundant, not necessarily the fewest OR fuses).
//!
//! With don't-cares ([`Function::set_dont_care`]) the result may differ from the original on
//! those states: [`StateSet`] records the input states an episode visits, so that the states a
//! robot never met in a world can be left free — the minimized controller then drives the same
//! path in that world, but may act differently elsewhere.

use std::collections::HashMap;

use thiserror::Error;

use crate::ehw::pla::{Limits, Pla, Row};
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
    inputs: usize,
    outputs: usize,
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
    fn care_tag(&self, x: u32) -> u32 {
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

/// The multiple-output prime implicants of `f`, as rows: the cube in `direct`/`inverse`, its
/// tag (every output whose ON ∪ DC holds the cube) in `or`. Sorted, so deterministic.
///
/// ```
/// use gatebot_core::ehw::minimize::{prime_implicants, Function};
/// // y0 = x0 x1 + x0 ¬x1 = x0: one prime, x0
/// let mut f = Function::new(2, 1).unwrap();
/// f.set_on(0b01, 0);
/// f.set_on(0b11, 0);
/// let primes = prime_implicants(&f);
/// assert_eq!(primes.len(), 1);
/// assert_eq!((primes[0].direct, primes[0].inverse, primes[0].or), (0b01, 0, 1));
/// ```
pub fn prime_implicants(f: &Function) -> Vec<Row> {
    let n = f.inputs;
    // a cube: (eliminated variables, values of the others, tag)
    let mut level: Vec<(u32, u32, u32)> = (0..f.states() as u32)
        .filter_map(|x| {
            let t = f.care_tag(x);
            (t != 0).then_some((0, x, t))
        })
        .collect();
    let mut primes = Vec::new();
    while !level.is_empty() {
        let index: HashMap<(u32, u32), usize> = level
            .iter()
            .enumerate()
            .map(|(k, &(mask, value, _))| ((mask, value), k))
            .collect();
        let mut merged = vec![false; level.len()];
        let mut next: HashMap<(u32, u32), u32> = HashMap::new();
        for (k, &(mask, value, tag)) in level.iter().enumerate() {
            for i in 0..n {
                let b = 1u32 << i;
                if (mask | value) & b != 0 {
                    continue;
                }
                let Some(&p) = index.get(&(mask, value | b)) else {
                    continue;
                };
                let t = tag & level[p].2;
                if t == 0 {
                    continue;
                }
                if t == tag {
                    merged[k] = true;
                }
                if t == level[p].2 {
                    merged[p] = true;
                }
                next.insert((mask | b, value), t);
            }
        }
        primes.extend(
            level
                .iter()
                .zip(&merged)
                .filter(|(_, m)| !**m)
                .map(|(c, _)| *c),
        );
        level = next.into_iter().map(|((m, v), t)| (m, v, t)).collect();
        level.sort_unstable();
    }
    let all = if n >= 32 { u32::MAX } else { (1u32 << n) - 1 };
    let mut rows: Vec<Row> = primes
        .into_iter()
        .map(|(mask, value, tag)| Row {
            direct: value & !mask & all,
            inverse: !value & !mask & all,
            or: tag,
        })
        .collect();
    rows.sort_unstable_by_key(|r| (r.direct | r.inverse, r.direct, r.or));
    rows
}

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

/// The weight of a row in the cost; an AND fuse costs 1, so rows count first.
const ROW_COST: u64 = 1 << 24;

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

/// The input states inside a row's cube (its product is 1 there).
fn cube_states(row: &Row, inputs: usize) -> impl Iterator<Item = u32> {
    let all = (1u32 << inputs) - 1;
    let free = all & !(row.direct | row.inverse);
    let base = row.direct;
    // every subset of the free variables, by the standard sub-mask walk
    let mut sub = Some(free);
    std::iter::from_fn(move || {
        let s = sub?;
        sub = if s == 0 { None } else { Some((s - 1) & free) };
        Some(base | s)
    })
}

/// The covering problem: elements are ON pairs (state, output); a prime covers a set of them.
struct CoverProblem {
    /// Words of an element bitset.
    words: usize,
    /// Number of elements.
    elements: usize,
    /// The useful primes (covering at least one element).
    rows: Vec<Row>,
    /// For each prime, the elements it covers.
    cover: Vec<Vec<u64>>,
    /// For each prime, its cost: a row and its AND fuses.
    cost: Vec<u64>,
    /// For each element, the primes covering it.
    by_element: Vec<Vec<usize>>,
}

impl CoverProblem {
    fn new(f: &Function, primes: &[Row]) -> Self {
        let mut element = HashMap::new();
        for j in 0..f.outputs {
            for x in 0..f.states() as u32 {
                if f.is_on(x, j) {
                    let e = element.len();
                    element.insert((x, j), e);
                }
            }
        }
        let elements = element.len();
        let words = elements.div_ceil(64).max(1);
        let mut rows = Vec::new();
        let mut cover = Vec::new();
        let mut cost = Vec::new();
        let mut by_element = vec![Vec::new(); elements];
        for p in primes {
            let mut set = vec![0u64; words];
            let mut any = false;
            for x in cube_states(p, f.inputs) {
                for j in 0..f.outputs {
                    if p.or >> j & 1 == 1
                        && let Some(&e) = element.get(&(x, j))
                    {
                        set[e / 64] |= 1 << (e % 64);
                        any = true;
                    }
                }
            }
            if !any {
                continue;
            }
            let k = rows.len();
            for (e, list) in by_element.iter_mut().enumerate() {
                if set[e / 64] >> (e % 64) & 1 == 1 {
                    list.push(k);
                }
            }
            rows.push(*p);
            cover.push(set);
            cost.push(ROW_COST + (p.direct | p.inverse).count_ones() as u64);
        }
        Self {
            words,
            elements,
            rows,
            cover,
            cost,
            by_element,
        }
    }

    /// Every element, as a bitset.
    fn full(&self) -> Vec<u64> {
        let mut s = vec![0u64; self.words];
        for e in 0..self.elements {
            s[e / 64] |= 1 << (e % 64);
        }
        s
    }

    /// A cover chosen greedily (most new elements, then cheapest), made irredundant.
    fn greedy(&self) -> (u64, Vec<usize>) {
        let mut uncovered = self.full();
        let mut chosen = Vec::new();
        while !is_empty(&uncovered) {
            let best = (0..self.cover.len())
                .max_by_key(|&k| {
                    (
                        count_and(&self.cover[k], &uncovered),
                        std::cmp::Reverse(self.cost[k]),
                        std::cmp::Reverse(k),
                    )
                })
                .expect("the primes cover every element");
            and_not(&mut uncovered, &self.cover[best]);
            chosen.push(best);
        }
        // drop chosen primes that the others make redundant, the dearest first
        let mut order = chosen.clone();
        order.sort_by_key(|&k| std::cmp::Reverse(self.cost[k]));
        for k in order {
            let mut rest = vec![0u64; self.words];
            for &o in chosen.iter().filter(|&&o| o != k) {
                or_assign(&mut rest, &self.cover[o]);
            }
            if is_subset(&self.cover[k], &rest) {
                chosen.retain(|&o| o != k);
            }
        }
        chosen.sort_unstable();
        (chosen.iter().map(|&k| self.cost[k]).sum(), chosen)
    }
}

/// The branch-and-bound state.
struct Search<'a> {
    problem: &'a CoverProblem,
    /// The cheapest cover found: its cost and primes.
    best: Option<(u64, Vec<usize>)>,
    nodes: u64,
    limit: u64,
    truncated: bool,
}

impl Search<'_> {
    fn best_cost(&self) -> u64 {
        self.best.as_ref().map_or(u64::MAX, |b| b.0)
    }

    /// Covers `uncovered` with primes from `active`, given `chosen` so far at `cost`.
    fn branch(
        &mut self,
        mut uncovered: Vec<u64>,
        mut active: Vec<usize>,
        chosen: &mut Vec<usize>,
        mut cost: u64,
    ) {
        if self.nodes >= self.limit {
            self.truncated = true;
            return;
        }
        self.nodes += 1;
        let p = self.problem;
        let depth = chosen.len();
        let mut is_active = vec![false; p.cover.len()];
        // reduce until nothing changes: drop dominated elements and primes, take essentials
        loop {
            if is_empty(&uncovered) {
                if cost < self.best_cost() {
                    let mut c = chosen.clone();
                    c.sort_unstable();
                    self.best = Some((cost, c));
                }
                chosen.truncate(depth);
                return;
            }
            // one more row at least: no better than the best already
            if cost + ROW_COST >= self.best_cost() {
                chosen.truncate(depth);
                return;
            }
            active.retain(|&k| intersects(&p.cover[k], &uncovered));
            is_active.fill(false);
            for &k in &active {
                is_active[k] = true;
            }
            // an element whose every prime also covers other elements makes those others
            // free: covering it covers them
            let mut needed = uncovered.clone();
            for e in elements_of(&uncovered) {
                if !get(&needed, e) {
                    continue;
                }
                let mut together = uncovered.clone();
                let mut any = false;
                for &k in p.by_element[e].iter().filter(|&&k| is_active[k]) {
                    and_assign(&mut together, &p.cover[k]);
                    any = true;
                }
                if !any {
                    // nothing left covers it: this branch has no cover
                    chosen.truncate(depth);
                    return;
                }
                clear(&mut together, e);
                and_not(&mut needed, &together);
            }
            uncovered = needed;
            // a prime whose remaining elements another no dearer prime also covers is dropped
            let local: Vec<Vec<u64>> = (0..p.cover.len())
                .map(|k| {
                    if is_active[k] {
                        and(&p.cover[k], &uncovered)
                    } else {
                        Vec::new()
                    }
                })
                .collect();
            for &a in &active {
                let Some(e) = elements_of(&local[a]).next() else {
                    is_active[a] = false;
                    continue;
                };
                let dominated = p.by_element[e].iter().any(|&b| {
                    b != a
                        && is_active[b]
                        && p.cost[b] <= p.cost[a]
                        && is_subset(&local[a], &local[b])
                        && (local[a] != local[b] || p.cost[b] < p.cost[a] || b < a)
                });
                if dominated {
                    is_active[a] = false;
                }
            }
            active.retain(|&k| is_active[k]);
            // essential primes: an element only one active prime covers
            let mut essential = None;
            for e in elements_of(&uncovered) {
                let mut covering = p.by_element[e].iter().filter(|&&k| is_active[k]);
                match (covering.next(), covering.next()) {
                    (None, _) => {
                        chosen.truncate(depth);
                        return;
                    }
                    (Some(&k), None) => {
                        essential = Some(k);
                        break;
                    }
                    _ => {}
                }
            }
            let Some(k) = essential else { break };
            chosen.push(k);
            cost += p.cost[k];
            and_not(&mut uncovered, &p.cover[k]);
            active.retain(|&o| o != k);
        }
        // bound: elements pairwise covered by no common prime each need their own row, which
        // costs at least the cheapest prime covering the element
        let mut counts: Vec<(usize, usize)> = elements_of(&uncovered)
            .map(|e| {
                let c = p.by_element[e].iter().filter(|&&k| is_active[k]).count();
                (c, e)
            })
            .collect();
        counts.sort_unstable();
        let mut blocked = vec![0u64; p.words];
        let mut bound = cost;
        for &(_, e) in &counts {
            if get(&blocked, e) {
                continue;
            }
            let mut cheapest = u64::MAX;
            for &k in p.by_element[e].iter().filter(|&&k| is_active[k]) {
                or_assign(&mut blocked, &p.cover[k]);
                cheapest = cheapest.min(p.cost[k]);
            }
            bound += cheapest;
        }
        if bound >= self.best_cost() {
            chosen.truncate(depth);
            return;
        }
        // branch on the element with the fewest primes: one of them is in every cover
        let base = chosen.len();
        let (_, e) = counts[0];
        let mut candidates: Vec<usize> = p.by_element[e]
            .iter()
            .copied()
            .filter(|&k| is_active[k])
            .collect();
        candidates.sort_by_key(|&k| {
            (
                std::cmp::Reverse(count_and(&p.cover[k], &uncovered)),
                p.cost[k],
                k,
            )
        });
        for k in candidates {
            let mut rest = uncovered.clone();
            and_not(&mut rest, &p.cover[k]);
            active.retain(|&o| o != k);
            chosen.push(k);
            self.branch(rest, active.clone(), chosen, cost + p.cost[k]);
            chosen.truncate(base);
            // later branches leave k out: covers with k were all searched
            if self.truncated {
                break;
            }
        }
        chosen.truncate(depth);
    }
}

fn get(s: &[u64], e: usize) -> bool {
    s[e / 64] >> (e % 64) & 1 == 1
}

fn clear(s: &mut [u64], e: usize) {
    s[e / 64] &= !(1 << (e % 64));
}

fn and_assign(a: &mut [u64], b: &[u64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x &= y;
    }
}

fn is_empty(s: &[u64]) -> bool {
    s.iter().all(|&w| w == 0)
}

fn intersects(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).any(|(x, y)| x & y != 0)
}

fn is_subset(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x & !y == 0)
}

fn and(a: &[u64], b: &[u64]) -> Vec<u64> {
    a.iter().zip(b).map(|(x, y)| x & y).collect()
}

fn count_and(a: &[u64], b: &[u64]) -> u32 {
    a.iter().zip(b).map(|(x, y)| (x & y).count_ones()).sum()
}

fn and_not(a: &mut [u64], b: &[u64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x &= !y;
    }
}

fn or_assign(a: &mut [u64], b: &[u64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x |= y;
    }
}

fn elements_of(s: &[u64]) -> impl Iterator<Item = usize> + '_ {
    s.iter().enumerate().flat_map(|(w, &word)| {
        let mut bits = word;
        std::iter::from_fn(move || {
            if bits == 0 {
                return None;
            }
            let b = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            Some(64 * w + b)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-output function of `n` inputs that is 1 on `on` and free on `dc`.
    fn single(n: usize, on: &[u32], dc: &[u32]) -> Function {
        let mut f = Function::new(n, 1).unwrap();
        for &x in on {
            f.set_on(x, 0);
        }
        for &x in dc {
            f.set_dont_care(x, 0);
        }
        f
    }

    /// A cube written x0 first: `1` direct, `0` inverse, `-` absent.
    fn cube(s: &str, or: u32) -> Row {
        let mut r = Row {
            or,
            ..Row::default()
        };
        for (i, c) in s.chars().enumerate() {
            match c {
                '1' => r.direct |= 1 << i,
                '0' => r.inverse |= 1 << i,
                _ => {}
            }
        }
        r
    }

    fn sorted(mut v: Vec<Row>) -> Vec<Row> {
        v.sort_unstable_by_key(|r| (r.direct, r.inverse, r.or));
        v
    }

    /// Index of a state written x0 first, as a cube of 0 and 1.
    fn state(s: &str) -> u32 {
        s.chars()
            .enumerate()
            .map(|(i, c)| ((c == '1') as u32) << i)
            .sum()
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

    #[test]
    fn cube_states_walks_the_cube() {
        let r = cube("1-0-", 1);
        let mut s: Vec<u32> = cube_states(&r, 4).collect();
        s.sort_unstable();
        assert_eq!(
            s,
            [state("1000"), state("1100"), state("1001"), state("1101")]
        );
        assert_eq!(cube_states(&Row::default(), 3).count(), 8);
    }
}
