//! What `gatebot online` prints and draws: the time line after the run's lines, and the real
//! legs over time with numbered axes.

use gatebot_core::learn::online::{Mode, Record};
use gatebot_render::online::{TrialsFigure, online_time_line};
use gatebot_render::recording::Item;

/// The time line is a line of its own; model-free, which has no model, leaves out the time in
/// the model.
#[test]
fn the_time_line_stands_alone_and_names_the_model_only_where_there_is_one() {
    let based = online_time_line(Mode::ModelBased, 33.94, 0.000_52);
    assert_eq!(
        based,
        "  took 33.9 s, 0.52 ms in the model per real motion\n"
    );
    let free = online_time_line(Mode::ModelFree, 12.14, 0.0);
    assert_eq!(free, "  took 12.1 s\n");
}

/// A record of `trials` real legs, one leg a trial (model-based), each of 100 motions.
fn record_of(trials: usize) -> Record {
    let trial = serde_json::json!({
        "legs": 1, "reached": 1, "hits": 0, "motions": 100, "faulty": false,
    });
    serde_json::from_value(serde_json::json!({
        "mode": "model-based",
        "succeeded": false,
        "real_motions": 100 * trials,
        "real_hits": 0,
        "model_evaluations": 0,
        "model_robot_steps": 0,
        "controller": "",
        "trials": vec![trial; trials],
        "downloads": [],
    }))
    .expect("a record")
}

/// The legs figure numbers its x axis as the other figures do: round numbers from 0 to the
/// trials run, each under the place it counts to.
#[test]
fn the_legs_figure_numbers_its_x_axis() {
    let thousands: Vec<String> = (0..=10).map(|k| (200 * k).to_string()).collect();
    for (trials, expected) in [
        (64, vec!["0", "10", "20", "30", "40", "50", "60"]),
        (6, vec!["0", "1", "2", "3", "4", "5", "6"]),
        (2000, thousands.iter().map(String::as_str).collect()),
    ] {
        let record = record_of(trials);
        let rec = gatebot_render::record(&TrialsFigure { run: &record });
        let ticks: Vec<(f64, &str)> = rec
            .with_class("x-tick")
            .map(|i| match i {
                Item::Text(p, s, _) => (p.0, s.as_str()),
                other => panic!("not a text: {other:?}"),
            })
            .collect();
        let labels: Vec<&str> = ticks.iter().map(|t| t.1).collect();
        assert_eq!(labels, expected, "{trials} trials");
        // evenly spaced, left to right
        let gaps: Vec<f64> = ticks.windows(2).map(|w| w[1].0 - w[0].0).collect();
        assert!(
            gaps.iter().all(|g| (g - gaps[0]).abs() < 1e-6 && *g > 0.0),
            "{gaps:?}"
        );
    }
}
