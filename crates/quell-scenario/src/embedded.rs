//! The scenarios shipped inside the binary (`crates/quell-scenario/scenarios/*.toml`), as TOML
//! source text exactly as stored, comments included.

/// Names of the embedded scenarios, in listing order.
const NAMES: [&str; 5] = [
    "single-board",
    "double-board",
    "square-cantilever",
    "strip",
    "wing",
];

/// Source text of each name in [`NAMES`], same order.
const SOURCES: [&str; 5] = [
    include_str!("../scenarios/single-board.toml"),
    include_str!("../scenarios/double-board.toml"),
    include_str!("../scenarios/square-cantilever.toml"),
    include_str!("../scenarios/strip.toml"),
    include_str!("../scenarios/wing.toml"),
];

/// Names of the embedded scenarios, in listing order.
pub fn names() -> &'static [&'static str] {
    &NAMES
}

/// The TOML source of the embedded scenario `name`.
pub fn get(name: &str) -> Option<&'static str> {
    NAMES.iter().position(|&n| n == name).map(|i| SOURCES[i])
}
