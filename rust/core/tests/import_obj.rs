//! Wavefront OBJ import over tinyobjloader's test models (tests/fixtures/obj, MIT) and
//! generated inputs.

use glam::{DVec3, Vec3};
use myomorph_core::Mesh;
use myomorph_core::{
    import_meshes, ImportErrorKind, ImportedObject, ObjError, MAX_FACE_CORNERS, MAX_TRIANGLES,
};

mod common;

fn fixture(name: &str) -> Vec<u8> {
    common::fixture(&format!("obj/{name}"))
}

fn load(name: &str) -> Vec<ImportedObject> {
    common::import_fixture(&format!("obj/{name}"))
}

use common::import_error as error;

fn union(objects: &[ImportedObject]) -> Mesh {
    let mut all = Mesh::default();
    for object in objects {
        all.append(&object.mesh);
    }
    all
}

fn triangle_count(objects: &[ImportedObject]) -> usize {
    objects.iter().map(|o| o.mesh.triangles.len()).sum()
}

#[test]
fn cube_groups_are_six_objects_enclosing_volume_eight() {
    let objects = load("cube.obj");
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "front cube",
            "back cube",
            "right cube",
            "top cube",
            "left cube",
            "bottom cube"
        ]
    );
    for object in &objects {
        assert_eq!(
            (object.mesh.positions.len(), object.mesh.triangles.len()),
            (4, 2),
            "{}",
            object.name
        );
        assert!(
            !object.closed,
            "{}: one face of a cube cannot be closed",
            object.name
        );
    }
    let volume = union(&objects).volume();
    assert!(
        (volume - 8.0).abs() < 1e-9,
        "union volume {volume}, expected 8"
    );
}

#[test]
fn vertex_w_and_colours_are_read_past() {
    for name in ["cube-vertex-w-component.obj", "cube-vertexcol.obj"] {
        let objects = load(name);
        assert_eq!(objects.len(), 6, "{name}");
        let volume = union(&objects).volume();
        assert!(
            (volume - 8.0).abs() < 1e-9,
            "{name}: union volume {volume}, expected 8"
        );
        let (lo, hi) = union(&objects).bounds();
        assert_eq!((lo, hi), (Vec3::ZERO, Vec3::splat(2.0)), "{name}: bounds");
    }
}

#[test]
fn cornell_box_objects_with_faces_are_kept_and_relative_indices_resolve() {
    let objects = load("cornell_box.obj");
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    // The file has nine `o` statements, but front_wall's only face is commented out.
    assert_eq!(
        names,
        [
            "floor",
            "light",
            "ceiling",
            "back_wall",
            "green_wall",
            "red_wall",
            "short_block",
            "tall_block"
        ]
    );
    assert_eq!(triangle_count(&objects), 18 * 2);
    let light = &objects[1];
    let (lo, hi) = light.mesh.bounds();
    assert_eq!(
        (lo, hi),
        (
            Vec3::new(213.0, 548.0, 227.0),
            Vec3::new(343.0, 548.0, 332.0)
        )
    );
    // short_block gives each of its five faces its own four vertices (relative indices); welded
    // at import they are the block's 8 corners, and the block, without a bottom, stays open.
    assert_eq!(
        objects[6].mesh.positions.len(),
        8,
        "short_block's corners, welded"
    );
    assert_eq!(objects[6].mesh.triangles.len(), 5 * 2);
    assert!(!objects[6].closed, "short_block has no bottom face");
}

#[test]
fn catmark_torus_is_closed_with_volume_2_8284() {
    let objects = load("catmark_torus_creases0.obj");
    assert_eq!(objects.len(), 1);
    let torus = &objects[0];
    assert_eq!(
        torus.name, "catmark_torus_creases0",
        "a file without groups is named after itself"
    );
    assert_eq!(
        (torus.mesh.positions.len(), torus.mesh.triangles.len()),
        (32, 64)
    );
    torus
        .mesh
        .check_closed()
        .unwrap_or_else(|e| panic!("torus: {e}"));
    assert!(torus.closed);
    let volume = torus.mesh.volume();
    assert!(
        (volume - 2.8284).abs() < 1e-3,
        "volume {volume}, expected 2.8284"
    );
}

#[test]
fn leading_decimal_dots_parse() {
    let objects = load("leading-decimal-dot-issue-201.obj");
    assert_eq!(objects[0].name, "Test");
    assert_eq!(
        objects[0].mesh.positions[0],
        Vec3::new(0.08, -70.0, -5.532511)
    );
    assert_eq!(
        objects[0].mesh.positions[1],
        Vec3::new(0.575869, -0.666304, 5.89614)
    );
}

#[test]
fn faces_naming_missing_normals_load_because_normals_are_not_used() {
    let objects = load("smoothing-group-two-squares.obj");
    assert_eq!(objects.len(), 1);
    let all = &objects[0];
    assert_eq!(all.name, "all");
    // A quad and a triangle over 5 of the file's 6 vertices.
    assert_eq!((all.mesh.positions.len(), all.mesh.triangles.len()), (5, 3));
}

#[test]
fn mixed_face_forms_and_groups_after_objects_load() {
    let objects = load("issue-161-inconsistent-f.obj");
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["cube"], "the `o cube` has no faces before `g cube`");
    assert_eq!(objects[0].mesh.triangles.len(), 12);

    let objects = load("issue-235-usemtl-then-o.obj");
    let summary: Vec<(&str, usize)> = objects
        .iter()
        .map(|o| (o.name.as_str(), o.mesh.triangles.len()))
        .collect();
    assert_eq!(summary, [("Plane.001", 1), ("Plane", 1)]);
}

#[test]
fn box_of_fourteen_quads_far_from_the_origin_triangulates_closed() {
    let objects = load("issue-295-trianguation-failure.obj");
    let mesh = &objects[0].mesh;
    assert_eq!(mesh.triangles.len(), 28);
    let areas: Vec<f64> = (0..mesh.triangles.len())
        .map(|t| {
            let [p, q, r] = mesh.triangle(t).map(|v| v.as_dvec3());
            (q - p).cross(r - p).length() / 2.0
        })
        .collect();
    let total: f64 = areas.iter().sum();
    // A 1 × 1 × 3 box has surface 2·1 + 4·3 = 14.
    assert!(
        (total - 14.0).abs() < 1e-6,
        "surface {total}, expected 14; triangle areas {areas:?}"
    );
    assert!(
        areas.iter().all(|&a| (a - 0.5).abs() < 1e-6),
        "every triangle is half a unit square: {areas:?}"
    );
}

#[test]
fn zero_index_is_rejected_naming_its_line() {
    let (message, kind) = error(
        "issue-140-zero-face-idx.obj",
        &fixture("issue-140-zero-face-idx.obj"),
    );
    assert_eq!(
        kind,
        ImportErrorKind::Obj {
            line: 16,
            error: ObjError::IndexZero
        }
    );
    assert_eq!(
        message,
        "issue-140-zero-face-idx.obj, line 16: face index 0 is invalid (OBJ indices start at 1)"
    );
}

#[test]
fn relative_index_before_the_first_vertex_is_rejected() {
    let (message, kind) = error(
        "invalid-relative-vertex-index.obj",
        &fixture("invalid-relative-vertex-index.obj"),
    );
    assert_eq!(
        kind,
        ImportErrorKind::Obj {
            line: 1,
            error: ObjError::IndexOutOfRange {
                index: -4,
                vertices: 0
            }
        }
    );
    assert_eq!(
        message,
        "invalid-relative-vertex-index.obj, line 1: relative face index -4 reaches before the first vertex: only 0 vertices are defined above this line"
    );
}

#[test]
fn file_with_texture_coordinates_but_no_vertices_is_rejected_at_its_face() {
    let (message, kind) = error(
        "invalid-relative-texture-index.obj",
        &fixture("invalid-relative-texture-index.obj"),
    );
    // The face's vertex index fails first; its texture index -2 is never consulted.
    assert_eq!(
        kind,
        ImportErrorKind::Obj {
            line: 2,
            error: ObjError::IndexOutOfRange {
                index: 1,
                vertices: 0
            }
        }
    );
    assert_eq!(
        message,
        "invalid-relative-texture-index.obj, line 2: face index 1 but only 0 vertices are defined above this line"
    );
}

#[test]
fn nan_coordinates_are_rejected_naming_their_line() {
    let (message, kind) = error("test-nan.obj", &fixture("test-nan.obj"));
    assert_eq!(
        kind,
        ImportErrorKind::Obj {
            line: 12,
            error: ObjError::NonFiniteNumber { text: "nan".into() }
        }
    );
    assert_eq!(
        message,
        "test-nan.obj, line 12: coordinate 'nan' is not a finite number"
    );
    for (line, expected) in [
        (
            "v 1 inf 0",
            ObjError::NonFiniteNumber { text: "inf".into() },
        ),
        (
            "v 1 2 1e39",
            ObjError::NonFiniteNumber {
                text: "1e39".into(),
            },
        ),
        (
            "v 1.#IND 0 0",
            ObjError::MalformedNumber {
                text: "1.#IND".into(),
            },
        ),
        (
            "v 1 2,5 0",
            ObjError::MalformedNumber { text: "2,5".into() },
        ),
        ("v 1 2", ObjError::TooFewCoordinates { found: 2 }),
    ] {
        let text = format!("v 0 0 0\n{line}\n");
        let (_, kind) = error("numbers.obj", text.as_bytes());
        assert_eq!(
            kind,
            ImportErrorKind::Obj {
                line: 2,
                error: expected
            },
            "{line}"
        );
    }
}

#[test]
fn malformed_faces_are_rejected_naming_their_line() {
    let three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (face, expected) in [
        (
            "f 1 2 7",
            ObjError::IndexOutOfRange {
                index: 7,
                vertices: 3,
            },
        ),
        ("f 1 2", ObjError::TooFewCorners { found: 2 }),
        ("f 1 2 x", ObjError::MalformedCorner { text: "x".into() }),
        (
            "f 1/1/1/1 2 3",
            ObjError::MalformedCorner {
                text: "1/1/1/1".into(),
            },
        ),
        ("f 1/0 2 3", ObjError::IndexZero),
        (
            "f 1 2 99999999999999999999",
            ObjError::MalformedCorner {
                text: "99999999999999999999".into(),
            },
        ),
    ] {
        let text = format!("{three}# a comment\n{face}\n");
        let (message, kind) = error("faces.obj", text.as_bytes());
        assert_eq!(
            kind,
            ImportErrorKind::Obj {
                line: 5,
                error: expected
            },
            "{face}"
        );
        assert!(
            message.starts_with("faces.obj, line 5: "),
            "{face}: {message}"
        );
    }
}

#[test]
fn files_without_triangles_are_errors() {
    for text in [
        "",
        "# nothing\n",
        "v 0 0 0\nv 1 0 0\n",
        "v 0 0 0\nv 1 0 0\nf 1 2 1\n",
    ] {
        let (message, kind) = error("empty.obj", text.as_bytes());
        assert_eq!(kind, ImportErrorKind::NoTriangles, "{text:?}");
        assert_eq!(message, "empty.obj: the file contains no triangles");
    }
}

/// An L-shaped face and a ten-pointed star face, each one `f` line in a tilted plane.
#[test]
fn concave_faces_triangulate_inside_their_outline_with_its_area() {
    let l_shape = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ];
    let star: Vec<(f64, f64)> = (0..20)
        .map(|i| {
            let angle = i as f64 * std::f64::consts::PI / 10.0;
            let r = if i % 2 == 0 { 3.0 } else { 1.0 };
            (r * angle.cos(), r * angle.sin())
        })
        .collect();
    for (name, outline) in [("L", l_shape.to_vec()), ("star", star)] {
        // The plane z = y/2 + 5, so the face's normal is (0, -1/2, 1) normalised.
        let lift = |(x, y): (f64, f64)| DVec3::new(x, y, y / 2.0 + 5.0);
        let mut text = String::new();
        for &p in &outline {
            let q = lift(p);
            text += &format!("v {} {} {}\n", q.x, q.y, q.z);
        }
        text += "f";
        for i in 1..=outline.len() {
            text += &format!(" {i}");
        }
        let objects = import_meshes("concave.obj", text.as_bytes())
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .objects;
        let mesh = &objects[0].mesh;
        assert_eq!(
            mesh.triangles.len(),
            outline.len() - 2,
            "{name}: triangle count"
        );

        let normal = DVec3::new(0.0, -0.5, 1.0).normalize();
        let flat_area: f64 = (0..outline.len())
            .map(|i| {
                let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum::<f64>()
            / 2.0;
        let tilted_area = flat_area / normal.z; // Lifting onto the plane stretches areas by 1/cos.
        let mut total = 0.0;
        for t in 0..mesh.triangles.len() {
            let [p, q, r] = mesh.triangle(t).map(|v| v.as_dvec3());
            let n = (q - p).cross(r - p);
            assert!(
                n.dot(normal) > 0.0,
                "{name}: triangle {t} is wound against the face"
            );
            total += n.length() / 2.0;
            let c = (p + q + r) / 3.0;
            assert!(
                inside(&outline, (c.x, c.y)),
                "{name}: triangle {t} has its centroid {c} outside the outline"
            );
        }
        assert!(
            (total - tilted_area).abs() < 1e-4 * tilted_area,
            "{name}: triangles cover {total}, face {tilted_area}"
        );
    }
}

fn inside(outline: &[(f64, f64)], (x, y): (f64, f64)) -> bool {
    let mut inside = false;
    for i in 0..outline.len() {
        let ((ax, ay), (bx, by)) = (outline[i], outline[(i + 1) % outline.len()]);
        if (ay > y) != (by > y) && x < ax + (y - ay) / (by - ay) * (bx - ax) {
            inside = !inside;
        }
    }
    inside
}

#[test]
fn faces_past_the_corner_limit_are_rejected() {
    let n = MAX_FACE_CORNERS + 1;
    let mut text = String::new();
    for i in 0..n {
        let angle = i as f64 * std::f64::consts::TAU / n as f64;
        text += &format!("v {} {} 0\n", angle.cos(), angle.sin());
    }
    text += "f";
    for i in 1..=n {
        text += &format!(" {i}");
    }
    let (_, kind) = error("round.obj", text.as_bytes());
    assert_eq!(
        kind,
        ImportErrorKind::Obj {
            line: n + 1,
            error: ObjError::TooManyCorners { found: n }
        }
    );
}

#[test]
fn triangle_limit_is_enforced_at_the_line_that_crosses_it() {
    // Quads, two triangles each: the limit is crossed by the quad after MAX_TRIANGLES / 2.
    let quads = MAX_TRIANGLES / 2 + 1;
    let mut text = String::from("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n");
    text.reserve(quads * 10);
    for _ in 0..quads {
        text += "f 1 2 3 4\n";
    }
    let (message, kind) = error("huge.obj", text.as_bytes());
    assert_eq!(
        kind,
        ImportErrorKind::Obj {
            line: 4 + quads,
            error: ObjError::TooManyTriangles
        }
    );
    assert!(message.contains("more than 2000000 triangles"), "{message}");
}

#[test]
fn files_over_the_size_limit_are_refused_before_parsing() {
    let bytes = vec![b' '; myomorph_core::MAX_FILE_BYTES + 1];
    let (message, kind) = error("big.obj", &bytes);
    assert_eq!(
        kind,
        ImportErrorKind::TooLarge {
            bytes: myomorph_core::MAX_FILE_BYTES + 1
        }
    );
    assert_eq!(
        message,
        "big.obj: the file is 50.0 MiB, more than the 50 MiB Myomorph accepts"
    );
}

#[test]
fn myomorph_models_and_unknown_files_are_told_apart() {
    let (_, kind) = error("arm.json", br#"{"format": "myomorph", "muscles": []}"#);
    assert_eq!(kind, ImportErrorKind::MyomorphModel);
    let (message, kind) = error("photo.png", b"\x89PNG\r\n\x1a\n");
    assert_eq!(kind, ImportErrorKind::UnknownFormat);
    assert!(
        message.starts_with("photo.png: not a mesh file"),
        "{message}"
    );
}

#[test]
fn comments_after_whitespace_end_a_statement() {
    let text = b"v 0 0 0 # origin\nv 1 0 0\nv 0 1 0\nf 1 2 3 # the only face\n";
    let objects = import_meshes("commented.obj", text)
        .unwrap_or_else(|e| panic!("{e}"))
        .objects;
    assert_eq!(
        (
            objects[0].mesh.positions.len(),
            objects[0].mesh.triangles.len()
        ),
        (3, 1)
    );
}

#[test]
fn triangles_without_area_are_refused_and_objects_of_them_left_out() {
    for (file, text) in [
        ("point.obj", &b"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n"[..]),
        ("line.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
        ("both.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n"),
    ] {
        let (message, kind) = error(file, text);
        assert_eq!(kind, ImportErrorKind::NoArea, "{file}");
        assert!(
            message.starts_with(&format!("{file}: none of its triangles has any area")),
            "{message}"
        );
    }
    // An object that collapses to nothing beside one that does not: the file opens without it.
    let text =
        b"o flat\nv 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\no tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 4 5 6\n";
    let objects = import_meshes("mixed.obj", text)
        .unwrap_or_else(|e| panic!("{e}"))
        .objects;
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["tri"]);
}
