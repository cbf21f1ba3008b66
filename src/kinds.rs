//! What a file given as a controller is when it is not a controller file: each file gatebot
//! writes (a run's `run.json`, `checkpoint.json` and `generations.csv`; `summary.json` and
//! `trajectory.csv` of `run --out`; the plan, jobs and `reproduction.json` of `reproduce`;
//! the Berkeley PLA, Verilog and bitstream of `export`) and the TOML it reads (worlds, run
//! configurations, recipes), told by marks only that kind has, with what to give instead.
//! Anything else is left to the core's parse error.

use std::path::Path;

use serde_json::Value;

/// Why `text`, the file `path` given as a controller, is not one and what to give instead
/// (`not a controller file but …; …`), when it is a kind of file gatebot knows.
pub fn not_a_controller(path: &Path, text: &str) -> Option<String> {
    let kind = json_kind(path, text).or_else(|| text_kind(path, text))?;
    Some(format!("not a controller file but {kind}"))
}

/// The kind of a JSON file gatebot writes, from its `format` or its fields.
fn json_kind(path: &Path, text: &str) -> Option<String> {
    if !text.trim_start().starts_with('{') {
        return None;
    }
    let value: Value = serde_json::from_str(text).ok()?;
    let has = |field: &str| value.get(field).is_some();
    let best = path.with_file_name("best.json");
    let dir = dir_of(path);
    let kind = match value.get("format").and_then(Value::as_str) {
        Some("gatebot-run") => format!(
            "the summary of a `gatebot evolve` run (run.json); its controller is {}",
            best.display()
        ),
        Some("gatebot-checkpoint") => format!(
            "a checkpoint of `gatebot evolve`; the run's controller is {} (to go on \
             evolving: `gatebot evolve --resume {dir}`)",
            best.display()
        ),
        Some("gatebot-reproduction-plan") => format!(
            "the plan of `gatebot reproduce`, which holds seeds, not controllers (to go on: \
             `gatebot reproduce --resume {dir}`)"
        ),
        Some("gatebot-reproduction") => "the findings of `gatebot reproduce` \
             (reproduction.json), which hold numbers, not controllers"
            .into(),
        _ if has("definition") && (has("run") || has("search")) => {
            "a finished job of `gatebot reproduce`, which holds a run's numbers, not a \
             controller file"
                .into()
        }
        _ if has("controller") && has("outcome") && has("legs") => {
            let controller = value["controller"].as_str().unwrap_or("unnamed");
            format!(
                "the summary of a `gatebot run --out` replay (summary.json); the controller \
                 it replayed is {controller}"
            )
        }
        _ => return None,
    };
    Some(kind)
}

/// The kind of a text file gatebot writes or reads, from its first lines or its keys.
fn text_kind(path: &Path, text: &str) -> Option<String> {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#') && !l.starts_with("//"))
        .collect();
    let first = *lines.first()?;
    let best = path.with_file_name("best.json");
    let exported = "which gatebot cannot read back: give the controller file it was \
                    exported from";
    let kind = if [".i", ".o", ".p", ".ilb", ".ob", ".type"]
        .iter()
        .any(|d| first.split_whitespace().next() == Some(*d))
    {
        format!(
            "a Berkeley PLA: make it one with `gatebot import --pla {} -o FILE.json`",
            path.display()
        )
    } else if lines.iter().any(|l| l.starts_with("module ")) {
        format!("Verilog, {exported}")
    } else if lines.iter().all(|l| matches!(*l, "0" | "1")) {
        format!("a bitstream, {exported}")
    } else if first.starts_with("generation,best_fitness,") {
        format!(
            "the generations of a `gatebot evolve` run (generations.csv); its controller is {}",
            best.display()
        )
    } else if first.starts_with("step,leg,x,y,") {
        "the trajectory of a `gatebot run --out` replay (trajectory.csv)".into()
    } else if has_key(&lines, "arena") || lines.contains(&"[[obstacle]]") {
        "a world file: give it with `--world`".into()
    } else if lines
        .iter()
        .any(|l| matches!(*l, "[ga]" | "[model]" | "[train]"))
    {
        "a run configuration: give it with `--config`".into()
    } else if has_key(&lines, "arena_width") || has_key(&lines, "shapes") {
        "a world generator's recipe: give it with `--recipe`".into()
    } else {
        return None;
    };
    Some(kind)
}

/// Whether one of `lines` sets the top-level TOML `key` (`key = …`).
fn has_key(lines: &[&str], key: &str) -> bool {
    lines.iter().any(|l| {
        l.strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='))
    })
}

/// The directory of `path`, `.` for a bare file name.
fn dir_of(path: &Path) -> String {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.display().to_string(),
        _ => ".".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(name: &str, text: &str) -> Option<String> {
        not_a_controller(Path::new(name), text)
    }

    #[test]
    fn the_files_of_a_run_name_its_controller() {
        let run = kind("runs/a/run.json", r#"{"format": "gatebot-run", "seed": 1}"#).unwrap();
        assert!(run.ends_with("its controller is runs/a/best.json"), "{run}");
        let checkpoint = kind(
            "runs/a/checkpoint.json",
            r#"{"format": "gatebot-checkpoint"}"#,
        );
        assert!(
            checkpoint
                .unwrap()
                .contains("`gatebot evolve --resume runs/a`")
        );
        let csv = kind(
            "generations.csv",
            "generation,best_fitness,best_reaches\n0,1.5,1\n",
        );
        assert!(csv.unwrap().ends_with("its controller is best.json"));
    }

    #[test]
    fn a_replay_summary_names_the_controller_it_replayed() {
        let text =
            r#"{"world": "convex", "controller": "handcoded", "outcome": "done", "legs": 64}"#;
        assert!(
            kind("summary.json", text)
                .unwrap()
                .ends_with("the controller it replayed is handcoded")
        );
    }

    #[test]
    fn exported_and_toml_files_are_told_apart() {
        let pla = ".i 8\n.o 3\n.p 1\n1------- 100\n.e\n";
        assert!(
            kind("c.pla", pla)
                .unwrap()
                .contains("gatebot import --pla c.pla")
        );
        let verilog = "// gatebot\nmodule gatebot_ctrl(input [7:0] x, output [2:0] y);\n";
        assert!(
            kind("c.v", verilog)
                .unwrap()
                .starts_with("not a controller file but Verilog")
        );
        assert!(kind("c.bits", "0\n1\n1\n").unwrap().contains("a bitstream"));
        let world = "name = \"w\"\narena = { width = 4.0, height = 4.0 }\n";
        assert!(
            kind("w.toml", world)
                .unwrap()
                .ends_with("give it with `--world`")
        );
        assert!(
            kind("c.toml", "[ga]\npopulation = 20\n")
                .unwrap()
                .contains("--config")
        );
        assert!(
            kind("r.toml", "arena_width = [4.0, 6.0]\n")
                .unwrap()
                .contains("--recipe")
        );
    }

    #[test]
    fn other_files_are_left_to_the_parse_error() {
        for text in [
            "",
            "{",
            r#"{"format": "gatebot-controller"}"#,
            "[1, 2]",
            "hello",
        ] {
            assert_eq!(kind("c.json", text), None, "{text}");
        }
    }
}
