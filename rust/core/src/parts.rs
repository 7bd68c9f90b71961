//! The parts a user can name, pick and hide: each muscle, each bone and each open surface of an
//! uploaded file, numbered in that order. Each drawable carries its part's number, which the
//! renderer gives back for the surface a pixel shows, so a click maps straight back to a name.

use serde::Serialize;

use crate::framebuffer::NO_PART;
use crate::model::{Model, Notes};
use crate::open::Surface;
use crate::posed::Owner;

/// What kind of thing a part is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PartRole {
    /// A muscle, with its bellies and tendons.
    Muscle,
    /// A rigid bone.
    Bone,
    /// An open mesh of an uploaded file.
    Surface,
}

/// One part as the page lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartInfo {
    /// The part's name, unique among the parts: what links and the embedding API use. The
    /// model's own name, with ` (2)`, ` (3)`… after names an uploaded file repeats.
    pub name: String,
    /// Muscle, bone or surface.
    pub kind: PartRole,
    /// The parts it attaches to, by number: a muscle's bones, a bone's muscles.
    pub attached: Vec<usize>,
    /// What it is called and does, by language.
    pub notes: Notes,
}

/// The model's parts: muscles, then bones, then surfaces.
pub(crate) fn parts(model: &Model, surfaces: &[Surface]) -> Vec<PartInfo> {
    let muscles = model.muscles.len();
    let bone_number = |name: &str| {
        let j = model.bones.iter().position(|b| b.name == name)?;
        Some(muscles + j)
    };
    let mut parts: Vec<PartInfo> = model
        .muscles
        .iter()
        .map(|m| {
            let mut attached: Vec<usize> = m
                .shape
                .path()
                .into_iter()
                .flat_map(|p| p.attachments())
                .filter_map(|a| a.bone.as_deref().and_then(bone_number))
                .collect();
            attached.sort_unstable();
            attached.dedup();
            PartInfo {
                name: m.name.clone(),
                kind: PartRole::Muscle,
                attached,
                notes: m.notes.clone(),
            }
        })
        .collect();
    for (j, bone) in model.bones.iter().enumerate() {
        let attached = (0..muscles)
            .filter(|&i| parts[i].attached.contains(&(muscles + j)))
            .collect();
        parts.push(PartInfo {
            name: bone.name.clone(),
            kind: PartRole::Bone,
            attached,
            notes: bone.notes.clone(),
        });
    }
    parts.extend(surfaces.iter().map(|s| PartInfo {
        name: s.name.clone(),
        kind: PartRole::Surface,
        attached: Vec::new(),
        notes: Notes::new(),
    }));
    make_names_unique(&mut parts);
    parts
}

/// Gives every repeat of a name a number: `default`, `default (2)`, `default (3)`.
fn make_names_unique(parts: &mut [PartInfo]) {
    let mut seen = std::collections::BTreeSet::new();
    for part in parts.iter_mut() {
        if seen.insert(part.name.clone()) {
            continue;
        }
        let name = (2..)
            .map(|n| format!("{} ({n})", part.name))
            .find(|n| !seen.contains(n))
            .unwrap_or_default();
        seen.insert(name.clone());
        part.name = name;
    }
}

/// The part a posed part belongs to, in a model of `muscles` muscles.
pub(crate) fn number_of(owner: Owner, muscles: usize) -> usize {
    match owner {
        Owner::Muscle(i) => i,
        Owner::Bone(j) => muscles + j,
    }
}

/// A part's number as a drawable carries it ([`crate::Drawable::part`]); parts past its range
/// are not pickable.
pub(crate) fn drawable_part(number: usize) -> u16 {
    u16::try_from(number)
        .ok()
        .filter(|&n| n != NO_PART)
        .unwrap_or(NO_PART)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::preset_json;

    #[test]
    fn the_arms_parts_are_its_muscles_then_its_bones_each_knowing_what_it_attaches_to() {
        let model = Model::from_json(preset_json("arm").unwrap()).unwrap();
        let parts = parts(&model, &[]);
        let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "BIClong", "BICshort", "BRA", "TRIlong", "TRIlat", "TRImed", "humerus", "ulna",
                "radius"
            ]
        );
        let number = |name: &str| names.iter().position(|n| *n == name).unwrap();
        let attached = |name: &str| -> Vec<&str> {
            parts[number(name)]
                .attached
                .iter()
                .map(|&i| names[i])
                .collect()
        };
        assert_eq!(attached("BIClong"), ["radius"]);
        assert_eq!(attached("BRA"), ["humerus", "ulna"]);
        assert_eq!(attached("ulna"), ["BRA", "TRIlong", "TRIlat", "TRImed"]);
        assert_eq!(parts[number("humerus")].kind, PartRole::Bone);
    }

    #[test]
    fn repeated_names_of_an_upload_are_numbered() {
        let model = Model::from_muscles("m", Vec::new());
        let surface = |name: &str| Surface {
            name: name.into(),
            mesh: crate::mesh::Mesh::default(),
        };
        let parts = parts(
            &model,
            &[
                surface("default"),
                surface("default"),
                surface("default (2)"),
            ],
        );
        let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["default", "default (2)", "default (2) (2)"]);
    }
}
