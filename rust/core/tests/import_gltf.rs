//! glTF 2.0 import over the fixtures that tests/fixtures/gltf/generate.py writes: each mesh is
//! the cube [-1, 1]^3 (volume 8) wound outward.

use glam::Vec3;
use myomorph_core::Mesh;
use myomorph_core::{
    import_meshes, GltfError, GltfInvalid, ImportErrorKind, ImportedObject, MAX_TRIANGLES,
};

mod common;

fn fixture(name: &str) -> Vec<u8> {
    common::fixture(&format!("gltf/{name}"))
}

fn load(name: &str) -> Vec<ImportedObject> {
    common::import_fixture(&format!("gltf/{name}"))
}

use common::import_error as error;

fn assert_near(what: &str, actual: f64, expected: f64) {
    assert!(
        (actual - expected).abs() < 1e-5,
        "{what}: {actual}, expected {expected}"
    );
}

#[test]
fn embedded_gltf_is_placed_by_its_node_and_its_morph_target_keeps_volume() {
    let objects = load("morph-cube.gltf");
    assert_eq!(objects.len(), 1);
    let belly = &objects[0];
    assert_eq!(belly.name, "belly", "the node's name wins over the mesh's");
    assert!(belly.closed);
    assert_eq!(
        belly.mesh.bounds(),
        (Vec3::new(9.0, -1.0, -2.0), Vec3::new(11.0, 1.0, 2.0))
    );
    assert_near("rest volume", belly.mesh.volume(), 16.0);

    let contracted = belly
        .contracted
        .as_ref()
        .expect("the morph target comes back");
    assert_eq!(contracted.len(), belly.mesh.positions.len());
    let moved = Mesh {
        positions: contracted.clone(),
        triangles: belly.mesh.triangles.clone(),
    };
    let w = 2f32.sqrt();
    let (lo, hi) = moved.bounds();
    assert!(
        lo.abs_diff_eq(Vec3::new(10.0 - w, -w, -1.0), 1e-5),
        "contracted min {lo}"
    );
    assert!(
        hi.abs_diff_eq(Vec3::new(10.0 + w, w, 1.0), 1e-5),
        "contracted max {hi}"
    );
    assert_near("contracted volume", moved.volume(), 16.0);
}

#[test]
fn glb_nodes_instance_meshes_with_any_index_width_and_mirrors_stay_outward() {
    let objects = load("three-cubes.glb");
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        ["left", "mirrored", "soup"],
        "unnamed nodes take their mesh's name"
    );
    let centres = [
        Vec3::new(-3.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(0.0, 5.0, 0.0),
    ];
    for (object, centre) in objects.iter().zip(centres) {
        let (lo, hi) = object.mesh.bounds();
        assert_eq!(
            (lo, hi),
            (centre - 1.0, centre + 1.0),
            "{}: bounds",
            object.name
        );
        assert_near(
            &format!("{} volume", object.name),
            object.mesh.volume(),
            8.0,
        );
        assert!(
            object.contracted.is_none(),
            "{}: no morph target",
            object.name
        );
    }
    assert!(
        objects[0].closed && objects[1].closed,
        "indexed cubes share vertices"
    );
    // An unindexed cube stores each corner once per triangle: welded at import, it is closed.
    assert!(objects[2].closed, "the unindexed cube, welded");
    assert_eq!(objects[2].mesh.positions.len(), 8);
}

#[test]
fn morph_target_without_buffer_view_is_zeros_plus_its_sparse_values() {
    let objects = load("sparse-morph.gltf");
    let object = &objects[0];
    assert_eq!(
        object.name, "sparse-morph mesh 0",
        "nothing named: the file and the mesh number"
    );
    let contracted = object.contracted.as_ref().expect("a sparse morph target");
    for (i, (&rest, &moved)) in object.mesh.positions.iter().zip(contracted).enumerate() {
        let expected = if i == 7 { rest + Vec3::Z } else { rest };
        assert_eq!(moved, expected, "vertex {i}");
    }
}

#[test]
fn external_buffers_are_refused_with_advice() {
    let (message, kind) = error(
        "invalid-external-buffer.gltf",
        &fixture("invalid-external-buffer.gltf"),
    );
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at: "buffers[0]".into(),
            error: GltfError::ExternalBuffer {
                uri: "belly.bin".into()
            }
        }
    );
    assert_eq!(
        message,
        "invalid-external-buffer.gltf, buffers[0]: external buffers are not supported ('belly.bin'); embed the buffer or use .glb"
    );
}

#[test]
fn broken_gltf_files_name_what_is_wrong_and_where() {
    let (message, kind) = error(
        "invalid-index-out-of-range.gltf",
        &fixture("invalid-index-out-of-range.gltf"),
    );
    let at = "meshes[0].primitives[0].indices (accessor 1)".to_string();
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at,
            error: GltfError::IndexOutOfRange {
                index: 9,
                vertices: 8
            }
        }
    );
    assert!(
        message.ends_with("index 9 but the primitive has only 8 vertices"),
        "{message}"
    );

    let (message, kind) = error(
        "invalid-accessor-past-view.gltf",
        &fixture("invalid-accessor-past-view.gltf"),
    );
    let at = "meshes[0].primitives[0].attributes.POSITION (accessor 0)".to_string();
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at,
            error: GltfError::OutOfBounds {
                end: 108,
                length: 96
            }
        }
    );
    assert!(
        message.contains("past the end of the 96 bytes"),
        "{message}"
    );

    let (message, kind) = error("invalid-json.gltf", &fixture("invalid-json.gltf"));
    assert!(
        matches!(
            kind,
            ImportErrorKind::Gltf {
                error: GltfError::Json(_),
                ..
            }
        ),
        "{kind:?}"
    );
    assert!(
        message.starts_with("invalid-json.gltf: the JSON is malformed: EOF while parsing"),
        "{message}"
    );

    let (message, kind) = error("invalid-truncated.glb", &fixture("invalid-truncated.glb"));
    assert!(
        matches!(
            kind,
            ImportErrorKind::Gltf {
                error: GltfError::GlbTruncated { length: 100, .. },
                ..
            }
        ),
        "{kind:?}"
    );
    assert!(
        message.starts_with("invalid-truncated.glb: the GLB file is cut short"),
        "{message}"
    );
}

#[test]
fn schema_errors_carry_their_json_path() {
    let mut json: serde_json::Value = serde_json::from_slice(&fixture("morph-cube.gltf")).unwrap();
    json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 42.into();
    let (message, kind) = error("edited.gltf", json.to_string().as_bytes());
    let at = "meshes[0].primitives[0].attributes[\"POSITION\"]".to_string();
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at,
            error: GltfError::Invalid(GltfInvalid::IndexOutOfBounds)
        }
    );
    assert!(
        message.ends_with("refers to an element that does not exist"),
        "{message}"
    );
}

#[test]
fn cyclic_node_hierarchies_are_errors_not_stack_overflows() {
    let mut json: serde_json::Value = serde_json::from_slice(&fixture("morph-cube.gltf")).unwrap();
    json["nodes"][0]["children"] = serde_json::json!([0]);
    let (_, kind) = error("cycle.gltf", json.to_string().as_bytes());
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at: "nodes[0]".into(),
            error: GltfError::NodeReachedTwice { node: 0 }
        }
    );
}

#[test]
fn triangle_limit_is_checked_from_accessor_counts_before_reading() {
    // One primitive claiming 6,000,003 indices over a buffer of 12 bytes: refused by count.
    let mut json: serde_json::Value = serde_json::from_slice(&fixture("morph-cube.gltf")).unwrap();
    json["accessors"][1]["count"] = (3 * MAX_TRIANGLES + 3).into();
    let (message, kind) = error("claims.gltf", json.to_string().as_bytes());
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at: "meshes[0].primitives[0]".into(),
            error: GltfError::TooManyTriangles
        }
    );
    assert!(message.contains("more than 2000000 triangles"), "{message}");
}

#[test]
fn point_and_line_primitives_are_passed_over() {
    let mut json: serde_json::Value = serde_json::from_slice(&fixture("morph-cube.gltf")).unwrap();
    json["meshes"][0]["primitives"][0]["mode"] = 1.into();
    let (message, kind) = error("lines.gltf", json.to_string().as_bytes());
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at: "meshes[0].primitives[0].mode".into(),
            error: GltfError::NotTriangles { mode: 1 }
        }
    );
    assert!(
        message.starts_with(
            "lines.gltf, meshes[0].primitives[0].mode: draws lines (mode 1), and no primitive"
        ),
        "{message}"
    );
    // Beside a primitive of triangles, one of points is passed over without a word.
    let mut points = json["meshes"][0]["primitives"][0].clone();
    points["mode"] = 0.into();
    json["meshes"][0]["primitives"][0]["mode"] = 4.into();
    json["meshes"][0]["primitives"]
        .as_array_mut()
        .unwrap()
        .push(points);
    let objects = import_meshes("mixed.gltf", json.to_string().as_bytes())
        .unwrap_or_else(|e| panic!("{e}"))
        .objects;
    assert_eq!(objects.len(), 1);
}

#[test]
fn a_triangle_list_without_indices_names_its_vertices() {
    let mut json: serde_json::Value = serde_json::from_slice(&square(4, [0, 1, 2, 3])).unwrap();
    json["accessors"][0]["count"] = 4.into();
    let (message, kind) = error("square.gltf", json.to_string().as_bytes());
    assert_eq!(
        kind,
        ImportErrorKind::Gltf {
            at: "meshes[0].primitives[0].attributes.POSITION (accessor 0)".into(),
            error: GltfError::IndexCountNotTriangles {
                count: 4,
                indexed: false
            }
        }
    );
    assert!(
        message.ends_with(
            "4 vertices without indices do not make whole triangles (need a multiple of 3)"
        ),
        "{message}"
    );
}

/// A square as a `.gltf` primitive in `mode` over the corners (0,0), (1,0), (0,1), (1,1) in the
/// order `order`, seen from +z.
fn square(mode: u32, order: [usize; 4]) -> Vec<u8> {
    use base64::Engine;
    let corners = [
        [0.0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let bytes: Vec<u8> = order
        .iter()
        .flat_map(|&i| corners[i])
        .flat_map(f32::to_le_bytes)
        .collect();
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bytes)
    );
    serde_json::json!({
        "asset": {"version": "2.0"},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": mode}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                       "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 48}],
        "buffers": [{"byteLength": 48, "uri": uri}],
    })
    .to_string()
    .into_bytes()
}

#[test]
fn strips_and_fans_become_triangles_wound_like_their_first() {
    // Strip (0,0) (1,0) (0,1) (1,1) and fan (0,0) (1,0) (1,1) (0,1): both cover the square.
    for (what, mode, order) in [("strip", 5, [0, 1, 2, 3]), ("fan", 6, [0, 1, 3, 2])] {
        let objects = import_meshes("square.gltf", &square(mode, order))
            .unwrap_or_else(|e| panic!("{what}: {e}"))
            .objects;
        let mesh = &objects[0].mesh;
        assert_eq!(mesh.triangles.len(), 2, "{what}");
        for t in 0..2 {
            let [p, q, r] = mesh.triangle(t);
            let n = (q - p).cross(r - p);
            assert_eq!(
                n,
                Vec3::Z,
                "{what}: triangle {t} {:?} has normal {n}",
                mesh.triangles[t]
            );
        }
    }
}
