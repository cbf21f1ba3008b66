//! Leg reuse: a leg driven on its own from its start is a deterministic function of the world,
//! the start and the motions its controller chooses in the input states it senses. A
//! controller whose motion table agrees with an already driven one on every state that leg
//! sensed drives it step for step as that one did (the same first state, the same motion, the
//! same next pose, and so on), so its outcome can be taken without simulating it. Twins (the
//! same motion table from other fuse bits), offspring whose mutations and crossovers touch only
//! states a leg never met, and successive champions in the same validation worlds are all such
//! cases.
//!
//! A `LegMemo` keeps, for each leg of one task, the legs driven there: the states sensed (a
//! 256-bit mask), the motions chosen in them (three 256-bit planes, one per bit of the motion
//! code) and the outcome. A controller is matched against a record by twelve word compares.
//! The memo belongs to one task — one simulator, one set of starts, one `max_steps` — and is
//! only ever asked about that task's legs. What it returns is exact, so the results are the
//! same bits with or without it, on any number of threads and whatever it holds.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use crate::sim::robot::Pose;

/// How a leg ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LegEnd {
    /// The robot reached the target.
    Reached,
    /// It touched a wall or obstacle.
    Hit,
    /// It ran out of steps.
    Stuck,
}

/// A leg driven on its own: how it ended, its steps and where the robot was at the end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LegOutcome {
    pub end: LegEnd,
    pub steps: u32,
    pub pose: Pose,
}

/// A set of input states as 256 bits, four words.
pub(crate) type StateBits = [u64; 4];

/// Adds state `x` to `set`.
pub(crate) fn insert(set: &mut StateBits, x: u8) {
    set[usize::from(x >> 6)] |= 1 << (x & 63);
}

/// A controller's motion table as three bit planes: bit `x` of plane `b` is bit `b` of the
/// motion code of input state `x`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct MotionPlanes([StateBits; 3]);

impl MotionPlanes {
    /// The planes of a motion table (codes 0..8).
    pub fn of(table: &[u8; 256]) -> Self {
        let mut planes = [[0u64; 4]; 3];
        for (x, &code) in table.iter().enumerate() {
            for (b, plane) in planes.iter_mut().enumerate() {
                plane[x >> 6] |= u64::from((code >> b) & 1) << (x & 63);
            }
        }
        Self(planes)
    }

    /// The planes with every state outside `set` cleared.
    fn within(&self, set: &StateBits) -> Self {
        Self(
            self.0
                .map(|plane| std::array::from_fn(|w| plane[w] & set[w])),
        )
    }

    /// Whether the two tables give the same motion in every state of `set`.
    #[inline]
    fn agree_on(&self, other: &Self, set: &StateBits) -> bool {
        (0..4).all(|w| {
            let differ = (self.0[0][w] ^ other.0[0][w])
                | (self.0[1][w] ^ other.0[1][w])
                | (self.0[2][w] ^ other.0[2][w]);
            differ & set[w] == 0
        })
    }
}

/// One leg driven: the states it sensed, the motions chosen there, and its outcome.
#[derive(Debug, Clone, Copy)]
struct Record {
    sensed: StateBits,
    motions: MotionPlanes,
    outcome: LegOutcome,
}

/// One leg's records: up to [`RECORDS_PER_LEG`] in a ring, the newest replacing the oldest.
#[derive(Debug, Default)]
struct Records {
    ring: Vec<Record>,
    /// Where the next record goes once the ring is full.
    next: usize,
}

impl Records {
    /// The outcome of the newest record whose motions `motions` agree with on its states.
    fn find(&self, motions: &MotionPlanes) -> Option<LegOutcome> {
        // below `next` the records that replaced the oldest, newest last; from it the rest
        let (replaced, rest) = self.ring.split_at(self.next);
        replaced
            .iter()
            .rev()
            .chain(rest.iter().rev())
            .find(|r| r.motions.agree_on(motions, &r.sensed))
            .map(|r| r.outcome)
    }

    fn push(&mut self, record: Record) {
        if self.ring.len() < RECORDS_PER_LEG {
            self.ring.push(record);
        } else {
            self.ring[self.next] = record;
            self.next = (self.next + 1) % RECORDS_PER_LEG;
        }
    }
}

/// What a memo has saved: legs taken from it and legs driven, and their robot steps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReuseStats {
    /// Legs whose outcome was taken from an earlier leg.
    pub legs_reused: u64,
    /// Legs simulated.
    pub legs_driven: u64,
    /// Robot steps of the legs reused (not simulated).
    pub steps_reused: u64,
    /// Robot steps simulated.
    pub steps_driven: u64,
}

impl ReuseStats {
    /// The share of legs reused, 0 when none were asked for.
    pub fn leg_rate(&self) -> f64 {
        ratio(self.legs_reused, self.legs_reused + self.legs_driven)
    }

    /// The share of robot steps reused.
    pub fn step_rate(&self) -> f64 {
        ratio(self.steps_reused, self.steps_reused + self.steps_driven)
    }

    /// The two counts summed.
    pub fn plus(self, other: Self) -> Self {
        Self {
            legs_reused: self.legs_reused + other.legs_reused,
            legs_driven: self.legs_driven + other.legs_driven,
            steps_reused: self.steps_reused + other.steps_reused,
            steps_driven: self.steps_driven + other.steps_driven,
        }
    }

    /// What was counted since `earlier`, a count taken before this one.
    pub fn minus(self, earlier: Self) -> Self {
        Self {
            legs_reused: self.legs_reused - earlier.legs_reused,
            legs_driven: self.legs_driven - earlier.legs_driven,
            steps_reused: self.steps_reused - earlier.steps_reused,
            steps_driven: self.steps_driven - earlier.steps_driven,
        }
    }
}

fn ratio(part: u64, whole: u64) -> f64 {
    if whole == 0 {
        0.0
    } else {
        part as f64 / whole as f64
    }
}

/// Counts what memos save: a handle that several memos (the tasks of one evolution) share.
#[derive(Debug, Clone, Default)]
pub struct ReuseCounter(Arc<Counts>);

#[derive(Debug, Default)]
struct Counts {
    legs_reused: AtomicU64,
    legs_driven: AtomicU64,
    steps_reused: AtomicU64,
    steps_driven: AtomicU64,
}

impl ReuseCounter {
    /// What the memos counted here have saved so far.
    pub fn stats(&self) -> ReuseStats {
        let c = &self.0;
        ReuseStats {
            legs_reused: c.legs_reused.load(Ordering::Relaxed),
            legs_driven: c.legs_driven.load(Ordering::Relaxed),
            steps_reused: c.steps_reused.load(Ordering::Relaxed),
            steps_driven: c.steps_driven.load(Ordering::Relaxed),
        }
    }
}

/// Records kept per leg; the oldest goes when a leg has this many.
const RECORDS_PER_LEG: usize = 256;

/// The legs driven in one task, per leg; safe to share between threads.
pub(crate) struct LegMemo {
    legs: Box<[Mutex<Records>]>,
    counter: ReuseCounter,
}

impl LegMemo {
    /// An empty memo of a task with `legs` legs, counting in `counter`.
    pub fn new(legs: usize, counter: ReuseCounter) -> Self {
        Self {
            legs: (0..legs).map(|_| Mutex::new(Records::default())).collect(),
            counter,
        }
    }

    /// The outcome of leg `leg` for a controller of `motions`, when a leg driven before
    /// chose the same motions in every state it sensed.
    pub fn find(&self, leg: usize, motions: &MotionPlanes) -> Option<LegOutcome> {
        let found = self.records(leg).find(motions);
        if let Some(outcome) = found {
            let c = &self.counter.0;
            c.legs_reused.fetch_add(1, Ordering::Relaxed);
            c.steps_reused
                .fetch_add(u64::from(outcome.steps), Ordering::Relaxed);
        }
        found
    }

    /// Keeps leg `leg` as driven by a controller of `motions`, which sensed `sensed`.
    pub fn keep(&self, leg: usize, motions: &MotionPlanes, sensed: StateBits, outcome: LegOutcome) {
        let c = &self.counter.0;
        c.legs_driven.fetch_add(1, Ordering::Relaxed);
        c.steps_driven
            .fetch_add(u64::from(outcome.steps), Ordering::Relaxed);
        // a twin driven at the same time on another thread may keep the same leg: the two
        // records are the same, and either answers
        self.records(leg).push(Record {
            sensed,
            motions: motions.within(&sensed),
            outcome,
        });
    }

    /// Where the memo counts what it saves.
    pub fn counter(&self) -> &ReuseCounter {
        &self.counter
    }

    fn records(&self, leg: usize) -> std::sync::MutexGuard<'_, Records> {
        // a panic while holding the lock cannot leave the records half-changed
        self.legs[leg].lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl fmt::Debug for LegMemo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LegMemo")
            .field("legs", &self.legs.len())
            .field("stats", &self.counter.stats())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(steps: u32) -> LegOutcome {
        LegOutcome {
            end: LegEnd::Stuck,
            steps,
            pose: Pose::default(),
        }
    }

    fn set(states: &[u8]) -> StateBits {
        let mut s = [0; 4];
        for &x in states {
            insert(&mut s, x);
        }
        s
    }

    #[test]
    fn planes_hold_every_motion_code() {
        let table: [u8; 256] = std::array::from_fn(|x| (x * 7 % 8) as u8);
        let planes = MotionPlanes::of(&table);
        for (x, &expected) in table.iter().enumerate() {
            let code: u8 = (0..3)
                .map(|b| (((planes.0[b][x >> 6] >> (x & 63)) & 1) as u8) << b)
                .sum();
            assert_eq!(code, expected, "state {x}");
        }
    }

    #[test]
    fn a_leg_is_found_only_by_tables_that_agree_on_its_states() {
        let memo = LegMemo::new(2, ReuseCounter::default());
        let table = [3u8; 256];
        let sensed = set(&[0, 63, 64, 200]);
        memo.keep(1, &MotionPlanes::of(&table), sensed, outcome(17));
        // another leg knows nothing
        assert_eq!(memo.find(0, &MotionPlanes::of(&table)), None);
        // a table changed only outside the sensed states drives the leg as it was driven
        let mut other = table;
        other[1] = 5;
        other[255] = 0;
        assert_eq!(memo.find(1, &MotionPlanes::of(&other)), Some(outcome(17)));
        // a change in any sensed state, in any bit of its code, is another leg
        for x in [0usize, 63, 64, 200] {
            for flip in [1u8, 2, 4] {
                let mut changed = table;
                changed[x] ^= flip;
                assert_eq!(
                    memo.find(1, &MotionPlanes::of(&changed)),
                    None,
                    "{x} {flip}"
                );
            }
        }
        let stats = memo.counter.stats();
        assert_eq!((stats.legs_reused, stats.steps_reused), (1, 17));
        assert_eq!((stats.legs_driven, stats.steps_driven), (1, 17));
        assert_eq!(stats.leg_rate(), 0.5);
    }

    #[test]
    fn the_oldest_record_goes_first() {
        let memo = LegMemo::new(1, ReuseCounter::default());
        let tables: Vec<[u8; 256]> = (0..=RECORDS_PER_LEG)
            .map(|i| std::array::from_fn(|x| (i >> (3 * x.min(3)) & 7) as u8))
            .collect();
        for (i, t) in tables.iter().enumerate() {
            memo.keep(0, &MotionPlanes::of(t), set(&[0, 1, 2]), outcome(i as u32));
        }
        assert_eq!(memo.find(0, &MotionPlanes::of(&tables[0])), None);
        let last = RECORDS_PER_LEG;
        assert_eq!(
            memo.find(0, &MotionPlanes::of(&tables[last])),
            Some(outcome(last as u32))
        );
    }
}
