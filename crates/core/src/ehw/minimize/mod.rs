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
//!
//! One concept a file: the function and its don't-cares (`function`), its prime implicants
//! (`primes`), the covering search (`cover`), and the minimum PLA with its OR fuses
//! connected (`minimum`).
//!
//! [`StateSet`]: crate::ehw::states::StateSet

mod cover;
#[cfg(test)]
mod fixtures;
mod function;
mod minimum;
mod primes;

pub use function::{Function, MAX_INPUTS, MinimizeError};
pub use minimum::{Minimized, Options, literals, live_rows, minimize, minimize_pla};
pub use primes::prime_implicants;
