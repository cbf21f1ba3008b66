//! The multiple-output prime implicants of a function (Quine–McCluskey, tags for the outputs),
//! and the input states inside a cube.

use std::collections::HashMap;

use crate::ehw::pla::Row;

use super::function::Function;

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

/// The input states inside a row's cube (its product is 1 there).
pub(super) fn cube_states(row: &Row, inputs: usize) -> impl Iterator<Item = u32> {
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

#[cfg(test)]
mod tests {
    use super::super::fixtures::cube;
    use super::*;

    /// Index of a state written x0 first, as a cube of 0 and 1.
    fn state(s: &str) -> u32 {
        s.chars()
            .enumerate()
            .map(|(i, c)| ((c == '1') as u32) << i)
            .sum()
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
