//! A set of the robot's 256 input states: which states a controller was seen to sense. The
//! minimizer leaves the states outside such a set free (don't-cares); the episode code fills
//! one as the robot drives (an `Observer` of the task).

/// A set of input states, each one of the 256 values of the 8 input bits.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateSet {
    seen: [bool; 256],
}

impl Default for StateSet {
    fn default() -> Self {
        Self { seen: [false; 256] }
    }
}

impl StateSet {
    /// Adds state `x`.
    pub fn insert(&mut self, x: u8) {
        self.seen[x as usize] = true;
    }

    /// Whether state `x` is in the set.
    pub fn contains(&self, x: u8) -> bool {
        self.seen[x as usize]
    }

    /// Number of states in the set.
    pub fn count(&self) -> usize {
        self.seen.iter().filter(|&&s| s).count()
    }

    /// The states not in the set, in increasing order.
    pub fn unseen(&self) -> impl Iterator<Item = u8> + '_ {
        (0..=255u8).filter(|&x| !self.seen[x as usize])
    }

    /// Adds every state of `other`.
    pub fn add(&mut self, other: &StateSet) {
        for (s, o) in self.seen.iter_mut().zip(&other.seen) {
            *s |= *o;
        }
    }

    /// Number of states in this set but not in `known`.
    pub fn count_outside(&self, known: &StateSet) -> usize {
        (0..=255u8)
            .filter(|&x| self.contains(x) && !known.contains(x))
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_set_counts_and_compares() {
        let mut v = StateSet::default();
        v.insert(7);
        assert!(v.contains(7));
        assert_eq!(v.count(), 1);
        assert_eq!(v.unseen().count(), 255);
        let mut w = StateSet::default();
        w.insert(9);
        assert_eq!((w.count_outside(&v), v.count_outside(&w)), (1, 1));
        w.add(&v);
        assert_eq!(
            (w.count(), w.count_outside(&v), v.count_outside(&w)),
            (2, 1, 0)
        );
    }
}
