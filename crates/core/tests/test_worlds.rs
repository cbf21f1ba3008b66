//! The held-out test worlds under `worlds/test/` (never used in training) are valid and give
//! 64 new positions.

use gatebot_core::params::ModelParams;
use gatebot_core::task::Task;
use gatebot_core::world::World;

#[test]
fn held_out_test_worlds_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/test");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path.file_stem().unwrap().to_str().unwrap();
        let model = ModelParams::default();
        let world = World::from_toml(&text, name, &model)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let task = Task::new(world, model).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(task.restarts().len(), 64, "{}", path.display());
        n += 1;
    }
    assert!(n >= 5, "expected at least 5 test worlds, found {n}");
}
