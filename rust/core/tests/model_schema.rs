//! Keeps `schema/myomorph-model.schema.json`, the presets, the documented example and the
//! loader in agreement. A small validator for the keywords the schema uses stands in for a JSON
//! Schema crate, whose dependency tree would outweigh this crate; it refuses any keyword it does
//! not know, so the schema cannot grow past what is checked here.

use serde_json::Value;

use myomorph_core::{preset_json, Animation, Model, PosedScene, Settings, PRESET_IDS};

const SCHEMA: &str = include_str!("../../../schema/myomorph-model.schema.json");
const DOCS: &str = include_str!("../../../README.md");

/// Keywords that only annotate.
const ANNOTATIONS: [&str; 5] = ["$schema", "$id", "title", "description", "default"];

fn resolve<'a>(root: &'a Value, reference: &str) -> &'a Value {
    let name = reference
        .strip_prefix("#/$defs/")
        .unwrap_or_else(|| panic!("unsupported $ref {reference}"));
    &root["$defs"][name]
}

/// Every violation of `schema` by `value`, as "path: what".
fn violations(root: &Value, schema: &Value, value: &Value, path: &str) -> Vec<String> {
    let mut out = Vec::new();
    let Value::Object(keywords) = schema else {
        panic!("schema at {path} is not an object")
    };
    for (keyword, rule) in keywords {
        let mut fail = |what: String| out.push(format!("{path}: {what}"));
        match keyword.as_str() {
            k if ANNOTATIONS.contains(&k) => {}
            "$defs" => {}
            "$ref" => out.extend(violations(
                root,
                resolve(root, rule.as_str().unwrap()),
                value,
                path,
            )),
            "type" => {
                let ok = match rule.as_str().unwrap() {
                    "object" => value.is_object(),
                    "array" => value.is_array(),
                    "string" => value.is_string(),
                    "number" => value.is_number(),
                    "integer" => value.is_u64() || value.is_i64(),
                    other => panic!("unsupported type {other}"),
                };
                if !ok {
                    fail(format!("is not of type {rule}"));
                }
            }
            "const" if value != rule => fail(format!("is not {rule}")),
            "enum" if !rule.as_array().unwrap().contains(value) => {
                fail(format!("is not one of {rule}"))
            }
            "minimum" if value.as_f64().is_some_and(|x| x < rule.as_f64().unwrap()) => {
                fail(format!("is below {rule}"))
            }
            "maximum" if value.as_f64().is_some_and(|x| x > rule.as_f64().unwrap()) => {
                fail(format!("is above {rule}"))
            }
            "exclusiveMinimum" if value.as_f64().is_some_and(|x| x <= rule.as_f64().unwrap()) => {
                fail(format!("is not above {rule}"))
            }
            "minLength"
                if value
                    .as_str()
                    .is_some_and(|s| (s.chars().count() as u64) < rule.as_u64().unwrap()) =>
            {
                fail(format!("is shorter than {rule}"))
            }
            "maxLength"
                if value
                    .as_str()
                    .is_some_and(|s| (s.chars().count() as u64) > rule.as_u64().unwrap()) =>
            {
                fail(format!("is longer than {rule}"))
            }
            "maxProperties"
                if value
                    .as_object()
                    .is_some_and(|o| (o.len() as u64) > rule.as_u64().unwrap()) =>
            {
                fail(format!("has more than {rule} fields"))
            }
            "minItems"
                if value
                    .as_array()
                    .is_some_and(|a| (a.len() as u64) < rule.as_u64().unwrap()) =>
            {
                fail(format!("has fewer than {rule} items"))
            }
            "maxItems"
                if value
                    .as_array()
                    .is_some_and(|a| (a.len() as u64) > rule.as_u64().unwrap()) =>
            {
                fail(format!("has more than {rule} items"))
            }
            "const" | "enum" | "minimum" | "maximum" | "exclusiveMinimum" | "minLength"
            | "maxLength" | "maxProperties" | "minItems" | "maxItems" => {}
            "items" => {
                for (i, item) in value.as_array().into_iter().flatten().enumerate() {
                    out.extend(violations(root, rule, item, &format!("{path}[{i}]")));
                }
            }
            "required" => {
                for key in rule.as_array().unwrap() {
                    if value
                        .as_object()
                        .is_some_and(|o| !o.contains_key(key.as_str().unwrap()))
                    {
                        fail(format!("lacks {key}"));
                    }
                }
            }
            "properties" => {
                for (key, sub) in rule.as_object().unwrap() {
                    if let Some(v) = value.get(key) {
                        out.extend(violations(root, sub, v, &format!("{path}.{key}")));
                    }
                }
            }
            "additionalProperties" => {
                let known = schema["properties"].as_object();
                let extra = value
                    .as_object()
                    .into_iter()
                    .flatten()
                    .filter(|(key, _)| known.map_or(true, |k| !k.contains_key(*key)));
                let mut found = Vec::new();
                for (key, v) in extra {
                    match rule {
                        Value::Bool(false) => {
                            found.push(format!("{path}: has unknown field {key:?}"))
                        }
                        Value::Object(_) => {
                            found.extend(violations(root, rule, v, &format!("{path}.{key}")))
                        }
                        _ => panic!("additionalProperties must be false or a schema"),
                    }
                }
                out.extend(found);
            }
            "oneOf" => {
                let passing = rule
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|s| violations(root, s, value, path).is_empty())
                    .count();
                if passing != 1 {
                    fail(format!(
                        "matches {passing} of the oneOf alternatives, not exactly 1"
                    ));
                }
            }
            other => panic!("the schema uses {other:?}, which this check does not know"),
        }
    }
    out
}

fn check(text: &str) -> Vec<String> {
    let root: Value = serde_json::from_str(SCHEMA).expect("the schema is JSON");
    let value: Value = serde_json::from_str(text).expect("the model is JSON");
    violations(&root, &root, &value, "")
}

/// The JSON code blocks of the format's documentation.
fn documented_examples() -> Vec<&'static str> {
    DOCS.split("```json")
        .skip(1)
        .filter_map(|block| block.split("```").next())
        .collect()
}

#[test]
fn every_preset_satisfies_the_schema() {
    for id in PRESET_IDS {
        let found = check(preset_json(id).unwrap());
        assert!(found.is_empty(), "{id}: {found:#?}");
    }
}

#[test]
fn documented_examples_satisfy_the_schema_and_load() {
    let examples = documented_examples();
    assert!(
        examples.len() >= 2,
        "README.md has {} JSON examples",
        examples.len()
    );
    for (i, text) in examples.iter().enumerate() {
        let found = check(text);
        assert!(found.is_empty(), "example {i}: {found:#?}");
        let model = Model::from_json(text).unwrap_or_else(|e| panic!("example {i}: {e}"));
        let animation = Animation::new(
            &model,
            Settings {
                frames: 2,
                depth: 2,
                ..Settings::default()
            },
        )
        .unwrap();
        animation
            .pose(1, &mut PosedScene::default())
            .unwrap_or_else(|e| panic!("example {i}: {e}"));
    }
}

#[test]
fn schema_and_loader_both_refuse_unknown_fields_and_bad_sizes() {
    let fusiform = preset_json("fusiform").unwrap();
    let about = r#""about": "A spindle-shaped belly"#;
    let too_long = format!(r#""about": "{}"#, "x".repeat(301));
    for (from, to) in [
        (r#""width": 0.03"#, r#""wdith": 0.03"#),
        (r#""width": 0.03"#, r#""width": -0.03"#),
        (r#""en": {"#, r#""en": {"title": "x", "#),
        (r#""name": "Fusiform muscle""#, r#""name": """#),
        (about, too_long.as_str()),
    ] {
        assert!(fusiform.contains(from), "the fusiform preset lacks {from}");
        let bad = fusiform.replace(from, to);
        assert!(!check(&bad).is_empty(), "the schema accepts {to}");
        assert!(Model::from_json(&bad).is_err(), "the loader accepts {to}");
    }
}
