//! The JSON Schema: the committed copy is current, and every model in `models/` satisfies it.

use std::path::{Path, PathBuf};

use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn committed_schema_is_current() {
    let path = root().join("docs/model.schema.json");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    let generated = sulky_model::schema::schema_text();
    if committed != generated {
        if std::env::var_os("SULKY_UPDATE_SCHEMA").is_some() {
            std::fs::write(&path, &generated).unwrap();
        } else {
            panic!(
                "docs/model.schema.json is out of date: run `sulky schema > docs/model.schema.json` (or this test with SULKY_UPDATE_SCHEMA=1)"
            );
        }
    }
}

/// A checker for the subset of JSON Schema the generated schema uses: type, const, enum,
/// properties, required, additionalProperties (false or a schema), items, oneOf, min/maxItems.
fn check(schema: &Value, value: &Value, path: &str, errors: &mut Vec<String>) {
    if let Some(c) = schema.get("const") {
        if c != value {
            errors.push(format!("{path}: expected {c}, found {value}"));
        }
        return;
    }
    if let Some(options) = schema.get("enum").and_then(Value::as_array) {
        if !options.contains(value) {
            errors.push(format!("{path}: {value} is not one of {options:?}"));
        }
        return;
    }
    if let Some(options) = schema.get("oneOf").and_then(Value::as_array) {
        let matching = options
            .iter()
            .filter(|o| {
                let mut e = Vec::new();
                check(o, value, path, &mut e);
                e.is_empty()
            })
            .count();
        if matching != 1 {
            errors.push(format!(
                "{path}: matches {matching} of the alternatives, not exactly one"
            ));
        }
        return;
    }
    let types: Vec<&str> = match schema.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).collect(),
        _ => vec![],
    };
    let kind = match value {
        Value::Object(_) => "object",
        Value::Array(_) => "array",
        Value::String(_) => "string",
        Value::Number(n) if n.is_i64() || n.is_u64() => "integer",
        Value::Number(_) => "number",
        Value::Bool(_) => "boolean",
        Value::Null => "null",
    };
    let ok = types.is_empty()
        || types.contains(&kind)
        || (kind == "integer" && types.contains(&"number"));
    if !ok {
        errors.push(format!("{path}: expected {types:?}, found {kind}"));
        return;
    }
    if let Value::Object(map) = value {
        let props = schema.get("properties").and_then(Value::as_object);
        for r in schema
            .get("required")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            if let Some(r) = r.as_str().filter(|r| !map.contains_key(*r)) {
                errors.push(format!("{path}: missing `{r}`"));
            }
        }
        for (k, v) in map {
            let sub = props
                .and_then(|p| p.get(k))
                .or_else(|| schema.get("additionalProperties").filter(|a| a.is_object()));
            match sub {
                Some(s) => check(s, v, &format!("{path}.{k}"), errors),
                None if schema.get("additionalProperties") == Some(&Value::Bool(false)) => {
                    errors.push(format!("{path}: unexpected key `{k}`"));
                }
                None => {}
            }
        }
    }
    if let (Value::Array(items), Some(s)) = (value, schema.get("items")) {
        for (i, v) in items.iter().enumerate() {
            check(s, v, &format!("{path}[{i}]"), errors);
        }
        let len = items.len() as u64;
        if schema
            .get("minItems")
            .and_then(Value::as_u64)
            .is_some_and(|m| len < m)
            || schema
                .get("maxItems")
                .and_then(Value::as_u64)
                .is_some_and(|m| len > m)
        {
            errors.push(format!("{path}: wrong number of items ({len})"));
        }
    }
}

#[test]
fn every_model_satisfies_the_schema() {
    let schema = sulky_model::schema::schema();
    let mut files = Vec::new();
    crate::common::yaml_files(&root().join("models"), &mut files);
    assert!(files.len() >= 10);
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let value: Value =
            serde_saphyr::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let mut errors = Vec::new();
        check(&schema, &value, "", &mut errors);
        assert!(errors.is_empty(), "{}: {errors:#?}", file.display());
    }
    // And a model with a misspelt key does not.
    let bad: Value = serde_saphyr::from_str(
        "sulky: 1\ncomponents:\n  - {type: spring, between: [x, 0], stiffnes: 3}\n",
    )
    .unwrap();
    let mut errors = Vec::new();
    check(&schema, &bad, "", &mut errors);
    assert!(!errors.is_empty());
}
