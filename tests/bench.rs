//! `gatebot bench`: what it reports (never how fast: timings are not asserted).

use crate::common::{code, gatebot, stdout};

/// `--json` has the truth table, the step, the batch, the generated-world evolution with and
/// without leg reuse, and the scaling table: the obstacle sweep (10 to
/// 10,000 at one density, the arena growing with them) and the arena sweep (100 obstacles).
/// `--out` writes the same JSON and the scaling figure, and a second run into the same
/// directory is refused at once unless `--force`.
#[test]
fn bench_json_reports_the_cost_as_worlds_grow() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "bench",
        "--json",
        "--generations",
        "1",
        "--generated-generations",
        "12",
        "--out",
        "b",
    ];
    let out = gatebot(tmp.path(), &args);
    assert_eq!(code(&out), 0, "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let written = std::fs::read_to_string(tmp.path().join("b/bench.json")).unwrap();
    assert_eq!(written, stdout(&out));
    let svg = std::fs::read_to_string(tmp.path().join("b/scaling.svg")).unwrap();
    assert_eq!(svg.matches("<circle").count(), 8, "one dot per world");
    assert!(tmp.path().join("b/scaling.png").exists());
    let again = gatebot(tmp.path(), &args);
    assert_eq!(code(&again), 2);
    assert!(
        String::from_utf8_lossy(&again.stderr).contains("holds bench.json already"),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(tmp.path().join("b/bench.json")).unwrap(),
        written
    );
    assert!(v["truth_table_ns"].as_f64().unwrap() > 0.0);
    assert_eq!(v["batch_assessments"], 256, "bench_batch.py's batch");
    assert!(v["batch_seconds"].as_f64().unwrap() > 0.0);
    // the generated-world evolution with and without leg reuse (bench checks the bits are the
    // same): a rate per generation, some legs reused after generation 0
    let generated = &v["generated"];
    assert!(generated["without_reuse_seconds"].as_f64().unwrap() > 0.0);
    assert!(generated["speedup"].as_f64().unwrap() > 0.0);
    assert!(generated["reused"]["legs"].as_u64().unwrap() > 0);
    let rates = generated["reuse_by_generation"].as_array().unwrap();
    assert_eq!(rates.len(), 12);
    assert!(rates[1]["legs"].as_f64().unwrap() > rates[0]["legs"].as_f64().unwrap());
    let rows = v["scaling"].as_array().unwrap();
    let sweep = |name: &str| -> Vec<(u64, f64)> {
        rows.iter()
            .filter(|r| r["sweep"] == name)
            .map(|r| {
                assert!(r["ns_per_step"].as_f64().unwrap() > 0.0, "{r}");
                assert!(r["steps"].as_u64().unwrap() > 0, "{r}");
                (
                    r["obstacles"].as_u64().unwrap(),
                    r["arena_m"].as_f64().unwrap(),
                )
            })
            .collect()
    };
    let obstacles = sweep("obstacles");
    assert_eq!(
        obstacles.iter().map(|r| r.0).collect::<Vec<_>>(),
        [10, 100, 1_000, 10_000]
    );
    // one density: the arena's area grows with the obstacles
    for (n, side) in &obstacles {
        assert!(
            (side * side / *n as f64 - 2.5).abs() < 1e-9,
            "{n} in {side} m"
        );
    }
    let arena = sweep("arena");
    assert!(arena.len() >= 3 && arena.iter().all(|r| r.0 == 100));
    assert!(arena.windows(2).all(|w| w[0].1 < w[1].1));
}
