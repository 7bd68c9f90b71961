//! From JSON text to a validated [`Model`]: every field read through a path-tracking [`Node`],
//! every length and angle converted to SI as it is read.

use glam::{DVec3, Vec3};
use serde_json::Value;

use super::notes::{self, Notes};
use super::reader::{Node, Object};
use super::{Bone, ContractionParams, Hinge, Model, ModelError, Muscle, FORMAT, VERSION};
use crate::curve::WrapCylinder;
use crate::force::ForceParams;
use crate::mesh::Mesh;

use super::{
    check_muscle_mesh, Attachment, Bellies, BellySize, Cylinder, Ellipsoid, FixedEnd, MeshMuscle,
    MusclePath, MuscleShape, Tendons,
};

use crate::limits::MAX_MODEL_BYTES;

const MAX_MUSCLES: u64 = 64;
const MAX_BONES: u64 = 64;
const MAX_BELLIES: u64 = 16;
const MAX_PROFILE: usize = 64;
/// An inline mesh is for small shapes; large ones come as OBJ or glTF.
const MAX_INLINE_VERTICES: usize = 200_000;
/// Two points closer than this (m) do not define a direction.
const MIN_SPAN: f64 = 1e-6;

const DEFAULT_MUSCLE_COLOUR: [f64; 3] = [0.58, 0.08, 0.07];
const DEFAULT_TENDON_COLOUR: [f64; 3] = [0.82, 0.78, 0.68];
const DEFAULT_BONE_COLOUR: [f64; 3] = [0.80, 0.76, 0.66];
const DEFAULT_TENDON_RADIUS: f64 = 0.0025;

/// Multipliers from the file's units to SI.
#[derive(Clone, Copy)]
struct Units {
    length: f64,
    angle: f64,
}

pub(super) fn model(text: &str) -> Result<Model, ModelError> {
    if text.len() > MAX_MODEL_BYTES {
        return Err(ModelError::TooLarge {
            bytes: text.len(),
            limit: MAX_MODEL_BYTES,
        });
    }
    let value: Value = serde_json::from_str(text).map_err(|e| {
        let full = e.to_string();
        let message = full
            .rsplit_once(" at line ")
            .map_or(full.as_str(), |(m, _)| m)
            .to_string();
        ModelError::Syntax {
            line: e.line(),
            column: e.column(),
            message,
        }
    })?;
    let root = Node::root(&value);
    let mut top = root.object()?;
    let format = top.required("format")?;
    if format.string()? != FORMAT {
        return Err(format.error(format!("must be \"{FORMAT}\", got {}", format.value)));
    }
    let version = top.required("version")?;
    if version.value.as_u64() != Some(VERSION) {
        return Err(version.error(format!(
            "this reader knows version {VERSION} only, got {}",
            version.value
        )));
    }
    let name = match top.optional("name") {
        Some(n) => n.string()?.to_string(),
        None => String::new(),
    };
    let units = match top.optional("units") {
        Some(n) => units(&n)?,
        None => Units {
            length: 1.0,
            angle: 1.0,
        },
    };
    let bones = match top.optional("bones") {
        Some(n) => list(&n, MAX_BONES, |b| bone(b, units))?,
        None => Vec::new(),
    };
    let bone_names: Vec<&str> = bones.iter().map(|b| b.name.as_str()).collect();
    let muscles_node = top.required("muscles")?;
    let muscles = list(&muscles_node, MAX_MUSCLES, |m| {
        muscle(m, units, &bone_names)
    })?;
    if muscles.is_empty() {
        return Err(muscles_node.error("a model needs at least one muscle"));
    }
    unique_names(&muscles_node, muscles.iter().map(|m| m.name.as_str()))?;
    if let Some(b) = top.optional("bones") {
        unique_names(&b, bones.iter().map(|b| b.name.as_str()))?;
    }
    let hinge = match top.optional("hinge") {
        Some(n) => Some(hinge(&n, units, &bone_names)?),
        None => None,
    };
    top.finish()?;
    Ok(Model {
        name,
        muscles,
        bones,
        hinge,
    })
}

fn units(node: &Node) -> Result<Units, ModelError> {
    let mut o = node.object()?;
    let length = match o.optional("length") {
        None => 1.0,
        Some(n) => match n.string()? {
            "m" => 1.0,
            "cm" => 0.01,
            "mm" => 0.001,
            other => return Err(n.error(format!("must be \"m\", \"cm\" or \"mm\", got {other:?}"))),
        },
    };
    let angle = match o.optional("angle") {
        None => 1.0,
        Some(n) => match n.string()? {
            "rad" => 1.0,
            "deg" => std::f64::consts::PI / 180.0,
            other => return Err(n.error(format!("must be \"rad\" or \"deg\", got {other:?}"))),
        },
    };
    o.finish()?;
    Ok(Units { length, angle })
}

fn list<T>(
    node: &Node,
    max: u64,
    item: impl Fn(&Node) -> Result<T, ModelError>,
) -> Result<Vec<T>, ModelError> {
    let items = node.array()?;
    if items.len() as u64 > max {
        return Err(node.error(format!("at most {max} entries, got {}", items.len())));
    }
    items.iter().map(item).collect()
}

fn unique_names<'a>(node: &Node, names: impl Iterator<Item = &'a str>) -> Result<(), ModelError> {
    let mut seen: Vec<&str> = Vec::new();
    for (i, name) in names.enumerate() {
        if seen.contains(&name) {
            return Err(ModelError::Invalid {
                path: format!("{}[{i}].name", node.path()),
                message: format!("{name:?} is already the name of an earlier entry"),
            });
        }
        seen.push(name);
    }
    Ok(())
}

fn name(o: &mut Object) -> Result<String, ModelError> {
    let n = o.required("name")?;
    let name = n.string()?;
    if name.trim().is_empty() {
        return Err(n.error("must not be empty"));
    }
    Ok(name.to_string())
}

fn colour(o: &mut Object, default: [f64; 3]) -> Result<Vec3, ModelError> {
    let rgb = match o.optional("colour") {
        None => default,
        Some(n) => {
            let rgb = n.numbers::<3>()?;
            if let Some(c) = rgb.iter().find(|c| !(0.0..=1.0).contains(*c)) {
                return Err(n.error(format!("channels are linear RGB in [0, 1], got {c}")));
            }
            rgb
        }
    };
    Ok(Vec3::new(rgb[0] as f32, rgb[1] as f32, rgb[2] as f32))
}

fn point(node: &Node, units: Units) -> Result<DVec3, ModelError> {
    Ok(DVec3::from_array(node.numbers::<3>()?) * units.length)
}

fn direction(node: &Node) -> Result<DVec3, ModelError> {
    let v = DVec3::from_array(node.numbers::<3>()?);
    v.try_normalize()
        .ok_or_else(|| node.error("a direction must not be the zero vector"))
}

fn length(node: &Node, units: Units) -> Result<f64, ModelError> {
    Ok(node.positive()? * units.length)
}

fn profile(node: &Node) -> Result<Vec<f64>, ModelError> {
    let items = node.array()?;
    if items.is_empty() || items.len() > MAX_PROFILE {
        return Err(node.error(format!(
            "needs 1 to {MAX_PROFILE} values, got {}",
            items.len()
        )));
    }
    items.iter().map(|n| n.positive()).collect()
}

/// `[x, y, z]`, or `{"point": [x, y, z], "bone": name}` for a point that a hinged bone carries.
fn attachment(node: &Node, units: Units, bones: &[&str]) -> Result<Attachment, ModelError> {
    if node.value.is_array() {
        return Ok(Attachment {
            point: point(node, units)?,
            bone: None,
        });
    }
    let mut o = node.object()?;
    let p = point(&o.required("point")?, units)?;
    let bone = match o.optional("bone") {
        None => None,
        Some(n) => {
            let b = n.string()?;
            if !bones.contains(&b) {
                return Err(n.error(format!("no bone named {b:?} (bones: {})", bones.join(", "))));
            }
            Some(b.to_string())
        }
    };
    o.finish()?;
    Ok(Attachment { point: p, bone })
}

fn muscle(node: &Node, units: Units, bones: &[&str]) -> Result<Muscle, ModelError> {
    let mut o = node.object()?;
    let name = name(&mut o)?;
    let colour = colour(&mut o, DEFAULT_MUSCLE_COLOUR)?;
    let kind_node = o.required("kind")?;
    let shape = match kind_node.string()? {
        "ellipsoid" => {
            let path = muscle_path(&mut o, units, bones, false)?;
            let belly_node = o.required("belly")?;
            let mut b = belly_node.object()?;
            let belly = belly_size(&mut b, units)?;
            b.finish()?;
            check_belly(&belly_node, &path, &belly)?;
            MuscleShape::Ellipsoid(Ellipsoid { path, belly })
        }
        "bellies" => {
            let path = muscle_path(&mut o, units, bones, true)?;
            let belly_node = o.required("belly")?;
            let mut b = belly_node.object()?;
            let belly = belly_size(&mut b, units)?;
            let count = b.required("count")?.integer(1..=MAX_BELLIES)? as usize;
            let profile = match b.optional("profile") {
                Some(n) => profile(&n)?,
                None => vec![1.0],
            };
            let overlap = match b.optional("overlap") {
                Some(n) => n.number_where(&format!("must be in [1, count = {count}]"), |x| {
                    (1.0..=count as f64).contains(&x)
                })?,
                None => 1.0_f64.max((count as f64).min(1.5)),
            };
            b.finish()?;
            check_belly(&belly_node, &path, &belly)?;
            MuscleShape::Bellies(Bellies {
                path,
                belly,
                count,
                profile,
                overlap,
            })
        }
        "cylinder" => {
            let path = muscle_path(&mut o, units, bones, true)?;
            let belly_node = o.required("belly")?;
            let mut b = belly_node.object()?;
            let belly = belly_size(&mut b, units)?;
            let profile = match b.optional("profile") {
                Some(n) => profile(&n)?,
                None => vec![0.3, 1.0, 0.3],
            };
            b.finish()?;
            check_belly(&belly_node, &path, &belly)?;
            MuscleShape::Cylinder(Cylinder {
                path,
                belly,
                profile,
            })
        }
        "mesh" => {
            let mesh_node = o.required("mesh")?;
            let relaxed = inline_mesh(&mesh_node, units)?;
            let axis = match o.optional("axis") {
                Some(n) => Some(direction(&n)?),
                None => None,
            };
            let contracted = match o.optional("contracted") {
                Some(n) => Some(inline_mesh(&n, units)?),
                None => None,
            };
            MuscleShape::Mesh(MeshMuscle {
                mesh: relaxed,
                axis,
                contracted,
            })
        }
        other => {
            return Err(kind_node.error(format!(
                "must be \"ellipsoid\", \"bellies\", \"cylinder\" or \"mesh\", got {other:?}"
            )))
        }
    };
    let contraction = match o.optional("contraction") {
        Some(n) => contraction(&n)?,
        None => ContractionParams::default(),
    };
    let force = match o.optional("force") {
        Some(n) => force(&n, units, shape.path())?,
        None => ForceParams::default(),
    };
    let notes = optional_notes(&mut o)?;
    o.finish()?;
    Ok(Muscle {
        name,
        colour,
        shape,
        contraction,
        force,
        notes,
    })
}

/// The attachments, optional Bézier controls, fixed end and tendons of a path-based muscle.
fn muscle_path(
    o: &mut Object,
    units: Units,
    bones: &[&str],
    curved: bool,
) -> Result<MusclePath, ModelError> {
    let origin = attachment(&o.required("origin")?, units, bones)?;
    let insertion_node = o.required("insertion")?;
    let insertion = attachment(&insertion_node, units, bones)?;
    if origin.point.distance(insertion.point) < MIN_SPAN {
        return Err(insertion_node.error("coincides with the origin: the muscle has no axis"));
    }
    let controls = if curved {
        match o.optional("controls") {
            None => None,
            Some(n) => {
                let items = n.array()?;
                if items.len() != 2 {
                    return Err(n.error(format!(
                        "a cubic Bézier has 2 control points, got {}",
                        items.len()
                    )));
                }
                Some([
                    attachment(&items[0], units, bones)?,
                    attachment(&items[1], units, bones)?,
                ])
            }
        }
    } else {
        None
    };
    let fixed_end = match o.optional("fixed_end") {
        None => FixedEnd::Origin,
        Some(n) => match n.string()? {
            "origin" => FixedEnd::Origin,
            "insertion" => FixedEnd::Insertion,
            other => {
                return Err(n.error(format!(
                    "must be \"origin\" or \"insertion\", got {other:?}"
                )))
            }
        },
    };
    let wrap = match o.optional("wrap") {
        None => None,
        Some(n) if !curved => return Err(n.error(
            "an ellipsoid muscle cannot wrap: its belly lies on the straight line between its ends",
        )),
        Some(n) => {
            let wrap = wrap_cylinder(&n, units)?;
            for (end, at) in [("origin", &origin), ("insertion", &insertion)] {
                let distance = wrap.distance(at.point);
                if distance < wrap.radius {
                    return Err(n.error(format!(
                        "the {end} lies inside the cylinder ({distance:.4} m from its axis, radius {:.4} m)",
                        wrap.radius
                    )));
                }
            }
            Some(wrap)
        }
    };
    let tendons = match o.optional("tendons") {
        None => Tendons {
            origin_length: 0.0,
            insertion_length: 0.0,
            radius: DEFAULT_TENDON_RADIUS,
            colour: to_vec3(DEFAULT_TENDON_COLOUR),
        },
        Some(n) => {
            let mut t = n.object()?;
            let origin_length =
                t.optional("origin").map_or(Ok(0.0), |n| n.non_negative())? * units.length;
            let insertion_length = t
                .optional("insertion")
                .map_or(Ok(0.0), |n| n.non_negative())?
                * units.length;
            let radius = match t.optional("radius") {
                Some(n) => length(&n, units)?,
                None => DEFAULT_TENDON_RADIUS,
            };
            let colour = colour(&mut t, DEFAULT_TENDON_COLOUR)?;
            t.finish()?;
            let tendons = Tendons {
                origin_length,
                insertion_length,
                radius,
                colour,
            };
            let path = MusclePath {
                origin: origin.clone(),
                insertion: insertion.clone(),
                controls: controls.clone(),
                fixed_end,
                tendons: tendons.clone(),
                wrap,
            };
            let total = path.relaxed().length();
            if path.tendon_total() >= total {
                return Err(n.error(format!(
                    "the tendons ({:.4} m together) leave no room for the belly on a {total:.4} m path",
                    path.tendon_total()
                )));
            }
            tendons
        }
    };
    Ok(MusclePath {
        origin,
        insertion,
        controls,
        fixed_end,
        tendons,
        wrap,
    })
}

fn wrap_cylinder(node: &Node, units: Units) -> Result<WrapCylinder, ModelError> {
    let mut o = node.object()?;
    let centre = point(&o.required("centre")?, units)?;
    let axis = direction(&o.required("axis")?)?;
    let radius = length(&o.required("radius")?, units)?;
    o.finish()?;
    Ok(WrapCylinder {
        centre,
        axis,
        radius,
    })
}

fn to_vec3(c: [f64; 3]) -> Vec3 {
    Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32)
}

fn belly_size(b: &mut Object, units: Units) -> Result<BellySize, ModelError> {
    let width = length(&b.required("width")?, units)?;
    let thickness = length(&b.required("thickness")?, units)?;
    let width_axis = match b.optional("width_axis") {
        Some(n) => direction(&n)?,
        None => DVec3::Y,
    };
    Ok(BellySize {
        width,
        thickness,
        width_axis,
    })
}

/// The width must be measurable across the muscle: its axis may not run along the chord.
fn check_belly(node: &Node, path: &MusclePath, belly: &BellySize) -> Result<(), ModelError> {
    let chord = (path.insertion.point - path.origin.point).normalize();
    if belly.width_axis.cross(chord).length() < 1e-3 {
        return Err(ModelError::Invalid {
            path: format!("{}.width_axis", node.path()),
            message: format!(
                "runs along the muscle's axis ({:.3}, {:.3}, {:.3}), so the width has no direction; give another",
                chord.x, chord.y, chord.z
            ),
        });
    }
    Ok(())
}

fn contraction(node: &Node) -> Result<ContractionParams, ModelError> {
    let mut o = node.object()?;
    let defaults = ContractionParams::default();
    let max_shortening = match o.optional("max_shortening") {
        Some(n) => n.number_where("must be in [0, 0.9]", |x| (0.0..=0.9).contains(&x))?,
        None => defaults.max_shortening,
    };
    let bulge = match o.optional("k") {
        Some(n) => n.number_where("must be in (0, 10]", |x| x > 0.0 && x <= 10.0)?,
        None => defaults.bulge,
    };
    o.finish()?;
    Ok(ContractionParams {
        max_shortening,
        bulge,
    })
}

/// A muscle's `force`; a tendon slack length must cover the tendons `path` draws, the rest of
/// it being tendon the model does not draw.
fn force(node: &Node, units: Units, path: Option<&MusclePath>) -> Result<ForceParams, ModelError> {
    let mut o = node.object()?;
    let d = ForceParams::default();
    let max_force = o
        .optional("max_force")
        .map_or(Ok(d.max_force), |n| n.non_negative())?;
    let optimal_fibre_length = o
        .optional("optimal_fibre_length")
        .map_or(Ok(d.optimal_fibre_length), |n| length(&n, units))?;
    let pennation = match o.optional("pennation") {
        Some(n) => {
            let limit = 1.4 / units.angle;
            n.number_where("must be from 0 to 80°", |x| (0.0..=limit).contains(&x))? * units.angle
        }
        None => d.pennation,
    };
    let relaxed = o.optional("relaxed_fibre_length");
    let tendon_slack_length = match o.optional("tendon_slack_length") {
        None => None,
        Some(n) if relaxed.is_some() => {
            return Err(n.error(
                "give either tendon_slack_length or relaxed_fibre_length: with a rigid tendon the fibres take the rest of the path",
            ))
        }
        Some(n) => {
            let slack = length(&n, units)?;
            let drawn = path.map_or(0.0, MusclePath::tendon_total);
            // A rounding error's worth over is the same tendon.
            if drawn - slack > 1e-9 {
                return Err(n.error(format!(
                    "the drawn tendons are {drawn:.4} m together, longer than the tendon ({slack:.4} m)"
                )));
            }
            Some(slack)
        }
    };
    let relaxed_fibre_length = relaxed.map_or(Ok(optimal_fibre_length), |n| length(&n, units))?;
    let isotonic_activation = o
        .optional("activation")
        .map_or(Ok(d.isotonic_activation), |n| n.fraction())?;
    o.finish()?;
    Ok(ForceParams {
        max_force,
        optimal_fibre_length,
        pennation,
        tendon_slack_length,
        relaxed_fibre_length,
        isotonic_activation,
    })
}

fn bone(node: &Node, units: Units) -> Result<Bone, ModelError> {
    let mut o = node.object()?;
    let name = name(&mut o)?;
    let colour = colour(&mut o, DEFAULT_BONE_COLOUR)?;
    let from = point(&o.required("from")?, units)?;
    let to_node = o.required("to")?;
    let to = point(&to_node, units)?;
    if from.distance(to) < MIN_SPAN {
        return Err(to_node.error("coincides with `from`: the bone has no axis"));
    }
    let radius = length(&o.required("radius")?, units)?;
    let profile = match o.optional("profile") {
        Some(n) => profile(&n)?,
        None => vec![1.0],
    };
    let notes = optional_notes(&mut o)?;
    o.finish()?;
    Ok(Bone {
        name,
        colour,
        from,
        to,
        radius,
        profile,
        notes,
    })
}

fn optional_notes(o: &mut Object) -> Result<Notes, ModelError> {
    match o.optional("notes") {
        Some(n) => notes::notes(&n),
        None => Ok(Notes::new()),
    }
}

/// What a hinge is called where the model does not say.
const DEFAULT_HINGE_NAME: &str = "hinge";

fn hinge(node: &Node, units: Units, bones: &[&str]) -> Result<Hinge, ModelError> {
    let mut o = node.object()?;
    let name = match o.optional("name") {
        Some(n) => {
            let name = n.string()?;
            if name.trim().is_empty() {
                return Err(n.error("must not be empty"));
            }
            name.to_string()
        }
        None => DEFAULT_HINGE_NAME.to_string(),
    };
    let pivot = point(&o.required("pivot")?, units)?;
    let axis = direction(&o.required("axis")?)?;
    let bones_node = o.required("bones")?;
    let moving = bones_node
        .array()?
        .iter()
        .map(|n| {
            let b = n.string()?;
            if bones.contains(&b) {
                Ok(b.to_string())
            } else {
                Err(n.error(format!("no bone named {b:?} (bones: {})", bones.join(", "))))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let max_node = o.required("max_angle")?;
    let limit = std::f64::consts::PI / units.angle;
    let max_angle = max_node.number_where("must be in (0, 180°]", |x| {
        x > 0.0 && x <= limit * (1.0 + 1e-12)
    })? * units.angle;
    let hold_angle = match o.optional("hold_angle") {
        Some(n) => {
            let max = max_angle / units.angle;
            n.number_where(
                &format!("must be in [0, max_angle = {}]", max_node.value),
                |x| (0.0..=max).contains(&x),
            )? * units.angle
        }
        None => 0.0,
    };
    o.finish()?;
    Ok(Hinge {
        name,
        pivot,
        axis,
        bones: moving,
        max_angle,
        hold_angle,
    })
}

/// `{"positions": [[x, y, z], ...], "triangles": [[i, j, k], ...]}`, closed and wound outward.
fn inline_mesh(node: &Node, units: Units) -> Result<Mesh, ModelError> {
    let mut o = node.object()?;
    let positions_node = o.required("positions")?;
    let items = positions_node.array()?;
    if items.len() > MAX_INLINE_VERTICES {
        return Err(positions_node.error(format!(
            "at most {MAX_INLINE_VERTICES} vertices inline, got {}",
            items.len()
        )));
    }
    let positions = items
        .iter()
        .map(|n| Ok(point(n, units)?.as_vec3()))
        .collect::<Result<Vec<Vec3>, ModelError>>()?;
    let triangles_node = o.required("triangles")?;
    let last = positions.len().saturating_sub(1) as u64;
    let triangles = triangles_node
        .array()?
        .iter()
        .map(|t| {
            let corners = t.array()?;
            if corners.len() != 3 {
                return Err(t.error(format!(
                    "a triangle has 3 vertex indices, got {}",
                    corners.len()
                )));
            }
            let mut tri = [0u32; 3];
            for (slot, c) in tri.iter_mut().zip(&corners) {
                *slot = c.integer(0..=last)? as u32;
            }
            Ok(tri)
        })
        .collect::<Result<Vec<_>, ModelError>>()?;
    o.finish()?;
    let mesh = Mesh {
        positions,
        triangles,
    };
    check_muscle_mesh(&mesh).map_err(|e| triangles_node.error(e.to_string()))?;
    Ok(mesh)
}
