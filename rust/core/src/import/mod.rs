//! Turns a user's uploaded mesh file (Wavefront OBJ, glTF 2.0 or binary glTF) into Myomorph
//! meshes.
//!
//! The format is told by content first (the GLB magic, a JSON object with an `asset`), and by the
//! file name's extension only where content cannot decide, because uploads are often misnamed.
//! A Myomorph model (JSON with `"format": "myomorph"`) is recognised but not read here: it is
//! a muscle model rather than a mesh, and the caller routes it to the model loader.
//!
//! Every failure is an [`ImportError`] naming the file and where in it (an OBJ line, a glTF JSON
//! path) things went wrong; nothing here panics on any input, since in the browser a panic would
//! kill the page. Sizes are capped before anything large is allocated, so a hostile or broken
//! file costs at most [`MAX_FILE_BYTES`] of input and [`MAX_TRIANGLES`] of output.
//!
//! Open meshes are not errors: each object says whether it is `closed`, and the caller decides
//! whether it can be used as a muscle.

mod error;
mod gltf;
mod obj;
mod triangulate;
mod units;

use glam::Vec3;
use serde::de::IgnoredAny;
use serde::Deserialize;

pub use error::{GltfError, GltfInvalid, ImportError, ImportErrorKind, ObjError};
pub use units::MeshUnits;

use crate::mesh::Mesh;

// The triangle limit counts all objects together, while parsing, so that a file claiming more is
// refused before its triangles are stored.
pub use crate::limits::{MAX_FILE_BYTES, MAX_TRIANGLES};

/// Most vertices one glTF accessor may declare; a triangle soup at the triangle limit needs this
/// many, and an accessor without a buffer view could otherwise claim billions of zeros.
pub const MAX_VERTICES: usize = 3 * MAX_TRIANGLES;

/// Most corners in one OBJ face: ear clipping is quadratic in the corner count.
pub const MAX_FACE_CORNERS: usize = 1024;

/// What a file holds, as far as import is concerned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Wavefront OBJ.
    Obj,
    /// glTF 2.0 JSON (`.gltf`).
    Gltf,
    /// Binary glTF 2.0 (`.glb`).
    Glb,
    /// A Myomorph muscle model, read by the model loader rather than here.
    MyomorphJson,
    /// None of these: the file cannot be imported.
    Unknown,
}

/// The meshes found in one file, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The objects; [`import_meshes`] returns at least one.
    pub objects: Vec<ImportedObject>,
}

/// One named mesh: an OBJ `o`/`g` group or a glTF mesh primitive placed by its node.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedObject {
    /// The name the file gives it, or one made from the file's name where it gives none.
    pub name: String,
    /// Positions in world space, triangles counter-clockwise seen from outside when the file
    /// follows that convention.
    pub mesh: Mesh,
    /// The glTF primitive's first morph target applied at full weight: absolute positions, one
    /// for each of `mesh.positions`, same triangles. `None` for OBJ and for primitives without
    /// a positional morph target.
    pub contracted: Option<Vec<Vec3>>,
    /// Whether `mesh` passes [`Mesh::check_closed`].
    pub closed: bool,
}

impl ImportedObject {
    /// Welds vertices that a file stored more than once at the same place (and, with a morph
    /// target, the same target place): glTF exporters split vertices along UV and normal seams,
    /// and some OBJ writers give every face its own. Only positions are read, so nothing is
    /// lost, and a seamed muscle is closed again.
    fn new(name: String, mesh: Mesh, contracted: Option<Vec<Vec3>>) -> ImportedObject {
        let (mesh, contracted) = match contracted {
            None => (mesh.welded(), None),
            // The glTF reader checks the lengths; a mismatch is left as it is.
            Some(target) if target.len() != mesh.positions.len() => (mesh, Some(target)),
            Some(target) => {
                let (welded, kept) = mesh.welded_by(|i| {
                    (
                        crate::mesh::position_key(mesh.positions[i]),
                        crate::mesh::position_key(target[i]),
                    )
                });
                let target = kept.iter().map(|&i| target[i]).collect();
                (welded, Some(target))
            }
        };
        let closed = mesh.check_closed().is_ok();
        ImportedObject {
            name,
            mesh,
            contracted,
            closed,
        }
    }
}

/// Tells which reader a file needs. Content decides where it can: GLB magic, then JSON
/// (a Myomorph model if it says `"format": "myomorph"`, glTF if it has an `asset`), then OBJ
/// statements. The extension decides only for content that is broken or ambiguous, so a
/// damaged `model.gltf` still reaches the glTF reader and a damaged `arm.json` the model reader,
/// each to get its precise error.
pub fn detect_format(file_name: &str, bytes: &[u8]) -> Format {
    let extension = extension(file_name);
    if bytes.starts_with(b"glTF") {
        return Format::Glb;
    }
    let text = strip_bom(bytes);
    let first = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .map(|i| text[i]);
    if first == Some(b'{') {
        #[derive(Deserialize)]
        struct Probe {
            format: Option<serde_json::Value>,
            asset: Option<IgnoredAny>,
        }
        return match serde_json::from_slice::<Probe>(text) {
            Ok(probe) if probe.format.as_ref().and_then(|f| f.as_str()) == Some("myomorph") => {
                Format::MyomorphJson
            }
            Ok(probe) if probe.asset.is_some() => Format::Gltf,
            _ => match extension.as_str() {
                "gltf" => Format::Gltf,
                "json" => Format::MyomorphJson,
                _ => Format::Unknown,
            },
        };
    }
    match extension.as_str() {
        "obj" => Format::Obj,
        "gltf" => Format::Gltf,
        "glb" => Format::Glb,
        _ if obj::looks_like_obj(text) => Format::Obj,
        _ => Format::Unknown,
    }
}

/// Reads an uploaded mesh file into named objects. `file_name` is used for format hints, for
/// default object names, and at the front of every error message.
pub fn import_meshes(file_name: &str, bytes: &[u8]) -> Result<Imported, ImportError> {
    let fail = |kind| ImportError {
        file_name: file_name.to_string(),
        kind,
    };
    if bytes.len() > MAX_FILE_BYTES {
        return Err(fail(ImportErrorKind::TooLarge { bytes: bytes.len() }));
    }
    let stem = stem(file_name);
    let mut objects = match detect_format(file_name, bytes) {
        Format::Obj => obj::parse(bytes, &stem),
        Format::Gltf => gltf::parse_json(strip_bom(bytes), &stem),
        Format::Glb => gltf::parse_glb(bytes, &stem),
        Format::MyomorphJson => Err(ImportErrorKind::MyomorphModel),
        Format::Unknown => Err(ImportErrorKind::UnknownFormat),
    }
    .map_err(fail)?;
    if objects.is_empty() {
        return Err(fail(ImportErrorKind::NoTriangles));
    }
    // An object whose every triangle collapsed when its vertices were welded has nothing to
    // show, and would otherwise be taken for a closed mesh of no triangles.
    objects.retain(|o| !o.mesh.triangles.is_empty());
    let has_area = |o: &ImportedObject| {
        (0..o.mesh.triangles.len()).any(|t| {
            let [a, b, c] = o.mesh.triangle(t);
            (b - a).cross(c - a).length_squared() > 0.0
        })
    };
    if !objects.iter().any(has_area) {
        return Err(fail(ImportErrorKind::NoArea));
    }
    Ok(Imported { objects })
}

fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// The name without folders, lower-cased extension; empty when there is none.
fn extension(file_name: &str) -> String {
    let base = base_name(file_name);
    match base.rsplit_once('.') {
        Some((_, ext)) => ext.to_ascii_lowercase(),
        None => String::new(),
    }
}

/// The name without folders or extension: the default name of a file's only object.
fn stem(file_name: &str) -> String {
    let base = base_name(file_name);
    match base.rsplit_once('.') {
        Some((stem, _)) if !stem.is_empty() => stem.to_string(),
        _ => base.to_string(),
    }
}

fn base_name(file_name: &str) -> &str {
    file_name.rsplit(['/', '\\']).next().unwrap_or(file_name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube with every triangle's corners stored apart (a triangle soup).
    fn soup() -> Mesh {
        let cube = Mesh::cube();
        let positions: Vec<Vec3> = cube
            .triangles
            .iter()
            .flat_map(|t| t.map(|i| cube.positions[i as usize]))
            .collect();
        let triangles = (0..cube.triangles.len() as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect();
        Mesh {
            positions,
            triangles,
        }
    }

    #[test]
    fn seams_are_welded_so_a_split_mesh_is_closed() {
        let object = ImportedObject::new("soup".into(), soup(), None);
        assert!(object.closed);
        assert_eq!(
            (object.mesh.positions.len(), object.mesh.triangles.len()),
            (8, 12)
        );
        assert!((object.mesh.volume() - 8.0).abs() < 1e-9);
    }

    #[test]
    fn welding_keeps_vertices_apart_whose_morph_targets_differ() {
        let mesh = soup();
        // Every copy of a corner moves alike, except those of the first triangle, which move up.
        let target: Vec<Vec3> = mesh
            .positions
            .iter()
            .enumerate()
            .map(|(i, &p)| if i < 3 { p + Vec3::Y } else { p * 2.0 })
            .collect();
        let object = ImportedObject::new("soup".into(), mesh, Some(target));
        let contracted = object.contracted.as_ref().unwrap();
        assert_eq!(object.mesh.positions.len(), 8 + 3);
        assert_eq!(contracted.len(), object.mesh.positions.len());
        for (p, q) in object.mesh.positions.iter().zip(contracted) {
            assert!(*q == *p * 2.0 || *q == *p + Vec3::Y, "{p} → {q}");
        }
        assert!(
            !object.closed,
            "the first triangle is cut loose where its targets differ"
        );
    }

    #[test]
    fn content_outranks_the_extension() {
        assert_eq!(detect_format("model.obj", b"glTF\x02\0\0\0"), Format::Glb);
        assert_eq!(
            detect_format("model.obj", br#"{"asset": {"version": "2.0"}}"#),
            Format::Gltf
        );
        assert_eq!(
            detect_format("m.gltf", br#"{"format": "myomorph", "asset": {}}"#),
            Format::MyomorphJson
        );
        assert_eq!(
            detect_format(
                "upload",
                b"# exported\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
            ),
            Format::Obj
        );
    }

    #[test]
    fn the_extension_decides_for_broken_content() {
        assert_eq!(detect_format("broken.gltf", b"{\"asset\": "), Format::Gltf);
        assert_eq!(
            detect_format("broken.json", b"{\"asset\": "),
            Format::MyomorphJson
        );
        assert_eq!(
            detect_format("arm.json", b"{\"format\": \"myomorph\", \"muscles\": ["),
            Format::MyomorphJson
        );
        assert_eq!(detect_format("other.json", b"{}"), Format::MyomorphJson);
        assert_eq!(
            detect_format("broken.txt", b"{\"asset\": "),
            Format::Unknown
        );
        assert_eq!(detect_format("empty.obj", b""), Format::Obj);
        assert_eq!(detect_format("notes.txt", b"hello world"), Format::Unknown);
        assert_eq!(detect_format("C:\\models\\ARM.OBJ", b"hello"), Format::Obj);
    }

    #[test]
    fn names_lose_folders_and_extension() {
        assert_eq!(stem("a/b/biceps.left.obj"), "biceps.left");
        assert_eq!(stem("C:\\x\\.hidden"), ".hidden");
        assert_eq!(stem("plain"), "plain");
    }
}
