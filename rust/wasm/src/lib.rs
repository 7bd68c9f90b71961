//! The browser's door into myomorph-core. It only translates: parameters arrive as JSON,
//! errors leave as JavaScript `Error`s, and the frame buffer is exposed as a pointer into wasm
//! memory that the page wraps in an `ImageData` without copying. No geometry lives here.
//!
//! Every fallible entry point returns `Result<_, JsError>`, which wasm-bindgen throws as an
//! `Error` carrying the core error's message, instead of panicking: a panic would poison the
//! module for the rest of the page's life. The core's errors keep their shape up to here.
//!
//! The benchmark and reference scenes' classes exist only with the `scenes` feature, which the
//! shipped builds leave out.

use myomorph_core::glam::Vec3;
use myomorph_core::{MeshUnits, Session, ViewParams, MAX_DIMENSION};
use wasm_bindgen::prelude::*;

#[cfg(target_arch = "wasm32")]
mod fresh_pages;

#[cfg(target_arch = "wasm32")]
#[global_allocator]
static ALLOCATOR: fresh_pages::FreshPages = fresh_pages::FreshPages;

fn check_size(width: u32, height: u32) -> Result<(), JsError> {
    if width == 0 || height == 0 || width > MAX_DIMENSION || height > MAX_DIMENSION {
        return Err(JsError::new(&format!(
            "canvas size {width}×{height} must be between 1 and {MAX_DIMENSION} on each side"
        )));
    }
    Ok(())
}

/// One viewing session as the page sees it (`myomorph_core::Session`).
#[wasm_bindgen]
pub struct Viewer {
    session: Session,
}

#[wasm_bindgen]
impl Viewer {
    /// A session of the given frame size, showing the default preset.
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32) -> Result<Viewer, JsError> {
        check_size(width, height)?;
        Ok(Viewer {
            session: Session::new(width, height),
        })
    }

    /// Resizes the frame; the buffer moves, so the page wraps it again.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), JsError> {
        check_size(width, height)?;
        self.session.resize(width, height);
        Ok(())
    }

    /// Replaces the view parameters; on error the previous ones stay in force.
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(&mut self, json: &str) -> Result<(), JsError> {
        let params = ViewParams::from_json(json)?;
        Ok(self.session.set_params(params)?)
    }

    /// Renders the current frame at full quality.
    pub fn render(&mut self) {
        self.session.render();
    }

    /// A frame without antialiasing, for previews while the user interacts.
    #[wasm_bindgen(js_name = renderPreview)]
    pub fn render_preview(&mut self) {
        self.session.render_preview();
    }

    /// Clears ahead, up to `groups` groups of eight rows, what the next frame would otherwise
    /// clear of rows no frame has reached yet: the first writes to a new buffer's pages cost
    /// the frame that makes them. Returns whether any are left. The frames are the same with
    /// or without it; the page calls it while it waits for input.
    pub fn settle(&mut self, groups: u32) -> bool {
        self.session.settle(groups as usize)
    }

    /// Poses `frame` of the contraction ahead of need (the frame the page's next step is
    /// likely to ask for), with the parameters as they are; `setParams` asking for that frame
    /// then takes it rather than posing it. Returns whether it posed: not for the current frame
    /// or one past the last. The frames are the same with or without it.
    #[wasm_bindgen(js_name = poseAhead)]
    pub fn pose_ahead(&mut self, frame: u32) -> bool {
        self.session.pose_ahead(frame)
    }

    /// Measures the volumes of the frame posed ahead, where they are measured after the frame;
    /// returns whether it did. The page calls it while it waits for input.
    #[wasm_bindgen(js_name = measureAhead)]
    pub fn measure_ahead(&mut self) -> bool {
        self.session.measure_ahead()
    }

    /// Whether the last parameters taken took their frame of the contraction from one posed
    /// ahead (`poseAhead`) rather than posing it.
    #[wasm_bindgen(js_name = tookPoseAhead)]
    pub fn took_pose_ahead(&self) -> bool {
        self.session.took_pose_ahead()
    }

    /// The image's width in pixels.
    pub fn width(&self) -> u32 {
        self.session.image_size().0
    }

    /// The image's height in pixels.
    pub fn height(&self) -> u32 {
        self.session.image_size().1
    }

    /// Whether the readouts measure the bellies' volumes, from the next parameters on (see
    /// `Session::set_volumes`): off for a band worker, whose readouts nobody reads.
    #[wasm_bindgen(js_name = setVolumes)]
    pub fn set_volumes(&mut self, measure: bool) {
        self.session.set_volumes(measure);
    }

    /// Measures the bellies' volumes in the frame posed last, where it was posed without them
    /// or left them (see `Session::measure_volumes`): the page's frames are drawn first, and
    /// their readouts measured once they are on screen.
    #[wasm_bindgen(js_name = measureVolumes)]
    pub fn measure_volumes(&mut self) -> Result<(), JsError> {
        Ok(self.session.measure_volumes()?)
    }

    /// Whether each frame posed from the next parameters on leaves its volumes to
    /// `measureVolumes` (see `Session::set_volumes_later`).
    #[wasm_bindgen(js_name = setVolumesLater)]
    pub fn set_volumes_later(&mut self, later: bool) {
        self.session.set_volumes_later(later);
    }

    /// Whether the frame posed last has volumes still to measure.
    #[wasm_bindgen(js_name = volumesDue)]
    pub fn volumes_due(&self) -> bool {
        self.session.volumes_due()
    }

    /// Draws only `rows` rows of the image from row `first` (clamped to the image): the frame
    /// buffer holds those rows (see `Session::set_band`). The buffer moves, so the page wraps it
    /// again; `resize` draws the whole image again.
    #[wasm_bindgen(js_name = setBand)]
    pub fn set_band(&mut self, first: u32, rows: u32) {
        self.session.set_band(first, rows);
    }

    /// The first row of the image the frame buffer holds.
    #[wasm_bindgen(js_name = bandFirst)]
    pub fn band_first(&self) -> u32 {
        self.session.band().0
    }

    /// How many rows of the image the frame buffer holds.
    #[wasm_bindgen(js_name = bandRows)]
    pub fn band_rows(&self) -> u32 {
        self.session.band().1
    }

    /// Byte offset of the RGBA frame (the band's rows) in wasm memory. Valid until the next
    /// `resize` or `setBand`.
    #[wasm_bindgen(js_name = framePtr)]
    pub fn frame_ptr(&self) -> usize {
        self.session.renderer().framebuffer().color().as_ptr() as usize
    }

    /// The pixels of the frame (the band's rows) whose colour may have changed since the last
    /// call, or since a resize or a new band, as `[x, y, width, height]` (width 0 when none);
    /// from now on, none. The page puts only these on its canvas.
    #[wasm_bindgen(js_name = takeChanged)]
    pub fn take_changed(&mut self) -> Vec<u32> {
        let r = self.session.take_changed();
        if r.is_empty() {
            return vec![0; 4];
        }
        vec![
            r.x0 as u32,
            r.y0 as u32,
            (r.x1 - r.x0 + 1) as u32,
            (r.y1 - r.y0 + 1) as u32,
        ]
    }

    /// How many triangles of the last frame each pixel row of the whole image holds, estimated
    /// (each part's spread over the rows its bounding box reaches): where the frame's work lies,
    /// for the page to cut the next frame into bands that cost the same.
    #[wasm_bindgen(js_name = rowTriangles)]
    pub fn row_triangles(&self) -> Vec<f32> {
        self.session.renderer().row_triangles().to_vec()
    }

    /// Length in bytes of the RGBA frame.
    #[wasm_bindgen(js_name = frameLen)]
    pub fn frame_len(&self) -> usize {
        self.session.renderer().framebuffer().color().len()
    }

    /// Triangles in every frame, each part at its finest.
    #[wasm_bindgen(js_name = triangleCount)]
    pub fn triangle_count(&self) -> usize {
        self.session.triangle_count()
    }

    /// Triangles drawn in the last frame: each part at the level of detail it was drawn at,
    /// hidden parts left out.
    #[wasm_bindgen(js_name = trianglesInFrame)]
    pub fn triangles_in_frame(&self) -> usize {
        self.session.triangles_in_frame()
    }

    /// Switches to a built-in preset; returns a JSON summary of the model.
    #[wasm_bindgen(js_name = usePreset)]
    pub fn use_preset(&mut self, id: &str) -> Result<String, JsError> {
        Ok(to_json(&self.session.use_preset(id)?))
    }

    /// Opens a model file (Myomorph JSON, OBJ, glTF or GLB), a mesh's coordinates read in
    /// `units` (`auto`, `m`, `cm` or `mm`); the current model stays on error.
    #[wasm_bindgen(js_name = loadFile)]
    pub fn load_file(&mut self, name: &str, bytes: &[u8], units: &str) -> Result<String, JsError> {
        let units = MeshUnits::parse(units).ok_or_else(|| {
            JsError::new(&format!(
                "units: `{units}` is not one of {}",
                MeshUnits::NAMES.join(", ")
            ))
        })?;
        Ok(to_json(&self.session.load_file(name, bytes, units)?))
    }

    /// Gives the current single-mesh model a contracted shape (an OBJ) to morph to.
    #[wasm_bindgen(js_name = loadContracted)]
    pub fn load_contracted(&mut self, name: &str, bytes: &[u8]) -> Result<String, JsError> {
        Ok(to_json(&self.session.load_contracted(name, bytes)?))
    }

    /// The number (in the summary's `parts`) of the part drawn at device pixel (`x`, `y`) of the
    /// last frame, or -1 where none is: the background, a light marker, outside the frame.
    pub fn pick(&self, x: f32, y: f32) -> i32 {
        if !(x >= 0.0 && y >= 0.0) {
            return -1;
        }
        self.session
            .pick(x as u32, y as u32)
            .map_or(-1, |n| n as i32)
    }

    /// Where each part's label anchors in the last frame: x, y in device pixels, two numbers per
    /// part in the order of the summary's `parts`; NaN for parts without a label there.
    #[wasm_bindgen(js_name = labelAnchors)]
    pub fn label_anchors(&self) -> Vec<f32> {
        self.session.label_anchors().to_vec()
    }

    /// Per-muscle readouts of the current frame as JSON: an array of objects with `name`,
    /// `kind`, `length` (the musculotendon length, m), `relaxedLength`, `bellyLength`,
    /// `relaxedBellyLength`, `volume` (what the bellies enclose together, m³),
    /// `relaxedVolume`, `fibreLength` (over the optimal fibre length), `pennation` (rad),
    /// `velocity` (optimal fibre lengths per second), `excitation`, `activation`,
    /// `activeForce`, `passiveForce`, `force`, `maxForce` (N), `momentArm` (m) and `moment`
    /// (N·m; both null without a hinge).
    pub fn readouts(&self) -> String {
        to_json(&self.session.readouts())
    }

    /// The joints in the current frame as JSON: `[{"name": "elbow", "angle": 1.2}]` (radians),
    /// empty for a model without a hinge.
    pub fn joints(&self) -> String {
        to_json(&self.session.joints())
    }

    /// The muscles' moments about the hinge together in the current frame (N·m, positive
    /// flexing); NaN without a hinge.
    #[wasm_bindgen(js_name = netMoment)]
    pub fn net_moment(&self) -> f64 {
        self.session.net_moment().unwrap_or(f64::NAN)
    }

    /// Force and moment against the hinge's angle, every `step_degrees` degrees over its
    /// range, at full activation and quasi-static, as JSON: `{joint, angles (rad), muscles:
    /// [{name, force, momentArm, moment, fibreLength, reference}], netMoment}`, each curve an
    /// array over `angles`; `reference` holds OpenSim arm26's curves for a muscle of one of
    /// its names (else null). `null` for a model without a hinge.
    #[wasm_bindgen(js_name = momentCurves)]
    pub fn moment_curves(&self, step_degrees: f64) -> Result<String, JsError> {
        let step = step_degrees.clamp(0.1, 90.0).to_radians();
        Ok(to_json(&self.session.moment_curves(step)?))
    }

    /// Pixel x, y and depth of a world point; empty when it is behind the camera.
    pub fn project(&self, x: f32, y: f32, z: f32) -> Vec<f32> {
        self.session
            .project(Vec3::new(x, y, z))
            .map_or(Vec::new(), |p| p.to_array().to_vec())
    }

    /// The world point at pixel x, y and a depth `project` gave; empty before any parameters.
    pub fn unproject(&self, x: f32, y: f32, depth: f32) -> Vec<f32> {
        self.session
            .unproject(x, y, depth)
            .map_or(Vec::new(), |p| p.to_array().to_vec())
    }

    /// The column-major view-projection matrix that `project` uses at the current size, then its
    /// inverse: 32 numbers, none before the first parameters. A page that renders in a worker
    /// sends them with each frame, so the main thread can project and unproject points without
    /// a round trip. The inverse is taken in f64, so a pixel unprojects to within a micrometre.
    #[wasm_bindgen(js_name = viewProjection)]
    pub fn view_projection(&self) -> Vec<f64> {
        self.session.view_projection().map_or(Vec::new(), |m| {
            let m = m.as_dmat4();
            [m.to_cols_array(), m.inverse().to_cols_array()].concat()
        })
    }

    /// Renders frame `frame` of the contraction, small, into the thumbnail buffer.
    #[wasm_bindgen(js_name = renderThumbnail)]
    pub fn render_thumbnail(&mut self, frame: u32, width: u32, height: u32) -> Result<(), JsError> {
        check_size(width, height)?;
        Ok(self.session.render_thumbnail(frame, width, height)?)
    }

    /// Byte offset of the last thumbnail's RGBA pixels in wasm memory.
    #[wasm_bindgen(js_name = thumbnailPtr)]
    pub fn thumbnail_ptr(&self) -> usize {
        self.session.thumbnail().framebuffer().color().as_ptr() as usize
    }
}

/// The factor each side of a `width` × `height` image is divided by (rounded up) for the first
/// frame a page draws, a draft at no more than a million pixels (`myomorph_core::draft_factor`).
#[wasm_bindgen(js_name = draftFactor)]
pub fn draft_factor(width: u32, height: u32) -> u32 {
    myomorph_core::draft_factor(width, height)
}

/// Samples of the normalised Hill force-length curves: `samples` triples of fibre length,
/// active force and passive force.
#[wasm_bindgen(js_name = forceLengthCurve)]
pub fn force_length_curve(samples: usize) -> Vec<f64> {
    myomorph_core::force_length_samples(samples.clamp(2, 10_000))
}

fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// Installs a panic hook that reports to the console, so a bug shows its message instead of
/// "unreachable executed".
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_log(&format!("myomorph panicked: {info}"));
    }));
}

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn web_log(message: &str);
}

#[cfg(feature = "scenes")]
mod scenes;
#[cfg(feature = "scenes")]
pub use scenes::{bench_scenarios, reference_scenes, BenchScene, ReferenceScene};
