//! The viewing session: one model, its animation at the page's parameters, its camera and
//! lights, drawn on request.
//!
//! The page describes everything it wants with [`ViewParams`] (the same parameters a link
//! carries) and hands them over whole; the session compares them with what it has and redoes
//! only the stages that changed: a new depth rebuilds meshes, a new degree re-poses them, a new
//! camera only re-renders. That keeps the page free of any knowledge of the pipeline. What the
//! parameters mean is `params`; how a file becomes a model is `open`.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Mat4, Vec3};

use crate::camera::{ndc_to_pixel, pixel_to_ndc};
use crate::detail::{Detail, ScreenScale};
use crate::force;
use crate::framebuffer::Rect;
use crate::import::MeshUnits;
use crate::limits::{DISTANCE, PITCH};
use crate::mechanics::MomentCurves;
use crate::open::{self, LoadError, Opened, Surface};
use crate::params::{ParamError, ShadingParam, ViewParams, FOV_Y_DEGREES};
use crate::parts::{self, PartInfo};
use crate::posed::{PartKind, PosedPart};
use crate::render::{Drawable, RenderSettings, Renderer, Rows};
use crate::scene::{Animation, Joint, MuscleReadout, PosedScene, SceneError, Settings};
use crate::shade::Material;

/// The most pixels the first frame a page shows (a draft, drawn while the code that draws runs
/// for the first time, unoptimised) is drawn at: a retina laptop's canvas (1856×1520, 2.8
/// million) is drafted at half its size, one pixel a CSS pixel, and the canvas of a screen with
/// one pixel a CSS pixel at its own size.
pub const DRAFT_PIXELS: u64 = 1 << 20;

/// The smallest whole factor that divides a `width` × `height` image (each side rounded up)
/// to at most [`DRAFT_PIXELS`].
pub fn draft_factor(width: u32, height: u32) -> u32 {
    let pixels = |f: u32| u64::from(width.div_ceil(f)) * u64::from(height.div_ceil(f));
    (1..=width.max(height).max(1))
        .find(|&f| pixels(f) <= DRAFT_PIXELS)
        .unwrap_or(1)
}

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

/// The selected part's colour is mixed this far towards [`HIGHLIGHT`]: enough to find it at a
/// glance, little enough to keep its shading readable.
const HIGHLIGHT_MIX: f32 = 0.45;
/// A warm amber (linear RGB), far from the muscles' reds and the bones' greys.
const HIGHLIGHT: Vec3 = Vec3::new(1.0, 0.62, 0.08);

/// Thumbnails are small: subdivision beyond this depth adds nothing visible to them.
const THUMBNAIL_MAX_DEPTH: u32 = 4;

/// The most triangles a frame posed ahead ([`Session::pose_ahead`]) may have: its scene holds
/// every part's vertices and their offsets, about 12 bytes a triangle (the triangles are the
/// shown scene's), which in every worker would make a million-triangle scan's 100 MB. The arm at
/// depth 5 has 214,272; at depth 6, four times as many, it is posed when asked for.
pub const POSE_AHEAD_MAX_TRIANGLES: usize = 1 << 19;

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
    /// Where the relaxed model is smaller than [`SMALLEST_FRAMED`], which the view frames
    /// whole, about how far across it is (m, its bounding sphere's diameter): it shows small,
    /// and the page says why (often a mesh read in the wrong unit).
    pub small: Option<f64>,
    /// Every part a user can name, pick and hide; a part's index here is its number.
    pub parts: Vec<PartInfo>,
}

/// A box counts as flat, and is looked at along its thinnest side, when that side is under this
/// fraction of its longest: a planar polygon seen edge-on shows nothing at all.
const FLAT: f64 = 0.05;

/// The camera that frames `(min, max)` with some margin: looking at the box's centre from 1.1
/// bounding-sphere radii beyond the field of view's edge, side-on (along −z), or along the
/// box's thinnest side when the box is flat (from +x, or from above at the steepest pitch). The
/// distance is rounded to two significant digits and the target to a hundredth of the radius's
/// order of magnitude, so the view, and the link that carries it, stay short and stable.
pub fn fit_view(min: Vec3, max: Vec3) -> [f32; 6] {
    // In f64, then rounded once to f32, so a value like 0.21 is the f32 nearest 0.21 and
    // prints as "0.21" rather than carrying f32 arithmetic's last-digit error.
    let (min, max) = (min.as_dvec3(), max.as_dvec3());
    let centre = (min + max) * 0.5;
    let radius = ((max - min) * 0.5).length().max(SMALLEST_FRAMED * 0.5);
    let distance = FIT_MARGIN * radius / half_fov_tan();
    let digits = |v: f64, exponent: i32| {
        let scale = 10f64.powi(-exponent);
        ((v * scale).round() / scale) as f32
    };
    let distance_exponent = distance.log10().floor() as i32 - 1;
    let target_exponent = radius.log10().floor() as i32 - 2;
    let extent = max - min;
    let longest = extent.max_element();
    let (yaw, pitch) = match extent.to_array() {
        [x, y, z] if x < FLAT * longest && x < y.min(z) => (90.0, 0.0),
        [_, y, z] if y < FLAT * longest && y < z => (0.0, PITCH.min as f32),
        _ => (0.0, 0.0),
    };
    [
        yaw,
        pitch,
        digits(distance, distance_exponent),
        digits(centre.x, target_exponent),
        digits(centre.y, target_exponent),
        digits(centre.z, target_exponent),
    ]
}

/// The smallest model, by its bounding sphere's diameter (m), that [`fit_view`] frames to fill
/// the view: a smaller one is framed as if it were this large (from about 3 mm away; a link's
/// camera comes no nearer than [`DISTANCE`] allows), so it shows small, and the summary says how
/// small ([`ModelSummary::small`]).
pub const SMALLEST_FRAMED: f64 = 2e-3;

/// How a model is framed: the view, and how far across the box it frames is (the diameter of
/// its bounding sphere, m; 0 for an empty box).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Fit {
    view: [f32; 6],
    across: f64,
}

/// How many bounding-sphere radii [`fit_view`] leaves between a model and the field of view's edge.
const FIT_MARGIN: f64 = 1.1;

/// The tangent of half the vertical field of view.
fn half_fov_tan() -> f64 {
    (f64::from(FOV_Y_DEGREES).to_radians() * 0.5).tan()
}

/// How far across (the diameter of its bounding sphere, m) a model is that [`fit_view`] frames
/// from `distance`: the inverse of its distance, but for the rounding.
fn framed_across(distance: f64) -> f64 {
    2.0 * distance * half_fov_tan() / FIT_MARGIN
}

/// Hill-type normalised force-length curves (Thelen 2003) from l̃ = 0.4 to 1.6: `n` triples
/// (l̃, active, passive), flat for the page's plot.
pub fn force_length_samples(n: usize) -> Vec<f64> {
    force::force_length_curves(0.4, 1.6, n)
        .into_iter()
        .flat_map(|p| [p.normalised_fibre_length, p.active, p.passive])
        .collect()
}

/// How the session shows the model's parts: which are hidden and which is selected, by number.
#[derive(Clone, Debug, Default, PartialEq)]
struct Looks {
    hidden: Vec<bool>,
    selected: Option<usize>,
    muscles: usize,
}

impl Looks {
    fn hidden(&self, number: usize) -> bool {
        self.hidden.get(number).copied().unwrap_or(false)
    }

    fn colour(&self, number: usize, colour: Vec3) -> Vec3 {
        match self.selected == Some(number) {
            true => colour.lerp(HIGHLIGHT, HIGHLIGHT_MIX),
            false => colour,
        }
    }
}

/// A posed part as the session draws it: in its kind's material, striated along its fibres if
/// it has any, tinted when selected, carrying its number for picking.
fn part_drawable<'a>(
    (part, index, pose): (&'a PosedPart, usize, u64),
    number: usize,
    looks: &Looks,
    scale: Option<&ScreenScale>,
) -> Drawable<'a> {
    let level = scale.map_or(part.finest_level(), |s| {
        s.level(&part.positions, part.levels(), &part.errors)
    });
    Drawable {
        geometry: Some((pose, index as u32, level)),
        positions: part.positions_at(level),
        triangles: part.triangles_at(level),
        colour: looks.colour(number, part.colour),
        material: match part.kind {
            PartKind::Belly => MUSCLE_MATERIAL,
            PartKind::Tendon => TENDON_MATERIAL,
            PartKind::Bone => BONE_MATERIAL,
        },
        fibre_axis: (part.fibre_axis != Vec3::ZERO).then_some(part.fibre_axis),
        closed: true,
        part: parts::drawable_part(number),
        self_overlap: part.self_overlap(),
    }
}

/// How large the parts look in an image `height` pixels tall, where `params` ask for detail that
/// follows the screen; `None` where they fix it. Phong-shaded parts are drawn by their error
/// bounds, the others by their edges (`detail`).
fn screen_scale(params: &ViewParams, height: u32) -> Option<ScreenScale> {
    let by_error = params.shading == ShadingParam::Phong;
    (params.detail == Detail::Auto).then(|| {
        let (camera, model) = (params.camera(), params.model_transform());
        ScreenScale::new(&camera, model, height as f32, by_error)
    })
}

/// Every shown part and open surface of a frame as the renderer draws them, made as it draws
/// them. Surfaces are numbered after the model's muscles and bones. With a `scale`, each part
/// is drawn at the level of detail its size on screen asks for (`detail`); without, at its
/// finest. The parts' geometry keys name `posing`'s pose.
fn drawables<'a>(
    posing: &'a Posing,
    surfaces: &'a [Surface],
    bones: usize,
    looks: &'a Looks,
    scale: Option<ScreenScale>,
) -> impl Iterator<Item = Drawable<'a>> + Clone {
    let first_surface = looks.muscles + bones;
    let surfaces = (surfaces.iter().enumerate())
        .map(move |(k, s)| (first_surface + k, s))
        .filter(|(number, _)| !looks.hidden(*number))
        .map(move |(number, s)| Drawable {
            material: BONE_MATERIAL,
            closed: false,
            part: parts::drawable_part(number),
            ..Drawable::from_mesh(&s.mesh, looks.colour(number, SURFACE_COLOUR))
        });
    // Hidden parts are left out before their level of detail is reckoned.
    let pose = posing.pose;
    (posing.posed.parts.iter().enumerate())
        .map(move |(i, p)| (parts::number_of(p.owner, looks.muscles), i, p))
        .filter(|(number, ..)| !looks.hidden(*number))
        .map(move |(number, i, p)| part_drawable((p, i, pose), number, looks, scale.as_ref()))
        .chain(surfaces)
}

/// Builds an animation and the view that frames its relaxed frame together with the file's
/// open `surfaces`.
fn build(
    model: &crate::model::Model,
    surfaces: &[Surface],
    settings: Settings,
    volumes: bool,
) -> Result<(Animation, Fit), SceneError> {
    let animation = Animation::measuring(model, settings, volumes)?;
    let fit = framing(animation.relaxed_bounds(), surfaces);
    Ok((animation, fit))
}

/// How the box `bounds` (least and greatest corners; empty where least lies above greatest) is
/// framed together with the open `surfaces`.
fn framing((lo, hi): (Vec3, Vec3), surfaces: &[Surface]) -> Fit {
    let (min, max) = (surfaces.iter().flat_map(|s| s.mesh.positions.iter()))
        .fold((lo, hi), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    if min.x <= max.x {
        Fit {
            view: fit_view(min, max),
            across: (max.as_dvec3() - min.as_dvec3()).length(),
        }
    } else {
        Fit {
            view: fit_view(Vec3::ZERO, Vec3::ZERO),
            across: 0.0,
        }
    }
}

/// An animation of the session's model and the frame it last posed.
#[derive(Default)]
struct Posing {
    animation: Option<Animation>,
    posed: PosedScene,
    /// The number of the pose `posed` holds: every pose, of every session, has its own, which
    /// the parts' [`crate::GeometryKey`]s carry.
    pose: u64,
    /// A frame posed ahead of need ([`Session::pose_ahead`]).
    ahead: Ahead,
    /// Whether the last parameters taken took their frame from the one posed ahead: set by
    /// every pose, and cleared by parameters that pose nothing.
    taken: bool,
}

/// A frame of the animation posed between frames, before a step asks for it: taken for the
/// frame posed when the step comes ([`Posing::pose`]), in place of posing it then. Its scene's
/// buffers are kept, once made, for the next frame posed ahead.
#[derive(Default)]
struct Ahead {
    /// What `posed` was last posed for, and whether that pose succeeded: `posed` holds a frame
    /// to take only then. A frame that failed is not tried again.
    tried: Option<(AheadKey, bool)>,
    /// Whether measuring the volumes of the frame posed has been tried.
    measured: bool,
    posed: PosedScene,
    pose: u64,
}

/// What a frame posed ahead was posed for: the frame, the animation's settings, whether the
/// animation measured volumes, and whether the frame's were left for later. A pose asked for
/// with the same, of the same animation, is the same pose bit for bit ([`Animation::pose`]
/// reads nothing but them).
#[derive(Clone, Copy, PartialEq)]
struct AheadKey {
    frame: u32,
    settings: Settings,
    measures: bool,
    later: bool,
}

/// Numbers the poses ([`Posing::pose`]); 0 is that of a [`Posing`] that has posed nothing.
static POSES: AtomicU64 = AtomicU64::new(1);

impl Posing {
    /// Poses `frame` of `model` at `settings`, keeping the animation when its depth still fits
    /// (only settings change) and it measures `volumes` as asked ([`Animation::measuring`]),
    /// and building it anew otherwise; returns the new view when it built. With `later`, the
    /// frame's volumes are left to [`Animation::measure_volumes`]
    /// ([`Animation::pose_leaving_volumes`]).
    fn pose(
        &mut self,
        model: &crate::model::Model,
        surfaces: &[Surface],
        settings: Settings,
        (volumes, later): (bool, bool),
        frame: u32,
    ) -> Result<Option<Fit>, SceneError> {
        let (mut animation, rebuilt) = match self.animation.take() {
            Some(a) if a.settings().depth == settings.depth && a.measures_volumes() == volumes => {
                (a, None)
            }
            _ => {
                let (a, view) = build(model, surfaces, settings, volumes)?;
                (a, Some(view))
            }
        };
        let key = AheadKey {
            frame,
            settings,
            measures: volumes,
            later,
        };
        // Taken, the frame is not posed, so the animation is not set to `settings`: it must
        // have them already (the frame was posed ahead at them, but other settings may have
        // posed a frame since).
        self.taken = rebuilt.is_none()
            && self.ahead.tried == Some((key, true))
            && *animation.settings() == settings;
        if rebuilt.is_some() {
            // Posed by the animation that was.
            self.ahead.tried = None;
        } else if self.taken {
            std::mem::swap(&mut self.posed, &mut self.ahead.posed);
            self.pose = self.ahead.pose;
            self.ahead.tried = None;
            self.animation = Some(animation);
            return Ok(None);
        }
        // A new number even for a pose that fails, which may have moved some parts.
        self.pose = POSES.fetch_add(1, Ordering::Relaxed);
        let result = animation.set_settings(settings).and_then(|()| match later {
            true => animation.pose_leaving_volumes(frame as usize, &mut self.posed),
            false => animation.pose(frame as usize, &mut self.posed),
        });
        self.animation = Some(animation);
        result.map(|()| rebuilt)
    }

    /// Poses `frame` ahead ([`Ahead`]) as [`Posing::pose`] would with the animation as it is,
    /// which measures `volumes` (`later`: leaving them for [`Posing::measure_ahead`]) unless it
    /// is to be built anew. Returns whether it posed, which it does once for each frame and
    /// settings, whether the pose succeeds or not.
    fn pose_ahead(&mut self, frame: u32, (volumes, later): (bool, bool)) -> bool {
        let Some(animation) = &self.animation else {
            return false;
        };
        if self.posed.triangle_count() > POSE_AHEAD_MAX_TRIANGLES {
            return false;
        }
        let key = AheadKey {
            frame,
            settings: *animation.settings(),
            measures: volumes,
            later,
        };
        let ahead = &mut self.ahead;
        if animation.measures_volumes() != volumes || ahead.tried.is_some_and(|(k, _)| k == key) {
            return false;
        }
        let posed = match later {
            true => animation.pose_leaving_volumes(frame as usize, &mut ahead.posed),
            false => animation.pose(frame as usize, &mut ahead.posed),
        };
        ahead.tried = Some((key, posed.is_ok()));
        ahead.measured = false;
        ahead.pose = POSES.fetch_add(1, Ordering::Relaxed);
        true
    }

    /// Measures the volumes of the frame posed ahead where they were left, so that the frame
    /// that takes it has none to measure; where measuring fails they stay due, as posed when
    /// asked for. Returns whether it measured, which it does once for each frame posed ahead.
    fn measure_ahead(&mut self) -> bool {
        let Posing {
            animation: Some(animation),
            ahead,
            ..
        } = self
        else {
            return false;
        };
        let posed = ahead.tried.is_some_and(|(_, posed)| posed);
        if !posed || ahead.measured || !ahead.posed.volumes_due() {
            return false;
        }
        ahead.measured = true;
        let _ = animation.measure_volumes(&mut ahead.posed);
        true
    }
}

/// One viewing session: a model, its animation at the page's parameters, and the renderers.
pub struct Session {
    /// Draws the session's band of the image: every row unless [`Session::set_band`] said
    /// otherwise.
    renderer: Renderer,
    /// The whole image's size in pixels, which the camera and the label anchors are for.
    image: (u32, u32),
    /// The rows of the image this session draws.
    band: Rows,
    /// Draws the filmstrip's thumbnails; separate buffers, so a thumbnail never disturbs the
    /// frame on screen.
    thumbnails: Renderer,
    opened: Opened,
    view: Posing,
    thumbnail: Posing,
    /// The camera that frames the relaxed model, and how far across that is.
    fit: Fit,
    params: Option<ViewParams>,
    settings: RenderSettings,
    light_markers: bool,
    /// Every part a user can name, as the summary lists them.
    parts: Vec<PartInfo>,
    looks: Looks,
    /// Two numbers per part: where its label anchors in the last frame drawn, in pixels.
    anchors: Vec<f32>,
    /// Whether the readouts measure the bellies' volumes ([`Session::set_volumes`]).
    volumes: bool,
    /// Whether each frame's volumes are left to [`Session::measure_volumes`]
    /// ([`Session::set_volumes_later`]).
    volumes_later: bool,
    /// Whether the framebuffer holds a preview of the current parameters, model and band, the
    /// last frame drawn: an antialiased frame then refines it rather than drawing it again.
    previewed: bool,
}

impl Session {
    /// A session showing the default preset; nothing is drawn until parameters arrive.
    pub fn new(width: u32, height: u32) -> Session {
        let model = open::preset("fusiform").expect("the fusiform preset is valid");
        let renderer = Renderer::new(width, height);
        let (width, height) = (
            renderer.framebuffer().width(),
            renderer.framebuffer().height(),
        );
        Session {
            renderer,
            image: (width, height),
            band: Rows {
                first: 0,
                of: height,
            },
            thumbnails: Renderer::new(1, 1),
            opened: Opened {
                model,
                surfaces: Vec::new(),
                units: None,
            },
            view: Posing::default(),
            thumbnail: Posing::default(),
            fit: Fit::default(),
            params: None,
            settings: RenderSettings::default(),
            light_markers: true,
            parts: Vec::new(),
            looks: Looks::default(),
            anchors: Vec::new(),
            volumes: true,
            volumes_later: false,
            previewed: false,
        }
    }

    /// Sizes the image, clamped to [`crate::MAX_DIMENSION`] on each side; the session draws
    /// all of it until [`Session::set_band`] gives it a band.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.previewed = false;
        self.renderer.resize(width, height);
        let fb = self.renderer.framebuffer();
        self.image = (fb.width(), fb.height());
        self.band = Rows {
            first: 0,
            of: fb.height(),
        };
    }

    /// Whether the readouts measure what each muscle's bellies enclose (on by default), from the
    /// next parameters on. Off, a muscle's `volume` and `relaxed_volume` read NaN and posing a
    /// frame costs much less (natively, a frame of the arm 1.69 → 0.17 ms at depth 3, 2.84 →
    /// 1.10 ms at depth 5): for a session whose readouts nobody reads, such as a band worker's.
    /// The frames drawn are the same either way.
    pub fn set_volumes(&mut self, measure: bool) {
        self.volumes = measure;
    }

    /// Whether each frame posed from the next parameters on leaves its bellies' volumes (most of
    /// what posing costs) to [`Session::measure_volumes`], which measures them once the frame is
    /// drawn: until then its readouts' volumes read NaN ([`Session::volumes_due`]). So a new
    /// frame of the contraction goes on screen before its volumes are measured. Off by default.
    pub fn set_volumes_later(&mut self, later: bool) {
        self.volumes_later = later;
    }

    /// Whether the frame posed last has volumes still to measure ([`Session::measure_volumes`]).
    pub fn volumes_due(&self) -> bool {
        self.view.posed.volumes_due()
    }

    /// Measures what the bellies enclose in the frame posed last, where it was posed without
    /// (after [`Session::set_volumes`] turned them off, or [`Session::set_volumes_later`] left
    /// them), and turns them on: its readouts then read as though measured with it, without
    /// posing it again. So a frame can be drawn before its volumes are measured, and they are
    /// measured once it is on screen.
    pub fn measure_volumes(&mut self) -> Result<(), SceneError> {
        self.volumes = true;
        match &mut self.view.animation {
            Some(animation) => animation.measure_volumes(&mut self.view.posed),
            None => Ok(()),
        }
    }

    /// Draws only `rows` rows of the image from row `first` (clamped to the image, at least
    /// one): the framebuffer holds those rows, and several sessions with the same parameters,
    /// each with a band, draw the image together, each band's pixels those of the same rows
    /// drawn whole. Picking takes the image's coordinates and finds parts in the band only.
    pub fn set_band(&mut self, first: u32, rows: u32) {
        let (width, height) = self.image;
        let first = first.min(height - 1);
        let rows = rows.clamp(1, height - first);
        if (first, rows) != self.band() {
            self.previewed = false;
        }
        self.renderer.resize(width, rows);
        if first != self.band.first {
            // Other rows of the image from now on: what changed is all of them.
            self.renderer.mark_all_changed();
        }
        self.band = Rows { first, of: height };
    }

    /// The whole image's width and height in pixels.
    pub fn image_size(&self) -> (u32, u32) {
        self.image
    }

    /// The rows of the image this session draws: the first, and how many.
    pub fn band(&self) -> (u32, u32) {
        (self.band.first, self.renderer.framebuffer().height())
    }

    /// Whether lights are drawn as small markers (the page shows them so they can be dragged).
    pub fn set_light_markers(&mut self, shown: bool) {
        self.previewed &= shown == self.light_markers;
        self.light_markers = shown;
        self.settings.show_lights = shown;
    }

    /// Switches to a built-in preset by id.
    pub fn use_preset(&mut self, id: &str) -> Result<ModelSummary, LoadError> {
        let model = open::preset(id)?;
        self.show(
            Opened {
                model,
                surfaces: Vec::new(),
                units: None,
            },
            id,
        )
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
        self.show(opened, name)
    }

    /// Gives the current single-mesh model a contracted shape (OBJ, glTF or GLB; its objects are
    /// taken together as one mesh, in the unit the relaxed mesh was read in), morphed to over
    /// the frames.
    pub fn load_contracted(&mut self, name: &str, bytes: &[u8]) -> Result<ModelSummary, LoadError> {
        let opened = open::with_contracted(&self.opened, name, bytes)?;
        self.show(opened, name)
    }

    /// Makes `opened` (from the file or preset `name`) current if the camera can frame it and an
    /// animation of it can be built with the current parameters.
    fn show(&mut self, opened: Opened, name: &str) -> Result<ModelSummary, LoadError> {
        self.previewed = false;
        let Opened {
            model, surfaces, ..
        } = &opened;
        let (view, fit) = if let Some(params) = &self.params {
            let mut view = Posing::default();
            let settings = params.animation_settings();
            let measure = (self.volumes, self.volumes_later);
            let fit = view.pose(model, surfaces, settings, measure, params.frame)?;
            (view, fit.unwrap_or(self.fit))
        } else {
            let settings = Settings {
                depth: 0,
                ..Settings::default()
            };
            // Framing needs frame 0 alone, not what the readouts measure of it.
            let fit = framing(Animation::bounds_of(model, settings)?, surfaces);
            (Posing::default(), fit)
        };
        // The camera's distance is a parameter, whose range the framing of a model would leave.
        let distance = f64::from(fit.view[2]);
        if distance.is_nan() || distance > DISTANCE.max {
            return Err(LoadError::TooLarge {
                file: name.into(),
                across: framed_across(distance),
                most: framed_across(DISTANCE.max),
                units: opened.units,
            });
        }
        self.view = view;
        self.fit = fit;
        self.thumbnail.animation = None;
        // The old model's parts are drawn no more: what the renderers kept of them goes.
        self.renderer.forget_geometry();
        self.thumbnails.forget_geometry();
        self.parts = parts::parts(&opened.model, &opened.surfaces);
        self.opened = opened;
        self.looks = self.looks_for(self.params.as_ref());
        Ok(self.summary())
    }

    /// What the page shows about the current model.
    pub fn summary(&self) -> ModelSummary {
        ModelSummary {
            name: self.opened.model.name.clone(),
            muscles: self.opened.model.muscles.len(),
            surfaces: self.opened.surfaces.len(),
            triangles: self.triangle_count(),
            view: self.fit.view,
            units: self.opened.units.map(MeshUnits::name),
            small: Some(self.fit.across).filter(|&a| a > 0.0 && a < SMALLEST_FRAMED),
            parts: self.parts.clone(),
        }
    }

    /// Which parts `params` hide and select, by number; names the model lacks are passed over
    /// (the page checks them against the summary's parts and tells the user).
    fn looks_for(&self, params: Option<&ViewParams>) -> Looks {
        let number = |name: &str| self.parts.iter().position(|p| p.name == name);
        let mut hidden = vec![false; self.parts.len()];
        for name in params.iter().flat_map(|p| &p.hidden) {
            if let Some(i) = number(name) {
                hidden[i] = true;
            }
        }
        Looks {
            hidden,
            selected: params.and_then(|p| p.selection.as_deref()).and_then(number),
            muscles: self.opened.model.muscles.len(),
        }
    }

    /// The part drawn at pixel (`x`, `y`) of the last frame: its number in the summary's
    /// parts, or `None` over the background, a light marker or outside the frame.
    pub fn pick(&self, x: u32, y: u32) -> Option<usize> {
        (self.renderer)
            .part_at(x, y.checked_sub(self.band.first)?)
            .map(usize::from)
    }

    /// Where each part's label anchors in the last frame drawn: x, y in pixels, two numbers per
    /// part in the order of the summary's parts. A muscle's anchor is the point of its bellies
    /// nearest their centre; bones, surfaces, hidden muscles and anchors off the frame or behind
    /// the eye are NaN.
    pub fn label_anchors(&self) -> &[f32] {
        &self.anchors
    }

    fn place_anchors(&mut self) {
        self.anchors.clear();
        self.anchors.resize(2 * self.parts.len(), f32::NAN);
        let Some(params) = &self.params else { return };
        let model = params.model_transform();
        let (w, h) = self.size();
        for i in 0..self.looks.muscles {
            if self.looks.hidden(i) {
                continue;
            }
            let bellies =
                self.view.posed.parts.iter().filter(|p| {
                    p.kind == PartKind::Belly && p.owner == crate::posed::Owner::Muscle(i)
                });
            let Some(anchor) = anchor_on(bellies) else {
                continue;
            };
            let Some(p) = self.project(model.transform_point3(anchor)) else {
                continue;
            };
            if (0.0..w).contains(&p.x) && (0.0..h).contains(&p.y) {
                self.anchors[2 * i] = p.x;
                self.anchors[2 * i + 1] = p.y;
            }
        }
    }

    /// Takes the page's parameters whole and redoes only what they change; on error the previous
    /// parameters and pose stay.
    pub fn set_params(&mut self, params: ViewParams) -> Result<(), ParamError> {
        params.validate()?;
        // Volumes measured or not, a pose draws the same.
        self.previewed &= self.params.as_ref() == Some(&params);
        let looks = self.looks_for(Some(&params));
        let settings = params.animation_settings();
        let repose = match (&self.view.animation, &self.params) {
            (Some(animation), Some(old)) => {
                *animation.settings() != settings
                    || old.frame != params.frame
                    || animation.measures_volumes() != self.volumes
            }
            _ => true,
        };
        self.view.taken = false;
        if repose {
            let Opened {
                model, surfaces, ..
            } = &self.opened;
            if let Some(fit) = self.view.pose(
                model,
                surfaces,
                settings,
                (self.volumes, self.volumes_later),
                params.frame,
            )? {
                self.fit = fit;
            }
        }
        self.settings = params.render_settings(self.light_markers);
        self.params = Some(params);
        self.looks = looks;
        Ok(())
    }

    /// Poses `frame` of the contraction ahead of need, with the parameters as they are, so that
    /// [`Session::set_params`] asking for it takes it rather than posing it: the page names the
    /// frame its next step is likely to ask for (its playback's rules are its own). Returns
    /// whether it posed, which it does once for each frame and settings; nothing is posed for
    /// the current frame, one past the last, before any parameters, nor for a scene of more
    /// than [`POSE_AHEAD_MAX_TRIANGLES`]. A step to another frame, or a frame asked for with
    /// other settings, poses as before, and every frame is the same as posed when asked for.
    pub fn pose_ahead(&mut self, frame: u32) -> bool {
        let Some(params) = &self.params else {
            return false;
        };
        if frame == params.frame || frame >= params.frames {
            return false;
        }
        self.view
            .pose_ahead(frame, (self.volumes, self.volumes_later))
    }

    /// Measures the volumes of the frame posed ahead ([`Session::pose_ahead`]) where the
    /// readouts measure them after the frame ([`Session::set_volumes_later`]), so that the frame
    /// that takes it has none due. Returns whether it measured, which it does once for each
    /// frame posed ahead: the page calls it while it waits for input.
    pub fn measure_ahead(&mut self) -> bool {
        self.view.measure_ahead()
    }

    /// Whether the last parameters taken ([`Session::set_params`]) took their frame of the
    /// contraction from one posed ahead ([`Session::pose_ahead`]) rather than posing it.
    pub fn took_pose_ahead(&self) -> bool {
        self.view.taken
    }

    /// Renders the current frame at full quality. Antialiased, right after a preview of the
    /// same frame ([`Session::render_preview`]), it refines that preview
    /// ([`Renderer::refine_rows`]), for the same pixels at about half the cost.
    pub fn render(&mut self) {
        let refine = std::mem::take(&mut self.previewed) && self.settings.antialias;
        let Some(params) = &self.params else { return };
        let bones = self.opened.model.bones.len();
        let drawables = drawables(
            &self.view,
            &self.opened.surfaces,
            bones,
            &self.looks,
            screen_scale(params, self.image.1),
        );
        let camera = params.camera();
        match refine {
            true => (self.renderer).refine_rows(drawables, &camera, &self.settings, self.band),
            false => (self.renderer).render_rows(drawables, &camera, &self.settings, self.band),
        }
        self.place_anchors();
    }

    /// Renders without antialiasing whatever the parameters say: the page shows such a preview
    /// while the user drags or plays, when a full frame would take too long, then refines.
    pub fn render_preview(&mut self) {
        let antialias = std::mem::replace(&mut self.settings.antialias, false);
        self.render();
        self.settings.antialias = antialias;
        self.previewed = self.params.is_some();
    }

    /// Clears ahead, up to `groups` groups of rows, what the next frame would otherwise clear
    /// of rows no frame has reached yet ([`Renderer::settle`]); says whether any are left. For
    /// the time between frames: the frames are the same with or without it.
    pub fn settle(&mut self, groups: usize) -> bool {
        self.renderer.settle(groups)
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
        // A thumbnail's readouts are never read.
        self.thumbnail
            .pose(model, surfaces, settings, (false, false), frame)?;
        self.thumbnails.resize(width, height);
        let render = RenderSettings {
            show_lights: false,
            antialias: false,
            wireframe: false,
            ..self.settings.clone()
        };
        let bones = model.bones.len();
        self.thumbnails.render(
            drawables(
                &self.thumbnail,
                surfaces,
                bones,
                &self.looks,
                screen_scale(params, height),
            ),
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
        (self.image.0 as f32, self.image.1 as f32)
    }

    /// Each muscle's readouts in the current frame.
    pub fn readouts(&self) -> &[MuscleReadout] {
        &self.view.posed.muscles
    }

    /// The model's joints in the current frame, by name, with their angles (rad): the hinge,
    /// where the model has one.
    pub fn joints(&self) -> &[Joint] {
        self.view.posed.joint.as_slice()
    }

    /// The muscles' moments about the hinge in the current frame together (N·m, positive
    /// flexing); `None` for a model without a hinge, or before the first frame.
    pub fn net_moment(&self) -> Option<f64> {
        self.view.posed.net_moment
    }

    /// Every muscle's force, moment arm and moment over the hinge's range every `step`
    /// radians, at full activation and quasi-static, for the page's plot; with arm26's curve
    /// beside each muscle that has one of arm26's names. `None` for a model without a hinge.
    pub fn moment_curves(&self, step: f64) -> Result<Option<MomentCurves>, SceneError> {
        if self.opened.model.hinge.is_none() {
            return Ok(None);
        }
        match &self.view.animation {
            Some(animation) => animation.moment_curves(step),
            // Paths do not depend on the depth: the coarsest rigs give the same curves.
            None => Animation::new(
                &self.opened.model,
                Settings {
                    depth: 0,
                    ..Settings::default()
                },
            )?
            .moment_curves(step),
        }
    }

    /// The pixels of the frame buffer (the band's rows) whose colour may have changed since
    /// the last call, or since a resize or a new band; from now on, none. The page puts only
    /// these on its canvas.
    pub fn take_changed(&mut self) -> Rect {
        self.renderer.take_changed()
    }

    /// The renderer of the main view, whose framebuffer holds the last frame.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Triangles handed to the renderer in the last frame drawn (at each part's level of
    /// detail, without the hidden parts); 0 before the first.
    pub fn triangles_in_frame(&self) -> usize {
        self.renderer.stats().triangles_in
    }

    /// Triangles of the model's parts at their finest, and of its surfaces.
    pub fn triangle_count(&self) -> usize {
        self.view.posed.triangle_count()
            + self
                .opened
                .surfaces
                .iter()
                .map(|s| s.mesh.triangles.len())
                .sum::<usize>()
    }
}

/// The vertex of `bellies` nearest their centre, from at most a few hundred vertices a belly: a
/// point on the muscle's surface, however its bellies curve.
fn anchor_on<'a>(bellies: impl Iterator<Item = &'a PosedPart> + Clone) -> Option<Vec3> {
    let sample = |p: &'a PosedPart| {
        let step = (p.positions.len() / 256).max(1);
        p.positions.iter().step_by(step)
    };
    let (sum, n) = bellies
        .clone()
        .flat_map(sample)
        .fold((Vec3::ZERO, 0usize), |(s, n), &v| (s + v, n + 1));
    if n == 0 {
        return None;
    }
    let centre = sum / n as f32;
    bellies.flat_map(sample).copied().min_by(|a, b| {
        a.distance_squared(centre)
            .total_cmp(&b.distance_squared(centre))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_box_is_looked_at_along_its_thinnest_side() {
        let view = |extent: Vec3| {
            let [yaw, pitch, ..] = fit_view(Vec3::ZERO, extent);
            (yaw, pitch)
        };
        assert_eq!(
            view(Vec3::new(0.2, 0.05, 0.04)),
            (0.0, 0.0),
            "a muscle: side-on"
        );
        assert_eq!(
            view(Vec3::new(1.0, 1.0, 0.0)),
            (0.0, 0.0),
            "flat in z: along z"
        );
        assert_eq!(
            view(Vec3::new(0.0, 1.0, 1.0)),
            (90.0, 0.0),
            "flat in x: from +x"
        );
        assert_eq!(
            view(Vec3::new(1.0, 0.001, 2.0)),
            (0.0, PITCH.min as f32),
            "flat in y: from above"
        );
    }
}
