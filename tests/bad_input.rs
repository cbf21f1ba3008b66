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
    // the same as the on-line robot's prior
    assert_bad(
        tmp.path(),
        &["online", "--controller", &file, "--max-legs", "2"],
        &file,
        "8 inputs",
    );
}

/// A `--world` that is neither a built-in name nor a file: the message lists every built-in
/// world, group by group.
#[test]
fn unknown_world_name_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["run", "--controller", "handcoded", "--world", "nosuchworld"];
    let out = gatebot(tmp.path(), &args);
    assert_one_line_error(&out, 2, &["nosuchworld"]);
    assert_eq!(
        crate::common::stderr(&out).trim_end(),
        "gatebot: --world nosuchworld: no such file or built-in world (the paper's worlds: \
         convex, concave, complex; test worlds: open4, corridor, centre6, tall, cross5; \
         held-out worlds: small3, open4x5, wall5, tees6x4, clutter6x5, zigzag3.5x6, \
         pockets7x5, wide8x6)"
    );
}

/// A start heading beyond a full turn is refused by every command that loads the world.
#[test]
fn heading_beyond_a_full_turn_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(repo_file("worlds/convex.toml")).unwrap();
    let turned = good.replace("heading_deg = 0.0", "heading_deg = 1e300");
    assert_ne!(turned, good, "convex.toml gives its heading");
    let world = write(tmp.path(), "turned.toml", &turned);
    for command in ["run", "assess"] {
        let flag = if command == "run" {
            "--world"
        } else {
            "--worlds"
        };
        let args = [command, "--controller", "handcoded", flag, &world];
        assert_bad(
            tmp.path(),
            &args,
            &world,
            "start.heading_deg: must be within ±360°",
        );
    }
}

/// Runs `gatebot run --controller FILE` on the file `path` and asserts exit 2 with one line
/// naming the file and saying what it is: `not a controller file but {kind}`.
fn assert_not_a_controller(dir: &Path, path: &Path, kind: &str) {
    let file = path.display().to_string();
    let out = gatebot(dir, &["run", "--controller", &file, "--world", "convex"]);
    assert_one_line_error(&out, 2, &[]);
    let want = format!("gatebot: {file}: not a controller file but {kind}");
    assert_eq!(crate::common::stderr(&out).trim_end(), want);
}

/// The files of an evolution given as a controller say what they are and where its
/// controller is.
#[test]
fn a_run_file_as_controller_names_best_json() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write(
        tmp.path(),
        "small.toml",
        "[ga]\npopulation = 4\ntournament = 2\n",
    );
    let run = tmp.path().join("run");
    let run_s = run.display().to_string();
    let args = [
        "evolve",
        "--config",
        &config,
        "--generations",
        "1",
        "--out",
        &run_s,
    ];
    crate::common::assert_ok(&gatebot(tmp.path(), &args));
    let best = run.join("best.json").display().to_string();
    assert_not_a_controller(
        tmp.path(),
        &run.join("run.json"),
        &format!("the summary of a `gatebot evolve` run (run.json); its controller is {best}"),
    );
    assert_not_a_controller(
        tmp.path(),
        &run.join("checkpoint.json"),
        &format!(
            "a checkpoint of `gatebot evolve`; the run's controller is {best} (to go on \
             evolving: `gatebot evolve --resume {run_s}`)"
        ),
    );
    assert_not_a_controller(
        tmp.path(),
        &run.join("generations.csv"),
        &format!(
            "the generations of a `gatebot evolve` run (generations.csv); its controller is {best}"
        ),
    );
}

/// What `run --out`, `export` and `reproduce` write, given as a controller, says what it is.
#[test]
fn other_gatebot_files_as_controller_say_what_they_are() {
    let tmp = tempfile::tempdir().unwrap();
    let replay = tmp.path().join("replay");
    let args = [
        "run",
        "--controller",
        "handcoded",
        "--world",
        "convex",
        "--out",
        replay.to_str().unwrap(),
    ];
    crate::common::assert_ok(&gatebot(tmp.path(), &args));
    assert_not_a_controller(
        tmp.path(),
        &replay.join("summary.json"),
        "the summary of a `gatebot run --out` replay (summary.json); the controller it \
         replayed is handcoded",
    );
    let exported = "which gatebot cannot read back: give the controller file it was exported from";
    for (format, kind) in [
        ("verilog", format!("Verilog, {exported}")),
        ("fabric", format!("Verilog, {exported}")),
        ("bitstream", format!("a bitstream, {exported}")),
    ] {
        let file = tmp.path().join(format!("c.{format}"));
        let args = [
            "export",
            "--controller",
            "handcoded",
            "--format",
            format,
            "-o",
            file.to_str().unwrap(),
        ];
        crate::common::assert_ok(&gatebot(tmp.path(), &args));
        assert_not_a_controller(tmp.path(), &file, &kind);
    }
    let pla = tmp.path().join("c.pla");
    let args = [
        "export",
        "--controller",
        "handcoded",
        "--format",
        "pla",
        "-o",
    ];
    let mut args = args.to_vec();
    args.push(pla.to_str().unwrap());
    crate::common::assert_ok(&gatebot(tmp.path(), &args));
    assert_not_a_controller(
        tmp.path(),
        &pla,
        &format!(
            "a Berkeley PLA: make it one with `gatebot import --pla {} -o FILE.json`",
            pla.display()
        ),
    );
    let dir = tmp.path().join("repro");
    std::fs::create_dir(&dir).unwrap();
    let plan = dir.join("plan.json");
    std::fs::write(
        &plan,
        r#"{"format": "gatebot-reproduction-plan", "version": 1, "seeds": [1, 2], "generations": 60, "quick": true}"#,
    )
    .unwrap();
    assert_not_a_controller(
        tmp.path(),
        &plan,
        &format!(
            "the plan of `gatebot reproduce`, which holds seeds, not controllers (to go on: \
             `gatebot reproduce --resume {}`)",
            dir.display()
        ),
    );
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
