//! The core's modules import one way, in pipeline order: no top-level module of `src/` imports
//! one that imports it back, directly or through others. A circle is a sign that a type lives in
//! the wrong place (move it down into a leaf both sides can use); this test keeps it from
//! coming back. A folder (`model/`, `muscle/`, `render/`, ...) is one module: a parent and its
//! children referring to each other is ordinary Rust.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a file belongs to: `render/phong.rs` and `render/mod.rs` are `render`.
fn module_of(file: &Path) -> String {
    let relative = file.strip_prefix(src()).unwrap();
    let first = relative.components().next().unwrap();
    let name = first.as_os_str().to_string_lossy();
    name.trim_end_matches(".rs").to_string()
}

/// The text without `//` comments, so that a doc comment naming `crate::x` is no import.
fn code(text: &str) -> String {
    text.lines()
        .map(|line| match line.find("//") {
            Some(i) if !line[..i].contains('"') => &line[..i],
            _ => line,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every top-level module `text` reaches through `crate::`: paths (`crate::mesh::Mesh`) and the
/// first names of grouped imports (`use crate::{mesh::Mesh, model}`).
fn imports(text: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let mut rest = text;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // Names at the group's top level only: `{a::{b, c}, d}` reaches a and d.
            let (mut depth, mut name, mut expecting_name) = (0, String::new(), true);
            for ch in group.chars() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => expecting_name = true,
                    c if depth == 0 && expecting_name && (c.is_alphanumeric() || c == '_') => {
                        name.push(c)
                    }
                    _ if !name.is_empty() => {
                        found.insert(std::mem::take(&mut name));
                        expecting_name = false;
                    }
                    _ => {}
                }
            }
            if !name.is_empty() {
                found.insert(name);
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            found.insert(name);
        }
    }
    found
}

/// Module → the modules it imports, over every file of `src/`, tests included.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let modules: BTreeSet<String> = files.iter().map(|f| module_of(f)).collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in &files {
        let module = module_of(file);
        if module == "lib" {
            continue;
        }
        let text = code(&std::fs::read_to_string(file).unwrap());
        let edges = graph.entry(module.clone()).or_default();
        for target in imports(&text) {
            if target != module && modules.contains(&target) {
                edges.insert(target);
            }
        }
    }
    graph
}

/// A circle through `start`, as the modules along it, if there is one.
fn circle(graph: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    let mut stack = vec![(start.to_string(), vec![start.to_string()])];
    let mut seen = BTreeSet::new();
    while let Some((node, path)) = stack.pop() {
        for next in graph.get(&node).into_iter().flatten() {
            if next == start {
                let mut circle = path.clone();
                circle.push(start.to_string());
                return Some(circle);
            }
            if seen.insert(next.clone()) {
                let mut longer = path.clone();
                longer.push(next.clone());
                stack.push((next.clone(), longer));
            }
        }
    }
    None
}

#[test]
fn no_module_of_the_core_imports_one_that_imports_it_back() {
    let graph = graph();
    assert!(
        graph.len() > 15,
        "only {} modules found: is src/ where the test looks?",
        graph.len()
    );
    let circles: Vec<String> = graph
        .keys()
        .filter_map(|m| circle(&graph, m))
        .map(|c| c.join(" → "))
        .collect();
    assert!(
        circles.is_empty(),
        "import circles:\n  {}",
        circles.join("\n  ")
    );
}

#[test]
fn the_import_scanner_finds_paths_and_groups_and_skips_comments() {
    let text = code(
        "use crate::mesh::Mesh;\nuse crate::{model::{A, B}, posed};\n// crate::scene in a comment\n\
         let x = crate::limits::MAX_DEPTH;",
    );
    let found: Vec<String> = imports(&text).into_iter().collect();
    assert_eq!(found, ["limits", "mesh", "model", "posed"]);
}

#[test]
fn a_circle_is_found_through_other_modules() {
    let edges = |pairs: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in pairs {
            g.entry(a.to_string()).or_default().insert(b.to_string());
        }
        g
    };
    let g = edges(&[("model", "muscle"), ("muscle", "scene"), ("scene", "model")]);
    assert_eq!(
        circle(&g, "model").unwrap(),
        ["model", "muscle", "scene", "model"]
    );
    let line = edges(&[("scene", "muscle"), ("muscle", "model")]);
    assert_eq!(circle(&line, "scene"), None);
}
