//! The browser's door into myomorph-core. It only translates: parameters arrive as JSON, errors
//! leave as strings, and the frame buffer is exposed as a pointer into wasm memory that the page
//! wraps in an `ImageData` without copying. No geometry lives here.
//!
//! Every entry point returns `Result<_, String>` (a thrown JS `Error`) instead of panicking: a
//! panic would poison the module for the rest of the page's life.

use myomorph_core::bench_scenes;
use myomorph_core::glam::Vec3;
use myomorph_core::import::MeshUnits;
use myomorph_core::render::Renderer;
use myomorph_core::viewer::{self, ViewParams, Viewer as CoreViewer};
use wasm_bindgen::prelude::*;

/// Largest canvas side the viewer accepts, in pixels.
const MAX_SIDE: u32 = 8192;

fn check_size(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "canvas size {width}×{height} must be between 1 and {MAX_SIDE} on each side"
        ));
    }
    Ok(())
}

#[wasm_bindgen]
pub struct Viewer {
    inner: CoreViewer,
}

#[wasm_bindgen]
impl Viewer {
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32) -> Result<Viewer, String> {
        check_size(width, height)?;
        Ok(Viewer {
            inner: CoreViewer::new(width, height),
        })
    }

    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), String> {
        check_size(width, height)?;
        self.inner.resize(width, height);
        Ok(())
    }

    /// Replaces the view parameters; on error the previous ones stay in force.
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(&mut self, json: &str) -> Result<(), String> {
        let params = ViewParams::from_json(json).map_err(|e| e.to_string())?;
        self.inner.set_params(params).map_err(|e| e.to_string())
    }

    pub fn render(&mut self) {
        self.inner.render();
    }

    /// A frame without antialiasing, for previews while the user interacts.
    #[wasm_bindgen(js_name = renderPreview)]
    pub fn render_preview(&mut self) {
        self.inner.render_preview();
    }

    pub fn width(&self) -> u32 {
        self.inner.renderer().framebuffer().width()
    }

    pub fn height(&self) -> u32 {
        self.inner.renderer().framebuffer().height()
    }

    /// Byte offset of the RGBA frame in wasm memory. Valid until the next `resize`.
    #[wasm_bindgen(js_name = framePtr)]
    pub fn frame_ptr(&self) -> usize {
        self.inner.renderer().framebuffer().color().as_ptr() as usize
    }

    #[wasm_bindgen(js_name = frameLen)]
    pub fn frame_len(&self) -> usize {
        self.inner.renderer().framebuffer().color().len()
    }

    #[wasm_bindgen(js_name = triangleCount)]
    pub fn triangle_count(&self) -> usize {
        self.inner.triangle_count()
    }

    /// Switches to a built-in preset; returns a JSON summary of the model.
    #[wasm_bindgen(js_name = usePreset)]
    pub fn use_preset(&mut self, id: &str) -> Result<String, String> {
        self.inner
            .use_preset(id)
            .map(|s| to_json(&s))
            .map_err(|e| e.to_string())
    }

    /// Opens a model file (Myomorph JSON, OBJ, glTF or GLB), a mesh's coordinates read in
    /// `units` (`auto`, `m`, `cm` or `mm`); the current model stays on error.
    #[wasm_bindgen(js_name = loadFile)]
    pub fn load_file(&mut self, name: &str, bytes: &[u8], units: &str) -> Result<String, String> {
        let units = MeshUnits::parse(units).ok_or_else(|| {
            format!(
                "units: `{units}` is not one of {}",
                MeshUnits::NAMES.join(", ")
            )
        })?;
        self.inner
            .load_file(name, bytes, units)
            .map(|s| to_json(&s))
            .map_err(|e| e.to_string())
    }

    /// Gives the current single-mesh model a contracted shape (an OBJ) to morph to.
    #[wasm_bindgen(js_name = loadContracted)]
    pub fn load_contracted(&mut self, name: &str, bytes: &[u8]) -> Result<String, String> {
        self.inner
            .load_contracted(name, bytes)
            .map(|s| to_json(&s))
            .map_err(|e| e.to_string())
    }

    /// Per-muscle readouts of the current frame as JSON.
    pub fn readouts(&self) -> String {
        to_json(&self.inner.readouts())
    }

    /// Pixel x, y and depth of a world point; empty when it is behind the camera.
    pub fn project(&self, x: f32, y: f32, z: f32) -> Vec<f32> {
        self.inner
            .project(Vec3::new(x, y, z))
            .map_or(Vec::new(), |p| p.to_array().to_vec())
    }

    pub fn unproject(&self, x: f32, y: f32, depth: f32) -> Vec<f32> {
        self.inner
            .unproject(x, y, depth)
            .map_or(Vec::new(), |p| p.to_array().to_vec())
    }

    /// The column-major view-projection matrix that `project` uses at the current size, then its
    /// inverse: 32 numbers, none before the first parameters. A page that renders in a worker
    /// sends them with each frame, so the main thread can project and unproject points without
    /// a round trip. The inverse is taken in f64, so a pixel unprojects to within a micrometre.
    #[wasm_bindgen(js_name = viewProjection)]
    pub fn view_projection(&self) -> Vec<f64> {
        self.inner.view_projection().map_or(Vec::new(), |m| {
            let m = m.as_dmat4();
            [m.to_cols_array(), m.inverse().to_cols_array()].concat()
        })
    }

    #[wasm_bindgen(js_name = renderThumbnail)]
    pub fn render_thumbnail(&mut self, frame: u32, width: u32, height: u32) -> Result<(), String> {
        check_size(width, height)?;
        self.inner
            .render_thumbnail(frame, width, height)
            .map_err(|e| e.to_string())
    }

    #[wasm_bindgen(js_name = thumbnailPtr)]
    pub fn thumbnail_ptr(&self) -> usize {
        self.inner.thumbnail().framebuffer().color().as_ptr() as usize
    }
}

/// Samples of the normalised Hill force-length curves: `samples` triples of fibre length,
/// active force and passive force.
#[wasm_bindgen(js_name = forceLengthCurve)]
pub fn force_length_curve(samples: usize) -> Vec<f64> {
    viewer::force_length_samples(samples.clamp(2, 10_000))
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

/// One benchmark scenario of `myomorph_core::bench_scenes`, rendered in wasm and timed by the
/// page (wasm32 has no clock of its own).
#[wasm_bindgen]
pub struct BenchScene {
    scene: bench_scenes::BenchScene,
    renderer: Renderer,
}

#[wasm_bindgen]
impl BenchScene {
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str) -> Result<BenchScene, String> {
        let scene =
            bench_scenes::scenario(name).ok_or_else(|| format!("unknown scenario `{name}`"))?;
        let renderer = Renderer::new(scene.width, scene.height);
        Ok(BenchScene { scene, renderer })
    }

    #[wasm_bindgen(js_name = renderFrame)]
    pub fn render_frame(&mut self) {
        self.renderer.render(
            &self.scene.drawables(),
            &self.scene.camera,
            &self.scene.settings,
        );
    }

    pub fn triangles(&self) -> usize {
        self.scene.triangles()
    }

    pub fn width(&self) -> u32 {
        self.scene.width
    }

    pub fn height(&self) -> u32 {
        self.scene.height
    }

    pub fn shading(&self) -> String {
        self.scene.shading_name().to_string()
    }
}

/// Every benchmark scenario's name, in report order.
#[wasm_bindgen(js_name = benchScenarios)]
pub fn bench_scenarios() -> Vec<String> {
    bench_scenes::scenario_names()
}

/// One scene of `myomorph_core::reference_scenes`, rendered in wasm when it is built, so the
/// browser test can compare the wasm frame with the reviewed PNG the native test uses.
#[wasm_bindgen]
pub struct ReferenceScene {
    renderer: Renderer,
}

#[wasm_bindgen]
impl ReferenceScene {
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str) -> Result<ReferenceScene, String> {
        let scene = myomorph_core::reference_scenes::scene(name)
            .ok_or_else(|| format!("unknown reference scene `{name}`"))?;
        Ok(ReferenceScene {
            renderer: scene.render(),
        })
    }

    pub fn width(&self) -> u32 {
        self.renderer.framebuffer().width()
    }

    pub fn height(&self) -> u32 {
        self.renderer.framebuffer().height()
    }

    /// Byte offset of the RGBA frame in wasm memory; valid while this scene lives.
    #[wasm_bindgen(js_name = framePtr)]
    pub fn frame_ptr(&self) -> usize {
        self.renderer.framebuffer().color().as_ptr() as usize
    }

    #[wasm_bindgen(js_name = frameLen)]
    pub fn frame_len(&self) -> usize {
        self.renderer.framebuffer().color().len()
    }
}

/// Every reference scene's name, which is also its PNG's file stem under `tests/reference/`.
#[wasm_bindgen(js_name = referenceScenes)]
pub fn reference_scenes() -> Vec<String> {
    myomorph_core::reference_scenes::names()
        .into_iter()
        .map(String::from)
        .collect()
}
