//! glTF 2.0, as `.gltf` JSON with embedded `data:` buffers or as binary `.glb`.
//!
//! The `gltf` crate parses and validates the JSON (so schema errors come with their JSON path);
//! everything that touches bytes is done here: the GLB container, base64 buffers, and accessor
//! reads. Reading accessors ourselves lets every offset be bounds-checked into an error instead
//! of a panic, and handles the accessors that gltf 1.4's reader skips: those without a buffer
//! view, which mean zeros (Blender writes its unchanged morph targets that way) and sparse ones.
//!
//! Each triangle primitive reachable from the scene becomes an object, placed by its node's world
//! matrix; a mirroring matrix reverses the triangles so that they still wind outward, as the glTF
//! spec says. Point and line primitives have no surface and are passed over.

use std::borrow::Cow;

use base64::engine::general_purpose::{GeneralPurpose, GeneralPurposeConfig};
use base64::engine::DecodePaddingMode;
use base64::Engine;
use glam::{Mat4, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::json::validation::{Error as ValidationError, Validate};
use gltf::mesh::Mode;
use gltf::{Accessor, Document, Semantic};

use super::error::{GltfError, GltfInvalid, ImportErrorKind};
use super::{ImportedObject, MAX_TRIANGLES, MAX_VERTICES};
use crate::mesh::Mesh;

/// Base64 as glTF writers emit it, padded or not.
const BASE64: GeneralPurpose = GeneralPurpose::new(
    &base64::alphabet::STANDARD,
    GeneralPurposeConfig::new().with_decode_padding_mode(DecodePaddingMode::Indifferent),
);

fn fail(at: impl Into<String>, error: GltfError) -> ImportErrorKind {
    ImportErrorKind::Gltf {
        at: at.into(),
        error,
    }
}

pub(super) fn parse_glb(
    bytes: &[u8],
    default_name: &str,
) -> Result<Vec<ImportedObject>, ImportErrorKind> {
    let (json, bin) = split_glb(bytes).map_err(|error| fail("", error))?;
    parse(json, bin, default_name)
}

pub(super) fn parse_json(
    bytes: &[u8],
    default_name: &str,
) -> Result<Vec<ImportedObject>, ImportErrorKind> {
    parse(bytes, None, default_name)
}

/// The JSON chunk and the optional binary chunk of a GLB file.
fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), GltfError> {
    let word = |at: usize| -> Result<u32, GltfError> {
        let end = at + 4;
        bytes
            .get(at..end)
            .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
            .ok_or(GltfError::GlbTruncated {
                needed: end,
                length: bytes.len(),
            })
    };
    let version = word(4)?;
    if version != 2 {
        return Err(GltfError::GlbVersion(version));
    }
    let declared = word(8)? as usize;
    if declared > bytes.len() {
        return Err(GltfError::GlbTruncated {
            needed: declared,
            length: bytes.len(),
        });
    }
    let bytes = &bytes[..declared];
    let chunk = |at: usize| -> Result<(u32, &[u8]), GltfError> {
        let length = word(at)? as usize;
        let kind = word(at + 4)?;
        let start = at + 8;
        let end = start.checked_add(length).filter(|&end| end <= bytes.len());
        let end = end.ok_or(GltfError::GlbTruncated {
            needed: start.saturating_add(length),
            length: bytes.len(),
        })?;
        Ok((kind, &bytes[start..end]))
    };
    const JSON: u32 = u32::from_le_bytes(*b"JSON");
    const BIN: u32 = u32::from_le_bytes(*b"BIN\0");
    let (kind, json) = chunk(12)?;
    if kind != JSON {
        return Err(GltfError::GlbNoJsonChunk);
    }
    let next = 20 + json.len();
    // Chunks after the binary one, and chunks of unknown kinds, are to be ignored by readers.
    let bin = match bytes.len() > next {
        true => match chunk(next)? {
            (BIN, data) => Some(data),
            _ => None,
        },
        false => None,
    };
    Ok((json, bin))
}

fn parse(
    json: &[u8],
    bin: Option<&[u8]>,
    default_name: &str,
) -> Result<Vec<ImportedObject>, ImportErrorKind> {
    let root: gltf::json::Root = gltf::json::deserialize::from_slice(json)
        .map_err(|e| fail("", GltfError::Json(e.to_string())))?;
    validate(&root)?;
    let document = Document::from_json_without_validation(root);
    let buffers = buffers(&document, bin)?;
    let mut reader = Reader {
        buffers,
        objects: Vec::new(),
        triangles: 0,
        passed_over: None,
        default_name,
    };
    for (mesh, node_name, world) in placed_meshes(&document)? {
        reader.mesh(&mesh, node_name, world)?;
    }
    match (reader.objects.is_empty(), reader.passed_over) {
        (true, Some((at, mode))) => Err(fail(at, GltfError::NotTriangles { mode })),
        _ => Ok(reader.objects),
    }
}

/// Runs the crate's schema validation, except for its one rule that the spec does not make: it
/// requires every accessor without sparse data to have a buffer view, where glTF 2.0 says such
/// an accessor is all zeros.
///
/// It also checks first what the crate's validation indexes without checking: gltf-json 1.4.1
/// looks up each primitive's POSITION accessor by plain indexing, so a bad index would panic.
fn validate(root: &gltf::json::Root) -> Result<(), ImportErrorKind> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&gltf::json::validation::Checked::Valid(Semantic::Positions));
            if position.is_some_and(|index| index.value() >= root.accessors.len()) {
                let at = format!("meshes[{m}].primitives[{p}].attributes[\"POSITION\"]");
                return Err(fail(at, GltfError::Invalid(GltfInvalid::IndexOutOfBounds)));
            }
        }
    }
    let mut first: Option<(String, ValidationError)> = None;
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        if first.is_some() {
            return;
        }
        let path = path().to_string();
        let zeros_accessor = matches!(error, ValidationError::Missing)
            && path.starts_with("accessors[")
            && path.ends_with("].bufferView")
            && path.matches('.').count() == 1;
        if !zeros_accessor {
            first = Some((path, error));
        }
    });
    match first {
        None => Ok(()),
        Some((path, error)) => {
            let invalid = match error {
                ValidationError::IndexOutOfBounds => GltfInvalid::IndexOutOfBounds,
                ValidationError::Invalid => GltfInvalid::InvalidValue,
                ValidationError::Missing => GltfInvalid::Missing,
                ValidationError::Oversize => GltfInvalid::Oversize,
                ValidationError::Unsupported => GltfInvalid::UnsupportedExtension,
            };
            Err(fail(path, GltfError::Invalid(invalid)))
        }
    }
}

/// Each buffer's bytes, cut to its declared length.
fn buffers<'a>(
    document: &Document,
    bin: Option<&'a [u8]>,
) -> Result<Vec<Cow<'a, [u8]>>, ImportErrorKind> {
    document
        .buffers()
        .map(|buffer| {
            let at = format!("buffers[{}]", buffer.index());
            let data: Cow<[u8]> = match buffer.source() {
                gltf::buffer::Source::Bin => bin
                    .ok_or_else(|| fail(&at, GltfError::MissingBinChunk))?
                    .into(),
                gltf::buffer::Source::Uri(uri) => {
                    match uri
                        .strip_prefix("data:")
                        .and_then(|rest| rest.split_once(";base64,"))
                    {
                        Some((_, encoded)) => BASE64
                            .decode(encoded)
                            .map_err(|_| fail(&at, GltfError::Base64))?
                            .into(),
                        None => {
                            return Err(fail(
                                &at,
                                GltfError::ExternalBuffer {
                                    uri: uri.to_string(),
                                },
                            ))
                        }
                    }
                }
            };
            let declared = buffer.length();
            if data.len() < declared {
                return Err(fail(
                    &at,
                    GltfError::BufferTooShort {
                        declared,
                        actual: data.len(),
                    },
                ));
            }
            Ok(match data {
                Cow::Borrowed(slice) => Cow::Borrowed(&slice[..declared]),
                Cow::Owned(mut vec) => {
                    vec.truncate(declared);
                    Cow::Owned(vec)
                }
            })
        })
        .collect()
}

/// A mesh, the name of the node showing it, and that node's world matrix.
type Placed<'a> = (gltf::Mesh<'a>, Option<&'a str>, Mat4);

/// Each mesh the scene shows, with the name of its node and its world matrix, parents before
/// children; the default scene, or the first. A file without scenes shows its meshes where they
/// are defined. The walk uses an explicit stack and marks visited nodes, so a cyclic or shared
/// hierarchy (which the schema check does not catch) is an error rather than a stack overflow.
fn placed_meshes(document: &Document) -> Result<Vec<Placed<'_>>, ImportErrorKind> {
    let Some(scene) = document
        .default_scene()
        .or_else(|| document.scenes().next())
    else {
        return Ok(document
            .meshes()
            .map(|mesh| (mesh, None, Mat4::IDENTITY))
            .collect());
    };
    let mut visited = vec![false; document.nodes().len()];
    let mut stack: Vec<(gltf::Node, Mat4)> =
        scene.nodes().map(|node| (node, Mat4::IDENTITY)).collect();
    stack.reverse();
    let mut placed = Vec::new();
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(fail(
                format!("nodes[{}]", node.index()),
                GltfError::NodeReachedTwice { node: node.index() },
            ));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        let children: Vec<gltf::Node> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|child| (child, world)));
        if let Some(mesh) = node.mesh() {
            placed.push((mesh, node.name(), world));
        }
    }
    Ok(placed)
}

struct Reader<'a, 'b> {
    buffers: Vec<Cow<'a, [u8]>>,
    objects: Vec<ImportedObject>,
    triangles: usize,
    /// The first primitive passed over for drawing points or lines, and its mode: what to tell
    /// a user whose file has nothing else.
    passed_over: Option<(String, u32)>,
    default_name: &'b str,
}

impl Reader<'_, '_> {
    fn mesh(
        &mut self,
        mesh: &gltf::Mesh,
        node_name: Option<&str>,
        world: Mat4,
    ) -> Result<(), ImportErrorKind> {
        let name = node_name
            .or(mesh.name())
            .map(str::to_string)
            .unwrap_or_else(|| format!("{} mesh {}", self.default_name, mesh.index()));
        let primitives = mesh.primitives().len();
        for primitive in mesh.primitives() {
            let at = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
            let name = match primitives {
                1 => name.clone(),
                _ => format!("{name} #{}", primitive.index()),
            };
            if let Some(object) = self.primitive(&primitive, &at, name, world)? {
                self.objects.push(object);
            }
        }
        Ok(())
    }

    fn primitive(
        &mut self,
        primitive: &gltf::Primitive,
        at: &str,
        name: String,
        world: Mat4,
    ) -> Result<Option<ImportedObject>, ImportErrorKind> {
        let mode = primitive.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            self.passed_over
                .get_or_insert_with(|| (format!("{at}.mode"), mode.as_gl_enum()));
            return Ok(None);
        }
        let positions_accessor = primitive
            .get(&Semantic::Positions)
            .ok_or_else(|| fail(at, GltfError::MissingPositions))?;
        let positions_at = format!(
            "{at}.attributes.POSITION (accessor {})",
            positions_accessor.index()
        );
        let vertices = positions_accessor.count();
        let corners = primitive
            .indices()
            .map_or(vertices, |indices| indices.count());
        let triangles = match mode {
            Mode::Triangles if corners % 3 != 0 => {
                let indexed = primitive.indices().is_some();
                return Err(fail(
                    match indexed {
                        true => format!("{at}.indices"),
                        false => positions_at,
                    },
                    GltfError::IndexCountNotTriangles {
                        count: corners,
                        indexed,
                    },
                ));
            }
            Mode::Triangles => corners / 3,
            _ => corners.saturating_sub(2),
        };
        self.triangles += triangles;
        if self.triangles > MAX_TRIANGLES {
            return Err(fail(at, GltfError::TooManyTriangles));
        }

        let positions = self
            .vec3s(&positions_accessor)
            .map_err(|e| fail(&positions_at, e))?;
        let indices: Vec<u32> = match primitive.indices() {
            Some(accessor) => {
                let indices_at = format!("{at}.indices (accessor {})", accessor.index());
                let indices = self.indices(&accessor).map_err(|e| fail(&indices_at, e))?;
                if let Some(&index) = indices.iter().find(|&&i| i as usize >= vertices) {
                    return Err(fail(
                        indices_at,
                        GltfError::IndexOutOfRange { index, vertices },
                    ));
                }
                indices
            }
            None => (0..vertices as u32).collect(),
        };
        let mirrored = world.determinant() < 0.0;
        let triangles: Vec<[u32; 3]> = corners_to_triangles(mode, &indices)
            .filter(|&[a, b, c]| a != b && b != c && c != a)
            .map(|[a, b, c]| if mirrored { [a, c, b] } else { [a, b, c] })
            .collect();

        let place = |points: &[Vec3]| -> Result<Vec<Vec3>, GltfError> {
            points
                .iter()
                .enumerate()
                .map(|(vertex, &p)| {
                    let q = world.transform_point3(p);
                    q.is_finite()
                        .then_some(q)
                        .ok_or(GltfError::NonFinitePosition { vertex })
                })
                .collect()
        };
        let contracted = match primitive
            .morph_targets()
            .next()
            .and_then(|target| target.positions())
        {
            Some(accessor) => {
                let target_at = format!("{at}.targets[0].POSITION (accessor {})", accessor.index());
                let displacements = self.vec3s(&accessor).map_err(|e| fail(&target_at, e))?;
                if displacements.len() != vertices {
                    let error = GltfError::MorphTargetLength {
                        displacements: displacements.len(),
                        vertices,
                    };
                    return Err(fail(target_at, error));
                }
                let moved: Vec<Vec3> = positions
                    .iter()
                    .zip(&displacements)
                    .map(|(&p, &d)| p + d)
                    .collect();
                Some(place(&moved).map_err(|e| fail(&target_at, e))?)
            }
            None => None,
        };
        let positions = place(&positions).map_err(|e| fail(&positions_at, e))?;
        if triangles.is_empty() {
            return Ok(None);
        }
        Ok(Some(ImportedObject::new(
            name,
            Mesh {
                positions,
                triangles,
            },
            contracted,
        )))
    }

    fn vec3s(&self, accessor: &Accessor) -> Result<Vec<Vec3>, GltfError> {
        if accessor.data_type() != DataType::F32 || accessor.dimensions() != Dimensions::Vec3 {
            return Err(wrong_type("FLOAT VEC3", accessor));
        }
        read(&self.buffers, accessor, 12, Vec3::ZERO, |b| {
            Vec3::new(f32_at(b, 0), f32_at(b, 4), f32_at(b, 8))
        })
    }

    fn indices(&self, accessor: &Accessor) -> Result<Vec<u32>, GltfError> {
        if accessor.dimensions() != Dimensions::Scalar {
            return Err(wrong_type("SCALAR unsigned integer", accessor));
        }
        match accessor.data_type() {
            DataType::U8 => read(&self.buffers, accessor, 1, 0, |b| b[0] as u32),
            DataType::U16 => read(&self.buffers, accessor, 2, 0, |b| {
                u16::from_le_bytes([b[0], b[1]]) as u32
            }),
            DataType::U32 => read(&self.buffers, accessor, 4, 0, |b| {
                u32::from_le_bytes([b[0], b[1], b[2], b[3]])
            }),
            _ => Err(wrong_type("SCALAR unsigned integer", accessor)),
        }
    }
}

fn wrong_type(expected: &'static str, accessor: &Accessor) -> GltfError {
    let component = match accessor.data_type() {
        DataType::I8 => "BYTE",
        DataType::U8 => "UNSIGNED_BYTE",
        DataType::I16 => "SHORT",
        DataType::U16 => "UNSIGNED_SHORT",
        DataType::U32 => "UNSIGNED_INT",
        DataType::F32 => "FLOAT",
    };
    let dimensions = match accessor.dimensions() {
        Dimensions::Scalar => "SCALAR",
        Dimensions::Vec2 => "VEC2",
        Dimensions::Vec3 => "VEC3",
        Dimensions::Vec4 => "VEC4",
        Dimensions::Mat2 => "MAT2",
        Dimensions::Mat3 => "MAT3",
        Dimensions::Mat4 => "MAT4",
    };
    GltfError::WrongAccessorType {
        expected,
        found: format!("{component} {dimensions}"),
    }
}

fn corners_to_triangles(mode: Mode, indices: &[u32]) -> Box<dyn Iterator<Item = [u32; 3]> + '_> {
    match mode {
        Mode::TriangleStrip => Box::new(indices.windows(3).enumerate().map(|(i, w)| {
            // Every other strip triangle is listed clockwise; flip it back.
            if i % 2 == 0 {
                [w[0], w[1], w[2]]
            } else {
                [w[1], w[0], w[2]]
            }
        })),
        Mode::TriangleFan => Box::new(
            indices
                .windows(2)
                .skip(1)
                .map(move |w| [indices[0], w[0], w[1]]),
        ),
        _ => Box::new(indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]])),
    }
}

fn f32_at(bytes: &[u8], at: usize) -> f32 {
    f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}

/// Reads an accessor's elements of `size` bytes each: from its buffer view (zeros without
/// one), then its sparse substitutions. Every range is checked before it is sliced.
fn read<T: Copy>(
    buffers: &[Cow<[u8]>],
    accessor: &Accessor,
    size: usize,
    zero: T,
    decode: impl Fn(&[u8]) -> T,
) -> Result<Vec<T>, GltfError> {
    let count = accessor.count();
    if count > MAX_VERTICES {
        return Err(GltfError::TooManyVertices { count });
    }
    let mut elements = match accessor.view() {
        Some(view) => {
            let data = view_bytes(buffers, &view)?;
            let stride = view.stride().unwrap_or(size).max(size);
            if count > 0 {
                let end = (count - 1)
                    .checked_mul(stride)
                    .and_then(|n| n.checked_add(accessor.offset()))
                    .and_then(|n| n.checked_add(size))
                    .unwrap_or(usize::MAX);
                if end > data.len() {
                    return Err(GltfError::OutOfBounds {
                        end,
                        length: data.len(),
                    });
                }
            }
            (0..count)
                .map(|i| decode(&data[accessor.offset() + i * stride..][..size]))
                .collect()
        }
        None => vec![zero; count],
    };
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count();
        let indices = sparse.indices();
        let index_size = match indices.index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let index_bytes = packed(
            view_bytes(buffers, &indices.view())?,
            indices.offset(),
            n,
            index_size,
        )?;
        let values = sparse.values();
        let value_bytes = packed(
            view_bytes(buffers, &values.view())?,
            values.offset(),
            n,
            size,
        )?;
        for (index, value) in index_bytes
            .chunks_exact(index_size)
            .zip(value_bytes.chunks_exact(size))
        {
            let index = index.iter().rev().fold(0u32, |acc, &b| acc << 8 | b as u32);
            let slot = elements
                .get_mut(index as usize)
                .ok_or(GltfError::SparseIndexOutOfRange { index, count })?;
            *slot = decode(value);
        }
    }
    Ok(elements)
}

/// `n` tightly packed elements of `size` bytes from `offset` in `data`.
fn packed(data: &[u8], offset: usize, n: usize, size: usize) -> Result<&[u8], GltfError> {
    let end = n
        .checked_mul(size)
        .and_then(|len| len.checked_add(offset))
        .unwrap_or(usize::MAX);
    data.get(offset..end).ok_or(GltfError::OutOfBounds {
        end,
        length: data.len(),
    })
}

fn view_bytes<'a>(
    buffers: &'a [Cow<[u8]>],
    view: &gltf::buffer::View,
) -> Result<&'a [u8], GltfError> {
    let buffer = &buffers[view.buffer().index()];
    let end = view.offset().saturating_add(view.length());
    buffer
        .get(view.offset()..end)
        .ok_or(GltfError::OutOfBounds {
            end,
            length: buffer.len(),
        })
}
