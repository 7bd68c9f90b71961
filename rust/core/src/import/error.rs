//! Import failures as values. Each says what is wrong in words a user of the viewer can act
//! on, and where: the file name first, then an OBJ line or a glTF JSON path.

use std::fmt;

use super::{MAX_FACE_CORNERS, MAX_FILE_BYTES, MAX_TRIANGLES, MAX_VERTICES};

/// Why a file could not be imported, and which file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError {
    pub file_name: String,
    pub kind: ImportErrorKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ImportErrorKind {
    /// The file is bigger than [`MAX_FILE_BYTES`].
    TooLarge { bytes: usize },
    /// Neither OBJ, glTF nor GLB.
    UnknownFormat,
    /// A Myomorph muscle model: the caller should open it with the model loader.
    MyomorphModel,
    /// The file parsed but holds no triangle.
    NoTriangles,
    /// `line` counts from 1.
    Obj { line: usize, error: ObjError },
    /// `at` is the JSON path of the offending element, such as
    /// `meshes[0].primitives[1].indices`; empty for the file as a whole.
    Gltf { at: String, error: GltfError },
}

#[derive(Clone, Debug, PartialEq)]
pub enum ObjError {
    /// OBJ counts vertices from 1 (and from -1 backwards), so 0 names nothing.
    IndexZero,
    /// `index` as written: positive counts from the first vertex, negative back from the last.
    IndexOutOfRange {
        index: i64,
        vertices: usize,
    },
    /// A face corner that is not `v`, `v/vt`, `v//vn` or `v/vt/vn` with integer indices.
    MalformedCorner {
        text: String,
    },
    MalformedNumber {
        text: String,
    },
    /// `nan`, `inf`, or a number too large for 32-bit floats.
    NonFiniteNumber {
        text: String,
    },
    TooFewCoordinates {
        found: usize,
    },
    TooFewCorners {
        found: usize,
    },
    TooManyCorners {
        found: usize,
    },
    /// Reading this line would pass [`MAX_TRIANGLES`].
    TooManyTriangles,
}

#[derive(Clone, Debug, PartialEq)]
pub enum GltfError {
    /// The JSON itself is broken; the text comes from the JSON parser and gives line and column.
    Json(String),
    /// The JSON is well-formed but breaks the glTF schema.
    Invalid(GltfInvalid),
    GlbTruncated {
        needed: usize,
        length: usize,
    },
    GlbVersion(u32),
    GlbNoJsonChunk,
    /// A buffer refers to the GLB binary chunk, but there is none (or this is a `.gltf`).
    MissingBinChunk,
    ExternalBuffer {
        uri: String,
    },
    Base64,
    BufferTooShort {
        declared: usize,
        actual: usize,
    },
    /// An accessor, or the buffer view under it, reaches past the bytes it reads from.
    OutOfBounds {
        end: usize,
        length: usize,
    },
    /// `expected` and `found` in glTF's terms, such as `FLOAT VEC3`.
    WrongAccessorType {
        expected: &'static str,
        found: String,
    },
    MissingPositions,
    IndexOutOfRange {
        index: u32,
        vertices: usize,
    },
    SparseIndexOutOfRange {
        index: u32,
        count: usize,
    },
    IndexCountNotTriangles {
        count: usize,
    },
    NonFinitePosition {
        vertex: usize,
    },
    MorphTargetLength {
        displacements: usize,
        vertices: usize,
    },
    /// A node reached a second time while walking the scene: glTF nodes must form trees.
    NodeReachedTwice {
        node: usize,
    },
    TooManyVertices {
        count: usize,
    },
    TooManyTriangles,
}

/// The glTF crate's validation verdicts, in our own words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GltfInvalid {
    IndexOutOfBounds,
    InvalidValue,
    Missing,
    Oversize,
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
            Self::IndexCountNotTriangles { count } => write!(
                f,
                "{count} indices do not make whole triangles (need a multiple of 3)"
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
