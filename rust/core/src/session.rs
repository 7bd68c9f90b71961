//! The viewing session: one model, its animation at the page's parameters, its camera and
//! lights, drawn on request.
//!
//! The page describes everything it wants with [`ViewParams`] (the same parameters a link
//! carries) and hands them over whole; the session compares them with what it has and redoes
//! only the stages that changed: a new depth rebuilds meshes, a new degree re-poses them, a new
//! camera only re-renders. That keeps the page free of any knowledge of the pipeline. What the
//! parameters mean is `params`; how a file becomes a model is `open`.

use glam::{Mat4, Vec3};

use crate::camera::{ndc_to_pixel, pixel_to_ndc};
use crate::force;
use crate::import::MeshUnits;
use crate::mesh::Mesh;
use crate::open::{self, LoadError, Opened};
use crate::params::{ParamError, ViewParams, FOV_Y_DEGREES};
use crate::posed::{PartKind, PosedPart};
use crate::render::{Drawable, RenderSettings, Renderer};
use crate::scene::{Animation, MuscleReadout, PosedScene, SceneError, Settings};
use crate::shade::Material;

const MUSCLE_MATERIAL: Material = Material {
    ka: 1.0,
    kd: 1.0,
    ks: 0.25,
    shininess: 40.0,
};
const TENDON_MATERIAL: Material = Material {
    ka: 1.0,
    kd: 1.0,
    ks: 0.4,
    shininess: 60.0,
};
const BONE_MATERIAL: Material = Material {
    ka: 1.0,
    kd: 1.0,
    ks: 0.1,
    shininess: 20.0,
};

/// Colour of uploaded open surfaces: a neutral tissue grey.
const SURFACE_COLOUR: Vec3 = Vec3::new(0.55, 0.52, 0.5);

/// Thumbnails are small: subdivision beyond this depth adds nothing visible to them.
const THUMBNAIL_MAX_DEPTH: u32 = 4;

/// The model a session shows, as the page describes it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelSummary {
    /// The model's name (a mesh file's stem).
    pub name: String,
    /// How many muscles it has.
    pub muscles: usize,
    /// Open meshes of an uploaded file, shown as they are: without a closed surface they have no
    /// volume to keep, so they do not contract.
    pub surfaces: usize,
    /// Triangles in every frame, surfaces included.
    pub triangles: usize,
    /// The camera that frames the relaxed model side-on: yaw°, pitch°, distance, target x, y, z.
    pub view: [f32; 6],
    /// The unit a mesh file was read in (`m`, `cm` or `mm`; a guess resolved); `None` for presets
    /// and Myomorph models, which say their own units.
    pub units: Option<&'static str>,
}

/// The camera that frames `(min, max)` side-on with some margin: looking along −z at the box's
/// centre from 1.1 bounding-sphere radii beyond the field of view's edge. The distance is rounded
/// to two significant digits and the target to a hundredth of the radius's order of magnitude,
/// so the view, and the link that carries it, stay short and stable.
pub fn fit_view(min: Vec3, max: Vec3) -> [f32; 6] {
    // In f64, then rounded once to f32, so a value like 0.21 is the f32 nearest 0.21 and
    // prints as "0.21" rather than carrying f32 arithmetic's last-digit error.
    let (min, max) = (min.as_dvec3(), max.as_dvec3());
    let centre = (min + max) * 0.5;
    let radius = ((max - min) * 0.5).length().max(1e-3);
    let distance = 1.1 * radius / (f64::from(FOV_Y_DEGREES).to_radians() * 0.5).tan();
    let digits = |v: f64, exponent: i32| {
        let scale = 10f64.powi(-exponent);
        ((v * scale).round() / scale) as f32
    };
    let distance_exponent = distance.log10().floor() as i32 - 1;
    let target_exponent = radius.log10().floor() as i32 - 2;
    [
        0.0,
        0.0,
        digits(distance, distance_exponent),
        digits(centre.x, target_exponent),
        digits(centre.y, target_exponent),
        digits(centre.z, target_exponent),
    ]
}

/// Hill-type normalised force-length curves (Thelen 2003) from l̃ = 0.4 to 1.6: `n` triples
/// (l̃, active, passive), flat for the page's plot.
pub fn force_length_samples(n: usize) -> Vec<f64> {
    force::force_length_curves(0.4, 1.6, n)
        .into_iter()
        .flat_map(|p| [p.normalised_fibre_length, p.active, p.passive])
        .collect()
}

/// A posed part as the session draws it: in its kind's material, striated along its fibres if
/// it has any.
pub fn part_drawable(part: &PosedPart) -> Drawable<'_> {
    Drawable {
        positions: &part.positions,
        triangles: &part.triangles,
        colour: part.colour,
        material: match part.kind {
            PartKind::Belly => MUSCLE_MATERIAL,
            PartKind::Tendon => TENDON_MATERIAL,
            PartKind::Bone => BONE_MATERIAL,
        },
        fibre_axis: (part.fibre_axis != Vec3::ZERO).then_some(part.fibre_axis),
        closed: true,
    }
}

/// Every part and open surface of a frame as the renderer draws them, made as it draws them.
fn drawables<'a>(
    parts: &'a [PosedPart],
    surfaces: &'a [Mesh],
) -> impl Iterator<Item = Drawable<'a>> {
    let surfaces = surfaces.iter().map(|mesh| Drawable {
        material: BONE_MATERIAL,
        closed: false,
        ..Drawable::from_mesh(mesh, SURFACE_COLOUR)
    });
    parts.iter().map(part_drawable).chain(surfaces)
}

/// Builds an animation and the view that frames its relaxed frame together with the file's
/// open `surfaces`.
fn build(
    model: &crate::model::Model,
    surfaces: &[Mesh],
    settings: Settings,
) -> Result<(Animation, [f32; 6]), SceneError> {
    let animation = Animation::new(model, settings)?;
    let mut frame = PosedScene::default();
    animation.pose(0, &mut frame)?;
    let parts = frame.parts.iter().flat_map(|p| p.positions.iter());
    let (min, max) = parts
        .chain(surfaces.iter().flat_map(|s| s.positions.iter()))
        .fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
    let view = if min.x <= max.x {
        fit_view(min, max)
    } else {
        fit_view(Vec3::ZERO, Vec3::ZERO)
    };
    Ok((animation, view))
}

/// An animation of the session's model and the frame it last posed.
#[derive(Default)]
struct Posing {
    animation: Option<Animation>,
    posed: PosedScene,
}

impl Posing {
    /// Poses `frame` of `model` at `settings`, keeping the animation when its depth still fits
    /// (only settings change) and building it anew otherwise; returns the new view when it
    /// built.
    fn pose(
        &mut self,
        model: &crate::model::Model,
        surfaces: &[Mesh],
        settings: Settings,
        frame: u32,
    ) -> Result<Option<[f32; 6]>, SceneError> {
        let (mut animation, rebuilt) = match self.animation.take() {
            Some(a) if a.settings().depth == settings.depth => (a, None),
            _ => {
                let (a, view) = build(model, surfaces, settings)?;
                (a, Some(view))
            }
        };
        let result = animation
            .set_settings(settings)
            .and_then(|()| animation.pose(frame as usize, &mut self.posed));
        self.animation = Some(animation);
        result.map(|()| rebuilt)
    }
}

/// One viewing session: a model, its animation at the page's parameters, and the renderers.
pub struct Session {
    renderer: Renderer,
    /// Draws the filmstrip's thumbnails; separate buffers, so a thumbnail never disturbs the
    /// frame on screen.
    thumbnails: Renderer,
    opened: Opened,
    view: Posing,
    thumbnail: Posing,
    /// The camera that frames the relaxed model.
    fit: [f32; 6],
    params: Option<ViewParams>,
    settings: RenderSettings,
    light_markers: bool,
}

impl Session {
    /// A session showing the default preset; nothing is drawn until parameters arrive.
    pub fn new(width: u32, height: u32) -> Session {
        let model = open::preset("fusiform").expect("the fusiform preset is valid");
        Session {
            renderer: Renderer::new(width, height),
            thumbnails: Renderer::new(1, 1),
            opened: Opened {
                model,
                surfaces: Vec::new(),
                units: None,
            },
            view: Posing::default(),
            thumbnail: Posing::default(),
            fit: [0.0; 6],
            params: None,
            settings: RenderSettings::default(),
            light_markers: true,
        }
    }

    /// Sizes the frame, clamped to [`crate::MAX_DIMENSION`] on each side.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.renderer.resize(width, height);
    }

    /// Whether lights are drawn as small markers (the page shows them so they can be dragged).
    pub fn set_light_markers(&mut self, shown: bool) {
        self.light_markers = shown;
        self.settings.show_lights = shown;
    }

    /// Switches to a built-in preset by id.
    pub fn use_preset(&mut self, id: &str) -> Result<ModelSummary, LoadError> {
        let model = open::preset(id)?;
        self.show(Opened {
            model,
            surfaces: Vec::new(),
            units: None,
        })
    }

    /// Opens a model file: a Myomorph model (JSON), or meshes (OBJ, glTF, GLB) where each closed
    /// object becomes a `mesh` muscle (morphed to its first glTF morph target if it has one) and
    /// open ones are shown as surfaces. Mesh coordinates are read in `units` (a Myomorph model
    /// says its own). The current model stays on any error.
    pub fn load_file(
        &mut self,
        name: &str,
        bytes: &[u8],
        units: MeshUnits,
    ) -> Result<ModelSummary, LoadError> {
        let opened = open::open_file(name, bytes, units)?;
        self.show(opened)
    }

    /// Gives the current single-mesh model a contracted shape (OBJ, glTF or GLB; its objects are
    /// taken together as one mesh, in the unit the relaxed mesh was read in), morphed to over
    /// the frames.
    pub fn load_contracted(&mut self, name: &str, bytes: &[u8]) -> Result<ModelSummary, LoadError> {
        let opened = open::with_contracted(&self.opened, name, bytes)?;
        self.show(opened)
    }

    /// Makes `opened` current if an animation of it can be built with the current parameters.
    fn show(&mut self, opened: Opened) -> Result<ModelSummary, LoadError> {
        let Opened {
            model, surfaces, ..
        } = &opened;
        if let Some(params) = &self.params {
            let mut view = Posing::default();
            let fit = view.pose(model, surfaces, params.animation_settings(), params.frame)?;
            self.view = view;
            self.fit = fit.unwrap_or(self.fit);
        } else {
            let settings = Settings {
                depth: 0,
                ..Settings::default()
            };
            self.fit = build(model, surfaces, settings)?.1;
            self.view = Posing::default();
        }
        self.thumbnail.animation = None;
        self.opened = opened;
        Ok(self.summary())
    }

    /// What the page shows about the current model.
    pub fn summary(&self) -> ModelSummary {
        ModelSummary {
            name: self.opened.model.name.clone(),
            muscles: self.opened.model.muscles.len(),
            surfaces: self.opened.surfaces.len(),
            triangles: self.triangle_count(),
            view: self.fit,
            units: self.opened.units.map(MeshUnits::name),
        }
    }

    /// Takes the page's parameters whole and redoes only what they change; on error the previous
    /// parameters and pose stay.
    pub fn set_params(&mut self, params: ViewParams) -> Result<(), ParamError> {
        params.validate()?;
        let settings = params.animation_settings();
        let repose = match (&self.view.animation, &self.params) {
            (Some(animation), Some(old)) => {
                *animation.settings() != settings || old.frame != params.frame
            }
            _ => true,
        };
        if repose {
            let Opened {
                model, surfaces, ..
            } = &self.opened;
            if let Some(fit) = self.view.pose(model, surfaces, settings, params.frame)? {
                self.fit = fit;
            }
        }
        self.settings = params.render_settings(self.light_markers);
        self.params = Some(params);
        Ok(())
    }

    /// Renders the current frame at full quality.
    pub fn render(&mut self) {
        let Some(params) = &self.params else { return };
        self.renderer.render(
            drawables(&self.view.posed.parts, &self.opened.surfaces),
            &params.camera(),
            &self.settings,
        );
    }

    /// Renders without antialiasing whatever the parameters say: the page shows such a preview
    /// while the user drags or plays, when a full frame would take too long, then refines.
    pub fn render_preview(&mut self) {
        let antialias = std::mem::replace(&mut self.settings.antialias, false);
        self.render();
        self.settings.antialias = antialias;
    }

    /// Renders frame `frame` of the current contraction into the thumbnail buffer.
    pub fn render_thumbnail(
        &mut self,
        frame: u32,
        width: u32,
        height: u32,
    ) -> Result<(), ParamError> {
        let Some(params) = &self.params else {
            return Err(ParamError::NoParams);
        };
        let settings = Settings {
            depth: params.depth.min(THUMBNAIL_MAX_DEPTH),
            ..params.animation_settings()
        };
        if frame as usize >= settings.frames {
            return Err(ParamError::PastLastFrame {
                frame,
                frames: params.frames,
            });
        }
        let Opened {
            model, surfaces, ..
        } = &self.opened;
        self.thumbnail.pose(model, surfaces, settings, frame)?;
        self.thumbnails.resize(width, height);
        let render = RenderSettings {
            show_lights: false,
            antialias: false,
            wireframe: false,
            ..self.settings.clone()
        };
        self.thumbnails.render(
            drawables(&self.thumbnail.posed.parts, surfaces),
            &params.camera(),
            &render,
        );
        Ok(())
    }

    /// The renderer that draws thumbnails, whose framebuffer holds the last one.
    pub fn thumbnail(&self) -> &Renderer {
        &self.thumbnails
    }

    /// The view-projection matrix of the parameters in force at the current size, which
    /// [`Session::project`] and [`Session::unproject`] use; `None` before the first parameters.
    pub fn view_projection(&self) -> Option<Mat4> {
        let params = self.params.as_ref()?;
        let (w, h) = self.size();
        Some(params.camera().view_projection(w / h))
    }

    /// Where a world point lands on screen: pixel x, y and a depth for [`Session::unproject`];
    /// `None` behind the camera.
    pub fn project(&self, world: Vec3) -> Option<Vec3> {
        let (w, h) = self.size();
        let clip = self.view_projection()? * world.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        let (x, y) = ndc_to_pixel(ndc.x, ndc.y, w, h);
        Some(Vec3::new(x, y, ndc.z))
    }

    /// The world point at pixel (x, y) and depth `depth` as [`Session::project`] gives it.
    pub fn unproject(&self, x: f32, y: f32, depth: f32) -> Option<Vec3> {
        let (w, h) = self.size();
        let inverse = self.view_projection()?.inverse();
        let (nx, ny) = pixel_to_ndc(x, y, w, h);
        let p = inverse * Vec3::new(nx, ny, depth).extend(1.0);
        (p.w != 0.0).then(|| p.truncate() / p.w)
    }

    fn size(&self) -> (f32, f32) {
        let fb = self.renderer.framebuffer();
        (fb.width() as f32, fb.height() as f32)
    }

    /// Each muscle's readouts in the current frame.
    pub fn readouts(&self) -> &[MuscleReadout] {
        &self.view.posed.muscles
    }

    /// The renderer of the main view, whose framebuffer holds the last frame.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Triangles in every frame, open surfaces included.
    pub fn triangle_count(&self) -> usize {
        self.view.posed.triangle_count()
            + self
                .opened
                .surfaces
                .iter()
                .map(|s| s.triangles.len())
                .sum::<usize>()
    }
}
