//! Wavefront OBJ, read by hand in one pass over the lines.
//!
//! Written here rather than taken from a crate because every error must name its line, which
//! the OBJ crates do not report, and because limits must be checked while reading rather than
//! after everything is in memory.
//!
//! What is kept: `v` positions (a fourth `w` or trailing `r g b` colour is ignored), `f` faces
//! of any size and shape (triangulated by [`super::triangulate`], winding kept), and `o`/`g`
//! statements, each of which starts a new object. Objects without faces are dropped, and each
//! object's vertices are compacted to the ones its faces use.
//!
//! What is read past: texture coordinates and normals (Myomorph shades from the geometry), so
//! `vt`/`vn` indices in faces must be well-formed but are not checked against the lists they
//! name; materials, smoothing groups, curves, and any statement we do not know.
//!
//! Indices must name vertices defined above the face, as the format's relative indices assume.

use glam::Vec3;

use super::error::{ImportErrorKind, ObjError};
use super::triangulate::triangulate;
use super::{ImportedObject, MAX_FACE_CORNERS, MAX_TRIANGLES};
use crate::mesh::Mesh;

/// Whether the first statement of `text` is one that only OBJ files start with.
pub(super) fn looks_like_obj(text: &[u8]) -> bool {
    let statement = text
        .split(|&b| b == b'\n')
        .map(|line| strip_comment(line).trim_ascii())
        .find(|line| !line.is_empty());
    let Some(statement) = statement else {
        return false;
    };
    let keyword = statement
        .split(|b| b.is_ascii_whitespace())
        .next()
        .unwrap_or_default();
    matches!(
        keyword,
        b"v" | b"vt" | b"vn" | b"vp" | b"f" | b"o" | b"g" | b"s" | b"usemtl" | b"mtllib"
    )
}

pub(super) fn parse(
    bytes: &[u8],
    default_name: &str,
) -> Result<Vec<ImportedObject>, ImportErrorKind> {
    let mut reader = Reader::new(default_name);
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        reader
            .statement(line)
            .map_err(|error| ImportErrorKind::Obj { line: i + 1, error })?;
    }
    reader.finish_object();
    Ok(reader.objects)
}

/// Cuts a comment: `#` at the start of the line or after whitespace. A `#` inside a token is
/// kept, so that MSVC's `1.#IND` is reported as the bad number it is.
fn strip_comment(line: &[u8]) -> &[u8] {
    let starts_comment =
        |i: usize| line[i] == b'#' && (i == 0 || line[i - 1].is_ascii_whitespace());
    match (0..line.len()).find(|&i| starts_comment(i)) {
        Some(hash) => &line[..hash],
        None => line,
    }
}

/// An object being read: its name, and its own compacted vertices.
struct Object {
    name: String,
    /// The object's number, marking which entries of [`Reader::local`] belong to it.
    id: u32,
    mesh: Mesh,
}

struct Reader<'a> {
    default_name: &'a str,
    positions: Vec<Vec3>,
    /// For each file vertex, the object that last used it and its index there, so compacting
    /// costs one lookup per corner however many objects the file has.
    local: Vec<(u32, u32)>,
    current: Object,
    objects: Vec<ImportedObject>,
    triangles: usize,
    /// One face's corners as file vertex indices, reused between faces.
    face: Vec<u32>,
    corners: Vec<Vec3>,
}

impl<'a> Reader<'a> {
    fn new(default_name: &'a str) -> Reader<'a> {
        Reader {
            default_name,
            positions: Vec::new(),
            local: Vec::new(),
            current: Object {
                name: default_name.to_string(),
                id: 0,
                mesh: Mesh::default(),
            },
            objects: Vec::new(),
            triangles: 0,
            face: Vec::new(),
            corners: Vec::new(),
        }
    }

    fn statement(&mut self, line: &[u8]) -> Result<(), ObjError> {
        let mut tokens = strip_comment(line)
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty());
        match tokens.next() {
            Some(b"v") => self.vertex(tokens),
            Some(b"f") => self.face(tokens),
            Some(b"o" | b"g") => {
                let words: Vec<String> = tokens
                    .map(|t| String::from_utf8_lossy(t).into_owned())
                    .collect();
                let name = if words.is_empty() {
                    self.default_name.to_string()
                } else {
                    words.join(" ")
                };
                self.start_object(name);
                Ok(())
            }
            _ => Ok(()),
        }
    }

    fn vertex<'t>(&mut self, tokens: impl Iterator<Item = &'t [u8]>) -> Result<(), ObjError> {
        let mut xyz = [0.0f32; 3];
        let mut found = 0;
        for token in tokens.take(3) {
            xyz[found] = coordinate(token)?;
            found += 1;
        }
        if found < 3 {
            return Err(ObjError::TooFewCoordinates { found });
        }
        self.positions.push(Vec3::from_array(xyz));
        self.local.push((u32::MAX, 0));
        Ok(())
    }

    fn face<'t>(&mut self, tokens: impl Iterator<Item = &'t [u8]>) -> Result<(), ObjError> {
        self.face.clear();
        for token in tokens {
            if self.face.len() == MAX_FACE_CORNERS {
                return Err(ObjError::TooManyCorners {
                    found: MAX_FACE_CORNERS + 1,
                });
            }
            let vertex = self.corner(token)?;
            self.face.push(vertex);
        }
        let found = self.face.len();
        if found < 3 {
            return Err(ObjError::TooFewCorners { found });
        }
        self.triangles += found - 2;
        if self.triangles > MAX_TRIANGLES {
            return Err(ObjError::TooManyTriangles);
        }
        // A corner repeated next to itself adds no area; dropping it keeps such faces simple.
        self.face.dedup();
        while self.face.len() > 1 && self.face.first() == self.face.last() {
            self.face.pop();
        }
        if self.face.len() < 3 {
            return Ok(());
        }
        self.corners.clear();
        self.corners
            .extend(self.face.iter().map(|&v| self.positions[v as usize]));
        for [a, b, c] in triangulate(&self.corners) {
            let (a, b, c) = (self.face[a], self.face[b], self.face[c]);
            // An outline that comes back to a corner can leave a triangle with no area there.
            if a != b && b != c && c != a {
                let triangle = [
                    self.local_index(a),
                    self.local_index(b),
                    self.local_index(c),
                ];
                self.current.mesh.triangles.push(triangle);
            }
        }
        Ok(())
    }

    /// The file vertex index of one face corner, `v[/vt[/vn]]`.
    fn corner(&self, token: &[u8]) -> Result<u32, ObjError> {
        let malformed = || ObjError::MalformedCorner {
            text: String::from_utf8_lossy(token).into_owned(),
        };
        let mut parts = token.split(|&b| b == b'/');
        let vertex = parts.next().ok_or_else(malformed)?;
        let vertex = resolve(integer(vertex).ok_or_else(malformed)?, self.positions.len())?;
        for part in parts.by_ref().take(2) {
            // Texture and normal indices are not checked against their lists, which are never
            // read (see the module note), but must still be indices.
            if !part.is_empty() && integer(part).ok_or_else(malformed)? == 0 {
                return Err(ObjError::IndexZero);
            }
        }
        if parts.next().is_some() {
            return Err(malformed());
        }
        Ok(vertex)
    }

    fn local_index(&mut self, vertex: u32) -> u32 {
        let slot = &mut self.local[vertex as usize];
        if slot.0 != self.current.id {
            *slot = (self.current.id, self.current.mesh.positions.len() as u32);
            self.current
                .mesh
                .positions
                .push(self.positions[vertex as usize]);
        }
        slot.1
    }

    fn start_object(&mut self, name: String) {
        self.finish_object();
        self.current.name = name;
        self.current.id += 1;
    }

    fn finish_object(&mut self) {
        if !self.current.mesh.triangles.is_empty() {
            let mesh = std::mem::take(&mut self.current.mesh);
            let name = std::mem::take(&mut self.current.name);
            self.objects.push(ImportedObject::new(name, mesh, None));
        }
        self.current.mesh = Mesh::default();
    }
}

fn coordinate(token: &[u8]) -> Result<f32, ObjError> {
    let text = || String::from_utf8_lossy(token).into_owned();
    let value: f32 = std::str::from_utf8(token)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| ObjError::MalformedNumber { text: text() })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ObjError::NonFiniteNumber { text: text() })
    }
}

fn integer(token: &[u8]) -> Option<i64> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// Turns a written index (from 1, or from -1 backwards) into a file vertex index.
fn resolve(index: i64, vertices: usize) -> Result<u32, ObjError> {
    let resolved = match index {
        0 => return Err(ObjError::IndexZero),
        i if i > 0 => i - 1,
        i => vertices as i64 + i,
    };
    if resolved < 0 || resolved >= vertices as i64 {
        return Err(ObjError::IndexOutOfRange { index, vertices });
    }
    Ok(resolved as u32)
}
