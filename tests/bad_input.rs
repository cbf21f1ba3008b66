//! Bad input exits 2 with exactly one line on stderr naming the file (SPEC §4).

use std::path::Path;

use gatebot_core::ehw::pla::{ControllerFile, Pla};

use crate::common::{assert_one_line_error, gatebot, repo_file, write};

/// Runs `gatebot ARGS` and asserts exit 2 with one stderr line containing `name` and `phrase`.
fn assert_bad(dir: &Path, args: &[&str], name: &str, phrase: &str) {
    assert_one_line_error(&gatebot(dir, args), 2, &[name, phrase]);
}

/// The built-in convex world with an unknown top-level key.
fn world_with_unknown_key() -> String {
    let good = std::fs::read_to_string(repo_file("worlds/convex.toml")).unwrap();
    format!("colour = \"red\"\n{good}")
}

/// A controller file of `pla` with `edit` applied to its JSON object.
fn controller(pla: &Pla, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value =
        serde_json::from_str(&ControllerFile::new(pla, Default::default()).to_json()).unwrap();
    edit(&mut v);
    v.to_string()
}

/// A world file with an unknown key, for `run` and for `evolve`.
#[test]
fn world_with_unknown_key_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let world = write(tmp.path(), "bad-world.toml", &world_with_unknown_key());
    let args = ["run", "--controller", "handcoded", "--world", &world];
    assert_bad(tmp.path(), &args, &world, "colour");
    let out = tmp.path().join("out");
    let args = [
        "evolve",
        "--generations",
        "2",
        "--world",
        &world,
        "--out",
        out.to_str().unwrap(),
    ];
    assert_bad(tmp.path(), &args, &world, "colour");
}

/// `worlds --check` on a bad world file.
#[test]
fn worlds_check_refuses_bad_world() {
    let tmp = tempfile::tempdir().unwrap();
    let world = write(tmp.path(), "bad-world.toml", &world_with_unknown_key());
    assert_bad(tmp.path(), &["worlds", "--check", &world], &world, "colour");
}

/// A controller file whose `format` is not `gatebot-controller`.
#[test]
fn controller_with_wrong_format_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = controller(&Pla::empty(50, 8, 3).unwrap(), |v| {
        v["format"] = "gatebot-brain".into()
    });
    let file = write(tmp.path(), "wrong-format.json", &text);
    assert_bad(
        tmp.path(),
        &["run", "--controller", &file, "--world", "convex"],
        &file,
        "format",
    );
}

/// A controller file whose `bits` has the wrong length for its sizes.
#[test]
fn controller_with_short_bits_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = controller(&Pla::empty(50, 8, 3).unwrap(), |v| {
        v["bits"] = "0".repeat(949).into()
    });
    let file = write(tmp.path(), "short-bits.json", &text);
    assert_bad(
        tmp.path(),
        &["run", "--controller", &file, "--world", "convex"],
        &file,
        "bits",
    );
}

/// A valid controller file of the wrong size for the robot (2 rows, 6 inputs, 3 outputs).
#[test]
fn controller_of_wrong_size_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let pla = Pla::empty(2, 6, 3).unwrap();
    let text = controller(&pla, |_| {});
    assert_eq!(
        ControllerFile::parse(&text).unwrap().0.bits.len(),
        30,
        "a valid file"
    );
    let file = write(tmp.path(), "six-inputs.json", &text);
    assert_bad(
        tmp.path(),
        &["run", "--controller", &file, "--world", "convex"],
        &file,
        "8 inputs",
    );
}

/// A `--world` that is neither a built-in name nor a file.
#[test]
fn unknown_world_name_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["run", "--controller", "handcoded", "--world", "nosuchworld"];
    assert_bad(tmp.path(), &args, "nosuchworld", "convex");
}

/// A config file with an unknown key.
#[test]
fn config_with_unknown_key_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write(
        tmp.path(),
        "bad-config.toml",
        "[ga]\npopulation = 20\nmutation_speed = 3\n",
    );
    let out = tmp.path().join("out");
    let args = [
        "evolve",
        "--config",
        &config,
        "--out",
        out.to_str().unwrap(),
    ];
    assert_bad(tmp.path(), &args, &config, "mutation_speed");
    assert!(!out.exists(), "nothing written");
}

/// A controller file that does not exist.
#[test]
fn missing_controller_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("nothing.json").display().to_string();
    assert_bad(
        tmp.path(),
        &["run", "--controller", &file, "--world", "convex"],
        &file,
        "",
    );
}
