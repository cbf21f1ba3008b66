//! How the write-up writes its numbers: spreads over seeds, counts, durations, the seeds, the
//! runs that solved.

use gatebot_core::experiments::plan::Findings;
use gatebot_core::experiments::reproduce::{SeedRun, Spread};
use gatebot_core::sim::world::RESTARTS;

/// "median 120 (quartiles 80–200)", or "—" for an empty sample.
pub(super) fn spread_text(s: Option<Spread>) -> String {
    match s {
        None => "—".into(),
        Some(s) if s.n == 1 => count_text(s.median),
        Some(s) => format!(
            "median {} (quartiles {}–{})",
            count_text(s.median),
            count_text(s.q1),
            count_text(s.q3)
        ),
    }
}

/// A statistic of counts (generations, rows): whole, or halfway between two (`36.5`), as
/// medians and quartiles of counts are; other values to one decimal.
pub(super) fn count_text(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

pub(super) fn duration_text(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.0} s")
    } else {
        format!("{:.1} minutes", seconds / 60.0)
    }
}

pub(super) fn seeds_text(findings: &Findings) -> String {
    let seeds = &findings.plan.seeds;
    match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if a != b => format!("Seeds {a}–{b}"),
        (Some(a), _) => format!("Seed {a}"),
        _ => "no seeds".into(),
    }
}

pub(super) fn solved_text(runs: &[SeedRun]) -> String {
    let solved = runs.iter().filter(|r| r.solved()).count();
    format!("{solved}/{} seeds reach all {RESTARTS}", runs.len())
}
