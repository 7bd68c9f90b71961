//! The Myomorph model format: muscles, bones and an optional hinge, in JSON, parsed and validated
//! into a [`Model`].
//!
//! Loading checks everything before anything is built: a wrong or missing field, a number out of
//! range, a negative size or a degenerate axis is a [`ModelError`] that names its JSON path
//! (`muscles[2].belly.width: must be > 0, got -3`); JSON syntax errors give line and column. The
//! format is documented in the README and described by
//! `schema/myomorph-model.schema.json`; every built-in preset (`presets`) is a file in it.
//!
//! A validated model is in SI units (metres, radians, newtons), whatever `units` the file used.

mod notes;
mod parse;
mod path;
mod reader;
mod shape;

use glam::{DQuat, DVec3, Vec3};

use crate::force::ForceParams;
use crate::mesh::Mesh;

pub use notes::{Notes, PartNotes};
pub use path::{Attachment, FixedEnd, MusclePath, Tendons};
pub use shape::{
    check_muscle_mesh, Bellies, BellySize, Cylinder, Ellipsoid, MeshError, MeshMuscle, MuscleShape,
};

/// The only value the `format` field may take.
pub const FORMAT: &str = "myomorph";
/// The format version this code reads and writes.
pub const VERSION: u64 = 1;

/// A validated model, in SI units: its muscles, its bones and the hinge that may turn them.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The model's name; empty where the file gives none.
    pub name: String,
    /// The muscles in file order, at least one.
    pub muscles: Vec<Muscle>,
    /// The bones in file order; there may be none.
    pub bones: Vec<Bone>,
    /// The hinge, where the model has one.
    pub hinge: Option<Hinge>,
}

/// One muscle: its name and colour, its shape, and how it contracts and pulls.
#[derive(Clone, Debug, PartialEq)]
pub struct Muscle {
    /// The muscle's name, unique among the model's muscles.
    pub name: String,
    /// Linear RGB in [0, 1].
    pub colour: Vec3,
    /// Its kind and relaxed geometry.
    pub shape: MuscleShape,
    /// How it contracts, beyond what its kind decides.
    pub contraction: ContractionParams,
    /// Its force parameters.
    pub force: ForceParams,
    /// What it is called and does, by language.
    pub notes: Notes,
}

/// How a muscle contracts, beyond what its kind decides.
#[derive(Clone, Debug, PartialEq)]
pub struct ContractionParams {
    /// Largest isotonic shortening of the belly, as a fraction of its relaxed length; used where
    /// no hinge decides the length.
    pub max_shortening: f64,
    /// The isometric bulge control k in r = (1 − t + k·t)·r_n.
    pub bulge: f64,
}

impl Default for ContractionParams {
    fn default() -> Self {
        ContractionParams {
            max_shortening: 0.3,
            bulge: 1.5,
        }
    }
}

/// A rigid bone: a round tube from `from` to `to` whose radius follows `profile`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bone {
    /// The bone's name, unique among the model's bones: hinges and attachments name it.
    pub name: String,
    /// Linear RGB in [0, 1].
    pub colour: Vec3,
    /// One end of the bone's axis, metres.
    pub from: DVec3,
    /// The other end of the axis, metres.
    pub to: DVec3,
    /// Radius before `profile` scales it, metres.
    pub radius: f64,
    /// Relative radius at evenly spaced stations from `from` to `to`.
    pub profile: Vec<f64>,
    /// What it is called, by language.
    pub notes: Notes,
}

/// A hinge that turns some bones, and every attachment on them, about an axis. An isotonic
/// contraction of degree d turns it to d·max_angle; an isometric one holds it at `hold_angle`.
#[derive(Clone, Debug, PartialEq)]
pub struct Hinge {
    /// What the joint is called (`"elbow"`); `"hinge"` where the model does not say.
    pub name: String,
    /// A point on the hinge's axis, metres.
    pub pivot: DVec3,
    /// Unit axis; positive angles turn by the right-hand rule.
    pub axis: DVec3,
    /// Names of the bones the hinge turns.
    pub bones: Vec<String>,
    /// The angle a full isotonic contraction turns it to, radians, in (0, π].
    pub max_angle: f64,
    /// Where an isometric contraction holds the hinge, in [0, max_angle].
    pub hold_angle: f64,
}

impl Hinge {
    /// The hinge's angle at degree or tension `amount` of a contraction of kind `kind`.
    pub fn angle(&self, kind: crate::contraction::ContractionKind, amount: f64) -> f64 {
        match kind {
            crate::contraction::ContractionKind::Isotonic => amount * self.max_angle,
            crate::contraction::ContractionKind::Isometric => self.hold_angle,
        }
    }

    /// `point` turned about the hinge's axis by `angle` radians.
    pub fn rotate(&self, point: DVec3, angle: f64) -> DVec3 {
        self.pivot + DQuat::from_axis_angle(self.axis, angle) * (point - self.pivot)
    }
}

/// Why a model file could not be loaded.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// The file is bigger than [`MAX_MODEL_BYTES`](crate::MAX_MODEL_BYTES).
    TooLarge {
        /// The file's size.
        bytes: usize,
        /// The most bytes a model may have.
        limit: usize,
    },
    /// The text is not JSON.
    Syntax {
        /// The line of the error, from 1.
        line: usize,
        /// The column of the error, from 1.
        column: usize,
        /// The JSON parser's message, without its position.
        message: String,
    },
    /// The JSON is not a valid model: `path` names the field (`muscles[2].belly.width`).
    Invalid {
        /// The field's JSON path.
        path: String,
        /// What is wrong with it (`must be > 0, got -3`).
        message: String,
    },
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::TooLarge { bytes, limit } => {
                write!(
                    f,
                    "the file is {bytes} bytes; a model may be at most {limit} bytes"
                )
            }
            ModelError::Syntax {
                line,
                column,
                message,
            } => write!(f, "line {line}, column {column}: {message}"),
            ModelError::Invalid { path, message } => write!(f, "{path}: {message}"),
        }
    }
}

impl std::error::Error for ModelError {}

impl Muscle {
    /// A muscle of kind `mesh` from an uploaded mesh (OBJ or glTF, parsed elsewhere), contracted
    /// along `axis` or its principal axis, with default contraction and force parameters.
    pub fn from_mesh(name: &str, mesh: Mesh, axis: Option<Vec3>) -> Result<Muscle, MeshError> {
        Ok(Muscle::with_shape(
            name,
            MuscleShape::Mesh(MeshMuscle::new(mesh, axis)?),
        ))
    }

    /// A morph-only muscle from a relaxed and a contracted mesh: every frame is a blend.
    pub fn from_mesh_pair(
        name: &str,
        relaxed: Mesh,
        contracted: Mesh,
    ) -> Result<Muscle, MeshError> {
        Ok(Muscle::with_shape(
            name,
            MuscleShape::Mesh(MeshMuscle::pair(relaxed, contracted)?),
        ))
    }

    fn with_shape(name: &str, shape: MuscleShape) -> Muscle {
        Muscle {
            name: name.to_string(),
            colour: Vec3::new(0.58, 0.08, 0.07),
            shape,
            contraction: ContractionParams::default(),
            force: ForceParams::default(),
            notes: Notes::new(),
        }
    }
}

impl Model {
    /// A model of the given muscles alone, without bones or hinge: for uploaded meshes.
    pub fn from_muscles(name: &str, muscles: Vec<Muscle>) -> Model {
        Model {
            name: name.to_string(),
            muscles,
            bones: Vec::new(),
            hinge: None,
        }
    }

    /// Parses and validates a model file.
    pub fn from_json(text: &str) -> Result<Model, ModelError> {
        parse::model(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"{
        "format": "myomorph", "version": 1,
        "muscles": [
            { "name": "a", "kind": "ellipsoid", "origin": [0, 0, 0], "insertion": [0.1, 0, 0],
              "belly": { "width": 0.02, "thickness": 0.01 } },
            { "name": "b", "kind": "ellipsoid", "origin": [0, 0, 0], "insertion": [0.1, 0, 0],
              "belly": { "width": 0.02, "thickness": 0.01 } },
            { "name": "c", "kind": "ellipsoid", "origin": [0, 0, 0], "insertion": [0.1, 0, 0],
              "belly": { "width": 0.02, "thickness": 0.01 } }
        ]
    }"#;

    /// The minimal model with `from` replaced by `to`, which must occur in it.
    fn edited(from: &str, to: &str) -> String {
        let i = MINIMAL
            .rfind(from)
            .unwrap_or_else(|| panic!("{from:?} is not in the model"));
        format!("{}{to}{}", &MINIMAL[..i], &MINIMAL[i + from.len()..])
    }

    fn error_of(text: &str) -> String {
        match Model::from_json(text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn minimal_model_loads_with_defaults() {
        let model = Model::from_json(MINIMAL).unwrap();
        assert_eq!(model.muscles.len(), 3);
        assert_eq!(
            model.muscles[0].contraction,
            ContractionParams {
                max_shortening: 0.3,
                bulge: 1.5
            }
        );
        assert!(model.hinge.is_none() && model.bones.is_empty());
    }

    #[test]
    fn a_negative_size_is_named_by_its_json_path() {
        let text = edited(r#""width": 0.02"#, r#""width": -3"#);
        assert_eq!(
            error_of(&text),
            "muscles[2].belly.width: must be > 0, got -3"
        );
    }

    #[test]
    fn missing_unknown_and_mistyped_fields_are_named() {
        assert_eq!(
            error_of(&edited(r#", "thickness": 0.01"#, "")),
            "muscles[2].belly.thickness: missing"
        );
        let unknown = error_of(&edited(
            r#""thickness": 0.01"#,
            r#""thickness": 0.01, "thicknes": 2"#,
        ));
        assert!(
            unknown.starts_with("muscles[2].belly.thicknes: unknown field"),
            "{unknown}"
        );
        assert_eq!(
            error_of(&edited(r#""kind": "ellipsoid""#, r#""kind": "blob""#)),
            r#"muscles[2].kind: must be "ellipsoid", "bellies", "cylinder" or "mesh", got "blob""#
        );
        assert_eq!(
            error_of(&edited(
                r#""insertion": [0.1, 0, 0]"#,
                r#""insertion": [0.1, 0]"#
            )),
            "muscles[2].insertion: expected 3 numbers, got 2"
        );
        assert_eq!(
            error_of(&edited(r#""name": "c""#, r#""name": 7"#)),
            "muscles[2].name: expected a string, got 7"
        );
        assert_eq!(
            error_of(&edited(r#""name": "c""#, r#""name": "a""#)),
            r#"muscles[2].name: "a" is already the name of an earlier entry"#
        );
        assert_eq!(
            error_of(&MINIMAL.replace(r#""version": 1"#, r#""version": 2"#)),
            "version: this reader knows version 1 only, got 2"
        );
    }

    #[test]
    fn non_finite_numbers_and_degenerate_axes_are_errors() {
        for (bad, at) in [("1e999", "number out of range"), ("NaN", "expected value")] {
            let e = Model::from_json(&edited(r#""width": 0.02"#, &format!(r#""width": {bad}"#)))
                .unwrap_err();
            assert!(
                matches!(&e, ModelError::Syntax { line: 9, message, .. } if message == at),
                "{bad}: {e:?}"
            );
        }
        assert_eq!(
            error_of(&edited(
                r#""insertion": [0.1, 0, 0]"#,
                r#""insertion": [0, 0, 0]"#
            )),
            "muscles[2].insertion: coincides with the origin: the muscle has no axis"
        );
        let along = error_of(&edited(
            r#""thickness": 0.01"#,
            r#""thickness": 0.01, "width_axis": [2, 0, 0]"#,
        ));
        assert!(
            along.starts_with("muscles[2].belly.width_axis: runs along the muscle's axis"),
            "{along}"
        );
        assert_eq!(
            error_of(&edited(
                r#""thickness": 0.01"#,
                r#""thickness": 0.01, "width_axis": [0, 0, 0]"#
            )),
            "muscles[2].belly.width_axis: a direction must not be the zero vector"
        );
        let tendons = error_of(&edited(
            r#""thickness": 0.01 }"#,
            r#""thickness": 0.01 }, "tendons": { "origin": 0.06, "insertion": 0.05 }"#,
        ));
        assert!(
            tendons
                .starts_with("muscles[2].tendons: the tendons (0.1100 m together) leave no room"),
            "{tendons}"
        );
    }

    #[test]
    fn wrap_cylinders_load_and_misplaced_ones_are_named() {
        let wrap = |cylinder: &str| {
            edited(
                r#""kind": "ellipsoid", "origin": [0, 0, 0], "insertion": [0.1, 0, 0],
              "belly": { "width": 0.02, "thickness": 0.01 } }
        ]"#,
                &format!(
                    r#""kind": "cylinder", "origin": [0, 0, 0], "insertion": [0.1, 0, 0],
              "belly": {{ "width": 0.02, "thickness": 0.01 }}, "wrap": {cylinder} }}
        ]"#
                ),
            )
        };
        let model = Model::from_json(&wrap(
            r#"{ "centre": [0.05, -0.01, 0], "axis": [0, 0, 2], "radius": 0.005 }"#,
        ))
        .unwrap();
        let MuscleShape::Cylinder(c) = &model.muscles[2].shape else {
            panic!("not a cylinder")
        };
        let w = c.path.wrap.unwrap();
        assert_eq!(
            (w.centre, w.axis, w.radius),
            (DVec3::new(0.05, -0.01, 0.0), DVec3::Z, 0.005)
        );
        assert_eq!(
            error_of(&wrap(r#"{ "centre": [0.1, 0.005, 0], "axis": [0, 0, 1], "radius": 0.01 }"#)),
            "muscles[2].wrap: the insertion lies inside the cylinder (0.0050 m from its axis, radius 0.0100 m)"
        );
        assert_eq!(
            error_of(&wrap(
                r#"{ "centre": [0, 0, 0], "axis": [0, 0, 0], "radius": 0.01 }"#
            )),
            "muscles[2].wrap.axis: a direction must not be the zero vector"
        );
        assert!(
            error_of(&wrap(r#"{ "centre": [0, 0, 0], "axis": [0, 0, 1] }"#))
                .starts_with("muscles[2].wrap.radius: missing")
        );
        assert_eq!(
            error_of(&edited(
                r#""belly": { "width": 0.02, "thickness": 0.01 } }
        ]"#,
                r#""belly": { "width": 0.02, "thickness": 0.01 }, "wrap": { "centre": [0, 1, 0], "axis": [0, 0, 1], "radius": 0.1 } }
        ]"#
            )),
            "muscles[2].wrap: an ellipsoid muscle cannot wrap: its belly lies on the straight line between its ends"
        );
    }

    #[test]
    fn syntax_errors_give_line_and_column() {
        let text = "{\n  \"format\": \"myomorph\",\n  \"version\": 1,\n  \"muscles\": [,]\n}";
        let e = Model::from_json(text).unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::Syntax {
                    line: 4,
                    column: 15,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().starts_with("line 4, column 15: "), "{e}");
    }

    #[test]
    fn oversized_files_are_refused_before_parsing() {
        let text = " ".repeat(crate::limits::MAX_MODEL_BYTES + 1);
        assert_eq!(
            Model::from_json(&text),
            Err(ModelError::TooLarge {
                bytes: crate::limits::MAX_MODEL_BYTES + 1,
                limit: crate::limits::MAX_MODEL_BYTES
            })
        );
    }

    #[test]
    fn units_convert_to_si() {
        let text = MINIMAL
            .replacen(
                r#""version": 1,"#,
                r#""version": 1, "units": { "length": "cm", "angle": "deg" },"#,
                1,
            )
            .replace(r#"[0.1, 0, 0]"#, "[10, 0, 0]")
            .replace(
                r#""width": 0.02, "thickness": 0.01"#,
                r#""width": 2, "thickness": 1"#,
            )
            .replacen(
                r#""thickness": 1 }"#,
                r#""thickness": 1 }, "force": { "pennation": 30, "optimal_fibre_length": 8 }"#,
                1,
            );
        let model = Model::from_json(&text).unwrap();
        let MuscleShape::Ellipsoid(shape) = &model.muscles[0].shape else {
            panic!("not an ellipsoid")
        };
        assert!(
            (shape.path.insertion.point.x - 0.1).abs() < 1e-12,
            "insertion {}",
            shape.path.insertion.point
        );
        assert!(
            (shape.belly.width - 0.02).abs() < 1e-12,
            "width {}",
            shape.belly.width
        );
        let force = &model.muscles[0].force;
        assert!(
            (force.pennation - std::f64::consts::PI / 6.0).abs() < 1e-12,
            "pennation {}",
            force.pennation
        );
        assert!(
            (force.optimal_fibre_length - 0.08).abs() < 1e-12
                && (force.relaxed_fibre_length - 0.08).abs() < 1e-12
        );
    }

    #[test]
    fn a_tendon_slack_length_covers_the_drawn_tendons_and_replaces_the_relaxed_fibre_length() {
        let with_force = |force: &str| {
            edited(
                r#""thickness": 0.01 } }
        ]"#,
                &format!(
                    r#""thickness": 0.01 }}, "tendons": {{ "origin": 0.01, "insertion": 0.02 }}, "force": {force} }}
        ]"#
                ),
            )
        };
        let model = Model::from_json(&with_force(r#"{ "tendon_slack_length": 0.05 }"#)).unwrap();
        assert_eq!(model.muscles[2].force.tendon_slack_length, Some(0.05));
        assert_eq!(
            error_of(&with_force(r#"{ "tendon_slack_length": 0.02 }"#)),
            "muscles[2].force.tendon_slack_length: the drawn tendons are 0.0300 m together, longer than the tendon (0.0200 m)"
        );
        assert!(error_of(&with_force(
            r#"{ "tendon_slack_length": 0.05, "relaxed_fibre_length": 0.06 }"#
        ))
        .starts_with("muscles[2].force.tendon_slack_length: give either tendon_slack_length or relaxed_fibre_length"));
        assert_eq!(
            Model::from_json(MINIMAL).unwrap().muscles[0]
                .force
                .tendon_slack_length,
            None
        );
    }

    #[test]
    fn hinge_and_attachments_must_name_existing_bones() {
        let with_bones = |hinge_bone: &str, attached: &str| {
            MINIMAL
                .replacen(
                    r#""version": 1,"#,
                    &format!(
                        r#""version": 1, "bones": [{{ "name": "ulna", "from": [0, 0, 0], "to": [0.2, 0, 0], "radius": 0.01 }}],
                        "hinge": {{ "pivot": [0, 0, 0], "axis": [0, 0, 1], "bones": ["{hinge_bone}"], "max_angle": 2 }},"#
                    ),
                    1,
                )
                .replacen(r#""insertion": [0.1, 0, 0]"#, &format!(r#""insertion": {{ "point": [0.1, 0, 0], "bone": "{attached}" }}"#), 1)
        };
        let hinged = Model::from_json(&with_bones("ulna", "ulna")).unwrap();
        assert_eq!(hinged.hinge.unwrap().name, "hinge", "an unnamed hinge");
        let named = with_bones("ulna", "ulna").replace(r#""pivot""#, r#""name": "knee", "pivot""#);
        assert_eq!(
            Model::from_json(&named).unwrap().hinge.unwrap().name,
            "knee"
        );
        let held = with_bones("ulna", "ulna").replace(
            r#""max_angle": 2 }"#,
            r#""max_angle": 2, "hold_angle": 2.5 }"#,
        );
        assert_eq!(
            error_of(&held),
            "hinge.hold_angle: must be in [0, max_angle = 2], got 2.5"
        );
        assert_eq!(
            error_of(&with_bones("radius", "ulna")),
            r#"hinge.bones[0]: no bone named "radius" (bones: ulna)"#
        );
        assert_eq!(
            error_of(&with_bones("ulna", "femur")),
            r#"muscles[0].insertion.bone: no bone named "femur" (bones: ulna)"#
        );
    }
}
