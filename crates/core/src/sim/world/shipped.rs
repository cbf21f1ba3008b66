//! The worlds gatebot ships, in groups: the paper's, the test worlds and the hand-made
//! held-out worlds, each a built-in world by its name.

/// The built-in worlds: name and TOML text.
pub const BUILTIN: [(&str, &str); 3] = [
    ("convex", include_str!("../../../../../worlds/convex.toml")),
    (
        "concave",
        include_str!("../../../../../worlds/concave.toml"),
    ),
    (
        "complex",
        include_str!("../../../../../worlds/complex.toml"),
    ),
];

/// The test worlds (`worlds/test/`): never used in training, only to see how evolved
/// controllers generalise. Name and TOML text; each is also a built-in world by its name.
pub const TEST: [(&str, &str); 5] = [
    (
        "open4",
        include_str!("../../../../../worlds/test/open4.toml"),
    ),
    (
        "corridor",
        include_str!("../../../../../worlds/test/corridor.toml"),
    ),
    (
        "centre6",
        include_str!("../../../../../worlds/test/centre6.toml"),
    ),
    ("tall", include_str!("../../../../../worlds/test/tall.toml")),
    (
        "cross5",
        include_str!("../../../../../worlds/test/cross5.toml"),
    ),
];

/// The hand-made held-out worlds (`worlds/holdout/`), made by hands that never saw the world
/// generator: 3 × 3 m to 8 × 6 m, never trained in by any experiment. Name and TOML text;
/// each is also a built-in world by its name.
pub const HOLDOUT: [(&str, &str); 8] = [
    (
        "small3",
        include_str!("../../../../../worlds/holdout/small3.toml"),
    ),
    (
        "open4x5",
        include_str!("../../../../../worlds/holdout/open4x5.toml"),
    ),
    (
        "wall5",
        include_str!("../../../../../worlds/holdout/wall5.toml"),
    ),
    (
        "tees6x4",
        include_str!("../../../../../worlds/holdout/tees6x4.toml"),
    ),
    (
        "clutter6x5",
        include_str!("../../../../../worlds/holdout/clutter6x5.toml"),
    ),
    (
        "zigzag3.5x6",
        include_str!("../../../../../worlds/holdout/zigzag3.5x6.toml"),
    ),
    (
        "pockets7x5",
        include_str!("../../../../../worlds/holdout/pockets7x5.toml"),
    ),
    (
        "wide8x6",
        include_str!("../../../../../worlds/holdout/wide8x6.toml"),
    ),
];

/// A group of the worlds gatebot ships, each a built-in world by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group {
    /// Its key in JSON: `paper`, `test` or `holdout`.
    pub key: &'static str,
    /// Its title in what gatebot prints: `the paper's worlds`.
    pub title: &'static str,
    /// Its worlds: name and TOML text.
    pub worlds: &'static [(&'static str, &'static str)],
}

/// The worlds gatebot ships, in groups, as `gatebot worlds` lists them: the paper's, the
/// test worlds, the hand-made held-out worlds.
pub const GROUPS: [Group; 3] = [
    Group {
        key: "paper",
        title: "the paper's worlds",
        worlds: &BUILTIN,
    },
    Group {
        key: "test",
        title: "test worlds",
        worlds: &TEST,
    },
    Group {
        key: "holdout",
        title: "held-out worlds",
        worlds: &HOLDOUT,
    },
];

/// The group of [`GROUPS`] that holds the built-in world `name`.
pub fn group(name: &str) -> Option<&'static Group> {
    GROUPS
        .iter()
        .find(|g| g.worlds.iter().any(|(n, _)| *n == name))
}

/// The TOML text of a built-in world, test world or hand-made held-out world.
pub fn builtin(name: &str) -> Option<&'static str> {
    GROUPS
        .iter()
        .flat_map(|g| g.worlds)
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// Every built-in world's name, group by group: `the paper's worlds: convex, …; test worlds: …`.
pub fn builtin_names() -> String {
    let groups: Vec<String> = GROUPS
        .iter()
        .map(|g| {
            let names: Vec<&str> = g.worlds.iter().map(|(n, _)| *n).collect();
            format!("{}: {}", g.title, names.join(", "))
        })
        .collect();
    groups.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_world_has_a_group() {
        let key = |name| group(name).map(|g| g.key);
        assert_eq!(key("convex"), Some("paper"));
        assert_eq!(key("cross5"), Some("test"));
        assert_eq!(key("wide8x6"), Some("holdout"));
        assert_eq!(key("nope"), None);
        let listed: usize = GROUPS.iter().map(|g| g.worlds.len()).sum();
        assert_eq!(listed, BUILTIN.len() + TEST.len() + HOLDOUT.len());
    }
}
