//! The length unit of an uploaded mesh. OBJ files carry no unit (those from medical
//! segmentation are usually in millimetres, CAD exports often in centimetres), glTF is metres by
//! its specification, and everything downstream — the readouts' lengths and volumes, the
//! muscles' forces — is in SI units, so the unit is the user's choice, or else the format's own
//! or a guess from the model's size.

use std::fmt;

use super::{Format, Imported};

/// How an uploaded mesh's coordinates are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MeshUnits {
    /// The format's own unit (metres for glTF), else guessed from the model's size: see
    /// [`MeshUnits::guess`].
    #[default]
    Auto,
    /// One file unit is a metre.
    Metres,
    /// One file unit is a centimetre.
    Centimetres,
    /// One file unit is a millimetre.
    Millimetres,
}

/// A model this long or shorter (its bounding box's longest side, in file units) is read in
/// metres when the unit is guessed: a muscle or limb is under 3 m long.
const METRES_UP_TO: f32 = 3.0;
/// Longer models up to this are read in centimetres (3 to 30 cm), longer ones in millimetres
/// (3 cm and up).
const CENTIMETRES_UP_TO: f32 = 30.0;

impl MeshUnits {
    /// The names the link and the command line use: `auto`, `m`, `cm`, `mm`.
    pub const NAMES: [&'static str; 4] = ["auto", "m", "cm", "mm"];

    /// The unit one of [`MeshUnits::NAMES`] names; `None` for any other name.
    pub fn parse(name: &str) -> Option<MeshUnits> {
        match name {
            "auto" => Some(MeshUnits::Auto),
            "m" => Some(MeshUnits::Metres),
            "cm" => Some(MeshUnits::Centimetres),
            "mm" => Some(MeshUnits::Millimetres),
            _ => None,
        }
    }

    /// This unit's name in [`MeshUnits::NAMES`].
    pub fn name(self) -> &'static str {
        match self {
            MeshUnits::Auto => "auto",
            MeshUnits::Metres => "m",
            MeshUnits::Centimetres => "cm",
            MeshUnits::Millimetres => "mm",
        }
    }

    /// Metres in one file unit; `None` for `Auto`, which must be resolved first.
    pub fn metres(self) -> Option<f32> {
        match self {
            MeshUnits::Auto => None,
            MeshUnits::Metres => Some(1.0),
            MeshUnits::Centimetres => Some(0.01),
            MeshUnits::Millimetres => Some(0.001),
        }
    }

    /// The unit a model whose longest side is `extent` file units was most likely drawn in:
    /// metres up to 3, centimetres up to 30, millimetres beyond. Muscles are centimetres to a
    /// metre long, so each range reads as a plausible muscle; between 3 and 30 units either
    /// centimetres or a small muscle in millimetres fits, and the user can say which.
    pub fn guess(extent: f32) -> MeshUnits {
        // NaN (an empty model) stays in metres.
        if extent.is_nan() || extent <= METRES_UP_TO {
            MeshUnits::Metres
        } else if extent <= CENTIMETRES_UP_TO {
            MeshUnits::Centimetres
        } else {
            MeshUnits::Millimetres
        }
    }

    /// This unit, or for `Auto` the unit of `format` where it has one (glTF and GLB: metres),
    /// else the one guessed from the size of everything in `imported`.
    pub fn resolve(self, format: Format, imported: &Imported) -> MeshUnits {
        match (self, format) {
            (MeshUnits::Auto, Format::Gltf | Format::Glb) => return MeshUnits::Metres,
            (MeshUnits::Auto, _) => {}
            (units, _) => return units,
        }
        let (min, max) = imported.objects.iter().map(|o| o.mesh.bounds()).fold(
            (glam::Vec3::INFINITY, glam::Vec3::NEG_INFINITY),
            |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
        );
        MeshUnits::guess((max - min).max_element())
    }
}

impl fmt::Display for MeshUnits {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Imported {
    /// Multiplies every position (and morph target) by `factor`.
    pub fn scale(&mut self, factor: f32) {
        if factor == 1.0 {
            return;
        }
        for object in &mut self.objects {
            for p in &mut object.mesh.positions {
                *p *= factor;
            }
            for p in object.contracted.iter_mut().flatten() {
                *p *= factor;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::ImportedObject;
    use crate::mesh::Mesh;
    use glam::Vec3;

    #[test]
    fn names_round_trip() {
        for name in MeshUnits::NAMES {
            assert_eq!(MeshUnits::parse(name).unwrap().name(), name);
        }
        assert_eq!(MeshUnits::parse("inch"), None);
        assert_eq!(MeshUnits::parse("MM"), None);
    }

    #[test]
    fn guesses_follow_the_size_ranges() {
        assert_eq!(MeshUnits::guess(0.25), MeshUnits::Metres);
        assert_eq!(MeshUnits::guess(3.0), MeshUnits::Metres);
        assert_eq!(MeshUnits::guess(3.5), MeshUnits::Centimetres);
        assert_eq!(MeshUnits::guess(30.0), MeshUnits::Centimetres);
        assert_eq!(MeshUnits::guess(250.0), MeshUnits::Millimetres);
        // An empty or degenerate model is left in metres.
        assert_eq!(MeshUnits::guess(0.0), MeshUnits::Metres);
        assert_eq!(MeshUnits::guess(f32::NAN), MeshUnits::Metres);
    }

    fn imported(positions: Vec<Vec3>, contracted: Option<Vec<Vec3>>) -> Imported {
        Imported {
            objects: vec![ImportedObject {
                name: "m".into(),
                mesh: Mesh {
                    positions,
                    triangles: vec![[0, 1, 2]],
                },
                contracted,
                closed: false,
            }],
        }
    }

    #[test]
    fn auto_resolves_from_the_longest_side_of_all_objects() {
        let file = imported(
            vec![
                Vec3::ZERO,
                Vec3::new(10.0, 200.0, 5.0),
                Vec3::new(-20.0, 0.0, 0.0),
            ],
            None,
        );
        // An OBJ is guessed from its size; glTF is metres whatever its size; a choice stands.
        for (units, format, read) in [
            (MeshUnits::Auto, Format::Obj, MeshUnits::Millimetres),
            (MeshUnits::Centimetres, Format::Obj, MeshUnits::Centimetres),
            (MeshUnits::Auto, Format::Gltf, MeshUnits::Metres),
            (MeshUnits::Auto, Format::Glb, MeshUnits::Metres),
            (MeshUnits::Millimetres, Format::Glb, MeshUnits::Millimetres),
        ] {
            assert_eq!(units.resolve(format, &file), read, "{units} {format:?}");
        }
    }

    #[test]
    fn scaling_reaches_morph_targets() {
        let mut file = imported(vec![Vec3::ONE; 3], Some(vec![Vec3::splat(2.0); 3]));
        file.scale(0.001);
        assert_eq!(file.objects[0].mesh.positions[0], Vec3::splat(0.001));
        assert_eq!(
            file.objects[0].contracted.as_ref().unwrap()[0],
            Vec3::splat(0.002)
        );
    }
}
