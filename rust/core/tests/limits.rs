//! `web/limits.json` is the core's limits, written by this test: the page imports it instead of
//! writing a range or default of its own. The committed file is reviewed like a reference image;
//! `MYOMORPH_UPDATE_LIMITS=1 cargo test -p myomorph-core --test limits` rewrites it.

use std::path::PathBuf;

use myomorph_core::{Limits, ViewParams, MAX_DIMENSION, MAX_LIGHTS};

fn limits_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../web/limits.json")
}

#[test]
fn the_pages_limits_file_is_the_cores_limits() {
    let current = Limits::current().to_json();
    let path = limits_file();
    if std::env::var_os("MYOMORPH_UPDATE_LIMITS").is_some() {
        std::fs::write(&path, &current).unwrap();
    }
    let committed =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        committed == current,
        "{} is stale; rewrite it with MYOMORPH_UPDATE_LIMITS=1 cargo test -p myomorph-core \
         --test limits and review the change.\ncommitted:\n{committed}\ncurrent:\n{current}",
        path.display()
    );
}

/// The page's default view as the limits give it, as JSON parameters.
fn defaults() -> serde_json::Value {
    let limits = Limits::current();
    let light = &limits.lights.default[0];
    serde_json::json!({
        "type": "isotonic", "degree": limits.degree.default, "k": limits.k.default,
        "frames": limits.frames.default as u32, "frame": limits.frames.default as u32 - 1,
        "mode": "exact", "shading": "flat", "depth": limits.depth.default as u32,
        "aa": true, "striation": false, "wire": false,
        "cam": [0.0, 0.0, 0.3, 0.0, 0.0, 0.0], "pos": [0.0, 0.0, 0.0], "rot": [0.0, 0.0, 0.0],
        "ambient": limits.ambient.default,
        "lights": [{ "position": [light.x, light.y, light.z], "intensity": light.intensity,
                     "colour": light.rgb() }],
    })
}

fn check(params: &serde_json::Value) -> Result<ViewParams, String> {
    ViewParams::from_json(&params.to_string()).map_err(|e| e.to_string())
}

#[test]
fn the_defaults_are_accepted_and_every_bound_is_where_the_limits_say() {
    let limits = Limits::current();
    check(&defaults()).expect("the page's defaults");
    let edit = |key: &str, value: serde_json::Value| {
        let mut p = defaults();
        p[key] = value;
        p
    };
    for (key, range) in [
        ("degree", (limits.degree.min, limits.degree.max)),
        ("k", (limits.k.min, limits.k.max)),
        ("ambient", (limits.ambient.min, limits.ambient.max)),
    ] {
        check(&edit(key, range.0.into())).unwrap_or_else(|e| panic!("{key} at its minimum: {e}"));
        check(&edit(key, range.1.into())).unwrap_or_else(|e| panic!("{key} at its maximum: {e}"));
        let over = check(&edit(key, (range.1 + 0.01).into())).unwrap_err();
        assert!(over.starts_with(&format!("{key}: must be in")), "{over}");
    }
    let mut far = defaults();
    far["cam"][2] = (limits.distance.max * 1.01).into();
    assert!(check(&far).unwrap_err().starts_with("cam: must be in"));
    far["cam"][2] = limits.distance.min.into();
    check(&far).expect("the closest camera");
    let depth = limits.depth.max as u32;
    check(&edit("depth", depth.into())).expect("the deepest subdivision");
    assert!(check(&edit("depth", (depth + 1).into())).is_err());
    let lights = defaults()["lights"][0].clone();
    let many = serde_json::Value::Array(vec![lights; MAX_LIGHTS + 1]);
    assert_eq!(
        check(&edit("lights", many)).unwrap_err(),
        format!(
            "lights: at most {MAX_LIGHTS} lights, got {}",
            MAX_LIGHTS + 1
        )
    );
    assert_eq!(limits.frame_size.max, MAX_DIMENSION as f64);
}
