//! What a muscle or bone is called and what it does, in each language the model speaks: the
//! names and one-line descriptions a viewer shows when a student picks a part.
//!
//! In a model file, `"notes": {"en": {"name": …, "origin": …, "insertion": …, "action": …},
//! "ru": {…}}` on a muscle or bone (bones say `about` instead of origin, insertion and action).
//! Every field is optional; a viewer falls back to English, then to the part's own name.

use std::collections::BTreeMap;

use serde::Serialize;

use super::reader::Node;
use super::ModelError;

/// Longest text a note may hold, in characters: a line on a card, not an article.
const MAX_NOTE_CHARS: usize = 300;
/// Most languages one part may carry notes in.
const MAX_LANGUAGES: usize = 32;

/// A part's notes by language code (`en`, `ru`, `pt-BR`).
pub type Notes = BTreeMap<String, PartNotes>;

/// A part's display name and a short description in one language.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct PartNotes {
    /// The name a student reads (`Biceps brachii, long head`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Where a muscle starts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub origin: Option<String>,
    /// Where a muscle ends.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub insertion: Option<String>,
    /// What a muscle does.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub action: Option<String>,
    /// One line about a bone (or anything else about a muscle).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub about: Option<String>,
}

/// Whether `code` looks like a BCP 47 language tag of the plain kind: a two- or three-letter
/// lower-case language, then subtags of letters and digits (`en`, `ru`, `pt-BR`, `zh-Hant`).
fn is_language_code(code: &str) -> bool {
    let mut parts = code.split('-');
    let language = parts.next().unwrap_or("");
    (2..=3).contains(&language.len())
        && language.bytes().all(|b| b.is_ascii_lowercase())
        && parts.all(|p| (2..=8).contains(&p.len()) && p.bytes().all(|b| b.is_ascii_alphanumeric()))
}

fn text(node: &Node) -> Result<String, ModelError> {
    let s = node.string()?.trim();
    if s.is_empty() {
        return Err(node.error("must not be empty"));
    }
    let chars = s.chars().count();
    if chars > MAX_NOTE_CHARS {
        return Err(node.error(format!("at most {MAX_NOTE_CHARS} characters, got {chars}")));
    }
    Ok(s.to_string())
}

/// Reads a `notes` object.
pub(super) fn notes(node: &Node) -> Result<Notes, ModelError> {
    let entries = node.object()?.entries();
    if entries.len() > MAX_LANGUAGES {
        return Err(node.error(format!(
            "at most {MAX_LANGUAGES} languages, got {}",
            entries.len()
        )));
    }
    let mut notes = Notes::new();
    for (code, entry) in entries {
        if !is_language_code(code) {
            return Err(entry.error(format!(
                "{code:?} is not a language code such as \"en\", \"ru\" or \"pt-BR\""
            )));
        }
        let mut o = entry.object()?;
        let mut field = |key: &'static str| o.optional(key).map(|n| text(&n)).transpose();
        let part = PartNotes {
            name: field("name")?,
            origin: field("origin")?,
            insertion: field("insertion")?,
            action: field("action")?,
            about: field("about")?,
        };
        o.finish()?;
        notes.insert(code.to_string(), part);
    }
    Ok(notes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(json: &str) -> Result<Notes, String> {
        let value: serde_json::Value = serde_json::from_str(json).unwrap();
        notes(&Node::root(&value)).map_err(|e| e.to_string())
    }

    #[test]
    fn notes_read_by_language_with_every_field_optional() {
        let notes = read(
            r#"{"en": {"name": "Brachialis", "action": "flexes the elbow"}, "ru": {"name": "Плечевая мышца"}, "pt-BR": {}}"#,
        )
        .unwrap();
        assert_eq!(notes.len(), 3);
        assert_eq!(notes["en"].name.as_deref(), Some("Brachialis"));
        assert_eq!(notes["en"].action.as_deref(), Some("flexes the elbow"));
        assert_eq!(notes["ru"].name.as_deref(), Some("Плечевая мышца"));
        assert_eq!(notes["pt-BR"], PartNotes::default());
    }

    #[test]
    fn bad_language_codes_fields_and_texts_are_named() {
        assert!(read(r#"{"English": {}}"#)
            .unwrap_err()
            .contains("\"English\" is not a language code"));
        assert!(read(r#"{"en": {"nmae": "x"}}"#)
            .unwrap_err()
            .starts_with("en.nmae: unknown field"));
        assert_eq!(
            read(r#"{"en": {"name": "  "}}"#).unwrap_err(),
            "en.name: must not be empty"
        );
        let long = format!(r#"{{"en": {{"about": "{}"}}}}"#, "x".repeat(301));
        assert_eq!(
            read(&long).unwrap_err(),
            "en.about: at most 300 characters, got 301"
        );
    }
}
