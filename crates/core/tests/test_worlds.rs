//! The held-out test worlds (`world::TEST`, never used in training) are exactly the files of
//! `worlds/test/`, and each is valid and gives 64 new positions.

use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::{self, World};

#[test]
fn held_out_test_worlds_are_the_files_and_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/test");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("toml"))
        .map(|p| p.file_stem().unwrap().to_str().unwrap().to_string())
        .collect();
    files.sort();
    let mut built_in: Vec<String> = world::TEST.iter().map(|(n, _)| n.to_string()).collect();
    built_in.sort();
    assert_eq!(
        files, built_in,
        "every file of worlds/test/ is in world::TEST"
    );
    assert!(built_in.len() >= 5);
    let model = ModelParams::default();
    for (name, _) in world::TEST {
        let world = World::builtin(name, &model).unwrap_or_else(|e| panic!("{name}: {e}"));
        let task = Task::new(world, model).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(task.restarts().len(), 64, "{name}");
    }
}

/// The worlds converted from other projects' maps (`worlds/converted/`, a held-out suite) are
/// valid, keep every rule and give 64 new positions.
#[test]
fn converted_worlds_are_valid_and_keep_the_rules() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/converted");
    let model = ModelParams::default();
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let world = World::from_toml(&text, "converted", &model)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let broken = gatebot_core::sim::rules::check(&world, &model);
        assert_eq!(broken, vec![], "{}", path.display());
        assert_eq!(world.restart_positions(&model).unwrap().len(), 64);
        count += 1;
    }
    assert!(count >= 10, "{count} converted worlds");
}
