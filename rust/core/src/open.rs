//! Opening a model: a built-in preset, a Myomorph model file, or mesh files (OBJ, glTF, GLB)
//! whose closed objects become `mesh` muscles. Nothing here draws or poses; the session shows
//! what this opens.

use crate::import::{self, import_meshes, Format, ImportError, MeshUnits};
use crate::mesh::Mesh;
use crate::model::{MeshError, MeshMuscle, Model, ModelError, Muscle, MuscleShape};
use crate::presets;
use crate::scene::SceneError;

/// Why a model could not be opened or shown. Each names the file (or preset) and, through the
/// error it carries, the line or JSON path.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// No built-in preset has this id.
    UnknownPreset {
        /// The id asked for.
        id: String,
    },
    /// A built-in preset does not load: a bug in the preset.
    Preset {
        /// The preset's id.
        id: String,
        /// Why it does not load.
        error: ModelError,
    },
    /// A Myomorph model file that is not UTF-8 text.
    NotText {
        /// The file's name.
        file: String,
        /// Where the first byte that is not UTF-8 is.
        error: std::str::Utf8Error,
    },
    /// A Myomorph model file that is not a valid model.
    Model {
        /// The file's name.
        file: String,
        /// What is wrong, and where (line and column, or JSON path).
        error: ModelError,
    },
    /// A mesh file that could not be read (it names itself and the line or JSON path).
    Import(ImportError),
    /// A closed object of a mesh file that cannot be a muscle.
    Muscle {
        /// The file's name.
        file: String,
        /// The object's name in the file.
        object: String,
        /// Why not.
        error: MeshError,
    },
    /// A contracted shape that cannot be paired with the relaxed mesh.
    Contracted {
        /// The contracted shape's file name.
        file: String,
        /// Why not.
        error: MeshError,
    },
    /// A contracted shape given to a model that is not one closed mesh.
    NotOneMesh {
        /// The contracted shape's file name.
        file: String,
    },
    /// The model opened but cannot be posed at the current parameters.
    Scene(SceneError),
    /// A model file whose model is larger than the camera can frame.
    TooLarge {
        /// The file's name.
        file: String,
        /// About how far across the model is (m): its bounding sphere's diameter.
        across: f64,
        /// The most the camera frames (m).
        most: f64,
        /// The unit a mesh file's coordinates were read in; `None` for a Myomorph model.
        units: Option<MeshUnits>,
    },
}

/// A length in metres as a message gives it: whole metres, or two significant digits and an
/// exponent beyond a million.
fn metres(m: f64) -> String {
    match m < 1e6 {
        true => format!("{m:.0} m"),
        false => format!("{m:.1e} m"),
    }
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::UnknownPreset { id } => write!(
                f,
                "unknown preset \"{id}\"; the presets are {}",
                presets::PRESET_IDS.join(", ")
            ),
            LoadError::Preset { id, error } => write!(f, "preset {id}: {error}"),
            LoadError::NotText { file, error } => write!(f, "{file}: not UTF-8 text ({error})"),
            LoadError::Model { file, error } => write!(f, "{file}: {error}"),
            LoadError::Import(error) => error.fmt(f),
            LoadError::Muscle {
                file,
                object,
                error,
            } => write!(f, "{file}, object \"{object}\": {error}"),
            LoadError::Contracted { file, error } => write!(f, "{file}: {error}"),
            LoadError::NotOneMesh { file } => write!(
                f,
                "{file}: a contracted shape can only be given to a model opened from a file with one closed mesh"
            ),
            LoadError::Scene(error) => error.fmt(f),
            LoadError::TooLarge {
                file,
                across,
                most,
                units,
            } => {
                let (across, most) = (metres(*across), metres(*most));
                write!(f, "{file}: the model is about {across} across, more than the {most} the camera can frame")?;
                match units {
                    Some(MeshUnits::Metres) => write!(f, " (its coordinates were read in metres; if they are in centimetres or millimetres, choose that unit)"),
                    Some(MeshUnits::Centimetres) => write!(f, " (its coordinates were read in centimetres; if they are in millimetres, choose that unit)"),
                    Some(MeshUnits::Millimetres) => write!(f, " even read in millimetres"),
                    _ => Ok(()),
                }
            }
        }
    }
}

impl std::error::Error for LoadError {}

impl From<ImportError> for LoadError {
    fn from(e: ImportError) -> LoadError {
        LoadError::Import(e)
    }
}

impl From<SceneError> for LoadError {
    fn from(e: SceneError) -> LoadError {
        LoadError::Scene(e)
    }
}

/// An open mesh of an uploaded file, shown as it is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Surface {
    /// The object's name in the file.
    pub name: String,
    pub mesh: Mesh,
}

/// A model as a file opened it, with what showing it needs besides.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Opened {
    pub model: Model,
    /// Open meshes of an uploaded file, drawn double-sided and never contracted.
    pub surfaces: Vec<Surface>,
    /// The unit a mesh file was read in; `None` for presets and Myomorph models.
    pub units: Option<MeshUnits>,
}

impl Opened {
    fn model(model: Model) -> Opened {
        Opened {
            model,
            surfaces: Vec::new(),
            units: None,
        }
    }
}

/// The built-in preset `id`.
pub(crate) fn preset(id: &str) -> Result<Model, LoadError> {
    let text =
        presets::preset_json(id).ok_or_else(|| LoadError::UnknownPreset { id: id.into() })?;
    Model::from_json(text).map_err(|error| LoadError::Preset {
        id: id.into(),
        error,
    })
}

/// Opens a model file: a Myomorph model (JSON), or meshes (OBJ, glTF, GLB) where each closed
/// object becomes a `mesh` muscle (morphed to its first glTF morph target if it has one) and
/// open ones are shown as surfaces. Mesh coordinates are read in `units` (a Myomorph model says
/// its own).
pub(crate) fn open_file(name: &str, bytes: &[u8], units: MeshUnits) -> Result<Opened, LoadError> {
    let format = import::detect_format(name, bytes);
    if format == Format::MyomorphJson {
        let text = std::str::from_utf8(bytes).map_err(|error| LoadError::NotText {
            file: name.into(),
            error,
        })?;
        let mut model = Model::from_json(text).map_err(|error| LoadError::Model {
            file: name.into(),
            error,
        })?;
        // A model's name is optional; the page names the model it shows, as a mesh file's is named.
        if model.name.trim().is_empty() {
            model.name = file_stem(name).into();
        }
        return Ok(Opened::model(model));
    }
    let mut imported = import_meshes(name, bytes)?;
    let units = units.resolve(format, &imported);
    imported.scale(units.metres().unwrap_or(1.0));
    let mut muscles = Vec::new();
    let mut open = Mesh::default();
    let mut open_objects = Vec::new();
    for object in imported.objects {
        if !object.closed {
            open.append(&object.mesh);
            open_objects.push(Surface {
                name: object.name,
                mesh: object.mesh,
            });
            continue;
        }
        let muscle = match object.contracted {
            Some(contracted) => {
                let target = Mesh {
                    positions: contracted,
                    triangles: object.mesh.triangles.clone(),
                };
                Muscle::from_mesh_pair(&object.name, object.mesh, target)
            }
            None => Muscle::from_mesh(&object.name, object.mesh, None),
        };
        muscles.push(muscle.map_err(|error| LoadError::Muscle {
            file: name.into(),
            object: object.name.clone(),
            error,
        })?);
    }
    // Open groups often close up together (a cube written as six faces): then they are one muscle.
    let mut surfaces = Vec::new();
    if !open_objects.is_empty() {
        match Muscle::from_mesh(file_stem(name), open.welded(), None) {
            Ok(muscle) => muscles.push(muscle),
            Err(_) => surfaces = open_objects,
        }
    }
    Ok(Opened {
        model: Model::from_muscles(file_stem(name), muscles),
        surfaces,
        units: Some(units),
    })
}

/// Gives `current`, a model of one closed mesh read in `units`, a contracted shape from the
/// mesh file `name` (its objects taken together as one mesh, in the same unit), morphed to over
/// the frames.
pub(crate) fn with_contracted(
    current: &Opened,
    name: &str,
    bytes: &[u8],
) -> Result<Opened, LoadError> {
    let relaxed = match current.model.muscles.as_slice() {
        [Muscle {
            shape: MuscleShape::Mesh(MeshMuscle { mesh, .. }),
            ..
        }] if current.surfaces.is_empty() => mesh.clone(),
        _ => return Err(LoadError::NotOneMesh { file: name.into() }),
    };
    let units = current.units.unwrap_or(MeshUnits::Metres);
    let mut imported = import_meshes(name, bytes)?;
    imported.scale(units.metres().unwrap_or(1.0));
    let mut contracted = Mesh::default();
    for object in &imported.objects {
        contracted.append(&object.mesh);
    }
    let muscle_name = &current.model.muscles[0].name;
    let muscle =
        Muscle::from_mesh_pair(muscle_name, relaxed, contracted.welded()).map_err(|error| {
            LoadError::Contracted {
                file: name.into(),
                error,
            }
        })?;
    Ok(Opened {
        model: Model::from_muscles(&current.model.name, vec![muscle]),
        surfaces: Vec::new(),
        units: Some(units),
    })
}

/// A file name without its folder and extension, as a model name.
fn file_stem(name: &str) -> &str {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    base.rsplit_once('.')
        .map_or(base, |(stem, _)| if stem.is_empty() { base } else { stem })
}
