//! The covering problem of the chosen primes and its branch and bound: essential primes,
//! dominance, a lower bound, and the element with the fewest primes to branch on.

use std::collections::HashMap;

use crate::ehw::pla::Row;

use super::function::Function;
use super::primes::cube_states;

/// The weight of a row in the cost; an AND fuse costs 1, so rows count first.
const ROW_COST: u64 = 1 << 24;

/// The covering problem: elements are ON pairs (state, output); a prime covers a set of them.
pub(super) struct CoverProblem {
    /// Words of an element bitset.
    words: usize,
    /// Number of elements.
    elements: usize,
    /// The useful primes (covering at least one element).
    pub(super) rows: Vec<Row>,
    /// For each prime, the elements it covers.
    pub(super) cover: Vec<Vec<u64>>,
    /// For each prime, its cost: a row and its AND fuses.
    cost: Vec<u64>,
    /// For each element, the primes covering it.
    by_element: Vec<Vec<usize>>,
}

impl CoverProblem {
    pub(super) fn new(f: &Function, primes: &[Row]) -> Self {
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
    pub(super) fn full(&self) -> Vec<u64> {
        let mut s = vec![0u64; self.words];
        for e in 0..self.elements {
            s[e / 64] |= 1 << (e % 64);
        }
        s
    }

    /// A cover chosen greedily (most new elements, then cheapest), made irredundant.
    pub(super) fn greedy(&self) -> (u64, Vec<usize>) {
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
pub(super) struct Search<'a> {
    pub(super) problem: &'a CoverProblem,
    /// The cheapest cover found: its cost and primes.
    pub(super) best: Option<(u64, Vec<usize>)>,
    pub(super) nodes: u64,
    pub(super) limit: u64,
    pub(super) truncated: bool,
}

impl Search<'_> {
    fn best_cost(&self) -> u64 {
        self.best.as_ref().map_or(u64::MAX, |b| b.0)
    }

    /// Covers `uncovered` with primes from `active`, given `chosen` so far at `cost`.
    pub(super) fn branch(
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
