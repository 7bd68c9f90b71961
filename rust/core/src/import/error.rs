//! Import failures as values. Each says what is wrong in words a user of the viewer can act
//! on, and where: the file name first, then an OBJ line or a glTF JSON path.

use std::fmt;

use super::{MAX_FACE_CORNERS, MAX_FILE_BYTES, MAX_TRIANGLES, MAX_VERTICES};

/// Why a file could not be imported, and which file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError {
    /// The name the file was imported under, as given to [`import_meshes`](crate::import_meshes).
    pub file_name: String,
    /// What is wrong, and where in the file.
    pub kind: ImportErrorKind,
}

/// What is wrong with an imported file.
#[derive(Clone, Debug, PartialEq)]
pub enum ImportErrorKind {
    /// The file is bigger than [`MAX_FILE_BYTES`].
    TooLarge {
        /// The file's size.
        bytes: usize,
    },
    /// Neither OBJ, glTF nor GLB.
    UnknownFormat,
    /// A Myomorph muscle model: the caller should open it with the model loader.
    MyomorphModel,
    /// The file parsed but holds no triangle.
    NoTriangles,
    /// Every triangle of the file has no area: its corners coincide or lie on one line.
    NoArea,
    /// `line` counts from 1.
    Obj {
        /// The offending line.
        line: usize,
        /// What is wrong on it.
        error: ObjError,
    },
    /// `at` is the JSON path of the offending element, such as
    /// `meshes[0].primitives[1].indices`; empty for the file as a whole.
    Gltf {
        /// Where, as a JSON path.
        at: String,
        /// What is wrong there.
        error: GltfError,
    },
}

/// What is wrong with one line of an OBJ file.
#[derive(Clone, Debug, PartialEq)]
pub enum ObjError {
    /// OBJ counts vertices from 1 (and from -1 backwards), so 0 names nothing.
    IndexZero,
    /// `index` as written: positive counts from the first vertex, negative back from the last.
    IndexOutOfRange {
        /// The index as written.
        index: i64,
        /// Vertices defined above this line.
        vertices: usize,
    },
    /// A face corner that is not `v`, `v/vt`, `v//vn` or `v/vt/vn` with integer indices.
    MalformedCorner {
        /// The corner as written.
        text: String,
    },
    /// A vertex coordinate that does not parse as a number.
    MalformedNumber {
        /// The coordinate as written.
        text: String,
    },
    /// `nan`, `inf`, or a number too large for 32-bit floats.
    NonFiniteNumber {
        /// The coordinate as written.
        text: String,
    },
    /// A vertex with fewer than three coordinates.
    TooFewCoordinates {
        /// Coordinates on the line.
        found: usize,
    },
    /// A face with fewer than three corners.
    TooFewCorners {
        /// Corners on the line.
        found: usize,
    },
    /// A face with more than [`MAX_FACE_CORNERS`] corners.
    TooManyCorners {
        /// Corners read before reading stopped, one past the limit.
        found: usize,
    },
    /// Reading this line would pass [`MAX_TRIANGLES`].
    TooManyTriangles,
}

/// What is wrong with a glTF or GLB file, at the JSON path [`ImportErrorKind::Gltf`] gives.
#[derive(Clone, Debug, PartialEq)]
pub enum GltfError {
    /// The JSON itself is broken; the text comes from the JSON parser and gives line and column.
    Json(String),
    /// The JSON is well-formed but breaks the glTF schema.
    Invalid(GltfInvalid),
    /// The GLB file ends before its header or a chunk does.
    GlbTruncated {
        /// Bytes the header or chunk needs.
        needed: usize,
        /// Bytes the file has.
        length: usize,
    },
    /// The GLB header gives a version other than 2.
    GlbVersion(u32),
    /// The GLB file's first chunk is not JSON.
    GlbNoJsonChunk,
    /// A buffer refers to the GLB binary chunk, but there is none (or this is a `.gltf`).
    MissingBinChunk,
    /// A buffer stored outside the file: only embedded base64 and GLB buffers are read.
    ExternalBuffer {
        /// The buffer's URI as written.
        uri: String,
    },
    /// An embedded `data:` buffer is not valid base64.
    Base64,
    /// A buffer holds fewer bytes than its `byteLength` declares.
    BufferTooShort {
        /// Bytes the buffer declares.
        declared: usize,
        /// Bytes it holds.
        actual: usize,
    },
    /// An accessor, or the buffer view under it, reaches past the bytes it reads from.
    OutOfBounds {
        /// The byte offset the read would end at, exclusive.
        end: usize,
        /// Bytes there are to read from.
        length: usize,
    },
    /// `expected` and `found` in glTF's terms, such as `FLOAT VEC3`.
    WrongAccessorType {
        /// The type the reader needs.
        expected: &'static str,
        /// The accessor's type.
        found: String,
    },
    /// A triangle primitive has no POSITION attribute.
    MissingPositions,
    /// An index names a vertex the primitive does not have.
    IndexOutOfRange {
        /// The index as stored.
        index: u32,
        /// Vertices in the primitive.
        vertices: usize,
    },
    /// A sparse substitution names an element past the accessor's end.
    SparseIndexOutOfRange {
        /// The sparse index as stored.
        index: u32,
        /// Elements in the accessor.
        count: usize,
    },
    /// No primitive of the file draws triangles: the first draws points or lines (`mode`, as
    /// glTF numbers it: 0 points, 1 lines, 2 line loop, 3 line strip).
    NotTriangles {
        /// The first such primitive's mode.
        mode: u32,
    },
    /// A triangle list whose corner count is not a multiple of 3.
    IndexCountNotTriangles {
        /// Indices, or vertices where the primitive has no indices.
        count: usize,
        /// Whether the primitive has indices.
        indexed: bool,
    },
    /// A vertex placed by its node (and morph target) has a coordinate that is not finite.
    NonFinitePosition {
        /// The vertex's index in the primitive.
        vertex: usize,
    },
    /// The first morph target moves a different number of vertices than the primitive has.
    MorphTargetLength {
        /// Displacements in the morph target.
        displacements: usize,
        /// Vertices in the primitive.
        vertices: usize,
    },
    /// A node reached a second time while walking the scene: glTF nodes must form trees.
    NodeReachedTwice {
        /// The node's index.
        node: usize,
    },
    /// An accessor declares more than [`MAX_VERTICES`] elements.
    TooManyVertices {
        /// Elements the accessor declares.
        count: usize,
    },
    /// The file's triangles, all objects together, pass [`MAX_TRIANGLES`].
    TooManyTriangles,
}

/// The glTF crate's validation verdicts, in our own words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GltfInvalid {
    /// An index refers to an element that does not exist.
    IndexOutOfBounds,
    /// A value glTF 2.0 does not allow.
    InvalidValue,
    /// A property glTF 2.0 requires is missing.
    Missing,
    /// A size or offset too large for this machine.
    Oversize,
    /// The file requires a glTF extension Myomorph does not support.
    UnsupportedExtension,
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = &self.file_name;
        match &self.kind {
            ImportErrorKind::Obj { line, error } => write!(f, "{file}, line {line}: {error}"),
            ImportErrorKind::Gltf { at, error } if !at.is_empty() => write!(f, "{file}, {at}: {error}"),
            ImportErrorKind::Gltf { error, .. } => write!(f, "{file}: {error}"),
            ImportErrorKind::TooLarge { bytes } => write!(
                f,
                "{file}: the file is {:.1} MiB, more than the {} MiB Myomorph accepts",
                *bytes as f64 / (1024.0 * 1024.0),
                MAX_FILE_BYTES / (1024 * 1024)
            ),
            ImportErrorKind::UnknownFormat => write!(
                f,
                "{file}: not a mesh file Myomorph can read (expected Wavefront OBJ, glTF 2.0 or GLB)"
            ),
            ImportErrorKind::MyomorphModel => write!(
                f,
                "{file}: this is a Myomorph muscle model, not a mesh; open it as a model"
            ),
            ImportErrorKind::NoTriangles => write!(f, "{file}: the file contains no triangles"),
            ImportErrorKind::NoArea => write!(
                f,
                "{file}: none of its triangles has any area (each has corners at the same place or on one line), so there is nothing to draw"
            ),
        }
    }
}

impl std::error::Error for ImportError {}

/// Echoes at most this many characters of a bad token, so a megabyte of garbage on one line
/// does not become a megabyte of error message.
const ECHO_CHARS: usize = 40;

fn echo(text: &str) -> String {
    match text.char_indices().nth(ECHO_CHARS) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_string(),
    }
}

impl fmt::Display for ObjError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::IndexZero => write!(f, "face index 0 is invalid (OBJ indices start at 1)"),
            Self::IndexOutOfRange { index, vertices } if *index < 0 => write!(
                f,
                "relative face index {index} reaches before the first vertex: only {vertices} vertices are defined above this line"
            ),
            Self::IndexOutOfRange { index, vertices } => write!(
                f,
                "face index {index} but only {vertices} vertices are defined above this line"
            ),
            Self::MalformedCorner { text } => write!(
                f,
                "'{}' is not a face corner (expected v, v/vt, v//vn or v/vt/vn with whole numbers)",
                echo(text)
            ),
            Self::MalformedNumber { text } => write!(f, "'{}' is not a number", echo(text)),
            Self::NonFiniteNumber { text } => {
                write!(f, "coordinate '{}' is not a finite number", echo(text))
            }
            Self::TooFewCoordinates { found } => {
                write!(f, "a vertex needs x, y and z, but this one has {found} coordinates")
            }
            Self::TooFewCorners { found } => {
                write!(f, "a face needs at least 3 corners, but this one has {found}")
            }
            Self::TooManyCorners { found } => write!(
                f,
                "a face with {found} corners is more than the {MAX_FACE_CORNERS} Myomorph supports"
            ),
            Self::TooManyTriangles => write!(
                f,
                "the file has more than {MAX_TRIANGLES} triangles, more than Myomorph can show"
            ),
        }
    }
}

impl fmt::Display for GltfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Json(message) => write!(f, "the JSON is malformed: {message}"),
            Self::Invalid(invalid) => write!(f, "{invalid}"),
            Self::GlbTruncated { needed, length } => write!(
                f,
                "the GLB file is cut short: its structure needs {needed} bytes but there are {length}"
            ),
            Self::GlbVersion(version) => {
                write!(f, "GLB version {version} is not supported (only glTF 2.0)")
            }
            Self::GlbNoJsonChunk => write!(f, "the GLB file does not start with a JSON chunk"),
            Self::MissingBinChunk => {
                write!(f, "the buffer refers to a GLB binary chunk, but the file has none")
            }
            Self::ExternalBuffer { uri } => write!(
                f,
                "external buffers are not supported ('{}'); embed the buffer or use .glb",
                echo(uri)
            ),
            Self::Base64 => write!(f, "the embedded buffer is not valid base64"),
            Self::BufferTooShort { declared, actual } => write!(
                f,
                "the buffer declares {declared} bytes but holds only {actual}"
            ),
            Self::OutOfBounds { end, length } => write!(
                f,
                "reads up to byte {end}, past the end of the {length} bytes it reads from"
            ),
            Self::WrongAccessorType { expected, found } => {
                write!(f, "expected {expected} data, found {found}")
            }
            Self::MissingPositions => write!(f, "the primitive has no POSITION attribute"),
            Self::IndexOutOfRange { index, vertices } => write!(
                f,
                "index {index} but the primitive has only {vertices} vertices"
            ),
            Self::SparseIndexOutOfRange { index, count } => write!(
                f,
                "sparse index {index} but the accessor has only {count} elements"
            ),
            Self::NotTriangles { mode } => {
                let what = match mode {
                    0 => "points",
                    1 => "lines",
                    2 => "a line loop",
                    _ => "a line strip",
                };
                write!(f, "draws {what} (mode {mode}), and no primitive of the file draws triangles, which are all Myomorph shows")
            }
            Self::IndexCountNotTriangles {
                count,
                indexed: true,
            } => write!(
                f,
                "{count} indices do not make whole triangles (need a multiple of 3)"
            ),
            Self::IndexCountNotTriangles {
                count,
                indexed: false,
            } => write!(
                f,
                "{count} vertices without indices do not make whole triangles (need a multiple of 3)"
            ),
            Self::NonFinitePosition { vertex } => {
                write!(f, "vertex {vertex} has a coordinate that is not a finite number")
            }
            Self::MorphTargetLength { displacements, vertices } => write!(
                f,
                "the morph target moves {displacements} vertices but the primitive has {vertices}"
            ),
            Self::NodeReachedTwice { node } => write!(
                f,
                "node {node} is reached twice from the scene: glTF nodes must form trees"
            ),
            Self::TooManyVertices { count } => write!(
                f,
                "{count} vertices are more than the {MAX_VERTICES} Myomorph accepts in one accessor"
            ),
            Self::TooManyTriangles => write!(
                f,
                "the file has more than {MAX_TRIANGLES} triangles, more than Myomorph can show"
            ),
        }
    }
}

impl fmt::Display for GltfInvalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::IndexOutOfBounds => "refers to an element that does not exist",
            Self::InvalidValue => "has a value glTF 2.0 does not allow",
            Self::Missing => "is required by glTF 2.0 but missing",
            Self::Oversize => "is too large for this machine",
            Self::UnsupportedExtension => "requires a glTF extension Myomorph does not support",
        })
    }
}
