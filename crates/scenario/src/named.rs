//! The built-in scenarios, by name: the paper's Section V experiments as documents
//! (`crates/scenario/scenarios/NAME.toml`), so that `--scenario body-line` reads the same way
//! as `--scenario FILE` in every command that takes a scenario. `arms-lateral` is planned in
//! two phases, one per arm (Sec. V-B), which a document does not describe: only `simulate`
//! (and `experiments`) run it, by name.

/// `(name, document text)` of every built-in scenario, in the paper's order.
pub const NAMED: &[(&str, &str)] = &[
    ("body-line", include_str!("../scenarios/body-line.toml")),
    ("body-bezier", include_str!("../scenarios/body-bezier.toml")),
    (
        "arms-forward",
        include_str!("../scenarios/arms-forward.toml"),
    ),
    ("body-arms", include_str!("../scenarios/body-arms.toml")),
    ("arms-waving", include_str!("../scenarios/arms-waving.toml")),
    ("carry", include_str!("../scenarios/carry.toml")),
];

/// The scenario that is planned in phases and so is no document.
pub const PHASED: &str = "arms-lateral";

/// The built-in scenario `name`'s document text.
pub fn named(name: &str) -> Option<&'static str> {
    NAMED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Whether `--scenario text` names a file rather than a built-in scenario: a path ending in
/// `.toml`, or one that exists, unless it is a folder named as a built-in scenario is. A
/// folder or a FIFO given is read as a file, so its error is the reader's (`a folder, not a
/// file`), not "no built-in scenario of that name".
pub fn is_file(text: &str) -> bool {
    let p = std::path::Path::new(text);
    text.ends_with(".toml") || (p.exists() && !(p.is_dir() && named(text).is_some()))
}

/// The names `--scenario` takes, for messages.
pub fn names() -> String {
    let mut n: Vec<&str> = NAMED.iter().map(|(n, _)| *n).collect();
    n.push(PHASED);
    n.join(", ")
}
