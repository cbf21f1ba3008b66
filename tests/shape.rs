//! The CLI's shape, checked on its source: `main.rs` calls each subcommand's `cmd_*` module,
//! and no `cmd_*` module uses another (what several share lives in the shared modules).

use crate::common::repo_file;

/// The `cmd_*` modules of `src/`, by name, with their code.
fn commands() -> Vec<(String, String)> {
    let mut found: Vec<(String, String)> = std::fs::read_dir(repo_file("src"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|path| {
            let name = path.file_stem()?.to_str()?.to_string();
            let code = std::fs::read_to_string(&path).ok()?;
            name.starts_with("cmd_").then_some((name, code))
        })
        .collect();
    found.sort();
    found
}

/// The `cmd_*` modules `code` names, outside comments.
fn commands_used(code: &str, names: &[String]) -> Vec<String> {
    let code: String = code
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    names
        .iter()
        .filter(|n| code.contains(&format!("{n}::")) || code.contains(&format!("{{{n},")))
        .cloned()
        .collect()
}

#[test]
fn no_command_module_uses_another() {
    let commands = commands();
    assert!(commands.len() >= 10, "{} cmd_* modules", commands.len());
    let names: Vec<String> = commands.iter().map(|(n, _)| n.clone()).collect();
    for (name, code) in &commands {
        let others: Vec<String> = commands_used(code, &names)
            .into_iter()
            .filter(|n| n != name)
            .collect();
        assert!(others.is_empty(), "{name} uses {others:?}");
    }
}

#[test]
fn the_check_sees_a_use_but_not_a_comment() {
    let names = vec!["cmd_online".to_string(), "cmd_run".to_string()];
    let code = "use crate::cmd_online::real_world;\n// cmd_run::run\n";
    assert_eq!(commands_used(code, &names), vec!["cmd_online".to_string()]);
}
