//! The core's shape, checked on its source: each folder uses only the folders before it —
//! `ehw`, then `sim`, then `learn`, then `experiments`, with `error` and `rng` beneath them
//! all — and no two files use each other, directly or round a longer cycle. Test code (after
//! `#[cfg(test)]`) and comments are not read.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, lowest first; a module may use its own layer and those below it.
const LAYERS: [&[&str]; 5] = [
    &["error", "rng"],
    &["ehw"],
    &["sim"],
    &["learn"],
    &["experiments"],
];

fn layer(module: &str) -> usize {
    let top = module.split("::").next().unwrap_or(module);
    LAYERS
        .iter()
        .position(|l| l.contains(&top))
        .unwrap_or_else(|| panic!("{module} is in no layer"))
}

/// The file's module path (`sim::task`, `error`) from its path under `src/`.
fn module_of(relative: &Path) -> String {
    let parts: Vec<String> = relative
        .with_extension("")
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let parts: Vec<&str> = parts
        .iter()
        .map(String::as_str)
        .filter(|p| *p != "mod")
        .collect();
    parts.join("::")
}

/// The paths (`folder::file`, or the root module, down to the last lowercase name) that
/// `code` names through `crate::` or `super::` (the parent of `module`), leaving out comments
/// and everything from the first `#[cfg(test)]` on; [`graph`] keeps of each the module it is in.
fn uses(module: &str, code: &str) -> BTreeSet<String> {
    let parent = module.rsplit_once("::").map_or("", |(p, _)| p);
    let mut used = BTreeSet::new();
    for line in code.lines() {
        let line = line.trim_start();
        if line.starts_with("#[cfg(test)]") {
            break;
        }
        if line.starts_with("//") {
            continue;
        }
        for (prefix, base) in [("crate::", ""), ("super::", parent)] {
            for (at, _) in line.match_indices(prefix) {
                let rest = &line[at + prefix.len()..];
                let names: Vec<&str> = rest
                    .split("::")
                    .map(|s| {
                        s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                            .next()
                            .unwrap_or("")
                    })
                    .take_while(|s| s.chars().next().is_some_and(|c| c.is_lowercase()))
                    .collect();
                if names.is_empty() {
                    continue;
                }
                let path = names.join("::");
                used.insert(if base.is_empty() {
                    path
                } else {
                    format!("{base}::{path}")
                });
            }
        }
    }
    used.remove(module);
    used
}

/// The module `path` is in: the longest start of it that is one of `modules` (`sim::robot` for
/// `sim::robot::fold_rays`), or `path` itself if none is.
fn module_in(path: &str, modules: &BTreeSet<String>) -> String {
    let mut start = path;
    while !modules.contains(start) {
        match start.rsplit_once("::") {
            Some((shorter, _)) => start = shorter,
            None => return path.to_string(),
        }
    }
    start.to_string()
}

/// Every module of the core's `src/` (but `lib.rs`) and the modules it uses.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut graph = BTreeMap::new();
    let mut dirs = vec![src.clone()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs")
                && path.file_name().unwrap() != "lib.rs"
            {
                let module = module_of(path.strip_prefix(&src).unwrap());
                let code = std::fs::read_to_string(&path).unwrap();
                let used = uses(&module, &code);
                graph.insert(module, used);
            }
        }
    }
    let modules: BTreeSet<String> = graph.keys().cloned().collect();
    for (module, used) in &mut graph {
        *used = used
            .iter()
            .map(|u| module_in(u, &modules))
            .filter(|u| u != module)
            .collect();
    }
    graph
}

/// The uses that go up a layer: `(user, used)`.
fn upward(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<(String, String)> {
    let mut up = Vec::new();
    for (module, used) in graph {
        for u in used {
            let same_root = LAYERS[0].contains(&module.as_str()) && layer(u) == 0;
            if layer(u) > layer(module) || same_root {
                up.push((module.clone(), u.clone()));
            }
        }
    }
    up
}

/// A cycle of modules, if the graph has one.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit<'a>(
        node: &'a str,
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|n| *n == node) {
            return Some(path[at..].iter().map(|s| s.to_string()).collect());
        }
        if done.contains(node) {
            return None;
        }
        path.push(node);
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node);
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut Vec::new(), &mut done))
}

#[test]
fn every_folder_uses_only_the_folders_before_it() {
    let graph = graph();
    assert!(
        graph.contains_key("sim::task") && graph.contains_key("error"),
        "{graph:?}"
    );
    assert!(
        graph["sim::task"].contains("ehw::states"),
        "the reader sees uses"
    );
    assert!(
        graph["sim::robot::scene"].contains("sim::robot::pose"),
        "and those of a folder's folder"
    );
    assert_eq!(upward(&graph), Vec::<(String, String)>::new());
}

#[test]
fn no_two_files_of_the_core_use_each_other() {
    assert_eq!(cycle(&graph()), None);
}

#[test]
fn the_checks_find_a_cycle_and_an_upward_use() {
    let code = "use crate::sim::task::Task;\n// use crate::learn::ga;\n#[cfg(test)]\nuse crate::experiments::plan;";
    assert_eq!(
        uses("ehw::pla", code),
        BTreeSet::from(["sim::task".to_string()])
    );
    let nested = "use super::pose::Frame;\nuse crate::sim::geom::{Vec2, wrap_angle};";
    let modules = BTreeSet::from(["sim::geom".to_string(), "sim::robot::pose".to_string()]);
    let used: BTreeSet<String> = uses("sim::robot::motion", nested)
        .iter()
        .map(|u| module_in(u, &modules))
        .collect();
    assert_eq!(
        used,
        BTreeSet::from(["sim::geom".to_string(), "sim::robot::pose".to_string()])
    );
    let graph: BTreeMap<String, BTreeSet<String>> = [
        ("ehw::pla", "sim::task"),
        ("sim::task", "sim::world"),
        ("sim::world", "sim::task"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), BTreeSet::from([b.to_string()])))
    .collect();
    assert_eq!(
        upward(&graph),
        vec![("ehw::pla".to_string(), "sim::task".to_string())]
    );
    assert_eq!(
        cycle(&graph),
        Some(vec!["sim::task".to_string(), "sim::world".to_string()])
    );
}
