//! What the minimizer's tests share: a one-output function, and a cube written out.

use crate::ehw::pla::Row;

use super::function::Function;

/// A one-output function of `n` inputs that is 1 on `on` and free on `dc`.
pub(super) fn single(n: usize, on: &[u32], dc: &[u32]) -> Function {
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
pub(super) fn cube(s: &str, or: u32) -> Row {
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
