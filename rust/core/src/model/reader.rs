//! A path-tracking view of a parsed JSON document, so that every validation error names the
//! field it is about (`muscles[2].belly.width`) and shows the offending value.
//!
//! Checking by hand over `serde_json::Value` rather than deriving `Deserialize` keeps the error
//! messages ours (a range, the value found) and lets one reader report unknown fields, missing
//! fields and out-of-range numbers the same way.

use serde_json::{Map, Value};

use super::ModelError;

/// One JSON value and where it sits in the document.
pub(crate) struct Node<'a> {
    pub value: &'a Value,
    path: String,
}

impl<'a> Node<'a> {
    pub fn root(value: &'a Value) -> Node<'a> {
        Node {
            value,
            path: String::new(),
        }
    }

    pub fn path(&self) -> &str {
        if self.path.is_empty() {
            "(document)"
        } else {
            &self.path
        }
    }

    pub fn error(&self, message: impl Into<String>) -> ModelError {
        ModelError::Invalid {
            path: self.path().to_string(),
            message: message.into(),
        }
    }

    fn got(&self, expected: &str) -> ModelError {
        self.error(format!("expected {expected}, got {}", describe(self.value)))
    }

    pub fn object(&self) -> Result<Object<'a>, ModelError> {
        match self.value {
            Value::Object(map) => Ok(Object {
                map,
                path: self.path.clone(),
                seen: Vec::new(),
            }),
            _ => Err(self.got("an object")),
        }
    }

    pub fn array(&self) -> Result<Vec<Node<'a>>, ModelError> {
        match self.value {
            Value::Array(items) => Ok(items
                .iter()
                .enumerate()
                .map(|(i, value)| Node {
                    value,
                    path: format!("{}[{i}]", self.path),
                })
                .collect()),
            _ => Err(self.got("an array")),
        }
    }

    pub fn string(&self) -> Result<&'a str, ModelError> {
        self.value.as_str().ok_or_else(|| self.got("a string"))
    }

    /// A number; always finite, because serde_json rejects `NaN`, `Infinity` and numbers too
    /// large for f64 as syntax errors, with their line and column.
    pub fn number(&self) -> Result<f64, ModelError> {
        self.value.as_f64().ok_or_else(|| self.got("a number"))
    }

    /// A number that must satisfy `ok`, described by `rule` ("must be > 0") when it does not.
    pub fn number_where(&self, rule: &str, ok: impl Fn(f64) -> bool) -> Result<f64, ModelError> {
        let x = self.number()?;
        if ok(x) {
            Ok(x)
        } else {
            Err(self.error(format!("{rule}, got {}", self.value)))
        }
    }

    pub fn positive(&self) -> Result<f64, ModelError> {
        self.number_where("must be > 0", |x| x > 0.0)
    }

    pub fn non_negative(&self) -> Result<f64, ModelError> {
        self.number_where("must be >= 0", |x| x >= 0.0)
    }

    pub fn fraction(&self) -> Result<f64, ModelError> {
        self.number_where("must be in [0, 1]", |x| (0.0..=1.0).contains(&x))
    }

    /// A whole number in `range`.
    pub fn integer(&self, range: std::ops::RangeInclusive<u64>) -> Result<u64, ModelError> {
        match self.value.as_u64() {
            Some(n) if range.contains(&n) => Ok(n),
            _ => Err(self.error(format!(
                "must be a whole number from {} to {}, got {}",
                range.start(),
                range.end(),
                self.value
            ))),
        }
    }

    /// An array of exactly `N` finite numbers.
    pub fn numbers<const N: usize>(&self) -> Result<[f64; N], ModelError> {
        let items = self.array()?;
        if items.len() != N {
            return Err(self.error(format!("expected {N} numbers, got {}", items.len())));
        }
        let mut out = [0.0; N];
        for (slot, item) in out.iter_mut().zip(&items) {
            *slot = item.number()?;
        }
        Ok(out)
    }
}

/// A JSON object whose fields are read one by one; `finish` reports any field nobody read.
pub(crate) struct Object<'a> {
    map: &'a Map<String, Value>,
    path: String,
    seen: Vec<&'static str>,
}

impl<'a> Object<'a> {
    fn child(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    pub fn optional(&mut self, key: &'static str) -> Option<Node<'a>> {
        self.seen.push(key);
        self.map.get(key).map(|value| Node {
            value,
            path: self.child(key),
        })
    }

    pub fn required(&mut self, key: &'static str) -> Result<Node<'a>, ModelError> {
        self.optional(key).ok_or_else(|| ModelError::Invalid {
            path: self.child(key),
            message: "missing".to_string(),
        })
    }

    /// Every field, for an object whose keys are data (language codes) rather than a schema's.
    pub fn entries(self) -> Vec<(&'a str, Node<'a>)> {
        self.map
            .iter()
            .map(|(key, value)| {
                (
                    key.as_str(),
                    Node {
                        value,
                        path: self.child(key),
                    },
                )
            })
            .collect()
    }

    pub fn finish(self) -> Result<(), ModelError> {
        match self.map.keys().find(|k| !self.seen.contains(&k.as_str())) {
            None => Ok(()),
            Some(key) => Err(ModelError::Invalid {
                path: self.child(key),
                message: format!("unknown field (expected one of: {})", self.seen.join(", ")),
            }),
        }
    }
}

fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => format!("{s:?}"),
        Value::Array(_) => "an array".to_string(),
        Value::Object(_) => "an object".to_string(),
    }
}
