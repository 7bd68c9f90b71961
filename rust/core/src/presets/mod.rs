//! Built-in models, selectable by id. Each is a file in the model format (`model`), compiled in
//! so that the page needs no network to show one.

/// Every preset id, in the order the page lists them.
pub const PRESET_IDS: [&str; 4] = ["fusiform", "biceps", "bipennate", "arm"];

/// The preset's JSON text.
pub fn preset_json(id: &str) -> Option<&'static str> {
    match id {
        "fusiform" => Some(include_str!("fusiform.json")),
        "biceps" => Some(include_str!("biceps.json")),
        "bipennate" => Some(include_str!("bipennate.json")),
        "arm" => Some(include_str!("arm.json")),
        _ => None,
    }
}
